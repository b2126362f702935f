"""The auxiliary fields omega, xi, d of Sec. 4.2 for a 1D soft mode (eq:theAuxPDE0, eq:dSolve).

Derivation (checked by ``tests/test_auxiliary.py`` and ``derivations/section4_recovery.py``).
Write d = R_eff delta. With d_u0 R_eff = R_eff (omega_u0 x) and d_v0 R_eff = R_eff (omega_v0 x)
(eq:effPDE3), eq:dSolve becomes, in the frame of R_eff,

    d_u0 delta + omega_u0 x delta - omega x u - xi u' = -1/2 [omega_u0 x (t1 + t3) + theta_u (t1' + t3')]
    d_v0 delta + omega_v0 x delta - omega x v - xi v' = -1/2 [omega_v0 x (t2 + t4) + theta_v (t2' + t4')]

(' = d/dtheta, theta_u = d_u0 theta). For a 1D mode (eq:1d-ansatz-def) every coefficient is a
function of s = x.s~ only, and so is a solution delta(s), omega(s), xi(s): d_u0 = a d/ds,
d_v0 = b d/ds with a = u0~.s~, b = v0~.s~. Then b (first) - a (second) has no derivative,

    omega x w + xi w' = r := (b omega_u0 - a omega_v0) x delta + 1/2 (b h_u - a h_v),
    w = b u - a v,  w' = b u' - a v',

(h_u, h_v: the brackets above), three equations for the four unknowns (omega, xi), and
a (first) + b (second) is a linear ODE for delta,

    (a^2 + b^2) delta' = -(a omega_u0 + b omega_v0) x delta + a (omega x u + xi u') + b (omega x v + xi v')
                         - 1/2 (a h_u + b h_v).

The 3 x 4 algebraic system has full rank iff w.w' = b^2 u.u' + a^2 v.v' = -A c(theta) != 0 -
the solvability condition c(theta) != 0 of the soft-mode ODE (Appendix C). Its one-dimensional
kernel (omega, xi) = (w, 0) is the free gauge: we fix omega.w = 0 (the minimum-norm choice),
which gives the closed form

    xi = r.w / (w.w'),   omega = w x (r - xi w') / |w|^2,

and the constant of integration by delta(s_c) = 0 at the domain centre. Any other choice is
equally valid (the gaps vanish at O(l^2) for all of them): ``Auxiliary1D(mode, gauge=lam)``
adds lam(s) w to omega, which the tests use to check that the gauge is indeed free.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from origami_sym.algebra.vec3 import dot_last as _dot
from origami_sym.errors import OrigamiSymError


class AuxiliarySolveError(OrigamiSymError, ValueError):
    """The auxiliary system eq:theAuxPDE0 cannot be solved for this mode (names the reason).

    For a mode the soft-mode solver accepted, c(theta) != 0 on its s-range (its events stop the
    integration before c = 0), so the 1D system is solvable there; the error arises for
    coefficients that reach c(theta) = 0 and for a failed ODE integration."""




def local_coefficients(f, a, b, lam=0.0):
    """The coefficient arrays of the local-frame system at profile fields ``f``
    (``SoftMode.profile.fields(s)``): w, w', the derivative-free sources and the ODE terms;
    ``lam`` is the gauge (omega.w = lam |w|^2)."""
    c = f.c
    t, dt = c.t, c.dt
    t1, t2, t3, t4 = (t[..., i, :] for i in range(4))
    d1, d2, d3, d4 = (dt[..., i, :] for i in range(4))
    u, v, du, dv = c.u, c.v, c.du, c.dv
    h_u = np.cross(f.omega_u0, t1 + t3) + f.dtheta_u0[..., None] * (d1 + d3)
    h_v = np.cross(f.omega_v0, t2 + t4) + f.dtheta_v0[..., None] * (d2 + d4)
    return {"u": u, "v": v, "du": du, "dv": dv, "w": b * u - a * v, "dw": b * du - a * dv,
            "h_u": h_u, "h_v": h_v, "omega_u0": f.omega_u0, "omega_v0": f.omega_v0,
            "lam": np.broadcast_to(np.asarray(lam, dtype=float), f.theta.shape)}


def algebraic(k, a, b, delta, min_ww=1e-10):
    """(omega, xi) from delta: the solution of omega x w + xi w' = r with omega.w = lam |w|^2
    (lam = 0: minimum norm)."""
    w, dw = k["w"], k["dw"]
    ww_p = _dot(w, dw)
    scale = np.linalg.norm(w, axis=-1) * np.linalg.norm(dw, axis=-1)
    bad = ~(np.abs(ww_p) > min_ww * np.maximum(scale, 1e-300))
    if np.any(bad):
        raise AuxiliarySolveError(
            "the auxiliary system eq:theAuxPDE0 is singular: w.w' = -A c(theta) vanishes "
            f"(|w.w'| = {float(np.min(np.abs(ww_p))):.3g}), i.e. the mode reaches c(theta) = 0 "
            "where the 1D surface theory itself degenerates (Appendix C)")
    r = np.cross(b * k["omega_u0"] - a * k["omega_v0"], delta) + 0.5 * (b * k["h_u"] - a * k["h_v"])
    xi = _dot(r, w) / ww_p
    omega = np.cross(w, r - xi[..., None] * dw) / _dot(w, w)[..., None] + k["lam"][..., None] * w
    return omega, xi


def delta_rate(k, a, b, delta):
    """d delta / ds of the 1D ODE (module docstring), with (omega, xi) eliminated."""
    omega, xi = algebraic(k, a, b, delta)
    rhs = (-np.cross(a * k["omega_u0"] + b * k["omega_v0"], delta)
           + a * (np.cross(omega, k["u"]) + xi[..., None] * k["du"])
           + b * (np.cross(omega, k["v"]) + xi[..., None] * k["dv"])
           - 0.5 * (a * k["h_u"] + b * k["h_v"]))
    return rhs / (a * a + b * b)


class Auxiliary1D:
    """delta(s), omega(s), xi(s) of a computed 1D :class:`~origami_sym.surface.soft_mode.SoftMode`.

    ``d = R_eff(x) delta(s(x))``; omega is in the frame of R_eff, as in eq:cellwise2."""

    def __init__(self, mode, rtol=1e-12, atol=1e-14, gauge=None):
        self.profile = mode.profile
        self.gauge = gauge
        self.a, self.b = float(mode.profile.a), float(mode.profile.b)
        self.s_tilde = np.asarray(mode.params["direction"], dtype=float)
        self.s_c = float(mode.domain.center @ self.s_tilde)
        lo, hi = mode.params["s_range"]
        self.s_range = (float(lo), float(hi))
        self._branches = [self._integrate(self.s_c, s1, rtol, atol) for s1 in (self.s_range[1], self.s_range[0])]

    def coefficients(self, s):
        s = np.asarray(s, dtype=float)
        return local_coefficients(self.profile.fields(s), self.a, self.b,
                                  0.0 if self.gauge is None else self.gauge(s))

    def _integrate(self, s0, s1, rtol, atol):
        if s1 == s0:
            return None

        def rhs(s, delta):
            return delta_rate(self.coefficients(np.array([s])), self.a, self.b, delta[None])[0]

        sol = solve_ivp(rhs, (s0, s1), np.zeros(3), method="DOP853", rtol=rtol, atol=atol, dense_output=True)
        if sol.status != 0 or not np.all(np.isfinite(sol.y)):
            raise AuxiliarySolveError(f"the auxiliary ODE for delta(s) failed on [{min(s0, s1):.6g}, "
                                      f"{max(s0, s1):.6g}]: {sol.message}")
        return sol.sol

    def delta(self, s):
        s = np.asarray(s, dtype=float)
        out = np.zeros(s.shape + (3,))
        up = s >= self.s_c
        for mask, sol in ((up, self._branches[0]), (~up, self._branches[1])):
            if np.any(mask) and sol is not None:
                out[mask] = sol(s[mask]).T
        return out

    def at(self, s):
        """delta (..., 3), omega (..., 3), xi (...) at s (any shape)."""
        s = np.asarray(s, dtype=float)
        delta = self.delta(s)
        omega, xi = algebraic(self.coefficients(s), self.a, self.b, delta)
        return delta, omega, xi

    def fields_at(self, x):
        """delta, omega, xi at in-plane points x (..., 2) (the interface the construction uses),
        evaluated once per distinct s; omega and xi are read-only broadcast views."""
        from origami_sym.surface.fields1d import Lines

        lines = Lines(np.asarray(x, dtype=float) @ self.s_tilde)
        delta, omega, xi = self.at(lines.values)
        return lines.spread(delta), lines.spread(omega, copy=False), lines.spread(xi, copy=False)

    def residuals(self, s, h=1e-4):
        """Max-norm residuals of the two local-frame equations at s, with d delta/ds by a
        4th-order central difference of the dense solution (a different route than the ODE)."""
        s = np.asarray(s, dtype=float)
        dd = (-self.delta(s + 2 * h) + 8 * self.delta(s + h) - 8 * self.delta(s - h) + self.delta(s - 2 * h)) / (12 * h)
        delta, omega, xi = self.at(s)
        k = self.coefficients(s)
        e_u = (self.a * dd + np.cross(k["omega_u0"], delta) - np.cross(omega, k["u"]) - xi[..., None] * k["du"]
               + 0.5 * k["h_u"])
        e_v = (self.b * dd + np.cross(k["omega_v0"], delta) - np.cross(omega, k["v"]) - xi[..., None] * k["dv"]
               + 0.5 * k["h_v"])
        return float(np.max(np.abs(e_u))), float(np.max(np.abs(e_v)))
