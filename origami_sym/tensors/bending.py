"""Bending moduli: b_ij^+- (eq:bijpm) and b_i (eq:bendingModuli, corrected).

b_ij^+- = |(t_i^r +- t_j^r) x (t_i^r x t_j^r)|^2 / (|t_i^r +- t_j^r| |t_i^r x t_j^r|^2) = |t_i^r +- t_j^r|
(the cross product is orthogonal to both factors). The first-order panel bending
angles are psi = +-l b_ij^-+ kappa (eq:psiResult1-2; the sign is - for P1 and P3 with the
angles of eq:getBendAngles, see docs/paper-errata.md - irrelevant for the even energy), so the panel energy
|t_i x t_j| l^{2+alpha_b} Phi(psi) of eq:EbendUgly is
l^4 |u0 x v0| b_i kappa_i^2 + O(l^5) with

    b_i = |t_i^r x t_j^r| / (2 |u0 x v0|) * (b^a, b^b) . H_i (b^a, b^b),

(b^a, b^b) = (b_ij^-, b_ij^+) for ij in {12, 34} and (b_ij^+, b_ij^-) for ij in
{23, 41}. The printed eq:bendingModuli has entries |..|^2/(|..| |t_i x t_j|), which
is |t_i x t_j| b_ij^+-: it overcounts by the panel area |t_i x t_j| (see
docs/paper-errata.md, entry eq:bendingModuli).
"""

from __future__ import annotations

import sympy as sp

PANELS = ((1, 2), (2, 3), (3, 4), (4, 1))  # panel P_k spanned by t_i, t_j
ORDER_MINUS_FIRST = {(1, 2): True, (2, 3): False, (3, 4): True, (4, 1): False}

# Default bending Hessian DD Phi_bend(0) for every panel: Phi = (psi_1^2 + psi_2^2)/2,
# i.e. two equal, uncoupled diagonal hinges (an isotropic panel without Poisson coupling).
DEFAULT_HESSIAN = (sp.Integer(1), sp.Integer(0), sp.Integer(1))


def _vec(t):
    return sp.Matrix(t)


def b_pm(t_r, i, j):
    """(b_ij^-, b_ij^+) of eq:bijpm as exact SymPy numbers (simplified: |t_i -+ t_j|)."""
    ti, tj = _vec(t_r[i - 1]), _vec(t_r[j - 1])
    n = ti.cross(tj)
    out = []
    for d in (ti - tj, ti + tj):
        num = d.cross(n).dot(d.cross(n))
        out.append(num / (sp.sqrt(d.dot(d)) * n.dot(n)))
    return tuple(out)


def hessians(spec=None):
    """Four symmetric 2x2 Hessians from None (default), one (H11, H12, H22) or four."""
    if spec is None:
        spec = DEFAULT_HESSIAN
    spec = list(spec)
    if len(spec) == 3 and not isinstance(spec[0], (list, tuple)):
        spec = [spec] * 4
    if len(spec) != 4:
        raise ValueError("bending Hessians: give H11,H12,H22 once or for each of the four panels")
    return [sp.Matrix([[sp.sympify(h[0]), sp.sympify(h[1])], [sp.sympify(h[1]), sp.sympify(h[2])]]) for h in spec]


def bending_moduli(t_r, hessian_spec=None, printed=False):
    """b_1..b_4 (corrected form; ``printed=True`` gives eq:bendingModuli as printed)."""
    t = [_vec(x) for x in t_r]
    area0 = (t[0] - t[2]).cross(t[1] - t[3]).norm()
    out = []
    for (i, j), H in zip(PANELS, hessians(hessian_spec)):
        bm, bp = b_pm(t_r, i, j)
        vec = sp.Matrix([bm, bp] if ORDER_MINUS_FIRST[(i, j)] else [bp, bm])
        panel_area = t[i - 1].cross(t[j - 1]).norm()
        if printed:
            vec = vec * panel_area  # |..|^2/(|..| |t_i x t_j|) = |t_i x t_j| b_ij^+-
            out.append((vec.T * H * vec)[0] / (2 * area0))
        else:
            out.append(panel_area * (vec.T * H * vec)[0] / (2 * area0))
    return out
