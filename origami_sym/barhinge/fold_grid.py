"""The triangulated grid of a pattern as FOLD sees it: faces, edges and signed edge angles,
all as NumPy arrays (no per-edge Python loop).

Vertex (i, j) of Fig:oridom is stored at array position (r, c) = (i + 1, j + 1) of the
``pattern.shape`` grid and gets FOLD index v = r n2 + c. Each parallelogram panel (r, c) is
split along its diagonal (r+1, c)-(r, c+1) (the hinge of psi_1, eq:getBendAngles) into

    face p      = (r, c), (r+1, c), (r, c+1)           ("tri1", p = r (n2 - 1) + c)
    face P + p  = (r+1, c), (r+1, c+1), (r, c+1)       ("tri2", P = number of panels)

both counterclockwise whenever the panel is (seen from the side its normal n_{i,j,1} points to).

Edges are the sorted vertex pairs [a, b], a < b, in lexicographic order. The pairs starting
at vertex v are, by increasing b, the panel edge (v, v+1), the diagonal (v, v+n2-1) and the
panel edge (v, v+n2); so the sorted table is a (vertices, 3) slot array with the missing slots
masked out. Every row but the last has the same slots shifted by n2, so one row is built and
tiled (3x faster than masking the whole slot array).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from origami_sym.algebra.vec3 import cross, dot

BOUNDARY, DIAGONAL, CREASE = 0, 1, 2  # edge kinds: "B", the panel diagonals "F", panel edges "M"/"V"


@dataclass(frozen=True)
class GridTopology:
    shape: tuple
    faces: np.ndarray  # (2 P, 3) int
    edges: np.ndarray  # (E, 2) int, sorted pairs, lexicographic order
    kinds: np.ndarray  # (E,) BOUNDARY / DIAGONAL / CREASE
    mask: np.ndarray  # (n1, n2, 3) bool: which slots of the slot table are edges


@functools.lru_cache(maxsize=1)
def grid_topology(shape):
    """Faces, edges and edge kinds of the triangulated (n1, n2) vertex grid. The last one is kept
    (read-only): the files of one recovery level share it."""
    n1, n2 = shape
    col = np.arange(n2)
    base = (np.arange(n1 - 1) * n2)[:, None] + col[:-1]  # vertex (r, c) of each panel, r-major
    faces = np.concatenate([base.reshape(-1, 1) + [0, n2, 1], base.reshape(-1, 1) + [n2, n2 + 1, 1]])
    # every row but the last has the same slots, shifted by n2: build one row, tile it
    row_mask = np.stack([col < n2 - 1, col >= 1, np.ones(n2, dtype=bool)], axis=-1)
    mask = np.zeros((n1, n2, 3), dtype=bool)
    mask[:-1] = row_mask
    mask[-1, :, 0] = col < n2 - 1
    row = np.stack(np.broadcast_arrays(col[:, None], col[:, None] + [1, n2 - 1, n2]), axis=-1)[row_mask]
    last = np.stack([col[:-1], col[:-1] + 1], axis=-1) + (n1 - 1) * n2
    edges = np.concatenate([(row + (np.arange(n1 - 1) * n2)[:, None, None]).reshape(-1, 2), last])
    row_kinds = np.empty((n2, 3), dtype=np.int8)
    row_kinds[:, 0] = CREASE  # (r, c)-(r, c+1): boundary on the first and last row only
    row_kinds[:, 1] = DIAGONAL
    row_kinds[:, 2] = np.where((col == 0) | (col == n2 - 1), BOUNDARY, CREASE)  # (r, c)-(r+1, c)
    first_row = row_kinds.copy()
    first_row[:, 0] = BOUNDARY
    kinds = np.concatenate([first_row[row_mask], np.tile(row_kinds[row_mask], n1 - 2),
                            np.full(n2 - 1, BOUNDARY, dtype=np.int8)])
    topology = GridTopology((n1, n2), faces, edges, kinds, mask)
    for array in (faces, edges, topology.kinds, mask):
        array.setflags(write=False)
    return topology


def _signed_angle(d, n, m):
    """FOLD fold angle (radians) from face normal n to m about the edge direction d, where d runs
    counterclockwise along the face of n: -atan2(d.(n x m) / |d|, n.m). Positive = valley (the
    faces turn towards their normals). n, m need not be unit (atan2 is scale invariant). Vectors
    have their components on the first axis (vec3's layout: each component one contiguous array)."""
    sine = dot(d, cross(n, m)) / np.sqrt(dot(d, d))
    return -np.arctan2(sine, dot(n, m))


def _part(v, index):
    return [c[index] for c in v]


_BLOCK_VALUES = 1 << 14  # vertices per block of grid rows (fastest of 2^11..2^16 at 513 x 513: 28 ms, whole grid 50 ms)


def edge_angles(topology, y):
    """Signed dihedral angle (degrees, FOLD sign convention) of every edge of the grid for vertex
    positions ``y`` (n1, n2, 3); 0 on boundary edges. Diagonals carry the panel bending.

    The grid is taken a block of panel rows at a time (each block with the panel row before it,
    for the edges between rows): the same operations on every element as on the whole grid at
    once, so the same bits, but ~1.8x faster at 10^5-10^6 vertices, where whole-grid temporaries
    no longer fit in the caches."""
    Y = np.ascontiguousarray(np.moveaxis(np.asarray(y, dtype=float), -1, 0))  # (3, n1, n2): ~2x faster than (..., 3)
    n1, n2 = topology.shape
    slots = np.zeros((n1, n2, 3))
    rows = max(1, _BLOCK_VALUES // n2)
    for p0 in range(0, n1 - 1, rows):
        p1 = min(p0 + rows, n1 - 1)
        _block_angles(Y, slots, max(p0 - 1, 0), p0, p1)
    angles = slots[topology.mask]
    return np.degrees(angles, out=angles)


def _block_angles(Y, slots, q0, p0, p1):
    """The slots of panel rows p0..p1-1 (normals from panel row q0 = p0 - 1, or 0, on)."""
    n1 = Y.shape[1]
    B = Y[:, q0:p1 + 1]  # vertex rows q0..p1
    x00, x10, x01, x11 = B[:, :-1, :-1], B[:, 1:, :-1], B[:, :-1, 1:], B[:, 1:, 1:]
    n_tri1 = cross(x10 - x00, x01 - x00)  # panel rows q0..p1-1
    n_tri2 = cross(x11 - x10, x01 - x10)
    k = p0 - q0  # panel row p0 within the block
    # (r, c)-(r, c+1), interior rows r >= 1: tri1 of panel (r, c) runs (r, c+1) -> (r, c), tri2 of (r-1, c) beside it
    r0, r1 = max(p0, 1), min(p1, n1 - 1)
    if r1 > r0:
        a, b = r0 - q0, r1 - q0
        slots[r0:r1, :-1, 0] = _signed_angle(B[:, a:b, :-1] - B[:, a:b, 1:], _part(n_tri1, np.s_[a:b]),
                                             _part(n_tri2, np.s_[a - 1:b - 1]))
    # diagonal (r, c+1)-(r+1, c) (slot of its smaller index (r, c+1)): tri1 runs (r+1, c) -> (r, c+1)
    slots[p0:p1, 1:, 1] = _signed_angle(x01[:, k:] - x10[:, k:], _part(n_tri1, np.s_[k:]), _part(n_tri2, np.s_[k:]))
    # (r, c)-(r+1, c), interior columns: tri1 of (r, c) runs (r, c) -> (r+1, c), tri2 of (r, c-1) below it
    slots[p0:p1, 1:-1, 2] = _signed_angle(B[:, k + 1:, 1:-1] - B[:, k:-1, 1:-1], _part(n_tri1, np.s_[k:, 1:]),
                                          _part(n_tri2, np.s_[k:, :-1]))
