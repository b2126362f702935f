"""Accuracy of the float64 NumericMechanism near the ends of (theta-, theta+).

For each design and each distance delta = 1e-3 ... 1e-12 from theta- and theta+, the
float64 state at theta = fl(theta_end -+ delta) is compared with the exact mechanism
(quadratic tower, origami_sym.kinematics.exact) evaluated at the same float theta with
50-digit mpmath. Reported: max relative error of |u|, |v|, nu and of the vectors u, v
(|x - x_ref|/|x_ref|). The column "naive" repeats |u|, |v|, nu with the textbook formulas
(Delta = b^2 + c^2 - d^2, u = t1 - t3, V_ijk as triple products) to show what the stable
forms of numeric.py buy.

The reference side of ``benchmarks/endpoint_accuracy.py`` (which prints the table) and of
tests/test_numeric_mechanism.py: the designs, the exact values and interval, the measurement.
"""

from __future__ import annotations

from functools import cache

import mpmath
import numpy as np
import sympy as sp

from origami_sym.designs import eggbox, from_sector_angles, miura
from origami_sym.designs.design import TRIPLES
from origami_sym.kinematics.exact import ExactMechanism
from origami_sym.kinematics.numeric import NumericMechanism

REF_DPS = 50
DELTAS = [10.0 ** -k for k in range(3, 13)]
EPS = float(np.finfo(float).eps)


def _generic():
    # Euclidean, not flat-foldable, unequal sector angles and lengths, u0.v0 != 0
    return from_sector_angles((sp.pi / 2, 2 * sp.pi / 5, 3 * sp.pi / 5, sp.pi / 2), (1, 2, sp.Rational(3, 2), 1),
                              sp.pi / 5, label="generic")


def _nonEuclidean():
    # sector angles sum to 31 pi/15 != 2 pi: Delta is not a square, the tower has a level w
    return from_sector_angles((2 * sp.pi / 5, sp.pi / 2, 2 * sp.pi / 3, sp.pi / 2), (1, sp.Rational(3, 2), 2, 1),
                              sp.pi / 3, label="non-Euclidean")


def _branch_loss():
    # sector angles sum to 29 pi/15: theta- is where the branch is lost (Delta has a simple zero,
    # V_123 = |t1| sqrt(Delta) ~ sqrt(delta))
    return from_sector_angles((sp.pi / 2, sp.pi / 3, 3 * sp.pi / 5, sp.pi / 2), (1, sp.Rational(3, 2), 1, 2),
                              sp.pi / 4, label="branch-loss")


DESIGNS = {
    "miura": (miura, lambda: (-mpmath.pi / 6, 5 * mpmath.pi / 6)),
    # with the preset's theta (change of the t4 dihedral) the Eggbox interval is
    # (acos(1/3) - pi, acos(1/3)): V_123 changes sign at acos(1/3) (checked by exact_interval)
    "eggbox": (eggbox, lambda: (mpmath.acos(mpmath.mpf(1) / 3) - mpmath.pi, mpmath.acos(mpmath.mpf(1) / 3))),
    "generic": (_generic, None),
    "non-Euclidean": (_nonEuclidean, None),
    "branch-loss": (_branch_loss, None),
}


@cache
def design(name):
    return DESIGNS[name][0]()


@cache
def exact_mechanism(name):
    return ExactMechanism(design(name))


def _conv(c):
    return mpmath.mpf(int(c.p)) / int(c.q)


def _radicals(M, theta):
    s = mpmath.tan(mpmath.mpf(theta) / 2)
    return s, M.tower.radical_values(s, _conv, mpmath.sqrt)


def exact_values(M, theta, keys=None, dps=REF_DPS):
    """Exact-tower quantities at ``theta`` (a float is taken exactly) as mpf (nested lists)."""
    with mpmath.workdps(dps):
        s, rv = _radicals(M, theta)
        E = lambda e: e.evaluate(s, rv, _conv)  # noqa: E731
        getters = {
            "t": lambda: [[E(x) for x in t] for t in M.t],
            "dt": lambda: [[E(x) for x in t] for t in M.dt],
            "u": lambda: [E(x) for x in M.u], "v": lambda: [E(x) for x in M.v],
            "du": lambda: [E(x) for x in M.du], "dv": lambda: [E(x) for x in M.dv],
            "V": lambda: [E(M.V(ijk)) for ijk in TRIPLES],
            "nu": lambda: E(M.poisson_ratio),
            "A_eff": lambda: [[E(x) for x in r] for r in M.A_eff],
            "norm_u": lambda: E(M.norm_u), "norm_v": lambda: mpmath.sqrt(E(M.v_sq)),
            "u_sq": lambda: E(M.u_sq), "v_sq": lambda: E(M.v_sq), "A": lambda: E(M.A),
            "gamma": lambda: mpmath.atan2(E(M.sin_gamma), E(M.cos_gamma)),
            "gamma_prime": lambda: E(M.gamma_prime),
        }
        return {k: getters[k]() for k in (keys or getters)}


