"""Throughput of the recovery-sequence pipeline (build + bar-and-hinge energies) against vertex count.

For the Miura bend mode, ``recover(mode, 2**-k)`` (origami_sym.recovery.sequence) is timed for
k = --min-level .. --max-level, each level in a fresh subprocess so that its peak memory
(VmHWM of /proc/self/status: the peak resident set) is its own. Reported per level: wall
time, the system CPU time within it (page faults: first-touching fresh memory), vertices per
second, peak memory, a breakdown by stage, and the speed as a ratio to a baseline measured
in the same subprocess right after the run: ``norm``, np.linalg.norm(a, axis=-1) of an
already-touched (V, 3) float64 array, i.e. one elementwise numpy pass over the vertex array.
``time / norm`` is the run's cost in such passes, roughly machine independent.

Stages (exclusive time, by wrapping the functions ``recover`` calls, where they exist):
fields (cell_fields), cell points (cellwise_points, or construct.build: the points assembled
and their gaps measured block by block), assemble, energies, distance
(LineFields evaluations outside cell_fields: y_eff at the vertices), gaps (gaps or
max_abs_gap), reference (Pattern.reference / reference_rows outside other stages), other
(the rest of recover: field checks, maxima, the distance norm). One-time setup (the mode's
base-line and auxiliary ODE solves) is done by a warm-up at l = 2^-3 and not counted.

Before a level runs, its peak is predicted from the previous one (x 4.2: the vertex count
roughly quadruples) and the level is skipped, with the reason printed, when that exceeds
MemAvailable (or --mem-limit GiB); a worker that dies (e.g. out of memory) is reported as
failed. ``--prewarm`` first touches the predicted peak in a throwaway process: on a virtual
machine whose host backs guest memory lazily, memory not used for a while costs several
times more to touch than recently freed memory, and this separates that cost from the code's.

    python3 benchmarks/recovery_throughput.py [--min-level 4] [--max-level 10] [--ansatz naive]
                                              [--prewarm] [--json out.json]
"""

from __future__ import annotations

import argparse
import functools
import inspect
import json
import os
import resource
import subprocess
import sys
import time

import numpy as np
from machine import describe

STAGES = ("fields", "cell points", "assemble", "energies", "distance", "gaps", "reference", "other")


def _status(key):
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith(key + ":"):
                return int(line.split()[1]) * 1024  # kB -> bytes
    raise KeyError(key)


def _mem_available():
    with open("/proc/meminfo") as fh:
        for line in fh:
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    raise KeyError("MemAvailable")


class _StageClock:
    """Exclusive wall time per stage of wrapped callables (nested stages are subtracted)."""

    def __init__(self):
        self.totals = dict.fromkeys(STAGES, 0.0)
        self._stack = []  # [stage, start, time spent in nested stages]

    def wrap(self, fn, stage):
        @functools.wraps(fn)
        def timed(*args, **kwargs):
            name = stage(self) if callable(stage) else stage
            self._stack.append([name, time.perf_counter(), 0.0])
            try:
                return fn(*args, **kwargs)
            finally:
                name, start, nested = self._stack.pop()
                elapsed = time.perf_counter() - start
                self.totals[name] += elapsed - nested
                if self._stack:
                    self._stack[-1][2] += elapsed
        return timed

    def inside(self, name):
        return any(frame[0] == name for frame in self._stack)


def _instrument(clock):
    """Wrap what recover calls; returns a function undoing it."""
    from origami_sym.barhinge.pattern import Pattern
    from origami_sym.recovery import sequence as recovery
    from origami_sym.surface.fields1d import LineFields

    saved = []

    def patch(owner, attr, stage):
        if hasattr(owner, attr):
            saved.append((owner, attr, getattr(owner, attr)))
            setattr(owner, attr, clock.wrap(getattr(owner, attr), stage))

    for attr, stage in (("cell_fields", "fields"), ("cellwise_points", "cell points"), ("assemble", "assemble"),
                        ("build", "cell points"), ("energies", "energies"), ("gaps", "gaps"),
                        ("max_abs_gap", "gaps")):
        patch(recovery, attr, stage)
    for attr in ("reference", "reference_rows"):
        patch(Pattern, attr, lambda c: c._stack[-1][0] if c._stack else "reference")
    line_stage = lambda c: "fields" if c.inside("fields") else "distance"  # noqa: E731
    for attr in ("at", "y_at"):
        patch(LineFields, attr, line_stage)

    def undo():
        for owner, attr, fn in reversed(saved):
            setattr(owner, attr, fn)
    return undo


