"""Time of `origami-sym verify` (exact tier), cold and warm cache, per identity (issue 11).

    PYTHONPATH=. python3 benchmarks/verify_time.py                 # all designs below, writes results
    PYTHONPATH=. python3 benchmarks/verify_time.py --random 1 --only miura generic

Designs: the paper's Miura and Eggbox, the generic design of the README/tests, the issue-11
generic design, and ``--random`` seeded random generic designs (rational creases with
u0, v0 in the e1-e2 plane, u0.v0 != 0, validated by the package). Each design runs as
`origami-sym verify DESIGN --json` in a fresh process twice on one fresh cache directory:
cold (empty cache) and warm (second process: exact-tier verdicts read from the cache).
Wall time and CPU time (children's user + system, so machine load shows up as wall > CPU)
are recorded with the per-identity seconds of the cold run. Results:
benchmarks/results/verify_time.json (see benchmarks/VERIFY.md).
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import random
import resource
import subprocess
import sys
import tempfile
import time
from fractions import Fraction

from machine import describe

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "benchmarks" / "results" / "verify_time.json"
TARGET_COLD, TARGET_WARM = 60.0, 5.0  # seconds, every generic design (issue 11)

DESIGNS = {
    "miura": "miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)",
    "eggbox": "eggbox(l=1, w=1, alpha=2*pi/3)",
    "generic": "vectors(t1=[1, -1/2, 0], t2=[1/3, 1, 1/2], t3=[-1, -1/2, 0], t4=[0, -1, 1/2])",
    "issue11-generic": "vectors(t1=[1/4, -1/5, 1/3], t2=[-1/5, 3/2, 2/5], t3=[-1/2, -2/5, 1/3], t4=[-1/2, -2/5, 2/5])",
}


def _frac(rng, lo, hi, den=(2, 3, 4, 5)):
    q = rng.choice(den)
    return Fraction(rng.randint(int(lo * q), int(hi * q)), q)


def random_designs(n, seed=20261216):
    """n valid generic designs (u0.v0 != 0) as DESIGN strings, from a seeded generator."""
    from origami_sym.designs import vectors
    from origami_sym.errors import OrigamiSymError

    rng = random.Random(seed)
    out = {}
    while len(out) < n:
        z1, z2 = _frac(rng, 0, 1), _frac(rng, 0, 1)
        t1 = [_frac(rng, 0, 2), _frac(rng, -1, 1), z1]
        t3 = [_frac(rng, -2, 0), _frac(rng, -1, 1), z1]
        t2 = [_frac(rng, -1, 1), _frac(rng, 0, 2), z2]
        t4 = [_frac(rng, -1, 1), _frac(rng, -2, 0), z2]
        u0 = [a - b for a, b in zip(t1, t3)]
        v0 = [a - b for a, b in zip(t2, t4)]
        if u0[0] * v0[0] + u0[1] * v0[1] == 0:
            continue
        try:
            vectors(t1, t2, t3, t4)
        except (OrigamiSymError, ValueError, ArithmeticError):
            continue
        text = lambda t: "[" + ", ".join(str(x) for x in t) + "]"
        out[f"random-{len(out) + 1}"] = f"vectors(t1={text(t1)}, t2={text(t2)}, t3={text(t3)}, t4={text(t4)})"
    return out


def run_verify(design, cache):
    env = dict(os.environ, ORIGAMI_SYM_CACHE=str(cache), PYTHONPATH=str(ROOT))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "origami_sym.cli", "verify", design, "--json"], env=env,
                          capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if proc.returncode not in (0, 1):
        raise RuntimeError(f"verify failed for {design}: {proc.stderr.strip()[-300:]}")
    report = json.loads(proc.stdout)
    return wall, cpu, report


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--random", type=int, default=2, help="number of seeded random generic designs")
    ap.add_argument("--only", nargs="*", help="run only these design names")
    ap.add_argument("--no-write", action="store_true")
    args = ap.parse_args(argv)
    designs = dict(DESIGNS, **random_designs(args.random))
    if args.only:
        designs = {k: v for k, v in designs.items() if k in args.only}
    info = describe("sympy", "python-flint", "mpmath")
    rows = []
    for name, text in designs.items():
        with tempfile.TemporaryDirectory() as tmp:
            cache = pathlib.Path(tmp) / "cache"
            cold_wall, cold_cpu, cold = run_verify(text, cache)
            warm_wall, warm_cpu, warm = run_verify(text, cache)
        strip = lambda rep: [{k: v for k, v in r.items() if k != "seconds"} for r in rep["results"]]
        same = strip(cold) == strip(warm)
        per_identity = sorted(((r["key"], round(r["seconds"], 3)) for r in cold["results"]), key=lambda x: -x[1])
        generic = name not in ("miura", "eggbox")
        row = {"name": name, "design": text, "generic": generic, "identities": len(cold["results"]),
               "proved": sum(r["status"] == "proved" for r in cold["results"]),
               "not_applicable": sum(r["status"] == "n/a" for r in cold["results"]),
               "cold_wall_s": round(cold_wall, 2), "cold_cpu_s": round(cold_cpu, 2),
               "warm_wall_s": round(warm_wall, 2), "warm_cpu_s": round(warm_cpu, 2),
               "warm_equals_cold": same, "slowest_identities_cold_s": per_identity[:8]}
        if generic:
            row["target_met"] = {"cold_cpu<=60s": cold_cpu <= TARGET_COLD, "cold_wall<=60s": cold_wall <= TARGET_COLD,
                                 "warm_wall<=5s": warm_wall <= TARGET_WARM}
        rows.append(row)
        print(f"{name:<16} proved {row['proved']}/{row['identities'] - row['not_applicable']}  cold {cold_wall:7.1f} s "
              f"wall {cold_cpu:7.1f} s cpu   warm {warm_wall:5.1f} s wall {warm_cpu:5.1f} s cpu   same={same}  "
              f"slowest: {', '.join(f'{k} {s:.1f}' for k, s in per_identity[:3])}", flush=True)
    result = {"machine": info, "targets_s": {"cold": TARGET_COLD, "warm": TARGET_WARM}, "designs": rows}
    if not args.no_write:
        OUT.parent.mkdir(parents=True, exist_ok=True)
        OUT.write_text(json.dumps(result, indent=1) + "\n")
        print(f"wrote {OUT.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
