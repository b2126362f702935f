"""Time of one 1D soft mode with its figures, and of the CLI's start-up (issue 15).

    PYTHONPATH=. python3 benchmarks/soft_mode_time.py                        # this tree, writes results
    PYTHONPATH=. python3 benchmarks/soft_mode_time.py --baseline /tmp/base    # and an older tree, same run
    PYTHONPATH=. python3 benchmarks/soft_mode_time.py --repeat 5 --only miura

Commands, each in a fresh process (best of ``--repeat``; wall time and CPU time = the
children's user + system from ``resource.getrusage(RUSAGE_CHILDREN)``, so machine load shows
up as wall > CPU):

* ``origami-sym soft-mode DESIGN --kind mixed --out DIR`` for the paper's Miura, the paper's
  Eggbox, a generic ``vectors(...)`` design with u0.v0 != 0 and a float (inexact) design,
* ``origami-sym --help`` and ``origami-sym eval "miura()" --quantity nu --theta 0.3``.

Breakdown (one more fresh process per design, ``python -X importtime``): import time per
top-level package, and the steps of the command (parse the design, solve the profile ODE,
Chebyshev interpolant, Pfaff reconstruction, checks, energy quadrature, figure, file writes),
each timed on the first call (``cold``: includes the imports it triggers) and again in the same
process (``warm``: the computation alone). ``--baseline TREE`` runs everything on TREE too
(``PYTHONPATH=TREE``, e.g. ``git archive <commit> | tar -x -C TREE``), interleaved with this
tree, so both see the same load. Python bytecode is cached in a private directory
(filled by a warm-up run), as in an installed package; ``--no-bytecode`` compiles every module
in every run. Results: benchmarks/results/soft_mode_time.json (see benchmarks/SOFT_MODE.md).
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import resource
import subprocess
import sys
import tempfile
import time

from machine import describe

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "benchmarks" / "results" / "soft_mode_time.json"
TARGET_S = 2.0  # one soft mode with its figures (issue 15)

DESIGNS = {
    "miura": "miura()",
    "eggbox": "eggbox()",
    "generic": "vectors(t1=[1, -1/2, 0], t2=[1/3, 1, 1/2], t3=[-1, -1/2, 0], t4=[0, -1, 1/2])",
    "float": "vectors(t1=[1, -0.5, 0], t2=[0.3, 1, 0.5], t3=[-1, -0.5, 0], t4=[0, -1, 0.5])",
}

# The steps of `origami-sym soft-mode DESIGN --kind mixed --out DIR`, called one by one through
# the same functions the command uses (run twice in one process: cold, then warm).
_DRIVER = r"""
import json, sys, time, tempfile, pathlib
design_text, out = sys.argv[1], pathlib.Path(sys.argv[2])
result = {}
t_start = time.perf_counter()
from origami_sym import api
result["import_api_s"] = time.perf_counter() - t_start

def step(rec, name, fn):
    t = time.perf_counter()
    value = fn()
    rec[name] = time.perf_counter() - t
    return value

def run(rec, directory):
    opts = step(rec, "options_s", lambda: api.soft_mode_options("mixed"))
    d = step(rec, "design_s", lambda: api.design(design_text))
    mode = step(rec, "mode_s", lambda: api.soft_mode(d, "mixed"))
    rec.update({k: v for k, v in mode.timings.items()})  # profile ODE, Chebyshev, Pfaff inside mode_s
    from origami_sym.surface.checks import run_checks
    rec["coefficients_and_setup_s"] = rec["mode_s"] - sum(mode.timings.values())
    ch = step(rec, "checks_s", mode.checks)
    step(rec, "energy_s", mode.energy)
    report = step(rec, "report_total_s", lambda: api.soft_mode_report(mode))
    directory.mkdir(parents=True, exist_ok=True)
    from origami_sym.surface import files
    step(rec, "write_npz_s", lambda: files.write_npz(mode, directory / "mode.npz"))
    from origami_sym.surface import plotting
    fig = step(rec, "figure_build_s", lambda: plotting.mode_figure(mode, "mixed", report["energy"]["E"]))
    step(rec, "figure_render_write_s", lambda: plotting.save_figure(fig, directory / "mode"))
    from origami_sym.outputs import atomic_write_text, json_dumps
    step(rec, "write_json_s", lambda: atomic_write_text(directory / "checks.json", json_dumps(report)))
    rec["nfev_profile"] = int(mode.profile.nfev)
    rec["all_passed"] = bool(report["all_passed"])
    rec["energy"] = report["energy"]["E"]
    import numpy as np
    rec["u0_dot_v0"] = float(np.dot(mode.coeffs.U0[:, 0], mode.coeffs.U0[:, 1]))

