"""Exact univariate rational functions over Q, the base field Q(s) of the tower.

``s = tan(theta/2)`` makes ``cos(theta) = (1-s^2)/(1+s^2)`` and
``sin(theta) = 2s/(1+s^2)`` rational, so the mechanism of Appendix A lives in a
tower of quadratic extensions of Q(s) (see :mod:`origami_sym.algebra.tower`).
Arithmetic is done with FLINT polynomials; every value is kept in lowest terms
with a monic denominator, so equality of values is equality of representations.
"""

from __future__ import annotations

import flint
import sympy as sp

_ONE = flint.fmpq_poly([1])


def _as_poly(value) -> flint.fmpq_poly:
    if isinstance(value, flint.fmpq_poly):
        return value
    if isinstance(value, (int, flint.fmpz, flint.fmpq)):
        return flint.fmpq_poly([value])
    if isinstance(value, sp.Rational):
        return flint.fmpq_poly([flint.fmpq(int(value.p), int(value.q))])
    raise TypeError(f"cannot make a rational polynomial from {value!r}")


class RatFunc:
    """An element ``num/den`` of Q(s) in lowest terms, ``den`` monic."""

    __slots__ = ("num", "den")

    def __init__(self, num, den=None, _normalized=False):
        num = _as_poly(num)
        den = _ONE if den is None else _as_poly(den)
        if not _normalized:
            if den.is_zero():
                raise ZeroDivisionError("rational function with zero denominator")
            if num.is_zero():
                den = _ONE
            else:
                g = num.gcd(den)
                if not g.is_one():
                    num = num // g
                    den = den // g
                lead = den.leading_coefficient()
                if lead != 1:
                    num = num / lead
                    den = den / lead
        self.num = num
        self.den = den

    # construction helpers -------------------------------------------------
    @classmethod
    def constant(cls, value) -> RatFunc:
        return cls(_as_poly(value))

    @classmethod
    def s(cls) -> RatFunc:
        return cls(flint.fmpq_poly([0, 1]), _ONE, _normalized=True)

    # arithmetic -------------------------------------------------------------
    def __add__(self, other: RatFunc) -> RatFunc:
        # Henrici: with g = gcd(b, d), a/b + c/d = (a d/g + c b/g)/(b d/g), and only gcd(num, g)
        # can cancel; the full gcd of the product was the verification hot spot (issue 11)
        a, b, c, d = self.num, self.den, other.num, other.den
        if a.is_zero():
            return other
        if c.is_zero():
            return self
        if b == d:
            return RatFunc(a + c, b)
        g = b.gcd(d)
        if g.is_one():
            return RatFunc(a * d + c * b, b * d, _normalized=True)
        bg, dg = b // g, d // g
        num = a * dg + c * bg
        if num.is_zero():
            return RatFunc(num, _ONE, _normalized=True)
        h = num.gcd(g)
        den = bg * d
        if not h.is_one():
            num, den = num // h, den // h
        return RatFunc(num, den, _normalized=True)

    def __sub__(self, other: RatFunc) -> RatFunc:
        return self + (-other)

    def __neg__(self) -> RatFunc:
        return RatFunc(-self.num, self.den, _normalized=True)

    def __mul__(self, other: RatFunc) -> RatFunc:
        # cross-cancel gcd(a, d), gcd(c, b) of reduced inputs: the product is then reduced
        a, b, c, d = self.num, self.den, other.num, other.den
        if a.is_zero() or c.is_zero():
            return RatFunc(flint.fmpq_poly(), _ONE, _normalized=True)
        g1, g2 = a.gcd(d), c.gcd(b)
        if not g1.is_one():
            a, d = a // g1, d // g1
        if not g2.is_one():
            c, b = c // g2, b // g2
        return RatFunc(a * c, b * d, _normalized=True)

    def inverse(self) -> RatFunc:
        if self.num.is_zero():
            raise ZeroDivisionError("inverse of the zero rational function")
        return RatFunc(self.den, self.num)

    def __truediv__(self, other: RatFunc) -> RatFunc:
        return self * other.inverse()

    def __eq__(self, other) -> bool:
        return isinstance(other, RatFunc) and self.num == other.num and self.den == other.den

    def __hash__(self):
        return hash((str(self.num), str(self.den)))

    def is_zero(self) -> bool:
        return self.num.is_zero()

    def is_constant(self) -> bool:
        return self.num.degree() <= 0 and self.den.degree() == 0

    def derivative(self) -> RatFunc:
        """d/ds."""
        return RatFunc(
            self.num.derivative() * self.den - self.num * self.den.derivative(),
            self.den * self.den,
        )

    def sqrt(self) -> RatFunc | None:
        """The exact square root in Q(s) (leading coefficient > 0), or None."""
        if self.num.is_zero():
            return self
        try:
            n = self.num.sqrt()
            d = self.den.sqrt()
        except Exception:  # FLINT raises when the polynomial is not a square
            return None
        if n is None or d is None:
            return None
        return RatFunc(n, d)

    # evaluation and export ------------------------------------------------
    def coefficients(self):
        """(numerator, denominator) coefficient lists, lowest degree first, as fmpq."""
        return list(self.num.coeffs()), list(self.den.coeffs())

    def evaluate(self, s, convert):
        """Horner evaluation at ``s``; ``convert`` maps an fmpq to the number type."""
        num, den = self.coefficients()
        return _horner(num, s, convert) / _horner(den, s, convert)

    def to_sympy(self, symbol: sp.Symbol) -> sp.Expr:
        num, den = self.coefficients()
        to_rat = lambda c: sp.Rational(int(c.p), int(c.q))
        n = sum((to_rat(c) * symbol**i for i, c in enumerate(num)), sp.Integer(0))
        d = sum((to_rat(c) * symbol**i for i, c in enumerate(den)), sp.Integer(0))
        return n / d

    def __repr__(self):
        return f"RatFunc(({self.num})/({self.den}))"

    def __reduce__(self):
        # FLINT polynomials do not pickle; store exact coefficients as (p, q) integer pairs
        num, den = self.coefficients()
        pack = lambda cs: tuple((int(c.p), int(c.q)) for c in cs)
        return (_from_packed, (pack(num), pack(den)))


def _from_packed(num, den):
    poly = lambda cs: flint.fmpq_poly([flint.fmpq(p, q) for p, q in cs])
    return RatFunc(poly(num), poly(den), _normalized=True)


def _horner(coeffs, s, convert):
    if not coeffs:
        return convert(flint.fmpq(0)) * s if hasattr(s, "shape") else convert(flint.fmpq(0))
    acc = convert(coeffs[-1])
    for c in reversed(coeffs[:-1]):
        acc = acc * s + convert(c)
    return acc
