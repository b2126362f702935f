"""``origami-sym recovery DESIGN --kind bend|twist|mixed --levels K1 K2 ...``.

Builds the origami deformations of Sec. 4.2 from a 1D soft mode for l = 2^-K, with the
auxiliary fields of eq:theAuxPDE0 (corrected ansatz) and without them (naive), and reports
the Theorem 2.1 quantities per level with fitted orders (Markdown, or ``--json``; ``--out``
also writes table.md, table.json and the log-log plot orders.png).
"""

from __future__ import annotations

import json


def add_recovery_parser(subparsers):
    p = subparsers.add_parser("recovery", help="origami deformations from a soft mode: Theorem 2.1 numerically")
    p.add_argument("design", metavar="DESIGN")
    p.add_argument("--kind", "--mode", dest="kind", choices=("bend", "twist", "mixed"), default="bend",
                   help="soft mode (as soft-mode)")
    p.add_argument("--levels", type=int, nargs="+", default=[3, 4, 5, 6], metavar="K", help="l = 2^-K")
    p.add_argument("--ansatz", choices=("both", "corrected", "naive"), default="both",
                   help="corrected: with omega, xi, d of eq:theAuxPDE0/eq:dSolve; naive: omega = xi = d = 0")
    p.add_argument("--auxiliary", choices=("1d", "grid"), default="1d",
                   help="solver of eq:theAuxPDE0: the 1D ODE along s (default) or the 2D Chebyshev grid solver")
    p.add_argument("--grid-n", type=int, default=17, metavar="N", help="grid solver: N x N Chebyshev points")
    p.add_argument("--alpha-s", type=float, default=-3.0, help="stretching exponent, in (-4, -2)")
    p.add_argument("--alpha-f", type=float, default=1.0, help="fold exponent, > 0")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--out", default=None, metavar="DIR", help="write table.md, table.json and orders.png")
    p.add_argument("--fold-dir", default=None, metavar="DIR",
                   help="write reference_<K>.fold and deformed_<K>.fold (first ansatz) for each level")
    p.add_argument("--bending-hessian", default=None, metavar="H11,H12,H22")


def cmd_recovery(args):
    import numpy as np

    from origami_sym.barhinge.energy import BarHingeModel
    from origami_sym.barhinge.study import convergence_study, markdown_table, write_outputs
    from origami_sym.designs.parse import parse_design
    from origami_sym.surface.output import compute_mode
    from origami_sym.tensors.bending import hessians

    design = parse_design(args.design)
    hess = None
    if args.bending_hessian:
        from origami_sym.cli import _hessian

        hess = _hessian(args.bending_hessian)
    model = BarHingeModel(alpha_s=args.alpha_s, alpha_f=args.alpha_f,
                          bending_hessians=np.stack([np.array(H.tolist(), dtype=float) for H in hessians(hess)]))
    mode = compute_mode(design, args.kind, n=(21, 21), hessians=hess)
    ansatzes = ("corrected", "naive") if args.ansatz == "both" else (args.ansatz,)
    auxiliary = None
    if args.auxiliary == "grid" and "corrected" in ansatzes:
        from origami_sym.barhinge.auxiliary_grid import AuxiliaryGrid

        auxiliary = AuxiliaryGrid.from_mode(mode, n=(args.grid_n, args.grid_n))
    result = convergence_study(mode, args.levels, model, ansatzes=ansatzes, fold_dir=args.fold_dir,
                               auxiliary=auxiliary)
    if args.out:
        write_outputs(args.out, result)
    print(json.dumps(result, indent=1) if args.json else markdown_table(result))
    return 0
