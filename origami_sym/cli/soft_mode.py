"""``origami-sym soft-mode DESIGN --kind bend|twist|mixed --out DIR``: a 1D soft mode (Appendix C)."""

from __future__ import annotations

from origami_sym.cli.common import EXIT_FAILED, add_design, add_hessian, add_json, note, print_json


def add_parser(sub):
    p = sub.add_parser("soft-mode", help="compute a 1D soft mode (Appendix C), its surface, checks and energy")
    add_design(p)
    p.add_argument("--kind", "--mode", dest="kind", choices=("bend", "twist", "mixed"), default="bend",
                   help="which mode of Fig. 9")
    p.add_argument("--out", required=True, metavar="DIR",
                   help="writes DIR/mode.png, mode.svg, mode.npz, checks.json (staged, moved into place at the end)")
    p.add_argument("--direction", default="v", metavar="u|v|S1,S2",
                   help="s~: 'v' = v0~^r (default, as in the paper), 'u' = u0~^r, or two numbers")
    p.add_argument("--theta0", default=None, metavar="VALUE", help="theta at s = 0 (default: the kind's preset)")
    p.add_argument("--zeta0", default=None, metavar="VALUE", help="d theta/ds at s = 0 (default: preset)")
    p.add_argument("--kappa0", default=None, metavar="VALUE", help="kappa at s = 0 (default: preset)")
    p.add_argument("--tau0", default=None, metavar="VALUE", help="tau at s = 0 (default: preset)")
    p.add_argument("--domain", default=None, metavar="KIND:A,B,C,D",
                   help="parallelogram:eta1a,eta1b,eta2a,eta2b (lattice coordinates) or rectangle:x1a,x1b,x2a,x2b "
                        "(default: the preset's parallelogram)")
    p.add_argument("--n", type=int, nargs=2, default=(41, 41), metavar=("N1", "N2"),
                   help="grid points per direction, each >= 3")
    p.add_argument("--rtol", type=float, default=1e-12, help="ODE relative tolerance, in [1e-14, 1e-2]")
    p.add_argument("--reduced", action="store_true", help="use eq:tauKappaAnalytical/eq:finalODE (u.v = 0 only)")
    add_hessian(p)
    p.add_argument("--no-figure", action="store_true", help="skip mode.png and mode.svg")
    add_json(p, "the checks (as checks.json)")
    p.set_defaults(run=run)


def run(args) -> int:
    from origami_sym import api

    # every option first (cheap), then the design, then the work: a bad option loses no time
    api.check_output_dir(args.out, "--out")
    options = dict(n=args.n, bending_hessian=args.bending_hessian, direction=args.direction, theta0=args.theta0,
                   zeta0=args.zeta0, kappa0=args.kappa0, tau0=args.tau0, domain=args.domain, rtol=args.rtol,
                   reduced=args.reduced)
    api.soft_mode_options(args.kind, **options)
    d = api.design(args.design)
    mode = api.soft_mode(d, args.kind, **options)
    checks, replaced = api.write_soft_mode(mode, args.out, figure=not args.no_figure)
    failed = [k for k, v in checks["verdict"].items() if not v["pass"]]
    if args.json:
        print_json(checks)
        return EXIT_FAILED if failed else 0
    e = checks["energy"]
    print(f"soft mode ({args.kind}) of {checks['design']['label']}: theta in "
          f"[{checks['surface_theory']['theta_min']:.6g}, {checks['surface_theory']['theta_max']:.6g}], "
          f"energy {e['E']:.12g} (+- {e['quadrature_error_estimate']:.1e})")
    print(f"checks: {'all passed' if checks['all_passed'] else 'FAILED'}; wrote {args.out}/mode.npz, checks.json"
          + (", mode.png, mode.svg" if not args.no_figure else ""))
    if replaced:
        note(f"note: {replaced}")
    if failed:
        import json

        print("failed: " + json.dumps(failed))
        return EXIT_FAILED
    return 0
