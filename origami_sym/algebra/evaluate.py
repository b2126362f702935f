"""Numeric values of quadratic-tower elements: the one exact-evaluation helper.

A tower element is exact; its *value* at a point ``s = tan(theta/2)`` needs the numeric
radicals r_1..r_n at that point (each r_k = sign_k sqrt(D_k(s)), computed level by level).
:class:`TowerPoint` computes them once and evaluates any number of elements (or nested
lists of elements) there; :func:`exact_value` is the one-shot form "element at theta to
N digits". :func:`numeric_sign` decides the sign of a nonzero element at a point with a
*relative* threshold (scale-free: multiplying a design by 1e-20 or 1e300 changes nothing)
and raises the working precision until the value is clear of the rounding noise.

This module imports nothing from the tower (it only calls methods of the objects it is
given), so :mod:`origami_sym.algebra.tower` can use :func:`numeric_sign` without a cycle.
"""

from __future__ import annotations

import mpmath

# numeric_sign starts at 60 digits and doubles up to this many before giving up
_START_DPS = 60
_MAX_DPS = 4000


def mpq(c) -> mpmath.mpf:
    """An exact rational (FLINT fmpq or SymPy Rational) as mpf at the working precision."""
    return mpmath.mpf(int(c.p)) / int(c.q)


def _sqrt_real(x):
    return mpmath.sqrt(x)


def _sqrt_complex(x):
    # past a branch end a radicand can be negative: continue into the complex numbers
    if isinstance(x, mpmath.mpc) or x < 0:
        return mpmath.sqrt(mpmath.mpc(x))
    return mpmath.sqrt(x)


class TowerPoint:
    """The radicals of ``tower`` at ``s`` (mpmath, the working precision), reusable.

    ``point = TowerPoint(tower, s)``; ``point(elem)`` is the value of ``elem`` at ``s`` and
    ``point(nested_list)`` maps over nested lists/tuples. ``complex_ok=True`` continues
    negative radicands into the complex numbers (for values past a branch end).
    """

    __slots__ = ("tower", "s", "radicals")

    def __init__(self, tower, s, complex_ok: bool = False):
        self.tower = tower
        self.s = s if isinstance(s, (mpmath.mpf, mpmath.mpc)) else mpmath.mpf(s)
        self.radicals = tower.radical_values(self.s, mpq, _sqrt_complex if complex_ok else _sqrt_real)

    def __call__(self, value):
        if isinstance(value, (list, tuple)):
            return [self(v) for v in value]
        return value.evaluate(self.s, self.radicals, mpq)

    def magnitude(self, elem):
        """|a| + |b| |r_k|, recursively: the size of the terms whose sum is the value (the
        scale against which rounding noise in ``self(elem)`` is measured)."""
        return _magnitude(elem, self.s, self.radicals)

    @classmethod
    def at_theta(cls, tower, theta, complex_ok: bool = False) -> TowerPoint:
        """The point s = tan(theta/2) for an angle ``theta`` (mpf, float, int or str)."""
        return cls(tower, mpmath.tan(mpmath.mpf(theta) / 2), complex_ok=complex_ok)


def exact_value(value, theta, dps: int = 50):
    """A tower element (or nested list of them) at ``theta``, correct to ``dps`` digits.

    Canonical forms a + b r can cancel heavily (spurious poles at zeros of conjugates, large
    rationals), so the value is computed at dps + 10 digits and again at twice that, doubling
    until two successive values agree to ``dps`` digits relative to the terms' size; then it
    is rounded once. A float ``theta`` is taken exactly (its binary value).
    """
    tower = _tower_of(value)
    prec_dps, previous = dps + 10, None
    while prec_dps <= _MAX_DPS:
        with mpmath.workdps(prec_dps):
            point = TowerPoint.at_theta(tower, theta)
            current = point(value)
            if previous is not None and _agree(previous, current, dps):
                with mpmath.workdps(dps):
                    return _round(current)
        previous, prec_dps = current, 2 * prec_dps
    raise ArithmeticError(f"the value at theta = {theta} did not settle to {dps} digits by {_MAX_DPS} digits")


def _agree(a, b, dps):
    if isinstance(a, list):
        return all(_agree(x, y, dps) for x, y in zip(a, b))
    return abs(a - b) <= mpmath.mpf(10) ** (-dps) * max(abs(a), abs(b), mpmath.mpf(10) ** (-dps))


def _tower_of(value):
    while isinstance(value, (list, tuple)):
        value = value[0]
    return value.tower


def _round(value):
    if isinstance(value, list):
        return [_round(v) for v in value]
    return +value


def _magnitude(elem, s, radicals):
    """|a| + |b| |r_k| recursively: the size of the terms whose sum is the value."""
    if elem.k == 0:
        return abs(elem.evaluate(s, radicals, mpq))
    r = abs(radicals[elem.k - 1])
    return _magnitude(elem.a, s, radicals) + _magnitude(elem.b, s, radicals) * r


def numeric_sign(elem, s=0) -> int:
    """+1 or -1: the sign of the value at ``s`` of a tower element that is not zero.

    The value is compared with the size of its own terms (``_magnitude``), not with an
    absolute threshold, and the precision is doubled until the value exceeds the
    rounding noise, so the answer does not depend on the scale of the design.
    """
    if elem.is_zero():
        raise ArithmeticError("the sign of zero is undefined")
    dps = _START_DPS
    while dps <= _MAX_DPS:
        with mpmath.workdps(dps):
            point = TowerPoint(elem.tower, mpmath.mpf(s) if not isinstance(s, mpmath.mpf) else s)
            value = point(elem)
            scale = _magnitude(elem, point.s, point.radicals)
            if abs(value) > scale * mpmath.mpf(2) ** (-(mpmath.mp.prec - 20)):
                return 1 if value > 0 else -1
        dps *= 2
    raise ArithmeticError(f"cannot fix the sign of a tower element at s = {s}: its value vanishes to "
                          f"{_MAX_DPS} digits relative to its terms")