def _best_of(fn, n=3):
    best = np.inf
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def worker(level, ansatz):
    """One level in this process; prints one JSON line."""
    from origami_sym.designs import miura
    from origami_sym.recovery import sequence as recovery
    from origami_sym.surface.presets import compute_mode

    kwargs = {} if ansatz == "default" else {"ansatz": ansatz}
    if ansatz != "default" and "ansatz" not in inspect.signature(recovery.recover).parameters:
        kwargs = {"naive": ansatz == "naive"}  # the recover of the first (naive-only) version
    t0 = time.perf_counter()
    mode = compute_mode(miura(), "bend", n=(21, 21))
    recovery.recover(mode, 2.0**-3, **kwargs)  # one-time setup (base line, auxiliary ODE)
    setup = time.perf_counter() - t0
    rss_before = _status("VmRSS")
    clock = _StageClock()
    undo = _instrument(clock)
    ru0 = resource.getrusage(resource.RUSAGE_SELF)
    t0 = time.perf_counter()
    row = recovery.recover(mode, 2.0**-level, **kwargs)
    wall = time.perf_counter() - t0
    ru1 = resource.getrusage(resource.RUSAGE_SELF)
    undo()
    peak = _status("VmHWM")
    stages = dict(clock.totals)
    stages["other"] = wall - sum(v for k, v in stages.items() if k != "other")
    V = row["vertices"]
    a = np.ones((V, 3))
    norm = _best_of(lambda: np.linalg.norm(a, axis=-1))
    print(json.dumps({"level": level, "vertices": V, "cells": row["cells"], "wall_s": wall, "setup_s": setup,
                      "user_s": ru1.ru_utime - ru0.ru_utime, "sys_s": ru1.ru_stime - ru0.ru_stime,
                      "minor_faults": ru1.ru_minflt - ru0.ru_minflt,
                      "vertices_per_s": V / wall, "peak_bytes": peak, "rss_before_bytes": rss_before,
                      "norm_s": norm, "stages_s": stages,
                      "result": {k: row[k] for k in ("max_strain", "max_psi", "max_dist", "max_gap",
                                                     "E_str", "E_bend", "E_fold")}}))


def _gib(b):
    return b / 2**30


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--min-level", type=int, default=4)
    ap.add_argument("--max-level", type=int, default=10)
    ap.add_argument("--ansatz", default="default", choices=["default", "naive", "corrected"],
                    help="recover's ansatz (default: recover's own default)")
    ap.add_argument("--mem-limit", type=float, default=None, help="GiB a level may use (default MemAvailable)")
    ap.add_argument("--prewarm", action="store_true",
                    help="touch the predicted peak memory in a throwaway process right before each level")
    ap.add_argument("--json", default=None, help="write all rows to this file")
    ap.add_argument("--worker", type=int, default=None, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker is not None:
        worker(args.worker, args.ansatz)
        return
    info = dict(describe("numpy", "scipy"), mem_available_gib=_mem_available() / 2**30)
    print("# machine:", json.dumps(info))
    print(f"{'k':>2} {'vertices':>10} {'wall s':>8} {'sys s':>6} {'vert/s':>9} {'peak GiB':>8} {'t/norm':>7}  "
          + " ".join(f"{s:>11}" for s in STAGES))
    rows, peak = [], None
    for k in range(args.min_level, args.max_level + 1):
        limit = args.mem_limit * 2**30 if args.mem_limit else _mem_available()
        if peak is not None and 4.2 * peak > limit:
            msg = f"skipped: predicted peak {_gib(4.2 * peak):.1f} GiB > {_gib(limit):.1f} GiB available"
            print(f"{k:>2} {msg}")
            rows.append({"level": k, "skipped": msg})
            continue
        if args.prewarm and peak is not None:
            subprocess.run([sys.executable, "-c", f"import numpy as np; np.ones({int(4.2 * peak) // 8})"], check=True)
        proc = subprocess.run([sys.executable, os.path.abspath(__file__), "--worker", str(k), "--ansatz", args.ansatz],
                              capture_output=True, text=True)
        if proc.returncode != 0:
            msg = f"failed (exit {proc.returncode}): {proc.stderr.strip().splitlines()[-1:] or 'killed'}"
            print(f"{k:>2} {msg}")
            rows.append({"level": k, "failed": msg})
            break
        r = json.loads(proc.stdout.strip().splitlines()[-1])
        rows.append(r)
        peak = r["peak_bytes"]
        print(f"{k:>2} {r['vertices']:>10} {r['wall_s']:>8.2f} {r['sys_s']:>6.2f} {r['vertices_per_s']:>9.3g} "
              f"{_gib(peak):>8.2f} {r['wall_s'] / r['norm_s']:>7.1f}  "
              + " ".join(f"{r['stages_s'][s]:>11.2f}" for s in STAGES), flush=True)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"machine": info, "ansatz": args.ansatz, "rows": rows}, fh, indent=1)


if __name__ == "__main__":
    main()
