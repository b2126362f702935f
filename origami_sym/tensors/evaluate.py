"""Numeric values of graph nodes: the exact tower elements evaluated at theta.

Used by ``origami-sym eval`` for the tensor quantities (B, Gamma, K_u0, ...). The
same exact expression is evaluated in float64 (NumPy, vectorized over theta) or in
mpmath at a chosen precision. Fast generated code is the job of the codegen layer;
this is the reference path.
"""

from __future__ import annotations

import mpmath
import numpy as np
import sympy as sp

from origami_sym.algebra.tower import Elem
from origami_sym.tensors.graph import Stiffness


def _float(q):
    return float(q.p) / float(q.q)


def node_value(graph, name, theta, dps=None):
    """Array of shape theta.shape + node shape (floats), or nested mpf lists if ``dps``."""
    value = graph.get(name)
    if name == "mechanism":
        raise KeyError("'mechanism' is not a numeric quantity")
    if isinstance(value, Stiffness):
        return _stiffness_value(value, graph, theta, dps)
    if isinstance(value, dict):
        return {k: node_value_of(v, graph, theta, dps) for k, v in value.items()}
    return node_value_of(value, graph, theta, dps)


def node_value_of(value, graph, theta, dps=None):
    tower = graph["mechanism"].tower
    theta = np.asarray(theta, dtype=float)
    if dps is None:
        s = np.tan(theta / 2)
        with np.errstate(invalid="ignore"):
            radicals = tower.radical_values(s, _float, np.sqrt)
        return _map(value, lambda e: _elem_float(e, s, radicals), theta.shape)
    with mpmath.workdps(dps):
        out = []
        for th in theta.ravel():
            s = mpmath.tan(mpmath.mpf(th) / 2)
            radicals = tower.radical_values(s, _mpq, mpmath.sqrt)
            out.append(_map_mp(value, lambda e: _elem_mp(e, s, radicals)))
        return out


def _mpq(q):
    return mpmath.mpf(int(q.p)) / int(q.q)


def _elem_float(e, s, radicals):
    if isinstance(e, Elem):
        return np.broadcast_to(np.asarray(e.evaluate(s, radicals, _float), dtype=float), s.shape)
    return np.broadcast_to(float(sp.N(e, 20)), s.shape)  # exact SymPy constant (moduli)


def _elem_mp(e, s, radicals):
    return e.evaluate(s, radicals, _mpq) if isinstance(e, Elem) else mpmath.mpf(str(sp.N(e, mpmath.mp.dps)))


def _map(value, fn, shape):
    if isinstance(value, (list, tuple)):
        parts = [_map(v, fn, shape) for v in value]
        return np.stack(parts, axis=-1) if parts[0].shape == shape else np.stack(parts, axis=len(shape))
    return fn(value)


def _map_mp(value, fn):
    if isinstance(value, (list, tuple)):
        return [_map_mp(v, fn) for v in value]
    return fn(value)


def _stiffness_value(K: Stiffness, graph, theta, dps):
    total = None
    for k, P in K.terms.items():
        part = node_value_of(P, graph, theta, dps)
        b = K.moduli[k]
        if dps is None:
            part = float(sp.N(b, 20)) * part
        else:
            with mpmath.workdps(dps):
                bk = mpmath.mpf(str(sp.N(b, dps + 5)))
                part = [[[bk * x for x in row] for row in mat] for mat in part]
        total = part if total is None else (total + part if dps is None else
                                            [[[a + c for a, c in zip(r1, r2)] for r1, r2 in zip(m1, m2)]
                                             for m1, m2 in zip(total, part)])
    return total
