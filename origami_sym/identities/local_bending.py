"""Identities of the local bending kinematics (Sec. 3.2) and of the panel bending
angles and moduli (Sec. 4.3, Steps 3-5 and 8).

Design identities are decided in the quadratic tower of the design; structural ones
are polynomial / rational identities in generic SymPy symbols (true for every design).

Linear-algebra claims ("the solution space has dimension exactly k and is spanned by
...") are proved with a *kernel certificate* (:func:`kernel_certificate`): for the
coefficient matrix A (m x n) and the claimed spanning vectors K (n x k),

* A K = 0 (every column of K solves the system);
* an explicit inverse X of an (n-k) x (n-k) minor of A, checked as X A_minor = I
  (so rank A >= n - k, i.e. dim ker A <= k);
* an explicit inverse Y of a k x k minor of K, checked as Y K_minor = I (rank K = k).

Together: ker A = span K and dim ker A = k. The minors are found by exact Gaussian
elimination (every pivot is an exact nonzero test in the tower); both tiers then check
the certificate identities, the sampled tier at random theta at 50 and 100 digits.

Paper conventions used throughout (see docs/paper-errata.md for the errata):

* unknowns z = (omega_u0, dtheta_u0, omega_v0, dtheta_v0) in R^8 (the column order of
  B in eq:theKappas1) and kappa = (kappa_1..kappa_4);
* the bent cell (eq:bentBoundaries1, eq:cellwise1-3): y0 = centre, y_i = y0 + l t_i,
  y5 = y1 + l t_{2,+}, y6 = y2 + l t_{3,+}, y7 = y3 + l t_{4,-}, y8 = y4 + l t_{1,-};
* lattice labels (Fig:oridom): x_{i+1,j} - x_{i,j} runs along t1 (and -t3), x_{i,j+1} -
  x_{i,j} along t2 (and -t4), so the panels' corners ((i,j), (i+1,j), (i,j+1),
  (i+1,j+1)) are P1: (y0, y1, y2, y5), P2: (y3, y0, y6, y2), P3: (y7, y4, y3, y0),
  P4: (y4, y8, y0, y1).
"""

from __future__ import annotations

import functools

import mpmath
import sympy as sp

from origami_sym.algebra.numbers import _mpq
from origami_sym.identities.registry import Residuals, identity
from origami_sym.kinematics.exact import cross, dot


def graph_cached(build):
    """Cache a design builder's Residuals on the graph (exact, sampled and perturbed runs share them)."""

    @functools.wraps(build)
    def wrapper(g):
        cache = g.__dict__.setdefault("_identity_cache", {})
        key = id(build)
        if key not in cache:
            cache[key] = build(g)
        return cache[key]

    return wrapper


_TOWER = "canonical form in the quadratic tower Q(s)[r_1..r_n], s = tan(theta/2)"
_KERNEL = ("kernel certificate in the quadratic tower: A K = 0, an explicit inverse of a maximal minor of A "
           "and of a k x k minor of K (X A_minor = I, Y K_minor = I), minors found by exact Gaussian elimination")
_EXPAND = "expand/cancel of polynomial identities in generic symbols"

PANELS = ((1, 2), (2, 3), (3, 4), (4, 1))
# panel corners ((i,j), (i+1,j), (i,j+1), (i+1,j+1)) as cell vertex numbers
PANEL_CORNERS = {1: (0, 1, 2, 5), 2: (3, 0, 6, 2), 3: (7, 4, 3, 0), 4: (4, 8, 0, 1)}
# which b_ij^{+-} goes with the first angle psi_1 (diagonal (i+1,j)-(i,j+1)): '-' for 12, 34
FIRST_ANGLE_MINUS = {1: True, 2: False, 3: True, 4: False}
# Step 5 as derived from the definitions eq:getBendAngles(2): psi_{.,a} = SIGMA[k] l b kappa_k + O(l^2)
SIGMA = {1: -1, 2: 1, 3: -1, 4: 1}
# the eight expressions of eq:ugly exactly as printed: (direction (p, q) = y_p - y_q,
# first normal (a, b, c, d) = (y_a - y_b) x (y_c - y_d), second normal likewise)
UGLY = {
    (1, 1): ((1, 2), (1, 0, 2, 0), (2, 5, 1, 5)), (1, 2): ((5, 0), (5, 1, 0, 1), (0, 2, 5, 2)),
    (2, 1): ((0, 6), (0, 3, 6, 3), (6, 2, 0, 2)), (2, 2): ((2, 3), (2, 0, 3, 0), (3, 6, 2, 6)),
    (3, 1): ((4, 3), (4, 7, 3, 7), (3, 0, 4, 0)), (3, 2): ((0, 7), (0, 4, 7, 4), (7, 3, 0, 3)),
    (4, 1): ((8, 0), (8, 4, 0, 4), (0, 1, 8, 1)), (4, 2): ((1, 4), (1, 8, 4, 8), (4, 0, 1, 0)),
}
# signs of the first-order coefficients of the eq:ugly expressions, as derived
UGLY_SIGNS = {(1, 1): 1, (1, 2): -1, (2, 1): -1, (2, 2): 1, (3, 1): 1, (3, 2): -1, (4, 1): -1, (4, 2): 1}


# ---------------------------------------------------------------------------------
# exact linear algebra in the tower
# ---------------------------------------------------------------------------------
def _zero_like(x):
    return x.tower.zero()


def matrix_of(f, n, tower):
    """The matrix of a linear map f (list of n tower elements -> list of m) on the unit basis."""
    cols = [f([tower.one() if i == j else tower.zero() for i in range(n)]) for j in range(n)]
    return [[cols[j][i] for j in range(n)] for i in range(len(cols[0]))]


def matmul(A, B):
    T = A[0][0].tower
    return [[sum((A[i][q] * B[q][j] for q in range(len(B))), T.zero()) for j in range(len(B[0]))]
            for i in range(len(A))]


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
                M[i] = [a - f * b for a, b in zip(M[i], M[r])]
        prow.append(rows[r])
        pcol.append(c)
        r += 1
        if r == m:
            break
    return prow, pcol