cold, warm = {}, {}
run(cold, out / "cold")
run(warm, out / "warm")
result["cold"], result["warm"] = cold, warm
print(json.dumps(result))
"""


#: bytecode as an installed package has it (pip writes .pyc files at install time): a private
#: cache directory, filled by a warm-up run; ``--no-bytecode`` compiles every module every run
PYCACHE = pathlib.Path(tempfile.gettempdir()) / "origami-sym-bench-pycache"
BYTECODE = True


def _env(tree):
    env = dict(os.environ, PYTHONPATH=str(tree), MPLBACKEND="Agg")
    env.pop("PYTHONSTARTUP", None)
    if BYTECODE:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = str(PYCACHE)
    else:
        env["PYTHONDONTWRITEBYTECODE"] = "1"
        env.pop("PYTHONPYCACHEPREFIX", None)
    return env


def timed(argv, tree) -> dict:
    """Wall and CPU seconds of one fresh process (its status and stderr tail on failure)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    proc = subprocess.run(argv, env=_env(tree), cwd=tempfile.gettempdir(), capture_output=True, text=True)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"wall_s": wall, "cpu_s": cpu, "status": proc.returncode, "stderr": proc.stderr[-300:]}


def best(argv, trees, repeat) -> dict:
    """Per tree: the best of ``repeat`` fresh processes, the trees alternating run by run (so
    a change of the machine's load hits all of them alike)."""
    runs = {label: [] for label in trees}
    for _ in range(repeat):
        for label, tree in trees.items():
            runs[label].append(timed(argv, tree))
    out = {}
    for label, rs in runs.items():
        bad = [r for r in rs if r["status"] != 0]
        out[label] = {"wall_s": min(r["wall_s"] for r in rs), "cpu_s": min(r["cpu_s"] for r in rs),
                      "wall_all_s": [round(r["wall_s"], 3) for r in rs], "cpu_all_s": [round(r["cpu_s"], 3) for r in rs],
                      "status": bad[0]["status"] if bad else 0, "error": bad[0]["stderr"] if bad else None}
    return out


def import_times(stderr: str) -> dict:
    """Seconds of import per top-level package (self times summed) from ``-X importtime``."""
    per = {}
    for line in stderr.splitlines():
        if not line.startswith("import time:") or "|" not in line or "self [us]" in line:
            continue
        head, _, name = line.split("|")
        self_us = int(head.split(":", 1)[1])
        top = name.strip().split(".")[0]
        per[top] = per.get(top, 0) + self_us * 1e-6
    total = sum(per.values())
    heavy = {k: round(v, 3) for k, v in sorted(per.items(), key=lambda kv: -kv[1]) if v >= 0.01}
    return {"total_s": round(total, 3), "by_package_s": heavy}


def breakdown(design_text, tree) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        proc = subprocess.run([sys.executable, "-X", "importtime", "-c", _DRIVER, design_text, tmp],
                              env=_env(tree), cwd=tempfile.gettempdir(), capture_output=True, text=True)
    if proc.returncode != 0:
        return {"error": proc.stderr[-600:]}
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    out["imports"] = import_times(proc.stderr)
    return out


def modules_after(code, tree) -> list:
    """Heavy packages loaded by ``code`` in a fresh process (sys.modules)."""
    probe = code + "\nimport sys\nprint(' '.join(sorted({m.split('.')[0] for m in sys.modules} & " \
                   "{'sympy', 'scipy', 'matplotlib', 'mpmath', 'flint', 'numpy'})))"
    proc = subprocess.run([sys.executable, "-c", probe], env=_env(tree), capture_output=True, text=True,
                          cwd=tempfile.gettempdir())
    return proc.stdout.split()


