"""Jet polynomials: formal variables outside the quadratic tower, tower-element coefficients.

Sec. 5 states identities "identically in the jet" of (theta, kappa, tau) at a point: the
jet entries (kappa, tau, nabla_0 theta, their derivatives, ...) are independent formal
variables. A :class:`Jet` is a polynomial in such variables whose coefficients are
elements of the design's tower, so an identity in the jet is decided coefficient by
coefficient, exactly (:func:`jet_items` lists the coefficients to compare).
"""

from __future__ import annotations


class Jet:
    """A polynomial in named formal variables with coefficients in the tower.

    Monomials are sorted tuples of variable names (with repetition); ``terms`` maps
    monomial -> :class:`~origami_sym.algebra.tower.Elem`. The variables never enter
    the tower, so comparing coefficients is an exact (and complete) test.
    """

    __slots__ = ("tower", "terms")

    def __init__(self, tower, terms=None):
        self.tower = tower
        self.terms = {k: v for k, v in (terms or {}).items() if not v.is_zero()}

    @classmethod
    def const(cls, tower, c):
        c = c if hasattr(c, "is_zero") else tower.const(c)
        return cls(tower, {(): c})

    @classmethod
    def var(cls, tower, name):
        return cls(tower, {(name,): tower.one()})

    def _lift(self, other):
        if isinstance(other, Jet):
            return other
        return Jet.const(self.tower, other)

    def __add__(self, other):
        other = self._lift(other)
        out = dict(self.terms)
        for k, v in other.terms.items():
            out[k] = out[k] + v if k in out else v
        return Jet(self.tower, out)

    __radd__ = __add__

    def __neg__(self):
        return Jet(self.tower, {k: -v for k, v in self.terms.items()})

    def __sub__(self, other):
        return self + (-self._lift(other))

    def __rsub__(self, other):
        return self._lift(other) - self

    def __mul__(self, other):
        if not isinstance(other, Jet):
            c = other if hasattr(other, "is_zero") else self.tower.const(other)
            return Jet(self.tower, {k: v * c for k, v in self.terms.items()})
        out = {}
        for k1, v1 in self.terms.items():
            for k2, v2 in other.terms.items():
                k = tuple(sorted(k1 + k2))
                p = v1 * v2
                out[k] = out[k] + p if k in out else p
        return Jet(self.tower, out)

    __rmul__ = __mul__

    def is_zero(self):
        return not self.terms

    def d_dtheta_coefficients(self):
        return Jet(self.tower, {k: v.d_dtheta() for k, v in self.terms.items()})

    def total_derivative(self, theta_rate, rules):
        """d/dx along a direction: coefficients depend on theta (rate ``theta_rate``,
        a Jet), variables x -> rules[x] (Jets). Unknown variables raise KeyError."""
        out = Jet(self.tower)
        for mono, c in self.terms.items():
            rest = Jet(self.tower, {mono: c.d_dtheta()})
            out = out + rest * theta_rate
            for i, name in enumerate(mono):
                others = mono[:i] + mono[i + 1:]
                out = out + Jet(self.tower, {others: c}) * rules[name]
        return out

    def substitute(self, mapping):
        """Compose: each variable x -> mapping[x] (a Jet); unmapped variables stay."""
        out = Jet(self.tower)
        for mono, c in self.terms.items():
            term = Jet.const(self.tower, c)
            for name in mono:
                term = term * (mapping[name] if name in mapping else Jet.var(self.tower, name))
            out = out + term
        return out

    def coefficient(self, mono):
        return self.terms.get(tuple(sorted(mono)), self.tower.zero())


def jet_items(name, lhs, rhs):
    """Residual items lhs == rhs coefficient by coefficient (every monomial of either side)."""
    monos = sorted(set(lhs.terms) | set(rhs.terms), key=lambda m: (len(m), m))
    if not monos:
        monos = [()]
    return [(f"{name} [{'*'.join(m) or '1'}]", lhs.coefficient(m), rhs.coefficient(m)) for m in monos]


def jet_vars(tower, names):
    """The formal variables ``names`` as Jets."""
    return [Jet.var(tower, n) for n in names]
