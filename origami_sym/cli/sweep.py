"""``origami-sym sweep``: argument parsing and printing only (the work is :func:`origami_sym.api.sweep`).

    origami-sym sweep "miura(l=1, w=W, alpha=A, fold=F)" --param A=1.2:2.0:64 --param F=0.1:1.2:64 \\
        --param W=1 --theta-fraction 0.5 --out atlas/miura
    origami-sym sweep "eggbox(alpha=A, fold=F)" --param A=1.2:2.8 --param F=0.1:1.5 --samples 2000 --seed 7
    origami-sym sweep "miura(alpha=A)" --param A=1.6,2.0 --theta 0.1 0.3 --quantity norm_u K_u0 --json

Writes DIR/table.parquet (one row per design and theta: the free parameters by name, theta,
theta_fraction, valid, reason, theta_minus, theta_plus, theta_minus_error, theta_plus_error
(error bounds of the ends), inside, euclidean, signature, design, nu, gauss_sign_bend,
gauss_sign_twist, b_1..b_4, K_u0_eig_min/max, K_v0_eig_min/max, each
--quantity by its eval name, error; verify / soft_mode_energy / soft_mode_checks when asked),
DIR/atlas.png/.svg (two or more free parameters), DIR/summary.json, DIR/chunks/ (per-chunk
results, for --resume).
"""

from __future__ import annotations

import argparse
import sys

from origami_sym.cli.common import EXIT_INPUT, add_json, print_json


def add_parser(sub):
    p = sub.add_parser("sweep", help="sweep a preset family over its free parameters (table + atlas)",
                              description=__doc__.split("\n\n", 1)[1],
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("family", metavar="FAMILY", help='e.g. "miura(l=1, w=W, alpha=A, fold=F)"')
    p.add_argument("--param", action="append", default=[], metavar="NAME=SPEC",
                   help="NAME=LO:HI:N (grid), NAME=V1,V2,.. or NAME=V; with --samples, NAME=LO:HI is a range; repeat "
                        "for each free parameter (default: none)")
    p.add_argument("--samples", type=int, default=None, metavar="N", help="N seeded random points instead of a grid")
    p.add_argument("--seed", type=int, default=0, help="seed of --samples (default: %(default)s)")
    p.add_argument("--theta", nargs="+", type=float, default=None, metavar="T", help="absolute theta values")
    p.add_argument("--theta-fraction", nargs="+", type=float, default=[], metavar="F",
                   help="theta = theta- + F (theta+ - theta-) (default: %(default)s)")
    p.add_argument("--quantity", "-q", nargs="+", default=[], metavar="NAME",
                   help="extra columns (eval names) (default: none)")
    p.add_argument("--verify", action="store_true", help="the exact identity tier per design (slow)")
    p.add_argument("--soft-mode", default=None, choices=("bend", "twist", "mixed"),
                   help="energy and checks of the standard soft mode of this kind per design (slow)")
    p.add_argument("--out", "-o", default="sweep_out", metavar="DIR",
                   help="table.parquet, atlas figures, summary.json and chunks/ go here (default: %(default)s)")
    p.add_argument("--workers", type=int, default=None, help="LocalCluster workers (default: one per core; 0: serial)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS", help="an existing Dask scheduler")
    p.add_argument("--chunk-size", type=int, default=256, help="designs per chunk (default 256)")
    p.add_argument("--resume", action="store_true", help="continue the sweep in DIR, skipping completed chunks")
    p.add_argument("--no-figures", action="store_true", help="skip the atlas figures")
    p.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    add_json(p, "the summary")
    p.set_defaults(run=run)



def run(args) -> int:
    from origami_sym import api
    from origami_sym.errors import OrigamiSymError

    try:
        result = api.sweep(args.family, args.param, theta=args.theta, theta_fraction=args.theta_fraction,
                       quantities=args.quantity, out=args.out, samples=args.samples, seed=args.seed,
                       workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                       chunk_size=args.chunk_size, verify=args.verify, soft_mode=args.soft_mode,
                       figures=not args.no_figures, progress=not args.no_progress)
    except ValueError as exc:  # the family parser's own checks; OrigamiSymError reaches main()
        if isinstance(exc, OrigamiSymError):
            raise
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    s = result.summary
    if args.json:
        print_json(s)
        return 0
    print(f"{s['designs']} designs, {s['valid']} valid, {s['rows']} rows in {s['seconds']['total']:.2f} s "
          f"({s['chunks_resumed']} of {s['chunks']} chunks resumed)")
    for reason, count in s["invalid_by_reason"].items():
        print(f"  invalid: {count:6d}  {reason}")
    if s["failed_designs"]:
        print(f"  failed designs: {s['failed_designs']} (see the error column)")
    print(f"table: {s['table']}")
    for f in s["figures"]:
        print(f"figure: {f}")
    return 0
