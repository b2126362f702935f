"""Placing an intrinsically valid vertex into the frame of eq:bravaisConstraints.

The rotation chosen is the unique Q in SO(3) with Q u0 = |u0| e1 and
Q (u0 x v0) = |u0 x v0| e3: u0 points along +e1, v0 lies in the upper half of
the e1-e2 plane. Exact entries are computed in the quadratic tower, so the
output is in a canonical radical form (float entries are rotated in floats).
"""

from __future__ import annotations

import sympy as sp

from origami_sym.algebra.numbers import numeric_sign, to_tower
from origami_sym.algebra.tower import Tower
from origami_sym.errors import DesignError


def canonical(expr):
    """A canonical radical form of an exact constructible number (floats pass through)."""
    expr = sp.sympify(expr)
    if expr.has(sp.Float):
        return expr
    return sp.expand(to_tower(expr, Tower()).to_sympy())


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def to_bravais_frame(t_r):
    """The four vectors rotated by the rotation Q of the module docstring."""
    exact = not any(sp.sympify(x).has(sp.Float) for t in t_r for x in t)
    if exact:
        T = Tower()
        ts = [[to_tower(x, T) for x in t] for t in t_r]
        sqrt = lambda x, name: T.sqrt(x, name, "constant", numeric_sign)
        is_zero = lambda x: x.is_zero()
    else:
        ts = [[sp.sympify(x) for x in t] for t in t_r]
        sqrt = lambda x, name: sp.sqrt(x)
        is_zero = lambda x: abs(float(x)) < 1e-300
    u0 = [a - b for a, b in zip(ts[0], ts[2])]
    v0 = [a - b for a, b in zip(ts[1], ts[3])]
    n = _cross(u0, v0)
    n_sq = _dot(n, n)
    if is_zero(n_sq):
        raise DesignError("eq:bravaisConstraints", "u0 = t1r - t3r and v0 = t2r - t4r are parallel",
                          hint="no lattice exists; check the crease vectors")
    norm_u0 = sqrt(_dot(u0, u0), "norm_u0")
    area = sqrt(n_sq, "A0")
    e1 = [x / norm_u0 for x in u0]
    e3 = [x / area for x in n]
    e2 = _cross(e3, e1)
    out = []
    for t in ts:
        entries = [_dot(e, t) for e in (e1, e2, e3)]
        out.append(sp.Matrix([sp.expand(x.to_sympy()) for x in entries] if exact else entries))
    return tuple(out)
