"""Reconstruction of R_eff and y_eff from a 1D soft mode (Prop. firstProp, Theorem 2.1).

Domain: a parallelogram x = o + xi d1 + chi d2, (xi, chi) in [0, 1]^2 - a rectangle in x
(d1 = L1 e1, d2 = L2 e2) or a parallelogram in lattice coordinates (d1 = L1 u0~, d2 = L2 v0~).
Normalisation as in Theorem 2.1: R_eff(<x>) = I, y_eff(<x>) = 0 at the centroid <x>.

Pfaff system (eq:firstSurface1, two-step as eq:firstODERotSolve - eq:secondODERotSolve, but
along d1 then d2): along a direction d = alpha u0~ + beta v0~ the connection is
omega_d = alpha omega_u0 + beta omega_v0 and d_d y = R (alpha u + beta v) (eq:secondSurface1).
R is carried as a quaternion q with q' = q (0, omega_d)/2 (so R' = R (omega_d x)), integrated
by DOP853 and renormalised when converted (|R^T R - I| ~ 1e-16); y is integrated with it.

The mode's fields along s are held as a Chebyshev interpolant of the profile (theta, zeta,
kappa, tau, omega_u0, omega_v0, u, v), built adaptively until its coefficient tail is below
``cheb_tol``; its error is reported.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.polynomial import chebyshev as npcheb

from origami_sym.surface import dop853
from origami_sym.surface.profile_ode import SoftModeError


# -- domains ---------------------------------------------------------------------------------
@dataclass
class Domain:
    origin: np.ndarray  # (2,)
    d1: np.ndarray  # (2,)
    d2: np.ndarray  # (2,)
    kind: str = "rectangle"

    @classmethod
    def rectangle(cls, x1=(-1.0, 1.0), x2=(-1.0, 1.0)):
        x1, x2 = [float(a) for a in x1], [float(a) for a in x2]
        if not all(np.isfinite(x1 + x2)) or x1[1] <= x1[0] or x2[1] <= x2[0]:
            raise SoftModeError(f"rectangle needs finite x1a < x1b and x2a < x2b, got {x1}, {x2}")
        return cls(np.array([x1[0], x2[0]]), np.array([x1[1] - x1[0], 0.0]), np.array([0.0, x2[1] - x2[0]]),
                   "rectangle")

    @classmethod
    def parallelogram(cls, U0, eta1=(-1.0, 1.0), eta2=(-1.0, 1.0)):
        """x = eta1 u0~ + eta2 v0~ (lattice coordinates of the proof of Prop. firstProp)."""
        e1, e2 = [float(a) for a in eta1], [float(a) for a in eta2]
        if not all(np.isfinite(e1 + e2)) or e1[1] <= e1[0] or e2[1] <= e2[0]:
            raise SoftModeError(f"parallelogram needs finite eta1a < eta1b and eta2a < eta2b, got {e1}, {e2}")
        U0 = np.asarray(U0, dtype=float)
        return cls(e1[0] * U0[:, 0] + e2[0] * U0[:, 1], (e1[1] - e1[0]) * U0[:, 0], (e2[1] - e2[0]) * U0[:, 1],
                   "parallelogram")

    @property
    def center(self):
        return self.origin + (self.d1 + self.d2) / 2

    @property
    def area(self):
        return abs(self.d1[0] * self.d2[1] - self.d1[1] * self.d2[0])

    def point(self, xi, chi):
        xi, chi = np.asarray(xi, dtype=float), np.asarray(chi, dtype=float)
        return self.origin + xi[..., None] * self.d1 + chi[..., None] * self.d2

    def corners(self):
        return self.point(np.array([0, 1, 0, 1.0]), np.array([0, 0, 1, 1.0]))

    def as_dict(self):
        return {"kind": self.kind, "origin": self.origin.tolist(), "d1": self.d1.tolist(), "d2": self.d2.tolist()}


# -- Chebyshev interpolant of the profile ------------------------------------------------------
CHANNELS = ("theta", "zeta", "kappa", "tau", "omega_u0", "omega_v0", "u", "v")
_SIZES = {"theta": 1, "zeta": 1, "kappa": 1, "tau": 1, "omega_u0": 3, "omega_v0": 3, "u": 3, "v": 3}


def _profile_channels(profile, s):
    f = profile.fields(s)
    cols = [f.theta, f.zeta, f.kappa, f.tau]
    cols = [np.asarray(x)[..., None] for x in cols] + [f.omega_u0, f.omega_v0, f.c.u, f.c.v]
    return np.concatenate(cols, axis=-1)


class ChebProfile:
    """Chebyshev interpolant on [lo, hi] of the profile channels (CHANNELS)."""

    def __init__(self, profile, lo, hi, tol=1e-13, max_n=1025):
        self.lo, self.hi = float(lo), float(hi)
        n = 33
        while True:
            k = np.arange(n)
            xk = np.cos(np.pi * (k + 0.5) / n)
            vals = _profile_channels(profile, self._to_s(xk))
            T = np.cos(np.outer(np.arange(n), np.pi * (k + 0.5) / n))  # T_j(x_k)
            coef = (2.0 / n) * T @ vals
            coef[0] /= 2
            scale = np.maximum(np.max(np.abs(vals), axis=0), 1.0)
            tail = np.max(np.abs(coef[-4:]) / scale)
            if tail < tol or n >= max_n:
                break
            n = 2 * n - 1
        self.coef, self.n, self.tail = coef, n, float(tail)
        self.dcoef = npcheb.chebder(coef, axis=0) * (2.0 / (self.hi - self.lo))
        off = np.cumsum([0] + [_SIZES[c] for c in CHANNELS])
        self.slices = {c: slice(off[i], off[i + 1]) for i, c in enumerate(CHANNELS)}
        # accuracy against the direct evaluation at off-node points
        s_test = np.linspace(self.lo, self.hi, 37)
        direct = _profile_channels(profile, s_test)
        self.interp_error = float(np.max(np.abs(self(s_test, raw=True) - direct) / scale))

    def _to_s(self, x):
        return 0.5 * (self.lo + self.hi) + 0.5 * (self.hi - self.lo) * x

    def _to_x(self, s):
        return (2 * np.asarray(s, dtype=float) - (self.lo + self.hi)) / (self.hi - self.lo)

    def __call__(self, s, raw=False, derivative=False, channels=None):
        """The channels (default: all of CHANNELS, in that order) at s; ``raw``: one array."""
        s = np.asarray(s, dtype=float)
        c = self.dcoef if derivative else self.coef
        names = CHANNELS if channels is None else tuple(channels)
        if channels is not None:  # fewer columns, a smaller product: skip the unused ones
            c = c[:, np.concatenate([np.arange(self.slices[k].start, self.slices[k].stop) for k in names])]
        out = _chebyshev_sum(self._to_x(s).reshape(-1), c).reshape(s.shape + (c.shape[1],))
        if raw:
            return out
        off = np.cumsum([0] + [_SIZES[k] for k in names])
        return {k: (out[..., off[i]] if _SIZES[k] == 1 else out[..., off[i]:off[i + 1]]) for i, k in enumerate(names)}


_VANDER_BLOCK = 4096  # points per Vandermonde matrix: (4096, n) floats stay a few MB
_FEW_POINTS = 2  # up to this many points the recurrence runs on Python floats


def _vander(x, deg):
    """numpy's chebvander(x, deg); for one or two points the same recurrence
    T_k = T_(k-1) (2x) - T_(k-2) on Python floats - bit for bit the same numbers, without a
    NumPy call per degree (the ODE right-hand sides ask for one point at a time)."""
    if x.size > _FEW_POINTS:  # contiguous along k, like the rows below: einsum then sums alike
        # chebvander's recurrence, operation for operation (so its bits), written in place: its
        # checks, temporaries and moveaxis were half the cost of a Pfaff right-hand side
        v = np.empty((deg + 1, x.size))
        v[0] = x * 0 + 1
        if deg > 0:
            x2 = 2 * x
            v[1] = x
            for i in range(2, deg + 1):
                np.multiply(v[i - 1], x2, out=v[i])
                np.subtract(v[i], v[i - 2], out=v[i])
        return np.ascontiguousarray(v.T)
    V = np.empty((x.size, deg + 1))
    for j, xj in enumerate(x.tolist()):
        x2, row = 2.0 * xj, [1.0, xj]
        for _ in range(deg - 1):
            row.append(row[-1] * x2 - row[-2])
        V[j] = row[:deg + 1]
    return V


def _chebyshev_sum(x, c):
    """sum_k c[k] T_k(x) for x (m,), c (n, C) -> (m, C): the Vandermonde matrix (three-term
    recurrence) contracted with c - several times faster than a Clenshaw pass per coefficient
    over every channel (numpy's chebval), same rounding level (tests/test_surface_modes.py).
    einsum sums each (point, channel) entry on its own, so a value does not depend on which
    other points or channels are asked with it (tests/test_recovery_fast_paths.py); a BLAS
    product does (its edge rows and columns round differently), and on the loaded 2-CPU
    machine OpenBLAS's threaded GEMM took 24 ms instead of 0.2 ms for 625 points."""
    cT = np.ascontiguousarray(c.T)
    out = np.empty((x.size, c.shape[1]))
    for i in range(0, x.size, _VANDER_BLOCK):
        out[i:i + _VANDER_BLOCK] = np.einsum("mk,ck->mc", _vander(x[i:i + _VANDER_BLOCK], c.shape[0] - 1), cT)
    return out


# -- quaternions ---------------------------------------------------------------------------------
def quat_to_rot(q):
    """The rotation matrices (..., 3, 3) of quaternions q (..., 4) = (w, x, y, z), normalised
    first (entries written into one array: the nested np.stack cost more than the arithmetic)."""
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    R = np.empty(q.shape[:-1] + (3, 3))
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - w * z)
    R[..., 0, 2] = 2 * (x * z + w * y)
    R[..., 1, 0] = 2 * (x * y + w * z)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - w * x)
    R[..., 2, 0] = 2 * (x * z - w * y)
    R[..., 2, 1] = 2 * (y * z + w * x)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def _qmul_pure(q, om):
    """q (0, om): (-qv.om, w om + qv x om)."""
    w, qv = q[..., :1], q[..., 1:]
    return np.concatenate([-np.sum(qv * om, -1, keepdims=True), w * om + np.cross(qv, om)], -1)


