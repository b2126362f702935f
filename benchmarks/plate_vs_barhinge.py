"""The plate model against the bar-and-hinge solver on the same load cases (issue 13, items 4 and 6).

    PYTHONPATH=. nice -n 10 python3 benchmarks/plate_vs_barhinge.py run [--levels 3 4 5] [--designs ...]
        [--scenes ...] [--scales l 1] [--max-iter N] [--max-phi-step D] [--delta D]
    PYTHONPATH=. python3 benchmarks/plate_vs_barhinge.py table [--relax-dir DIR ...]

``run`` solves the plate side and appends one JSON line per case to
benchmarks/results/plate_vs_barhinge_rows.jsonl; ``table`` joins those rows with the bar-and-hinge
tables (docs/relax/scenes/<design>_<scene>[_l<K>]/table.json, first found in this tree, then in
the ``--relax-dir`` roots in order), writes benchmarks/results/plate_vs_barhinge.json and prints the
Markdown tables of docs/plate/validation.md.

Load cases (relax's committed scene parameters): bend by 0.5 (left side clamped, right side moved as
the end of a circular arc), twist by 0.4 (sides rotated by -0.2, +0.2 about u0), stretch by 0.02
(right side translated by 0.02 L1 |u0~| along u0), at cell size l = 2^-K on the domain the pattern
covers, eta in [0, (4/l - 1) l]^2. The plate: mesh N = 4 (independent of l), delta = l
(1/delta ~ the bar-and-hinge stretching-to-bending stiffness ratio l^(alpha_s + 2) = 1/l at
alpha_s = -3, up to an O(1) factor we do not fit), the folding energy S int W_fold(theta) dA with
S = l^alpha_f = l (``--scales l``; alpha_f = 1 in relax's scenes) and optionally S = 1 (the
alpha_f = 0 limit), 5 load steps (2 for stretch). Compared (statistics over the cells / vertices two
or more cells from the border, as relax): total energies, the Gauss-curvature median and the
fraction K < 0, the normal curvatures k_u, k_v along u0, v0, the in-plane ratio -eps_u/eps_v, times.
The S = 0 results at l = 2^-3 (delta = l and 1e-4) of the previous study are kept in
benchmarks/results/plate_vs_barhinge_s0.json.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import time

from origami_sym.plate.output import surface_stats
from origami_sym.plate.solve import solve_plate

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results"
ROWS = OUT / "plate_vs_barhinge_rows.jsonl"
DESIGNS = {"miura": "miura()", "eggbox": "eggbox()",
           "generic": "vectors(t1=[1,-1/2,0],t2=[1/3,1,1/2],t3=[-1,-1/2,0],t4=[0,-1,1/2])"}
SCENES = {"bend": 0.5, "twist": 0.4, "stretch": 0.02}
LOAD_STEPS = {"bend": 5, "twist": 5, "stretch": 2}
MESH = 4
MAX_ITER = 100  # Newton iterations per load step (the solver's default is 40)


def cells(level):
    return 2 ** (level + 2) - 1  # 4/l - 1


def relax_table(design, scene, level, roots):
    name = f"{design}_{scene}" + ("" if level == 3 else f"_l{level}")
    for root in [ROOT, *roots]:  # this tree first: its committed tables
        path = pathlib.Path(root) / "docs" / "relax" / "scenes" / name / "table.json"
        if path.exists():
            return summarize_relax(json.loads(path.read_text()), level, path)
    return None


def summarize_relax(table, level, path):
    rows = [lv for lv in table["levels"] if lv.get("level") == level or abs(lv["ell"] - 2.0 ** -level) < 1e-15]
    if not rows:
        return None
    lv = rows[0]
    es = lv.get("effective_surface") or {}
    E = lv["E_final"]  # {str, bend, fold, total}
    return {"source": str(path.relative_to(path.parents[4])), "tree": path.parents[4].name, "E": E["total"],
            "E_parts": [E["str"], E["bend"], E["fold"]],
            "seconds": lv.get("seconds"), "vertices": lv.get("vertices"), "iterations": lv.get("iterations"),
            "converged": lv.get("converged"), "K_median": es.get("gauss_curvature_median"),
            "K_fraction_negative": es.get("gauss_curvature_fraction_negative"),
            "k_u_median": es.get("k_u_median"), "k_v_median": es.get("k_v_median"),
            "in_plane_ratio_median": es.get("in_plane_ratio_median"), "eps_u_median": es.get("eps_u_median"),
            "eps_v_median": es.get("eps_v_median"), "nu_reference": lv.get("nu_reference"), "ell": lv["ell"]}


def plate_case(design, scene, level, scale, max_iter=MAX_ITER, max_phi_step=None, delta=None):
    ell = 2.0 ** -level
    n = cells(level)
    delta = ell if delta is None else delta
    row = {"design": design, "scene": scene, "level": level, "ell": ell, "cells": n, "S": scale, "delta": delta,
           "mesh": MESH, "load": SCENES[scene], "load_average": os.getloadavg()[0], "max_iter": max_iter,
           "max_phi_step": max_phi_step}
    t = time.perf_counter()
    try:
        r = solve_plate(DESIGNS[design], scene, mesh=MESH, angle=SCENES[scene], delta=delta, size=(n * ell, n * ell),
                        load_steps=LOAD_STEPS[scene], fold_energy_scale=scale, max_iter=max_iter,
                        max_phi_step=max_phi_step)
    except Exception as exc:  # noqa: BLE001 - a refusal (theta out of the interval) is a result here
        row.update(error=str(exc), seconds=time.perf_counter() - t)
        return row
    e = r.energy
    row.update(converged=r.converged, newton=r.newton_iterations, dofs=r.dofs, seconds=time.perf_counter() - t,
               E={"plate": e["plate"], "penalty": e["penalty_metric"] + e["penalty_coupling"], "fold": e["fold"],
                  "total": e["total"]},
               theta_range=[float(r.fields["theta"].min()), float(r.fields["theta"].max())],
               **surface_stats(r, ell, n))
    return row


def run(args):
    OUT.mkdir(exist_ok=True)
    for level in args.levels:
        for design in args.designs:
            for scene in args.scenes:
                for s in args.scales:
                    scale = 2.0 ** -level if s == "l" else float(s)
                    row = plate_case(design, scene, level, scale, args.max_iter, args.max_phi_step, args.delta)
                    print(json.dumps(row), flush=True)
                    with ROWS.open("a", encoding="utf-8") as fh:
                        fh.write(json.dumps(row, sort_keys=True) + "\n")


def _g(x, fmt=".3g"):
    return "" if x is None else format(x, fmt)


def table(args):
    rows = [json.loads(line) for line in ROWS.read_text().splitlines() if line.strip()]
    latest = {}
    for row in rows:  # a case run twice: the later run counts
        latest[(row["design"], row["scene"], row["level"], row["S"], row.get("max_phi_step"), row["delta"])] = row
    out = []
    def order(item):
        (design, scene, level, S, damping, delta), _ = item
        return level, design, scene, S, damping or 0, -delta

    for (design, scene, level, *_), row in sorted(latest.items(), key=order):
        row = dict(row, relax=relax_table(design, scene, level, args.relax_dir))
        out.append(row)
    missing = sorted({(r["level"], r["design"], r["scene"]) for r in out if r["relax"] is None})
    (OUT / "plate_vs_barhinge.json").write_text(json.dumps({"rows": out}, indent=1, sort_keys=True) + "\n")
    plot(out, ROOT / "docs" / "plate" / "figures" / "validation_trend.png")
    print("| l | design | scene | S | plate | E_plate / E_pen / E_fold | E_total | b-h E_total (str / bend / fold) "
          "| ratio | K med plate | K med b-h | K<0 plate | K<0 b-h | k_u, k_v plate | k_u, k_v b-h "
          "| -eps_u/eps_v plate | b-h | theta range | plate s | b-h s |")
    print("|" + "---|" * 20)
    for r in out:
        h = r["relax"]
        ell = f"2^-{r['level']}"
        if "error" in r:
            status = "refused: " + r["error"].split("drives theta to ")[-1].split(",")[0] if "drives theta" in r["error"] \
                else "error: " + r["error"][:60]
            E = Et = ratio = kp = Kp = Fp = ip = th = ""
        else:
            status = f"{r['converged']} ({r['newton']} its)"
            E = f"{r['E']['plate']:.4g} / {r['E']['penalty']:.4g} / {r['E']['fold']:.4g}"
            Et = f"{r['E']['total']:.4g}"
            ratio = "" if h is None else f"{r['E']['total'] / h['E']:.3g}"
            Kp, Fp = _g(r["K_median"]), _g(r["K_fraction_negative"], ".2f")
            kp = f"{r['k_u_median']:.3g}, {r['k_v_median']:.3g}"
            ip = _g(r["in_plane_ratio_median"])
            th = f"[{r['theta_range'][0]:.3f}, {r['theta_range'][1]:.3f}]"
        if r.get("max_iter", MAX_ITER) != MAX_ITER:
            status += f" [max_iter {r['max_iter']}]"
        if h is None:
            hE = hK = hF = hk = hi = hs = "not available"
        else:
            parts = " / ".join(_g(x) for x in h["E_parts"])
            hE = f"{h['E']:.4g} ({parts})"
            hK, hF = _g(h["K_median"]), _g(h["K_fraction_negative"], ".2f")
            hk = f"{_g(h['k_u_median'])}, {_g(h['k_v_median'])}"
            hi, hs = _g(h["in_plane_ratio_median"]), _g(h["seconds"], ".0f")
        S = f"{r['S']:g}" + (f" (max_phi_step {r['max_phi_step']:g})" if r.get("max_phi_step") else "")
        S += f" (delta {r['delta']:g})" if r["delta"] != r["ell"] else ""
        print(f"| {ell} | {r['design']} | {r['scene']} | {S} | {status} | {E} | {Et} | {hE} | {ratio} | {Kp} | "
              f"{hK} | {Fp} | {hF} | {kp} | {hk} | {ip} | {hi} | {th} | {r['seconds']:.0f} | {hs} |")
    stamp = time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())
    print(f"\nBar-and-hinge tables read {stamp}; not available then: "
          + (", ".join(f"{d} {sc} 2^-{lv}" for lv, d, sc in missing) or "none") + ".")


def plot(out, path):
    """Energy ratio plate / bar-and-hinge and the Gauss-curvature medians against l (converged S = l rows)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    marks = {"bend": "o", "twist": "s", "stretch": "^"}
    colours = {"miura": "C0", "eggbox": "C1", "generic": "C2"}
    for design in DESIGNS:
        for scene in SCENES:
            pts = [r for r in out if r["design"] == design and r["scene"] == scene and r["S"] == r["ell"]
                   and r["delta"] == r["ell"] and not r.get("max_phi_step") and r.get("converged")
                   and r["relax"] is not None]
            if not pts:
                continue
            ell = [r["ell"] for r in pts]
            kw = {"marker": marks[scene], "color": colours[design], "label": f"{design} {scene}"}
            ax1.loglog(ell, [r["E"]["total"] / r["relax"]["E"] for r in pts], **kw)
            ax2.semilogx(ell, [r["K_median"] for r in pts], **kw)
            ax2.semilogx(ell, [r["relax"]["K_median"] for r in pts], linestyle="--", marker=marks[scene],
                         color=colours[design], markerfacecolor="none")
    ax1.axhline(1.0, color="k", linewidth=0.8)
    ax1.set_xlabel("cell size l")
    ax1.set_ylabel("E_plate / E_bar-and-hinge")
    ax1.set_title("energy ratio (plate: delta = l, S = l, mesh 4)")
    ax1.legend(fontsize=7)
    ax2.axhline(0.0, color="k", linewidth=0.8)
    ax2.set_xlabel("cell size l")
    ax2.set_ylabel("Gauss curvature median (interior)")
    ax2.set_title("K median: plate (solid), bar-and-hinge (dashed, open)")
    for ax in (ax1, ax2):
        ax.set_xticks([2.0 ** -k for k in (3, 4, 5)], ["2^-3", "2^-4", "2^-5"], minor=False)
        ax.set_xticks([], minor=True)
        ax.set_xlim(2.0 ** -2.7, 2.0 ** -5.3)  # l decreasing to the right
    fig.tight_layout()
    fig.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--levels", type=int, nargs="+", default=[3, 4, 5])
    r.add_argument("--designs", nargs="+", default=list(DESIGNS), choices=list(DESIGNS))
    r.add_argument("--scenes", nargs="+", default=list(SCENES), choices=list(SCENES))
    r.add_argument("--scales", nargs="+", default=["l"], help="S values: numbers or 'l' (S = l)")
    r.add_argument("--max-iter", type=int, default=MAX_ITER)
    r.add_argument("--delta", type=float, default=None, help="penalty delta (default: l)")
    r.add_argument("--max-phi-step", type=float, default=None,
                   help="Newton damping in phi (default: none)")
    t = sub.add_parser("table")
    t.add_argument("--relax-dir", nargs="*", default=[], help="worktree roots searched after this tree")
    args = ap.parse_args()
    run(args) if args.cmd == "run" else table(args)


if __name__ == "__main__":
    main()
