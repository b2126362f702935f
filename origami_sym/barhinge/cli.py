"""``origami-sym recovery DESIGN --kind bend|twist|mixed --levels K1 K2 ...``.

Builds the origami deformations of Sec. 4.2 from a 1D soft mode for l = 2^-K and
reports the Theorem 2.1 quantities per level with fitted orders (JSON, Markdown and a
log-log plot). Only the naive ansatz (omega = xi = d = 0) is available so far; the
corrected ansatz needs the auxiliary fields of eq:theAuxPDE0.
"""

from __future__ import annotations

import json
import pathlib

KEYS = ("max_strain", "max_psi", "max_dist", "max_gap", "E_str", "E_bend", "E_fold")


def add_recovery_parser(subparsers):
    p = subparsers.add_parser("recovery", help="origami deformations from a soft mode: Theorem 2.1 numerically "
                                               "(naive ansatz)")
    p.add_argument("design", metavar="DESIGN")
    p.add_argument("--kind", choices=("bend", "twist", "mixed"), default="bend", help="soft mode (as soft-mode)")
    p.add_argument("--levels", type=int, nargs="+", default=[3, 4, 5, 6], metavar="K", help="l = 2^-K")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", default=None, metavar="DIR", help="write table.md, table.json and orders.png")
    p.add_argument("--fold-dir", default=None, metavar="DIR",
                   help="write reference_<K>.fold and deformed_<K>.fold for each level")
    p.add_argument("--bending-hessian", default=None, metavar="H11,H12,H22")


def cmd_recovery(args):
    import numpy as np

    from origami_sym.barhinge.energy import BarHingeModel
    from origami_sym.barhinge.recovery import fitted_order, recover
    from origami_sym.designs.parse import parse_design
    from origami_sym.surface.output import compute_mode

    design = parse_design(args.design)
    hess = None
    if args.bending_hessian:
        from origami_sym.cli import _hessian

        hess = _hessian(args.bending_hessian)
    mode = compute_mode(design, args.kind, n=(21, 21), hessians=hess)
    model = BarHingeModel(bending_hessians=np.stack([np.array(h, dtype=float) for h in _hessian_mats(hess)]))
    levels = []
    for k in args.levels:
        row = recover(mode, 2.0**-k, model=model)
        row["level"] = k
        levels.append(row)
        if args.fold_dir:
            _write_fold(mode, 2.0**-k, k, args.fold_dir)
    E_eff, quad = mode.energy()
    ells = [r["ell"] for r in levels]
    orders = {key: fitted_order(ells, [r[key] for r in levels]) for key in KEYS} if len(levels) > 1 else {}
    orders["E_bend_minus_E_eff"] = fitted_order(ells, [abs(r["E_bend"] - E_eff) for r in levels]) \
        if len(levels) > 1 else None
    result = {"design": design.label, "mode": args.kind, "ansatz": "naive (omega = xi = d = 0)",
              "levels": {"naive": levels, "corrected": None}, "E_eff": E_eff, "E_eff_quadrature_error": quad,
              "orders": {"naive": orders, "corrected": None},
              "note": "the corrected ansatz needs the auxiliary PDE eq:theAuxPDE0 (not implemented)"}
    if args.out:
        _write_outputs(pathlib.Path(args.out), result)
    if args.json:
        print(json.dumps(result, indent=1))
    else:
        print(markdown_table(result))
    return 0


def _hessian_mats(hess):
    from origami_sym.tensors.bending import hessians

    return [[[float(x) for x in row] for row in H.tolist()] for H in hessians(hess)]


def markdown_table(result):
    lines = [f"# Recovery study: {result['design']} {result['mode']} mode, {result['ansatz']}",
             "", f"E_eff (integral of eq:Weff) = {result['E_eff']:.10g}", "",
             "| l | vertices | max strain | max psi | max dist | E_str | E_bend | E_fold | abs(E_bend - E_eff) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in result["levels"]["naive"]:
        lines.append(f"| 2^-{r['level']} | {r['vertices']} | {r['max_strain']:.3e} | {r['max_psi']:.3e} | "
                     f"{r['max_dist']:.3e} | {r['E_str']:.4g} | {r['E_bend']:.8g} | {r['E_fold']:.4g} | "
                     f"{abs(r['E_bend'] - result['E_eff']):.3e} |")
    if result["orders"]["naive"]:
        lines += ["", "fitted orders: " + ", ".join(f"{k} {v:.2f}" for k, v in result["orders"]["naive"].items()
                                                    if v is not None)]
    return "\n".join(lines)


def _write_outputs(out, result):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    (out / "table.json").write_text(json.dumps(result, indent=1))
    (out / "table.md").write_text(markdown_table(result) + "\n")
    rows = result["levels"]["naive"]
    ells = [r["ell"] for r in rows]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for key in ("max_strain", "max_psi", "max_dist", "max_gap"):
        ax.loglog(ells, [r[key] for r in rows], "o-", label=key)
    ax.loglog(ells, [abs(r["E_bend"] - result["E_eff"]) for r in rows], "s--", label="|E_bend - E_eff|")
    ax.set_xlabel("cell size l")
    ax.set_ylabel("value")
    ax.set_title(f"{result['design']} {result['mode']}: naive ansatz")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "orders.png", dpi=120)
    plt.close(fig)


def _write_fold(mode, ell, k, directory):
    from origami_sym.barhinge.construct import assemble, cellwise_points
    from origami_sym.barhinge.fold import write_fold
    from origami_sym.barhinge.recovery import cell_fields, pattern_in_domain
    from origami_sym.kinematics.numeric import NumericMechanism

    pattern, origin = pattern_in_domain(mode, ell)
    fields, _ = cell_fields(mode, pattern, origin)
    y = assemble(pattern, cellwise_points(pattern, NumericMechanism(mode.design), fields))
    d = pathlib.Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    x = pattern.reference()
    x[..., :2] += origin
    write_fold(d / f"reference_{k}.fold", pattern, x, title=f"{mode.design.label} reference, l = 2^-{k}")
    write_fold(d / f"deformed_{k}.fold", pattern, y, title=f"{mode.design.label} deformed, l = 2^-{k}")