def inverse(M):
    """Gauss-Jordan inverse of a square matrix of tower elements (raises if singular)."""
    n = len(M)
    T = M[0][0].tower
    A = [row[:] + [T.one() if i == j else T.zero() for j in range(n)] for i, row in enumerate(M)]
    for c in range(n):
        p = next((i for i in range(c, n) if not A[i][c].is_zero()), None)
        if p is None:
            raise ZeroDivisionError("singular minor")
        A[c], A[p] = A[p], A[c]
        inv = A[c][c].inverse()
        A[c] = [x * inv for x in A[c]]
        for i in range(n):
            if i != c and not A[i][c].is_zero():
                f = A[i][c]
                A[i] = [a - f * b for a, b in zip(A[i], A[c])]
    return [row[n:] for row in A]


def _minor_inverse_items(name, A, r):
    """Residuals X A[R][C] = I for an r x r minor found by elimination, or a false rank residual."""
    T = A[0][0].tower
    prow, pcol = pivots(A)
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


# ---------------------------------------------------------------------------------
# the linear systems of Sec. 3.2 (design level)
# ---------------------------------------------------------------------------------
def _sc(c, v):
    return [c * x for x in v]


def _ad(*vs):
    return [sum((v[i] for v in vs[1:]), vs[0][i]) for i in range(3)]


def compat_first_matrix(m):
    """eq:compatBendFirst as an 8 x 12 matrix on (dt_1, .., dt_4)."""
    t, T = m.t, m.tower
    z = T.zero()
    rows = []
    for i in range(4):  # dt_i . t_i = 0
        row = [z] * 12
        row[3 * i:3 * i + 3] = t[i]
        rows.append(row)
    for i, j in PANELS:  # (dt_i - dt_j) . (t_i - t_j) = 0
        d = [a - b for a, b in zip(t[i - 1], t[j - 1])]
        row = [z] * 12
        row[3 * (i - 1):3 * i] = d
        row[3 * (j - 1):3 * j] = [-x for x in d]
        rows.append(row)
    return rows


def compat_second_vectors(m):
    """The four perturbations omega x t_i + xi t_i' (omega = e1, e2, e3; xi = 1) as 12 x 4."""
    T = m.tower
    cols = []
    for a in range(3):
        e = [T.one() if b == a else T.zero() for b in range(3)]
        cols.append([x for i in range(4) for x in cross(e, m.t[i])])
    cols.append([x for i in range(4) for x in m.dt[i]])
    return transpose(cols)


def comp_bend_equiv(m, z):
    """LHS of eq:compBendEquiv (12 entries) at z = (omega_u0, dth_u0, omega_v0, dth_v0, kappa_1..4)."""
    t, dt = m.t, m.dt
    wu, du, wv, dv, k = z[0:3], z[3], z[4:7], z[7], z[8:12]
    e1 = _ad(cross(_ad(wv, _sc(k[3], t[3]), _sc(k[0], t[1])), t[0]), _sc(dv, dt[0]))
    e2 = _ad(cross(_ad(wv, _sc(-k[2], t[3]), _sc(-k[1], t[1])), t[2]), _sc(dv, dt[2]))
    e3 = _ad(cross(_ad(wu, _sc(-k[1], t[2]), _sc(-k[0], t[0])), t[1]), _sc(du, dt[1]))
    e4 = _ad(cross(_ad(wu, _sc(k[2], t[2]), _sc(k[3], t[0])), t[3]), _sc(du, dt[3]))
    return e1 + e2 + e3 + e4


def micon1(m, z):
    """eq:micon1 residuals (4 entries) at z = (omega_u0, dth_u0, omega_v0, dth_v0)."""
    wu, du, wv, dv = z[0:3], z[3], z[4:7], z[7]
    first = [a - b for a, b in zip(_ad(cross(wu, m.v), _sc(du, m.dv)), _ad(cross(wv, m.u), _sc(dv, m.du)))]
    return first + [dot(wu, m.dv) - dot(wv, m.du)]


def gen_param_basis(g):
    """eq:genParamOmega on the basis (bend kappa, twist tau, dth_u0, dth_v0) = unit vectors: 8 x 4."""
    m, A = g["mechanism"], g["A"]
    T = m.tower
    z, o = T.zero(), T.one()
    u, v, du, dv = m.u, m.v, m.du, m.dv
    e3 = [z, z, o]
    uu, vv, vu, uv = dot(du, u), dot(dv, v), dot(dv, u), dot(du, v)  # u'.u, v'.v, v'.u, u'.v
    cols = [
        _sc(uu, v) + [z] + _sc(vv, u) + [z],  # bend
        list(u) + [z] + [-x for x in v] + [z],  # twist
        _sc(vu / A, e3) + [o] + _sc(vv / A, e3) + [z],  # dtheta_u0
        _sc(-uu / A, e3) + [z] + _sc(-uv / A, e3) + [o],  # dtheta_v0
    ]
    return transpose(cols)


def bend_kernel(g):
    """12 x 4: (z, kappa = B z) for z on the eq:genParamOmega basis."""
    G = gen_param_basis(g)
    kap = matmul(g["B"], G)
    return G + kap


# ---------------------------------------------------------------------------------
# Lemma 3.1
# ---------------------------------------------------------------------------------
@identity("lemma3.1-compat", "eq:compatBendFirst, eq:compatBendSecond",
          "the solutions (dt_1..dt_4) of eq:compatBendFirst form a 4-dim space spanned by "
          "omega x t_i + xi t_i' (omega in R^3, xi in R): rank of the 8 x 12 system = 8", "design", _KERNEL)
@graph_cached
def _lemma31(g):
    m = g["mechanism"]
    return Residuals(kernel_certificate("compatBendFirst", compat_first_matrix(m), compat_second_vectors(m)))


@identity("lemma3.1-taylor", "eq:compatBendThird",
          "t_i + l(omega x t_i + xi t_i') = (I + l omega x) t_i(theta + l xi) + O(l^2) (Taylor, generic symbols)",
          "structural", _EXPAND)
