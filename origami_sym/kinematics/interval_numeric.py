"""The mechanism interval of designs outside the exact tier: 60 digits, with error bounds.

Same definition as :mod:`origami_sym.kinematics.interval` (Lemma A.1, eq:MVPreserve): the
largest open interval around 0 on which Delta > 0 and every V_ijk keeps its reference
sign. The design's numbers are evaluated at 60 digits and the ends located from the
structure of Appendix A (the notation of :mod:`origami_sym.kinematics.numeric`):

* x(theta) = t1.t3d = A0 + R cos(theta - phi), so V_341 = |t4| R sin(theta - phi) vanishes
  exactly at theta = phi + k pi (closed form, well conditioned);
* Delta = (|t2|^2/|t1|^2)(x+ - x)(x - x-), so its zeros are theta = phi +- acos((x+- - A0)/R)
  (closed form), and V_123 = |t1| w = +-|t1| sqrt(Delta) vanishes with it;
* V_234 and V_412 are sampled on a grid up to the first of those ends and a sign change is
  refined by bisection to full precision.

Double roots. dDelta/dtheta = K x'(x+ + x- - 2x) with x' = -R sin(theta - phi), so a double
zero of Delta (the flat state of a Euclidean vertex) can only sit at a zero of V_341. There
the closed form acos(1 - O(noise)) would place it only to sqrt(noise) (1e-8 for doubles),
so the system Delta = 0, V_341 = 0 is solved instead: if |Delta| at the V_341 zero is within
the data noise, that zero is the end and the nearby split roots of Delta are dropped.

Error bounds. Each end carries ``error_bound`` = noise(f)/|f'(theta)| for the quantity f
that locates it, where noise(f) is the relative precision of the data (2^-47 for doubles:
a few ulp of rounding in the builders; 10^-50 for exact entries evaluated at 60 digits)
times f's natural scale. For a double root this is the bound of the system's solution, i.e.
it assumes the root is double (as it is for every Euclidean vertex); a design that is
non-Euclidean by less than the data noise is indistinguishable from one that is.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import mpmath
import sympy as sp

from origami_sym.designs.design import TRIPLES, Design, mp_value
from origami_sym.kinematics.endpoints import Endpoint, MechanismInterval

_DPS = 60
_GRID = 96  # samples of V_234, V_412 between 0 and the first closed-form end
_FLOAT_GUARD_BITS = 6  # doubles from the builders carry a few ulp of rounding


@dataclass
class _Vertex:
    t: list  # t1..t4 as mpf 3-lists
    K: mpmath.mpf
    A0: mpmath.mpf
    R: mpmath.mpf
    phi: mpmath.mpf
    x_plus: mpmath.mpf
    x_minus: mpmath.mpf
    sign_c0: int
    rel: mpmath.mpf  # relative noise of the data
    scale_V: mpmath.mpf
    scale_Delta: mpmath.mpf


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _lin(*terms):
    return [sum(c * v[i] for c, v in terms) for i in range(3)]


def data_precision(design: Design) -> mpmath.mpf:
    """Relative noise of the design's numbers: its Floats' precision, or 10^-50 if exact."""
    precs = [f._prec for t in design.intrinsic_vectors for x in t for f in sp.sympify(x).atoms(sp.Float)]
    exact_noise = mpmath.mpf(10) ** (-(_DPS - 10))
    if not precs:
        return exact_noise
    return max(exact_noise, mpmath.mpf(2) ** (_FLOAT_GUARD_BITS - min(precs)))


def _vertex(design: Design) -> _Vertex:
    t = [[mp_value(x, _DPS + 10) for x in row] for row in design.intrinsic_vectors]
    t1, t2, t3, t4 = t
    g = {(i, j): _dot(t[i - 1], t[j - 1]) for i in range(1, 5) for j in range(i, 5)}
    n4 = mpmath.sqrt(g[4, 4])
    a4 = [x / n4 for x in t4]
    c3 = [g[3, 4] / g[4, 4] * x for x in t4]
    a3, b3 = [p - q for p, q in zip(t3, c3)], _cross(a4, t3)
    X, Y = _dot(t1, a3), _dot(t1, b3)
    root = mpmath.sqrt((g[1, 1] * g[2, 2] - g[1, 2] ** 2) * (g[2, 2] * g[3, 3] - g[2, 3] ** 2))
    V123_r = _dot(t1, _cross(t2, t3))
    norms = [mpmath.sqrt(g[i, i]) for i in range(1, 5)]
    return _Vertex(
        t=t, K=g[2, 2] / g[1, 1], A0=_dot(t1, c3), R=mpmath.hypot(X, Y), phi=mpmath.atan2(Y, X),
        x_plus=(g[1, 2] * g[2, 3] + root) / g[2, 2], x_minus=(g[1, 2] * g[2, 3] - root) / g[2, 2],
        sign_c0=1 if V123_r > 0 else -1, rel=data_precision(design),
        scale_V=max(norms) ** 3, scale_Delta=g[2, 2] * g[3, 3],
    )


def _x(P, th):
    return P.A0 + P.R * mpmath.cos(th - P.phi)


def _delta(P, th):
    x = _x(P, th)
    return P.K * (P.x_plus - x) * (x - P.x_minus)


def _quantities(P, th):
    """{(i,j,k): V_ijk, "Delta": Delta} at theta on the branch (direct geometry, mpmath)."""
    t1, t2, t3, t4 = P.t
    n4 = mpmath.sqrt(_dot(t4, t4))
    a4 = [x / n4 for x in t4]
    c3 = [_dot(t3, t4) / _dot(t4, t4) * x for x in t4]
    t3d = _lin((1, c3), (mpmath.cos(th), [p - q for p, q in zip(t3, c3)]), (mpmath.sin(th), _cross(a4, t3)))
    n1 = mpmath.sqrt(_dot(t1, t1))
    p1 = [_dot(t2, t1) / _dot(t1, t1) * x for x in t1]
    perp1 = [p - q for p, q in zip(t2, p1)]
    side1 = [x / n1 for x in _cross(t1, t2)]
    b, c, d = _dot(perp1, t3d), _dot(side1, t3d), _dot(t2, t3) - _dot(p1, t3d)
    Delta = _delta(P, th)
    w = P.sign_c0 * mpmath.sqrt(max(Delta, 0))
    bc = b * b + c * c
    t2d = _lin((1, p1), ((b * d + c * w) / bc, perp1), ((c * d - b * w) / bc, side1))
    td = [t1, t2d, t3d, t4]
    out = {ijk: _dot(td[ijk[0] - 1], _cross(td[ijk[1] - 1], td[ijk[2] - 1])) for ijk in TRIPLES}
    out["Delta"] = Delta
    return out


def _derivative(f, th):
    h = mpmath.mpf(10) ** (-(_DPS // 3))
    return (f(th + h) - f(th - h)) / (2 * h)


def _bound(P, f, th, scale):
    """noise(f)/|f'(theta)| plus the working-precision floor."""
    slope = abs(_derivative(f, th))
    floor = mpmath.mpf(10) ** (-(_DPS - 15))
    if slope == 0:
        return mpmath.sqrt(P.rel)  # cannot happen for a simple root; stay honest if it does
    return 8 * P.rel * scale / slope + floor


