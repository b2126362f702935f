"""Sparse direct solvers for the Newton directions, and the nested-dissection ordering of the lattice.

The Hessian over the free dofs couples vertex (i, j) with every vertex (i', j') with
|i - i'| <= 2 and |j - j'| <= 2 except the four corners (21-vertex stencil: a fold term joins the
beta hinge of eq:getBetas and the gamma hinge of eq:getGammas at one vertex, together 3 x 3
vertices, and two such terms overlap by one row or column). Two lattice lines of vertices
therefore separate the grid. :func:`nested_dissection` orders the free vertices by recursive
bisection of the (i, j) index box along its longer side with a separator of two lattice lines,
the two halves first and the separator last (George's nested dissection, O(n log n) factor
entries and O(n^1.5) factorization work on a 2D grid of n vertices).

Solvers (the key is ``NewtonOptions.solver``):

* ``"cholmod"``: CHOLMOD's supernodal Cholesky (SuiteSparse, bundled by the ``cvxopt`` wheel;
  optional extra ``origami-sym[cholmod]``) with CHOLMOD's own AMD ordering (measured faster than
  the nested dissection up to 2^-6 on this machine, benchmarks/RELAX.md); ``"cholmod-nd"``: the
  same with the nested-dissection permutation (less factorization work from 2^-5 on). The symbolic
  analysis is done once per pattern and reused for every shift and iteration. It factors only
  positive definite matrices: an indefinite H + mu I raises, and Newton's shift loop grows mu.
* ``"superlu-nd"``: SciPy's SuperLU on the symmetrically permuted matrix P A P^T (nested
  dissection) with natural column order and diagonal pivoting preferred (``SymmetricMode``).
* ``"superlu"``: SciPy's SuperLU with its own MMD_AT_PLUS_A ordering (the always-available
  fallback).
* ``"pardiso"``: Intel MKL PARDISO through ``pypardiso`` (optional extra ``origami-sym[pardiso]``).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from origami_sym.errors import BarHingeError

SEPARATOR_WIDTH = 2  # lattice lines per separator: the Hessian couples vertices up to 2 apart
LEAF = 4  # boxes with no side longer than this are ordered row by row

SOLVERS = {
    "cholmod": "CHOLMOD supernodal Cholesky (SuiteSparse via cvxopt), AMD ordering",
    "cholmod-nd": "CHOLMOD supernodal Cholesky (SuiteSparse via cvxopt), lattice nested dissection",
    "superlu-nd": "scipy.sparse.linalg.splu (SuperLU), lattice nested dissection, symmetric mode",
    "superlu": "scipy.sparse.linalg.splu (SuperLU, MMD_AT_PLUS_A)",
    "pardiso": "pypardiso (Intel MKL PARDISO, its own METIS ordering; optional extra origami-sym[pardiso])",
}
EXTRAS = {"cholmod": ("cvxopt", "cholmod"), "cholmod-nd": ("cvxopt", "cholmod"), "pardiso": ("pypardiso", "pardiso")}
NEEDS_ORDERING = ("cholmod-nd", "superlu-nd")  # solvers that take the nested-dissection permutation


def available(solver):
    """True when the package behind ``solver`` is installed (found, not imported: the names come from
    the fixed table EXTRAS, and finding a module runs none of its code)."""
    if solver not in EXTRAS:
        return solver in SOLVERS
    from importlib.util import find_spec

    return find_spec(EXTRAS[solver][0]) is not None


def check_solver(solver):
    """Raise a one-line BarHingeError for an unknown solver or one whose optional package is missing."""
    if solver not in SOLVERS:
        raise BarHingeError(f"unknown linear solver {solver!r}; choose one of {', '.join(SOLVERS)}")
    if not available(solver):
        package, extra = EXTRAS[solver]
        raise BarHingeError(f"solver {solver!r} needs the optional package {package}: "
                            f"pip install 'origami-sym[{extra}]' (or choose --solver superlu)")


def default_solver():
    """The measured fastest solver that is installed (benchmarks/RELAX.md), else SuperLU."""
    return "cholmod" if available("cholmod") else "superlu-nd"


# -- ordering -----------------------------------------------------------------------------------
def nested_dissection(shape, clamped=None, leaf=LEAF, width=SEPARATOR_WIDTH):
    """Elimination order of the free vertices of an (n1, n2) vertex grid (flat indices i * n2 + j).

    Recursive bisection of the index box along its longer side; the separator is ``width``
    consecutive lattice lines in the middle, ordered after both halves."""
    n1, n2 = (int(s) for s in shape)
    idx = np.arange(n1 * n2).reshape(n1, n2)
    pieces = []

    def order(r0, r1, c0, c1):
        h, w = r1 - r0, c1 - c0
        if h <= 0 or w <= 0:
            return
        if max(h, w) <= max(leaf, width + 2):
            pieces.append(idx[r0:r1, c0:c1].ravel())
            return
        if h >= w:
            m = r0 + (h - width) // 2
            order(r0, m, c0, c1)
            order(m + width, r1, c0, c1)
            pieces.append(idx[m:m + width, c0:c1].ravel())
        else:
            m = c0 + (w - width) // 2
            order(r0, r1, c0, m)
            order(r0, r1, m + width, c1)
            pieces.append(idx[r0:r1, m:m + width].ravel())

    order(0, n1, 0, n2)
    vertices = np.concatenate(pieces) if pieces else np.zeros(0, dtype=np.int64)
    if clamped is not None:
        clamped = np.asarray(clamped, dtype=bool).reshape(-1)
        vertices = vertices[~clamped[vertices]]
    return vertices


def dof_permutation(shape, clamped):
    """Nested-dissection permutation of the free dofs (3 per free vertex, x y z kept together):
    ``perm[k]`` is the free-dof index eliminated k-th."""
    clamped = np.asarray(clamped, dtype=bool).reshape(-1)
    fmap = -np.ones(3 * clamped.size, dtype=np.int64)
    free = np.flatnonzero(np.repeat(~clamped, 3))
    fmap[free] = np.arange(free.size)
    vertices = nested_dissection(shape, clamped)
    return fmap[(3 * vertices[:, None] + np.arange(3)).ravel()]


# -- the factor's size before factorizing ----------------------------------------------------------
def _count_loop(indptr, indices, parent, ancestor, flag, counts):
    """Elimination tree (Liu, path compression) and column counts by row subtrees of a symmetric
    pattern given by its strictly lower rows (row i lists k < i): counts[j] = entries below the
    diagonal in column j of the Cholesky factor."""
    n = len(indptr) - 1
    for i in range(n):
        parent[i] = -1
        ancestor[i] = -1
        for t in range(indptr[i], indptr[i + 1]):
            r = indices[t]
            while ancestor[r] != -1 and ancestor[r] != i:
                nxt = ancestor[r]
                ancestor[r] = i
                r = nxt
            if ancestor[r] == -1:
                ancestor[r] = i
                parent[r] = i
    for i in range(n):
        flag[i] = i
        for t in range(indptr[i], indptr[i + 1]):
            j = indices[t]
            while flag[j] != i:
                counts[j] += 1
                flag[j] = i
                j = parent[j]


_COMPILED_COUNT = []


def factor_size(block_row, block_col, order):
    """(entries, work) of the Cholesky factor of the 3 x 3-block matrix with upper blocks
    (block_row[k], block_col[k]) over free vertices eliminated in ``order`` (free-vertex ranks, 3 dofs
    of a vertex consecutive, as :func:`dof_permutation`): the exact symbolic counts of the simplicial
    factor (supernodal storage adds its padding), work = sum_j c_j^2 over dof columns. None without
    numba (the count walks every entry of the vertex-level factor)."""
    from origami_sym.barhinge import kernels

    if not _COMPILED_COUNT:
        _COMPILED_COUNT.append(kernels.jit(_count_loop))
    if _COMPILED_COUNT[0] is None:
        return None
    n = len(order)
    label = np.empty(n, dtype=np.int64)
    label[order] = np.arange(n)
    a, b = label[block_row], label[block_col]
    off = a != b
    hi, lo = np.maximum(a, b)[off], np.minimum(a, b)[off]
    sort = np.argsort(hi, kind="stable")
    indices = lo[sort]
    indptr = np.searchsorted(hi[sort], np.arange(n + 1))
    counts = np.zeros(n, dtype=np.int64)
    _COMPILED_COUNT[0](indptr, indices, np.empty(n, np.int64), np.empty(n, np.int64), np.empty(n, np.int64), counts)
    # a vertex column with s entries below its diagonal block gives dof columns of 3 s + 3, 3 s + 2, 3 s + 1
    entries = int(9 * counts.sum() + 6 * n)
    c = 3.0 * counts
    work = float(np.sum((c + 3) ** 2 + (c + 2) ** 2 + (c + 1) ** 2))
    return entries, work


#: bytes per entry of the simplicial factor count (:func:`factor_size`) that CHOLMOD's supernodal
#: factor occupies: measured at 2^-7 (Miura, nested dissection): 15815 MiB of factor storage for
#: 1.649e9 entries = 10.1 B (float64 values, the full dense diagonal block of every supernode and
#: the relaxed amalgamation's zeros); entries relative to the nested dissection's count: AMD
#: measured 1.00 - 1.05 x (2^-5, 2^-6), LU factors store L and U (~2 x, SuperLU's MMD ~4 x)
FACTOR_BYTES = 10.1
FILL_RELATIVE_TO_ND = {"cholmod": 1.1, "cholmod-nd": 1.0, "pardiso": 1.1, "superlu-nd": 2.0, "superlu": 4.0}
#: bytes per stored Hessian entry (full CSR) that the factorization adds next to the factor (Newton
#: drops the CSR values, and when memory is tight the assembly's index arrays, before factorizing;
#: what stays is cvxopt's upper copy, int64 indices and values, and CHOLMOD's working copies):
#: calibrated on the same 2^-7 run, peak RSS 20733 MiB against ~3.4 GiB when Newton started
HESSIAN_BYTES = 10


def available_memory():
    """Bytes the machine can still give this process (MemAvailable of /proc/meminfo), or None."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        return None
    return None


