"""The cell-based origami construction of Sec. 4.2 (eq:cellwise1-3, eq:TheOriConstruct).

Given smooth fields sampled at the cell centres x_bar = l (m u0~ + n v0~) - theta,
R_eff, y_eff, the panel curvatures kappa = B(theta)(omega_u0, d_u0 theta, omega_v0,
d_v0 theta) (eq:theKappaFields) and the auxiliary fields omega, xi, d - every cell is
deformed by its local, slightly bent mechanism and the intercell gaps are closed by
averaging. With omega = xi = d = 0 this is the naive ansatz. Fully vectorized over
cells (no Python loop per cell or vertex).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# (a, b, k): cell-wise point k contributes to pattern vertex (2m + a, 2n + b)
CONTRIBUTIONS = ((0, 0, 0), (1, 0, 1), (0, 1, 2), (-1, 0, 3), (0, -1, 4),
                 (1, 1, 5), (-1, 1, 6), (-1, -1, 7), (1, -1, 8))


@dataclass
class CellFields:
    """Fields at the M x N cell centres: theta (M,N), R (M,N,3,3), y (M,N,3), kappa (M,N,4),
    and the auxiliary omega (M,N,3), xi (M,N), d (M,N,3) (zero for the naive ansatz)."""

    theta: np.ndarray
    R: np.ndarray
    y: np.ndarray
    kappa: np.ndarray
    omega: np.ndarray | None = None
    xi: np.ndarray | None = None
    d: np.ndarray | None = None

    def check(self, mech_interval=None):
        for name in ("theta", "R", "y", "kappa", "omega", "xi", "d"):
            value = getattr(self, name)
            if value is not None and not np.all(np.isfinite(value)):
                raise ValueError(f"field {name} has non-finite values")
        if mech_interval is not None:
            lo, hi = (float(v) for v in mech_interval)
            bad = (self.theta <= lo) | (self.theta >= hi)
            if bad.any():
                raise ValueError(f"theta field leaves the mechanism interval ({lo:.6g}, {hi:.6g}) "
                                 f"at {int(bad.sum())} cells (e.g. theta = {self.theta[bad].flat[0]:.6g})")


def cell_centres(pattern):
    """(M, N, 2) centres l (m u0~ + n v0~)."""
    t = pattern.t_r
    u0, v0 = (t[0] - t[2])[:2], (t[1] - t[3])[:2]
    m, n = np.meshgrid(np.arange(pattern.M), np.arange(pattern.N), indexing="ij")
    return pattern.ell * (m[..., None] * u0 + n[..., None] * v0)


def _skew(w):
    z = np.zeros(w.shape[:-1])
    return np.stack([np.stack([z, -w[..., 2], w[..., 1]], -1), np.stack([w[..., 2], z, -w[..., 0]], -1),
                     np.stack([-w[..., 1], w[..., 0], z], -1)], -2)


def cellwise_points(pattern, mech, fields: CellFields):
    """(M, N, 9, 3): y_0 .. y_8 of every cell (eq:cellwise1-3)."""
    ell = pattern.ell
    M, N = pattern.M, pattern.N
    omega = np.zeros((M, N, 3)) if fields.omega is None else fields.omega
    xi = np.zeros((M, N)) if fields.xi is None else fields.xi
    d = np.zeros((M, N, 3)) if fields.d is None else fields.d
    Rl = fields.R @ (np.eye(3) + ell * _skew(omega))
    t = mech.state(fields.theta + ell * xi, outside="raise").t  # (M, N, 4, 3)
    k = fields.kappa
    t1, t2, t3, t4 = (t[..., i, :] for i in range(4))
    # slightly bent boundary tangents eq:bentBoundaries1
    t2p = t2 + ell * k[..., 0:1] * np.cross(t1, t2)
    t3p = t3 + ell * k[..., 1:2] * np.cross(t2, t3)
    t4m = t4 + ell * k[..., 2:3] * np.cross(t3, t4)
    t1m = t1 + ell * k[..., 3:4] * np.cross(t4, t1)
    rot = lambda v: ell * np.einsum("...ij,...j->...i", Rl, v)
    y0 = fields.y + ell * d
    y1, y2, y3, y4 = (y0 + rot(ti) for ti in (t1, t2, t3, t4))
    y5, y6, y7, y8 = y1 + rot(t2p), y2 + rot(t3p), y3 + rot(t4m), y4 + rot(t1m)
    return np.stack([y0, y1, y2, y3, y4, y5, y6, y7, y8], axis=2)


def assemble(pattern, points):
    """eq:TheOriConstruct: every pattern vertex is the mean of the cell-wise points that map
    to it (two for edge midpoints, four for cell corners; fewer on the boundary)."""
    M, N = pattern.M, pattern.N
    acc = np.zeros(pattern.shape + (3,))
    count = np.zeros(pattern.shape)
    for a, b, k in CONTRIBUTIONS:
        sl = (slice(1 + a, 1 + a + 2 * M, 2), slice(1 + b, 1 + b + 2 * N, 2))
        acc[sl] += points[:, :, k]
        count[sl] += 1
    if np.any(count == 0):
        raise AssertionError("every pattern vertex belongs to some cell")
    return acc / count[..., None]


def gaps(pattern, points):
    """The intercell gaps of eq:theGapsDef, as arrays over the cells that have the neighbour:
    g31, g65, g78 (u0 neighbour) of shape (M-1, N, 3) and g42, g85, g76 (v0 neighbour), (M, N-1, 3)."""
    p = points
    return {
        "g31": p[1:, :, 3] - p[:-1, :, 1], "g65": p[1:, :, 6] - p[:-1, :, 5], "g78": p[1:, :, 7] - p[:-1, :, 8],
        "g42": p[:, 1:, 4] - p[:, :-1, 2], "g85": p[:, 1:, 8] - p[:, :-1, 5], "g76": p[:, 1:, 7] - p[:, :-1, 6],
    }
