"""Identities of the panel bending angles and moduli (Sec. 4.3, Steps 3-5 and 8).

Steps 3 and 5 expand the bending angles of a slightly bent cell to first order in l
(truncated series in generic symbols), Step 4 is eq:bijpm, Step 8 the Taylor expansion
of the panel energies that gives eq:bendingModuli. The cell and lattice conventions are
those of :mod:`origami_sym.identities.common`.
"""

from __future__ import annotations

import functools

import sympy as sp

from origami_sym.identities.common import EXPAND as _EXPAND
from origami_sym.identities.common import PANEL_CORNERS, PANELS, free_symbols, graph_cached
from origami_sym.identities.common import TOWER as _TOWER
from origami_sym.identities.common import svec as _svec
from origami_sym.identities.registry import Residuals, identity
from origami_sym.kinematics.exact import cross, dot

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
    return Residuals(items, symbols=free_symbols(items))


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
    for kk, _panel in enumerate(PANELS, start=1):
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
    return Residuals(items, symbols=free_symbols(items), sample_domain=_step8_domain)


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
