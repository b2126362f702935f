"""``origami-sym generate`` (wired into origami_sym.cli) and ``python -m origami_sym.codegen``.

    origami-sym generate                      # the bundled designs -> generated/{miura,eggbox,generic}.py
    origami-sym generate "miura(alpha=pi/3)" --name miura60 --quantity K_u0 K_v0
    origami-sym generate --check              # regenerate every module of generated/ in memory;
                                              # exit 1 with a unified diff when one is stale

A DESIGN is a bundled name (miura, eggbox, generic) or the DESIGN syntax of
``origami-sym eval``; without ``--name`` a non-bundled design gets ``<label>_<hash>``.
"""

from __future__ import annotations

import argparse
import pathlib
import sys


def default_output_dir() -> pathlib.Path:
    """The checkout's ``generated/`` (next to pyproject.toml), else ./generated."""
    from origami_sym.codegen.loader import repo_generated_dir

    repo = repo_generated_dir()
    if (repo.parent / "pyproject.toml").is_file():
        return repo
    return pathlib.Path.cwd() / "generated"


def add_generate_parser(subparsers):
    """Add the ``generate`` sub-command to an argparse subparsers object."""
    from origami_sym.codegen.quantities import DEFAULT_QUANTITIES

    p = subparsers.add_parser(
        "generate",
        help="generate NumPy modules (with mpmath twins) of the derived quantities into generated/",
        description=__doc__.split("\n\n", 1)[1] if __doc__ else None,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _arguments(p, DEFAULT_QUANTITIES)
    p.set_defaults(func=cmd_generate)
    return p


def _arguments(p, defaults):
    p.add_argument("designs", nargs="*", metavar="DESIGN",
                   help="bundled name (miura, eggbox, generic) or DESIGN syntax (default: the bundled designs)")
    p.add_argument("--quantity", "-q", nargs="+", default=None, metavar="NAME",
                   help=f"quantities to emit (default: {' '.join(defaults)})")
    p.add_argument("--name", default=None, metavar="SLUG", help="module name for a single DESIGN")
    p.add_argument("--output-dir", "-o", default=None, metavar="DIR",
                   help="where the modules go (default: the checkout's generated/)")
    p.add_argument("--bending-hessian", default=None, metavar="H11,H12,H22",
                   help="one DD Phi_bend(0) for all four panels (default 1,0,1)")
    p.add_argument("--check", action="store_true",
                   help="regenerate in memory and compare; exit 1 with a diff when anything is stale")
    p.add_argument("--stats", action="store_true", help="print sizes, operation counts and timings")


def _specs(args):
    from origami_sym.codegen.generator import BUNDLED, ModuleSpec, input_hash
    from origami_sym.codegen.quantities import DEFAULT_QUANTITIES
    from origami_sym.designs.parse import parse_design

    quantities = tuple(args.quantity) if args.quantity else DEFAULT_QUANTITIES
    if args.name is not None and len(args.designs) != 1:
        raise ValueError("--name needs exactly one DESIGN")
    out = []
    for text in args.designs or list(BUNDLED):
        if text in BUNDLED:
            spec = ModuleSpec(args.name or text, BUNDLED[text][0], quantities, args.bending_hessian)
            out.append((spec, None))
            continue
        design = parse_design(text)
        slug = args.name
        if slug is None:
            probe = ModuleSpec("probe", text, quantities, args.bending_hessian)
            slug = f"{design.label}_{input_hash(probe, design)[:10]}"
        out.append((ModuleSpec(slug, text, quantities, args.bending_hessian), design))
    return out


def _check_all_specs(directory):
    """Every module of ``directory`` with a generator header, plus the bundled ones."""
    from origami_sym.codegen.generator import bundled_specs, read_header, spec_from_header

    specs = {}
    if directory.is_dir():
        for path in sorted(directory.glob("*.py")):
            header = read_header(path)
            if "design" in header:
                specs[path.stem] = spec_from_header(header)
    for spec in bundled_specs():
        specs.setdefault(spec.slug, spec)
    return [(specs[k], None) for k in sorted(specs)]


def cmd_generate(args) -> int:
    from origami_sym.codegen import generator
    from origami_sym.errors import OrigamiSymError

    directory = pathlib.Path(args.output_dir) if args.output_dir else default_output_dir()
    try:
        if args.check and not args.designs:
            todo = _check_all_specs(directory)
        else:
            todo = _specs(args)
        stale = 0
        for spec, design in todo:
            module = generator.generate(spec, design)
            if args.stats:
                st = module.stats
                print(f"{spec.slug}: {st['bytes']} bytes, {st['constants']} constants, {st['intermediates']} "
                      f"intermediates, {st['seconds']['total']:.2f} s; operations per theta: {st['operations']}")
            if args.check:
                d = generator.diff(module, directory)
                if d:
                    stale += 1
                    sys.stdout.write(d)
                    print(f"STALE {directory / module.filename}")
                else:
                    print(f"ok    {directory / module.filename}")
            else:
                path = generator.write(module, directory)
                print(f"wrote {path} ({len(module.source.encode())} bytes, {len(spec.quantities)} quantities)")
        if not args.designs:  # the parametric family modules go with the bundled ones
            from origami_sym.codegen import parametric

            if args.check:
                for path, d in parametric.check_parametric(directory):
                    stale += bool(d)
                    sys.stdout.write(d)
                    print(f"{'STALE' if d else 'ok   '} {path}")
            else:
                for path in parametric.write_all(directory):
                    print(f"wrote {path}")
        if args.check and stale:
            print(f"{stale} generated module(s) stale: run `origami-sym generate` (or python -m origami_sym.codegen)"
                  " and commit the result", file=sys.stderr)
            return 1
        return 0
    except (OrigamiSymError, ValueError, FileNotFoundError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


def main(argv=None) -> int:
    from origami_sym.codegen.quantities import DEFAULT_QUANTITIES

    parser = argparse.ArgumentParser(prog="python -m origami_sym.codegen", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    _arguments(parser, DEFAULT_QUANTITIES)
    return cmd_generate(parser.parse_args(argv))


__all__ = ["add_generate_parser", "cmd_generate", "default_output_dir", "main"]
