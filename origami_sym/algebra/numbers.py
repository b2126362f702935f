"""Exact design constants (SymPy numbers) as elements of the quadratic tower.

Exact verification covers designs whose entries are *constructible* numbers:
integers, rationals, nested square roots, and cos/sin of angles SymPy can write
with square roots (pi/3, pi/5, pi/12, acos of a rational inside cos/sin, ...).
Anything else is refused with a message saying which entry is the problem.
"""

from __future__ import annotations

import mpmath
import sympy as sp

from origami_sym.errors import InexactDesignError
from origami_sym.algebra.tower import Elem, Tower

_DPS = 60


def numeric_sign(elem: Elem, s=0) -> int:
    """Sign of an element's value at ``s`` (50+ digits); raises if it is ~0."""
    with mpmath.workdps(_DPS):
        radicals = elem.tower.radical_values(mpmath.mpf(s), _mpq, mpmath.sqrt)
        value = elem.evaluate(mpmath.mpf(s), radicals, _mpq)
        if abs(value) < mpmath.mpf(10) ** (-40):
            raise ArithmeticError("cannot fix the sign of a radical that vanishes at the reference point")
        return 1 if value > 0 else -1


def _mpq(c):
    return mpmath.mpf(int(c.p)) / int(c.q)


def to_tower(expr, tower: Tower, where: str = "entry") -> Elem:
    """Convert a real constructible SymPy number into an element of ``tower``."""
    expr = sp.sympify(expr)
    if expr.has(sp.Float):
        raise InexactDesignError(f"{where} {expr} is a floating-point number; exact verification needs exact entries")
    return _convert(expr, tower, where)


def _convert(expr, tower, where):
    # SymPy trees of framed vectors repeat the same radicals many times
    cache = tower.__dict__.setdefault("_sympy_cache", {})
    hit = cache.get(expr)
    if hit is None:
        hit = cache[expr] = _convert_uncached(expr, tower, where)
    return hit


def _convert_uncached(expr, tower, where):
    if expr.is_Rational:
        return tower.const(expr)
    if expr.is_Add:
        out = tower.zero()
        for arg in expr.args:
            out = out + _convert(arg, tower, where)
        return out
    if expr.is_Mul:
        out = tower.one()
        for arg in expr.args:
            out = out * _convert(arg, tower, where)
        return out
    if expr.is_Pow:
        base, exp = expr.args
        if exp.is_Integer:
            return _convert(base, tower, where) ** int(exp)
        if exp.is_Rational and exp.q == 2:
            root = _sqrt_const(_convert(base, tower, where), tower, base, where)
            return root ** int(exp.p)
    if isinstance(expr, (sp.cos, sp.sin, sp.tan)):
        rewritten = expr.rewrite(sp.sqrt)
        if rewritten != expr and not rewritten.has(sp.cos, sp.sin, sp.tan):
            return _convert(rewritten, tower, where)
    raise InexactDesignError(
        f"{where} {expr} is not a constructible number (nested square roots of rationals); "
        "exact verification supports integers, rationals, square roots and trig values SymPy "
        "can write with square roots; use the sampled tier for this design"
    )


def _sqrt_const(D: Elem, tower: Tower, base_expr, where) -> Elem:
    if D.depends_on_s():
        raise AssertionError("design constants do not depend on theta")
    with mpmath.workdps(_DPS):
        value = sp.N(base_expr, _DPS)
    if value < 0:
        raise InexactDesignError(f"{where}: square root of the negative number {base_expr}")
    return tower.sqrt(D, name=f"c{len(tower.levels) + 1}", kind="constant", sign_at=numeric_sign)
