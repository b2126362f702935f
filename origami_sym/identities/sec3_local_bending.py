"""Identities of the local bending kinematics (Sec. 3.2): Lemma 3.1, Proposition 3.3,
Remark 3.4.

Design identities are decided in the quadratic tower of the design; structural ones
are polynomial / rational identities in generic SymPy symbols (true for every design).
Claims about solution spaces are proved with kernel certificates
(:func:`origami_sym.algebra.tower_linalg.kernel_certificate`). The cell and lattice
conventions are those of :mod:`origami_sym.identities.common`.
"""

from __future__ import annotations

import functools

import sympy as sp

from origami_sym.algebra.tower_linalg import kernel_certificate, matmul, transpose
from origami_sym.identities.common import EXPAND as _EXPAND
from origami_sym.identities.common import KERNEL as _KERNEL
from origami_sym.identities.common import PANELS, free_symbols, graph_cached, shared
from origami_sym.identities.common import TOWER as _TOWER
from origami_sym.identities.common import svec as _svec
from origami_sym.identities.registry import Residuals, identity
from origami_sym.kinematics.exact import cross, dot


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


def _unit(T, j, n):
    return [T.one() if q == j else T.zero() for q in range(n)]


def comp_bend_columns(g):
    """eq:compBendEquiv at the 12 unit vectors z = e_j (the columns of its matrix), shared per graph."""
    m = g["mechanism"]
    return shared(g, "compBendEquiv columns", lambda: [comp_bend_equiv(m, _unit(m.tower, j, 12)) for j in range(12)])


def micon1_columns(g):
    """eq:micon1 at the 8 unit vectors, shared per graph."""
    m = g["mechanism"]
    return shared(g, "micon1 columns", lambda: [micon1(m, _unit(m.tower, j, 8)) for j in range(8)])


def gen_param_basis(g):
    """eq:genParamOmega on the basis (bend kappa, twist tau, dth_u0, dth_v0) = unit vectors: 8 x 4
    (shared per graph)."""
    return shared(g, "genParamOmega basis", lambda: _gen_param_basis(g))


def _gen_param_basis(g):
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
    """12 x 4: (z, kappa = B z) for z on the eq:genParamOmega basis (shared per graph)."""
    G = gen_param_basis(g)
    return shared(g, "bend kernel", lambda: G + matmul(g["B"], G))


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
    return Residuals(items, symbols=free_symbols(items))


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
    return Residuals(items, symbols=free_symbols(items))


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
    volumes = {ijk: V(*ijk) for _, _, ijk, _ in rows}
    items = []
    for j, E in enumerate(comp_bend_columns(g)):
        z = _unit(T, j, 12)
        for tv, eq, ijk, k in rows:
            lhs = dot(t[tv], E[3 * eq:3 * eq + 3])
            Bz = sum((B[k][q] * z[q] for q in range(8)), T.zero())
            items.append((f"basis {j}: t{tv + 1}.E{eq + 1}", lhs, volumes[ijk] * (Bz - z[8 + k])))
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
    # (t_i' x t_i)/|t_i|^2 does not depend on the basis vector: built once
    weights = {i: [x / dot(t[i], t[i]) for x in cross(dt[i], t[i])] for i in eq_crease}
    columns = comp_bend_columns(g)
    micon = micon1_columns(g)
    for j in range(12):
        E = columns[j]
        Ev = [E[3 * q:3 * q + 3] for q in range(4)]
        lhs = [(a - b) - (c - d) for a, b, c, d in zip(*Ev)]
        mi = micon[j] if j < 8 else [T.zero()] * 4  # micon1 does not involve kappa (z_8..z_11)
        for c in range(3):
            items.append((f"basis {j}: (E1 - E2) - (E3 - E4), component {c + 1}", lhs[c], -mi[c]))
        comb = T.zero()
        for q, s in zip(range(4), signs):
            comb = comb + s * dot(weights[eq_crease[q]], Ev[q])
        items.append((f"basis {j}: sum s_i (t_i' x t_i).E_i/|t_i|^2", comb, mi[3]))
    return Residuals(items)


@identity("prop3.3-equivalence", "LocalBendProp, eq:compBendEquiv, eq:micon1, eq:theKappas1",
          "the solutions (z, kappa) of eq:compBendEquiv (12 x 12 system, rank 8) are exactly z solving eq:micon1 "
          "with kappa = B z: kernel = span{(G e_a, B G e_a)}, G the eq:genParamOmega basis", "design", _KERNEL)
@graph_cached
def _prop33b(g):
    A = transpose(comp_bend_columns(g))
    return Residuals(kernel_certificate("compBendEquiv", A, bend_kernel(g)))


@identity("remark3.4-genparam", "EquivRemark, eq:genParamOmega, eq:micon1",
          "eq:genParamOmega parametrizes all solutions of eq:micon1: the 4 x 8 system has rank 4 and its kernel "
          "is spanned (injectively) by the images of (bend, twist, dth_u0, dth_v0)", "design", _KERNEL)
@graph_cached
def _remark34(g):
    return Residuals(kernel_certificate("micon1", transpose(micon1_columns(g)), gen_param_basis(g)))
