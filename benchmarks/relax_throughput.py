"""Speed of the bar-and-hinge equilibrium solver (issue 12, item 8).

    PYTHONPATH=. python3 benchmarks/relax_throughput.py --out /tmp/RELAX-tables.md

1. Kernel rates: generated panel kernel (energy + gradient + 12x12 Hessian) and hinge kernel
   (angle + gradient + 15x15 Hessian), elements/s, on the l = 2^-5 Miura pattern.
2. Assembly rate: ``System.derivatives`` (kernels + fold chain rule + CSR bincount), panels/s.
3. Linear solvers and orderings on the same matrices (the first Newton Hessian per level, one
   subprocess per level): CHOLMOD with the lattice nested dissection and with its own AMD,
   SuperLU with MMD_AT_PLUS_A, COLAMD and the nested dissection, QDLDL (AMD) and PARDISO (METIS)
   where installed; ordering, symbolic, factor and solve seconds, factor entries, the work
   sum_j c_j^2 of a Cholesky factor with c_j entries in column j, and the solve's residual.
4. Newton time to solution (split into Hessian assemblies, cheap gradients, linear solves and the
   rest) and peak resident memory (each level in its own subprocess, so ru_maxrss is that
   solve's peak; the setup's peak is recorded separately) for the item-5 problem: Miura bend
   recovery sequence, one-cell boundary strip clamped, interior relaxed; and, in the same
   subprocess, the baseline users would write - ``scipy.optimize.minimize(method="L-BFGS-B",
   jac=True)`` on the same energy and gradient (first-order kernels) - to the same gradient norm
   Newton reached, or until max(cap, 10.5 x Newton's time), which decides the >= 10x claim.
   The load average is recorded next to every timing (the machine is shared).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time

import numpy as np
from machine import describe

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


LIBRARIES = ("numpy", "scipy", "cvxopt", "numba")  # recorded with the machine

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


def _rss_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def linear_comparison(level, methods=("CHOLMOD", "SuperLU", "QDLDL", "PARDISO")):
    """Every solver and ordering on the same matrix: the first Newton Hessian (recovery state) of
    ``level``; prints one JSON line. Ordering, symbolic analysis, numeric factorization and solve
    are timed separately where the library separates them (SuperLU orders inside splu)."""
    import scipy.sparse as sps
    import scipy.sparse.linalg as spla

    from origami_sym.equilibrium.linear import available, dof_permutation

    system, y0 = _setup(level)
    _, g_full, H, _ = system.derivatives(y0)
    H = H.tocsr()
    b = g_full[system.free]
    n = H.shape[0]
    rows = []

    def record(name, ordering, symbolic, factor, solve_s, nnz, x, note="", work=None):
        residual = float(np.linalg.norm(H @ x - b) / np.linalg.norm(b))
        rows.append({"method": name, "ordering_s": ordering, "symbolic_s": symbolic, "factor_s": factor,
                     "solve_s": solve_s, "factor_nnz": int(nnz), "residual": residual, "note": note,
                     "load": os.getloadavg()[0], "work": work})
        print(json.dumps(rows[-1]), file=sys.stderr, flush=True)

    clock = time.perf_counter
    t = clock()
    perm = dof_permutation(system.pattern.shape, system.clamped)
    t_nd = clock() - t
    inverse = np.argsort(perm)
    if available("cholmod") and "CHOLMOD" in methods:
        from cvxopt import cholmod, matrix, spmatrix

        U = sps.triu(H, format="coo")
        A = spmatrix(matrix(U.data), matrix(U.row.astype(np.int64)), matrix(U.col.astype(np.int64)), (n, n))
        for name, p, t_order in (("CHOLMOD supernodal LL^T, lattice nested dissection", perm, t_nd),
                                 ("CHOLMOD supernodal LL^T, AMD (CHOLMOD's default)", None, 0.0)):
            # nmethods 1: exactly the given order; 0 (default): AMD (cvxopt's CHOLMOD has no METIS)
            cholmod.options.update(supernodal=2, nmethods=0 if p is None else 1)
            t = clock()
            F = cholmod.symbolic(A, uplo="U") if p is None else cholmod.symbolic(A, p=matrix(p), uplo="U")
            t_sym = clock() - t
            t = clock()
            cholmod.numeric(A, F)
            t_fac = clock() - t
            x = matrix(b.reshape(-1, 1))
            t = clock()
            cholmod.solve(F, x)
            t_sol = clock() - t
            counts = np.diff(np.array(cholmod.getfactor(F).CCS[0]).ravel())  # entries per column of L
            record(name, t_order, t_sym, t_fac, t_sol, counts.sum(), np.array(x).ravel(),
                   "" if p is not None else "AMD inside the symbolic analysis", work=float(np.sum(counts.astype(float) ** 2)))
            del F
        cholmod.options.clear()
    Hc = H.tocsc()
    for spec in ("MMD_AT_PLUS_A", "COLAMD", "nested dissection") if "SuperLU" in methods else ():
        if spec == "COLAMD" and level >= 5:
            continue  # 1.6x the fill and 2x the time of MMD at 2^-4; ~4 GB at 2^-5
        t = clock()
        if spec == "nested dissection":
            Ap = H[perm][:, perm].tocsc()
            t_perm = clock() - t + t_nd
            t = clock()
            lu = spla.splu(Ap, permc_spec="NATURAL", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
        else:
            t_perm = 0.0
            lu = spla.splu(Hc, permc_spec=spec)
        t_fac = clock() - t
        t = clock()
        x = lu.solve(b[perm])[inverse] if spec == "nested dissection" else lu.solve(b)
        t_sol = clock() - t
        record(f"SuperLU LU, {spec}", t_perm, 0.0, t_fac, t_sol, lu.L.nnz + lu.U.nnz, x,
               "L+U entries" + ("; symmetric mode, natural column order on P H P^T" if spec == "nested dissection"
                                else "; ordering inside the factorization"))
        del lu
    try:
        import qdldl
    except ImportError:
        qdldl = None
    if qdldl is not None and "QDLDL" in methods:
        t = clock()
        q = qdldl.Solver(Hc)
        t_fac = clock() - t
        t = clock()
        x = q.solve(b)
        t_sol = clock() - t
        record("QDLDL LDL^T, AMD", 0.0, 0.0, t_fac, t_sol, q.factors()[0].nnz + n, x,
               "AMD inside the factorization; benchmark only (not a dependency)")
        del q
    if available("pardiso") and "PARDISO" in methods:
        import pypardiso

        ps = pypardiso.PyPardisoSolver(mtype=-2)
        ps.set_iparm(18, -1)  # report the factor's entries
        Ht = sps.triu(H, format="csr")
        t = clock()
        ps.factorize(Ht)
        t_fac = clock() - t
        t = clock()
        x = ps.solve(Ht, b)
        t_sol = clock() - t
        record("PARDISO LDL^T (Bunch-Kaufman), METIS (MKL)", 0.0, 0.0, t_fac, t_sol, ps.get_iparm(18), x,
               "ordering inside the factorization; MKL threads")
    print(json.dumps({"level": level, "free_dofs": n, "nnz": H.nnz, "rows": rows, "peak_rss_MiB": _rss_mib()}))


def solve(level, lbfgs_cap, solver, lbfgs):
    """Newton (and, when ``lbfgs``, the L-BFGS-B baseline) on one level; prints one JSON line.
    The baseline's time cap is max(lbfgs_cap, 10.5 x Newton's time): a baseline that has not
    reached Newton's gradient by then proves the >= 10x claim."""
    import scipy.optimize as so

    from origami_sym.equilibrium.newton import NewtonOptions, newton

    t0 = time.perf_counter()
    system, y0 = _setup(level)
    t_setup = time.perf_counter() - t0
    rss_setup = _rss_mib()
    load = os.getloadavg()[0]
    y, rep = newton(system, y0, options=NewtonOptions(solver=solver))
    target = rep.grad_norm if rep.converged else None
    result = {"level": level, "vertices": system.n_vertices, "free_dofs": system.n_free, "nnz": system.nnz,
              "setup_seconds": t_setup, "newton": {"seconds": rep.seconds, "iterations": rep.iterations,
                                                   "grad_norm": rep.grad_norm, "grad_ref": rep.grad_ref,
                                                   "converged": rep.converged, "solver": rep.solver,
                                                   "energy": float(sum(rep.energies)), "timings": rep.timings,
                                                   "shifts": [h["shift"] for h in rep.history],
                                                   "peak_rss_setup_MiB": rss_setup, "peak_rss_MiB": _rss_mib(),
                                                   "load_before": load, "load_after": os.getloadavg()[0]}}
    if not lbfgs:
        print(json.dumps(result))
        return
    cap = max(lbfgs_cap, 10.5 * rep.seconds)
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
        if (target is not None and state["gn"] <= target * 1.0000001) or time.perf_counter() - t > cap:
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
                       "time_cap_seconds": cap, "status": str(status), "peak_rss_MiB": _rss_mib(),
                       "load_after": os.getloadavg()[0]}
    print(json.dumps(result))


