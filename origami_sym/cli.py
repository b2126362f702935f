"""Command line interface: ``origami-sym run | eval | interval``.

Every error the package raises on purpose (bad design, bad expression, theta
outside the interval) is printed as one line ``error: ...`` with exit status 2;
tracebacks are reserved for bugs.
"""

from __future__ import annotations

import argparse
import json
import math
import sys

import mpmath
import numpy as np
import sympy as sp

from origami_sym.errors import OrigamiSymError


def _design_help():
    from origami_sym.designs.parse import DESIGN_SYNTAX_HELP

    return DESIGN_SYNTAX_HELP


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="origami-sym",
        description="Symbolic-numeric derivation engine for parallelogram origami "
        "(Xu, Tobasco, Plucinsky plate theory).",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="DESIGN syntax:\n" + _design_help(),
    )
    sub = parser.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="run a scene (default: the paper's Miura and Eggbox)")
    run.add_argument("scene", nargs="?", default="default", help="scene name (default: %(default)s)")

    ev = sub.add_parser(
        "eval",
        help="evaluate mechanism quantities at given theta",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="DESIGN syntax:\n" + _design_help() + "\n\nQuantities:\n" + _quantity_help(),
    )
    ev.add_argument("design", metavar="DESIGN")
    ev.add_argument("--quantity", "-q", nargs="+", default=None, metavar="NAME",
                    help="quantities to evaluate (default: t1..t4 u v du dv nu interval)")
    ev.add_argument("--theta", "-t", nargs="+", default=["0"], metavar="VALUE",
                    help="theta values, numbers or expressions like pi/12 (default: 0)")
    ev.add_argument("--json", action="store_true", help="print one JSON object")
    ev.add_argument("--outside", choices=("error", "nan"), default="error",
                    help="theta outside (theta-, theta+): error (default) or NaN (null in JSON)")

    ev.add_argument("--bending-hessian", default=None, metavar="H11,H12,H22",
                    help="one symmetric DD Phi_bend(0) for all four panels (default 1,0,1)")

    iv = sub.add_parser("interval", help="the mechanism interval and why each end ends it")
    iv.add_argument("design", metavar="DESIGN")
    iv.add_argument("--json", action="store_true")

    vf = sub.add_parser("verify", help="prove the paper's identities for a design (exit 1 if any fails)")
    vf.add_argument("design", metavar="DESIGN")
    vf.add_argument("--tier", choices=("exact", "sampled", "all"), default="exact")
    vf.add_argument("--json", action="store_true")
    vf.add_argument("--printed", action="store_true",
                    help="also evaluate the paper's printed forms of the errata (expected: false)")

    from origami_sym.surface.cli import add_soft_mode_parser

    add_soft_mode_parser(sub)
    from origami_sym.barhinge.cli import add_recovery_parser
    from origami_sym.codegen.cli import add_generate_parser

    add_generate_parser(sub)

    add_recovery_parser(sub)
    from origami_sym.sweep.command import add_sweep_parser

    add_sweep_parser(sub)

    sh = sub.add_parser("show", help="print the derived closed form of a quantity")
    sh.add_argument("design", metavar="DESIGN")
    sh.add_argument("quantity", metavar="QUANTITY")
    sh.add_argument("--latex", action="store_true", help="LaTeX instead of plain text")
    return parser


def _quantity_help():
    from origami_sym.kinematics.quantities import quantity_help

    return quantity_help()


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        if args.command == "run":
            from origami_sym.scenes import run_scene

            return run_scene(args.scene)
        if args.command == "eval":
            return _cmd_eval(args)
        if args.command == "interval":
            return _cmd_interval(args)
        if args.command == "verify":
            return _cmd_verify(args)
        if args.command == "show":
            return _cmd_show(args)
        if args.command == "generate":
            from origami_sym.codegen.cli import cmd_generate

            return cmd_generate(args)
        if args.command == "recovery":
            from origami_sym.barhinge.cli import cmd_recovery

            return cmd_recovery(args)
        if args.command == "sweep":
            return args.func(args)
        if args.command == "soft-mode":
            from origami_sym.surface.cli import cmd_soft_mode

            return cmd_soft_mode(args)
    except OrigamiSymError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    parser.error(f"unknown command {args.command}")
    return 2


