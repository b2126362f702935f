"""Mesh-convergence and delta studies of the plate solver (docs/plate/convergence.md).

    PYTHONPATH=. python3 benchmarks/plate_studies.py [mesh|manufactured|delta ...]

writes benchmarks/results/plate_<study>.json and prints Markdown tables. Every number in
docs/plate/convergence.md comes from these files.
"""

from __future__ import annotations

import json
import pathlib
import sys
import time

import numpy as np

from origami_sym.designs.parse import parse_design
from origami_sym.plate.manufactured import solve_manufactured
from origami_sym.plate.output import constraint_residuals
from origami_sym.plate.solve import solve_plate

OUT = pathlib.Path(__file__).resolve().parent / "results"
DESIGNS = {"miura": "miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)", "eggbox": "eggbox(l=1, w=1, alpha=2*pi/3)",
           "generic": "vectors(t1=[1, -1/2, 0], t2=[1/3, 1, 1/2], t3=[-1, -1/2, 0], t4=[0, -1, 1/2])"}
MODES = [("miura", "bend"), ("miura", "twist"), ("eggbox", "bend"), ("eggbox", "twist"), ("generic", "bend")]
MESHES = (2, 3, 4, 6)


def _orders(h, e):
    return [None] + [float(np.log(e[k - 1] / e[k]) / np.log(h[k - 1] / h[k])) if e[k] > 0 and e[k - 1] > 0 else None
                     for k in range(1, len(e))]


def mesh_study():
    rows = []
    for name, kind in MODES:
        entries = []
        for n in MESHES:
            t = time.perf_counter()
            r = solve_plate(DESIGNS[name], "recovery", mesh=n, mode=kind, delta=1e-6)
            cr = constraint_residuals(r)
            entries.append({"n": n, "h": r.pmesh.h, "dofs": r.dofs, "converged": r.converged,
                            "newton": r.newton_iterations, "E_plate": r.energy["plate"], "E_eff": r.E_eff,
                            "energy_rel_error": abs(r.energy["plate"] - r.E_eff) / r.E_eff,
                            "penalty": r.energy["penalty_metric"] + r.energy["penalty_coupling"], **cr,
                            "seconds": time.perf_counter() - t})
            print(name, kind, entries[-1], flush=True)
        h = [e["h"] for e in entries]
        for key in ("energy_rel_error", "metric_l2", "coupling_l2"):
            for e, p in zip(entries, _orders(h, [e[key] for e in entries])):
                e[f"order_{key}"] = p
        rows.append({"design": name, "mode": kind, "entries": entries})
    return rows


def manufactured_study():
    d = parse_design(DESIGNS["miura"])
    entries = []
    for n in MESHES:
        t = time.perf_counter()
        r = solve_manufactured(d, n)
        r["seconds"] = time.perf_counter() - t
        r["dofs"] = int(r["dofs"])
        entries.append(r)
        print(n, r, flush=True)
    h = [e["h"] for e in entries]
    for key in ("y_error_max", "theta_error_max"):
        for e, p in zip(entries, _orders(h, [e[key] for e in entries])):
            e[f"order_{key}"] = p
    return entries


def delta_study():
    out = {"recovery": [], "bend": []}
    for delta in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8):
        r = solve_plate(DESIGNS["miura"], "recovery", mesh=4, mode="bend", delta=delta)
        out["recovery"].append({"delta": delta, "converged": r.converged, **r.energy, "E_eff": r.E_eff,
                                **constraint_residuals(r)})
        print("recovery", out["recovery"][-1], flush=True)
    for delta in (1e-1, 1e-2, 1e-3, 1e-4, 1e-5):
        r = solve_plate(DESIGNS["eggbox"], "bend", mesh=4, angle=0.2, delta=delta)
        out["bend"].append({"delta": delta, "converged": r.converged, **r.energy, **constraint_residuals(r)})
        print("bend", out["bend"][-1], flush=True)
    return out


STUDIES = {"mesh": mesh_study, "manufactured": manufactured_study, "delta": delta_study}


def main(argv):
    names = argv or list(STUDIES)
    OUT.mkdir(exist_ok=True)
    for name in names:
        data = STUDIES[name]()
        (OUT / f"plate_{name}.json").write_text(json.dumps(data, indent=1, sort_keys=True, default=float) + "\n")


if __name__ == "__main__":
    main(sys.argv[1:])