def _in_direction(values, direction):
    return sorted((v for v in values if 0 < direction * v <= mpmath.pi * (1 + mpmath.mpf(10) ** -40)),
                  key=lambda v: direction * v)


def _closed_form_end(P, direction):
    """(theta, bound, spread, kind) of the first zero of V_341 or Delta in ``direction``.

    ``kind`` is "Delta", (3, 4, 1) or "double" (a double zero of Delta at the V_341 zero);
    ``spread`` > 0 only for "double": how far (sqrt of the noise) the data noise can move
    the zeros of the other quantities that meet there."""
    v341 = lambda th: P.R * mpmath.sin(th - P.phi)  # noqa: E731  (V_341/|t4|)
    theta_V = _in_direction([P.phi + k * mpmath.pi for k in range(-3, 4)], direction)[0]
    delta_zeros = []
    for target in (P.x_plus, P.x_minus):
        c = (target - P.A0) / P.R
        if abs(c) <= 1:
            rho = mpmath.acos(c)
            delta_zeros += [P.phi + sgn * rho + 2 * m * mpmath.pi for sgn in (1, -1) for m in range(-2, 3)]
    delta_zeros = _in_direction(delta_zeros, direction)
    noise_delta = 8 * P.rel * P.scale_Delta
    spread = mpmath.mpf(0)
    if abs(_delta(P, theta_V)) <= noise_delta:
        # a double zero of Delta at the V_341 zero, within the data noise: solve the system
        curvature = abs(_derivative(lambda th: _derivative(lambda u: _delta(P, u), th), theta_V))
        spread = 10 * mpmath.sqrt(4 * noise_delta / curvature) if curvature else mpmath.mpf(10) ** -10
        delta_zeros = [z for z in delta_zeros if abs(z - theta_V) > spread]
    if delta_zeros and direction * delta_zeros[0] < direction * theta_V:
        th = delta_zeros[0]
        return th, _bound(P, lambda u: _delta(P, u), th, P.scale_Delta), mpmath.mpf(0), "Delta"
    size_13 = mpmath.sqrt(_dot(P.t[0], P.t[0]) * _dot(P.t[2], P.t[2]))  # the size of t1.a3, t1.b3
    return theta_V, _bound(P, v341, theta_V, size_13), spread, ("double" if spread else (3, 4, 1))


