"""SymPy derivation of the bar-and-hinge element kernels (Sec. 2.2): energy, gradient, Hessian.

Two elements cover eq:TotalBarHingeEnergy:

* the **panel** (i, j) with corners y00 = y_{i,j}, y10 = y_{i+1,j}, y01 = y_{i,j+1},
  y11 = y_{i+1,j+1} (12 coordinates): the four strains of eq:PanelStrain and the two bending
  angles of eq:getBendAngles / eq:getBendAngles2, with the quadratic densities
  E = ws/2 eps.Hs eps + wb/2 psi.Hb psi, ws = A l^alpha_s, wb = A l^alpha_b (user Hessians
  Hs 4x4, Hb 2x2 as arguments, upper triangles row by row);
* the **hinge** angle of a crease (15 coordinates, vertices o, e, p, q, s): the signed angle
  from nA = (e - o) x (p - o) to nB = (s - q) x (o - q) about the crease e - o. With
  o = y_{i,j}, e = y_{i+1,j}, p = y_{i,j+1}, q = y_{i,j-1}, s = y_{i+1,j-1} it is beta_{i,j}
  of eq:getBetas; with o = y_{i,j}, e = y_{i,j+1}, p = y_{i+1,j}, q = y_{i-1,j},
  s = y_{i-1,j+1} both normals flip sign, so the same function is gamma_{i,j} of
  eq:getGammas. (The two panels of a crease have 6 vertices; the normals n_{.,.,1} of
  eq:getNormals use three corners of each, so 5 of them enter.) The fold density
  ws/2 (beta - beta0, gamma - gamma0).Hf(...) couples two hinges of a vertex; it is composed
  from the hinge jets by the chain rule at assembly (:mod:`origami_sym.barhinge.kernels`).

Every angle uses the stable form atan2(d.(n x m)/|d|, n.m) of :mod:`origami_sym.barhinge.energy`
(equal to the printed arcsin below pi/2). Differentiating it twice directly through the 12 or
15 coordinates swells the expressions (SymPy needs ~1 min and the CSE has >12000 operations
for the panel alone), so the Hessians are derived by the chain rule through a small
intermediate: the angle as a function of (d, n, m) (9 symbols, its gradient and 45-entry
Hessian differentiated by SymPy), with d linear and n, m bilinear in the coordinates (their
Jacobians and constant second derivatives also from SymPy). The expressions are exact; only
the order of operations differs from a direct derivative.

Domain: the formulas hold where every normal is nonzero (a nondegenerate panel) and the
angle lies in the open interval (-pi, pi); at +-pi atan2 jumps by 2 pi (the crease folded
flat onto itself), where the energy is discontinuous. The run-time wrapper refuses both.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

#: (name, inputs, parameter names) of the generated kernels, in module order
PANEL_PARAMS = ("iL0", "iL1", "iL2", "iL3", "ws", "wb") + tuple(f"Hs{k}" for k in range(10)) + ("Hb0", "Hb1", "Hb2")


def _vec(symbols, k):
    return sp.Matrix(symbols[3 * k:3 * k + 3])


@lru_cache(maxsize=1)
def angle_jet():
    """The angle atan2(d.(n x m)/|d|, n.m) in 9 symbols (d, n, m): value, gradient (9), Hessian (9x9)."""
    W = sp.symbols("d0:3 n0:3 m0:3")
    d, n, m = sp.Matrix(W[0:3]), sp.Matrix(W[3:6]), sp.Matrix(W[6:9])
    angle = sp.atan2(d.dot(n.cross(m)) / sp.sqrt(d.dot(d)), n.dot(m))
    grad = [sp.diff(angle, w) for w in W]
    hess = sp.zeros(9, 9)
    for i in range(9):
        for j in range(i, 9):
            hess[i, j] = hess[j, i] = sp.diff(grad[i], W[j])
    return W, angle, grad, hess


def _angle_through(Y, d, n, m):
    """Value, gradient, Hessian in the coordinates Y of the angle of (d(Y), n(Y), m(Y))."""
    W, angle, grad, hess = angle_jet()
    inter = sp.Matrix(list(d) + list(n) + list(m))
    sub = dict(zip(W, inter))
    J = inter.jacobian(Y)
    g9 = sp.Matrix([g.xreplace(sub) for g in grad])
    H9 = hess.xreplace(sub)
    gY = J.T * g9
    HY = J.T * H9 * J
    for i in range(9):
        Hi = sp.hessian(inter[i], Y)  # constant: d is linear, n and m bilinear
        if any(x != 0 for x in Hi):
            HY += g9[i] * Hi
    return angle.xreplace(sub), gY, HY


def _symmetric(entries, k):
    M = sp.zeros(k, k)
    it = iter(entries)
    for i in range(k):
        for j in range(i, k):
            M[i, j] = M[j, i] = next(it)
    return M


def upper(M):
    """Upper triangle of a square matrix, row by row (the order of the generated outputs)."""
    k = M.shape[0]
    return [M[i, j] for i in range(k) for j in range(i, k)]


@lru_cache(maxsize=1)
def panel_expressions():
    """Inputs (12 coordinates, parameters) and outputs (energy, its stretching part, gradient 12,
    Hessian upper 78)."""
    Y = sp.symbols("y0:12")
    y00, y10, y01, y11 = (_vec(Y, k) for k in range(4))
    a, b = y10 - y00, y01 - y00  # bottom, left edges
    c, d = y11 - y10, y11 - y01  # right, top edges
    p, q = y11 - y00, y01 - y10  # diagonals
    P = sp.symbols(" ".join(PANEL_PARAMS))
    iL, ws, wb, Hs, Hb = P[0:4], P[4], P[5], _symmetric(P[6:16], 4), _symmetric(P[16:19], 2)
    # eq:PanelStrain: eps_k = |bar_k| / L_k - 1 for the bars a, b, p, q
    eps, geps, heps = [], [], []
    for k, bar in enumerate((a, b, p, q)):
        e = sp.sqrt(bar.dot(bar)) * iL[k] - 1
        eps.append(e)
        geps.append(sp.Matrix([e]).jacobian(Y).T)
        heps.append(sp.hessian(e, Y))
    # eq:getBendAngles (n1 ~ a x b, m1 ~ d x c about q), eq:getBendAngles2 (n2 ~ a x c, m2 ~ d x b about p)
    psi = [_angle_through(Y, q, a.cross(b), d.cross(c)), _angle_through(Y, p, a.cross(c), d.cross(b))]
    e_vec, p_vec = sp.Matrix(eps), sp.Matrix([v for v, _, _ in psi])
    Hs_e, Hb_p = Hs * e_vec, Hb * p_vec
    energy = ws / 2 * (e_vec.T * Hs_e)[0] + wb / 2 * (p_vec.T * Hb_p)[0]
    grad = sp.zeros(12, 1)
    hess = sp.zeros(12, 12)
    for i in range(4):
        grad += ws * Hs_e[i] * geps[i]
        hess += ws * Hs_e[i] * heps[i]
        for j in range(4):
            hess += ws * Hs[i, j] * geps[i] * geps[j].T
    for i in range(2):
        grad += wb * Hb_p[i] * psi[i][1]
        hess += wb * Hb_p[i] * psi[i][2]
        for j in range(2):
            hess += wb * Hb[i, j] * psi[i][1] * psi[j][1].T
    strain_energy = ws / 2 * (e_vec.T * Hs_e)[0]
    return Y, P, [energy, strain_energy] + list(grad) + upper(hess), {"eps": eps, "psi": list(p_vec)}


@lru_cache(maxsize=1)
def hinge_expressions():
    """Inputs (15 coordinates of o, e, p, q, s) and outputs (angle, gradient 15, Hessian upper 120)."""
    Y = sp.symbols("y0:15")
    o, e, p, q, s = (_vec(Y, k) for k in range(5))
    angle, grad, hess = _angle_through(Y, e - o, (e - o).cross(p - o), (s - q).cross(o - q))
    return Y, (), [angle] + list(grad) + upper(hess)


__all__ = ["PANEL_PARAMS", "angle_jet", "hinge_expressions", "panel_expressions", "upper"]
