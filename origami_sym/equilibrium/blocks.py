"""The Hessian's sparsity pattern as 3 x 3 blocks over pairs of free vertices, and the scatter into it.

Clamps are whole vertices (:meth:`~origami_sym.equilibrium.assembly.System.set_clamped`), so the
free dofs come in triples (x, y, z of one free vertex, free dof 3 r + a for the free vertex of
rank r) and the Hessian over them is a matrix of 3 x 3 blocks over pairs of free vertices. The
pattern is built over vertex pairs - 10 per panel, 15 per hinge, 25 per fold cross term - instead
of over the 78 / 120 / 225 dof entries of the element Hessians, and without a sort: every
coupled pair (p, q), p <= q, differs by one of a few lattice offsets q - p (the elements are
fixed vertex stencils of the (i, j) grid), so a table (free vertex p, offset) -> block numbers
the blocks in (row, column) order by one cumulative sum.

Storage of the upper sums: 9 values per block (p, q), p < q, entry (a, b) at 9 s + 3 a + b for
dof row 3 p + a and column 3 q + b; a diagonal block (p, p) uses only its upper entries a <= b.
An element entry (i, j) (local dofs, vertex i // 3 at global P, j // 3 at Q, components
a = i % 3, b = j % 3) lands at (a, b) of block (P, Q) when P < Q, at (b, a) of block (Q, P)
when P > Q (the mirror), and at (min, max) of the diagonal block when P = Q. Elements keep one
int32 block number per vertex pair (-1 for a pair with a clamped vertex); the dof position is
derived inside the scatter.
"""

from __future__ import annotations

import numpy as np

from origami_sym.barhinge import kernels

CHUNK = 1 << 16  # elements per chunk of the NumPy scatter (bounds its temporary index arrays)


