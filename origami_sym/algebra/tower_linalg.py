"""Exact linear algebra on matrices (nested lists) of quadratic-tower elements.

Linear-algebra claims ("the solution space has dimension exactly k and is spanned by
...") are proved with a *kernel certificate* (:func:`kernel_certificate`): for the
coefficient matrix A (m x n) and the claimed spanning vectors K (n x k),

* A K = 0 (every column of K solves the system);
* an explicit inverse X of an (n-k) x (n-k) minor of A, checked as X A_minor = I
  (so rank A >= n - k, i.e. dim ker A <= k);
* an explicit inverse Y of a k x k minor of K, checked as Y K_minor = I (rank K = k).

Together: ker A = span K and dim ker A = k. The minors are found by exact Gaussian
elimination (every pivot is an exact nonzero test in the tower). The certificate is a
list of residual items ``(name, lhs, rhs)`` that must all vanish; the identity runner
checks them in either tier.

Zero entries are skipped in products: the systems of Sec. 3.2 are sparse, and a
product with an exact zero costs a full rational-function multiplication otherwise.
"""

from __future__ import annotations


def matrix_of(f, n, tower):
    """The matrix of a linear map f (list of n tower elements -> list of m) on the unit basis."""
    cols = [f([tower.one() if i == j else tower.zero() for i in range(n)]) for j in range(n)]
    return [[cols[j][i] for j in range(n)] for i in range(len(cols[0]))]


def _dot_row(row, col, zero):
    acc = zero
    for a, b in zip(row, col):
        if not (a.is_zero() or b.is_zero()):
            acc = acc + a * b
    return acc


def matmul(A, B):
    """A B for nested lists of tower elements."""
    T = A[0][0].tower
    cols = transpose(B)
    return [[_dot_row(row, col, T.zero()) for col in cols] for row in A]


def matvec(M, x):
    """M x for a nested-list matrix and a list."""
    zero = x[0].tower.zero()
    return [_dot_row(row, x, zero) for row in M]


def transpose(A):
    return [list(col) for col in zip(*A)]


def pivots(A):
    """(pivot rows, pivot columns) of exact Gaussian elimination (first nonzero pivot)."""
    M = [row[:] for row in A]
    m, n = len(M), len(M[0])
    rows = list(range(m))
    prow, pcol, r = [], [], 0
    for c in range(n):
        p = next((i for i in range(r, m) if not M[i][c].is_zero()), None)
        if p is None:
            continue
        M[r], M[p] = M[p], M[r]
        rows[r], rows[p] = rows[p], rows[r]
        inv = M[r][c].inverse()
        for i in range(r + 1, m):
            if not M[i][c].is_zero():
                f = M[i][c] * inv
                M[i] = [a if b.is_zero() else a - f * b for a, b in zip(M[i], M[r])]
        prow.append(rows[r])
        pcol.append(c)
        r += 1
        if r == m:
            break
    return prow, pcol


def size(x):
    """A cost measure of a tower element: leaves of its binary tree weighted by their degrees."""
    if x.k == 0:
        return 0 if x.a.is_zero() else 1 + x.a.num.degree() + x.a.den.degree()
    return size(x.a) + size(x.b)


def cheap_pivots(A):
    """(pivot rows, pivot columns) of exact Gaussian elimination that prefers cheap pivots: columns
    by increasing fill (number of nonzeros, then total size), in each the smallest nonzero entry.
    Any maximal set of pivots certifies the rank; small ones keep the minor and its inverse small."""
    M = [row[:] for row in A]
    m, n = len(M), len(M[0])
    order = sorted(range(n), key=lambda c: (sum(not M[i][c].is_zero() for i in range(m)),
                                            sum(size(M[i][c]) for i in range(m)), c))
    free = list(range(m))
    prow, pcol = [], []
    for c in order:
        candidates = [i for i in free if not M[i][c].is_zero()]
        if not candidates:
            continue
        p = min(candidates, key=lambda i: (size(M[i][c]), i))
        free.remove(p)
        inv = M[p][c].inverse()
        for i in free:
            if not M[i][c].is_zero():
                f = M[i][c] * inv
                M[i] = [a if b.is_zero() else a - f * b for a, b in zip(M[i], M[p])]
        prow.append(p)
        pcol.append(c)
        if not free:
            break
    return prow, pcol


def inverse(M):
    """Gauss-Jordan inverse of a square matrix of tower elements (raises if singular)."""
    n = len(M)
    T = M[0][0].tower
    A = [row[:] + [T.one() if i == j else T.zero() for j in range(n)] for i, row in enumerate(M)]
    for c in range(n):
        # the smallest nonzero pivot (the inverse is unique; small pivots keep the rows small)
        candidates = [i for i in range(c, n) if not A[i][c].is_zero()]
        if not candidates:
            raise ZeroDivisionError("singular minor")
        p = min(candidates, key=lambda i: (size(A[i][c]), i))
        A[c], A[p] = A[p], A[c]
        inv = A[c][c].inverse()
        A[c] = [x if x.is_zero() else x * inv for x in A[c]]
        for i in range(n):
            if i != c and not A[i][c].is_zero():
                f = A[i][c]
                A[i] = [a if b.is_zero() else a - f * b for a, b in zip(A[i], A[c])]
    return [row[n:] for row in A]


def _minor_inverse_items(name, A, r):
    """Residuals X A[R][C] = I for an r x r minor found by elimination, or a false rank residual."""
    T = A[0][0].tower
    prow, pcol = cheap_pivots(A)
    if len(prow) < r:
        return [(f"{name}: rank", T.const(len(prow)), T.const(r))]
    prow, pcol = prow[:r], pcol[:r]
    minor = [[A[i][j] for j in pcol] for i in prow]
    X = inverse(minor)
    XM = matmul(X, minor)
    return [(f"{name}: (X minor)[{i},{j}] (rows {prow}, cols {pcol})", XM[i][j], T.one() if i == j else T.zero())
            for i in range(r) for j in range(r)]


def kernel_certificate(name, A, K):
    """Residuals proving ker A = span(columns of K) with dim = number of columns of K."""
    T = A[0][0].tower
    n, k = len(A[0]), len(K[0])
    AK = matmul(A, K)
    items = [(f"{name}: (A K)[{i},{j}]", AK[i][j], T.zero()) for i in range(len(A)) for j in range(k)]
    items += _minor_inverse_items(f"{name}: rank A >= {n - k}", A, n - k)
    items += _minor_inverse_items(f"{name}: rank K = {k}", transpose(K), k)
    return items
