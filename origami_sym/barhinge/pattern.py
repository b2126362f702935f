"""The discrete reference pattern of eq:OriRef and its vertex labelling (Fig. Fig:oridom).

Cells are indexed by (m, n): the cell with central vertex l (m u0 + n v0). Vertex
(i, j) of the pattern, with i = 2m + a, j = 2n + b (a, b in {0, 1}), is

    x_{i,j} = l (m u0 + n v0) + l offset(a, b),   offset = 0, t1, t2, t1 + t2,

so (2m+1, 2n) is the t1-neighbour of the centre, (2m, 2n+1) its t2-neighbour and
(2m+1, 2n+1) the corner x5 of eq:cellbyCell; x6, x7, x8 are (2m-1, 2n+1),
(2m-1, 2n-1), (2m+1, 2n-1). Panel (i, j) has lower-left corner x_{i,j} and corners
(i, j), (i+1, j), (i+1, j+1), (i, j+1) (counterclockwise); its variant is
P1 for (even, even), P2 (odd, even), P3 (odd, odd), P4 (even, odd).

The pattern covers the cells m = 0..M-1, n = 0..N-1: vertex indices
i = -1..2M-1, j = -1..2N-1, stored in arrays with a +1 index offset.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from origami_sym.errors import BarHingeError

VARIANT = np.array([[0, 3], [1, 2]])  # VARIANT[i % 2, j % 2] = panel index k - 1 of P_k
_BLOCK = 1 << 15  # vertices per block: the temporaries stay in the CPU caches


@dataclass(frozen=True)
class Pattern:
    ell: float
    M: int
    N: int
    t_r: np.ndarray  # (4, 3) reference crease vectors

    @property
    def shape(self):
        return (2 * self.M + 1, 2 * self.N + 1)

    def indices(self):
        """Integer vertex labels (i, j), each of shape ``self.shape``."""
        i = np.arange(-1, 2 * self.M)
        j = np.arange(-1, 2 * self.N)
        return np.meshgrid(i, j, indexing="ij")

    def panel_variants(self):
        """(2M, 2N) array of panel variants 0..3 (P1..P4) for panels (i, j), i, j >= -1."""
        i, j = np.meshgrid(np.arange(-1, 2 * self.M - 1), np.arange(-1, 2 * self.N - 1), indexing="ij")
        return VARIANT[i % 2, j % 2]

    def cell_vertices(self, t, lattice_u, lattice_v):
        """Vertex positions for creases t (4, 3) and lattice vectors (3,), tiled."""
        out = np.empty(self.shape + (3,))
        step = max(1, _BLOCK // self.shape[1])
        for r0 in range(0, self.shape[0], step):
            r1 = min(self.shape[0], r0 + step)
            self._vertex_rows(t, lattice_u, lattice_v, r0, r1, out[r0:r1])
        return out

    def _vertex_rows(self, t, lattice_u, lattice_v, r0, r1, out):
        """Rows r0:r1 (array index, vertex i = r - 1) of :meth:`cell_vertices` into ``out``."""
        t = np.asarray(t, dtype=float)
        offsets = np.stack([np.zeros(3), t[0], t[1], t[0] + t[1]])  # index a + 2 b
        i, j = np.arange(r0 - 1, r1 - 1), np.arange(-1, 2 * self.N)
        m = np.divmod(i, 2)[0].astype(float)[:, None]
        n, b = np.divmod(j, 2)
        # a row (cols, 3) is handled as one flat run: m u tiled along it, n v and the offsets
        # offsets[a + 2 b] (a = (r - 1) % 2 for row r) as flat per-row patterns, all summed in the
        # order (m u + n v) + offset of the per-vertex formula
        U = np.tile(np.asarray(lattice_u, dtype=float), len(j))
        NV = (n[:, None] * np.asarray(lattice_v, dtype=float)).reshape(-1)
        flat = out.reshape(len(i), 3 * len(j))
        for a in (0, 1):
            ra = slice((a + 1 - r0) % 2, None, 2)
            rows = flat[ra]
            np.multiply(m[ra], U, out=rows)
            rows += NV
            rows += offsets[a + 2 * b].reshape(-1)
        flat *= self.ell
        return out

    def reference(self):
        u0 = self.t_r[0] - self.t_r[2]
        v0 = self.t_r[1] - self.t_r[3]
        return self.cell_vertices(self.t_r, u0, v0)

    def reference_rows(self, r0, r1):
        """Rows r0:r1 of :meth:`reference`, bit for bit (for block-wise use without the whole array)."""
        u0 = self.t_r[0] - self.t_r[2]
        v0 = self.t_r[1] - self.t_r[3]
        return self._vertex_rows(self.t_r, u0, v0, r0, r1, np.empty((r1 - r0, self.shape[1], 3)))

    def panel_areas(self):
        """Reference panel areas A_ij = l^2 |t_k x t_{k+1}| per panel, shape (2M, 2N)."""
        t = self.t_r
        areas = np.array([np.linalg.norm(np.cross(t[k], t[(k + 1) % 4])) for k in range(4)])
        return self.ell**2 * areas[self.panel_variants()]


def pattern_for(design, ell, M, N):
    """The reference pattern of ``design`` with M x N cells of size ``ell``."""
    if not (np.isfinite(ell) and ell > 0):
        raise BarHingeError(f"cell size l must be a positive number, got {ell}")
    if M < 1 or N < 1:
        raise BarHingeError(f"the pattern needs at least one cell in each direction, got M={M}, N={N}")
    return Pattern(float(ell), int(M), int(N), np.array(design.floats, dtype=float))


def mechanism_deformation(pattern, state):
    """The rigid mechanism deformation y_theta (eq:MechConstructFinal) for a scalar-theta
    numeric mechanism state: every cell folded to the same theta."""
    return pattern.cell_vertices(state.t, state.u, state.v)
