"""SymPy derivation of the bar-and-hinge element kernels (Sec. 2.2), by the chain rule.

The panel energy of eq:TotalBarHingeEnergy is a quadratic form in six measures m = (eps_1..4,
psi_1, psi_2), E = ws/2 eps.Hs eps + wb/2 psi.Hb psi, so grad E = J^T W m and
Hess E = J^T W J + sum_k (W m)_k d2m_k with W = diag(ws Hs, wb Hb) and J, d2m the measures'
first and second derivatives (:func:`panel_measures`). :func:`panel_expressions` writes exactly
this with the user Hessians as parameters; the one CSE of the generated kernel then keeps
every entry of J and d2m as one intermediate (2935 operations; differentiating the composed
energy twice gave 5580). A contraction in NumPy instead (generated J, d2m; batched products)
was measured slower than the fused lines: every pass over the element arrays streams them
through memory (benchmarks/ASSEMBLY.md). The element jets:

* the **bar** strain of eq:PanelStrain, eps = |v| / L - 1 of one bar vector v (4 per panel:
  edges a, b and diagonals p, q). It is *not* quadratic in the positions (a square root), but its
  jet is tiny: value, gradient (3), Hessian upper (6) in v;
* the **dihedral** angle of a panel, eq:getBendAngles / eq:getBendAngles2, as a function of three
  edge vectors (e, a, d). With corners y00, y10, y01, y11 and a = y10 - y00, b = y01 - y00,
  c = y11 - y10, d = y11 - y01, p = y11 - y00, q = y01 - y10: n1 = a x b = -(q x a),
  m1 = d x c = -(q x d), n2 = a x c = -(p x a), m2 = d x b = -(p x d), so with
  (X x a) x (X x d) = X ((X x a).d) and Binet-Cauchy the stable form atan2(e.(n x m)/|e|, n.m)
  of :mod:`origami_sym.barhinge.energy` is, for both angles (e = q for psi_1, e = p for psi_2),

      Theta(e, a, d) = atan2(S, C),  S = |e| det(e, a, d),  C = |e|^2 a.d - (e.a)(e.d).

  Its jet in the 9 variables goes through (S, C) (the chain rule of theta = arg(C + i S)):
  grad = (C grad S - S grad C)/r^2, Hess = (C Hess S - S Hess C)/r^2 - (g h^T + h g^T) with
  r^2 = S^2 + C^2, g = grad theta, h = (S grad S + C grad C)/r^2; the edge vectors are
  differences of corners, v = Q Y, so the corner jets are Q^T grad and Q^T Hess Q;
* the **hinge** angle of a crease (15 coordinates, vertices o, e, p, q, s): the signed angle
  from nA = (e - o) x (p - o) to nB = (s - q) x (o - q) about the crease e - o. With
  o = y_{i,j}, e = y_{i+1,j}, p = y_{i,j+1}, q = y_{i,j-1}, s = y_{i+1,j-1} it is beta_{i,j}
  of eq:getBetas; with o = y_{i,j}, e = y_{i,j+1}, p = y_{i+1,j}, q = y_{i-1,j},
  s = y_{i-1,j+1} both normals flip sign, so the same function is gamma_{i,j} of
  eq:getGammas. (nB is not normal to the crease, so the dihedral form above does not apply.)
  Its Hessian is derived by the chain rule through the angle as a function of (d, n, m)
  (9 symbols), with d linear and n, m bilinear in the coordinates. The fold density
  w/2 (beta - beta0, gamma - gamma0).Hf(...) couples two hinges of a vertex: the kernel takes
  the per-hinge weights c1 = w (Hf z)_k, c2 = w Hf_kk (:func:`hinge_fold_expressions`); the
  beta-gamma cross terms are added at assembly (:mod:`origami_sym.equilibrium.assembly`).

The expressions are exact; only the order of operations differs from a direct derivative.

Domain: the formulas hold where every normal is nonzero (a nondegenerate panel) and the
angle lies in the open interval (-pi, pi); at +-pi atan2 jumps by 2 pi (the crease folded
flat onto itself), where the energy is discontinuous. The run-time wrapper refuses both.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp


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


def upper(M):
    """Upper triangle of a square matrix, row by row (the order of the generated outputs)."""
    k = M.shape[0]
    return [M[i, j] for i in range(k) for j in range(i, k)]


def _symmetric(entries, k):
    M = sp.zeros(k, k)
    it = iter(entries)
    for i in range(k):
        for j in range(i, k):
            M[i, j] = M[j, i] = next(it)
    return M


def bar_jet():
    """Bar vector v0:3, inverse reference length iL and the strain of eq:PanelStrain,
    eps = iL |v| - 1, with its gradient (3) and Hessian (3 x 3) in v."""
    V = sp.symbols("v0:3")
    iL = sp.Symbol("iL")
    eps = iL * sp.sqrt(sum(v**2 for v in V)) - 1
    return V, iL, eps, [sp.diff(eps, v) for v in V], sp.hessian(eps, V)


def _arg_jet(S, C, X):
    """theta = atan2(S, C) with its gradient and Hessian in X, by the chain rule through
    (S, C): theta = arg(C + i S)."""
    r2 = S**2 + C**2
    gS, gC = [sp.diff(S, x) for x in X], [sp.diff(C, x) for x in X]
    g = [(C * gS[i] - S * gC[i]) / r2 for i in range(len(X))]
    h = [(S * gS[i] + C * gC[i]) / r2 for i in range(len(X))]
    hess = [(C * sp.diff(gS[i], X[j]) - S * sp.diff(gC[i], X[j])) / r2 - (g[i] * h[j] + h[i] * g[j])
            for i in range(len(X)) for j in range(i, len(X))]
    return sp.atan2(S, C), g, _symmetric(hess, len(X))


@lru_cache(maxsize=1)
def dihedral_jet():
    """The panel angle Theta(e, a, d) = atan2(|e| det(e, a, d), |e|^2 a.d - (e.a)(e.d)) in the 9
    symbols (e, a, d): value, gradient (9), Hessian (9 x 9) (psi_1: e = q, psi_2: e = p)."""
    W = sp.symbols("e0:3 a0:3 d0:3")
    e, a, d = sp.Matrix(W[0:3]), sp.Matrix(W[3:6]), sp.Matrix(W[6:9])
    S = sp.sqrt(e.dot(e)) * e.cross(a).dot(d)
    C = e.dot(e) * a.dot(d) - e.dot(a) * e.dot(d)
    return (W,) + _arg_jet(S, C, W)


#: corners 0..3 = y00, y10, y01, y11; the bars a, b, p, q of eq:PanelStrain as (tail, head)
BARS = ((0, 1), (0, 2), (0, 3), (1, 2))
#: the (e, a, d) edge vectors of psi_1 (e = q) and psi_2 (e = p), d = y11 - y01
DIHEDRALS = (((1, 2), (0, 1), (2, 3)), ((0, 3), (0, 1), (2, 3)))


#: parameters of the panel kernel: inverse bar lengths, weights, Hs and Hb upper triangles
PANEL_PARAMS = ("iL0", "iL1", "iL2", "iL3", "ws", "wb") + tuple(f"Hs{k}" for k in range(10)) + ("Hb0", "Hb1", "Hb2")


@lru_cache(maxsize=1)
def panel_measures():
    """The six measures m = (eps_1..4, psi_1, psi_2) of a panel in its 12 corner coordinates Y,
    with their corner Jacobian J (6 x 12) and second derivatives d2m (6 matrices 12 x 12).

    The edge vectors are differences of corners, v = Q Y with a constant Q, so the corner
    derivatives are Q^T (gradient in v) and Q^T (Hessian in v) Q: the jets are derived once in
    the edge vectors (bar_jet, dihedral_jet) and mapped."""
    Y = sp.symbols("y0:12")
    corner = [sp.Matrix(Y[3 * k:3 * k + 3]) for k in range(4)]
    iL = sp.symbols("iL0:4")
    V, iL_b, eps, g_bar, h_bar = bar_jet()
    W, theta, g_w, h_w = dihedral_jet()
    m, J, d2m = [], [], []
    jets = [(pairs, dict(zip(V, (x for t, h in pairs for x in corner[h] - corner[t]))) | {iL_b: iL[k]}, eps, g_bar, h_bar)
            for k, pairs in enumerate([(bar,) for bar in BARS])]
    jets += [(pairs, dict(zip(W, (x for t, h in pairs for x in corner[h] - corner[t]))), theta, g_w, h_w)
             for pairs in DIHEDRALS]
    for pairs, sub, value, g, h in jets:
        Q = sp.Matrix([x for t, hd in pairs for x in corner[hd] - corner[t]]).jacobian(Y)
        m.append(value.xreplace(sub))
        J.append(Q.T * sp.Matrix([x.xreplace(sub) for x in g]))
        d2m.append(Q.T * h.xreplace(sub) * Q)
    return Y, iL, m, J, d2m


@lru_cache(maxsize=1)
def panel_expressions():
    """Inputs (12 corner coordinates, PANEL_PARAMS) and outputs (energy, its stretching part,
    gradient 12, Hessian upper 78) of E = ws/2 eps.Hs eps + wb/2 psi.Hb psi, by the chain rule
    over the measures: grad = J^T W m, Hess = J^T W J + sum_k (W m)_k d2m_k, W = diag(ws Hs, wb Hb)."""
    Y, iL, m, J, d2m = panel_measures()
    P = sp.symbols(" ".join(PANEL_PARAMS))
    assert P[:4] == iL
    ws, wb = P[4], P[5]
    W = sp.diag(ws * _symmetric(P[6:16], 4), wb * _symmetric(P[16:19], 2))
    mv = sp.Matrix(m)
    Wm = W * mv
    Jm = sp.Matrix.hstack(*J)  # 12 x 6
    grad = Jm * Wm
    hess = Jm * W * Jm.T
    for k in range(6):
        hess += Wm[k] * d2m[k]
    strain_energy = (mv[:4, 0].T * Wm[:4, 0])[0] / 2
    energy = strain_energy + (mv[4:, 0].T * Wm[4:, 0])[0] / 2
    return Y, P, [energy, strain_energy] + list(grad) + upper(hess)


@lru_cache(maxsize=1)
def hinge_expressions():
    """Inputs (15 coordinates of o, e, p, q, s) and outputs (angle, gradient 15, Hessian upper 120)."""
    Y = sp.symbols("y0:15")
    o, e, p, q, s = (_vec(Y, k) for k in range(5))
    angle, grad, hess = _angle_through(Y, e - o, (e - o).cross(p - o), (s - q).cross(o - q))
    return Y, (), [angle] + list(grad) + upper(hess)


@lru_cache(maxsize=1)
def hinge_fold_expressions():
    """The hinge jet weighted for the fold density: inputs (15 coordinates, parameters c1, c2),
    outputs (angle, c1 gradient (15), c1 Hessian + c2 gradient gradient^T (upper 120)). With
    c1 = w (Hf z)_k and c2 = w Hf_kk these are the gradient and the diagonal-in-k Hessian terms of
    the fold energy w/2 z.Hf z (z the angles minus the reference angles); c1 = 1, c2 = 0 give the
    plain angle jet. The mixed beta-gamma terms w Hf_12 (grad beta grad gamma^T + transpose) are
    added at assembly."""
    Y, _, out = hinge_expressions()
    c1, c2 = sp.symbols("c1 c2")
    grad = out[1:16]
    iu = [(i, j) for i in range(15) for j in range(i, 15)]
    return Y, (c1, c2), [out[0]] + [c1 * g for g in grad] + [c1 * h + c2 * grad[i] * grad[j] for h, (i, j) in zip(out[16:], iu)]


__all__ = ["BARS", "DIHEDRALS", "PANEL_PARAMS", "angle_jet", "bar_jet", "dihedral_jet", "hinge_expressions",
           "hinge_fold_expressions", "panel_expressions", "panel_measures", "upper"]
