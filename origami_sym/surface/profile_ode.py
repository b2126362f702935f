"""The 1D ODE of the soft modes (Appendix C): the profile theta, kappa, tau along s = x . s~.

Ansatz (eq:1d-ansatz-def): theta, kappa, tau depend on s = x . s~ only. With
a = u0~ . s~, b = v0~ . s~ the system eq:theODEForExamples reads

    d/ds [ c(theta) theta' ] = (kappa, tau) . Lambda(theta) (kappa, tau),
    c(theta) := (b, -a) . Gamma(theta) (a, b) = -(b^2 p + a^2 q)/A,
    D(theta) (kappa', tau') = theta' M(theta, (a, b)) (kappa, tau),  D := b M_v0 - a M_u0,

(p = u.u', q = v.v'; the second form of c uses (u.v)' = 0). We integrate the first-order
form Phi = (theta, zeta = theta', kappa, tau):

    zeta' = [ (kappa,tau).Lambda.(kappa,tau) - zeta^2 c'(theta) ] / c(theta),
    c'(theta) = -(b^2 p_theta + a^2 q_theta)/A + (b^2 p + a^2 q) A'/A^2.

Solvability (Appendix C): c(theta) != 0 and det D(theta) != 0. We find det D = A^2 c(theta)
(derivations/fig9_soft_modes.py), so the two conditions coincide inside the interval;
both are monitored by events.

For u.v = 0 designs and s~ = v0~^r (resp. u0~^r) the reduced form eq:tauKappaAnalytical +
eq:finalODE is available (:func:`solve_profile_reduced`), with lambda_u = |u|,
lambda_u' = p/|u| (resp. u <-> v swapped):
kappa = c_kappa/(lambda_u lambda_v^2 lambda_u'), tau = c_tau/lambda_u^2,
d/ds[(lambda_u'/lambda_v) theta'] = c_tau^2 lambda_v/lambda_u^3 + c_kappa^2 lambda_v'/(lambda_v^2 lambda_u').
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np

from origami_sym.errors import OrigamiSymError
from origami_sym.surface import dop853
from origami_sym.surface.coefficients import Coefficients, m_matrix
from origami_sym.surface.theta_table import DEGREE
from origami_sym.surface.theta_table import build as build_table

#: the coefficient table is used when it deviates from the direct evaluation by at most this
#: (relative to each channel's size; the direct c'(theta) itself is noisy at ~1e-12 near the
#: interval ends, benchmarks/SOFT_MODE.md)
TABLE_ERROR_MAX = 1e-10


class SoftModeError(OrigamiSymError, ValueError):
    """Bad soft-mode input, or an integration that cannot be continued (names the reason)."""


def reciprocal_directions(coeffs):
    """(u0~^r, v0~^r): u0~^r . u0~ = 1, u0~^r . v0~ = 0, etc. (proof of Prop. firstProp)."""
    inv = np.linalg.inv(coeffs.U0)  # rows: u0~^r, v0~^r
    return inv[0], inv[1]


def direction_vector(coeffs, direction):
    """s~ from 'u' (u0~^r), 'v' (v0~^r) or a 2-vector."""
    if isinstance(direction, str):
        ur, vr = reciprocal_directions(coeffs)
        if direction in ("u", "u0", "u0r"):
            return ur
        if direction in ("v", "v0", "v0r"):
            return vr
        raise SoftModeError(f"direction must be 'u', 'v' or a 2-vector, got {direction!r}")
    s = np.asarray(direction, dtype=float).reshape(-1)
    if s.shape == (3,):
        if s[2] != 0:
            raise SoftModeError(f"the direction s~ must lie in the reference plane (e3 component 0), got {s}")
        s = s[:2]
    if s.shape != (2,):
        raise SoftModeError(f"the direction s~ must be a 2-vector, got {direction!r}")
    if not np.all(np.isfinite(s)):
        raise SoftModeError(f"the direction s~ must be finite, got {s}")
    if not np.linalg.norm(s) > 0:
        raise SoftModeError("degenerate direction: s~ = 0 (eq:1d-ansatz-def needs a non-zero s~)")
    return s


def _finite(name, x):
    x = float(x)
    if not np.isfinite(x):
        raise SoftModeError(f"{name} must be finite, got {x}")
    return x


@dataclass
class Profile:
    """A solved 1D mode: callables of s on [s_min, s_max]."""

    coeffs: Coefficients
    s_tilde: np.ndarray
    a: float
    b: float
    s_range: tuple
    pieces: list  # [(s_lo, s_hi, OdeSolution)]
    kind: str  # "general" or "reduced"
    initial: dict
    params: dict = field(default_factory=dict)
    nfev: int = 0

    def state(self, s):
        """(theta, zeta, kappa, tau) at s (any shape), each of shape s.shape."""
        s = np.asarray(s, dtype=float)
        flat = s.reshape(-1)
        lo, hi = self.s_range
        tol = 1e-12 * max(1.0, hi - lo)
        if flat.size and (flat.min() < lo - tol or flat.max() > hi + tol):
            raise SoftModeError(f"s outside the solved range [{lo:.6g}, {hi:.6g}]")
        out = np.empty((4, flat.size))
        for s0, s1, sol in self.pieces:
            m = (flat >= min(s0, s1) - tol) & (flat <= max(s0, s1) + tol)
            if np.any(m):
                out[:, m] = self._convert(sol(flat[m]))
        return tuple(o.reshape(s.shape) for o in out)

    def _convert(self, y):
        if self.kind == "general":
            return y
        th, w = y
        c = self.coeffs.evaluate(th)
        lam = _lambdas(c, self.params["which"])
        zeta = w / lam["f"]
        kappa = self.params["c_kappa"] / (lam["lu"] * lam["lv"] ** 2 * lam["dlu"])
        tau = self.params["c_tau"] / lam["lu"] ** 2
        return np.stack([th, zeta, kappa, tau])

    def fields(self, s):
        """theta, zeta, kappa, tau, omega_u0, omega_v0 (eq:omegaParamsSolveAlg), d_u0 theta,
        d_v0 theta and the coefficient namespace ``c`` at s."""
        th, zeta, kappa, tau = self.state(s)
        c = self.coeffs.evaluate(th)
        return omega_fields(c, th, zeta * self.a, zeta * self.b, kappa, tau, zeta=zeta)


def omega_fields(c, theta, dth_u, dth_v, kappa, tau, zeta=None):
    """eq:omegaParamsSolveAlg from theta, grad_0 theta = (d_u0 theta, d_v0 theta), kappa, tau."""
    e = lambda x: np.asarray(x)[..., None]  # noqa: E731
    e3 = np.zeros(c.u.shape)
    e3[..., 2] = 1
    g_u = c.Gamma_u0[..., 0] * dth_u + c.Gamma_u0[..., 1] * dth_v
    g_v = c.Gamma_v0[..., 0] * dth_u + c.Gamma_v0[..., 1] * dth_v
    om_u = e(tau) * c.u + e(kappa * c.p) * c.v + e(g_u) * e3
    om_v = e(kappa * c.q) * c.u - e(tau) * c.v + e(g_v) * e3
    return SimpleNamespace(theta=theta, zeta=zeta, kappa=kappa, tau=tau, omega_u0=om_u, omega_v0=om_v,
                           dtheta_u0=dth_u, dtheta_v0=dth_v, c=c)


def _lambdas(c, which):
    """lambda_u, lambda_v, lambda_u', lambda_v' and f = lambda_u'/lambda_v (which='v') or the
    swapped set (which='u'), for the reduced ODE."""
    lu, lv = np.sqrt(np.sum(c.u ** 2, -1)), np.sqrt(np.sum(c.v ** 2, -1))
    dlu, dlv = c.p / lu, c.q / lv
    if which == "u":  # swap the roles of u and v
        lu, lv, dlu, dlv = lv, lu, dlv, dlu
    return {"lu": lu, "lv": lv, "dlu": dlu, "dlv": dlv, "f": dlu / lv}


def _check_theta(coeffs, theta0, margin):
    if coeffs.interval is not None:
        lo, hi = coeffs.interval
        if not (lo + margin < theta0 < hi - margin):
            raise SoftModeError(
                f"initial theta = {theta0:.12g} is outside the admissible interval (theta-, theta+) = "
                f"({lo:.12g}, {hi:.12g}) shrunk by the margin {margin:g} (eq:SurfaceTheory: theta in (theta-, theta+))")


def _events(coeffs, theta0, margin, cfun, dfun, rel_tol):
    lo, hi = coeffs.interval if coeffs.interval is not None else (-np.inf, np.inf)
    c0, d0 = abs(cfun(theta0)), abs(dfun(theta0))

    def ev_lo(s, y):
        return y[0] - (lo + margin)

    def ev_hi(s, y):
        return (hi - margin) - y[0]

    def ev_c(s, y):
        return abs(cfun(y[0])) - rel_tol * c0

    def ev_d(s, y):
        return abs(dfun(y[0])) - rel_tol * d0

    evs = [ev_lo, ev_hi, ev_c, ev_d]
    for ev in evs:
        ev.terminal = True
        ev.direction = -1
    names = [f"theta approaches theta- = {lo:.10g} (margin {margin:g})",
             f"theta approaches theta+ = {hi:.10g} (margin {margin:g})",
             "the Gamma-coefficient c(theta) = (v0~.s~, -u0~.s~).Gamma(theta)(u0~.s~, v0~.s~) approaches 0 "
             "(Appendix C solvability condition)",
             "det[(s~.v0~) M_v0 - (s~.u0~) M_u0] approaches 0 (Appendix C solvability condition)"]
    return evs, names


def _solver(method):
    """DOP853 (the default) is this package's own copy of SciPy's, to keep ``scipy.integrate`` (0.3-0.6 s
    to import) off the soft-mode path; any other ``solve_ivp`` method is SciPy's."""
    if method == "DOP853":
        return dop853.solve
    from scipy.integrate import solve_ivp

    def solve(fun, t_span, y0, **options):
        return solve_ivp(fun, t_span, y0, method=method, **options)

    return solve