@functools.cache
def _lemma31_taylor():
    l, xi = sp.symbols("l xi", real=True)
    t, tp, tpp, w = (_svec(n) for n in ("t", "tp", "tpp", "w"))
    rhs = t + l * xi * tp + (l * xi) ** 2 / 2 * tpp  # t(theta + l xi) to O(l^3)
    rhs = (rhs + l * w.cross(rhs)).applyfunc(sp.expand)
    lhs = (t + l * (w.cross(t) + xi * tp)).applyfunc(sp.expand)
    items = [(f"[l^{p}] component {c + 1}", rhs[c].coeff(l, p), lhs[c].coeff(l, p)) for p in (1, 0) for c in range(3)]
    return Residuals(items, symbols=tuple(t) + tuple(tp) + tuple(w) + (xi,))


# ---------------------------------------------------------------------------------
# Proposition 3.3 (a): eq:compBendEquiv is the O(l) part of eq:neighborBendFinal
# ---------------------------------------------------------------------------------
def _svec(name):
    return sp.Matrix(sp.symbols(f"{name}_1:4", real=True))


@functools.cache
def _prop33_symbols():
    l = sp.Symbol("l", real=True)
    t = [_svec(f"t{i}") for i in range(1, 5)]
    tp = [_svec(f"tp{i}") for i in range(1, 5)]
    tpp = [_svec(f"tpp{i}") for i in range(1, 5)]
    k = sp.symbols("kappa1:5", real=True)
    wu, wv = _svec("wu"), _svec("wv")
    du, dv = sp.symbols("dth_u dth_v", real=True)
    return l, t, tp, tpp, k, wu, wv, du, dv


def bent_boundaries(t, k, l):
    """eq:bentBoundaries1: {(i, sign): t_{i,sign}} for given crease vectors t (list of 4)."""
    n = lambda i, j: t[i - 1].cross(t[j - 1])
    return {
        (1, "-"): t[0] + l * k[3] * n(4, 1), (3, "-"): t[2] + l * k[2] * n(3, 4),
        (1, "+"): t[0] + l * k[0] * n(1, 2), (3, "+"): t[2] + l * k[1] * n(2, 3),
        (2, "-"): t[1] + l * k[1] * n(2, 3), (4, "-"): t[3] + l * k[2] * n(3, 4),
        (2, "+"): t[1] + l * k[0] * n(1, 2), (4, "+"): t[3] + l * k[3] * n(4, 1),
    }


def _neighbour(t, tp, tpp, k, l, w, dth):
    """eq:bentBoundaries2-3: (I + l w x) t_{i,+-}(theta + l dth, kappa), t(theta + l dth) to O(l^2)."""
    shifted = [t[i] + l * dth * tp[i] + (l * dth) ** 2 / 2 * tpp[i] for i in range(4)]
    return {key: vec + l * w.cross(vec) for key, vec in bent_boundaries(shifted, k, l).items()}


def comp_bend_equiv_symbolic(t, tp, k, wu, wv, du, dv):
    """eq:compBendEquiv as printed (four 3-vectors)."""
    return [
        (wv + k[3] * t[3] + k[0] * t[1]).cross(t[0]) + dv * tp[0],
        (wv - k[2] * t[3] - k[1] * t[1]).cross(t[2]) + dv * tp[2],
        (wu - k[1] * t[2] - k[0] * t[0]).cross(t[1]) + du * tp[1],
        (wu + k[2] * t[2] + k[3] * t[0]).cross(t[3]) + du * tp[3],
    ]


def _prop33_expansion(second_neighbour):
    l, t, tp, tpp, k, wu, wv, du, dv = _prop33_symbols()
    own = bent_boundaries(t, k, l)
    nb = {"u0": _neighbour(t, tp, tpp, k, l, wu, du), "v0": _neighbour(t, tp, tpp, k, l, wv, dv)}
    conditions = [("v0", 1), (second_neighbour, 3), ("u0", 2), ("u0", 4)]  # eq:neighborBendFinal
    target = comp_bend_equiv_symbolic(t, tp, k, wu, wv, du, dv)
    lattice = {"u0": t[0] - t[2], "v0": t[1] - t[3]}
    start_of_plus_edge = {1: t[1], 3: t[1], 2: t[0], 4: t[0]}  # t_{1,+}: y2 -> y5, t_{3,+}: y2 -> y6, ...
    start_of_minus_edge = {1: t[3], 3: t[3], 2: t[2], 4: t[2]}  # t_{1,-}: y4 -> y8, t_{3,-}: y4 -> y7, ...
    items = []
    for (which, i), tgt in zip(conditions, target):
        diff = (nb[which][(i, "-")] - own[(i, "+")]).applyfunc(sp.expand)
        for c in range(3):
            items.append((f"t_{{{i},-,{which}}} - t_{{{i},+}}: [l^1] component {c + 1} = eq:compBendEquiv",
                          diff[c].coeff(l, 1), sp.expand(tgt[c])))
        for c in range(3):
            items.append((f"t_{{{i},-,{which}}} - t_{{{i},+}}: [l^0] component {c + 1}", diff[c].coeff(l, 0), 0))
        # the two edges compared start at the same reference vertex (the neighbour is the right one)
        gap = lattice[which] + start_of_minus_edge[i] - start_of_plus_edge[i]
        for c in range(3):
            items.append((f"edge t_{{{i},-,{which}}} starts at the start of t_{{{i},+}}, component {c + 1}",
                          sp.expand(gap[c]), 0))
    syms = set()
    for _, a, b in items:
        syms |= sp.sympify(a).free_symbols | sp.sympify(b).free_symbols
    return Residuals(items, symbols=tuple(sorted(syms, key=str)))


@functools.cache
def _prop33_printed():
    return _prop33_expansion("u0")


@identity("prop3.3-expansion", "eq:neighborBendFinal, eq:bentBoundaries1-3, eq:compBendEquiv",
          "the O(1) part of each condition of eq:neighborBendFinal vanishes and the O(l) part is eq:compBendEquiv "
          "(t_i(theta + l dth) = t_i + l dth t_i' + O(l^2), generic symbols); the second condition compares the "
          "v0-neighbour's t_{3,-,v0} (printed: t_{3,-,u0}) with t_{3,+}", "structural", _EXPAND,
          erratum="eq:neighborBendFinal", printed=_prop33_printed)
@functools.cache
def _prop33a():
    return _prop33_expansion("v0")