_PFAFF_CHANNELS = ("omega_u0", "omega_v0", "u", "v")


class FrameIntegrator:
    """R_eff, y_eff of a 1D mode on a domain (two-step Pfaff integration)."""

    def __init__(self, cheb, s_tilde, U0, domain, rtol=1e-12, atol=1e-13):
        self.cheb, self.s_tilde, self.domain = cheb, np.asarray(s_tilde, float), domain
        self.U0inv = np.linalg.inv(U0)
        self.rtol, self.atol = rtol, atol
        self.nfev = 0
        self._base = self._solve_base()

    def _rhs_factory(self, x_of_t, d):
        ab = self.U0inv @ d  # d = alpha u0~ + beta v0~

        def rhs(t, Y):
            Y = Y.reshape(-1, 7)
            x = x_of_t(t)
            f = self.cheb(x @ self.s_tilde, channels=_PFAFF_CHANNELS)  # the 12 of 20 columns it needs
            om = ab[0] * f["omega_u0"] + ab[1] * f["omega_v0"]
            w = ab[0] * f["u"] + ab[1] * f["v"]
            R = quat_to_rot(Y[:, :4])
            dq = 0.5 * _qmul_pure(Y[:, :4], om)
            dy = np.einsum("nij,nj->ni", R, w)
            return np.concatenate([dq, dy], -1).ravel()

        return rhs

    def _solve(self, rhs, Y0, t_end, t_eval=None, dense=False):
        sol = dop853.solve(rhs, (0.0, t_end), Y0, rtol=self.rtol, atol=self.atol, t_eval=t_eval, dense_output=dense)
        self.nfev += sol.nfev
        if sol.status != 0:
            raise SoftModeError(f"the Pfaff integration (eq:firstSurface1) failed: {sol.message}")
        return sol

    def _solve_base(self):
        dom, xc = self.domain, self.domain.center
        rhs = self._rhs_factory(lambda t: (xc + t * dom.d1)[None, :], dom.d1)
        Y0 = np.array([1.0, 0, 0, 0, 0, 0, 0])
        return [self._solve(rhs, Y0, 0.5, dense=True).sol, self._solve(rhs, Y0, -0.5, dense=True).sol]

    def base(self, lam):
        """(n, 7) base states at x = <x> + lam d1, lam in [-1/2, 1/2]."""
        lam = np.asarray(lam, dtype=float)
        out = np.empty((lam.size, 7))
        pos = lam >= 0
        if np.any(pos):
            out[pos] = self._base[0](lam[pos]).T
        if np.any(~pos):
            out[~pos] = self._base[1](lam[~pos]).T
        return out

    def grid(self, n1, n2):
        """x (n1, n2, 2), R (n1, n2, 3, 3), y (n1, n2, 3) on the uniform (xi, chi) grid."""
        dom = self.domain
        xi, chi = np.linspace(0, 1, n1), np.linspace(0, 1, n2)
        lam1, lam2 = xi - 0.5, chi - 0.5
        B = self.base(lam1)  # (n1, 7)
        xb = dom.center + lam1[:, None] * dom.d1
        Y = np.empty((n1, n2, 7))
        rhs = self._rhs_factory(lambda t: xb + t * dom.d2, dom.d2)
        for sign in (1, -1):
            sel = np.where(sign * lam2 >= 0)[0] if sign == 1 else np.where(lam2 < 0)[0][::-1]
            tv = lam2[sel]
            sol = self._solve(rhs, B.ravel(), sign * 0.5, t_eval=tv)
            Y[:, sel, :] = sol.y.reshape(n1, 7, -1).transpose(0, 2, 1)
        x = dom.point(*np.meshgrid(xi, chi, indexing="ij"))
        return x, quat_to_rot(Y[..., :4]), Y[..., 4:], np.linalg.norm(Y[..., :4], axis=-1)

    def at(self, x):
        """R, y at arbitrary points x (N, 2) of the domain (paths: base along d1, then along d2)."""
        dom = self.domain
        x = np.asarray(x, dtype=float).reshape(-1, 2)
        M = np.stack([dom.d1, dom.d2], axis=1)
        lam = np.linalg.solve(M, (x - dom.center).T).T  # (N, 2)
        B = self.base(lam[:, 0])
        xb = dom.center + lam[:, :1] * dom.d1
        l2 = lam[:, 1:2]
        rhs0 = self._rhs_factory(lambda t: xb + t * l2 * dom.d2, dom.d2)

        def rhs(t, Y):  # d/dt along the segment of length l2 (per point)
            return (rhs0(t, Y).reshape(-1, 7) * l2).ravel()

        sol = self._solve(rhs, B.ravel(), 1.0, t_eval=[1.0])
        Y = sol.y[:, -1].reshape(-1, 7)
        return quat_to_rot(Y[:, :4]), Y[:, 4:]


__all__ = ["ChebProfile", "Domain", "FrameIntegrator", "quat_to_rot"]
