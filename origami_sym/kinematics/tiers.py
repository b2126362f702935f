"""Which tier a design can use: the exact quadratic tower, or numerics only.

Every design that passes validation works in every numeric command (eval, interval,
soft-mode, recovery, generate, run). Only exact *verification* and exact closed forms
need the design's numbers in a quadratic tower of Q; :func:`exact_tier_unavailable_reason`
says whether that holds and, if not, why - in words that fit any command (it names the
tier and the entry, and does not tell the user to switch tiers).
"""

from __future__ import annotations

from functools import lru_cache

import mpmath
import sympy as sp

from origami_sym.designs.design import Design
from origami_sym.errors import InexactDesignError

_RATIONAL_BITS = 80  # mantissa bits of the rational stand-ins of numeric entries (rationalized)
# exact rationals beyond this size make the tower's polynomial coefficients explode (a
# 3000-digit entry did not finish in minutes; 10**300 takes seconds)
MAX_EXACT_BITS = 1024


@lru_cache(maxsize=256)
def exact_tier_unavailable_reason(design: Design) -> str | None:
    """None if the exact tier applies to ``design``, else a one-line reason.

    The exact tier needs exact entries that are constructible (integers, rationals, nested
    square roots, trig values SymPy writes with square roots) and at most
    :data:`origami_sym.algebra.tower.MAX_CONSTANT_LEVELS` distinct constant square roots.
    """
    if design.numeric_reason is not None:
        return f"the exact tier needs a quadratic tower: {design.numeric_reason}"
    if not design.exact:
        floats = [sp.sstr(x) for t in design.t_r for x in t if x.has(sp.Float)]
        return ("the exact tier needs exact entries and this design has floating-point entries "
                f"(e.g. {floats[0] if floats else '?'}); write them exactly (1/2, sqrt(3)/2, cos(pi/5)) "
                "to use it")
    bits = max((max(abs(r.p).bit_length(), r.q.bit_length())
                for t in design.intrinsic_vectors for x in t for r in sp.sympify(x).atoms(sp.Rational)), default=1)
    if bits > MAX_EXACT_BITS:
        return (f"the exact tier is limited to rationals of {MAX_EXACT_BITS} bits (about "
                f"{int(MAX_EXACT_BITS * 0.30103)} digits) and this design has one of {bits} bits")
    from origami_sym.kinematics.exact import ExactMechanism

    try:
        ExactMechanism(design)
    except InexactDesignError as exc:
        return f"the exact tier needs a quadratic tower: {exc}"
    return None


def _rational(x):
    """An exact rational within 2^-80 (relative) of a real SymPy number; Floats exactly if short."""
    x = sp.sympify(x)
    if x.is_Rational:
        return x
    if x.is_Float and x._prec <= 64:
        return sp.Rational(x)  # the exact binary value of a double
    with mpmath.workdps(40):
        value = mpmath.mpf(sp.N(x, 40)._mpf_) if not x.is_zero else mpmath.mpf(0)
    with mpmath.workprec(_RATIONAL_BITS):
        value = +value
    sign, man, exp, _bc = value._mpf_
    magnitude = sp.Integer(man) * sp.Integer(2) ** exp
    return -magnitude if sign else magnitude


def rationalized(design: Design) -> Design:
    """``design`` itself if the exact tier applies, else an exact rational stand-in.

    The stand-in's entries are the Floats' exact binary values (doubles), or rationals
    within 2^-80 of the design's numbers: close enough that quantities evaluated from it
    in the exact tower agree with the design's to float64 accuracy away from the interval
    ends. It is for numeric evaluation only (never for proofs or closed forms).
    """
    if exact_tier_unavailable_reason(design) is None:
        return design
    rows = lambda vs: [[_rational(x) for x in t] for t in vs]  # noqa: E731
    source = None if design.source is None else tuple(sp.ImmutableMatrix(r) for r in rows(design.source))
    return Design.from_vectors(*rows(design.t_r), label=design.label, parameters=design.parameters,
                               validate=False, source=source)
