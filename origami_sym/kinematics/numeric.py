"""Fast numeric mechanism t_i(theta) of Appendix A: direct geometry, closed-form derivatives.

A second, independent algorithm for the mechanism of :mod:`origami_sym.kinematics.exact`
(same branch, same gauge), vectorized over theta, for float64 (default) or mpmath
(``dps=...``) from ONE implementation: the formulas below are written once against a
tiny backend namespace (``_Float64`` / ``_MP``).

Construction (eq:fixVectors - eq:MechConstruct2). With a4 = t4/|t4|, c3 = (t3.a4) a4,
a3 = t3 - c3, b3 = a4 x t3, t3d = R_{t4}(theta) t3 = c3 + cos(theta) a3 + sin(theta) b3.
Everything scalar depends on theta through the trigonometric linear forms
E0 + E1 cos(theta - eps) (class ``_TrigLinear``), e.g. x = t1.t3d = A0 + R cos(theta - phi):

* |u_d|^2 = |t1|^2 + |t3|^2 - 2x,  q = t1.u_d = |t1|^2 - x,  u_d.u_d' = V_341/|t4| = R sin(theta - phi);
* Delta = b^2 + c^2 - d^2 = (|t2|^2/|t1|^2) (x+ - x)(x - x-), x+- = (g12 g23 +- |t1xt2||t2xt3|)/|t2|^2
  (the roots: t1, t2, t3d coplanar), and w = sign(c(0)) sqrt(Delta) = V_123/|t1| (= df_comp/dgamma);
* gamma = atan2(c d - b w, b d + c w) with b = -perp1.u_d, c = -side1.u_d, d = g23 - g12 + p1.u_d
  (the b, c, d of exact.py, rewritten through u_d = t1 - t3d).

Stability (details and measurements: docs/accuracy-endpoints.md). Near theta+- quantities
vanish (V_ijk at flat states, |u| or |v| at flat-folded states, Delta doubly at Euclidean flat
states), where the textbook forms fail: b^2 + c^2 - d^2 has absolute error eps, so at a double
zero w = sqrt(Delta) is wrong by sqrt(eps); u = t1 - t3 and triple products lose eps/delta. So:

* each linear form is a same-signed sum s + 2E1 sin^2((theta - c)/2) or a product over its
  roots -2E1 sin((theta - r1)/2) sin((theta - r2)/2); theta - c is formed in double-double from
  constants computed to >= 40 digits;
* u_d = m + 2 sin^2(z/2) a3' - sin(z) b3' (z = theta - phi; a3', b3' = a3, b3 turned by phi;
  m = t1 - t3d(phi), zero when |u| reaches 0);
* t2d = alpha t1 + beta u_d + kappa (t1 x u_d) from its invariants t2d.t1 = g12, t2d.u_d =
  g12 - g23, t2d.(t1 x u_d) = V_123 (this is R_{t1r}(gamma) t2r, same branch); v_d = t2d - t4
  from coefficient differences (t1.v0, u0.v0, V_123 + V_341); V_234, V_412 are combinations of
  V_123 and V_341 (see ``_core``);
* gauge closed forms: u = |u_d| f1, v = ((u0.v0) f1 + A f2)/|u_d| (A = |u_d x v_d|, u.v = u0.v0 is
  constant), u.u' = V_341/|t4|, v.v' = -gamma' V_412/|t1| (proof of Lemma SignsLemma), and
  (A/|u|)' = |u| (v.v' + (u0.v0)^2 (u.u')/|u|^4)/A;
* e1' = (w1 x e1)/|u_d|^2, e3' = (w3 x e3)/|n|^2 with w1 = u_d x u_d', w2 = v_d x v_d' and
  w3 = n x n' = (u_d.w2) u_d + (v_d.w1) v_d, each in a cancellation-free form.

Public API: ``NumericMechanism(design, dps=None, interval=None).state(theta, outside="raise")``
returns a :class:`MechanismState`.
"""

from __future__ import annotations

from dataclasses import dataclass

