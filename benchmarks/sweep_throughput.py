"""Sweep throughput (issue 14 item 6), all ratios measured in one run.

1. (design, theta) values per second on one core for nu and the K_u0/K_v0 eigenvalues:
   parametric kernels (one call over a family grid) vs one generated module per design
   (generated/miura.py: theta only, fixed design) vs the numeric mechanism (one object per design).
2. Sweep wall time of a 64 x 64 Miura-family atlas (table + figures) for 0 (in-process),
   1 and 2 LocalCluster workers.
3. Exact verifications per hour per worker (--verify on a few designs, 1 and 2 workers).

    PYTHONPATH=. python3 benchmarks/sweep_throughput.py [--quick] [--out benchmarks/SWEEP.md]
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import time

import numpy as np


def _best(fn, repeat=3):
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def kernels(n_designs, n_theta):
    from origami_sym.codegen.loader import load

    m = load("parametric_miura")
    alpha = np.linspace(1.2, 2.0, n_designs)[None, :]
    th = np.linspace(0.0, 1.0, n_theta)[:, None]
    pairs = n_designs * n_theta
    rows = {}
    for names in (["nu"], ["K_u0_eig_max", "K_v0_eig_max"]):
        sec = _best(lambda: m.evaluate(names, th, 1.0, 1.0, alpha, 0.5, outside="ignore"))
        rows[f"parametric {'+'.join(names)}"] = pairs / sec
    g = load("miura")
    thetas = np.linspace(0.0, 1.0, pairs)
    rows["per-design module nu"] = pairs / _best(lambda: g.nu(thetas))
    rows["per-design module K_u0 (4x4)"] = pairs / _best(lambda: g.K_u0(thetas))
    import sympy as sp

    from origami_sym.designs.presets import miura
    from origami_sym.kinematics.numeric import NumericMechanism

    k = 20
    designs = [miura(alpha=sp.Float(a), fold=sp.Float(0.5)) for a in np.linspace(1.2, 2.0, k)]
    t0 = time.perf_counter()
    for d in designs:
        _ = NumericMechanism(d, interval=(-0.5, np.pi - 0.5)).state(np.linspace(0, 1, n_theta)).nu
    rows["numeric mechanism nu (per design object)"] = k * n_theta / (time.perf_counter() - t0)
    return rows


def sweep_wall(workers, n=64):
    from origami_sym.atlas import sweep

    out = tempfile.mkdtemp(prefix="osym_bench_")
    t = time.perf_counter()
    sweep("miura(l=1, w=1, alpha=A, fold=F)", [f"A=1.2:2.0:{n}", f"F=0.1:1.2:{n}"], theta=[0.3], out=out,
          workers=workers, progress=False)
    return time.perf_counter() - t


def verify_rate(workers, n):
    from origami_sym.atlas import sweep

    out = tempfile.mkdtemp(prefix="osym_bench_v_")
    t = time.perf_counter()
    sweep("miura(alpha=A)", [f"A=1.7:2.1:{n}"], out=out, workers=workers, verify=True, chunk_size=1,
          figures=False, progress=False)
    sec = time.perf_counter() - t
    return 3600 * n / sec / max(workers, 1), sec


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="skip the --verify rates (minutes per design)")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    lines = ["# Sweep throughput (benchmarks/sweep_throughput.py)", "",
             f"Machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores "
             f"(shared with other jobs while measured), Python {platform.python_version()}, "
             f"numpy {np.__version__}.", ""]
    rows = kernels(1000, 1000)
    lines += ["## (design, theta) values per second, one core", "", "| path | values/s |", "|---|---|"]
    lines += [f"| {k} | {v:.3g} |" for k, v in rows.items()]
    base = rows["numeric mechanism nu (per design object)"]
    lines += ["", f"Parametric nu / numeric mechanism: {rows['parametric nu'] / base:.0f}x; "
                  f"parametric nu / per-design module nu: {rows['parametric nu'] / rows['per-design module nu']:.2f}x", ""]
    lines += ["## 64 x 64 Miura-family atlas (table + figures), wall time", "", "| workers | seconds |", "|---|---|"]
    for w in (0, 1, 2):
        lines.append(f"| {w if w else 'in-process'} | {sweep_wall(w):.1f} |")
    if not args.quick:
        lines += ["", "## --verify (exact tier per design)", "", "| workers | designs | seconds | per hour per worker |",
                  "|---|---|---|---|"]
        for w, n in ((1, 2), (2, 4)):
            rate, sec = verify_rate(w, n)
            lines.append(f"| {w} | {n} | {sec:.0f} | {rate:.1f} |")
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        with open(args.out, "w") as fh:
            fh.write(text)


if __name__ == "__main__":
    main()
