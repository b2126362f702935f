"""``origami-sym eval DESIGN --theta ... --quantity ...``: mechanism quantities and tensors at theta."""

from __future__ import annotations

from origami_sym.cli.common import add_design, add_hessian, add_json, design_help, print_json


def add_parser(sub):
    p = sub.add_parser("eval", help="evaluate mechanism quantities and tensors at given theta",
                       description="Mechanism quantities (eq:MechConstruct1) and tensors (Sec. 3-4) at theta.",
                       epilog_factory=_epilog)
    add_design(p)
    p.add_argument("--quantity", "-q", nargs="+", action="extend", default=None, metavar="NAME",
                   help="quantities to evaluate, repeatable (default: t1..t4 u v du dv nu interval)")
    p.add_argument("--theta", "-t", nargs="+", action="extend", default=None, metavar="VALUE",
                   help="theta values, numbers or expressions like pi/12 or -pi/6, repeatable (default: 0)")
    add_json(p)
    p.add_argument("--outside", choices=("error", "nan"), default="error",
                   help="theta outside (theta-, theta+): error, or NaN (null in JSON)")
    add_hessian(p)
    p.set_defaults(run=run)


def _epilog():
    from origami_sym import api

    return "DESIGN syntax:\n" + design_help() + "\n\nQuantities:\n" + api.quantity_help()


def run(args) -> int:
    import numpy as np

    from origami_sym import api
    from origami_sym.errors import IntervalError
    from origami_sym.kinematics.quantities import DEFAULT_EVAL, QUANTITIES

    names = api.check_quantity_names(args.quantity or [*DEFAULT_EVAL, "interval"])
    d = api.design(args.design)
    theta = api.theta_values(args.theta or ["0"])
    numeric = [n for n in names if n != "interval"]
    try:
        values = api.evaluate(d, numeric, theta, outside=args.outside, bending_hessian=args.bending_hessian)
    except IntervalError as exc:  # the library's advice names its keyword; here it is an option
        raise IntervalError(str(exc).replace("pass outside='nan'", "pass --outside nan")) from None
    interval = api.interval(d)
    if args.json:
        out = {"design": api.design_summary(d), "theta": theta.tolist(), "interval": interval.as_dict()}
        if any(QUANTITIES[n].numeric is None for n in numeric):
            out["bending_hessians"] = api.bending_hessians(args.bending_hessian)
        out.update({n: values[n] for n in numeric})
        print_json(out)
        return 0
    print(f"design: {d.label} {d.parameters}")
    print(interval.text())
    for k, th in enumerate(theta):
        print(f"\ntheta = {th:.15g}")
        for name in numeric:
            print(f"  {name:<10} = {np.array2string(values[name][k], precision=15, separator=', ')}")
    return 0