import mpmath
import numpy as np
import sympy as sp

from origami_sym.algebra.vec3 import cross_last as cross
from origami_sym.algebra.vec3 import dot_last as dot
from origami_sym.designs.design import Design
from origami_sym.errors import DesignError, IntervalError

_CONST_DPS = 40  # design constants are computed at max(_CONST_DPS, dps + 20) digits


# powers of length of the state's entries (the rest - nu, gamma, gamma', A_eff - are scale-free)
_LENGTH_DIMENSION = {"t": 1, "dt": 1, "u": 1, "v": 1, "du": 1, "dv": 1, "u_sq": 2, "v_sq": 2, "u_dot_v": 2,
                     "norm_u": 1, "norm_v": 1, "A": 2, "V": 3}


# -- backends ----------------------------------------------------------------------------
class _Float64:
    name, dtype, dps, nan = "float64", float, 16, np.nan
    sin, sqrt, atan2, isfinite = np.sin, np.sqrt, np.arctan2, np.isfinite

    def const(self, x):
        return float(x)

    def asarray(self, theta):
        return np.asarray(theta, dtype=float)


class _MP:
    name, dtype = "mpmath", object
    sin, sqrt, atan2 = (np.frompyfunc(f, n, 1) for f, n in ((mpmath.sin, 1), (mpmath.sqrt, 1), (mpmath.atan2, 2)))
    nan = mpmath.nan

    def __init__(self, dps):
        self.dps = int(dps)

    def const(self, x):
        with mpmath.workdps(self.dps):
            return +mpmath.mpf(x)

    def asarray(self, theta):
        a = np.asarray(theta, dtype=object)
        out = np.empty(a.shape, dtype=object)
        with mpmath.workdps(self.dps):
            for idx in np.ndindex(a.shape):
                out[idx] = +mpmath.mpf(a[idx])
        return out

    def isfinite(self, a):
        return np.vectorize(mpmath.isfinite, otypes=[bool])(a) if a.size else np.ones(a.shape, bool)


# -- vector helpers (trailing axis 3; works for float and object arrays) ------------------
def _col(s):
    return s[..., None]


class _Shift:
    """theta -> sin((theta - c)/2) for a constant c, accurate when theta ~ c.

    c = c_r + 2 pi k with c_r in (-pi, pi]; sin((theta - c)/2) = (-1)^k sin((theta - c_r)/2),
    and theta - c_r = (theta - hi) - lo with c_r = hi + lo (double-double in the backend).
    """

    def __init__(self, c, ns):
        k = int(mpmath.floor((c + mpmath.pi) / (2 * mpmath.pi)))
        cr = c - 2 * mpmath.pi * k
        if cr <= -mpmath.pi:
            cr, k = cr + 2 * mpmath.pi, k - 1
        self.sign = -1 if k % 2 else 1
        self.hi = ns.const(cr)
        self.lo = ns.const(cr - mpmath.mpf(self.hi))
        self.ns = ns

    def __call__(self, theta):
        return self.sign * self.ns.sin(((theta - self.hi) - self.lo) / 2)


class _TrigLinear:
    """P(theta) = E0 + E1 cos(theta - eps) in a cancellation-free half-angle form."""

    def __init__(self, E0, E1, eps, ns):
        if E1 < 0:
            E1, eps = -E1, eps + mpmath.pi
        self.E1, self.two_E1 = ns.const(E1), ns.const(2 * E1)
        self.s_eps, self.s_eps_pi = _Shift(eps, ns), _Shift(eps - mpmath.pi, ns)
        if E0 >= E1:  # P >= E0 - E1 >= 0: minimum at eps + pi
            self.mode, self.slack = "plus", ns.const(E0 - E1)
        elif E0 <= -E1:  # P <= E0 + E1 <= 0: maximum at eps
            self.mode, self.slack = "minus", ns.const(E0 + E1)
        else:  # two roots eps +- rho
            rho = mpmath.acos(-E0 / E1)
            self.mode, self.r1, self.r2 = "roots", _Shift(eps + rho, ns), _Shift(eps - rho, ns)

    def __call__(self, theta):
        if self.mode == "plus":
            return self.slack + self.two_E1 * self.s_eps_pi(theta) ** 2
        if self.mode == "minus":
            return self.slack - self.two_E1 * self.s_eps(theta) ** 2
        return -self.two_E1 * self.r1(theta) * self.r2(theta)

    def sin_offset(self, theta):
        """sin(theta - eps) = 2 sin((theta - eps)/2) cos((theta - eps)/2)."""
        return 2 * self.s_eps(theta) * self.s_eps_pi(theta)


