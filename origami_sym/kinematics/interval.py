"""The mechanism interval (theta-, theta+) of Lemma A.1 / eq:MVPreserve.

(theta-, theta+) is the largest open interval around 0 on which the branch
gamma(theta) of :mod:`origami_sym.kinematics.exact` exists (Delta > 0) and all
four V_ijk(theta) keep their reference signs. Every V_ijk and Delta is an element
of the quadratic tower, so the candidate endpoints are real roots (in
s = tan(theta/2)) of their norms down to Q(s): integer polynomials whose real
roots FLINT isolates with certified error bounds. A candidate ends the interval
only if the quantity on the actual branch vanishes there (checked at 60 digits;
conjugate branches also produce roots of the norm). Endpoints whose minimal
polynomial over Q has degree <= 2 get a closed form, the others are reported to
50 significant digits. Designs outside the exact tier (float entries, exact entries
the tower cannot hold; see :func:`~origami_sym.kinematics.tiers.exact_tier_unavailable_reason`)
take :func:`~origami_sym.kinematics.interval_numeric.numeric_interval`: 60 digits,
double roots solved as a system, and an error bound on each end.
"""

from __future__ import annotations

from functools import lru_cache

import flint
import mpmath
import sympy as sp

from origami_sym.algebra.evaluate import TowerPoint
from origami_sym.designs.design import TRIPLES, Design
from origami_sym.kinematics.endpoints import REASONS, Endpoint, MechanismInterval  # noqa: F401 (re-exported)
from origami_sym.kinematics.interval_numeric import numeric_interval
from origami_sym.kinematics.tiers import exact_tier_unavailable_reason

_DPS = 60
_ZERO_TOL = mpmath.mpf(10) ** (-45)


def mechanism_interval(design: Design) -> MechanismInterval:
    """(theta-, theta+) with closed forms where they exist and the reason for each end.

    Exact-tier designs: certified roots in the quadratic tower. Every other design: the
    60-digit numeric ends of :func:`numeric_interval`, each with an ``error_bound``.
    """
    if exact_tier_unavailable_reason(design) is None:
        return _interval_cached(design)
    return numeric_interval(design)


@lru_cache(maxsize=64)
def _interval_cached(design: Design) -> MechanismInterval:
    from origami_sym.kinematics.exact import ExactMechanism

    mech = ExactMechanism(design)
    quantities = {ijk: mech.V(ijk) for ijk in TRIPLES}
    quantities["Delta"] = mech.Delta
    candidates = []  # (s value, factor, key)
    for key, elem in quantities.items():
        for root, factor in _real_roots(elem.full_norm().num):
            candidates.append((root, factor, key))
    with mpmath.workdps(_DPS):
        candidates.sort(key=lambda c: c[0])
        return MechanismInterval(
            minus=_first_event(mech, quantities, [c for c in candidates if c[0] < 0][::-1], -1),
            plus=_first_event(mech, quantities, [c for c in candidates if c[0] > 0], +1),
        )


def _real_roots(poly: flint.fmpq_poly):
    """Real roots of a rational polynomial as (mpf, irreducible integer factor)."""
    if poly.degree() <= 0:
        return []
    z = flint.fmpz_poly([int((c * poly.denom()).p) for c in poly.coeffs()])
    old = flint.ctx.dps
    flint.ctx.dps = _DPS + 10
    try:
        out = []
        for factor, _mult in z.factor()[1]:
            for root, _m in factor.complex_roots():
                if root.imag == 0:
                    with mpmath.workdps(_DPS + 10):
                        out.append((mpmath.mpf(root.real.str(_DPS + 5, radius=False)), factor))
        return out
    finally:
        flint.ctx.dps = old


def _value(mech, elem, s):
    # past the end of the branch Delta < 0: the radical (and what depends on it) is complex
    return TowerPoint(mech.tower, s, complex_ok=True)(elem)


def _first_event(mech, quantities, ordered, direction) -> Endpoint:
    scales = {key: abs(_value(mech, q, mpmath.mpf(0))) or mpmath.mpf(1) for key, q in quantities.items()}
    for root, factor, key in ordered:
        value = _value(mech, quantities[key], root)
        if abs(value) <= _ZERO_TOL * scales[key]:
            vanishing = sorted(
                {k for r, f, k in ordered if abs(r - root) < mpmath.mpf(10) ** (-40)
                 and abs(_value(mech, quantities[k], root)) <= _ZERO_TOL * scales[k]},
                key=str,
            )
            theta = 2 * mpmath.atan(root)
            return Endpoint(theta=theta, exact=_closed_form(factor, root), s_minimal_polynomial=str(factor),
                            vanishing=vanishing)
    # V_341 = A cos(theta) + B sin(theta) always vanishes within a half-turn, so this
    # is reached only when the root sits at s = infinity: theta = +-pi.
    return Endpoint(theta=direction * mpmath.pi, exact=direction * sp.pi, s_minimal_polynomial="(s = infinity)",
                    vanishing=[(3, 4, 1)])


def _closed_form(factor: flint.fmpz_poly, root) -> sp.Expr | None:
    s = sp.Symbol("s")
    poly = sp.Poly([sp.Integer(int(c)) for c in reversed(factor.coeffs())], s)
    rational_pi = _as_rational_multiple_of_pi(poly, root)
    if rational_pi is not None:
        return rational_pi
    if factor.degree() > 2:
        return None
    for r in sp.roots(poly.as_expr(), s):
        if abs(sp.N(r, _DPS) - sp.Float(mpmath.nstr(root, _DPS), _DPS)) < 1e-40:
            return _nicest_angle(r)
    return None


def _as_rational_multiple_of_pi(poly: sp.Poly, root) -> sp.Expr | None:
    """theta = (p/q) pi if tan(theta/2) has exactly the minimal polynomial ``poly``.

    The guess p/q comes from the 60-digit value; it is accepted only after the
    exact check minimal_polynomial(tan(p pi/(2q))) == poly (up to a constant).
    """
    from fractions import Fraction

    with mpmath.workdps(_DPS):
        ratio = 2 * mpmath.atan(root) / mpmath.pi
        guess = Fraction(mpmath.nstr(ratio, 50)).limit_denominator(120)
        if abs(ratio - mpmath.mpf(guess.numerator) / guess.denominator) > mpmath.mpf(10) ** (-40):
            return None
    angle = sp.Rational(guess.numerator, guess.denominator) * sp.pi
    s = poly.gen
    minpoly = sp.Poly(sp.minimal_polynomial(sp.tan(angle / 2), s), s)
    if minpoly.degree() != poly.degree() or sp.Poly(poly.monic().as_expr() - minpoly.monic().as_expr(), s).is_zero is False:
        return None
    return angle


def _nicest_angle(s_root: sp.Expr) -> sp.Expr:
    """theta = 2 atan(s), or +-acos(cos theta) when that is shorter (e.g. -acos(1/3))."""
    candidates = [2 * sp.atan(s_root)]
    cos_theta = sp.radsimp((1 - s_root**2) / (1 + s_root**2))
    sign = 1 if sp.N(s_root) > 0 else -1
    candidates.append(sign * sp.acos(cos_theta))
    if cos_theta.is_Rational and cos_theta < 0:
        candidates.append(sign * (sp.pi - sp.acos(-cos_theta)))  # pi - acos(1/3) reads better than acos(-1/3)
    return min(candidates, key=lambda e: (sp.count_ops(e) - 2 * ("acos(-" not in str(e)), len(str(e))))