def _inside(M, theta, refs):
    """theta in the closure-free mechanism set: Delta > 0 and every V_ijk has its reference sign."""
    s = mpmath.tan(mpmath.mpf(theta) / 2)
    rv = []
    for k, level in enumerate(M.tower.levels):  # radical_values, stopping at a negative radicand
        d = level.D.evaluate(s, rv, _conv)
        if d < 0:
            return False, (k, level.D)
        rv.append(level.sign * mpmath.sqrt(d))
    if M.Delta.evaluate(s, rv, _conv) <= 0:
        return False, ("Delta", M.Delta)
    for ijk in TRIPLES:
        if refs[ijk] * M.V(ijk).evaluate(s, rv, _conv) <= 0:
            return False, ("V", M.V(ijk))
    return True, None


def exact_interval(M, dps=REF_DPS, step="0.02"):
    """(theta-, theta+) from the exact tower: scan, bisect, then a bracketed root of the quantity
    that changes sign (a V_ijk, or Delta where the branch is lost)."""
    refs = M.reference_triple_signs()
    ends = []
    with mpmath.workdps(dps + 10):
        step = mpmath.mpf(step)
        for direction in (-1, 1):
            a = mpmath.mpf(0)
            while _inside(M, a + direction * step, refs)[0]:
                a += direction * step
                if abs(a) > mpmath.pi:
                    raise RuntimeError("no end of the interval found in (-pi, pi)")
            b = a + direction * step
            for _ in range(40):  # to ~1e-14
                mid = (a + b) / 2
                ok, _ = _inside(M, mid, refs)
                a, b = (mid, b) if ok else (a, mid)
            _, (kind, elem) = _inside(M, b, refs)

            def f(th):
                s, rv = _radicals(M, th)
                if isinstance(kind, int):  # the radicand of level `kind` (e.g. Delta of w)
                    rv = rv[:kind]
                return elem.evaluate(s, rv, _conv)

            root = mpmath.findroot(f, (a, b), solver="anderson", tol=mpmath.mpf(10) ** (-2 * dps))
            if not min(a, b) <= root <= max(a, b):
                raise RuntimeError(f"root {root} of {kind} left the bracket ({a}, {b})")
            ends.append(+root)
    return tuple(ends)


@cache
def interval(name):
    iv = DESIGNS[name][1]
    if iv is None:
        return exact_interval(exact_mechanism(name))
    with mpmath.workdps(REF_DPS + 10):
        return tuple(+x for x in iv())


# -- the textbook algorithm (for comparison only) ---------------------------------------------
def naive_state(t_r, theta):
    """|u|, |v|, nu from the direct formulas, float64, no stabilization."""
    t1, t2, t3, t4 = (np.array(t, dtype=float) for t in t_r)
    a4, a1 = t4 / np.linalg.norm(t4), t1 / np.linalg.norm(t1)
    P = np.dot(t3, a4) * a4
    t3d = P + np.cos(theta) * (t3 - P) + np.sin(theta) * np.cross(a4, t3)
    p1 = np.dot(t2, a1) * a1
    perp1, side1 = t2 - p1, np.cross(a1, t2)
    b, c, d = perp1 @ t3d, side1 @ t3d, t2 @ t3 - p1 @ t3d
    w = np.sign(side1 @ t3) * np.sqrt(max(b * b + c * c - d * d, 0.0))
    cg, sg = (b * d + c * w) / (b * b + c * c), (c * d - b * w) / (b * b + c * c)
    t2d = p1 + cg * perp1 + sg * side1
    u, v = t1 - t3d, t2d - t4
    V = [np.dot(x, np.cross(y, z)) for x, y, z in ((t1, t2d, t3d), (t2d, t3d, t4), (t3d, t4, t1), (t4, t1, t2d))]
    nu = (v @ v) / (u @ u) * V[2] * V[0] / (V[1] * V[3])
    return np.linalg.norm(u), np.linalg.norm(v), nu


def rel_err(got, ref):
    """|got - ref|/|ref| (vectors: Euclidean norms), with ref in mpf (50 digits)."""
    with mpmath.workdps(REF_DPS):
        g = np.atleast_1d(np.asarray(got, dtype=float)).ravel()
        r = np.atleast_1d(np.array(ref, dtype=object)).ravel()
        num = mpmath.sqrt(sum((mpmath.mpf(float(x)) - y) ** 2 for x, y in zip(g, r)))
        den = mpmath.sqrt(sum(y ** 2 for y in r))
        return float(num / den)


QUANTITIES = ("norm_u", "norm_v", "nu", "u", "v")


def measure(name, deltas=DELTAS, naive=False):
    """Rows (side, delta, theta, {quantity: rel. error}, naive errors or None)."""
    M, iv = exact_mechanism(name), interval(name)
    N = NumericMechanism(design(name), interval=iv)
    rows = []
    for side, end, sgn in (("theta-", iv[0], 1), ("theta+", iv[1], -1)):
        for delta in deltas:
            th = float(end + sgn * mpmath.mpf(delta))
            st = N.state(th)
            ref = exact_values(M, th, QUANTITIES)
            errs = {q: rel_err(getattr(st, q), ref[q]) for q in QUANTITIES}
            nv = None
            if naive:
                nu_, nv_, nn_ = naive_state(design(name).floats, th)
                nv = {"norm_u": rel_err(nu_, ref["norm_u"]), "norm_v": rel_err(nv_, ref["norm_v"]),
                      "nu": rel_err(nn_, ref["nu"])}
            rows.append((side, delta, th, errs, nv))
    return rows