# the kappa formulas (eq:theKappas1): dot eq:compBendEquiv with t3, t4, t1, t2
def kappa_residuals(convention="printed"):
    """t3.E3 = V_123 (kB_1 - kappa1), t4.E2 = V_234 (kB_2 - kappa2), t1.E4 = V_c3 (kB_3 - kappa3),
    t2.E1 = V_c4 (kB_4 - kappa4), E = eq:compBendEquiv, kB = B z with the denominators of eq:theKappas1:
    (V_c3, V_c4) = (V_314, V_421) as printed, or (V_341, V_412) for ``convention="V341"``. Written without
    division: V (kB - kappa) = (numerator of the B row) - V kappa."""
    l, t, tp, tpp, k, wu, wv, du, dv = _prop33_symbols()
    V = lambda i, j, kk: t[i - 1].dot(t[j - 1].cross(t[kk - 1]))
    c3, c4 = (V(3, 1, 4), V(4, 2, 1)) if convention == "printed" else (V(3, 4, 1), V(4, 1, 2))
    numerators = [
        t[1].cross(t[2]).dot(wu) + t[2].dot(tp[1]) * du,
        t[2].cross(t[3]).dot(wv) + tp[2].dot(t[3]) * dv,
        t[3].cross(t[0]).dot(wu) + t[0].dot(tp[3]) * du,
        t[0].cross(t[1]).dot(wv) + tp[0].dot(t[1]) * dv,
    ]
    E = comp_bend_equiv_symbolic(t, tp, k, wu, wv, du, dv)
    items = [
        ("t3 . E3 = V_123 (kappa1^B - kappa1)", t[2].dot(E[2]), numerators[0] - V(1, 2, 3) * k[0]),
        ("t4 . E2 = V_234 (kappa2^B - kappa2)", t[3].dot(E[1]), numerators[1] - V(2, 3, 4) * k[1]),
        ("t1 . E4 = V_314 (kappa3^B - kappa3)", t[0].dot(E[3]), numerators[2] - c3 * k[2]),
        ("t2 . E1 = V_421 (kappa4^B - kappa4)", t[1].dot(E[0]), numerators[3] - c4 * k[3]),
    ]
    items = [(name, sp.expand(a), sp.expand(b)) for name, a, b in items]
    syms = set()
    for _, a, b in items:
        syms |= a.free_symbols | b.free_symbols
    return Residuals(items, symbols=tuple(sorted(syms, key=str)))


@identity("prop3.3-kappas", "eq:theKappas1, eq:compBendEquiv",
          "dotting eq:compBendEquiv with t3, t4, t1, t2 gives V (kappa_k - (B z)_k) with the printed denominators "
          "V_123, V_234, V_314 = -V_341, V_421 = -V_412 (generic symbols)", "structural", _EXPAND)
@functools.cache
def _prop33_kappas():
    return kappa_residuals("printed")


@identity("prop3.3-B-node", "eq:theKappas1",
          "the graph node B solves the kappa rows of eq:compBendEquiv: t3.E3 = V_123((Bz)_1 - kappa_1), "
          "t4.E2 = V_234((Bz)_2 - kappa_2), t1.E4 = V_314((Bz)_3 - kappa_3), t2.E1 = V_421((Bz)_4 - kappa_4) "
          "on a basis of (z, kappa) in R^12", "design", _TOWER)
@graph_cached
def _prop33_B_node(g):
    m, B = g["mechanism"], g["B"]
    T, t = m.tower, m.t
    V = lambda i, j, k: dot(t[i - 1], cross(t[j - 1], t[k - 1]))
    rows = ((2, 2, (1, 2, 3), 0), (3, 1, (2, 3, 4), 1), (0, 3, (3, 1, 4), 2), (1, 0, (4, 2, 1), 3))
    items = []
    for j in range(12):
        z = [T.one() if q == j else T.zero() for q in range(12)]
        E = comp_bend_equiv(m, z)
        for tv, eq, ijk, k in rows:
            lhs = dot(t[tv], E[3 * eq:3 * eq + 3])
            Bz = sum((B[k][q] * z[q] for q in range(8)), T.zero())
            items.append((f"basis {j}: t{tv + 1}.E{eq + 1}", lhs, V(*ijk) * (Bz - z[8 + k])))
    return Residuals(items)


@identity("prop3.3-micon1-necessity", "eq:comp4, eq:compDiff, eq:compDiffDiff, eq:compAlmostFinal, eq:micon1",
          "(E1 - E2) - (E3 - E4) = omega_v0 x u + dth_v0 u' - omega_u0 x v - dth_u0 v' and "
          "sum_i s_i (t_i' x t_i).E_i/|t_i|^2 = omega_u0.v' - omega_v0.u' (s = -1, +1, +1, -1 for E1..E4: "
          "the kappa terms drop out since t_i.t_j are constant) on a basis of R^12", "design", _TOWER)
@graph_cached
def _prop33_nec(g):
    m = g["mechanism"]
    T, t, dt = m.tower, m.t, m.dt
    items = []
    eq_crease = (0, 2, 1, 3)  # E1..E4 involve t1, t3, t2, t4
    signs = (-1, 1, 1, -1)
    for j in range(12):
        z = [T.one() if q == j else T.zero() for q in range(12)]
        E = comp_bend_equiv(m, z)
        Ev = [E[3 * q:3 * q + 3] for q in range(4)]
        lhs = [(a - b) - (c - d) for a, b, c, d in zip(*Ev)]
        mi = micon1(m, z[:8])
        for c in range(3):
            items.append((f"basis {j}: (E1 - E2) - (E3 - E4), component {c + 1}", lhs[c], -mi[c]))
        comb = T.zero()
        for q, s in zip(range(4), signs):
            i = eq_crease[q]
            comb = comb + s * dot(cross(dt[i], t[i]), Ev[q]) / dot(t[i], t[i])
        items.append((f"basis {j}: sum s_i (t_i' x t_i).E_i/|t_i|^2", comb, mi[3]))
    return Residuals(items)


@identity("prop3.3-equivalence", "LocalBendProp, eq:compBendEquiv, eq:micon1, eq:theKappas1",
          "the solutions (z, kappa) of eq:compBendEquiv (12 x 12 system, rank 8) are exactly z solving eq:micon1 "
          "with kappa = B z: kernel = span{(G e_a, B G e_a)}, G the eq:genParamOmega basis", "design", _KERNEL)