def _bisect(f, lo, hi, sign_lo):
    for _ in range(4 * _DPS):
        mid = (lo + hi) / 2
        if mid in (lo, hi):
            break
        if sign_lo * f(mid) > 0:
            lo = mid
        else:
            hi = mid
    return (lo + hi) / 2


def _end(P, direction):
    """(theta, bound, kind) of the end in ``direction``: the closed-form end, or an earlier
    sign change of V_234 or V_412 (bisected to full precision)."""
    theta_c, bound, spread, kind = _closed_form_end(P, direction)
    # the last sample sits just inside the end: exactly at a flat or fully folded state t2d is
    # a 0/0 (b = c = 0) in the direct geometry
    last = theta_c * (1 - mpmath.sqrt(P.rel) / _GRID)
    reference = _quantities(P, mpmath.mpf(0))
    noise_V = 8 * P.rel * P.scale_V
    for key in ((2, 3, 4), (4, 1, 2)):
        sign = 1 if reference[key] > 0 else -1
        f = lambda th, key=key: _quantities(P, th)[key]  # noqa: E731
        previous = mpmath.mpf(0)
        for j in range(1, _GRID + 1):
            th = theta_c * j / _GRID if j < _GRID else last
            if sign * f(th) < -noise_V:
                root = _bisect(f, previous, th, sign)
                # at a double zero of Delta (flat state) every V_ijk vanishes too; for data with
                # rounding noise their zeros scatter by ~sqrt(noise) around it: the same event
                if direction * root < direction * theta_c and abs(root - theta_c) > spread:
                    theta_c, bound, kind = root, _bound(P, f, root, P.scale_V), key
                break
            previous = th
    return theta_c, bound, kind


def _vanishing(P, theta, kind):
    """The quantities that vanish at the end: the one that located it, plus any other within
    noise. V_123 = 0 (Delta = 0) together with V_341 = 0 makes t2 and t4 lie in the plane of
    t1 and t3, so at a double zero of Delta all four V_ijk vanish (flat or fully folded)."""
    if kind == "double":
        return sorted([*TRIPLES, "Delta"], key=str)
    located = {"Delta", (1, 2, 3)} if kind == "Delta" else {kind}
    values = _quantities(P, theta)
    tol = 1000 * mpmath.sqrt(P.rel)
    scales = {k: P.scale_V for k in TRIPLES}
    scales["Delta"] = P.scale_Delta
    return sorted(located | {k for k, v in values.items() if abs(v) <= tol * scales[k]}, key=str)


@lru_cache(maxsize=64)
def numeric_interval(design: Design):
    """(theta-, theta+) as a MechanismInterval whose ends carry ``error_bound`` (no closed forms)."""
    with mpmath.workdps(_DPS):
        P = _vertex(design)
        ends = []
        for direction in (-1, 1):
            theta, bound, kind = _end(P, direction)
            ends.append(Endpoint(theta=theta, exact=None, s_minimal_polynomial="n/a (numeric end)",
                                 vanishing=_vanishing(P, theta, kind), error_bound=bound))
    return MechanismInterval(minus=ends[0], plus=ends[1])