@dataclass
class MechanismState:
    """The mechanism at theta (shape S). Vectors have trailing axis 3.

    theta S; t, dt (S,4,3): t_i and t_i' (rows i = 1..4); u, v, du, dv (S,3); u_sq, v_sq,
    u_dot_v, norm_u, norm_v, A = e3.(u x v), nu (eq:PoissonsRatioDesign), gamma,
    gamma_prime (eq:gammaPrime) S; V (S,4) = V_123, V_234, V_341, V_412 (eq:MVPreserve);
    A_eff (S,3,2) (eq:shapeTensor). Float64 arrays, or object arrays of mpf for ``dps``.
    """

    theta: np.ndarray  # S (the input, as float64 or mpf)
    t: np.ndarray; dt: np.ndarray  # noqa: E702  (S,4,3)
    u: np.ndarray; v: np.ndarray; du: np.ndarray; dv: np.ndarray  # noqa: E702  (S,3)
    u_sq: np.ndarray; v_sq: np.ndarray; u_dot_v: np.ndarray; norm_u: np.ndarray  # noqa: E702  S
    norm_v: np.ndarray; A: np.ndarray; nu: np.ndarray; gamma: np.ndarray  # noqa: E702  S
    gamma_prime: np.ndarray  # S
    V: np.ndarray  # (S,4)
    A_eff: np.ndarray  # (S,3,2)


def _to_mpf(x, dps):
    """A real number (int, float, mpf, SymPy expression, string) as mpf, exactly or to dps digits."""
    if isinstance(x, (int, float, mpmath.mpf, str)):
        return mpmath.mpf(x)
    return mpmath.mpf(str(sp.N(sp.sympify(x), dps)))


def _design_vectors(design, dps):
    t_r = getattr(design, "t_r", design)
    rows = [list(t) for t in t_r]
    if len(rows) != 4 or any(len(r) != 3 for r in rows):
        raise DesignError("input", "a design needs four crease vectors with 3 components", value=rows)
    with mpmath.workdps(dps + 5):
        vecs = [np.array([_to_mpf(x, dps + 5) for x in r], dtype=object) for r in rows]
    if not all(mpmath.isfinite(x) for r in vecs for x in r):
        raise DesignError("input", "design entries must be finite", value=rows)
    return vecs


def _default_interval(design):
    """origami_sym.kinematics.interval.mechanism_interval(design), if that module exists."""
    try:
        from origami_sym.kinematics.interval import mechanism_interval
    except ImportError:
        return None
    return mechanism_interval(design) if isinstance(design, Design) else None