@graph_cached
def _prop33b(g):
    m = g["mechanism"]
    A = matrix_of(lambda z: comp_bend_equiv(m, z), 12, m.tower)
    return Residuals(kernel_certificate("compBendEquiv", A, bend_kernel(g)))


@identity("remark3.4-genparam", "EquivRemark, eq:genParamOmega, eq:micon1",
          "eq:genParamOmega parametrizes all solutions of eq:micon1: the 4 x 8 system has rank 4 and its kernel "
          "is spanned (injectively) by the images of (bend, twist, dth_u0, dth_v0)", "design", _KERNEL)
@graph_cached
def _remark34(g):
    m = g["mechanism"]
    M = matrix_of(lambda z: micon1(m, z), 8, m.tower)
    return Residuals(kernel_certificate("micon1", M, gen_param_basis(g)))


# ---------------------------------------------------------------------------------
# Step 4: eq:bijpm
# ---------------------------------------------------------------------------------
def _b_sq(ti, tj, tnum, sgn):
    """|(tnum) x n_ij|^4 / (|t_i +- t_j|^2 |n_ij|^4): the square of the eq:bijpm ratio with numerator vector tnum."""
    d = [a + sgn * b for a, b in zip(ti, tj)]
    n = cross(ti, tj)
    w = cross(tnum, n)
    nn = dot(n, n)
    return dot(w, w) * dot(w, w) / (dot(d, d) * nn * nn)


def _bijpm(g, printed):
    from origami_sym.algebra.numbers import to_tower

    m = g["mechanism"]
    t, tr = m.t, m.t_r
    items = []
    bpm = g["b_pm"]
    for p, (i, j) in enumerate(PANELS):
        ti, tj = t[i - 1], t[j - 1]
        ri, rj = tr[i - 1], tr[j - 1]
        for q, sgn in enumerate((-1, 1)):
            pm = "+" if sgn > 0 else "-"
            name = f"b_{i}{j}^{pm}"
            # printed numerator: (t_i(theta) +- t_i(theta)) x n_ij
            num = [a + sgn * b for a, b in zip(ti, ti if printed else tj)]
            dr = [a + sgn * b for a, b in zip(ri, rj)]
            rhs = _b_sq(ri, rj, dr, sgn)
            items.append((f"{name}(theta)^2 = {name}(reference)^2", _b_sq(ti, tj, num, sgn), rhs))
            if not printed:
                items.append((f"{name}^2 = |t_{i}^r {pm} t_{j}^r|^2", rhs, dot(dr, dr)))
                items.append((f"graph node b_pm: {name}^2", to_tower(bpm[p][q] ** 2, m.tower, where=name), rhs))
    return Residuals(items)


@graph_cached
def _bijpm_printed(g):
    return _bijpm(g, printed=True)


@identity("step4-bijpm", "eq:bijpm",
          "|(t_i(theta) +- t_j(theta)) x n_ij|^2/(|t_i +- t_j| |n_ij|^2) does not depend on theta and equals "
          "b_ij^+- = |t_i^r +- t_j^r| (squares compared: both sides are positive); the graph node b_pm agrees",
          "design", _TOWER, erratum="eq:bijpm", printed=_bijpm_printed)
@graph_cached
def _step4(g):
    return _bijpm(g, printed=False)


# ---------------------------------------------------------------------------------
# Steps 3 and 5: first-order bending angles of a slightly bent cell
# ---------------------------------------------------------------------------------
def angle_vectors(y, k, a, series=False):
    """(d, n, m) of eq:getBendAngles (a = 1) / eq:getBendAngles2 (a = 2) for panel P_k (unnormalized);
    psi = arcsin(d.(n x m)/(|d||n||m|))."""
    cr = (lambda u, w: u.cross(w, 5)) if series else _cr
    p, q, r, s = (y[c] for c in PANEL_CORNERS[k])  # (i,j), (i+1,j), (i,j+1), (i+1,j+1)
    if a == 1:
        return r - q, cr(q - p, r - p), cr(r - s, q - s)
    return s - p, cr(s - q, p - q), cr(p - r, s - r)


