"""Throughput and accuracy of the generated code vs. the SymPy routes (issue 4).

    PYTHONPATH=. python3 benchmarks/codegen_throughput.py            # < 5 min; prints the table
    PYTHONPATH=. python3 benchmarks/codegen_throughput.py --write    # ... and rewrites RESULTS.md
    PYTHONPATH=. python3 benchmarks/codegen_throughput.py --full     # + lambdify without CSE for
                                                                     #   the generic design (~20 min)

For K_u0 and K_v0 of the paper's Miura and of the generic design, theta values per second
on one core for

(a) the generated NumPy module (generated/<slug>.py), over 10^6 values (best of 3);
(b) ``sympy.lambdify(theta, K, "numpy")`` without CSE on the same construction expressions
    (opaque functions replaced by sin/cos/sqrt), over 10^4 values, rate extrapolated;
(c) ``lambdify(..., cse=True)``, over 10^6 values;
(d) the mpmath twin ``K_u0_mp`` at 30 and 50 digits, over 100 values, rate extrapolated;
(e) SymPy ``evalf`` (30 digits) over 2 values, applied along the ``sympy.cse`` of (c):
    evalf of the raw expression tree is exponential in the depth of the shared DAG (one
    entry of Miura K_u0 at one theta took 164 s on this machine, so it is not run).

Each rate is also given as a ratio to (a) measured in the same run, with its max normwise
relative error against the exact tower at 50 digits (origami_sym.codegen.accuracy.reference)
on 40 theta values in [theta- + 1e-3, theta+ - 1e-3] (for (d) and (e): on their own values,
compared in mpmath). Code-generation time and size: for the bundled module (26 quantities)
and for a module with only K_u0 and K_v0.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import pathlib  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import mpmath  # noqa: E402
import numpy as np  # noqa: E402
import sympy as sp  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from machine import describe, summary  # noqa: E402

from origami_sym.codegen import generator, load  # noqa: E402
from origami_sym.codegen.accuracy import reference, relative_error  # noqa: E402
from origami_sym.codegen.quantities import build, catalogue  # noqa: E402
from origami_sym.designs.parse import parse_design  # noqa: E402
from origami_sym.kinematics.symbolic import THETA, HalfCos, HalfSin, Named, SqrtPos, named_value  # noqa: E402
from origami_sym.tensors.evaluate import node_value  # noqa: E402
from origami_sym.tensors.graph import DerivationGraph  # noqa: E402

CASES = [("miura", "K_u0"), ("miura", "K_v0"), ("generic", "K_u0"), ("generic", "K_v0")]


def plain_expressions(graph, name):
    """The construction expressions of ``name`` with sin/cos/sqrt instead of the opaque functions."""
    memo = {}

    def rb(e):
        r = memo.get(e)
        if r is None:
            if isinstance(e, Named):
                r = rb(named_value(e))
            elif isinstance(e, HalfSin):
                r = sp.sin((THETA - e.args[1]) / 2)
            elif isinstance(e, HalfCos):
                r = sp.cos((THETA - e.args[1]) / 2)
            elif isinstance(e, SqrtPos):
                r = sp.sqrt(rb(e.args[0]))
            elif not e.args:
                r = e
            else:
                r = e.func(*[rb(a) for a in e.args])
            memo[e] = r
        return r

    return [rb(e) for e in build(graph, catalogue()[name])]


def tree_size(exprs):
    memo = {}

    def ts(e):
        r = memo.get(e)
        if r is None:
            r = memo[e] = 1 + sum(ts(a) for a in e.args)
        return r

    return sum(ts(e) for e in exprs)


def rate(fn, theta, repeat=3):
    fn(theta[:100])
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(theta)
        best = min(best, time.perf_counter() - t0)
    return len(theta) / best


def shaped(values, n, shape):
    return np.array([np.broadcast_to(np.asarray(v, dtype=float), (n,)) for v in values]).T.reshape((n,) + shape)


def mp_error(values, ref):
    """max normwise relative error, in mpmath (values, ref: object arrays (n, ...))."""
    with mpmath.workdps(60):
        worst = mpmath.mpf(0)
        for v, r in zip(values, ref):
            num = mpmath.sqrt(sum((mpmath.mpf(a) - b) ** 2 for a, b in zip(np.ravel(v), np.ravel(r))))
            den = mpmath.sqrt(sum(b ** 2 for b in np.ravel(r)))
            worst = max(worst, num / den)
        return float(worst)


def run(full=False, log=print):
    rows, gen_rows = [], []
    mods, graphs, sgraphs = {}, {}, {}
    for slug in ("miura", "generic"):
        mods[slug] = load(slug, ROOT / "generated")
        design = parse_design(generator.BUNDLED[slug][0])
        graphs[slug] = DerivationGraph(design)
        t0 = time.perf_counter()
        full_mod = generator.generate(generator.ModuleSpec(slug, generator.BUNDLED[slug][0]), design)
        t_full = time.perf_counter() - t0
        t0 = time.perf_counter()
        small = generator.generate(generator.ModuleSpec(slug + "_K", generator.BUNDLED[slug][0], ("K_u0", "K_v0")),
                                   design)
        t_small = time.perf_counter() - t0
        gen_rows.append((slug, len(full_mod.source.encode()), t_full, len(small.source.encode()), t_small,
                         small.stats["operations"]))
        sgraphs[slug] = DerivationGraph(design, backend="symbolic")
        log(f"generated {slug}: {t_full:.1f} s / {t_small:.1f} s")

    for slug, q in CASES:
        mod, graph = mods[slug], graphs[slug]
        shape = mod.QUANTITIES[q]
        lo, hi = mod.INTERVAL
        th_big = np.linspace(lo + 1e-6, hi - 1e-6, 10 ** 6)
        th_ref = np.linspace(lo + 1e-3, hi - 1e-3, 40)
        ref = reference(graph, q, th_ref)
        out = {}
        # (a)
        fa = mod.FUNCTIONS[q]
        out["a"] = dict(rate=rate(fa, th_big), n=10 ** 6, err=relative_error(fa(th_ref), ref).max(),
                        gen=None, note=f"{mod.OPERATIONS[q]} array ops/value")
        log(f"{slug} {q} (a) {out['a']['rate']:.3g}/s")
        plain = plain_expressions(sgraphs[slug], q)
        nodes = tree_size(plain)
        # (c) lambdify with cse (the cse is also reused for (e))
        t0 = time.perf_counter()
        reps, red = sp.cse(plain)
        fc = sp.lambdify(THETA, plain, "numpy", cse=lambda e: (reps, red))
        t_c = time.perf_counter() - t0
        fcs = lambda t: shaped(fc(t), len(t), shape)  # noqa: E731
        out["c"] = dict(rate=rate(fcs, th_big), n=10 ** 6, err=relative_error(fcs(th_ref), ref).max(), gen=t_c,
                        note=f"{len(reps)} cse intermediates")
        log(f"{slug} {q} (c) {out['c']['rate']:.3g}/s gen {t_c:.1f}s")
        # (b) lambdify without cse
        if slug == "miura" or full:
            t0 = time.perf_counter()
            fb = sp.lambdify(THETA, plain, "numpy", cse=False)
            t_b = time.perf_counter() - t0
            fbs = lambda t: shaped(fb(t), len(t), shape)  # noqa: E731
            th_b = np.linspace(lo + 1e-6, hi - 1e-6, 10 ** 4)
            out["b"] = dict(rate=rate(fbs, th_b, repeat=1), n=10 ** 4, err=relative_error(fbs(th_ref), ref).max(),
                            gen=t_b, note=f"tree of {nodes:.2e} nodes; rate extrapolated from 10^4 values")
            log(f"{slug} {q} (b) {out['b']['rate']:.3g}/s gen {t_b:.1f}s")
        else:
            out["b"] = dict(rate=None, n=0, err=None, gen=None,
                            note=f"tree of {nodes:.2e} nodes; run with --full (about 2 x 8 min), see below")
        # (d) mpmath twin
        th_mp = np.linspace(lo + 1e-3, hi - 1e-3, 100)
        ref_mp = None
        for dps in (30, 50):
            fm = mod.MP_FUNCTIONS[q]
            t0 = time.perf_counter()
            vals = fm(th_mp, dps=dps)
            r = len(th_mp) / (time.perf_counter() - t0)
            if ref_mp is None:
                sel = th_mp[::10]
                with mpmath.workdps(60):
                    ref_mp = np.array(node_value(graph, q, sel, dps=60), dtype=object)
            out[f"d{dps}"] = dict(rate=r, n=len(th_mp), err=mp_error(vals[::10], ref_mp), gen=None,
                                  note="rate extrapolated from 100 values")
            log(f"{slug} {q} (d) dps={dps} {r:.3g}/s")
        # (e) evalf along the cse
        th_e = th_mp[::50][:2]
        t0 = time.perf_counter()
        vals = []
        for t in th_e:
            env = {THETA: sp.Float(float(t), 30)}  # the exact binary value of the float
            for sym, ex in reps:
                env[sym] = ex.evalf(30, subs=env)
            with mpmath.workdps(40):  # keep the 30 digits when converting
                vals.append([mpmath.mpf(str(e.evalf(30, subs=env))) for e in red])
        r_e = len(th_e) / (time.perf_counter() - t0)
        with mpmath.workdps(60):
            ref_e = np.array(node_value(graph, q, th_e, dps=60), dtype=object)
        out["e"] = dict(rate=r_e, n=len(th_e), err=mp_error(np.array(vals, dtype=object), ref_e), gen=None,
                        note="30 digits, along the cse of (c)")
        log(f"{slug} {q} (e) {r_e:.3g}/s")
        rows.append((slug, q, out))
    return rows, gen_rows


LABELS = {"a": "(a) generated NumPy", "b": "(b) lambdify, no CSE", "c": "(c) lambdify, cse=True",
          "d30": "(d) mpmath twin, 30 digits", "d50": "(d) mpmath twin, 50 digits", "e": "(e) SymPy evalf"}


def markdown(rows, gen_rows, info, seconds):
    L = ["# Benchmarks", "", "## Generated code vs. SymPy: K_u0 and K_v0 (`benchmarks/codegen_throughput.py`)", "",
         f"Machine: {summary(info)}; "
         + ", ".join(f"{v}={os.environ.get(v)}" for v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"))
         + " (NumPy's element-wise ufuncs are single-threaded: every rate is one core; a shared machine: rates are "
         f"best-of-3 but still pessimistic). Run time {seconds:.0f} s.", "",
         "Errors: max normwise relative error against the exact tower at 50 digits on interior angles "
         "(>= 1e-3 from the ends). Ratios: rate / rate of (a), same run.", "",
         "| design | K | method | values timed | theta values/s | ratio to (a) | max rel. error | generation (s) | note |",
         "|---|---|---|---|---|---|---|---|---|"]
    for slug, q, out in rows:
        ra = out["a"]["rate"]
        for key in ("a", "b", "c", "d30", "d50", "e"):
            o = out[key]
            rt = "not run" if o["rate"] is None else f"{o['rate']:.3g}"
            ratio = "" if o["rate"] is None else f"{o['rate'] / ra:.2g}"
            err = "" if o["err"] is None else f"{o['err']:.1e}"
            gen = "" if o["gen"] is None else f"{o['gen']:.1f}"
            L.append(f"| {slug} | {q} | {LABELS[key]} | {o['n']:.0e} | {rt} | {ratio} | {err} | {gen} | {o['note']} |")
    L += ["", "Code generation (`origami_sym.codegen.generator.generate`, same run):", "",
          "| design | bundled module (26 quantities) | time (s) | module with K_u0, K_v0 only | time (s) "
          "| array ops per theta value |",
          "|---|---|---|---|---|---|"]
    for slug, size, t, size_k, t_k, ops in gen_rows:
        L.append(f"| {slug} | {size / 1024:.0f} KiB | {t:.1f} | {size_k / 1024:.0f} KiB | {t_k:.1f} | "
                 f"K_u0 {ops['K_u0']}, K_v0 {ops['K_v0']} |")
    return "\n".join(L) + "\n"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--full", action="store_true", help="also lambdify without CSE for the generic design")
    p.add_argument("--write", action="store_true", help="rewrite the generated section of benchmarks/RESULTS.md")
    args = p.parse_args(argv)
    info = describe("numpy", "sympy", "mpmath")
    t0 = time.perf_counter()
    rows, gen_rows = run(full=args.full, log=lambda s: print(s, file=sys.stderr, flush=True))
    text = markdown(rows, gen_rows, info, time.perf_counter() - t0)
    print(text)
    if args.write:
        path = ROOT / "benchmarks" / "RESULTS.md"
        marker = "<!-- analysis -->"
        old = path.read_text() if path.exists() else ""
        tail = old[old.index(marker):] if marker in old else marker + "\n"
        path.write_text(text + "\n" + tail)


if __name__ == "__main__":
    main()