class NumericMechanism:
    """t_i(theta) and derived quantities for ``design`` (a Design or a 4x3 array-like).

    ``dps=None``: float64 NumPy; ``dps=n``: mpmath at n digits. ``interval=(lo, hi)`` fixes
    (theta-, theta+); otherwise ``origami_sym.kinematics.interval.mechanism_interval`` is
    used when it exists. Without an interval a theta is outside when the branch is lost
    (Delta < 0) or a V_ijk changes sign (eq:MVAssign).
    """

    def __init__(self, design, dps=None, interval=None):
        self.design = design
        self.ns = _Float64() if dps is None else _MP(dps)
        self._interval_arg = interval
        cdps = max(_CONST_DPS, (dps or 0) + 20)
        with mpmath.workdps(cdps):
            vecs = _design_vectors(design, cdps)
            # compute on the design scaled by a power of two (exact) to unit size, so that
            # |t|^3-sized intermediates neither overflow (1e300) nor underflow (1e-200) in
            # float64; lengths are scaled back in state() (nu, gamma, A_eff are scale-free)
            norms = [mpmath.sqrt(dot(t, t)) for t in vecs]
            if dps is None and min(norms) < mpmath.ldexp(max(norms), -300):
                raise DesignError("input", "crease lengths differ by more than a factor 2^300 (1e90); float64 "
                                  "evaluation of the mechanism cannot resolve such a design",
                                  value=[mpmath.nstr(n, 3) for n in norms], hint="rescale the creases")
            biggest = max(abs(x) for t in vecs for x in t)
            self._length_exponent = int(mpmath.floor(mpmath.log(biggest, 2))) if biggest > 0 else 0
            unit = mpmath.ldexp(mpmath.mpf(1), -self._length_exponent)
            self._precompute([t * unit for t in vecs])

    # -- per-design constants (high precision, then rounded to the backend) --------------
    def _precompute(self, T):
        ns, C = self.ns, self.ns.const
        vec = lambda a: np.array([C(x) for x in a], dtype=ns.dtype)  # noqa: E731
        t1, t2, t3, t4 = T
        g = {(i, j): dot(T[i - 1], T[j - 1]) for i in range(1, 5) for j in range(i, 5)}
        n1, n4 = mpmath.sqrt(g[1, 1]), mpmath.sqrt(g[4, 4])
        a1, a4 = t1 / n1, t4 / n4
        c3 = g[3, 4] / g[4, 4] * t4
        a3, b3 = t3 - c3, cross(a4, t3)
        R, phi = mpmath.hypot(dot(t1, a3), dot(t1, b3)), mpmath.atan2(dot(t1, b3), dot(t1, a3))
        if R == 0:
            raise DesignError("eq:tangentsConstraints", "t1r is parallel to t4r")
        a3p = mpmath.cos(phi) * a3 + mpmath.sin(phi) * b3  # a3, b3 turned by phi: t1 . b3p = 0
        b3p = -mpmath.sin(phi) * a3 + mpmath.cos(phi) * b3
        A0 = dot(t1, c3)
        c12c23 = mpmath.sqrt((g[1, 1] * g[2, 2] - g[1, 2] ** 2) * (g[2, 2] * g[3, 3] - g[2, 3] ** 2))
        x_pm = [(g[1, 2] * g[2, 3] + sgn * c12c23) / g[2, 2] for sgn in (1, -1)]
        tl = lambda E0, E1: _TrigLinear(E0, E1, phi, ns)  # noqa: E731
        self._x, self._q = tl(A0, R), tl(g[1, 1] - A0, -R)  # x = t1.t3d, q = t1.u_d
        self._usq = tl(g[1, 1] + g[3, 3] - 2 * A0, -2 * R)  # |u_d|^2
        self._Pp, self._Pm = tl(x_pm[0] - A0, -R), tl(A0 - x_pm[1], R)  # x+ - x, x - x-
        self._K, self._R_n4 = C(g[2, 2] / g[1, 1]), C(R * n4)
        self._n1, self._n4, self._n1_over_n4 = C(n1), C(n4), C(n1 / n4)
        self._t = [vec(t) for t in T]
        self._a1, self._a4, self._a3p, self._b3p = vec(a1), vec(a4), vec(a3p), vec(b3p)
        self._m = vec(t1 - c3 - a3p)  # t1 - t3d(phi)
        self._two_rho3_sq_a4 = vec(2 * dot(a3, a3) * a4)  # a3p x b3p = |a3|^2 a4
        self._g = {k: C(v) for k, v in g.items()}
        self._m13, self._h, self._k14 = C(g[3, 3] - g[1, 1]), C(g[1, 2] - g[2, 3]), C(g[1, 4] - g[3, 4])
        self._u0v0, self._t1v0 = C(g[1, 2] - g[2, 3] - g[1, 4] + g[3, 4]), C(g[1, 2] - g[1, 4])
        self._c22, self._d0 = C((g[2, 2] - g[4, 4]) / 2), C(g[2, 3] - g[1, 2])
        p1 = g[1, 2] / g[1, 1] * t1
        self._p1, self._perp1, self._side1 = vec(p1), vec(t2 - p1), vec(cross(a1, t2))
        Vr = [dot(T[i], cross(T[j], T[k])) for i, j, k in ((0, 1, 2), (1, 2, 3), (2, 3, 0), (3, 0, 1))]
        if any(v == 0 for v in Vr):
            raise DesignError("eq:tangentsConstraints", "a reference triple product vanishes", value=Vr)
        self.reference_signs = tuple(1 if v > 0 else -1 for v in Vr)
        self._sign_c0 = self.reference_signs[0]  # c(0) = V_123^r/|t1r|
        u0, v0 = t1 - t3, t2 - t4
        scale = max(abs(x) for t in T for x in t)
        if max(abs(u0[2]), abs(v0[2])) > 1e-12 * scale:
            raise DesignError("eq:bravaisConstraints", "u0 and v0 must lie in the e1-e2 plane",
                              value=[float(u0[2]), float(v0[2])], hint="use origami_sym.designs.frame.to_bravais_frame")
        f1 = u0 / mpmath.sqrt(dot(u0, u0))
        e3 = np.array([0, 0, 1], dtype=object)
        self._f = [vec(f1), vec(cross(e3, f1)), vec(e3)]
        det = u0[0] * v0[1] - u0[1] * v0[0]
        if not det > 0:
            raise DesignError("eq:bravaisConstraints", "e3.(u0 x v0) must be > 0", value=float(det))
        self._U0inv = [[C(v0[1] / det), C(-v0[0] / det)], [C(-u0[1] / det), C(u0[0] / det)]]

    # -- interval ---------------------------------------------------------------------------
    @property
    def interval(self):
        """(theta-, theta+) as mpf (>= 40 digits when given exactly), or None if unknown."""
        if not hasattr(self, "_interval"):
            iv = self._interval_arg if self._interval_arg is not None else _default_interval(self.design)
            if iv is not None and hasattr(iv, "theta_minus"):
                iv = (iv.theta_minus, iv.theta_plus)
            self._interval, self._bounds = None, None
            if iv is not None:
                with mpmath.workdps(max(_CONST_DPS, self.ns.dps + 20)):
                    self._interval = tuple(_to_mpf(x, mpmath.mp.dps) for x in iv)
                    if not self._interval[0] < 0 < self._interval[1]:
                        raise ValueError(f"the mechanism interval must contain theta = 0, got {iv!r}")
                    his = [self.ns.const(x) for x in self._interval]  # double-double ends
                    self._bounds = [(hi, self.ns.const(x - mpmath.mpf(hi))) for hi, x in zip(his, self._interval)]
        return self._interval

    def _outside(self, theta):
        """Beyond (theta-, theta+) (decided exactly: theta - hi is exact near hi), or Delta < 0."""
        out = np.asarray(self._K * self._Pp(theta) * self._Pm(theta) < 0, dtype=bool)
        if self.interval is not None:
            (h0, l0), (h1, l1) = self._bounds
            out |= np.asarray(theta - h0 <= l0, dtype=bool) | np.asarray(theta - h1 >= l1, dtype=bool)
        return out

    # -- evaluation ---------------------------------------------------------------------------
    def state(self, theta, outside="raise") -> MechanismState:
        """The mechanism at ``theta`` (any shape). ``outside``: "raise" (or "error") or "nan"."""
        if outside not in ("raise", "error", "nan"):
            raise ValueError(f"outside must be 'raise' (alias 'error') or 'nan', got {outside!r}")
        ns = self.ns
        try:
            th = ns.asarray(theta)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"theta must be real numbers, got {theta!r}") from exc
        finite = ns.isfinite(th)
        if not np.all(finite):
            raise ValueError(f"theta must be finite, got {th[~finite].ravel()[0]} (theta = {theta!r})")
        flat = th.reshape(-1)
        with (mpmath.workdps(ns.dps) if ns.name == "mpmath" else np.errstate(all="ignore")):
            mask = self._outside(flat)
            try:
                out = self._core(np.where(mask, ns.const(0), flat).astype(ns.dtype))
            except ZeroDivisionError:  # mpmath exactly at an end (V_123 = 0 or |u| = 0)
                mask[:] = True
                out = self._core(np.full(flat.shape, ns.const(0), dtype=ns.dtype))
            if self.interval is None:  # eq:MVAssign: every V_ijk keeps its reference sign
                for k, sgn in enumerate(self.reference_signs):
                    mask |= np.asarray(sgn * out["V"][:, k] <= 0, dtype=bool)
            if np.any(mask) and outside != "nan":
                iv = self.interval
                where = ("the mechanism interval (branch lost: Delta < 0, or a V_ijk changed sign)" if iv is None
                         else f"(theta-, theta+) = ({mpmath.nstr(iv[0], 17)}, {mpmath.nstr(iv[1], 17)})")
                err = IntervalError(f"theta = {flat[mask][0]} lies outside {where}; pass outside='nan' "
                                    "to get NaN there instead")
                err.theta, err.interval = flat[mask][0], iv
                raise err
            for val in out.values():
                val[mask] = ns.nan
            if self._length_exponent:
                for key, dim in _LENGTH_DIMENSION.items():
                    for _ in range(dim):  # one factor at a time: float64 overflows only if the value does
                        out[key] = out[key] * ns.const(mpmath.ldexp(mpmath.mpf(1), self._length_exponent))
        return MechanismState(theta=th, **{k: v.reshape(th.shape + v.shape[1:]) for k, v in out.items()})

    def _core(self, th):
        ns, g = self.ns, self._g
        t1, t4 = self._t[0], self._t[3]
        # t3d and u_d = t1 - t3d (z = theta - phi)
        sh, sz = self._x.s_eps(th), self._x.sin_offset(th)
        cz = 1 - 2 * sh * sh
        u_d = self._m + _col(2 * sh * sh) * self._a3p - _col(sz) * self._b3p
        du_d = _col(sz) * self._a3p - _col(cz) * self._b3p
        t3d = t1 - u_d
        usq, q, x = self._usq(th), self._q(th), self._x(th)
        norm_ud = ns.sqrt(usq)
        V341 = self._R_n4 * sz  # = |t4| u_d.u_d'
        # the branch: Delta = K (x+ - x)(x - x-), w = sign(c(0)) sqrt(Delta) = V_123/|t1|
        Delta = self._K * self._Pp(th) * self._Pm(th)
        w = self._sign_c0 * ns.sqrt(np.where(Delta > 0, Delta, 0 * Delta))
        V123 = self._n1 * w
        b, c = -dot(self._perp1, u_d), -dot(self._side1, u_d)
        d = self._d0 + dot(self._p1, u_d)
        gamma = ns.atan2(c * d - b * w, b * d + c * w)
        # t2d = alpha t1 + beta u_d + kappa n1 with t2d.t1 = g12, t2d.u_d = h, t2d.n1 = V_123
        n1v = cross(t1, u_d)
        D = dot(n1v, n1v)
        m13q = self._m13 + q  # |t3|^2 - x = |u_d|^2 - q
        # alpha = (g12 |u_d|^2 - h q)/D, beta = (h |t1|^2 - g12 q)/D, kappa = V_123/D (D = |n1|^2), so
        # V_412 = t4.(t1 x t2d) = -beta V_341 + kappa (g14 q - k14 |t1|^2) and
        # V_234 = t2d.(t3d x t4) = (alpha + beta) V_341 + kappa (g14 (|t3|^2 - x) + k14 x)
        V412 = (-(self._h * g[1, 1] - g[1, 2] * q) * V341 + V123 * (g[1, 4] * q - self._k14 * g[1, 1])) / D
        V234 = ((g[1, 2] * m13q + self._h * x) * V341 + V123 * (g[1, 4] * m13q + self._k14 * x)) / D
        # v_d = t2d - t4: coefficient differences (t4.t1 = g14, t4.u_d = k14, t4.n1 = -V_341)
        ca = (self._t1v0 * usq - self._u0v0 * q) / D
        cb = (self._u0v0 * g[1, 1] - self._t1v0 * q) / D
        v_d = _col(ca) * t1 + _col(cb) * u_d + _col((V123 + V341) / D) * n1v
        t2d = t4 + v_d
        gp = self._n1_over_n4 * V234 / V123  # eq:gammaPrime
        dt3d = cross(self._a4, t3d)
        dt2d = _col(gp) * cross(self._a1, t2d)
        v_sq = dot(v_d, v_d)
        # frame (e1, e2, e3) and its derivative
        n = cross(u_d, v_d)
        A = ns.sqrt(dot(n, n))
        e1, e3 = u_d / _col(norm_ud), n / _col(A)
        e2 = cross(e3, e1)
        w1 = cross(self._m, du_d) + _col(sh * sh) * self._two_rho3_sq_a4  # u_d x u_d'
        w2 = _col(gp) * (_col(self._c22 + v_sq / 2) * self._a1 - (self._t1v0 / self._n1) * t2d)
        w3 = _col(dot(u_d, w2)) * u_d + _col(dot(v_d, w1)) * v_d  # n x n'
        de1 = cross(w1, e1) / _col(usq)
        de3 = cross(w3, e3) / _col(A * A)
        de2 = cross(de3, e1) + cross(e3, de1)
        E, dE = (e1, e2, e3), (de1, de2, de3)
        td = np.stack([np.broadcast_to(t1, t3d.shape), t2d, t3d, np.broadcast_to(t4, t3d.shape)], axis=-2)
        dtd = np.stack([0 * t3d, dt2d, dt3d, 0 * t3d], axis=-2)
        t = sum(_col(dot(E[k][..., None, :], td)) * self._f[k] for k in range(3))
        dt = sum(_col(dot(dE[k][..., None, :], td) + dot(E[k][..., None, :], dtd)) * self._f[k]
                 for k in range(3))
        # gauge closed forms: u = |u_d| f1, v = ((u0.v0) f1 + A f2)/|u_d|
        f1, f2 = self._f[0], self._f[1]
        u = _col(norm_ud) * f1
        v = _col(self._u0v0 / norm_ud) * f1 + _col(A / norm_ud) * f2
        udu, vdv = V341 / self._n4, -gp * V412 / self._n1  # u.u', v.v' (proof of Lemma SignsLemma)
        # v = v1 f1 + v2 f2, v1 = (u0.v0)/|u|, v2 = A/|u|, v2^2 = |v|^2 - (u0.v0)^2/|u|^2
        du = _col(udu / norm_ud) * f1
        dv1 = -self._u0v0 * udu / (usq * norm_ud)
        dv2 = norm_ud * (vdv + self._u0v0 ** 2 * udu / (usq * usq)) / A
        dv = _col(dv1) * f1 + _col(dv2) * f2
        nu = (v_sq / usq) * (V341 * V123) / (V234 * V412)
        Ui = self._U0inv
        A_eff = np.stack([u * Ui[0][col] + v * Ui[1][col] for col in range(2)], axis=-1)
        return {
            "t": t, "dt": dt, "u": u, "v": v, "du": du, "dv": dv, "u_sq": usq, "v_sq": v_sq,
            "u_dot_v": self._u0v0 + 0 * usq, "norm_u": norm_ud, "norm_v": ns.sqrt(v_sq), "A": A,
            "V": np.stack([V123, V234, V341, V412], axis=-1), "nu": nu, "A_eff": A_eff,
            "gamma": gamma, "gamma_prime": gp,
        }


__all__ = ["MechanismState", "NumericMechanism"]
