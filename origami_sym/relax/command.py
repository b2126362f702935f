"""``origami-sym relax DESIGN --scene recovery|bend|twist|FILE.toml ...``: parsing and printing only.

Calls :func:`origami_sym.relax.run.run_relax`; ``--json`` prints its result as one object,
otherwise the Markdown table; ``--out DIR`` writes FOLD files, table.md, table.json and plots.
"""

from __future__ import annotations

import json


def add_relax_parser(subparsers):
    p = subparsers.add_parser("relax", help="equilibria of the bar-and-hinge model: clamp, load, relax (Sec. 2.2)")
    p.add_argument("design", metavar="DESIGN", nargs="?", default=None,
                   help="DESIGN (as eval) or FILE.fold; may come from the scene file instead")
    p.add_argument("--scene", default="recovery", metavar="recovery|bend|twist|FILE.toml",
                   help="recovery: relax the recovery sequence inside a clamped one-cell boundary strip; "
                        "bend/twist: clamp/move the sides normal to u0 by --angle; or a TOML scene file")
    p.add_argument("--mode", default="bend", choices=("bend", "twist", "mixed"), help="soft mode of --scene recovery")
    p.add_argument("--angle", type=float, default=0.2, metavar="PHI", help="bend/twist angle in radians")
    p.add_argument("--levels", type=int, nargs="+", default=[3], metavar="K", help="l = 2^-K")
    p.add_argument("--cells", type=int, nargs=2, default=None, metavar=("M", "N"),
                   help="bend/twist: cells of the sheet (default 4/l - 1 each)")
    p.add_argument("--load-steps", type=int, default=None, metavar="N",
                   help="load steps (default: one per 0.05 rad of prescribed rotation)")
    p.add_argument("--fold-convention", choices=("both", "each"), default="both",
                   help="both: fold energy only where beta and gamma exist (eq:foldBarHinge); each: every angle counts")
    p.add_argument("--alpha-s", type=float, default=-3.0, help="stretching exponent, in (-4, -2)")
    p.add_argument("--alpha-f", type=float, default=1.0, help="fold exponent, > 0")
    p.add_argument("--bending-hessian", default=None, metavar="H11,H12,H22")
    p.add_argument("--gtol", type=float, default=1e-10, help="gradient tolerance relative to the initial gradient")
    p.add_argument("--solver", choices=("superlu", "pardiso"), default="superlu",
                   help="sparse direct solver of the Newton steps (pardiso: optional extra origami-sym[pardiso])")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="write reference_<K>.fold, initial_<K>.fold, relaxed_<K>.fold, table.md, table.json, plots")


def cmd_relax(args):
    from origami_sym.relax.report import markdown_table
    from origami_sym.relax.run import run_relax

    hess = None
    if args.bending_hessian:
        from origami_sym.cli import _hessian

        hess = _hessian(args.bending_hessian)
    result = run_relax(args.design, scene=args.scene, mode=args.mode, levels=args.levels, angle=args.angle,
                       alpha_s=args.alpha_s, alpha_f=args.alpha_f, bending_hessian=hess,
                       fold_convention=args.fold_convention, cells=args.cells, load_steps=args.load_steps,
                       gtol=args.gtol, solver=args.solver, out=args.out)
    if args.json:
        for r in result["levels"]:
            r.pop("history", None)
        print(json.dumps(result, indent=1, default=float))
    else:
        print(markdown_table(result))
    return 0


__all__ = ["add_relax_parser", "cmd_relax"]
