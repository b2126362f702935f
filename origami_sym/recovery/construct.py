"""The cell-based origami construction of Sec. 4.2 (eq:cellwise1-3, eq:TheOriConstruct).

Given smooth fields sampled at the cell centres x_bar = l (m u0~ + n v0~) - theta,
R_eff, y_eff, the panel curvatures kappa = B(theta)(omega_u0, d_u0 theta, omega_v0,
d_v0 theta) (eq:theKappaFields) and the auxiliary fields omega, xi, d - every cell is
deformed by its local, slightly bent mechanism and the intercell gaps are closed by
averaging. With omega = xi = d = 0 this is the naive ansatz.

Evaluation: no Python loop per cell or vertex. The mechanism state and the bent tangents
depend on a cell only through theta + l xi and kappa, which for a 1D mode repeat along a
lattice direction; they are computed once per distinct value (``fields1d.Lines``). The
per-cell work runs over blocks of cell rows on contiguous component arrays, so that the
temporaries stay in the CPU caches.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from origami_sym.errors import BarHingeError
from origami_sym.surface.fields1d import Lines, block, periodic

BLOCK = 1 << 14  # cells per block: the per-cell temporaries stay in the CPU caches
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
                raise BarHingeError(f"field {name} has non-finite values")
        if mech_interval is not None:
            lo, hi = (float(v) for v in mech_interval)
            bad = (self.theta <= lo) | (self.theta >= hi)
            if bad.any():
                raise BarHingeError(f"theta field leaves the mechanism interval ({lo:.6g}, {hi:.6g}) "
                                 f"at {int(bad.sum())} cells (e.g. theta = {self.theta[bad].flat[0]:.6g})")


def cell_centres(pattern):
    """(M, N, 2) centres l (m u0~ + n v0~)."""
    t = pattern.t_r
    u0, v0 = (t[0] - t[2])[:2], (t[1] - t[3])[:2]
    m, n = np.meshgrid(np.arange(pattern.M), np.arange(pattern.N), indexing="ij")
    return pattern.ell * (m[..., None] * u0 + n[..., None] * v0)


def _times_rotation_step(R, w):
    """R (I + (w x)) on components, R (3, 3, ...), w (3, ...): the matrix product, summed in order."""
    A = [[None, -w[2], w[1]], [w[2], None, -w[0]], [-w[1], w[0], None]]  # None: the unit diagonal
    out = np.empty_like(R)
    for i in range(3):
        for j in range(3):
            terms = [R[i, k] if A[k][j] is None else R[i, k] * A[k][j] for k in range(3)]
            out[i, j] = terms[0] + terms[1] + terms[2]
    return out


def _components(a, r0, r1):
    """Rows r0:r1 of a (rows, cols, k...) array as contiguous (k, r, cols) component arrays."""
    b = a[r0:r1]
    return np.ascontiguousarray(np.moveaxis(b.reshape(b.shape[:2] + (-1,)), -1, 0))


def _tangents(pattern, mech, fields):
    """t1..t4 and the bent t2', t3', t4'-, t1'- of eq:bentBoundaries1 as (8, 3, L) components, and
    the grid axis (``fields1d.block``) along which they are constant (L = N or M), or None (per cell).

    The mechanism and the bent tangents depend on the cell only through theta + l xi and kappa;
    for a 1D mode these are functions of s and repeat along a lattice direction, so they are
    evaluated once per distinct value, not per cell."""
    ell = pattern.ell
    theta = np.asarray(fields.theta, dtype=float)
    if fields.xi is not None:
        theta = theta + ell * fields.xi
    kappa = np.asarray(fields.kappa, dtype=float)
    lines = Lines(theta)
    t = mech.state(lines.values, outside="raise").t  # (k, 4, 3)
    axis = lines.axis if lines.period == 1 and lines.axis is not None and periodic(kappa, lines.axis) else None
    if axis is None:
        t, k = lines.spread(t).reshape(-1, 4, 3), kappa.reshape(-1, 4)
    else:
        (_, which), = lines.phases()
        t, k = lines.prepare(t, which), (kappa[0] if axis == 0 else kappa[:, 0])
    t1, t2, t3, t4 = (t[..., i, :] for i in range(4))
    t2p = t2 + ell * k[..., 0:1] * np.cross(t1, t2)
    t3p = t3 + ell * k[..., 1:2] * np.cross(t2, t3)
    t4m = t4 + ell * k[..., 2:3] * np.cross(t3, t4)
    t1m = t1 + ell * k[..., 3:4] * np.cross(t4, t1)
    vecs = np.stack([t1, t2, t3, t4, t2p, t3p, t4m, t1m])  # (8, L, 3)
    vecs = np.ascontiguousarray(np.moveaxis(vecs, -1, 1))  # (8, 3, L)
    return (vecs, axis) if axis is not None else (vecs.reshape(8, 3, pattern.M, pattern.N), None)


def _point_blocks(pattern, mech, fields):
    """(m0, m1, points) for blocks of cell rows: the y_0 .. y_8 of eq:cellwise1-3 of cells
    m0 <= m < m1 as component arrays (9, 3, m1 - m0, N)."""
    ell = pattern.ell
    M, N = pattern.M, pattern.N
    vecs, axis = _tangents(pattern, mech, fields)
    step = max(1, BLOCK // N)
    for m0 in range(0, M, step):
        m1 = min(M, m0 + step)
        R = _components(fields.R, m0, m1).reshape(3, 3, m1 - m0, N)
        if fields.omega is not None:
            R = _times_rotation_step(R, ell * _components(fields.omega, m0, m1))
        y0 = _components(fields.y, m0, m1)
        if fields.d is not None:
            y0 += ell * _components(fields.d, m0, m1)
        pts = np.empty((9, 3, m1 - m0, N))
        pts[0] = y0
        # y1..y4 = y0 + l Rl t_i, y5..y8 = y1..y4 + l Rl (bent tangent), as printed
        for j in range(8):
            v = [block(vecs[j, c], axis, m0, m1) for c in range(3)]
            base = pts[j - 3] if j >= 4 else y0
            for i in range(3):
                pts[j + 1, i] = base[i] + ell * (R[i, 0] * v[0] + R[i, 1] * v[1] + R[i, 2] * v[2])
        yield m0, m1, pts


def cellwise_points(pattern, mech, fields: CellFields):
    """(M, N, 9, 3): y_0 .. y_8 of every cell (eq:cellwise1-3)."""
    out = np.empty((pattern.M, pattern.N, 9, 3))
    for m0, m1, pts in _point_blocks(pattern, mech, fields):
        out[m0:m1] = np.moveaxis(pts, (0, 1), (2, 3))
    return out


def _assembled_rows(pattern, points, first, r0, r1):
    """Vertex rows r0:r1 of eq:TheOriConstruct as components (3, r1 - r0, cols), from the points
    (9, 3, cells, N) of the cells first, first + 1, ..., which must include all that touch
    these rows. Each vertex sums its contributions in CONTRIBUTIONS order, as one pass over
    all cells would."""
    M, N = pattern.M, pattern.N
    cols = pattern.shape[1]
    acc = np.zeros((3, r1 - r0, cols))
    count = np.zeros((r1 - r0, cols))
    for a, b, k in CONTRIBUTIONS:
        lo, hi = max(0, (r0 - a) // 2), min(M, (r1 - a) // 2)  # cells m with r0 <= 1 + 2m + a < r1
        if hi <= lo:
            continue
        start = 1 + 2 * lo + a - r0
        sl = (slice(start, start + 2 * (hi - lo), 2), slice(1 + b, 1 + b + 2 * N, 2))
        acc[(slice(None),) + sl] += points[k, :, lo - first:hi - first]
        count[sl] += 1
    if np.any(count == 0):
        raise AssertionError("every pattern vertex belongs to some cell")
    return acc / count


def assemble(pattern, points):
    """eq:TheOriConstruct: every pattern vertex is the mean of the cell-wise points that map
    to it (two for edge midpoints, four for cell corners; fewer on the boundary)."""
    rows = pattern.shape[0]
    y = np.empty(pattern.shape + (3,))
    P = np.moveaxis(points, (2, 3), (0, 1))  # component view: the loops run along the cell rows
    step = 2 * max(1, BLOCK // (2 * pattern.N))
    for r0 in range(0, rows, step):
        r1 = min(rows, r0 + step)
        y[r0:r1] = np.moveaxis(_assembled_rows(pattern, P, 0, r0, r1), 0, -1)
    return y


# eq:theGapsDef: name -> (neighbour axis, point k of the neighbour cell, point k of the cell)
GAPS = {"g31": (0, 3, 1), "g65": (0, 6, 5), "g78": (0, 7, 8), "g42": (1, 4, 2), "g85": (1, 8, 5), "g76": (1, 7, 6)}


def _gap(p, axis, k_next, k_prev):
    """Point k_next of the neighbour cell along ``axis`` minus point k_prev of the cell, from the
    component view p = points moved to (9, 3, M, N): the loops then run along the cell rows."""
    if axis == 0:
        return p[k_next, :, 1:, :] - p[k_prev, :, :-1, :]
    return p[k_next, :, :, 1:] - p[k_prev, :, :, :-1]


def gaps(pattern, points):
    """The intercell gaps of eq:theGapsDef, as arrays over the cells that have the neighbour:
    g31, g65, g78 (u0 neighbour) of shape (M-1, N, 3) and g42, g85, g76 (v0 neighbour), (M, N-1, 3)."""
    p = np.moveaxis(points, (2, 3), (0, 1))
    return {name: np.moveaxis(_gap(p, *spec), 0, -1) for name, spec in GAPS.items()}


def max_abs_gap(pattern, points):
    """max |component| over all gaps of :func:`gaps`, block by block, without the gap arrays."""
    step = max(1, BLOCK // pattern.N)
    best = 0.0
    for m0 in range(0, pattern.M, step):
        # one row more for the u0 neighbours; one strided copy, then contiguous loops
        p = np.ascontiguousarray(np.moveaxis(points[m0:m0 + step + 1], (2, 3), (0, 1)))
        for axis, k_next, k_prev in GAPS.values():
            g = _gap(p if axis == 0 else p[:, :, :step], axis, k_next, k_prev)
            if g.size:
                best = max(best, float(np.max(g)), -float(np.min(g)))
    return best


def build(pattern, mech, fields: CellFields):
    """``assemble(pattern, cellwise_points(pattern, mech, fields))`` and ``max_abs_gap`` of those
    points, bit for bit, without ever holding all cell-wise points (27 numbers per cell): the
    blocks of cell rows are assembled as they are made, the last row carried to the next."""
    rows = pattern.shape[0]
    y = np.empty(pattern.shape + (3,))
    best, carry = 0.0, None
    for m0, m1, pts in _point_blocks(pattern, mech, fields):
        P = pts if carry is None else np.concatenate([carry, pts], axis=2)  # cells m0 - 1 (carried) .. m1 - 1
        for axis, k_next, k_prev in GAPS.values():
            g = _gap(P if axis == 0 else pts, axis, k_next, k_prev)
            if g.size:
                best = max(best, float(np.max(g)), -float(np.min(g)))
        # vertex row 2m (m = m1) still needs cell m1; rows below are complete
        r0, r1 = 2 * m0, (2 * m1 if m1 < pattern.M else rows)
        y[r0:r1] = np.moveaxis(_assembled_rows(pattern, P, m0 - (carry is not None), r0, r1), 0, -1)
        carry = pts[:, :, -1:]
    return y, best
