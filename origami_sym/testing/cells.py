"""Reference numerics for tests and notebooks: a slightly bent cell built as in
eq:cellwise1-3 at 50+ digits (mpmath), its bending angles and energy, and Richardson
extrapolation to l -> 0.

This is an independent check of the first-order formulas that the identities prove
(Steps 3, 5 and 8 of Sec. 4.3): it builds the cell's vertices directly and measures
angles, so it shares no algebra with the residual builders beyond the angle
definitions of eq:getBendAngles. Not used on the proof path.
"""

from __future__ import annotations

import mpmath

from origami_sym.algebra.evaluate import TowerPoint
from origami_sym.identities.sec4_moduli import _cr, angle_vectors


def crease_values(mech, theta):
    """t_i(theta), i = 1..4, as mpmath 3-lists (exact tower elements evaluated at s = tan(theta/2))."""
    return TowerPoint(mech.tower, mpmath.tan(theta / 2))(mech.t)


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
