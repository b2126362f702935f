"""Numeric values of graph nodes: the exact tower elements evaluated at theta.

Used by ``origami-sym eval`` for the tensor quantities (B, Gamma, K_u0, ...).
Canonical tower forms a + b r have *spurious poles*: inverting an element puts its
norm a^2 - b^2 D in the denominators, and the norm also vanishes where a conjugate
(another branch) vanishes - possibly inside the interval, where a and b r are then
huge and cancel. So :func:`node_array` evaluates in mpmath at 40 digits (ample
headroom for that cancellation) and rounds once to float64; ``dps=None`` in
:func:`node_value` is the plain vectorized float64 path, not for use near such
points. Fast, stable generated code is the job of the codegen layer.
"""

from __future__ import annotations

import mpmath
import numpy as np
import sympy as sp

from origami_sym.algebra.evaluate import TowerPoint
from origami_sym.algebra.tower import Elem
from origami_sym.tensors.graph import Stiffness


def _float(q):
    return float(q.p) / float(q.q)


def node_array(graph, name, theta, dps=40):
    """float64 array theta.shape + node shape, computed at ``dps`` digits and rounded once."""
    theta = np.atleast_1d(np.asarray(theta, dtype=float))
    return np.array(node_value(graph, name, theta, dps=dps), dtype=float)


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
        return [_value_at(value, tower, mpmath.mpf(th), dps) for th in theta.ravel()]


def _value_at(value, tower, theta, dps):
    def at(th):
        point = TowerPoint(tower, mpmath.tan(th / 2))
        return _map_mp(value, lambda e: _elem_mp(e, point))

    try:
        return at(theta)
    except ZeroDivisionError:
        # theta sits exactly on a spurious pole of the canonical form (module docstring):
        # the quantity is smooth there, so the mean of theta +- eps is exact to O(eps^2)
        with mpmath.workdps(2 * dps):
            eps = mpmath.mpf(10) ** (-dps)
            lo, hi = at(theta - eps), at(theta + eps)
        return _map_pair(lo, hi)


def _map_pair(a, b):
    if isinstance(a, list):
        return [_map_pair(x, y) for x, y in zip(a, b)]
    return (a + b) / 2


def _elem_float(e, s, radicals):
    if isinstance(e, Elem):
        return np.broadcast_to(np.asarray(e.evaluate(s, radicals, _float), dtype=float), s.shape)
    return np.broadcast_to(float(sp.N(e, 20)), s.shape)  # exact SymPy constant (moduli)


def _elem_mp(e, point):
    return point(e) if isinstance(e, Elem) else mpmath.mpf(str(sp.N(e, mpmath.mp.dps)))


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