def memory_estimate(system, solver):
    """(bytes, factor entries) a Newton solve of ``system`` with ``solver`` needs beyond what is
    already allocated: the factor (exact symbolic count of the nested-dissection order, scaled by
    FILL_RELATIVE_TO_ND for the other orders) and the Hessian copies next to it; None without numba."""
    rows, cols = system.block_pattern()
    rank = -np.ones(system.n_vertices, dtype=np.int64)
    free_vertices = np.flatnonzero(~system.clamped)
    rank[free_vertices] = np.arange(free_vertices.size)
    size = factor_size(rows, cols, rank[nested_dissection(system.pattern.shape, system.clamped)])
    if size is None:
        return None
    entries = size[0] * FILL_RELATIVE_TO_ND[solver]
    return FACTOR_BYTES * entries + HESSIAN_BYTES * system.nnz, entries


def check_memory(system, solver, available=None):
    """Refuse, before any factorization, a solve whose estimated memory exceeds what is available
    (one line with the estimate); returns the estimate (bytes, factor entries) or None (no numba,
    or no /proc/meminfo: not checked)."""
    available = available_memory() if available is None else available
    estimate = memory_estimate(system, solver)
    if estimate is None or available is None:
        return estimate
    need, entries = estimate
    if need > available:
        raise BarHingeError(f"{system.n_free} free dofs with solver {solver!r}: the factor (~{entries / 1e9:.2f}G entries) "
                            f"and Hessian need ~{need / 2**30:.1f} GiB, {available / 2**30:.1f} GiB available")
    return estimate


