"""Which tiers apply to a design, in one place.

The exact tier needs a quadratic tower: every design entry must be an exact constructible
number (rationals, square roots, trig values SymPy writes with square roots). A design
with float entries, or with exact but non-constructible ones (cos(2/5), 2**(1/3)), has no
exact tier; the sampled tier still runs:

* float entries are replaced by their exact binary values (``Rational(0.5) = 1/2``,
  ``Rational(1.9)`` the double nearest 1.9): the same design, now written exactly, so the
  sampled tier checks the identities for exactly the numbers the user gave;
* non-constructible entries are replaced by rationals within 10^-60 of them (the
  identities then hold for a design that close to the given one; sampled at 50 digits
  this is the same check).

(Engineer "valid" adds a shared predicate for the exact tier; :func:`exact_tier_reason`
is the single call site to swap.)
"""

from __future__ import annotations

import mpmath
import sympy as sp

from origami_sym.errors import InexactDesignError

SURROGATE_DIGITS = 60


def exact_tier_reason(design):
    """None if the exact tier applies to ``design``, else the reason (one line)."""
    if not design.exact:
        return (f"n/a: design '{design.label}' has floating-point entries, exact verification needs exact entries "
                "(integers, fractions, sqrt, cos(pi/5)); the sampled tier uses their exact binary values")
    from origami_sym.kinematics.exact import ExactMechanism

    try:
        ExactMechanism(design)
    except InexactDesignError as exc:
        return f"n/a: {str(exc).split(';')[0]}; the sampled tier uses 60-digit rationals for such entries"
    return None


def _exact_value(x):
    """x itself if constructible-looking and exact; floats -> exact binary value; other
    numbers -> a rational within 10^-60."""
    floats = x.atoms(sp.Float)
    if floats:
        x = x.xreplace({f: sp.Rational(f) for f in floats})
    return x


def _rational_near(x):
    with mpmath.workdps(SURROGATE_DIGITS + 20):
        value = sp.N(x, SURROGATE_DIGITS + 20)
    return sp.Rational(str(value)).limit_denominator(10 ** (SURROGATE_DIGITS + 5))


def sampling_design(design):
    """A design with an exact tower for the sampled tier (``design`` itself when it has one)."""
    from origami_sym.designs.design import Design

    if exact_tier_reason(design) is None:
        return design
    convert = lambda vecs: None if vecs is None else [[_exact_value(x) for x in t] for t in vecs]
    t_r, source = convert(design.t_r), convert(design.source)
    candidate = Design.from_vectors(*t_r, label=design.label, parameters=design.parameters, validate=False,
                                    source=source)
    if exact_tier_reason(candidate) is None:
        return candidate
    near = lambda vecs: None if vecs is None else [[_rational_near(x) for x in t] for t in vecs]
    # the frame rotation of `source` is irrational in general: drop it, the rational vectors are the design
    return Design.from_vectors(*near(t_r), label=design.label, parameters=design.parameters, validate=False)