def _cr(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def ugly_vectors(y, k, a, series=False):
    """(d, n, m) of the eq:ugly expression for panel k, line a, exactly as printed."""
    cr = (lambda u, w: u.cross(w, 5)) if series else _cr
    (dp, dq), (a1, b1, c1, d1), (a2, b2, c2, d2) = UGLY[(k, a)]
    return y[dp] - y[dq], cr(y[a1] - y[b1], y[c1] - y[d1]), cr(y[a2] - y[b2], y[c2] - y[d2])


def _diag_sq(t, k, a):
    i, j = PANELS[k - 1]
    minus = FIRST_ANGLE_MINUS[k] == (a == 1)
    d = t[i - 1] - t[j - 1] if minus else t[i - 1] + t[j - 1]
    return d.dot(d)


class _Series:
    """A 3-vector polynomial in l as {power: sp.Matrix}, for truncated products."""

    def __init__(self, terms):
        self.terms = {p: v for p, v in terms.items() if any(x != 0 for x in v)}

    def __sub__(self, other):
        out = dict(self.terms)
        for p, v in other.terms.items():
            out[p] = out.get(p, sp.zeros(3, 1)) - v
        return _Series({p: v.applyfunc(sp.expand) for p, v in out.items()})

    def cross(self, other, upto):
        out = {}
        for p, a in self.terms.items():
            for q, b in other.terms.items():
                if p + q <= upto:
                    out[p + q] = out.get(p + q, sp.zeros(3, 1)) + a.cross(b)
        return _Series({p: v.applyfunc(sp.expand) for p, v in out.items()})

    def dot(self, other, upto):
        out = {}
        for p, a in self.terms.items():
            for q, b in other.terms.items():
                if p + q <= upto:
                    out[p + q] = out.get(p + q, 0) + a.dot(b)
        return {p: sp.expand(v) for p, v in out.items()}

    def low(self):
        return min(self.terms)


def _cell_series(t, k):
    """y0..y8 of one bent cell with R = I (eq:cellwise1-3, eq:bentBoundaries1, y0 = 0) as series in l:
    y_i = l t_i, y5 = y1 + l t_{2,+} = l (t1 + t2) + l^2 kappa_1 t1 x t2, and likewise y6, y7, y8."""
    y = {0: _Series({})}
    for i in range(4):
        y[i + 1] = _Series({1: t[i]})
    for corner, (a, b), kk in ((5, (1, 2), 0), (6, (2, 3), 1), (7, (3, 4), 2), (8, (4, 1), 3)):
        y[corner] = _Series({1: t[a - 1] + t[b - 1], 2: k[kk] * t[a - 1].cross(t[b - 1])})
    return y


def _first_order_items(vectors, signs, label, panel):
    """With y = l Y1 + l^2 Y2 the vectors d, n, m of an angle start at l^1, l^2, l^2, so
    N = d.(n x m) = O(l^5). The identity: [l^5] N = 0, [l^6] N = sign kappa_k b^2 |n_ij|^2,
    [l^2] |d|^2 = b^2, [l^4] |n|^2 = [l^4] |m|^2 = |n_ij|^2; hence
    sin psi = N/(|d||n||m|) = sign l kappa_k b + O(l^2), b = |t_i -+ t_j| (b_ij^-+ of eq:bijpm)."""
    t = [_svec(f"t{i}") for i in range(1, 5)]
    k = sp.symbols("kappa1:5", real=True)
    y = _cell_series(t, k)
    items = []
    i, j = PANELS[panel - 1]
    nij = t[i - 1].cross(t[j - 1])
    nn = sp.expand(nij.dot(nij))
    for a in (1, 2):
        d, n, m = vectors(y, panel, a, series=True)
        b2 = sp.expand(_diag_sq(t, panel, a))
        tag = f"{label} panel {panel}, angle {a}"
        if (d.low(), n.low(), m.low()) != (1, 2, 2):
            raise AssertionError(f"{tag}: unexpected leading orders")
        N = d.dot(n.cross(m, 5), 6)
        items.append((f"{tag}: [l^6] d.(n x m) = sign kappa b^2 |n_ij|^2", N.get(6, 0),
                      sp.expand(signs[(panel, a)] * k[panel - 1] * b2 * nn)))
        items.append((f"{tag}: [l^5] d.(n x m)", N.get(5, 0), 0))
        items.append((f"{tag}: [l^2] |d|^2 = b^2", d.dot(d, 2)[2], b2))
        items.append((f"{tag}: [l^4] |n|^2 = |n_ij|^2", n.dot(n, 4)[4], nn))
        items.append((f"{tag}: [l^4] |m|^2 = |n_ij|^2", m.dot(m, 4)[4], nn))
    syms = set()
    for _, a_, b_ in items:
        syms |= sp.sympify(a_).free_symbols | sp.sympify(b_).free_symbols
    return Residuals(items, symbols=tuple(sorted(syms, key=str)))


_ALL_PLUS = {(k, a): 1 for k in range(1, 5) for a in (1, 2)}


def _register_step5(panel):
    i, j = PANELS[panel - 1]
    ba, bb = ("b^-", "b^+") if FIRST_ANGLE_MINUS[panel] else ("b^+", "b^-")
    s = "-" if SIGMA[panel] < 0 else "+"
    wrong = SIGMA[panel] < 0
    printed = functools.cache(lambda: _first_order_items(angle_vectors, _ALL_PLUS, "eq:psiResult", panel)) \
        if wrong else None
    identity(f"step5-psi-P{panel}", "eq:psiResult1, eq:psiResult2, eq:getBendAngles, eq:getBendAngles2",
             f"panel P{panel} of a bent cell (R = I, generic creases): the angles of eq:getBendAngles(2) are "
             f"psi_1 = {s}l {ba}_{i}{j} kappa_{panel} + O(l^2), psi_2 = {s}l {bb}_{i}{j} kappa_{panel} + O(l^2)"
             + (" (printed: +)" if wrong else ""),
             "structural", _EXPAND + " (coefficients of l in d.(n x m), |d|^2, |n|^2, |m|^2)",
             erratum="eq:psiResult1" if wrong else None, printed=printed)(
        functools.cache(lambda: _first_order_items(angle_vectors, {(k, a): SIGMA[k] for k in range(1, 5)
                                                                   for a in (1, 2)}, "eq:getBendAngles", panel)))
    signs = tuple("+" if UGLY_SIGNS[(panel, a)] > 0 else "-" for a in (1, 2))
    identity(f"step3-ugly-P{panel}", "eq:ugly, eq:AnnoyingBendCalc2",
             f"the two panel-P{panel} expressions of eq:ugly, as printed, are {signs[0]}l kappa {ba} and "
             f"{signs[1]}l kappa {bb} + O(l^2) (printed: both +)", "structural",
             _EXPAND + " (coefficients of l)", erratum="eq:ugly",
             printed=functools.cache(lambda: _first_order_items(ugly_vectors, _ALL_PLUS, "eq:ugly", panel)))(
        functools.cache(lambda: _first_order_items(ugly_vectors, UGLY_SIGNS, "eq:ugly", panel)))


for _panel in range(1, 5):
    _register_step5(_panel)


@identity("step3-cofactor", "eq:AnnoyingBendCalc1, eq:AnnoyingBendCalc2",
          "(R a) x (R b) = cof(R)(a x b) and cof(cof R) = det(R) R for a generic 3x3 matrix R: the bending angles "
          "of a cell built with R^(l) = R + O(l), R in SO(3), agree with those for R = I to first order",
          "structural", _EXPAND)
@functools.cache
def _cofactor():
    R = sp.Matrix(3, 3, sp.symbols("R1:10", real=True))
    a, b = _svec("a"), _svec("b")
    cof = R.adjugate().T
    lhs = (R * a).cross(R * b)
    rhs = cof * a.cross(b)
    cc = cof.adjugate().T
    items = [(f"(Ra)x(Rb) component {c + 1}", sp.expand(lhs[c]), sp.expand(rhs[c])) for c in range(3)]
    items += [(f"cof(cof R)[{i},{j}]", sp.expand(cc[i, j]), sp.expand(R.det() * R[i, j]))
              for i in range(3) for j in range(3)]
    return Residuals(items, symbols=tuple(R) + tuple(a) + tuple(b))


# ---------------------------------------------------------------------------------
# Step 8: the Taylor expansion of the panel energies and eq:bendingModuli
# ---------------------------------------------------------------------------------
def _step8(printed):
    """Taylor expansion of the cell's bending energy (eq:EbendUgly) with abstract positive symbols:
    nu_k = |t_i^r x t_j^r|, bm_k, bp_k = b_ij^-+ = |t_i^r -+ t_j^r|, A0 = |u0 x v0|."""
    l = sp.Symbol("l", positive=True)
    A0 = sp.Symbol("A0", positive=True)
    kap = sp.symbols("kappa1:5", real=True)
    alpha_b = -2
    energy, rhs = 0, 0
    for kk, (i, j) in enumerate(PANELS, start=1):
        nu, bm, bp = sp.symbols(f"nu{kk} bm{kk} bp{kk}", positive=True)
        h11, h12, h22 = sp.symbols(f"H11_{kk} H12_{kk} H22_{kk}", real=True)
        c1, c2, e1, e2 = sp.symbols(f"c1_{kk} c2_{kk} e1_{kk} e2_{kk}", real=True)
        ba, bb = (bm, bp) if FIRST_ANGLE_MINUS[kk] else (bp, bm)
        s = SIGMA[kk]
        psi1 = s * l * ba * kap[kk - 1] + l ** 2 * e1  # step5-psi
        psi2 = s * l * bb * kap[kk - 1] + l ** 2 * e2
        # a smooth Phi with Phi(0) = 0, DPhi(0) = 0, Hessian H and generic cubic terms
        phi = (h11 * psi1 ** 2 + 2 * h12 * psi1 * psi2 + h22 * psi2 ** 2) / 2 + c1 * psi1 ** 3 + c2 * psi1 * psi2 ** 2
        energy += l ** 2 * nu * l ** alpha_b * phi  # eq:EbendUgly: A_ij l^alpha_b Phi, A_ij = l^2 nu
        quad = lambda x, y: h11 * x ** 2 + 2 * h12 * x * y + h22 * y ** 2
        if printed:  # entries |(t_i -+ t_j) x n|^2/(|t_i -+ t_j| |n|) = nu b (Lagrange: |d x n| = |d||n|)
            b_k = quad(nu * ba, nu * bb) / (2 * A0)
        else:
            b_k = nu * quad(ba, bb) / (2 * A0)
        rhs += A0 * b_k * kap[kk - 1] ** 2  # eq:eBendLessUgly: l^4 |u0 x v0| sum_k b_k kappa_k^2
    energy = sp.expand(energy)
    items = [("[l^2] cell bending energy = |u0 x v0| sum_k b_k kappa_k^2", energy.coeff(l, 2), sp.expand(rhs)),
             ("[l^0] cell bending energy", energy.coeff(l, 0), 0), ("[l^1] cell bending energy", energy.coeff(l, 1), 0)]
    syms = set()
    for _, a_, b_ in items:
        syms |= sp.sympify(a_).free_symbols | sp.sympify(b_).free_symbols
    return Residuals(items, symbols=tuple(sorted(syms, key=str)), sample_domain=_step8_domain)


@identity("step4-lagrange", "eq:bijpm, eq:bendingModuli",
          "|(t_i +- t_j) x (t_i x t_j)|^2 = |t_i +- t_j|^2 |t_i x t_j|^2 (generic creases): b_ij^+- = |t_i^r +- t_j^r| "
          "and the entries of eq:bendingModuli are |t_i^r x t_j^r| b_ij^+-", "structural", _EXPAND)
@functools.cache
def _lagrange():
    ti, tj = _svec("ti"), _svec("tj")
    n = ti.cross(tj)
    items = []
    for sgn, name in ((-1, "-"), (1, "+")):
        d = ti + sgn * tj
        w = d.cross(n)
        items.append((f"|(t_i {name} t_j) x n_ij|^2 = |t_i {name} t_j|^2 |n_ij|^2", sp.expand(w.dot(w)),
                      sp.expand(d.dot(d) * n.dot(n))))
    return Residuals(items, symbols=tuple(ti) + tuple(tj))


def _step8_domain(sym):
    return (0.5, 2) if sym.is_positive else (-2, 2)


@functools.cache
def _step8_printed():
    return _step8(printed=True)


@identity("step8-bending-moduli", "eq:bendingModuli, eq:EbendUgly, eq:eBendLessUgly",
          "the coefficient of l^2 in sum_k |t_i^r x t_j^r| Phi_k(psi_k) (alpha_b = -2, psi_k from step5-psi, Phi_k "
          "smooth with Phi_k(0) = 0, DPhi_k(0) = 0) is |u0 x v0| sum_k b_k kappa_k^2 with "
          "b_k = |t_i^r x t_j^r|/(2|u0 x v0|) (b^a, b^b).DDPhi_k(0)(b^a, b^b) (printed: the entries "
          "|..|^2/(|..||t_i^r x t_j^r|) = |t_i^r x t_j^r| b^+-, i.e. one factor |t_i^r x t_j^r| too many)",
          "structural", _EXPAND + " (abstract positive symbols for |t_i^r x t_j^r|, b_ij^+-, |u0 x v0|; the "
          "printed entries rewritten with step4-lagrange)", erratum="eq:bendingModuli", printed=_step8_printed)
@functools.cache
def _step8_corrected():
    return _step8(printed=False)


def _moduli_node(g, printed):
    from origami_sym.algebra.numbers import numeric_sign, to_tower
    from origami_sym.tensors import bending

    m = g["mechanism"]
    T, tr = m.tower, m.t_r
    b = bending.bending_moduli(g.design.intrinsic_vectors, g.hessian_spec, printed=True) if printed else g["b"]
    H = bending.hessians(g.hessian_spec)
    u0 = [a - c for a, c in zip(tr[0], tr[2])]
    v0 = [a - c for a, c in zip(tr[1], tr[3])]
    n0 = cross(u0, v0)
    A0sq = dot(n0, n0)
    items = []
    for kk, (i, j) in enumerate(PANELS, start=1):
        n = cross(tr[i - 1], tr[j - 1])
        dm = [a - c for a, c in zip(tr[i - 1], tr[j - 1])]
        dp = [a + c for a, c in zip(tr[i - 1], tr[j - 1])]
        ba2, bb2 = (dot(dm, dm), dot(dp, dp)) if FIRST_ANGLE_MINUS[kk] else (dot(dp, dp), dot(dm, dm))
        h11, h12, h22 = (to_tower(H[kk - 1][r, c], T, where="Hessian entry") for r, c in ((0, 0), (0, 1), (1, 1)))
        quad = h11 * ba2 + h22 * bb2
        if not h12.is_zero():
            quad = quad + 2 * h12 * T.sqrt(ba2 * bb2, f"b{i}{j}mp", "constant", numeric_sign)
        rhs = dot(n, n) * quad * quad / (4 * A0sq)
        items.append((f"b_{kk}^2 (graph node) = (|t_{i}^r x t_{j}^r| (b^a, b^b).H(b^a, b^b)/(2 |u0 x v0|))^2",
                      to_tower(b[kk - 1] ** 2, T, where=f"b_{kk}^2"), rhs))
    return Residuals(items)


@identity("step8-moduli-node", "eq:bendingModuli",
          "the graph node b (tensors/bending.py) is b_k = |t_i^r x t_j^r|/(2|u0 x v0|) (b^a, b^b).H_k(b^a, b^b) with "
          "b^+- = |t_i^r +- t_j^r| (squares compared: both sides are positive for positive definite H_k)",
          "design", _TOWER, erratum="eq:bendingModuli", printed=graph_cached(lambda g: _moduli_node(g, True)))
@graph_cached
def _moduli_node_corrected(g):
    return _moduli_node(g, False)


# ---------------------------------------------------------------------------------
# numeric tier: a slightly bent cell built as in eq:cellwise1-3 (any R_eff, omega, xi)
# ---------------------------------------------------------------------------------
def crease_values(mech, theta):
    """t_i(theta), i = 1..4, as mpmath 3-lists (exact tower elements evaluated at s = tan(theta/2))."""
    s = mpmath.tan(theta / 2)
    rad = mech.tower.radical_values(s, _mpq, mpmath.sqrt)
    return [[x.evaluate(s, rad, _mpq) for x in t] for t in mech.t]


def _mv(M, v):
    return [sum(M[r][c] * v[c] for c in range(3)) for r in range(3)]


def numeric_cell(mech, theta, l, kappa, R_eff=None, omega=(0, 0, 0), xi=0):
    """y0..y8 of eq:cellwise1-3 at one cell (y_eff = d = 0): R^(l) = R_eff (I + l omega x),
    t^(l) = t(theta + l xi), corners through eq:bentBoundaries1."""
    mp = mpmath.mpf
    R_eff = R_eff if R_eff is not None else [[mp(int(r == c)) for c in range(3)] for r in range(3)]
    W = [[0, -omega[2], omega[1]], [omega[2], 0, -omega[0]], [-omega[1], omega[0], 0]]
    Rl = [[R_eff[r][c] + l * sum(R_eff[r][q] * W[q][c] for q in range(3)) for c in range(3)] for r in range(3)]
    t = crease_values(mech, theta + l * xi)
    n = lambda i, j: _cr(t[i - 1], t[j - 1])
    add = lambda a, b, c=1: [x + c * y for x, y in zip(a, b)]
    tb = {(2, "+"): add(t[1], n(1, 2), l * kappa[0]), (3, "+"): add(t[2], n(2, 3), l * kappa[1]),
          (4, "-"): add(t[3], n(3, 4), l * kappa[2]), (1, "-"): add(t[0], n(4, 1), l * kappa[3])}
    y = {0: [mp(0)] * 3}
    for i in range(4):
        y[i + 1] = [l * x for x in _mv(Rl, t[i])]
    for corner, start, key in ((5, 1, (2, "+")), (6, 2, (3, "+")), (7, 3, (4, "-")), (8, 4, (1, "-"))):
        y[corner] = add(y[start], _mv(Rl, tb[key]), l)
    return y


def numeric_angles(y):
    """{(k, a): psi_{k,a}} by eq:getBendAngles / eq:getBendAngles2."""
    out = {}
    for k in range(1, 5):
        for a in (1, 2):
            d, n, m = angle_vectors(_as_mat(y), k, a)
            d, n, m = ([x for x in v] for v in (d, n, m))
            nd = mpmath.sqrt(sum(x * x for x in d))
            nn = mpmath.sqrt(sum(x * x for x in n))
            nm = mpmath.sqrt(sum(x * x for x in m))
            out[(k, a)] = mpmath.asin(sum(p * q for p, q in zip(d, _cr(n, m))) / (nd * nn * nm))
    return out


class _V(list):
    def __sub__(self, other):
        return _V(a - b for a, b in zip(self, other))


def _as_mat(y):
    return {k: _V(v) for k, v in y.items()}


def extrapolate_zero(f, h, levels=6):
    """lim_{l -> 0} f(l) by Neville/Richardson extrapolation on l = h, h/2, ..., h/2^(levels-1)."""
    hs = [h / 2 ** q for q in range(levels)]
    table = [f(x) for x in hs]
    for q in range(1, levels):
        table = [(hs[p] * table[p + 1] - hs[p + q] * table[p]) / (hs[p] - hs[p + q]) for p in range(levels - q)]
    return table[0]


def numeric_cell_energy(angles, areas, hessians, cubic=None):
    """sum_k A_k Phi_k(psi_k1, psi_k2) with Phi_k = psi.H_k psi/2 + c_k1 psi1^3 + c_k2 psi1 psi2^2
    (eq:eBend per cell with A_ij l^alpha_b, alpha_b = -2, A_ij = l^2 |t_i^r x t_j^r|: the l's cancel)."""
    total = 0
    for k in range(1, 5):
        p1, p2 = angles[(k, 1)], angles[(k, 2)]
        (h11, h12), (_, h22) = hessians[k - 1]
        c1, c2 = cubic[k - 1] if cubic else (0, 0)
        phi = (h11 * p1 ** 2 + 2 * h12 * p1 * p2 + h22 * p2 ** 2) / 2 + c1 * p1 ** 3 + c2 * p1 * p2 ** 2
        total += areas[k - 1] * phi
    return total
