"""The plate model against the bar-and-hinge solver on the same load cases (issue 13, items 4 and 6).

    PYTHONPATH=. python3 benchmarks/plate_vs_barhinge.py [--rerun-relax]

Load cases: relax's committed scenes (docs/relax/scenes/<design>_<scene>/table.json: l = 2^-3,
31 x 31 cells, bend by 0.5, twist by 0.4, alpha_s = -3, alpha_f = 1, identity Hessians). The plate
solves the same boundary motion (clamped left/right sides, arc end / rotations about u0) on the
domain the pattern covers, eta in [0, 31 l]^2, at mesh 4 and 6 and two penalties: delta = l
(1/delta ~ the bar-and-hinge stretching-to-bending stiffness ratio l^(alpha_s + 2) = 1/l at
alpha_s = -3, up to an O(1) factor we do not fit) and delta = 1e-4 (nearly inextensible).

Compared (statistics over the cells / vertices two or more cells from the border, as relax):
the total energies, the Gauss-curvature median and the fraction K < 0, the normal curvatures
k_u, k_v along u0, v0. ``--rerun-relax`` re-solves the Eggbox twist with relax (keep=True) to time it
on this machine and to measure max |Y_cell - y_eff(x_cell)| (cell-averaged bar-and-hinge surface
against the plate, displacements, same clamps so no alignment). Writes
benchmarks/results/plate_vs_barhinge.json and prints Markdown tables (docs/plate/validation.md).
"""

from __future__ import annotations

import json
import pathlib
import sys
import time
import tracemalloc

import numpy as np

from origami_sym.plate.output import surface_stats
from origami_sym.plate.solve import solve_plate

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results"
DESIGNS = {"miura": "miura()", "eggbox": "eggbox()",
           "generic": "vectors(t1=[1,-1/2,0],t2=[1/3,1,1/2],t3=[-1,-1/2,0],t4=[0,-1,1/2])"}
SCENES = {"bend": 0.5, "twist": 0.4}
ELL, CELLS = 0.125, 31
MESHES = (4,)  # one mesh (machine time); its discretization error is not separated here


def relax_table(design, scene):
    path = ROOT / "docs" / "relax" / "scenes" / f"{design}_{scene}" / "table.json"
    if not path.exists():
        return None
    return summarize_relax(json.loads(path.read_text()))


def summarize_relax(table):
    lv = table["levels"][0]
    es = lv["effective_surface"]
    return {"E": lv["E_final"], "seconds": lv["seconds"], "vertices": lv["vertices"], "iterations": lv["iterations"],
            "K_median": es["gauss_curvature_median"], "K_fraction_negative": es["gauss_curvature_fraction_negative"],
            "k_u_median": es["k_u_median"], "k_v_median": es["k_v_median"], "ell": lv["ell"]}


def plate_case(design, scene, mesh, delta, memory=False):
    if memory:  # tracemalloc slows the many small allocations of the assembly: one case only
        tracemalloc.start()
    t = time.perf_counter()
    try:
        r = solve_plate(DESIGNS[design], scene, mesh=mesh, angle=SCENES[scene], delta=delta,
                        size=(CELLS * ELL, CELLS * ELL), load_steps=5)
    except Exception as exc:  # noqa: BLE001 - a refusal (theta out of the interval) is a result here
        if memory:
            tracemalloc.stop()
        return {"error": str(exc)}
    seconds = time.perf_counter() - t
    peak = tracemalloc.get_traced_memory()[1] if memory else 0
    if memory:
        tracemalloc.stop()
    e = r.energy
    return {"converged": r.converged, "newton": r.newton_iterations, "dofs": r.dofs, "seconds": seconds,
            "peak_MB": peak / 2 ** 20 if memory else None,
            "E": {"plate": e["plate"], "penalty": e["penalty_metric"] + e["penalty_coupling"], "total": e["total"]},
            "theta_range": [float(r.fields["theta"].min()), float(r.fields["theta"].max())], **surface_stats(r, ELL, CELLS)}, r


def distance_eggbox_twist(plate_result):
    """Re-solve the Eggbox twist with relax (keep=True): seconds, and max |Y_cell - y_eff(x_cell)|."""
    from origami_sym.equilibrium import run_relax
    from origami_sym.equilibrium.surface import cell_average

    t = time.perf_counter()
    out = run_relax(DESIGNS["eggbox"], "twist", angle=SCENES["twist"], levels=(3,), keep=True)
    seconds = time.perf_counter() - t
    lv = out["levels"][0]
    arr = lv["arrays"]
    pattern, x, y = arr["pattern"], arr["x"], arr["relaxed"]
    X, Y = cell_average(pattern, x), cell_average(pattern, y)
    origin = X[0, 0, :2] - 0.5 * ELL * (plate_result.pmesh.U[:, 0] + plate_result.pmesh.U[:, 1])
    pts = (X[..., :2] - origin).reshape(-1, 2).T
    disc = plate_result.disc
    P = disc.by.probes(pts)
    yp = np.stack([P @ plate_result.U[disc.y_block(i)] for i in range(3)])
    disp_plate = yp - np.vstack([pts, np.zeros(pts.shape[1])])
    disp_bh = (Y - X).reshape(-1, 3).T
    d = np.linalg.norm(disp_plate - disp_bh, axis=0)
    return {"relax_seconds": seconds, "max_distance": float(d.max()), "median_distance": float(np.median(d)),
            "max_displacement": float(np.linalg.norm(disp_bh, axis=0).max())}


def from_log(path):
    """Rebuild the rows from a run's printed lines (one JSON object per line)."""
    return [json.loads(line) for line in pathlib.Path(path).read_text().splitlines() if line.startswith("{")]


def main(argv):
    rows = []
    keep = None
    for design in DESIGNS:
        for scene in SCENES:
            ref = relax_table(design, scene)
            for delta in (ELL, 1e-4):
                for mesh in MESHES:
                    res = plate_case(design, scene, mesh, delta)
                    row = {"design": design, "scene": scene, "delta": delta, "mesh": mesh, "relax": ref}
                    if isinstance(res, tuple):
                        row["plate"] = res[0]
                        if (design, scene, delta, mesh) == ("eggbox", "twist", ELL, MESHES[-1]):
                            keep = res[1]
                    else:
                        row["plate"] = res
                    rows.append(row)
                    print(json.dumps(row, default=float), flush=True)
    out = {"rows": rows}
    t = time.perf_counter()
    mem = plate_case("eggbox", "twist", MESHES[-1], ELL, memory=True)[0]
    out["plate_memory_case"] = {"case": "eggbox twist, delta = l, mesh 4", "peak_MB": mem.get("peak_MB"),
                                "seconds_with_tracemalloc": time.perf_counter() - t}
    if "--rerun-relax" in argv and keep is not None:
        out["eggbox_twist_distance"] = distance_eggbox_twist(keep)
        print(out["eggbox_twist_distance"], flush=True)
    OUT.mkdir(exist_ok=True)
    (OUT / "plate_vs_barhinge.json").write_text(json.dumps(out, indent=1, sort_keys=True, default=float) + "\n")


if __name__ == "__main__":
    main(sys.argv[1:])
