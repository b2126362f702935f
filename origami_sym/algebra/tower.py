"""A tower of quadratic extensions of Q(s): exact arithmetic without floats.

Every quantity of the mechanism (Appendix A) is built from the design entries,
``cos(theta)``, ``sin(theta)`` and square roots. With ``s = tan(theta/2)`` this is
the field ``Q(s)[r_1][r_2]...[r_n]``, ``r_k^2 = D_k`` with ``D_k`` in the field
below. A level is only adjoined after proving ``D_k`` is *not* a square there
(otherwise the exact root is used), so every level is a genuine degree-2 field
extension and the representation ``a + b r_k`` is unique: an element is zero
if and only if its canonical form is zero. That is what makes "verified
exactly" a proof and "not zero" a disproof.

Numerically ``r_k = sign_k * sqrt(D_k)``; the sign is part of the level (the
mechanism branch of Lemma A.1 is a choice of sign).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import flint
import sympy as sp

from origami_sym.algebra.evaluate import numeric_sign
from origami_sym.algebra.ratfunc import RatFunc
from origami_sym.errors import TowerDepthError

S = sp.Symbol("s", real=True)

# Each constant square root of a DESIGN doubles the degree of every later quantity (the norms
# down to Q(s) grow ~3-4x per root; eight distinct roots of one design took 100 s). Towers that
# hold a design's entries (Tower(max_constant_levels=MAX_CONSTANT_LEVELS)) refuse more; the
# exact tier is then unavailable and numeric commands take the numeric path. Roots adjoined
# later by derived quantities (e.g. moduli of coupled Hessians) are not capped.
MAX_CONSTANT_LEVELS = 6


@dataclass
class Level:
    name: str
    D: Elem
    sign: int
    kind: str  # "constant" or "theta"
    dD: Elem | None = None  # dD/ds, cached
    half_log_derivative: Elem | None = None  # D'/(2D), cached
    symbol: sp.Symbol = field(default=None)


class Tower:
    """The list of adjoined square roots; elements refer to it by level index."""

    def __init__(self, max_constant_levels: int | None = None):
        self.levels: list[Level] = []
        self.max_constant_levels = max_constant_levels

    # element constructors -------------------------------------------------
    def rf(self, value: RatFunc) -> Elem:
        return Elem(self, 0, value, None)

    def const(self, value) -> Elem:
        return self.rf(RatFunc.constant(value))

    def s(self) -> Elem:
        return self.rf(RatFunc.s())

    def zero(self) -> Elem:
        return self.const(0)

    def one(self) -> Elem:
        return self.const(1)

    def cos_theta(self) -> Elem:
        s2 = RatFunc(flint.fmpq_poly([0, 0, 1]))
        one = RatFunc.constant(1)
        return self.rf((one - s2) / (one + s2))

    def sin_theta(self) -> Elem:
        return self.rf(RatFunc(flint.fmpq_poly([0, 2]), flint.fmpq_poly([1, 0, 1])))

    # square roots -------------------------------------------------------------
    def sqrt(self, D: Elem, name: str, kind: str, sign_at=None) -> Elem:
        """sqrt(D) as an element, adjoining a level only if D is not a square.

        ``sign_at(candidate)`` returns +1 or -1: the sign that makes the exact root
        ``candidate`` equal to the intended branch (for example, positive at the
        reference state). For a new level the same callable fixes ``sign``.
        """
        if D.is_zero():
            return self.zero()
        root = sqrt_in(D, D.tower_depth())
        if root is None and kind == "constant":
            root = self._denest(D, name, sign_at)
        if root is not None:
            sgn = sign_at(root) if sign_at else 1
            return root if sgn > 0 else -root
        cap = self.max_constant_levels
        if kind == "constant" and cap is not None and sum(lv.kind == "constant" for lv in self.levels) >= cap:
            raise TowerDepthError(
                f"the design needs more than {cap} distinct square roots of constants "
                f"(adjoining sqrt({sp.sstr(D.to_sympy())[:60]})); the exact tower is capped at "
                f"{cap} because its size grows about 4x per root"
            )
        level = Level(name=name, D=D, sign=1, kind=kind)
        self.levels.append(level)
        k = len(self.levels)
        elem = Elem(self, k, self.zero(), self.one())
        if sign_at is not None:
            level.sign = sign_at(elem)
        level.symbol = sp.Symbol(name, positive=True)
        return elem

    def _denest(self, D: Elem, name, sign_at):
        """sqrt(a + b rho) = p + b rho/(2p) with p^2 = (a + n)/2, n^2 = a^2 - b^2 rho^2.

        When the norm is a square this adjoins sqrt of a *lower* element instead of
        a nested radical (sqrt(3/2 + 3 sqrt(3)/4) becomes (3 sqrt(2) + sqrt(6))/4).
        """
        if D.k == 0:
            return None
        n = sqrt_in(D.norm(), D.k - 1)
        if n is None:
            return None
        for half in ((D.a + n) / 2, (D.a - n) / 2):
            if half.is_zero():
                continue
            if numeric_sign(half) > 0:
                p = self.sqrt(half, name, "constant", sign_at)
                return p + D.b / (2 * p) * Elem(self, D.k, self.zero(), self.one())
        return None

    def radical_values(self, s, convert, sqrt):
        """Numeric values of r_1..r_n at ``s`` (number type given by convert/sqrt)."""
        values = []
        for level in self.levels:
            d = level.D.evaluate(s, values, convert)
            values.append(level.sign * sqrt(d))
        return values

    def describe(self):
        return [
            {"name": lv.name, "kind": lv.kind, "sign": lv.sign}
            for lv in self.levels
        ]


class Elem:
    """``a + b r_k`` with ``a, b`` from the field below level ``k`` (k = 0: Q(s))."""

    __slots__ = ("tower", "k", "a", "b")

    def __init__(self, tower: Tower, k: int, a, b):
        self.tower = tower
        self.k = k
        self.a = a
        self.b = b

    # structure --------------------------------------------------------------
    def tower_depth(self) -> int:
        return len(self.tower.levels)

    def _split(self, k: int):
        """(a, b) of this element viewed at level k >= self.k."""
        if self.k == k:
            return self.a, self.b
        return self, self.tower.zero()

    @staticmethod
    def make(tower: Tower, k: int, a: Elem, b: Elem) -> Elem:
        if b.is_zero():
            return a
        return Elem(tower, k, a, b)

    def is_zero(self) -> bool:
        # canonical: a level-k element with b == 0 is always stored at a lower level
        return self.k == 0 and self.a.is_zero()

    # arithmetic ---------------------------------------------------------------
    def _coerce(self, other) -> Elem:
        if isinstance(other, Elem):
            return other
        if isinstance(other, (int, sp.Rational, flint.fmpq)):
            return self.tower.const(other)
        raise TypeError(f"cannot combine a tower element with {other!r}")

    def __add__(self, other):
        other = self._coerce(other)
        if other.is_zero():  # zeros are frequent (sparse systems); skip the walk down the levels
            return self
        if self.is_zero():
            return other
        k = max(self.k, other.k)
        if k == 0:
            return Elem(self.tower, 0, self.a + other.a, None)
        a1, b1 = self._split(k)
        a2, b2 = other._split(k)
        return Elem.make(self.tower, k, a1 + a2, b1 + b2)

    __radd__ = __add__

    def __neg__(self):
        if self.k == 0:
            return Elem(self.tower, 0, -self.a, None)
        return Elem(self.tower, self.k, -self.a, -self.b)

    def __sub__(self, other):
        return self + (-self._coerce(other))

    def __rsub__(self, other):
        return self._coerce(other) - self

    def __mul__(self, other):
        other = self._coerce(other)
        if self.is_zero() or other.is_zero():
            return self.tower.zero()
        k = max(self.k, other.k)
        if k == 0:
            return Elem(self.tower, 0, self.a * other.a, None)
        D = self.tower.levels[k - 1].D
        if self.k < k:
            return Elem.make(self.tower, k, self * other.a, self * other.b)
        if other.k < k:
            return Elem.make(self.tower, k, self.a * other, self.b * other)
        a1, b1, a2, b2 = self.a, self.b, other.a, other.b
        return Elem.make(self.tower, k, a1 * a2 + b1 * b2 * D, a1 * b2 + a2 * b1)

    __rmul__ = __mul__

    def conjugate(self) -> Elem:
        if self.k == 0:
            return self
        return Elem(self.tower, self.k, self.a, -self.b)

    def norm(self) -> Elem:
        """a^2 - b^2 D_k: the product with the conjugate, one level down."""
        if self.k == 0:
            return self
        D = self.tower.levels[self.k - 1].D
        return self.a * self.a - self.b * self.b * D

    def inverse(self) -> Elem:
        if self.is_zero():
            raise ZeroDivisionError("inverse of zero in the quadratic tower")
        if self.k == 0:
            return Elem(self.tower, 0, self.a.inverse(), None)
        n_inv = self.norm().inverse()
        return Elem.make(self.tower, self.k, self.a * n_inv, -(self.b * n_inv))

    def __truediv__(self, other):
        return self * self._coerce(other).inverse()

    def __rtruediv__(self, other):
        return self._coerce(other) * self.inverse()

    def __pow__(self, n: int):
        if n < 0:
            return self.inverse() ** (-n)
        result, base = self.tower.one(), self
        while n:
            if n & 1:
                result = result * base
            base = base * base
            n >>= 1
        return result

    def full_norm(self) -> RatFunc:
        """The norm down to Q(s): the product over all conjugates."""
        x = self
        while x.k > 0:
            x = x.norm()
        return x.a

    # calculus ---------------------------------------------------------------------
    def d_ds(self) -> Elem:
        if self.k == 0:
            return Elem(self.tower, 0, self.a.derivative(), None)
        level = self.tower.levels[self.k - 1]
        if level.half_log_derivative is None:
            level.dD = level.D.d_ds()
            level.half_log_derivative = level.dD / (2 * level.D)
        # (a + b r)' = a' + (b' + b D'/(2D)) r
        return Elem.make(
            self.tower, self.k, self.a.d_ds(), self.b.d_ds() + self.b * level.half_log_derivative
        )

    def d_dtheta(self) -> Elem:
        """d/dtheta = (1 + s^2)/2 d/ds for s = tan(theta/2)."""
        factor = self.tower.rf(RatFunc(flint.fmpq_poly([flint.fmpq(1, 2), 0, flint.fmpq(1, 2)])))
        return factor * self.d_ds()

    # evaluation and export -------------------------------------------------------
    def evaluate(self, s, radicals, convert):
        if self.k == 0:
            return self.a.evaluate(s, convert)
        return self.a.evaluate(s, radicals, convert) + self.b.evaluate(s, radicals, convert) * radicals[self.k - 1]

    def depends_on_s(self) -> bool:
        if self.k == 0:
            return not self.a.is_constant()
        return self.a.depends_on_s() or self.b.depends_on_s()

    def to_sympy(self, symbols=None) -> sp.Expr:
        """A SymPy expression in ``s``; ``symbols[k]`` stands for r_k (default: the
        explicit ``sign*sqrt(D_k)``)."""
        if self.k == 0:
            return self.a.to_sympy(S)
        if symbols is not None:
            r = symbols[self.k - 1]
        else:
            level = self.tower.levels[self.k - 1]
            r = level.sign * sp.sqrt(level.D.to_sympy())
        return self.a.to_sympy(symbols) + self.b.to_sympy(symbols) * r

    def __repr__(self):
        return f"Elem(level={self.k}, {self.to_sympy(symbols=[lv.symbol for lv in self.tower.levels])})"


def sqrt_in(x: Elem, depth: int) -> Elem | None:
    """An exact square root of ``x`` in the field with the first ``depth`` levels, or None."""
    if x.is_zero():
        return x
    if depth == 0:
        if x.k > 0:
            return None
        root = x.a.sqrt()
        return None if root is None else Elem(x.tower, 0, root, None)
    level = x.tower.levels[depth - 1]
    r = Elem(x.tower, depth, x.tower.zero(), x.tower.one())
    if x.k < depth:
        # x lives below: x = p^2 or x = D q^2 (then sqrt(x) = q r)
        root = sqrt_in(x, depth - 1)
        if root is not None:
            return root
        q = sqrt_in(x / level.D, depth - 1)
        return None if q is None else q * r
    a, b = x.a, x.b
    n = sqrt_in(x.norm(), depth - 1)
    if n is None:
        return None
    for candidate in ((a + n) / 2, (a - n) / 2):
        p = sqrt_in(candidate, depth - 1)
        if p is not None and not p.is_zero():
            return p + (b / (2 * p)) * r
    return None