def _integrate(rhs, y0, s_range, events, names, rtol, atol, method):
    pieces, nfev = [], 0
    for end in (s_range[1], s_range[0]):
        if end == 0:
            continue
        sol = _solver(method)(rhs, (0.0, end), y0, rtol=rtol, atol=atol, dense_output=True, events=events)
        nfev += sol.nfev
        if sol.status == 1:
            k = next(i for i, t in enumerate(sol.t_events) if len(t))
            s_hit = sol.t_events[k][0]
            th_hit = sol.y_events[k][0][0]
            raise SoftModeError(
                f"integration stopped at s = {s_hit:.6g} (theta = {th_hit:.10g}) before reaching s = {end:.6g}: "
                f"{names[k]}. Shrink the domain, or reduce |zeta|, |kappa|, |tau|")
        if sol.status != 0 or not np.all(np.isfinite(sol.y)):
            raise SoftModeError(f"the soft-mode ODE failed on [0, {end:.6g}]: {sol.message}")
        pieces.append((0.0, end, sol.sol))
    if not pieces:
        raise SoftModeError("empty s range")
    return pieces, nfev


def _general_channels(coeffs, a, b):
    """theta (m,) -> (m, 11): Lambda (4), c, c', adj(D) M(theta, (a, b)) (4), det D: everything
    eq:theODEForExamples needs of theta (D = b M_v0 - a M_u0; module docstring)."""
    gvec = np.array([a, b])

    def fun(th):
        c = coeffs.evaluate(th)
        bq = b * b * c.p + a * a * c.q
        cc = -bq / c.A
        dcc = -(b * b * c.dp + a * a * c.dq) / c.A + bq * c.dA / c.A ** 2
        D = b * c.M_v0 - a * c.M_u0
        adj = np.stack([np.stack([D[..., 1, 1], -D[..., 0, 1]], -1), np.stack([-D[..., 1, 0], D[..., 0, 0]], -1)], -2)
        det = D[..., 0, 0] * D[..., 1, 1] - D[..., 0, 1] * D[..., 1, 0]
        m = th.shape[0]
        return np.concatenate([c.Lambda.reshape(m, 4), cc[:, None], dcc[:, None],
                               (adj @ m_matrix(c, gvec)).reshape(m, 4), det[:, None]], -1)

    return fun


