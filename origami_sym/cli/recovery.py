"""``origami-sym recovery DESIGN --kind bend|twist|mixed --levels K1 K2 ...``.

Builds the origami deformations of Sec. 4.2 from a 1D soft mode for l = 2^-K, with the
auxiliary fields of eq:theAuxPDE0 (corrected ansatz) and without them (naive), and reports
the Theorem 2.1 quantities per level with fitted orders (Markdown, or ``--json``; ``--out``
also writes table.md, table.json and the log-log plot orders.png).
"""

from __future__ import annotations

from origami_sym.cli.common import add_design, add_hessian, add_json, note, print_json


def add_parser(sub):
    p = sub.add_parser("recovery", help="origami deformations from a soft mode: Theorem 2.1 numerically",
                       description=__doc__.split("\n\n", 1)[1])
    add_design(p)
    p.add_argument("--kind", "--mode", dest="kind", choices=("bend", "twist", "mixed"), default="bend",
                   help="soft mode (as soft-mode)")
    p.add_argument("--levels", type=int, nargs="+", action="extend", default=None, metavar="K",
                   help="l = 2^-K, distinct, repeatable; levels whose memory estimate exceeds the available "
                        "memory are refused up front (default: 3 4 5 6)")
    p.add_argument("--ansatz", choices=("both", "corrected", "naive"), default="both",
                   help="corrected: with omega, xi, d of eq:theAuxPDE0/eq:dSolve; naive: omega = xi = d = 0")
    p.add_argument("--auxiliary", choices=("1d", "grid"), default="1d",
                   help="solver of eq:theAuxPDE0: the 1D ODE along s or the 2D Chebyshev grid solver")
    p.add_argument("--grid-n", type=int, default=17, metavar="N", help="grid solver: N x N Chebyshev points, 3..257")
    p.add_argument("--alpha-s", type=float, default=-3.0, help="stretching exponent, in (-4, -2)")
    p.add_argument("--alpha-f", type=float, default=1.0, help="fold exponent, > 0")
    add_json(p)
    p.add_argument("--out", default=None, metavar="DIR",
                   help="write table.md and table.json (after each level) and orders.png (default: none)")
    p.add_argument("--fold-dir", default=None, metavar="DIR",
                   help="write reference_<K>.fold and deformed_<K>.fold (first ansatz) for each level (default: none)")
    add_hessian(p)
    p.set_defaults(run=run)


def _progress(args):
    """One line per level on stderr, only for a person watching (a TTY) and never with --json."""
    import sys
    import time

    if args.json or not sys.stderr.isatty():
        return None
    start = time.perf_counter()

    def report(row):
        note(f"level {row['level']} done: {row['vertices']:,} vertices, {time.perf_counter() - start:.1f} s")

    return report


def run(args) -> int:
    from origami_sym import api
    from origami_sym.recovery.study import markdown_table

    options = dict(ansatz=args.ansatz, auxiliary=args.auxiliary, grid_n=args.grid_n, alpha_s=args.alpha_s,
                   alpha_f=args.alpha_f, bending_hessian=args.bending_hessian, out=args.out, fold_dir=args.fold_dir)
    levels = args.levels or [3, 4, 5, 6]
    api.recovery_options(levels, **options)  # before the design and the mode: a bad option loses no time
    result = api.recovery_study(api.design(args.design), levels, kind=args.kind, progress=_progress(args), **options)
    output = result.pop("output", None)
    if args.json:
        print_json(result)
        return 0
    print(markdown_table(result))
    if output and (output["replaced"] or output["removed"]):
        note(f"note: replaced {', '.join(output['replaced'] + output['removed'])} in {output['directory']}")
    return 0