# eval ---------------------------------------------------------------------------
def _theta_values(texts):
    from origami_sym.designs.parse import parse_expression
    from origami_sym.errors import ParseError

    values = []
    for text in texts:
        try:
            expr = parse_expression(text)
        except ParseError as exc:
            raise ParseError(f"theta value '{text}': {exc}") from None
        if not expr.is_number or expr.is_real is False:
            raise ParseError(f"theta value '{text}' is not a real number")
        value = float(sp.N(expr, 30))
        if not math.isfinite(value):
            raise ParseError(f"theta value '{text}' is not finite")
        values.append(value)
    return np.array(values, dtype=float)


def design_summary(design):
    exact = design.exact_strings() if design.exact else None
    if exact is not None and max(len(x) for row in exact for x in row) > 400:
        exact = None  # deeply nested radicals after framing: report the source vertex
    out = {
        "label": design.label,
        "parameters": design.parameters,
        "t_r": design.floats,
        "t_r_exact": exact,
        "exact": design.exact,
    }
    if design.source is not None:
        out["source_vertex_exact"] = [[str(x) for x in t] for t in design.source]
        out["frame"] = "source vertex rotated by to_bravais_frame (u0 along +e1, u0 x v0 along +e3)"
    return out


def evaluate(design, names, theta, outside="error"):
    """{name: array} for the registry quantities at ``theta`` (1-D array)."""
    from origami_sym.kinematics.interval import mechanism_interval
    from origami_sym.kinematics.numeric import NumericMechanism
    from origami_sym.kinematics.quantities import QUANTITIES

    interval = mechanism_interval(design)
    mech = NumericMechanism(design, interval=interval)
    state = mech.state(theta, outside=outside)
    return {name: np.asarray(QUANTITIES[name].numeric(state), dtype=float) for name in names}, interval


def _check_names(names):
    from origami_sym.kinematics.quantities import check_public

    check_public(names)


def _hessian(text):
    from origami_sym.designs.parse import parse_expression
    from origami_sym.errors import ParseError

    if text is None:
        return None
    parts = text.split(",")
    if len(parts) != 3:
        raise ParseError(f"--bending-hessian takes H11,H12,H22 (three comma-separated numbers), got '{text}'")
    values = [parse_expression(p) for p in parts]
    H = sp.Matrix([[values[0], values[1]], [values[1], values[2]]])
    if any(not v.is_real for v in values) or not (H[0, 0] >= 0 and H.det() >= 0):
        raise ParseError(f"--bending-hessian {text} is not a symmetric positive semidefinite 2x2 matrix")
    return tuple(values)


def _cmd_eval(args):
    from origami_sym.designs.parse import parse_design
    from origami_sym.kinematics.quantities import DEFAULT_EVAL, QUANTITIES

    names = list(args.quantity) if args.quantity else [*DEFAULT_EVAL, "interval"]
    _check_names(names)
    design = parse_design(args.design)
    theta = _theta_values(args.theta)
    hessian = _hessian(args.bending_hessian)
    numeric_names = [n for n in names if n != "interval"]
    kin_names = [n for n in numeric_names if QUANTITIES[n].numeric is not None]
    values, interval = evaluate(design, kin_names, theta, outside=args.outside)
    tensor_names = [n for n in numeric_names if QUANTITIES[n].numeric is None]
    if tensor_names:
        values.update(_tensor_values(design, tensor_names, theta, hessian, interval, args.outside))
    if args.json:
        out = {"design": design_summary(design), "theta": theta.tolist(), "interval": interval.as_dict()}
        if tensor_names:
            from origami_sym.tensors.bending import hessians

            out["bending_hessians"] = [[[float(x) for x in row] for row in H.tolist()] for H in hessians(hessian)]
        for name in numeric_names:
            out[name] = _jsonable(values[name])
        print(json.dumps(out, indent=1))
        return 0
    print(f"design: {design.label} {design.parameters}")
    print(_interval_text(interval))
    for k, th in enumerate(theta):
        print(f"\ntheta = {th:.15g}")
        for name in numeric_names:
            print(f"  {name:<10} = {np.array2string(values[name][k], precision=15, separator=', ')}")
    return 0