class Kind:
    """One element kind: row vertices ``rows`` (n, kr), column vertices ``cols`` (n, kc) and the
    element-local dof entries (li, lj) of its Hessian output columns. Symmetric kinds (rows is
    cols) list their upper triangle i <= j; a cross kind (the fold coupling C between two hinges,
    entering as C + C^T) lists all kr x kc entries and counts an entry on a global diagonal twice."""

    def __init__(self, rows, cols=None):
        self.symmetric = cols is None
        self.rows, self.cols = rows, rows if cols is None else cols
        kr, kc = self.rows.shape[1], self.cols.shape[1]
        if self.symmetric:
            li, lj = np.triu_indices(3 * kr)
            self.pairs = np.array([(a, b) for a in range(kr) for b in range(a, kr)], dtype=np.int64)
        else:
            li, lj = (m.ravel() for m in np.meshgrid(np.arange(3 * kr), np.arange(3 * kc), indexing="ij"))
            self.pairs = np.array([(a, b) for a in range(kr) for b in range(kc)], dtype=np.int64)
        pair_index = {tuple(p): k for k, p in enumerate(self.pairs.tolist())}
        self.li, self.lj = li.astype(np.int64), lj.astype(np.int64)
        self.pair_of = np.array([pair_index[(i // 3, j // 3)] for i, j in zip(li, lj)], dtype=np.int64)
        self.diagonal_factor = 1.0 if self.symmetric else 2.0
        self.slots = None  # (n, n_pairs) int32 block numbers, set by BlockPattern


def _scatter_loop(rows, cols, slots, pair_of, li, lj, values, diagonal_factor, out):
    for e in range(values.shape[0]):
        for k in range(values.shape[1]):
            s = slots[e, pair_of[k]]
            if s < 0:
                continue
            a, b = li[k] % 3, lj[k] % 3
            P, Q = rows[e, li[k] // 3], cols[e, lj[k] // 3]
            v = values[e, k]
            if P < Q:
                pos = 3 * a + b
            elif P > Q:
                pos = 3 * b + a
            else:
                pos = 3 * min(a, b) + max(a, b)
                if a == b:
                    v = v * diagonal_factor
            out[9 * s + pos] += v


_COMPILED = []


def _positions(kind, start, stop):
    """NumPy fallback: (stop - start, K) positions into the upper sums (-1: clamped) and the
    diagonal factors of a chunk of elements."""
    s = kind.slots[start:stop][:, kind.pair_of].astype(np.int64)
    P = kind.rows[start:stop][:, kind.li // 3]
    Q = kind.cols[start:stop][:, kind.lj // 3]
    a, b = kind.li % 3, kind.lj % 3
    pos = np.where(P < Q, 3 * a + b, np.where(P > Q, 3 * b + a, 3 * np.minimum(a, b) + np.maximum(a, b)))
    factor = np.where((P == Q) & (a == b), kind.diagonal_factor, 1.0)
    return np.where(s >= 0, 9 * s + pos, -1), factor


def scatter(kind, values, out, start=0):
    """Add the element Hessian outputs ``values`` (n, K) of elements start .. start + n of ``kind``
    into the upper sums ``out`` (9 n_blocks,): numba loop when available, else np.bincount."""
    if not _COMPILED:
        _COMPILED.append(kernels.jit(_scatter_loop))
    stop = start + len(values)
    if _COMPILED[0] is not None:
        _COMPILED[0](kind.rows[start:stop], kind.cols[start:stop], kind.slots[start:stop], kind.pair_of, kind.li,
                     kind.lj, np.asarray(values, dtype=float), kind.diagonal_factor, out)
        return
    for c0 in range(0, len(values), CHUNK):
        c1 = min(c0 + CHUNK, len(values))
        pos, factor = _positions(kind, start + c0, start + c1)
        keep = pos >= 0
        out += np.bincount(pos[keep], (values[c0:c1] * factor)[keep], len(out))


class BlockPattern:
    """The upper 3 x 3-block pattern over free vertices of ``kinds`` (list of :class:`Kind`) on
    ``n_vertices`` vertices with the boolean vertex mask ``clamped``; sets each kind's slots."""

    def __init__(self, n_vertices, clamped, kinds):
        free = ~np.asarray(clamped, dtype=bool)
        self.free_vertices = np.flatnonzero(free)
        nfv = len(self.free_vertices)
        rank = -np.ones(n_vertices, dtype=np.int64)
        rank[self.free_vertices] = np.arange(nfv)
        columns = []  # per kind and vertex pair: (lo, offset, both free)
        for kind in kinds:
            for a, b in kind.pairs:
                P, Q = kind.rows[:, a], kind.cols[:, b]
                columns.append((np.minimum(P, Q), np.abs(Q - P), free[P] & free[Q]))
        offsets = np.unique(np.concatenate([np.unique(d) for _, d, _ in columns])) if columns else np.zeros(0, np.int64)
        self.offsets = offsets
        coupled = np.zeros((nfv, len(offsets)), dtype=bool)
        for lo, d, ok in columns:
            coupled[rank[lo[ok]], np.searchsorted(offsets, d[ok])] = True
        row, k = np.nonzero(coupled)  # row-major: by row, then by offset, i.e. by column
        del coupled
        self.n_blocks = len(row)
        table = np.full((nfv, len(offsets)), -1, dtype=np.int32)
        table[row, k] = np.arange(self.n_blocks, dtype=np.int32)
        self.block_row = row.astype(np.int64)
        self.block_col = rank[self.free_vertices[row] + offsets[k]]
        c = 0
        for kind in kinds:
            kind.slots = np.empty((len(kind.rows), len(kind.pairs)), dtype=np.int32)
            for j in range(len(kind.pairs)):
                lo, d, ok = columns[c]
                c += 1
                kind.slots[:, j] = -1
                kind.slots[ok, j] = table[rank[lo[ok]], np.searchsorted(offsets, d[ok])]
        self.n_free = 3 * nfv

    def csr_structure(self):
        """(indptr, indices, source) of the full symmetric CSR matrix over the free dofs with sorted
        columns: entry m of its data is upper_sums[source[m]]."""
        br, bc, nb = self.block_row, self.block_col, self.n_blocks
        off = np.flatnonzero(br != bc)
        # full blocks: every upper block, and the mirror of each off-diagonal one, sorted by (row, col)
        rows = np.concatenate([br, bc[off]])
        cols = np.concatenate([bc, br[off]])
        blocks = np.concatenate([np.arange(nb), off])
        mirrored = np.concatenate([np.zeros(nb, bool), np.ones(len(off), bool)])
        order = np.lexsort((cols, rows))
        rows, cols, blocks, mirrored = rows[order], cols[order], blocks[order], mirrored[order]
        del order
        nfv = self.n_free // 3
        bptr = np.searchsorted(rows, np.arange(nfv + 1))
        per_row = np.diff(bptr)  # blocks in each block row
        nnz = 9 * len(rows)
        index_type = np.int32 if nnz < 2**31 else np.int64
        indices = np.empty(nnz, dtype=index_type)
        source = np.empty(nnz, dtype=np.int32 if 9 * nb < 2**31 else np.int64)
        # the block at j of block row p holds, in dof row 3 p + a, the entries 9 bptr[p] + 3 a m_p + 3 (j - bptr[p]) + b
        for c0 in range(0, len(rows), CHUNK):
            j = np.arange(c0, min(c0 + CHUNK, len(rows)))
            p = rows[j]
            base = 9 * bptr[p] + 3 * (j - bptr[p])
            for a in range(3):
                for b in range(3):
                    dest = base + 3 * a * per_row[p] + b
                    indices[dest] = 3 * cols[j] + b
                    diagonal = rows[j] == cols[j]
                    upper = np.where(mirrored[j], 3 * b + a, 3 * a + b)
                    if a > b:
                        upper = np.where(diagonal, 3 * b + a, upper)
                    source[dest] = 9 * blocks[j] + upper
        indptr = np.zeros(self.n_free + 1, dtype=index_type)
        indptr[1:] = np.cumsum(np.repeat(3 * per_row, 3))
        return indptr, indices, source


__all__ = ["BlockPattern", "CHUNK", "Kind", "scatter"]
