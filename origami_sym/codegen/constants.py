"""Pass 1 of code generation: lift theta-free subexpressions to named constants.

Every maximal theta-free subexpression of the construction becomes one named constant ``k<i>``
(exact SymPy value kept for the mpmath twin; float64 value = the 60-digit value rounded once).
Algebraic constants are first brought to their canonical quadratic-tower form, so equal
constants written differently share one name, and exact zeros vanish. Angles inside
``HalfSin``/``HalfCos`` become ``a<i>`` (split later into double-doubles). Integer and dyadic
literals stay: they are exact in binary.
"""

from __future__ import annotations

import mpmath
import sympy as sp

from origami_sym.codegen.printer import is_dyadic
from origami_sym.kinematics.symbolic import (
    THETA,
    HalfCos,
    HalfSin,
    Named,
    SqrtPos,
    _is_zero,
    named_value,
)

DPS = 60  # digits of every constant before it is rounded to float64


def _mp60(x):
    with mpmath.workdps(DPS + 10):
        return mpmath.mpf(str(sp.N(x, DPS + 10)))


class Lifter:
    """Replaces maximal theta-free subexpressions by named constants (see module doc)."""

    def __init__(self, rewrites=None):
        from origami_sym.algebra.tower import Tower

        self.rewrites = rewrites or {}  # exact identities applied first (mechanism.rewrites)

        self._tower = Tower()  # canonical forms of the algebraic constants (exact dedupe, zero test)
        self.consts = []  # (Symbol, exact value, mpf value)
        self._const_index = {}
        self.angles = []  # (Symbol, exact angle, mpf value)
        self._angle_index = {}
        self._dep = {}
        self._memo = {}

    def depends(self, e):
        r = self._dep.get(e)
        if r is None:
            r = self._dep[e] = e is THETA or any(self.depends(a) for a in e.args)
        return r

    def const(self, c):
        c = sp.sympify(c)
        if c.is_Integer or (c.is_Rational and is_dyadic(c)):
            return c
        if c.has(sp.Float):
            raise TypeError(f"inexact constant {c} in the construction")
        sym = self._const_index.get(c)
        if sym is not None:
            return sym
        canon = self._canonical(c)
        if canon is not None:
            if canon.is_Rational and (canon.is_Integer or is_dyadic(canon)):
                return canon
            c = canon
            sym = self._const_index.get(c)
            if sym is not None:
                return sym
        value = _mp60(c)
        if abs(value) < mpmath.mpf(10) ** (-40) and _is_zero(c):
            return sp.Integer(0)
        if value < 0:
            return -self.const(-c)
        sym = sp.Symbol(f"k{len(self.consts)}")
        self.consts.append((sym, c, value))
        self._const_index[c] = sym
        return sym

    def _canonical(self, c):
        """The canonical quadratic-tower form of an algebraic constant (None if transcendental)."""
        from origami_sym.algebra.numbers import to_tower

        try:
            return sp.sympify(to_tower(c, self._tower).to_sympy())
        except Exception:  # pi, atan2, acos, ...: not constructible, kept as given
            return None

    def angle(self, c):
        sym = self._angle_index.get(c)
        if sym is None:
            sym = sp.Symbol(f"a{len(self.angles)}")
            self.angles.append((sym, c, _mp60(c)))
            self._angle_index[c] = sym
        return sym

    def lift(self, e):
        r = self._memo.get(e)
        if r is None:
            r = self._memo[e] = self._lift(e)
        return r

    def _lift(self, e):
        if e in self.rewrites:
            return self.lift(self.rewrites[e])
        if not self.depends(e):
            return self.const(e)
        if e is THETA:
            return e
        if isinstance(e, (HalfSin, HalfCos)):
            th, c = e.args
            if th is not THETA or self.depends(c):
                raise TypeError(f"unexpected argument in {e}")
            return e.func(THETA, self.angle(c))
        if isinstance(e, Named):
            return self.lift(named_value(e))
        if isinstance(e, SqrtPos):
            return SqrtPos(self.lift(e.args[0]))
        if e.is_Pow:
            b, x = e.args
            if not (x.is_Rational and x.q in (1, 2)):
                raise TypeError(f"unsupported power {e}")
            return sp.Pow(self.lift(b), x)
        if e.is_Add or e.is_Mul:
            cs = [a for a in e.args if not self.depends(a)]
            ds = [self.lift(a) for a in e.args if self.depends(a)]
            return e.func(self.const(e.func(*cs)), *ds)
        raise TypeError(f"unsupported expression in the construction: {type(e).__name__}: {e}")


def reduce_angle(c):
    """c = c_r + 2 pi k with c_r in (-pi, pi]: (c_r, k)."""
    with mpmath.workdps(DPS + 10):
        k = int(mpmath.floor((c + mpmath.pi) / (2 * mpmath.pi)))
        cr = c - 2 * mpmath.pi * k
        if cr <= -mpmath.pi:
            cr, k = cr + 2 * mpmath.pi, k - 1
        return cr, k


def double_double(x):
    """Double-double split (hi, lo) of an mpf."""
    with mpmath.workdps(DPS + 10):
        hi = float(x)
        return hi, float(x - mpmath.mpf(hi))


def lift_constants(exprs, rewrites=None):
    """Lift every expression of ``exprs`` (a list of lists); returns (lifter, lifted lists)."""
    lifter = Lifter(rewrites)
    return lifter, [[lifter.lift(e) for e in ex] for ex in exprs]
