"""Speed of the bar-and-hinge equilibrium solver (issue 12, item 8).

    PYTHONPATH=. python3 benchmarks/relax_throughput.py --levels 3 4 5 --out benchmarks/RELAX.md

1. Kernel rates: generated panel kernel (energy + gradient + 12x12 Hessian) and hinge kernel
   (angle + gradient + 15x15 Hessian), elements/s, on the l = 2^-5 Miura pattern.
2. Assembly rate: ``System.derivatives`` (kernels + fold chain rule + CSR bincount), panels/s.
3. Newton time to solution and peak resident memory (each level in its own subprocess, so
   ru_maxrss is that solve's peak) for the item-5 problem: Miura bend recovery sequence, one-cell
   boundary strip clamped, interior relaxed; and, in the same subprocess, the baseline users
   would write - ``scipy.optimize.minimize(method="L-BFGS-B", jac=True)`` on the same energy and
   gradient (first-order kernels) - to the same gradient norm Newton reached, or until a time cap.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _setup(level):
    from origami_sym.barhinge.energy import BarHingeModel
    from origami_sym.designs.parse import parse_design
    from origami_sym.equilibrium.assembly import System
    from origami_sym.equilibrium.boundary import strip
    from origami_sym.recovery.sequence import recover
    from origami_sym.surface.presets import compute_mode

    mode = compute_mode(parse_design("miura()"), "bend", n=(21, 21))
    row = recover(mode, 2.0 ** -level, model=BarHingeModel(), ansatz="corrected", keep=True)
    a = row["arrays"]
    system = System(a["pattern"], BarHingeModel(), clamped=strip(a["pattern"], 1))
    return system, a["y"]


def kernel_rates(level, repeat=3):
    from origami_sym.barhinge import kernels

    system, y = _setup(level)
    Y = y.reshape(-1, 3)[system.panel_vertices]
    H = y.reshape(-1, 3)[system.hinge_vertices]
    out = {}
    params = (system.inv_lengths, system.ws, system.wb, system.Hs, system.Hb)
    for name, fn, n in (("panel kernel", lambda: kernels.panel(Y, *params, check=False), len(Y)),
                        ("hinge kernel", lambda: kernels.hinge(H, check=False), len(H)),
                        ("panel first-order kernel", lambda: kernels.panel_grad(Y, *params, check=False), len(Y)),
                        ("assembly (System.derivatives)", lambda: system.derivatives(y), len(Y))):
        best = np.inf
        for _ in range(repeat):
            t = time.perf_counter()
            fn()
            best = min(best, time.perf_counter() - t)
        out[name] = {"elements": n, "seconds": best, "per_second": n / best}
    return out


def solve(level, lbfgs_cap):
    """Newton and the L-BFGS-B baseline on one level; prints one JSON line."""
    import scipy.optimize as so

    from origami_sym.equilibrium.newton import newton

    t0 = time.perf_counter()
    system, y0 = _setup(level)
    t_setup = time.perf_counter() - t0
    y, rep = newton(system, y0)
    rss_newton = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    target = rep.grad_norm if rep.converged else None
    result = {"level": level, "vertices": system.n_vertices, "free_dofs": system.n_free, "nnz": system.nnz,
              "setup_seconds": t_setup, "newton": {"seconds": rep.seconds, "iterations": rep.iterations,
                                                   "grad_norm": rep.grad_norm, "grad_ref": rep.grad_ref,
                                                   "converged": rep.converged, "solver": rep.solver,
                                                   "energy": float(sum(rep.energies)),
                                                   "peak_rss_MiB": rss_newton}}
    free = system.free
    x_full = y0.reshape(-1).copy()
    evals = {"n": 0}

    last = {}

    def fun(z):
        x_full[free] = z
        E, g = system.gradient(x_full.reshape(system.x.shape))
        evals["n"] += 1
        last.update(z=z.copy(), E=E, g=g[free])
        return E, g[free]

    class Stop(Exception):
        pass

    t = time.perf_counter()
    state = {"gn": np.inf, "E": np.inf}

    def cb(xk):
        # the accepted iterate is the last evaluated point: reuse it (no extra evaluation)
        E, g = (last["E"], last["g"]) if "z" in last and np.array_equal(xk, last["z"]) else fun(xk)
        state["gn"], state["E"] = float(np.linalg.norm(g)), E
        if (target is not None and state["gn"] <= target * 1.0000001) or time.perf_counter() - t > lbfgs_cap:
            raise Stop

    try:
        res = so.minimize(fun, y0.reshape(-1)[free], jac=True, method="L-BFGS-B", callback=cb,
                          options={"maxiter": 10 ** 7, "maxfun": 10 ** 7, "ftol": 0.0, "gtol": 0.0, "maxcor": 20})
        status = res.message
    except Stop:
        status = "stopped by callback"
    dt = time.perf_counter() - t
    result["lbfgs"] = {"seconds": dt, "evaluations": evals["n"], "grad_norm": state["gn"], "energy": state["E"],
                       "reached_newton_tolerance": bool(target is not None and state["gn"] <= target * 1.0000001),
                       "time_cap_seconds": lbfgs_cap, "status": str(status),
                       "peak_rss_MiB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}
    print(json.dumps(result))


def machine():
    info = {"python": sys.version.split()[0], "platform": platform.platform(), "cpu_count": os.cpu_count()}
    try:
        with open("/proc/cpuinfo") as fh:
            info["cpu"] = next(line.split(":", 1)[1].strip() for line in fh if line.startswith("model name"))
        with open("/proc/meminfo") as fh:
            info["memory"] = fh.readline().split(":", 1)[1].strip()
    except (OSError, StopIteration):
        pass
    import numpy
    import scipy

    info["numpy"], info["scipy"] = numpy.__version__, scipy.__version__
    return info


def report(machine_info, rates, solves):
    L = ["# Bar-and-hinge solver throughput (`benchmarks/relax_throughput.py`)", "",
         "Machine: " + ", ".join(f"{k} {v}" for k, v in machine_info.items()) + ".",
         "The machine was shared with other jobs while this ran: times are upper bounds.", "",
         f"## Kernels and assembly (Miura, recovery state at l = 2^-{rates['level']})", "",
         "| what | elements | seconds | elements/s |", "|---|---|---|---|"]
    for k, v in rates["rates"].items():
        L.append(f"| {k} | {v['elements']} | {v['seconds']:.3f} | {v['per_second']:.3g} |")
    L += ["", "## Newton to solution vs the L-BFGS-B baseline (Miura bend recovery, 1-cell strip clamped)", "",
          "| l | vertices | free dofs | nnz(H) | Newton s | its | final grad | peak RSS MiB | L-BFGS-B s | evals "
          "| L-BFGS grad | reached Newton's grad | speed-up |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in solves:
        n, b = s["newton"], s["lbfgs"]
        speed = b["seconds"] / n["seconds"]
        L.append(f"| 2^-{s['level']} | {s['vertices']} | {s['free_dofs']} | {s['nnz']} | {n['seconds']:.1f} | "
                 f"{n['iterations']} | {n['grad_norm']:.2e} | {n['peak_rss_MiB']:.0f} | {b['seconds']:.1f} | "
                 f"{b['evaluations']} | {b['grad_norm']:.2e} | {b['reached_newton_tolerance']} | "
                 f"{'>' if not b['reached_newton_tolerance'] else ''}{speed:.1f}x |")
    if len(solves) > 1:
        d = np.log([s["free_dofs"] for s in solves])
        tt = np.log([s["newton"]["seconds"] for s in solves])
        L += ["", f"Newton time ~ dofs^{np.polyfit(d, tt, 1)[0]:.2f} over these levels."]
    return "\n".join(L)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--levels", type=int, nargs="+", default=[3, 4, 5])
    ap.add_argument("--rate-level", type=int, default=5)
    ap.add_argument("--lbfgs-cap", type=float, default=600.0, help="seconds per level for the baseline")
    ap.add_argument("--out", default=None)
    ap.add_argument("--solve", type=int, default=None, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.solve is not None:
        solve(args.solve, args.lbfgs_cap)
        return 0
    rates = {"level": args.rate_level, "rates": kernel_rates(args.rate_level)}
    solves = []
    for k in args.levels:
        env = dict(os.environ, PYTHONPATH=ROOT)
        proc = subprocess.run([sys.executable, __file__, "--solve", str(k), "--lbfgs-cap", str(args.lbfgs_cap)],
                              env=env, capture_output=True, text=True, check=True)
        solves.append(json.loads(proc.stdout.strip().splitlines()[-1]))
        print(json.dumps(solves[-1]), flush=True)
    text = report(machine(), rates, solves)
    print(text)
    if args.out:
        with open(args.out + ".tmp", "w") as fh:
            fh.write(text + "\n")
        os.replace(args.out + ".tmp", args.out)
        with open(os.path.splitext(args.out)[0] + ".json", "w") as fh:
            json.dump({"machine": machine(), "rates": rates, "solves": solves}, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
