"""``origami-sym relax DESIGN --scene recovery|bend|twist|stretch|FILE.toml ...``: equilibria of the
bar-and-hinge model (Sec. 2.2); parsing and printing only over :func:`origami_sym.api.relax`.

``--json`` prints the result as one object, otherwise the Markdown table; ``--out DIR`` writes
FOLD files, table.md, table.json and plots.
"""

from __future__ import annotations

import sys

from origami_sym.cli.common import add_hessian, add_json, print_json


def add_parser(sub):
    p = sub.add_parser("relax", help="equilibria of the bar-and-hinge model: clamp, load, relax (Sec. 2.2)")
    p.add_argument("design", metavar="DESIGN", nargs="?", default=None,
                   help="DESIGN (as eval) or FILE.fold; may come from the scene file instead")
    p.add_argument("--scene", default="recovery", metavar="recovery|bend|twist|stretch|FILE.toml",
                   help="recovery: relax the recovery sequence inside a clamped one-cell boundary strip; "
                        "bend/twist: clamp/move the sides normal to u0 by --angle; stretch: left side clamped, right "
                        "side translated in-plane by --angle x L1 |u0~| along u0 (L1 = M l); or a TOML scene file "
                        "(default: %(default)s)")
    p.add_argument("--mode", default="bend", choices=("bend", "twist", "mixed"),
                   help="soft mode of --scene recovery (default: %(default)s)")
    p.add_argument("--angle", type=float, default=None, metavar="PHI",
                   help="bend/twist angle in radians (default 0.2), stretch: the strain (default 0.02)")
    p.add_argument("--levels", type=int, nargs="+", default=[3], metavar="K", help="l = 2^-K (default: %(default)s)")
    p.add_argument("--cells", type=int, nargs=2, default=None, metavar=("M", "N"),
                   help="bend/twist/stretch: cells of the sheet (default 4/l - 1 each)")
    p.add_argument("--load-steps", type=int, default=None, metavar="N",
                   help="load steps (default: one per 0.05 rad of prescribed rotation)")
    p.add_argument("--max-iter", type=int, default=60, metavar="N",
                   help="Newton iterations per load step (default: %(default)s)")
    p.add_argument("--predictor", choices=("secant", "none"), default="secant",
                   help="start of each load step: secant = previous equilibrium + last converged increment "
                        "(clamps exact), none = previous equilibrium (default: %(default)s)")
    p.add_argument("--fold-convention", choices=("both", "each"), default="both",
                   help="both: fold energy only where beta and gamma exist (eq:foldBarHinge); each: every angle "
                        "counts (default: %(default)s)")
    p.add_argument("--alpha-s", type=float, default=-3.0, help="stretching exponent, in (-4, -2) (default: %(default)s)")
    p.add_argument("--alpha-f", type=float, default=1.0, help="fold exponent, > 0 (default: %(default)s)")
    add_hessian(p)
    p.add_argument("--gtol", type=float, default=1e-10,
                   help="gradient tolerance relative to the initial gradient (default: %(default)s)")
    p.add_argument("--solver", choices=("auto", "cholmod", "cholmod-nd", "superlu-nd", "superlu", "pardiso"),
                   default="auto",
                   help="sparse direct solver of the Newton steps: auto = cholmod (CHOLMOD with AMD, optional extra "
                        "origami-sym[cholmod]) when installed, else superlu-nd (SuperLU, nested dissection); "
                        "cholmod-nd: CHOLMOD with the lattice nested dissection; "
                        "superlu: SuperLU's own MMD order; pardiso: optional extra origami-sym[pardiso] (default: %(default)s)")
    add_json(p)
    p.add_argument("--out", default=None, metavar="DIR",
                   help="write reference_<K>.fold, initial_<K>.fold, relaxed_<K>.fold, table.md, table.json, plots")
    p.set_defaults(run=run)


def run(args) -> int:
    from origami_sym import api
    from origami_sym.equilibrium.report import markdown_table

    result = api.relax(args.design, scene=args.scene, mode=args.mode, levels=args.levels, angle=args.angle,
                       alpha_s=args.alpha_s, alpha_f=args.alpha_f, bending_hessian=args.bending_hessian,
                       fold_convention=args.fold_convention, cells=args.cells, load_steps=args.load_steps,
                       gtol=args.gtol, solver=args.solver, out=args.out,
                       predictor=args.predictor, max_iter=args.max_iter)
    if args.json:
        for r in result["levels"]:
            r.pop("history", None)
        print_json(result)
    else:
        print(markdown_table(result))
    # a level that did not converge is a failed check (exit 1), said on stderr, not only in the table
    failed = [r for r in result["levels"] if not r.get("converged", True)]
    for r in failed:
        print(f"origami-sym relax: l = 2^-{r['level']} did not converge: {r.get('stop_reason', 'stopped')} after "
              f"{r['iterations']} iterations, |g| = {r['grad_norm']:.3g} (asked {args.gtol:g} x {r.get('grad_ref', 0):.3g}); "
              "usual causes: a free zero-stiffness direction (docs/relax/scenes.md, the loose corner) or load steps "
              "too large (--load-steps)", file=sys.stderr)
    return 1 if failed else 0
