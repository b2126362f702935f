"""Fast evaluation of R_eff, y_eff of a 1D soft mode at millions of points.

For a 1D mode (eq:1d-ansatz-def) theta, kappa, tau - hence omega_u0, omega_v0 - are
constant along the lines s = x.s~ = const. Along such a line in the unit direction t
(t.s~ = 0, t = c1 u0~ + c2 v0~) the Pfaff system eq:firstSurface1 has the constant
generator W = (omega_t x), omega_t = c1 omega_u0 + c2 omega_v0, so with tau the
distance from the base line x_b(s) = <x> + (s - s_c) s~/|s~|^2:

    R_eff(x) = R_b(s) exp(tau W),
    y_eff(x) = y_b(s) + R_b(s) [int_0^tau exp(sigma W) d sigma] A_eff(theta(s)) t,

with closed forms (Rodrigues) for both matrix functions. Only the base line is
integrated numerically (once, DOP853 on the unit quaternion, dense output); the
normalization R_eff(<x>) = I, y_eff(<x>) = 0 of Theorem 2.1 is imposed there.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from origami_sym.surface.reconstruct import _qmul_pure, quat_to_rot


def _skew(w):
    z = np.zeros(w.shape[:-1])
    return np.stack([np.stack([z, -w[..., 2], w[..., 1]], -1), np.stack([w[..., 2], z, -w[..., 0]], -1),
                     np.stack([-w[..., 1], w[..., 0], z], -1)], -2)


def _exp_and_integral(tau, omega):
    """exp(tau W) and int_0^tau exp(sigma W) d sigma for W = (omega x), stable as |omega| -> 0."""
    W = _skew(omega)
    W2 = W @ W
    a = np.linalg.norm(omega, axis=-1) * tau
    small = np.abs(a) < 1e-4
    a_safe = np.where(small, 1.0, a)
    # coefficients of W and W^2, divided by the powers of |omega| they carry
    s1 = np.where(small, tau * (1 - a**2 / 6), np.sin(a_safe) / a_safe * tau)
    c2 = np.where(small, tau**2 * (0.5 - a**2 / 24), (1 - np.cos(a_safe)) / a_safe**2 * tau**2)
    i2 = np.where(small, tau**2 * (0.5 - a**2 / 24), (1 - np.cos(a_safe)) / a_safe**2 * tau**2)
    i3 = np.where(small, tau**3 * (1 / 6 - a**2 / 120), (a_safe - np.sin(a_safe)) / a_safe**3 * tau**3)
    eye = np.eye(3)
    E = eye + s1[..., None, None] * W + c2[..., None, None] * W2
    Int = tau[..., None, None] * eye + i2[..., None, None] * W + i3[..., None, None] * W2
    return E, Int


class LineFields:
    """R_eff, y_eff at arbitrary points of a computed :class:`~origami_sym.surface.soft_mode.SoftMode`."""

    def __init__(self, mode, rtol=1e-12):
        self.cheb = mode.cheb
        self.s_tilde = np.asarray(mode.params["direction"], dtype=float)
        self.U0 = mode.coeffs.U0
        self.center = mode.domain.center
        st = self.s_tilde
        self.e_s = st / (st @ st)  # d x_b / d s
        self.t_hat = np.array([-st[1], st[0]]) / np.linalg.norm(st)
        self.s_c = float(self.center @ st)
        lo, hi = mode.params["s_range"]
        self.lam_s = np.linalg.solve(self.U0, self.e_s)
        self.lam_t = np.linalg.solve(self.U0, self.t_hat)
        self._branches = [self._integrate(self.s_c, hi, rtol), self._integrate(self.s_c, lo, rtol)]

    def _integrate(self, s0, s1, rtol):
        def rhs(s, Y):
            f = self.cheb(np.array([s]))
            om = self.lam_s[0] * f["omega_u0"][0] + self.lam_s[1] * f["omega_v0"][0]
            w = self.lam_s[0] * f["u"][0] + self.lam_s[1] * f["v"][0]  # A_eff e_s
            R = quat_to_rot(Y[:4])
            return np.concatenate([0.5 * _qmul_pure(Y[:4], om), R @ w])

        Y0 = np.array([1.0, 0, 0, 0, 0, 0, 0])
        if s1 == s0:
            return None
        return solve_ivp(rhs, (s0, s1), Y0, method="DOP853", rtol=rtol, atol=1e-14, dense_output=True).sol

    def base(self, s):
        s = np.asarray(s, dtype=float)
        out = np.empty(s.shape + (7,))
        up = s >= self.s_c
        for mask, sol in ((up, self._branches[0]), (~up, self._branches[1])):
            if np.any(mask):
                out[mask] = sol(s[mask]).T if sol is not None else np.array([1.0, 0, 0, 0, 0, 0, 0])
        return out

    def at(self, x):
        """R (..., 3, 3) and y (..., 3) at points x (..., 2)."""
        x = np.asarray(x, dtype=float)
        s = x @ self.s_tilde
        tau = (x - self.center) @ self.t_hat
        Y = self.base(s)
        Rb, yb = quat_to_rot(Y[..., :4]), Y[..., 4:]
        f = self.cheb(s.ravel())
        om_t = (self.lam_t[0] * f["omega_u0"] + self.lam_t[1] * f["omega_v0"]).reshape(s.shape + (3,))
        w_t = (self.lam_t[0] * f["u"] + self.lam_t[1] * f["v"]).reshape(s.shape + (3,))  # A_eff t
        E, Int = _exp_and_integral(tau, om_t)
        R = Rb @ E
        y = yb + np.einsum("...ij,...j->...i", Rb @ Int, w_t)
        return R, y
