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

Cost. Everything but tau depends on s alone, so it is computed once per distinct s
(:class:`Lines`): with exp(tau W) = I + s1(tau) W + c2(tau) W^2 (and likewise the integral)
the products R_b W, R_b W^2, R_b w, R_b W w, R_b W^2 w are per-line constants and a point
costs two trigonometric functions and a few multiply-adds. The vertices and cell centres of
a pattern share O(sqrt(n)) lines, found by one comparison pass (no sort of all n values).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from origami_sym.algebra.vec3 import skew as _skew
from origami_sym.surface.reconstruct import _qmul_pure, quat_to_rot

_NEEDED = ("omega_u0", "omega_v0", "u", "v")
# points per block: the per-point temporaries (a few dozen) then stay in the CPU caches
BLOCK = 1 << 15
_SERIES = 1e-4  # |tau omega| below which the Taylor series replace the closed forms


def periodic(a, axis, period=1):
    """Whether ``a`` (first two axes: a grid) repeats with ``period`` along grid axis ``axis``."""
    if axis == 0:
        return bool(np.all(a[period:] == a[:-period]))
    return bool(np.all(a[:, period:] == a[:, :-period]))


def block(a, axis, r0, r1):
    """Rows r0:r1 of a grid quantity held per grid column (axis 0: shape (B, ...)), per grid row
    (axis 1: (A, ...)) or per grid point (None: (A, B, ...)), broadcastable against (r1 - r0, B)."""
    if axis == 0:
        return a[None]
    if axis == 1:
        return a[r0:r1, None]
    return a[r0:r1]


class Lines:
    """The distinct values of s over a grid of points, and the way back to the grid.

    s (any shape) is viewed as the grid (first axis, all others); 1D s as one column. On the
    lattice-aligned grids of the construction s repeats along one grid axis - with period 1 on
    the cell centres, period 2 on the pattern vertices (the crease offsets t1, t2 alternate) -
    which a comparison pass detects; otherwise ``np.unique`` sorts all values. The grid splits
    into ``period`` interleaved phases on which s is constant along ``axis``."""

    def __init__(self, s):
        s = np.asarray(s, dtype=float)
        self.shape = s.shape
        s2 = s.reshape(s.shape[0], -1) if s.ndim >= 2 else s.reshape(-1, 1)
        self.rows, self.cols = s2.shape
        self.axis, self.period = None, 1
        if s2.size:
            for axis, period in ((0, 1), (1, 1), (0, 2), (1, 2)):
                if periodic(s2, axis, period):
                    self.axis, self.period = axis, period
                    break
        key = s2[:self.period] if self.axis == 0 else s2[:, :self.period] if self.axis == 1 else s2
        self.values, inv = np.unique(key, return_inverse=True)
        self._inv = inv.reshape(key.shape)

    def phases(self):
        """(index, lines): the sub-grid ``grid[index]`` of each phase and the index into
        ``values`` of its grid columns (axis 0), grid rows (axis 1) or grid points (None)."""
        P, inv = self.period, self._inv
        if self.axis is None:
            return [((slice(None), slice(None)), inv)]
        if self.axis == 0:
            return [((slice(q, None, P), slice(None)), inv[q]) for q in range(P)]
        return [((slice(None), slice(q, None, P)), inv[:, q]) for q in range(P)]

    def prepare(self, a, lines):
        """Per-value a (k, ...) onto the varying line of a phase (left per value without structure)."""
        return a if self.axis is None else a[lines]

    def block(self, a, lines, r0, r1):
        """Rows r0:r1 of a phase's sub-grid from a prepared array, broadcastable against them."""
        return block(a, self.axis, r0, r1) if self.axis is not None else a[lines[r0:r1]]

    def spread(self, a, copy=True):
        """Per-value a (k, ...) as an array of shape s.shape + a.shape[1:]; ``copy=False`` gives a
        read-only broadcast view instead when s is 2D and constant along an axis (no memory)."""
        a = np.asarray(a)
        if not copy and self.period == 1 and self.axis is not None and len(self.shape) == 2:
            (_, lines), = self.phases()
            return np.broadcast_to(self.block(self.prepare(a, lines), lines, 0, self.rows), self.shape + a.shape[1:])
        out = np.empty((self.rows, self.cols) + a.shape[1:], dtype=a.dtype)
        for index, lines in self.phases():
            sub = out[index]
            sub[...] = self.block(self.prepare(a, lines), lines, 0, sub.shape[0])
        return out.reshape(self.shape + a.shape[1:])


