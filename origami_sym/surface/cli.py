"""``origami-sym soft-mode DESIGN --kind bend|twist|mixed ... --out DIR``.

Wire into origami_sym/cli.py with ``add_soft_mode_parser(sub)`` and dispatch
``args.command == "soft-mode"`` to ``cmd_soft_mode(args)``.
"""

from __future__ import annotations

import json


def _floats(text, n, what):
    from origami_sym.designs.parse import parse_expression
    from origami_sym.surface.modes import SoftModeError

    parts = [p for p in text.split(",") if p.strip()]
    if len(parts) != n:
        raise SoftModeError(f"{what} takes {n} comma-separated numbers, got '{text}'")
    import sympy as sp

    return [float(sp.N(parse_expression(p), 20)) for p in parts]


def add_soft_mode_parser(subparsers):
    sm = subparsers.add_parser(
        "soft-mode", help="compute a 1D soft mode (Appendix C), its surface, checks and energy")
    sm.add_argument("design", metavar="DESIGN")
    sm.add_argument("--kind", choices=("bend", "twist", "mixed"), default="bend")
    sm.add_argument("--out", required=True, metavar="DIR", help="writes DIR/mode.png, mode.svg, mode.npz, checks.json")
    sm.add_argument("--direction", default="v", metavar="u|v|S1,S2",
                    help="s~: 'v' = v0~^r (default, as in the paper), 'u' = u0~^r, or two numbers")
    sm.add_argument("--theta0", type=str, default=None, help="theta at s = 0 (default: preset)")
    sm.add_argument("--zeta0", type=str, default=None, help="d theta/ds at s = 0")
    sm.add_argument("--kappa0", type=str, default=None, help="kappa at s = 0")
    sm.add_argument("--tau0", type=str, default=None, help="tau at s = 0")
    sm.add_argument("--domain", default=None, metavar="KIND:A,B,C,D",
                    help="parallelogram:eta1a,eta1b,eta2a,eta2b (lattice coordinates) or rectangle:x1a,x1b,x2a,x2b")
    sm.add_argument("--n", type=int, nargs=2, default=(41, 41), metavar=("N1", "N2"), help="grid points")
    sm.add_argument("--rtol", type=float, default=1e-12, help="ODE rtol (default 1e-12)")
    sm.add_argument("--reduced", action="store_true", help="use eq:tauKappaAnalytical/eq:finalODE (u.v = 0 only)")
    sm.add_argument("--bending-hessian", default=None, metavar="H11,H12,H22",
                    help="one symmetric DD Phi_bend(0) for all four panels (default 1,0,1)")
    sm.add_argument("--no-figure", action="store_true")
    return sm


def cmd_soft_mode(args):
    from origami_sym.cli import _hessian
    from origami_sym.designs.parse import parse_design
    from origami_sym.surface.output import write_mode

    design = parse_design(args.design)
    num = lambda t: None if t is None else _floats(t, 1, "value")[0]  # noqa: E731
    direction = args.direction if args.direction in ("u", "v") else _floats(args.direction, 2, "--direction")
    domain = None
    if args.domain:
        kind, _, rest = args.domain.partition(":")
        vals = _floats(rest, 4, "--domain")
        domain = (kind, vals[:2], vals[2:])
    hess = _hessian(args.bending_hessian)
    mode, checks = write_mode(design, args.kind, args.out, n=tuple(args.n), hessians=hess, figure=not args.no_figure,
                              direction=direction, theta0=num(args.theta0), zeta0=num(args.zeta0),
                              kappa0=num(args.kappa0), tau0=num(args.tau0), domain=domain, rtol=args.rtol,
                              reduced=args.reduced)
    e = checks["energy"]
    print(f"soft mode ({args.kind}) of {checks['design']['label']}: theta in "
          f"[{checks['surface_theory']['theta_min']:.6g}, {checks['surface_theory']['theta_max']:.6g}], "
          f"energy {e['E']:.12g} (+- {e['quadrature_error_estimate']:.1e})")
    print(f"checks: {'all passed' if checks['all_passed'] else 'FAILED'}; wrote {args.out}/mode.npz, checks.json"
          + (", mode.png, mode.svg" if not args.no_figure else ""))
    failed = [k for k, v in checks["verdict"].items() if not v["pass"]]
    if failed:
        print("failed: " + json.dumps(failed))
        return 1
    return 0


__all__ = ["add_soft_mode_parser", "cmd_soft_mode"]
