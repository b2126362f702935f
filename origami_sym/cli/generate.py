"""``origami-sym generate [DESIGN ...]``: NumPy modules (with mpmath twins) into ``generated/``.

    origami-sym generate                      # the bundled designs -> generated/{miura,eggbox,generic}.py
    origami-sym generate "miura(alpha=pi/3)" --name miura60 --quantity K_u0 K_v0
    origami-sym generate --check              # regenerate every module of generated/ in memory;
                                              # exit 1 with a unified diff when one is stale

A DESIGN is a bundled name (miura, eggbox, generic) or the DESIGN syntax of
``origami-sym eval``; without ``--name`` a non-bundled design gets ``<label>_<hash>``.
"""

from __future__ import annotations

import pathlib
import sys

from origami_sym.cli.common import EXIT_FAILED, EXIT_INPUT, add_json, print_json


def add_parser(sub):
    p = sub.add_parser("generate", help="generate NumPy modules (with mpmath twins) of the derived quantities "
                       "into generated/", description=__doc__.split("\n\n", 1)[1])
    p.add_argument("designs", nargs="*", metavar="DESIGN",
                   help="bundled name (miura, eggbox, generic) or DESIGN syntax (default: the bundled designs)")
    p.add_argument("--quantity", "-q", nargs="+", action="extend", default=None, metavar="NAME",
                   help="quantities to emit, repeatable (default: the codegen catalogue's defaults)")
    p.add_argument("--name", default=None, metavar="SLUG",
                   help="module name for a single DESIGN: a Python identifier of at most 64 characters "
                        "(default: <label>_<hash>)")
    p.add_argument("--output-dir", "-o", default=None, metavar="DIR",
                   help="where the modules go (default: the checkout's generated/)")
    p.add_argument("--bending-hessian", default=None, metavar="H11,H12,H22",
                   help="one symmetric positive semidefinite DD Phi_bend(0) for all four panels (default: 1,0,1)")
    p.add_argument("--check", action="store_true",
                   help="regenerate in memory and compare; exit 1 with a diff when anything is stale or unaccounted for")
    p.add_argument("--check-sympy-version", action="store_true",
                   help="with --check: also require the SymPy version recorded in each header to be this one")
    p.add_argument("--stats", action="store_true", help="print sizes, operation counts and timings")
    add_json(p, "what was written or checked")
    p.set_defaults(run=run)


def _stats(module):
    st = module.stats
    return (f"{module.spec.slug}: {st['bytes']} bytes, {st['constants']} constants, {st['intermediates']} "
            f"intermediates, {st['seconds']['total']:.2f} s; operations per theta: {st['operations']}")


def run(args) -> int:
    from origami_sym.errors import OrigamiSymError

    try:
        return _check(args) if args.check else _write(args)
    except ValueError as exc:  # the generator's own argument checks (ModuleSpec, Hessian text)
        if isinstance(exc, OrigamiSymError):
            raise
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT


def _write(args):
    from origami_sym import api

    directory = api.check_output_dir(args.output_dir if args.output_dir else api.default_generated_dir(),
                                     "--output-dir")
    from origami_sym.progress import Progress

    with Progress(len(args.designs) or 3, "generate", quiet=args.json) as bar:
        modules = api.generation_plan(args.designs, args.quantity, args.name, args.bending_hessian,
                                      progress=lambda m: bar.step(m.spec.slug))
    report = []
    for module in modules:
        if args.stats and not args.json:
            print(_stats(module))
        path = api.write_generated(module, directory)
        report.append({"module": module.spec.slug, "path": str(path), "bytes": len(module.source.encode()),
                       "quantities": list(module.spec.quantities)})
        if not args.json:
            print(f"wrote {path} ({len(module.source.encode())} bytes, {len(module.spec.quantities)} quantities)")
    if not args.designs:  # the other generated files ride along with the bundled modules
        for extra in api.extra_generated(directory):
            path = api.write_generated(extra, directory)
            report.append({"module": pathlib.Path(extra.filename).stem, "path": str(path),
                           "bytes": len(extra.source.encode())})
            if not args.json:
                print(f"wrote {path} ({len(extra.source.encode())} bytes)")
    if args.json:
        print_json({"written": report})
    return 0


_MESSAGES = {"no-header": "no generator header: not produced by `origami-sym generate` (or edited)",
             "unexpected": "not a generated module: a generated/ directory holds only modules",
             "missing": "missing"}


def _check(args):
    from origami_sym import api

    directory = pathlib.Path(args.output_dir) if args.output_dir else api.default_generated_dir()
    from origami_sym.progress import Progress

    with Progress(None, "generate --check", quiet=args.json) as bar:
        results = api.check_generated(directory, args.designs, args.quantity, args.name, args.bending_hessian,
                                      compare_sympy_version=args.check_sympy_version,
                                      progress=lambda m: bar.step(m.spec.slug))
    failed = 0
    for r in results:
        if args.stats and not args.json and r.module is not None:
            print(_stats(r.module))
        if r.ok:
            if not args.json:
                print(f"ok    {r.path}")
            continue
        failed += 1
        if args.json:
            continue
        if r.diff:
            sys.stdout.write(r.diff)
        if r.status == "stale":
            print(f"STALE {r.path}")
        else:
            print(f"{r.status.upper()} {r.path} ({_MESSAGES[r.status]})")
    if args.json:
        print_json({"modules": [{"path": str(r.path), "status": r.status} for r in results]})
    if failed:
        print(f"{failed} generated file(s) stale or unaccounted for: run `origami-sym generate` and commit the "
              "result", file=sys.stderr)
        return EXIT_FAILED
    return 0
