"""``origami-sym plate DESIGN --scene bend|twist|stretch|recovery|FILE.toml --mesh N``: the effective
plate under loads (Sec. 5.4 outlook); parsing and printing only over :func:`origami_sym.api.solve_plate`."""

from __future__ import annotations

from origami_sym.cli.common import add_json, print_json


def add_parser(sub):
    p = sub.add_parser("plate", help="solve the effective plate (eq:finalEnergyForm) under a load case")
    p.add_argument("design", metavar="DESIGN")
    p.add_argument("--scene", default="bend", metavar="bend|twist|stretch|recovery|FILE.toml",
                   help="the load case, in the scene vocabulary of `relax` (default: %(default)s)")
    p.add_argument("--angle", type=float, default=None,
                   help="bend / twist angle (radians; default 0.3) or stretch strain (default 0.02)")
    p.add_argument("--mode", choices=("bend", "twist", "mixed"), default="bend",
                   help="--scene recovery: the Appendix C soft mode imposed on the boundary (default: %(default)s)")
    p.add_argument("--mesh", type=int, default=4, metavar="N", help="N x N cells of two triangles (default 4)")
    p.add_argument("--mesh-kind", choices=("parallelogram", "rectangle", "disk"), default="parallelogram",
                   help="parallelogram along (u0, v0), rectangle, or disk (default: %(default)s)")
    p.add_argument("--size", type=float, nargs=2, default=None, metavar=("L1", "L2"),
                   help="domain eta in [0, L1] x [0, L2] in units of u0~, v0~ (default 4 4)")
    p.add_argument("--delta", type=float, default=1e-4, help="metric penalty 1/delta (default 1e-4)")
    p.add_argument("--delta-coupling", type=float, default=None, help="coupling penalty (default: --delta)")
    p.add_argument("--regularization", choices=("plate", "simple"), default="plate",
                   help="plate: eq:finalEnergyForm with the corrected moduli; simple: the anchor's simplified "
                        "regularization (docs/plate/model.md) (default: %(default)s)")
    p.add_argument("--fold-energy-scale", type=float, default=None, metavar="S",
                   help="add S * int W_fold(theta) dA, the folding energy of the uniformly folded cell "
                        "(S = 1: alpha_f = 0; S = l^alpha_f: a bar-and-hinge sheet of cell size l; "
                        "default: the scene file's [model] fold_energy_scale, else 0 = off)")
    p.add_argument("--max-iter", type=int, default=40, metavar="N",
                   help="Newton iterations per load step (default: %(default)s)")
    p.add_argument("--load-steps", type=int, default=None, metavar="N",
                   help="load steps (default: chosen from the load)")
    p.add_argument("--out", default=None, metavar="DIR", help="write DIR/plate.vtu, plate.json, plate.png")
    add_json(p, "the summary")
    p.set_defaults(run=run)




def run(args) -> int:
    from origami_sym import api

    if args.out is not None:
        api.check_output_dir(args.out, "--out")  # before the solve: a bad location loses no work
    res = api.solve_plate(args.design, args.scene, args.mesh, angle=args.angle, mode=args.mode, delta=args.delta,
                          delta_coupling=args.delta_coupling, regularization=args.regularization,
                          mesh_kind=args.mesh_kind, size=args.size, load_steps=args.load_steps,
                          fold_energy_scale=args.fold_energy_scale, max_iter=args.max_iter)
    out = api.plate_summary(res, args.out)
    if args.json:
        print_json(out)
    else:
        e = out["energy"]
        print(f"plate {out['design']} scene {res.scene.kind}: converged {out['converged']} in "
              f"{out['newton_iterations']} Newton iterations, {out['dofs']} dofs")
        print(f"  energy: plate {e['plate']:.6g}, penalty_metric {e['penalty_metric']:.3g}, "
              f"penalty_coupling {e['penalty_coupling']:.3g}, loads {e['loads']:.3g}"
              + (f", fold {e['fold']:.6g}" if out["fold_energy_scale"] > 0 else ""))
        cr = out["constraint_residuals"]
        print(f"  constraint residuals: metric max {cr['metric_max']:.3g}, coupling max {cr['coupling_max']:.3g}")
        if "E_eff" in out:
            print(f"  soft mode E_eff {out['E_eff']:.6g}")
        for f in out.get("files", []):
            print(f"  wrote {f}")
    return 0 if res.converged else 1
