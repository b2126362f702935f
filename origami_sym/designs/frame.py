"""Placing an intrinsically valid vertex into the frame of eq:bravaisConstraints.

The rotation chosen is the unique Q in SO(3) with Q u0 = |u0| e1 and
Q (u0 x v0) = |u0 x v0| e3: u0 points along +e1, v0 lies in the upper half of
the e1-e2 plane. Entries stay exact (square roots are denested through the
quadratic tower, so the output is in a canonical radical form).
"""

from __future__ import annotations

import sympy as sp

from origami_sym.algebra.numbers import to_tower
from origami_sym.algebra.tower import Tower
from origami_sym.errors import DesignError


def canonical(expr):
    """A canonical radical form of an exact constructible number (floats pass through)."""
    expr = sp.sympify(expr)
    if expr.has(sp.Float):
        return expr
    tower = Tower()
    elem = to_tower(expr, tower)
    return sp.expand(elem.to_sympy())


def bravais_rotation(t_r):
    """Rows (e1', e2', e3') of the rotation of the module docstring."""
    t1, t2, t3, t4 = (sp.Matrix(t) for t in t_r)
    u0, v0 = t1 - t3, t2 - t4
    n = u0.cross(v0)
    if all(canonical(x) == 0 for x in n):
        raise DesignError("eq:bravaisConstraints", "u0 = t1r - t3r and v0 = t2r - t4r are parallel",
                          hint="no lattice exists; check the crease vectors")
    e1 = u0 / sp.sqrt(u0.dot(u0))
    e3 = n / sp.sqrt(n.dot(n))
    e2 = e3.cross(e1)
    return sp.Matrix.vstack(e1.T, e2.T, e3.T)


def to_bravais_frame(t_r):
    """The four vectors rotated by :func:`bravais_rotation`, entries in canonical form."""
    Q = bravais_rotation(t_r)
    return tuple(sp.Matrix([canonical(x) for x in Q * sp.Matrix(t)]) for t in t_r)
