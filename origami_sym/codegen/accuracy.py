"""Accuracy of the generated float64 functions against the exact tower at 50 digits.

The reference is a different algorithm: the exact quadratic-tower elements of an EXACT
``DerivationGraph`` (canonical forms, evaluated at 50 digits by
:func:`origami_sym.tensors.evaluate.node_array` / ``node_value_of``) at the same float64
theta. ``KK`` is referenced as L^T K L from the 50-digit K_u0, K_v0 and omega_map (the KK
node's own tower form is the slowest to evaluate; ``tests/test_codegen.py`` also checks the
node itself at a few angles). Errors are normwise relative per output:
||f(theta) - ref(theta)||_2 / ||ref(theta)||_2 over the trailing axes.

``python -m origami_sym.codegen.accuracy`` rewrites docs/accuracy-codegen.md.
"""

from __future__ import annotations

import numpy as np

MECHANISM_ATTRS = ("t", "dt", "u", "v", "du", "dv")
TRIPLES = ((1, 2, 3), (2, 3, 4), (3, 4, 1), (4, 1, 2))
DELTAS = tuple(10.0 ** -k for k in range(3, 13))


def _mp_array(nested):
    import mpmath

    with mpmath.workdps(60):
        return np.array(nested, dtype=object)


def reference(graph, name, theta, dps=50, _cache=None):
    """float64 array theta.shape + shape of quantity ``name`` from the exact graph at ``dps``."""
    import mpmath
    import sympy as sp

    from origami_sym.tensors.evaluate import node_array, node_value, node_value_of

    theta = np.atleast_1d(np.asarray(theta, dtype=float))
    mech = graph["mechanism"]
    if name in MECHANISM_ATTRS:
        return np.array(node_value_of(getattr(mech, name), graph, theta, dps=dps), dtype=float)
    if name == "V":
        return np.array(node_value_of([mech.V(k) for k in TRIPLES], graph, theta, dps=dps), dtype=float)
    if name == "gamma_prime":
        return np.array(node_value_of(mech.gamma_prime, graph, theta, dps=dps), dtype=float)
    if name in ("b", "b_pm"):
        v = np.array(graph[name], dtype=object)
        v = np.vectorize(lambda x: float(sp.N(x, 30)), otypes=[float])(v)
        return np.broadcast_to(v, theta.shape + v.shape).copy()
    if name == "KK":
        with mpmath.workdps(dps):
            L = _mp_array(node_value(graph, "omega_map", theta, dps=dps))  # (n, 8, 6)
            Ku = _mp_array(node_value(graph, "K_u0", theta, dps=dps))  # (n, 4, 4)
            Kv = _mp_array(node_value(graph, "K_v0", theta, dps=dps))
            out = np.empty((len(theta), 6, 6))
            for n in range(len(theta)):
                Lu, Lv = L[n, :4], L[n, 4:]
                KK = Lu.T.dot(Ku[n]).dot(Lu) + Lv.T.dot(Kv[n]).dot(Lv)
                out[n] = np.vectorize(float, otypes=[float])(KK)
        return out
    return node_array(graph, name, theta, dps=dps)


def relative_error(value, ref):
    """Normwise relative error per theta (Frobenius norm over the trailing axes)."""
    value, ref = np.asarray(value, dtype=float), np.asarray(ref, dtype=float)
    axes = tuple(range(1, ref.ndim))
    num = np.sqrt(((value - ref) ** 2).sum(axis=axes)) if axes else np.abs(value - ref)
    den = np.sqrt((ref ** 2).sum(axis=axes)) if axes else np.abs(ref)
    return num / den


def end_thetas(module, deltas=DELTAS):
    """theta- + delta and theta+ - delta as float64 (computed from the 50-digit ends)."""
    import mpmath

    with mpmath.workdps(50):
        lo, hi = (mpmath.mpf(x) for x in module.INTERVAL_DIGITS)
        return (np.array([float(lo + d) for d in deltas]), np.array([float(hi - d) for d in deltas]))


def study(slugs=("miura", "eggbox", "generic"), n_interior=200, deltas=DELTAS, directory=None):
    """{slug: {"interior": {q: max err}, "minus": {q: [err per delta]}, "plus": ...}}."""
    from origami_sym.codegen.loader import load
    from origami_sym.designs.parse import parse_design
    from origami_sym.tensors.graph import DerivationGraph

    out = {}
    for slug in slugs:
        mod = load(slug, directory)
        graph = DerivationGraph(parse_design(mod.DESIGN))
        lo, hi = mod.INTERVAL
        interior = np.linspace(lo + 1e-3, hi - 1e-3, n_interior)
        tm, tp = end_thetas(mod, deltas)
        res = {"interval": mod.INTERVAL_DIGITS, "exact": mod.INTERVAL_EXACT, "interior": {}, "minus": {}, "plus": {}}
        for q in mod.QUANTITIES:
            f = mod.FUNCTIONS[q]
            th = np.concatenate([interior, tm, tp])
            err = relative_error(f(th), reference(graph, q, th))
            res["interior"][q] = float(err[:n_interior].max())
            res["minus"][q] = [float(e) for e in err[n_interior:n_interior + len(deltas)]]
            res["plus"][q] = [float(e) for e in err[n_interior + len(deltas):]]
        out[slug] = res
    return out


def markdown(results, deltas=DELTAS):
    from origami_sym.codegen.generator import BUNDLED

    lines = []
    for slug, res in results.items():
        lo, hi = res["interval"]
        ex = res["exact"]
        lines += [f"### `{slug}`: {BUNDLED.get(slug, ('', ''))[0]}", "",
                  f"(theta-, theta+) = ({lo[:14]}, {hi[:14]})" + (f" = ({ex[0]}, {ex[1]})" if None not in ex else ""),
                  "", "| quantity | interior max | " + " | ".join(f"- {d:.0e}" for d in deltas[::3]) + " | "
                  + " | ".join(f"+ {d:.0e}" for d in deltas[::3]) + " |",
                  "|---|---|" + "---|" * (2 * len(deltas[::3]))]
        for q, e in res["interior"].items():
            mi = [res["minus"][q][i] for i in range(0, len(deltas), 3)]
            pl = [res["plus"][q][i] for i in range(0, len(deltas), 3)]
            lines.append(f"| {q} | {e:.1e} | " + " | ".join(f"{x:.1e}" for x in mi) + " | "
                         + " | ".join(f"{x:.1e}" for x in pl) + " |")
        lines.append("")
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover
    import json
    import sys

    res = study()
    print(markdown(res))
    if len(sys.argv) > 1:
        with open(sys.argv[1], "w") as fh:
            json.dump(res, fh, indent=1)
