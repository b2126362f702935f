"""Placing an intrinsically valid vertex into the frame of eq:bravaisConstraints.

The rotation chosen is the unique Q in SO(3) with Q u0 = |u0| e1 and
Q (u0 x v0) = |u0 x v0| e3: u0 points along +e1, v0 lies in the upper half of
the e1-e2 plane. Exact constructible entries are computed in the quadratic
tower, so the output is in a canonical radical form. Every other input (floats,
exact entries the tower cannot hold) is rotated in mpmath (:func:`rotate_numeric`):
SymPy arithmetic on such trees swells without bound.
"""

from __future__ import annotations

import mpmath
import sympy as sp

from origami_sym.algebra.numbers import numeric_sign, to_tower
from origami_sym.algebra.tower import MAX_CONSTANT_LEVELS, Tower
from origami_sym.algebra.vec3 import cross as _cross
from origami_sym.algebra.vec3 import dot as _dot
from origami_sym.errors import DesignError


def canonical(expr):
    """A canonical radical form of an exact constructible number (floats pass through)."""
    expr = sp.sympify(expr)
    if expr.has(sp.Float):
        return expr
    return sp.expand(to_tower(expr, Tower(MAX_CONSTANT_LEVELS)).to_sympy())


def to_bravais_frame(t_r):
    """The four vectors rotated by the rotation Q of the module docstring."""
    """(Exact constructible entries only; see :func:`rotate_numeric` for the others.)"""
    T = Tower(MAX_CONSTANT_LEVELS)
    ts = [[to_tower(x, T) for x in t] for t in t_r]
    rotated = _rotate(ts, lambda x: T.sqrt(x, "c", "constant", numeric_sign), lambda x, ref: x.is_zero())
    return tuple(sp.Matrix([sp.expand(x.to_sympy()) for x in t]) for t in rotated)


def rotate_numeric(t_r):
    """The rotation of :func:`to_bravais_frame` for mpf vectors (the working precision)."""
    def is_zero(x, ref):
        return abs(x) <= mpmath.mpf(2) ** (20 - mpmath.mp.prec) * abs(ref)

    return _rotate([list(t) for t in t_r], mpmath.sqrt, is_zero)


def _rotate(ts, sqrt, is_zero):
    u0 = [a - b for a, b in zip(ts[0], ts[2])]
    v0 = [a - b for a, b in zip(ts[1], ts[3])]
    n = _cross(u0, v0)
    n_sq = _dot(n, n)
    if is_zero(n_sq, _dot(u0, u0) * _dot(v0, v0)):
        raise DesignError("eq:bravaisConstraints", "u0 = t1r - t3r and v0 = t2r - t4r are parallel",
                          hint="no lattice exists; check the crease vectors")
    norm_u0 = sqrt(_dot(u0, u0))
    area = sqrt(n_sq)
    e1 = [x / norm_u0 for x in u0]
    e3 = [x / area for x in n]
    e2 = _cross(e3, e1)
    return [[_dot(e, t) for e in (e1, e2, e3)] for t in ts]