def _tensor_values(design, names, theta, hessian, interval, outside):
    from origami_sym.kinematics.interval import _rationalized
    from origami_sym.tensors import DerivationGraph
    from origami_sym.tensors.evaluate import node_array

    inside = np.array([interval.contains(t) for t in theta])
    if outside != "nan" and not inside.all():
        interval.check(theta[~inside][0])
    graph = DerivationGraph(_rationalized(design), hessians=hessian)
    out = {}
    for name in names:
        # evaluate inside only: past an end the radicals may be complex (the branch is lost)
        part = np.array(node_array(graph, name, theta[inside]), dtype=float) if inside.any() else None
        shape = (len(theta),) + (part.shape[1:] if part is not None else
                                 np.array(node_array(graph, name, [0.0])).shape[1:])
        val = np.full(shape, np.nan)
        if part is not None:
            val[inside] = part
        out[name] = val
    return out


def _jsonable(array):
    arr = np.asarray(array, dtype=float)
    return [None if not math.isfinite(x) else x for x in arr.ravel().tolist()] if arr.ndim == 1 else \
        [_jsonable(a) for a in arr]


def _interval_text(interval):
    lines = []
    for name, end in (("theta-", interval.minus), ("theta+", interval.plus)):
        exact = f" = {end.exact}" if end.exact is not None else ""
        lines.append(f"{name} = {mpmath.nstr(end.theta, 30)}{exact}")
        for reason in end.reasons:
            lines.append(f"    ends because {reason}")
    return "\n".join(lines)


def _cmd_interval(args):
    from origami_sym.designs.parse import parse_design
    from origami_sym.kinematics.interval import mechanism_interval

    design = parse_design(args.design)
    interval = mechanism_interval(design)
    if args.json:
        print(json.dumps({"design": design_summary(design), "interval": interval.as_dict()}, indent=1))
    else:
        print(_interval_text(interval))
    return 0


def _cmd_verify(args):
    from origami_sym.designs.parse import parse_design
    from origami_sym.identities import verify

    design = parse_design(args.design)
    results = verify(design, tier=args.tier)
    printed = verify(design, tier=args.tier, use_printed=True) if args.printed else []
    if args.json:
        print(json.dumps({"design": design_summary(design), "results": [r.as_dict() for r in results],
                          "printed_forms": [r.as_dict() for r in printed]}, indent=1))
    else:
        print(f"design: {design.label} {design.parameters}")
        print(f"{'identity':<28} {'label':<34} {'tier':<8} {'status':<7} {'time':>8}")
        for r in results:
            print(f"{r.key:<28} {r.label[:34]:<34} {r.tier:<8} {r.status:<7} {r.seconds:8.3f}s")
            if r.status != "proved":
                print(f"    {r.detail}")
        for r in printed:
            print(f"printed form of {r.erratum} ({r.key}, {r.tier}): {r.status}"
                  + ("  (the paper's formula as printed is wrong)" if r.status == "false" else ""))
        total = sum(r.seconds for r in results)
        n_ok = sum(r.status == "proved" for r in results)
        n_na = sum(r.status == "n/a" for r in results)
        print(f"{n_ok}/{len(results) - n_na} proved in {total:.2f} s" + (f" ({n_na} not applicable)" if n_na else ""))
    return 0 if all(r.status in ("proved", "n/a") for r in results) else 1


def _cmd_show(args):
    from origami_sym.designs.parse import parse_design
    from origami_sym.kinematics.interval import _rationalized
    from origami_sym.kinematics.quantities import QUANTITIES
    from origami_sym.tensors import DerivationGraph
    from origami_sym.tensors.display import closed_form

    _check_names([args.quantity])
    design = parse_design(args.design)
    graph = DerivationGraph(_rationalized(design))
    expr, radicals = closed_form(graph, args.quantity)
    fmt = sp.latex if args.latex else sp.sstr
    print(f"{args.quantity} = {fmt(expr)}")
    for symbol, definition in radicals:
        print(f"  where {fmt(symbol)} = {fmt(definition)}")
    print("  with s = tan(theta/2)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