def _tabulated(coeffs, fun, margin):
    """(channels(theta) for one theta, the table or None): the coefficient channels ``fun`` from a
    :mod:`~origami_sym.surface.theta_table` on the interval shrunk by margin/2 (the events stop
    the integration at the margin), directly from the mechanism elsewhere (an RK stage beyond
    the table) and for designs without a known interval."""
    table = None
    if coeffs.interval is not None:
        lo, hi = coeffs.interval
        table = build_table(fun, lo + 0.5 * margin, hi - 0.5 * margin)
        if table is not None and not table.error <= TABLE_ERROR_MAX:
            table = None

    def channels(th):
        th = float(th)
        if table is not None and th in table:
            return table(th)
        return fun(np.array([th]))[0]

    return channels, table


def _table_info(table):
    if table is None:
        return None
    return {"pieces": table.pieces, "degree": DEGREE, "range": [table.lo, table.hi], "error": table.error}


def solve_profile(coeffs, direction, theta0, zeta0, kappa0, tau0, s_range, rtol=1e-12, atol=1e-14,
                  method="DOP853", margin=1e-3, degeneracy_tol=1e-3):
    """Solve eq:theODEForExamples from s = 0 to both ends of ``s_range``.

    Raises :class:`SoftModeError` for non-finite data, a degenerate s~, theta0 outside the
    interval, or when an event (interval end, solvability coefficient -> 0) stops the integration.
    """
    s_t = direction_vector(coeffs, direction)
    theta0, zeta0, kappa0, tau0 = (_finite(n, x) for n, x in
                                   (("theta", theta0), ("zeta", zeta0), ("kappa", kappa0), ("tau", tau0)))
    s_range = tuple(_finite("s range", x) for x in s_range)
    if not s_range[0] <= 0 <= s_range[1]:
        raise SoftModeError(f"the s range {s_range} must contain s = 0 (where the initial data are given)")
    _check_theta(coeffs, theta0, margin)
    a, b = float(coeffs.U0[:, 0] @ s_t), float(coeffs.U0[:, 1] @ s_t)
    c0 = coeffs.evaluate(theta0)
    scale = (b * b * abs(c0.p) + a * a * abs(c0.q)) / c0.A
    c_theta0 = -(b * b * c0.p + a * a * c0.q) / c0.A  # directly, not from the table
    if not abs(c_theta0) > degeneracy_tol * max(scale, 1e-300):
        raise SoftModeError(
            f"degenerate direction s~ = {s_t.tolist()} at theta = {theta0:.6g}: the Gamma-coefficient "
            f"c = -(b^2 u.u' + a^2 v.v')/A = {c_theta0:.3e} vanishes (a = u0~.s~ = {a:.6g}, b = v0~.s~ = {b:.6g}); "
            "Appendix C needs c != 0 and det[(s~.v0~)M_v0 - (s~.u0~)M_u0] != 0")
    channels, table = _tabulated(coeffs, _general_channels(coeffs, a, b), margin)

    def cfun(th):
        return channels(th)[4]

    def dfun(th):
        return channels(th)[10]

    def rhs(s, y):
        th, zeta, kappa, tau = y
        L00, L01, L10, L11, cc, dcc, n00, n01, n10, n11, det = channels(th).tolist()
        if not math.isfinite(cc):
            return np.full(4, np.nan)
        quad = kappa * (L00 * kappa + L01 * tau) + tau * (L10 * kappa + L11 * tau)
        # (kappa', tau') = zeta D^-1 M (kappa, tau), D^-1 = adj(D)/det D (the table holds adj(D) M)
        return np.array([zeta, (quad - zeta * zeta * dcc) / cc, zeta * (n00 * kappa + n01 * tau) / det,
                         zeta * (n10 * kappa + n11 * tau) / det])

    evs, names = _events(coeffs, theta0, margin, cfun, dfun, degeneracy_tol)
    pieces, nfev = _integrate(rhs, np.array([theta0, zeta0, kappa0, tau0]), s_range, evs, names, rtol, atol,
                              method)
    return Profile(coeffs, s_t, a, b, s_range, pieces, "general",
                   {"theta": theta0, "zeta": zeta0, "kappa": kappa0, "tau": tau0},
                   {"rtol": rtol, "atol": atol, "method": method, "coefficient_table": _table_info(table)}, nfev)


