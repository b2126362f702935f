"""Sweep throughput (issue 14 item 6), all ratios measured in one run.

1. (design, theta) values per second on one core for nu and the K_u0/K_v0 eigenvalues:
   parametric kernels (one call over a family grid) vs one generated module per design
   (generated/miura.py: theta only, fixed design) vs the numeric mechanism (one object per design).
2. Sweep wall time of a 64 x 64 Miura-family atlas (table + figures) for 0 (in-process),
   1 and 2 LocalCluster workers.
3. --verify scaling: the same designs on 1 and 2 warm workers (cold start timed apart), runs
   alternating 1, 2, 1, 2; wall time, the workers' CPU seconds per design and the load average.

    PYTHONPATH=. python3 benchmarks/sweep_throughput.py [--quick] [--out benchmarks/SWEEP.md]
        [--json-out benchmarks/results/sweep_throughput.json] [--baseline OLD_parametric_miura.py]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time

import numpy as np


def _best(fn, repeat=3, clock=time.perf_counter):
    best = np.inf
    for _ in range(repeat):
        t = clock()
        fn()
        best = min(best, clock() - t)
    return best


K_COLUMNS = ["K_u0_eig_min", "K_u0_eig_max", "K_v0_eig_min", "K_v0_eig_max"]


def kernels(n_designs, n_theta, baseline=None):
    """values/s (wall, and CPU time of this process) per path; ``baseline``: the path of an
    earlier parametric_miura.py (e.g. from git show) timed in the same run for the K ratio."""
    from origami_sym.codegen.loader import load

    m = load("parametric_miura")
    alpha = np.linspace(1.2, 2.0, n_designs)[None, :]
    th = np.linspace(0.0, 1.0, n_theta)[:, None]
    pairs = n_designs * n_theta
    rng = np.random.default_rng(0)  # 10^6 distinct designs, one theta each (a sweep's shape)
    A, F = rng.uniform(1.2, 2.0, pairs), rng.uniform(0.1, 1.2, pairs)
    T = -F + rng.uniform(0.05, 0.95, pairs) * np.pi
    modules = [("parametric", m)]
    if baseline:
        import importlib.util

        spec = importlib.util.spec_from_file_location("baseline_parametric_miura", baseline)
        old = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(old)
        modules.append(("baseline parametric", old))
    rows = {}
    for label, mod in modules:
        for names, what in ((["nu"], "nu"), (K_COLUMNS, "K (4 eigenvalue columns)")):
            for shape, args in (("grid", (th, 1.0, 1.0, alpha, 0.5)), ("distinct", (T, 1.0, 1.0, A, F))):
                def run(names=names, args=args, mod=mod):
                    return mod.evaluate(names, *args, outside="ignore")

                rows[f"{label} {what}, {shape}"] = (pairs / _best(run), pairs / _best(run, clock=time.process_time))
    g = load("miura")
    thetas = np.linspace(0.0, 1.0, pairs)
    for name, fn in (("per-design module nu", g.nu), ("per-design module K_u0 (4x4)", g.K_u0)):
        rows[name] = (pairs / _best(lambda fn=fn: fn(thetas)), pairs / _best(lambda fn=fn: fn(thetas),
                                                                              clock=time.process_time))
    import sympy as sp

    from origami_sym.designs.presets import miura
    from origami_sym.kinematics.numeric import NumericMechanism

    k = 20
    designs = [miura(alpha=sp.Float(a), fold=sp.Float(0.5)) for a in np.linspace(1.2, 2.0, k)]
    t0, c0 = time.perf_counter(), time.process_time()
    for d in designs:
        _ = NumericMechanism(d, interval=(-0.5, np.pi - 0.5)).state(np.linspace(0, 1, n_theta)).nu
    rows["numeric mechanism nu (per design object)"] = (k * n_theta / (time.perf_counter() - t0),
                                                        k * n_theta / (time.process_time() - c0))
    return rows


def sweep_wall(workers, n=64):
    from origami_sym.atlas import sweep

    out = tempfile.mkdtemp(prefix="osym_bench_")
    t = time.perf_counter()
    sweep("miura(l=1, w=1, alpha=A, fold=F)", [f"A=1.2:2.0:{n}", f"F=0.1:1.2:{n}"], theta=[0.3], out=out,
          workers=workers, progress=False)
    return time.perf_counter() - t


def _worker_cpu():
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_utime + resource.getrusage(resource.RUSAGE_SELF).ru_stime


def _warm_up():
    # the imports and lazily built tables of the exact tier, on a design outside the measured set
    from origami_sym.atlas.per_design import verify_cell
    from origami_sym.designs.parse import parse_design

    return verify_cell(parse_design("miura(l=1.0, w=1.0, alpha=1.65, fold=0.5235987755982988)"))


def verify_scaling(n_designs, worker_counts=(1, 2)):
    """--verify on the same n_designs Miura designs for each worker count, on warm workers.

    Per worker count: a fresh LocalCluster (cold start: cluster start + one warm-up verification
    per worker, timed separately), then the sweep on that cluster by its scheduler address
    (wall time), with the workers' CPU seconds (getrusage) before and after. Returns rows with
    the load average before and after each run."""
    from distributed import Client, LocalCluster

    from origami_sym.atlas import sweep

    rows = []
    for w in worker_counts:
        load_before = os.getloadavg()
        t = time.perf_counter()
        cluster = LocalCluster(n_workers=w, threads_per_worker=1, processes=True, dashboard_address=":0",
                               silence_logs=40)
        client = Client(cluster)
        workers = list(client.scheduler_info()["workers"])
        futures = [client.submit(_warm_up, pure=False, workers=[a]) for a in workers]
        client.gather(futures)
        cold = time.perf_counter() - t
        cpu0 = client.run(_worker_cpu)
        out = tempfile.mkdtemp(prefix="osym_bench_v_")
        t = time.perf_counter()
        r = sweep("miura(alpha=A)", [f"A=1.7:2.1:{n_designs}"], out=out, scheduler=cluster.scheduler_address,
                  verify=True, chunk_size=1, figures=False, progress=False)
        wall = time.perf_counter() - t
        cpu1 = client.run(_worker_cpu)
        client.close()
        cluster.close()
        assert r.table["verify"].str.endswith("proved").all(), r.table["verify"].tolist()
        cpu = sum(cpu1[a] - cpu0[a] for a in cpu1)
        rows.append({"workers": w, "designs": n_designs, "cold_start_s": cold, "wall_s": wall,
                     "designs_per_hour": 3600 * n_designs / wall, "worker_cpu_s": cpu,
                     "cpu_s_per_design": cpu / n_designs, "cpu_busy_fraction": cpu / (w * wall),
                     "load_before": load_before, "load_after": os.getloadavg()})
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="skip the --verify scaling run")
    ap.add_argument("--out", default=None)
    ap.add_argument("--verify-designs", type=int, default=16, help="designs of the --verify scaling run")
    ap.add_argument("--verify-only", action="store_true", help="only the --verify scaling run")
    ap.add_argument("--verify-workers", default="1,2,1,2", help="worker counts of the --verify runs, in order "
                    "(alternating, so both see the same drift of the machine's load)")
    ap.add_argument("--json-out", default=None, help="also write the numbers as JSON")
    ap.add_argument("--baseline", default=None, metavar="FILE",
                    help="an earlier generated/parametric_miura.py timed in the same run (K ratio)")
    args = ap.parse_args()
    lines = ["# Sweep throughput (benchmarks/sweep_throughput.py)", "",
             f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores "
             f"(shared with other jobs while measured), Python {platform.python_version()}, "
             f"numpy {np.__version__}.", ""]
    rows = {}
    if not args.verify_only:
        load = os.getloadavg()
        rows = kernels(1000, 1000, baseline=args.baseline)
        lines += ["## (design, theta) values per second, one core", "",
                  f"Load average (1, 5, 15 min) before: {load[0]:.2f}, {load[1]:.2f}, {load[2]:.2f}; after: "
                  + ", ".join(f"{x:.2f}" for x in os.getloadavg()) + ". grid: 1000 designs x 1000 thetas; "
                  "distinct: 10^6 designs, one theta each. CPU: the same work over this process's CPU time.", "",
                  "| path | values/s (wall) | values/s (CPU) |", "|---|---|---|"]
        lines += [f"| {k} | {w:.3g} | {c:.3g} |" for k, (w, c) in rows.items()]
        base = rows["numeric mechanism nu (per design object)"][0]
        lines += ["", f"Parametric nu / numeric mechanism: {rows['parametric nu, grid'][0] / base:.0f}x; "
                      f"parametric nu / per-design module nu: "
                      f"{rows['parametric nu, grid'][0] / rows['per-design module nu'][0]:.2f}x", ""]
        if args.baseline:
            for shape in ("grid", "distinct"):
                new, old = rows[f"parametric K (4 eigenvalue columns), {shape}"], rows[
                    f"baseline parametric K (4 eigenvalue columns), {shape}"]
                lines.append(f"K {shape}: {new[0] / old[0]:.2f}x the baseline (wall), {new[1] / old[1]:.2f}x (CPU)")
            lines.append("")
        lines += ["## 64 x 64 Miura-family atlas (table + figures), wall time", "", "| workers | seconds |", "|---|---|"]
        for w in (0, 1, 2):
            lines.append(f"| {w if w else 'in-process'} | {sweep_wall(w):.1f} |")
    rows_v = []
    if not args.quick:
        rows_v = verify_scaling(args.verify_designs, tuple(int(w) for w in args.verify_workers.split(",")))
        lines += ["", "## --verify on warm workers (the same designs for each worker count)", "",
                  "| run | workers | designs | cold start s | wall s | designs/hour | worker CPU s/design | "
                  "CPU busy | load avg before/after |", "|---|---|---|---|---|---|---|---|---|"]
        for i, r in enumerate(rows_v, start=1):
            lines.append(f"| {i} | {r['workers']} | {r['designs']} | {r['cold_start_s']:.1f} | {r['wall_s']:.1f} | "
                         f"{r['designs_per_hour']:.0f} | {r['cpu_s_per_design']:.2f} | {r['cpu_busy_fraction']:.2f} | "
                         f"{r['load_before'][0]:.2f} / {r['load_after'][0]:.2f} |")
        rate = {w: np.mean([r["designs_per_hour"] for r in rows_v if r["workers"] == w]) for w in (1, 2)}
        cpu = {w: np.mean([r["cpu_s_per_design"] for r in rows_v if r["workers"] == w]) for w in (1, 2)}
        lines.append(f"\nAggregate speed-up on 2 workers (wall, mean of the runs): {rate[2] / rate[1]:.2f}x; "
                     f"CPU s per design 2 workers / 1 worker: {cpu[2] / cpu[1]:.2f}")
    if args.json_out:
        with open(args.json_out, "w") as fh:
            json.dump({"kernels": {k: list(v) for k, v in rows.items()}, "verify_scaling": rows_v}, fh, indent=1)
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        with open(args.out, "w") as fh:
            fh.write(text)


if __name__ == "__main__":
    main()