def _fit(points):
    """Exponent of time ~ dofs^p by least squares over ``points`` [(dofs, seconds)], and per step."""
    d, t = np.log([p[0] for p in points]), np.log([p[1] for p in points])
    steps = [float((t[i + 1] - t[i]) / (d[i + 1] - d[i])) for i in range(len(d) - 1)]
    return float(np.polyfit(d, t, 1)[0]), steps


def report(machine_info, rates, linear, solves, loads):
    L = ["# Bar-and-hinge solver throughput: generated tables (`benchmarks/relax_throughput.py`)", "",
         "Machine: " + ", ".join(f"{k} {v}" for k, v in machine_info.items()) + ".",
         f"Load average (1 min) at the start / end of the run: {loads[0]:.2f} / {loads[1]:.2f} "
         "(2 cores shared with other jobs: times are upper bounds).", "",
         f"## Kernels and assembly (Miura, recovery state at l = 2^-{rates['level']})", "",
         "| what | elements | seconds | elements/s |", "|---|---|---|---|"]
    for k, v in rates["rates"].items():
        L.append(f"| {k} | {v['elements']} | {v['seconds']:.3f} | {v['per_second']:.3g} |")
    L += ["", "## Linear solvers and orderings on the same matrices (first Newton Hessian of the Miura bend recovery)",
          "", "| l | free dofs | nnz(H) | method | ordering s | symbolic s | factor s | solve s | factor entries "
          "| work sum c_j^2 | residual | load | note |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for lv in linear:
        for r in lv.get("rows", []):
            L.append(f"| 2^-{lv['level']} | {lv['free_dofs']} | {lv['nnz']} | {r['method']} | {r['ordering_s']:.3f} | "
                     f"{r['symbolic_s']:.3f} | {r['factor_s']:.2f} | {r['solve_s']:.3f} | {r['factor_nnz']:.3g} | "
                     f"{'-' if r.get('work') is None else format(r['work'], '.3g')} | "
                     f"{r['residual']:.1e} | {r['load']:.1f} | {r['note']} |")
    L += ["", "## Newton to solution (Miura bend recovery, 1-cell strip clamped)", "",
          "| l | vertices | free dofs | nnz(H) | solver | Newton s | its | Hessian assemblies s | gradients s | linear s "
          "| rest s | final grad | peak RSS MiB (setup / end) | load before / after |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    failed = [s for s in linear + solves if "failed" in s]
    solves = [s for s in solves if "failed" not in s]
    for s in solves:
        n, tm = s["newton"], s["newton"]["timings"]
        L.append(f"| 2^-{s['level']} | {s['vertices']} | {s['free_dofs']} | {s['nnz']} | {n['solver']} | "
                 f"{n['seconds']:.1f} | {n['iterations']} | {tm['derivatives']:.1f} | {tm.get('gradient_first', 0):.1f} | "
                 f"{tm['linear']:.1f} | "
                 f"{tm['rest']:.1f} | {n['grad_norm']:.2e} | {n['peak_rss_setup_MiB']:.0f} / {n['peak_rss_MiB']:.0f} | "
                 f"{n['load_before']:.1f} / {n['load_after']:.1f} |")
    by_solver = {}
    for s in solves:
        by_solver.setdefault(s["newton"]["solver"], []).append((s["free_dofs"], s["newton"]["seconds"]))
    for name, pts in by_solver.items():
        if len(pts) > 1:
            p, steps = _fit(pts)
            L += ["", f"{name}: Newton time ~ dofs^{p:.2f} (least squares over {len(pts)} levels; level to level: "
                  + ", ".join(f"{x:.2f}" for x in steps) + ")."]
    base = [s for s in solves if "lbfgs" in s]
    if base:
        L += ["", "## The L-BFGS-B baseline to Newton's final gradient (same subprocess, cap max(cap, 10.5 x Newton))", "",
              "| l | Newton s | L-BFGS-B s | cap s | evaluations | L-BFGS-B grad | Newton grad | reached | speed-up |",
              "|---|---|---|---|---|---|---|---|---|"]
        for s in base:
            n, b = s["newton"], s["lbfgs"]
            bound = "" if b["reached_newton_tolerance"] else ">"
            L.append(f"| 2^-{s['level']} | {n['seconds']:.1f} | {b['seconds']:.1f} | {b['time_cap_seconds']:.0f} | "
                     f"{b['evaluations']} | {b['grad_norm']:.2e} | {n['grad_norm']:.2e} | {b['reached_newton_tolerance']} | "
                     f"{bound}{b['seconds'] / n['seconds']:.1f}x |")
    for f in failed:
        L += ["", f"Failed: `{' '.join(f['args'])}` (exit {f['failed']}): {f['stderr'].strip().splitlines()[-1:]}"]
    return "\n".join(L)


def _run(args):
    env = dict(os.environ, PYTHONPATH=ROOT)
    proc = subprocess.run([sys.executable, __file__, *map(str, args)], env=env, capture_output=True, text=True)
    if proc.returncode:  # recorded, and the run goes on (e.g. out of memory at the largest level)
        return {"args": list(map(str, args)), "failed": proc.returncode, "stderr": proc.stderr[-2000:]}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--levels", type=int, nargs="+", default=[3, 4, 5, 6], help="Newton to solution")
    ap.add_argument("--linear-levels", type=int, nargs="*", default=[3, 4, 5], help="solver and ordering comparison")
    ap.add_argument("--lbfgs-levels", type=int, nargs="*", default=[3, 4], help="levels with the L-BFGS-B baseline")
    ap.add_argument("--superlu-levels", type=int, nargs="*", default=[3, 4],
                    help="levels where Newton also runs with SuperLU (MMD), the previous default")
    ap.add_argument("--linear-methods", nargs="+", default=["CHOLMOD", "SuperLU", "QDLDL", "PARDISO"],
                    help="libraries in the solver comparison")
    ap.add_argument("--solver", default="auto")
    ap.add_argument("--rate-level", type=int, default=5)
    ap.add_argument("--lbfgs-cap", type=float, default=120.0, help="seconds per level for the baseline (at least 10.5 x Newton)")
    ap.add_argument("--out", default=None)
    ap.add_argument("--solve", type=int, default=None, help=argparse.SUPPRESS)
    ap.add_argument("--lbfgs", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--linear", type=int, default=None, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.solve is not None:
        solve(args.solve, args.lbfgs_cap, args.solver, args.lbfgs)
        return 0
    if args.linear is not None:
        linear_comparison(args.linear, args.linear_methods)
        return 0
    load0 = os.getloadavg()[0]
    rates = {"level": args.rate_level, "rates": kernel_rates(args.rate_level)}
    print(json.dumps(rates), flush=True)
    linear = []
    for k in args.linear_levels:
        linear.append(_run(["--linear", k, "--linear-methods", *args.linear_methods]))
        print(json.dumps(linear[-1]), flush=True)
    solves = []
    runs = [(k, args.solver) for k in args.levels] + [(k, "superlu") for k in args.superlu_levels]
    for k, solver in runs:
        extra = ["--lbfgs"] if solver == args.solver and k in args.lbfgs_levels else []
        solves.append(_run(["--solve", k, "--lbfgs-cap", args.lbfgs_cap, "--solver", solver, *extra]))
        print(json.dumps(solves[-1]), flush=True)
    text = report(describe(*LIBRARIES), rates, linear, solves, (load0, os.getloadavg()[0]))
    print(text)
    if args.out:
        from origami_sym.outputs import atomic_write_text

        atomic_write_text(args.out, text + "\n")
        atomic_write_text(os.path.splitext(args.out)[0] + ".json",
                          json.dumps({"machine": describe(*LIBRARIES), "rates": rates, "linear": linear,
                                      "solves": solves}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