def measure(trees, designs, repeat) -> dict:
    py = sys.executable
    res = {label: {"tree": str(tree), "soft_mode": {}, "breakdown": {}} for label, tree in trees.items()}

    def record(key, argv, sub=None):
        for label, r in best(argv, trees, repeat).items():
            if sub is None:
                res[label][key] = r
            else:
                res[label][key][sub] = r

    with tempfile.TemporaryDirectory() as tmp:
        for tree in trees.values():  # warm-up: fills the bytecode cache, loads the files
            for name in designs:
                timed([py, "-m", "origami_sym", "soft-mode", DESIGNS[name], "--kind", "mixed", "--out",
                       os.path.join(tmp, "warmup")], tree)
        for name in designs:
            record("soft_mode", [py, "-m", "origami_sym", "soft-mode", DESIGNS[name], "--kind", "mixed", "--out",
                                 os.path.join(tmp, name)], sub=name)
    record("help", [py, "-m", "origami_sym", "--help"])
    record("eval", [py, "-m", "origami_sym", "eval", "miura()", "--quantity", "nu", "--theta", "0.3"])
    for label, tree in trees.items():
        res[label]["help_modules"] = modules_after(
            "from origami_sym.cli import build_parser\nbuild_parser().format_help()", tree)
        res[label]["eval_modules"] = modules_after(
            "from origami_sym.cli import main\nimport contextlib, io\n"
            "with contextlib.redirect_stdout(io.StringIO()): main(['eval', 'miura()', '-q', 'nu', '-t', '0.3'])", tree)
        for name in designs:
            res[label]["breakdown"][name] = breakdown(DESIGNS[name], tree)
    return res


def table(results) -> str:
    trees = list(results["trees"])
    head = "| command | " + " | ".join(f"{t} wall [s] | {t} CPU [s]" for t in trees) + " |"
    lines = [head, "|---|" + "---|---|" * len(trees)]
    rows = [(f"soft-mode {n} mixed", lambda r, n=n: r["soft_mode"][n]) for n in results["designs"]]
    rows += [("--help", lambda r: r["help"]), ("eval miura nu", lambda r: r["eval"])]
    for label, get in rows:
        cells = []
        for t in trees:
            r = get(results["trees"][t])
            cells.append(f"{r['wall_s']:.2f} | {r['cpu_s']:.2f}" + ("" if r["status"] == 0 else f" (exit {r['status']})"))
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3, help="fresh processes per command; the best is kept")
    ap.add_argument("--only", nargs="+", choices=tuple(DESIGNS), default=list(DESIGNS))
    ap.add_argument("--baseline", type=pathlib.Path, default=None, help="an older source tree to time alongside")
    ap.add_argument("--no-write", action="store_true", help="print only; do not write the results file")
    ap.add_argument("--no-bytecode", action="store_true",
                    help="compile every module in every run (PYTHONDONTWRITEBYTECODE=1) instead of caching .pyc")
    args = ap.parse_args(argv)
    global BYTECODE
    BYTECODE = not args.no_bytecode
    trees = {"this": ROOT}
    if args.baseline is not None:
        trees = {"baseline": args.baseline.resolve(), "this": ROOT}
    results = {"machine": describe("numpy", "scipy", "matplotlib", "sympy"), "load_before": os.getloadavg(),
               "designs": args.only, "repeat": args.repeat,
               "target_s": TARGET_S, "bytecode_cached": BYTECODE, "trees": {}}
    results["trees"] = measure(trees, args.only, args.repeat)
    results["load_after"] = os.getloadavg()
    print(f"load average before {results['load_before']}, after {results['load_after']}")
    print(table(results))
    for label in trees:
        for name, b in results["trees"][label]["breakdown"].items():
            if "error" in b:
                print(f"{label} {name}: breakdown failed: {b['error']}")
                continue
            print(f"{label} {name}: imports {b['imports']['total_s']} s {b['imports']['by_package_s']}")
            print("   cold " + ", ".join(f"{k}={v:.3f}" for k, v in b["cold"].items() if k.endswith("_s")))
            print("   warm " + ", ".join(f"{k}={v:.3f}" for k, v in b["warm"].items() if k.endswith("_s")))
    if not args.no_write:
        OUT.parent.mkdir(parents=True, exist_ok=True)
        OUT.write_text(json.dumps(results, indent=1, default=str) + "\n", encoding="utf-8")
        print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
