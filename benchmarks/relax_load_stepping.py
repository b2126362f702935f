"""Load stepping with and without the secant predictor (origami_sym.equilibrium.solve).

    PYTHONPATH=. nice -n 10 python3 benchmarks/relax_load_stepping.py [--design "miura()"] [--level 3] [--repeats 2]

The clamped-end bend scene (--angle 0.5, 10 load steps) relaxed with ``predictor="none"`` (each
step starts from the previous equilibrium) and ``"secant"`` (from y_{k-1} + (y_{k-1} - y_{k-2})),
alternated ``--repeats`` times in one process so both see the same machine load; prints one JSON
object: per run the Newton iterations per step, the Hessian assemblies, Newton seconds split as
in newton.NewtonReport.timings, the final energies, and the load average before and after.
"""

from __future__ import annotations

import argparse
import json
import os

from origami_sym.equilibrium.run import run_relax


def _run(design, level, predictor):
    load = os.getloadavg()
    r = run_relax(design, scene="bend", angle=0.5, levels=[level], predictor=predictor)["levels"][0]
    return {"predictor": predictor, "iterations": r["iterations"], "step_iterations": r["step_iterations"],
            "predicted_steps": r["predicted_steps"], "seconds": r["seconds"], "timings": r["timings"],
            "E_final": r["E_final"], "converged": r["converged"], "grad_norm": r["grad_norm"],
            "loadavg_before": load[0], "loadavg_after": os.getloadavg()[0]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--design", default="miura()")
    ap.add_argument("--level", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=2)
    a = ap.parse_args()
    runs = [_run(a.design, a.level, p) for _ in range(a.repeats) for p in ("none", "secant")]
    print(json.dumps({"design": a.design, "level": a.level, "scene": "bend 0.5", "runs": runs}, indent=1))


if __name__ == "__main__":
    main()