def is_orthogonal(coeffs, tol=1e-12):
    """u.v = 0 (then eq:tauKappaAnalytical, eq:finalODE apply)."""
    c = coeffs.evaluate(np.array([0.0]))
    uv = float(np.sum(c.u * c.v))
    return abs(uv) <= tol * float(np.sum(c.u ** 2) + np.sum(c.v ** 2))


def constants_from_initial(coeffs, which, theta0, kappa0, tau0):
    """(c_kappa, c_tau) of eq:tauKappaAnalytical matching kappa(0), tau(0) at theta(0) = theta0."""
    lam = _lambdas(coeffs.evaluate(np.array([float(theta0)])), which)
    lam = {k: float(v[0]) for k, v in lam.items()}
    return kappa0 * lam["lu"] * lam["lv"] ** 2 * lam["dlu"], tau0 * lam["lu"] ** 2


def solve_profile_reduced(coeffs, which, theta0, zeta0, c_kappa, c_tau, s_range, rtol=1e-12, atol=1e-14,
                          method="DOP853", margin=1e-3, degeneracy_tol=1e-3):
    """eq:tauKappaAnalytical + eq:finalODE for u.v = 0 designs, s~ = v0~^r (which='v') or u0~^r ('u').

    State (theta, w = (lambda_u'/lambda_v) theta'); w' = c_tau^2 lambda_v/lambda_u^3
    + c_kappa^2 lambda_v'/(lambda_v^2 lambda_u').
    """
    if which not in ("u", "v"):
        raise SoftModeError(f"the reduced form needs s~ = u0~^r ('u') or v0~^r ('v'), got {which!r}")
    if not is_orthogonal(coeffs):
        raise SoftModeError("the reduced form eq:tauKappaAnalytical/eq:finalODE needs u.v = 0 "
                            "(Miura, Eggbox); use solve_profile for this design")
    theta0, zeta0, c_kappa, c_tau = (_finite(n, x) for n, x in
                                     (("theta", theta0), ("zeta", zeta0), ("c_kappa", c_kappa), ("c_tau", c_tau)))
    s_range = tuple(_finite("s range", x) for x in s_range)
    _check_theta(coeffs, theta0, margin)
    s_t = direction_vector(coeffs, which)
    a, b = float(coeffs.U0[:, 0] @ s_t), float(coeffs.U0[:, 1] @ s_t)

    def lam(th):
        return _lambdas(coeffs.evaluate(th), which)

    def ffun(th):
        return lam(th)["f"]

    l0 = lam(np.array([theta0]))
    if not abs(l0["f"][0]) > 1e-12:
        raise SoftModeError("degenerate direction: lambda_u'(theta0) = 0 in eq:finalODE")

    def rhs(s, y):
        th, w = y
        L = lam(th)
        if not np.isfinite(L["f"]):
            return np.full(2, np.nan)
        return np.array([w / L["f"], c_tau ** 2 * L["lv"] / L["lu"] ** 3
                         + c_kappa ** 2 * L["dlv"] / (L["lv"] ** 2 * L["dlu"])])

    evs, names = _events(coeffs, theta0, margin, ffun, ffun, degeneracy_tol)
    names[2] = names[3] = "lambda_u'(theta) approaches 0 in eq:finalODE"
    pieces, nfev = _integrate(rhs, np.array([theta0, zeta0 * float(l0["f"][0])]), s_range, evs, names, rtol,
                              atol, method)
    return Profile(coeffs, s_t, a, b, s_range, pieces, "reduced",
                   {"theta": theta0, "zeta": zeta0},
                   {"which": which, "c_kappa": c_kappa, "c_tau": c_tau, "rtol": rtol, "atol": atol,
                    "method": method}, nfev)


__all__ = ["Profile", "SoftModeError", "constants_from_initial", "direction_vector", "is_orthogonal",
           "omega_fields", "reciprocal_directions", "solve_profile", "solve_profile_reduced"]
