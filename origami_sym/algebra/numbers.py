"""Exact design constants (SymPy numbers) as elements of the quadratic tower.

Exact verification covers designs whose entries are *constructible* numbers:
integers, rationals, nested square roots, and cos/sin of angles SymPy can write
with square roots (pi/3, pi/5, pi/12, acos of a rational inside cos/sin, ...).
Anything else is refused (:class:`NonConstructibleError`) with a message saying which
entry is the problem; only the exact tier needs this, numeric commands do not.
"""

from __future__ import annotations

import sympy as sp

from origami_sym.algebra.evaluate import mpq as _mpq  # noqa: F401  (re-exported for callers)
from origami_sym.algebra.evaluate import numeric_sign
from origami_sym.algebra.tower import MAX_CONSTANT_LEVELS, Elem, Tower
from origami_sym.errors import InexactDesignError, NonConstructibleError

__all__ = ["is_constructible", "numeric_sign", "to_tower"]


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
        q = int(exp.q) if exp.is_Rational else 0
        if q > 1 and q & (q - 1) == 0:  # x**(p/2**k): k nested square roots (2**(1/4) = sqrt(sqrt(2)))
            root = _convert(base, tower, where)
            while q > 1:
                root = _sqrt_const(root, tower, where)
                q //= 2
            return root ** int(exp.p)
    if isinstance(expr, (sp.cos, sp.sin, sp.tan)):
        rewritten = expr.rewrite(sp.sqrt)
        if rewritten != expr and not rewritten.has(sp.cos, sp.sin, sp.tan):
            return _convert(rewritten, tower, where)
    raise NonConstructibleError(
        f"{where} {_short(expr)} is not a constructible number: the exact tower holds integers, "
        "rationals, (nested) square roots and trig values SymPy can write with square roots"
    )


def _short(expr, limit=80):
    text = sp.sstr(expr)
    return text if len(text) <= limit else text[:limit] + "..."


def _sqrt_const(D: Elem, tower: Tower, where) -> Elem:
    if D.depends_on_s():
        raise AssertionError("design constants do not depend on theta")
    if not D.is_zero() and numeric_sign(D) < 0:
        raise NonConstructibleError(f"{where}: square root of the negative number {_short(D.to_sympy())}")
    return tower.sqrt(D, name=f"c{len(tower.levels) + 1}", kind="constant", sign_at=numeric_sign)


def is_constructible(expr) -> bool:
    """Whether an exact real number converts into a quadratic tower within the depth cap."""
    try:
        to_tower(expr, Tower(MAX_CONSTANT_LEVELS))
    except InexactDesignError:
        return False
    return True