def _series_coefficients(tau, a):
    """s1, c2, i3 with exp(tau W) = I + s1 W + c2 W^2, int_0^tau exp(sigma W) = tau I + c2 W + i3 W^2
    (a = |omega| tau), closed forms and, for |a| < _SERIES, their Taylor series."""
    with np.errstate(divide="ignore", invalid="ignore"):
        sa = np.sin(a)
        r = tau / a
        r2 = r * r
        s1 = sa * r
        c2 = 2 * np.sin(0.5 * a) ** 2 * r2  # 1 - cos a without the cancellation
        i3 = (a - sa) * (r2 * r)
    small = np.abs(a) < _SERIES
    if small.any():
        ts, as2 = tau[small], a[small] ** 2
        s1[small] = ts * (1 - as2 / 6)
        c2[small] = ts**2 * (0.5 - as2 / 24)
        i3[small] = ts**3 * (1 / 6 - as2 / 120)
    return s1, c2, i3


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
            f = self.cheb(np.array([s]), channels=_NEEDED)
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

    def _per_line(self, s):
        """The s-only factors at the distinct s: |omega_t|, R_b, R_b W, R_b W^2 (k, 3, 3) and
        y_b, R_b w, R_b W w, R_b W^2 w (k, 3), w = A_eff t."""
        Y = self.base(s)
        Rb, yb = quat_to_rot(Y[..., :4]), Y[..., 4:]
        f = self.cheb(s, channels=_NEEDED)
        om_t = self.lam_t[0] * f["omega_u0"] + self.lam_t[1] * f["omega_v0"]
        w_t = self.lam_t[0] * f["u"] + self.lam_t[1] * f["v"]
        RW = Rb @ _skew(om_t)
        RW2 = RW @ _skew(om_t)
        mv = lambda A, x: np.einsum("...ij,...j->...i", A, x)  # noqa: E731
        return np.linalg.norm(om_t, axis=-1), [Rb, RW, RW2], [yb, mv(Rb, w_t), mv(RW, w_t), mv(RW2, w_t)]

    def _evaluate(self, x, rotations):
        x = np.asarray(x, dtype=float)
        lines = Lines(x @ self.s_tilde)
        x2 = x.reshape(lines.rows, lines.cols, 2)
        norm, mats, vecs = self._per_line(lines.values)
        # one contiguous array per component: strided operands would defeat the SIMD loops
        per_line = [norm] + [np.ascontiguousarray(a.reshape(len(norm), math.prod(a.shape[1:])).T) for a in vecs + mats]
        R = np.empty((lines.rows, lines.cols, 9)) if rotations else None
        y = np.empty((lines.rows, lines.cols, 3))
        for index, which in lines.phases():
            prepared = [lines.prepare(per_line[0], which)] + [[lines.prepare(c, which) for c in a]
                                                              for a in per_line[1:]]
            xq, yq = x2[index], y[index]
            Rq = R[index] if rotations else None
            rows, cols = xq.shape[:2]
            step = max(1, BLOCK // max(cols, 1))
            buf = np.empty((12 if rotations else 3, min(step, rows), cols))
            for r0 in range(0, rows, step):
                r1 = min(rows, r0 + step)
                take = lambda a: lines.block(a, which, r0, r1)  # noqa: E731
                tau = (xq[r0:r1] - self.center) @ self.t_hat
                s1, c2, i3 = _series_coefficients(tau, take(prepared[0]) * tau)
                yb, q0, q1, q2, Rb, P1, P2 = prepared[1:]
                out = buf[:, :r1 - r0]
                for i in range(3):
                    out[i] = take(yb[i]) + tau * take(q0[i]) + c2 * take(q1[i]) + i3 * take(q2[i])
                # components computed contiguously, then one interleaving copy (faster than 9
                # or 3 strided writes each touching every cache line of the block)
                yq[r0:r1] = out[:3].transpose(1, 2, 0)
                if rotations:
                    for k in range(9):
                        out[3 + k] = take(Rb[k]) + s1 * take(P1[k]) + c2 * take(P2[k])
                    Rq[r0:r1] = out[3:].transpose(1, 2, 0)
        shape = x.shape[:-1]
        return (R.reshape(shape + (3, 3)) if rotations else None), y.reshape(shape + (3,))

    def at(self, x):
        """R (..., 3, 3) and y (..., 3) at points x (..., 2)."""
        return self._evaluate(x, rotations=True)

    def y_at(self, x):
        """y (..., 3) alone at points x (..., 2): a third of the work and memory of :meth:`at`."""
        return self._evaluate(x, rotations=False)[1]