def trim_heap():
    """Return the C heap's free memory to the system (glibc malloc_trim) before a large factor is
    allocated: freed NumPy buffers below glibc's mmap threshold otherwise stay in the process."""
    import ctypes
    import ctypes.util

    name = ctypes.util.find_library("c")
    try:
        libc = ctypes.CDLL(name) if name else None
        if libc is not None and hasattr(libc, "malloc_trim"):
            libc.malloc_trim(0)
    except OSError:  # no glibc: nothing to trim
        pass


# -- factorizations -----------------------------------------------------------------------------
class Factorization:
    """Factor H + mu I for one sparsity pattern, many values; ``solve(H, mu, b)`` returns
    (H + mu I)^-1 b or raises ArithmeticError when the factorization fails (singular, or not
    positive definite for CHOLMOD). ``load(H)`` then ``solve(None, mu, b)`` does the same with H
    taken once: CHOLMOD copies its upper triangle, so the caller can drop H before factorizing."""

    def __init__(self, solver, perm=None):
        check_solver(solver)
        self.solver, self.perm = solver, perm if solver in NEEDS_ORDERING else None
        self._symbolic = self._A = self._H = self._factored_mu = None
        if solver in NEEDS_ORDERING and perm is None:
            raise BarHingeError(f"solver {solver!r} needs the nested-dissection permutation")
        if self.perm is not None:
            self._inverse = np.empty_like(perm)
            self._inverse[perm] = np.arange(perm.size)

    def load(self, H):
        if self.solver in ("cholmod", "cholmod-nd"):
            self._cholmod_load(H)
        else:
            self._H = H

    def solve(self, H, mu, b):
        if H is not None:
            self.load(H)
        if self.solver in ("cholmod", "cholmod-nd"):
            return self._cholmod(mu, b)
        H = self._H
        A = H + mu * sps.identity(H.shape[0], format="csr") if mu else H
        if self.solver == "superlu-nd":
            p = self.perm
            Ap = A.tocsr()[p][:, p].tocsc()
            try:
                lu = spla.splu(Ap, permc_spec="NATURAL", diag_pivot_thresh=0.0, options={"SymmetricMode": True})
            except RuntimeError as exc:  # exactly singular
                raise ArithmeticError(str(exc)) from exc
            return lu.solve(b[p])[self._inverse]
        if self.solver == "pardiso":
            import pypardiso

            try:
                return pypardiso.PyPardisoSolver(mtype=-2).solve(sps.triu(A, format="csr"), b)
            except Exception as exc:  # PyPardisoError and friends: report as a failed factorization
                raise ArithmeticError(str(exc)) from exc
        try:
            return spla.splu(A.tocsc(), permc_spec="MMD_AT_PLUS_A").solve(b)
        except RuntimeError as exc:
            raise ArithmeticError(str(exc)) from exc

    def release(self):
        """Drop the numeric factor (and CHOLMOD's symbolic analysis, which holds it) so that its
        memory is free while the next Hessian is assembled; the next solve analyses again."""
        self._symbolic = self._factored_mu = None

    def factored(self):
        """True when a CHOLMOD factor of the loaded values is alive: ``solve(None, mu, b)`` with the
        same shift then only solves (what Newton's chord steps use)."""
        return self._factored_mu is not None

    @staticmethod
    def _fingerprint(H):
        """The pattern's identity without keeping its index arrays alive: row pointers and a sample
        of column indices (the assembly's pattern changes only with the clamp set, which changes
        the dimension or the row pointers)."""
        return H.shape, H.indptr.copy(), H.indices[:: max(1, H.nnz // 4096)].copy(), int(np.sum(H.indices, dtype=np.int64))

    def _same_pattern(self, H):
        if self._A is None:
            return False
        shape, indptr, sample, total = self._pattern
        return (H.shape == shape and np.array_equal(H.indptr, indptr)
                and np.array_equal(H.indices[:: max(1, H.nnz // 4096)], sample)
                and int(np.sum(H.indices, dtype=np.int64)) == total)

    def _cholmod_load(self, H):
        from cvxopt import matrix, spmatrix

        H = H.tocsr()
        n = H.shape[0]
        if not self._same_pattern(H):
            self._A = None
            # the upper triangle, in CSC order (H is symmetric: the CSR row i read as column i)
            row_of = np.repeat(np.arange(n, dtype=H.indices.dtype), np.diff(H.indptr))
            keep = np.flatnonzero(H.indices <= row_of)
            self._keep = keep.astype(np.int32) if keep.size < 2**31 else keep
            I, J = H.indices[keep].astype(np.int64), row_of[keep].astype(np.int64)
            del keep, row_of
            self._diagonal = np.flatnonzero(I == J)
            if self._diagonal.size != n:
                raise BarHingeError("the Hessian pattern lacks diagonal entries (a free dof in no element?)")
            A = spmatrix(matrix(H.data[self._keep]), matrix(I), matrix(J), (n, n))
            if not (np.array_equal(np.array(A.I).ravel(), I) and np.array_equal(np.array(A.J).ravel(), J)):
                raise BarHingeError("the Hessian's CSR indices are not sorted (expected the assembly's canonical CSR)")
            del I, J
            self._A, self._pattern, self._symbolic = A, self._fingerprint(H), None
        else:
            # same pattern, column-major order: new values without a rebuild
            self._A.V = matrix(H.data[self._keep])
        self._mu, self._factored_mu = 0.0, None

    def _cholmod(self, mu, b):
        from cvxopt import cholmod, matrix

        A = self._A
        if mu != self._mu:  # shift the diagonal (rare: indefinite Hessians)
            values = np.array(A.V).ravel()
            values[self._diagonal] += mu - self._mu
            A.V = matrix(values)
            del values
            self._mu = mu
        saved = dict(cholmod.options)
        # supernodal LL^T; nmethods 1: exactly the given order, 0: CHOLMOD's default (AMD; no METIS in cvxopt)
        cholmod.options.update(supernodal=2, nmethods=0 if self.perm is None else 1)
        try:
            if self._symbolic is None:
                self._factored_mu = None
                self._symbolic = (cholmod.symbolic(A, uplo="U") if self.perm is None else
                                  cholmod.symbolic(A, p=matrix(self.perm.astype(np.int64)), uplo="U"))
            if self._factored_mu != mu:
                self._factored_mu = None
                cholmod.numeric(A, self._symbolic)  # ArithmeticError when not positive definite
                self._factored_mu = mu
            x = matrix(np.asarray(b, dtype=float).reshape(-1, 1))
            cholmod.solve(self._symbolic, x)
        finally:
            cholmod.options.clear()
            cholmod.options.update(saved)
        return np.array(x).reshape(-1)


__all__ = ["NEEDS_ORDERING", "SOLVERS", "Factorization", "available", "check_solver", "default_solver", "dof_permutation",
           "factor_size", "memory_estimate", "check_memory",
           "available_memory", "nested_dissection", "trim_heap"]
