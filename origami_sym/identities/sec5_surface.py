"""Identities of the effective surface theory (Sec. 5.1, eq:signGC), design-level forms.

What is derived here, and how
-----------------------------
* eq:bendingTwistingModes: the second fundamental form II = -(grad y)^T grad n
  (eq:theFunds) of grad y = R A_eff (eq:secondSurface), with n = R e3 *derived*
  from the normalised cross product of the columns of grad y and
  d_b n = R (omega_b x e3) from eq:rotDerivatives. R is an exact rational
  rotation (Cayley transform), so frame indifference is part of the check.
  Result: a.II b = -(A_eff a).(omega_b x e3). The middle expressions of the
  printed equation lack this minus sign (erratum); the right-hand sides
  (-A u'.u kappa, A v'.v kappa, A tau, A tau) are right.
* eq:importantImplication / eq:curvaturesToStrains: kappa_u0 = nu kappa_v0.
* Gauss curvature: det II / det I = -(u'.u)(v'.v) kappa^2 - tau^2
  = (kappa, tau).Lambda (kappa, tau)/A for every design (so the Gamma equation of
  eq:GenPDESurf is the Gauss equation), and eq:signGC for u.v = 0 designs.
* eq:SurfaceTheory <=> eq:GenPDESurf: with eq:omegaParamsSolveAlg the algebraic
  constraints hold identically, and the compatibility condition is, identically
  in the jet of (theta, kappa, tau) at a point, e3-component = Gamma equation and
  in-plane components = -(M system). The jet (kappa, tau, g = nabla_0 theta,
  d_u0/d_v0 of kappa, tau, second derivatives of theta) consists of formal
  polynomial variables *outside* the tower (:class:`origami_sym.algebra.jets.Jet`);
  coefficients are tower elements and are compared monomial by monomial.

Appendix C (the 1D reductions) lives in :mod:`origami_sym.identities.appendix_c`; the
structural forms of these identities (generic SymPy jets, true for every design) in
:mod:`origami_sym.identities.sec5_surface_generic`.

Every identity exists in a design-level form (tower; graph nodes) and, where the
statement holds for every design, also in a structural form (SymPy jets in
generic symbols, proved by expand/cancel).
"""

from __future__ import annotations

import itertools

import sympy as sp

from origami_sym.algebra.jets import Jet, jet_items, jet_vars
from origami_sym.algebra.numbers import numeric_sign, to_tower
from origami_sym.algebra.tower_linalg import matmul as _matmul
from origami_sym.algebra.tower_linalg import matvec as _matvec
from origami_sym.algebra.tower_linalg import transpose as _transpose
from origami_sym.identities.common import TOWER as _TOWER
from origami_sym.identities.registry import NotApplicable, Residuals, identity
from origami_sym.kinematics.exact import cross, dot

_BASIS = "; linear in (kappa, tau, d_u0 theta, d_v0 theta): checked on a basis"
_POLAR = "; quadratic in (kappa, tau, d_u0 theta, d_v0 theta): polarization on all basis pairs"
_JET = ("; the jet (kappa, tau, nabla_0 theta, first derivatives of kappa, tau, second derivatives of "
        "theta) is a set of formal polynomial variables outside the tower, coefficients compared monomial "
        "by monomial")
PARAMS = ("kappa", "tau", "g1", "g2")  # g = nabla_0 theta = (d_u0 theta, d_v0 theta)


# directional derivatives d_u0 = u0~.grad, d_v0 = v0~.grad acting on the jet at a point


def _directional_rules(T):
    J = lambda n: Jet.var(T, n)
    du = (J("g1"), {"k": J("ku"), "t": J("tu"), "g1": J("huu"), "g2": J("huv")})
    dv = (J("g2"), {"k": J("kv"), "t": J("tv"), "g1": J("huv"), "g2": J("hvv")})
    return du, dv


def _d(P, rule):
    rate, rules = rule
    return P.total_derivative(rate, rules)


# -----------------------------------------------------------------------------------
# eq:omegaParamsSolveAlg
# -----------------------------------------------------------------------------------
def _lattice_scalars(m):
    """u'.u, v'.v, u.v', v.u', A from the mechanism (first principles, not graph nodes)."""
    a = dot(m.du, m.u)
    b = dot(m.dv, m.v)
    uv_ = dot(m.u, m.dv)
    vu_ = dot(m.v, m.du)
    A = cross(m.u, m.v)[2]
    return a, b, uv_, vu_, A


def omega_from_params(m, kappa, tau, g1, g2):
    """eq:omegaParamsSolveAlg: (omega_u0, omega_v0) as 3-lists. The parameters may be
    tower elements or Jets (anything that multiplies tower elements)."""
    a, b, uv_, vu_, A = _lattice_scalars(m)
    invA = A.inverse()
    cu = g1 * (uv_ * invA) - g2 * (a * invA)  # Gamma_u0 . nabla_0 theta
    cv = g1 * (b * invA) - g2 * (vu_ * invA)  # Gamma_v0 . nabla_0 theta
    wu = [tau * m.u[i] + kappa * (a * m.v[i]) for i in range(3)]
    wv = [kappa * (b * m.u[i]) - tau * m.v[i] for i in range(3)]
    wu[2] = wu[2] + cu
    wv[2] = wv[2] + cv
    return wu, wv


def _basis_params(T):
    """The four unit vectors of (kappa, tau, g1, g2) as tower elements."""
    out = []
    for i, name in enumerate(PARAMS):
        vec = [T.one() if j == i else T.zero() for j in range(4)]
        out.append((name, vec))
    return out


# -----------------------------------------------------------------------------------
# Fundamental forms from eq:theFunds, eq:secondSurface, eq:rotDerivatives
# -----------------------------------------------------------------------------------
CAYLEY = (sp.Rational(1, 2), sp.Rational(-1, 3), sp.Rational(1, 5))


def cayley_rotation(r=CAYLEY):
    """An exact rational rotation R = I + 2/(1 + |r|^2) (S + S^2), S = (r x)."""
    S = sp.Matrix([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
    return sp.eye(3) + 2 / (1 + sum(x * x for x in r)) * (S + S * S)


class FundamentalForms:
    """I and II (Cartesian 2x2) of y with grad y = R A_eff(theta) at a point where
    d_u0 R = R (omega_u0 x), d_v0 R = R (omega_v0 x) (eq:rotDerivatives).

    ``n`` is derived: c = d_1 y x d_2 y = R (A_eff e1 x A_eff e2); ``n_checks`` holds
    the residuals c = (A/A0) R e3 and |c|^2 = (A/A0)^2 (A, A0 > 0), so n = R e3.
    """

    def __init__(self, m, wu, wv, rotation=None):
        T = m.tower
        R = cayley_rotation() if rotation is None else rotation
        self.R = [[to_tower(R[i, j], T) for j in range(3)] for i in range(3)]
        (p1, p2), (q1, q2) = m.reference_lattice  # u0~ = (p1, p2), v0~ = (q1, q2)
        self.A0 = p1 * q2 - p2 * q1
        if numeric_sign(self.A0) <= 0:
            raise ValueError("e3.(u0 x v0) must be positive (eq:bravaisConstraints)")
        Ae = m.A_eff
        self.grad_y = _matmul(self.R, Ae)  # 3x2, eq:secondSurface
        cols = _transpose(self.grad_y)
        c = cross(cols[0], cols[1])
        A = cross(m.u, m.v)[2]
        ratio = A / self.A0
        Re3 = [self.R[i][2] for i in range(3)]
        self.n_checks = [(f"(d1 y x d2 y)_{i + 1} = (A/A0) (R e3)_{i + 1}", c[i], ratio * Re3[i]) for i in range(3)]
        self.n_checks.append(("|d1 y x d2 y|^2 = (A/A0)^2", dot(c, c), ratio * ratio))
        n = [x * ratio.inverse() for x in c]  # = R e3 (A/A0 > 0)
        self.n = n
        e3 = [T.zero(), T.zero(), T.one()]
        # d_b n = (d_b R) e3 = R (omega_b x e3), b = u0~, v0~ (eq:rotDerivatives)
        dn_u = _matvec(self.R, cross(wu, e3))
        dn_v = _matvec(self.R, cross(wv, e3))
        # grad n = [d_u0 n, d_v0 n] [u0~ v0~]^-1
        inv = [[q2 / self.A0, -q1 / self.A0], [-p2 / self.A0, p1 / self.A0]]
        grad_n = _matmul(_transpose([dn_u, dn_v]), inv)
        gyT = _transpose(self.grad_y)
        self.I = _matmul(gyT, self.grad_y)
        self.II = [[-x for x in row] for row in _matmul(gyT, grad_n)]  # eq:theFunds
        self.u0, self.v0 = (p1, p2), (q1, q2)

    def form(self, F, a, b):
        return sum((a[i] * F[i][j] * b[j] for i in range(2) for j in range(2)), a[0].tower.zero())

    def II_ab(self, a, b):
        return self.form(self.II, a, b)

    def I_ab(self, a, b):
        return self.form(self.I, a, b)

    def det(self, F):
        return F[0][0] * F[1][1] - F[0][1] * F[1][0]


def _forms_for(m, params):
    wu, wv = omega_from_params(m, *params)
    return FundamentalForms(m, wu, wv), wu, wv


# -----------------------------------------------------------------------------------
# 1. eq:bendingTwistingModes
# -----------------------------------------------------------------------------------
def _btm_items(g, printed_sign):
    m = g["mechanism"]
    T = m.tower
    a, b, _, _, A = _lattice_scalars(m)
    e3 = [T.zero(), T.zero(), T.one()]
    items, checks = [], []
    for name, (k, t, g1, g2) in _basis_params(T):
        F, wu, wv = _forms_for(m, (k, t, g1, g2))
        uu, vv = F.II_ab(F.u0, F.u0), F.II_ab(F.v0, F.v0)
        uv, vu = F.II_ab(F.u0, F.v0), F.II_ab(F.v0, F.u0)
        s = printed_sign  # printed: +u.(omega x e3); derived: -u.(omega x e3)
        mid = [
            ("u0~.II u0~", uu, s * dot(m.u, cross(wu, e3))),
            ("v0~.II v0~", vv, s * dot(m.v, cross(wv, e3))),
            ("u0~.II v0~", uv, s * dot(m.u, cross(wv, e3))),
            ("v0~.II u0~", vu, s * dot(m.v, cross(wu, e3))),
        ]
        items += [(f"{lbl} = {'+' if s > 0 else '-'}middle ({name} basis)", x, y) for lbl, x, y in mid]
        if printed_sign < 0:
            items += [
                (f"u0~.II u0~ = -A u'.u kappa ({name})", uu, -A * a * k),
                (f"v0~.II v0~ = A v'.v kappa ({name})", vv, A * b * k),
                (f"u0~.II v0~ = A tau ({name})", uv, A * t),
                (f"v0~.II u0~ = A tau ({name})", vu, A * t),
            ]
            checks += F.n_checks
    if printed_sign < 0:
        # actuation modes: I = (grad y)^T grad y = A_eff^T A_eff (R^T R = I)
        Ae = m.A_eff
        AtA = _matmul(_transpose(Ae), Ae)
        items += [(f"I_{i + 1}{j + 1} = (A_eff^T A_eff)_{i + 1}{j + 1}", F.I[i][j], AtA[i][j])
                  for i in range(2) for j in range(2)]
        items += checks[:4]
    return items


@identity("bending-twisting-modes", "eq:bendingTwistingModes, eq:theFunds",
          "II = -(grad y)^T grad n with grad y = R A_eff, n = R e3 (derived), eq:rotDerivatives and "
          "eq:omegaParamsSolveAlg: u0~.II u0~ = -u.(omega_u0 x e3) = -A (u'.u) kappa, "
          "v0~.II v0~ = -v.(omega_v0 x e3) = A (v'.v) kappa, u0~.II v0~ = -u.(omega_v0 x e3) = A tau, "
          "v0~.II u0~ = -v.(omega_u0 x e3) = A tau; I = A_eff^T A_eff",
          "design", _TOWER + _BASIS + "; R an exact rational rotation (Cayley)",
          erratum="eq:bendingTwistingModes",
          printed=lambda g: Residuals(_btm_items(g, +1)))
def _btm(g):
    return Residuals(_btm_items(g, -1))


# -----------------------------------------------------------------------------------
# 2. eq:importantImplication, eq:curvaturesToStrains
# -----------------------------------------------------------------------------------
@identity("curvatures-to-strains", "eq:importantImplication, eq:curvaturesToStrains, eq:PoissonsRatioDesign",
          "(v'.v)(u0~.II u0~) = -(u'.u)(v0~.II v0~) and kappa_u0 = nu kappa_v0 with "
          "kappa_u0 = u0~.II u0~/u0~.I u0~, kappa_v0 = v0~.II v0~/v0~.I v0~, nu of eq:PoissonsRatioDesign "
          "(so kappa_u0/kappa_v0 = nu wherever kappa_v0 != 0)",
          "design", _TOWER + _BASIS)
def _poisson_link(g):
    m = g["mechanism"]
    a, b, _, _, _ = _lattice_scalars(m)
    nu = g["nu"]
    items = []
    for name, p in _basis_params(m.tower):
        F, _, _ = _forms_for(m, p)
        uu, vv = F.II_ab(F.u0, F.u0), F.II_ab(F.v0, F.v0)
        k_u = uu / F.I_ab(F.u0, F.u0)
        k_v = vv / F.I_ab(F.v0, F.v0)
        items.append((f"kappa_u0 = nu kappa_v0 ({name})", k_u, nu * k_v))
        items.append((f"(v'.v) u0~.II u0~ = -(u'.u) v0~.II v0~ ({name})", b * uu, -a * vv))
    return Residuals(items)


@identity("final-omega-param", "eq:finalOmegaParam, eq:bendingTwistingModes, eq:omegaParamsSolveAlg",
          "eq:finalOmegaParam (graph node omega_map) inverts eq:bendingTwistingModes: feeding II (from "
          "-(grad y)^T grad n) and grad theta (Cartesian, u0~.grad theta = d_u0 theta, v0~.grad theta = d_v0 theta) "
          "into omega_map returns omega_u0, d_u0 theta, omega_v0, d_v0 theta of eq:omegaParamsSolveAlg",
          "design", _TOWER + _BASIS)
def _final_omega(g):
    m = g["mechanism"]
    T = m.tower
    L = g["omega_map"]
    items = []
    for name, (k, t, g1, g2) in _basis_params(T):
        F, wu, wv = _forms_for(m, (k, t, g1, g2))
        (p1, p2), (q1, q2) = F.u0, F.v0
        # grad theta from [u0~ v0~]^T grad theta = (g1, g2)
        gx = (q2 * g1 - p2 * g2) / F.A0
        gy = (-q1 * g1 + p1 * g2) / F.A0
        x = [F.II[0][0], F.II[0][1], F.II[1][0], F.II[1][1], gx, gy]
        out = [sum((L[r][c] * x[c] for c in range(6)), T.zero()) for r in range(8)]
        want = wu + [g1] + wv + [g2]
        labels = ["omega_u0_1", "omega_u0_2", "omega_u0_3", "d_u0 theta", "omega_v0_1", "omega_v0_2", "omega_v0_3",
                  "d_v0 theta"]
        items += [(f"L(II, grad theta) -> {lbl} ({name})", out[r], want[r]) for r, lbl in enumerate(labels)]
    return Residuals(items)


# -----------------------------------------------------------------------------------
# 3. Gauss curvature, eq:signGC
# -----------------------------------------------------------------------------------
def _polar_det(X, Y):
    """Polarization of det on 2x2 matrices: D(X, X) = det X."""
    half = X[0][0].tower.const(sp.Rational(1, 2))
    return (X[0][0] * Y[1][1] + X[1][1] * Y[0][0] - X[0][1] * Y[1][0] - X[1][0] * Y[0][1]) * half


def _gauss_pairs(m):
    T = m.tower
    basis = _basis_params(T)
    forms = {name: _forms_for(m, p)[0] for name, p in basis}
    for (n1, p), (n2, q) in itertools.combinations_with_replacement(basis, 2):
        F, G = forms[n1], forms[n2]
        K_pq = _polar_det(F.II, G.II) / F.det(F.I)
        yield n1, n2, p, q, K_pq, F


@identity("gauss-curvature", "eq:signGC, eq:GenPDESurf, eq:bendingTwistingModes",
          "K = det II/det I = -(u'.u)(v'.v) kappa^2 - tau^2 = (kappa, tau).Lambda (kappa, tau)/A for every "
          "design (the Gamma equation of eq:GenPDESurf is the Gauss equation A K = nabla_0^perp.[Gamma nabla_0 "
          "theta]); det I = (A/A0)^2 > 0", "design", _TOWER + _POLAR)
def _gauss(g):
    m = g["mechanism"]
    a, b, _, _, A = _lattice_scalars(m)
    L = g["Lambda"]
    items = []
    for n1, n2, p, q, K_pq, F in _gauss_pairs(m):  # noqa: B007  (F, the metric, is the same for all pairs)
        closed = -(a * b) * p[0] * q[0] - p[1] * q[1]
        lam = sum((p[i] * L[i][j] * q[j] for i in range(2) for j in range(2)), m.tower.zero()) / A
        items.append((f"K({n1},{n2}) = -(u'.u)(v'.v) k k - t t", K_pq, closed))
        items.append((f"K({n1},{n2}) = (k,t).Lambda(k,t)/A", K_pq, lam))
    items.append(("det I = (A/A0)^2", F.det(F.I), (A / F.A0) ** 2))
    return Residuals(items)


def orthogonal_lambdas(m):
    """(lambda_u, lambda_v, lambda_u', lambda_v') for u = lambda_u e1, v = lambda_v e2 (eq:orthogonalForSolving)."""
    if not (m.u[1].is_zero() and m.u[2].is_zero() and m.v[0].is_zero() and m.v[2].is_zero()):
        raise NotApplicable("the design's lattice is not u = lambda_u e1, v = lambda_v e2 (u.v != 0 or other gauge)")
    return m.u[0], m.v[1], m.du[0], m.dv[1]


@identity("sign-gauss-curvature", "eq:signGC, eq:orthogonalForSolving, eq:dichotomy",
          "u = lambda_u e1, v = lambda_v e2 (Miura, Eggbox): K = det II/det I = "
          "-lambda_u' lambda_v' lambda_u lambda_v kappa^2 - tau^2 exactly, so sign K = sign(...) as printed",
          "design", _TOWER + _POLAR + "; only for designs with u = lambda_u e1, v = lambda_v e2")
def _sign_gc(g):
    m = g["mechanism"]
    lu, lv, dlu, dlv = orthogonal_lambdas(m)
    items = []
    for n1, n2, p, q, K_pq, F in _gauss_pairs(m):  # noqa: B007  (F, the metric, is the same for all pairs)
        closed = -(dlu * dlv * lu * lv) * p[0] * q[0] - p[1] * q[1]
        items.append((f"K({n1},{n2}) = -lu' lv' lu lv k k - t t", K_pq, closed))
    items.append(("det I = (lambda_u lambda_v/A0)^2 > 0", F.det(F.I), (lu * lv / F.A0) ** 2))
    items.append(("lambda_u' = u'.e1 (u'.e2 = 0)", m.du[1], m.tower.zero()))
    items.append(("lambda_v' = v'.e2 (v'.e1 = 0)", m.dv[0], m.tower.zero()))
    return Residuals(items)


# -----------------------------------------------------------------------------------
# 4. eq:SurfaceTheory <=> eq:GenPDESurf
# -----------------------------------------------------------------------------------
@identity("surface-theory-algebraic", "eq:SurfaceTheory, eq:algConstraints, eq:omegaParamsSolveAlg, EquivRemark",
          "eq:omegaParamsSolveAlg solves the algebraic constraints of eq:SurfaceTheory identically: "
          "omega_u0.v' = omega_v0.u' and omega_u0 x v + d_u0 theta v' = omega_v0 x u + d_v0 theta u' "
          "for all kappa, tau, nabla_0 theta", "design", _TOWER + _BASIS)
def _alg(g):
    m = g["mechanism"]
    items = []
    for name, (k, t, g1, g2) in _basis_params(m.tower):
        wu, wv = omega_from_params(m, k, t, g1, g2)
        items.append((f"omega_u0.v' = omega_v0.u' ({name})", dot(wu, m.dv), dot(wv, m.du)))
        lhs = [x + g1 * y for x, y in zip(cross(wu, m.v), m.dv)]
        rhs = [x + g2 * y for x, y in zip(cross(wv, m.u), m.du)]
        items += [(f"(omega_u0 x v + d_u0 theta v')_{i + 1} ({name})", lhs[i], rhs[i]) for i in range(3)]
    return Residuals(items)


def compatibility_jets(m):
    """d_v0 omega_u0 - d_u0 omega_v0 - omega_u0 x omega_v0 as 3 Jets, omega from eq:omegaParamsSolveAlg."""
    T = m.tower
    k, t, g1, g2 = jet_vars(T, ("k", "t", "g1", "g2"))
    wu, wv = omega_from_params(m, k, t, g1, g2)
    du, dv = _directional_rules(T)
    wu = [x if isinstance(x, Jet) else Jet.const(T, x) for x in wu]
    wv = [x if isinstance(x, Jet) else Jet.const(T, x) for x in wv]
    wxw = cross(wu, wv)
    return [_d(wu[i], dv) - _d(wv[i], du) - wxw[i] for i in range(3)]


def gen_pde_jets(g, M=None):
    """Residuals of eq:GenPDESurf at a point as Jets, from the graph nodes:
    (Gamma equation: nabla_0^perp.[Gamma nabla_0 theta] - (k,t).Lambda(k,t),
     M system (2): [M_u0 d_u0 - M_v0 d_v0 + M(theta, nabla_0 theta)](k, t)).
    ``M`` (list of two 2x2 coefficient matrices of g1, g2) defaults to g["M"]."""
    m = g["mechanism"]
    T = m.tower
    G, L, Mu, Mv = g["Gamma"], g["Lambda"], g["M_u0"], g["M_v0"]
    M = g["M"] if M is None else M
    k, t, g1, g2 = jet_vars(T, ("k", "t", "g1", "g2"))
    x = [k, t]
    gg = [g1, g2]
    du, dv = _directional_rules(T)
    Gg = [sum((gg[j] * G[i][j] for j in range(2)), Jet(T)) for i in range(2)]
    gamma_eq = _d(Gg[0], dv) - _d(Gg[1], du) - sum((x[i] * x[j] * L[i][j] for i in range(2) for j in range(2)),
                                                   Jet(T))
    dux = [_d(xi, du) for xi in x]
    dvx = [_d(xi, dv) for xi in x]
    msys = []
    for i in range(2):
        e = Jet(T)
        for j in range(2):
            e = e + dux[j] * Mu[i][j] - dvx[j] * Mv[i][j]
            for kk in range(2):
                e = e + gg[kk] * x[j] * M[kk][i][j]
        msys.append(e)
    return gamma_eq, msys


def derived_M(m):
    """M(theta, g) derived from the compatibility condition: the coefficient of g_k x_j
    (x = (kappa, tau)) in -(in-plane compatibility residual), as M[k][i][j]."""
    comp = compatibility_jets(m)
    out = []
    for gk in ("g1", "g2"):
        out.append([[-comp[i].coefficient((gk, xj)) for xj in ("k", "t")] for i in range(2)])
    return out


def _pde_items(g, M=None):
    m = g["mechanism"]
    comp = compatibility_jets(m)
    gamma_eq, msys = gen_pde_jets(g, M)
    items = jet_items("e3 compatibility = Gamma equation", comp[2], gamma_eq)
    for i in range(2):
        items += jet_items(f"e{i + 1} compatibility = -(M system)_{i + 1}", comp[i], -msys[i])
    return items


@identity("surface-theory-pde", "eq:SurfaceTheory, eq:GenPDESurf, eq:omegaParamsSolveAlg",
          "with eq:omegaParamsSolveAlg, d_v0 omega_u0 - d_u0 omega_v0 - omega_u0 x omega_v0 has e3-component "
          "nabla_0^perp.[Gamma nabla_0 theta] - (k,t).Lambda(k,t) and in-plane components "
          "-[M_u0 d_u0 - M_v0 d_v0 + M(theta, nabla_0 theta)](k, t), identically in the jet "
          "(graph nodes Gamma, Lambda, M_u0, M_v0, M)", "design", _TOWER + _JET)
def _pde(g):
    return Residuals(_pde_items(g))


def _det3(M):
    return (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0])
            + M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]))


def brioschi_numerator(E, F, G, d1, d2, zero):
    """(EG - F^2)^2 K by the Brioschi formula in coordinates with derivatives d1, d2
    (here eta = lattice coordinates, x = eta_1 u0~ + eta_2 v0~: d1 = d_u0, d2 = d_v0)."""
    half = lambda x: x * sp.Rational(1, 2) if isinstance(x, sp.Basic) else x * x.tower.const(sp.Rational(1, 2))
    E1, E2, F1, F2, G1, G2 = d1(E), d2(E), d1(F), d2(F), d1(G), d2(G)
    E22, F12, G11 = d2(E2), d2(F1), d1(G1)
    first = [[-half(E22) + F12 - half(G11), half(E1), F1 - half(E2)],
             [F2 - half(G1), E, F],
             [half(G2), F, G]]
    second = [[zero, half(E2), half(G1)],
              [half(E2), E, F],
              [half(G1), F, G]]
    return _det3(first) - _det3(second)


@identity("gamma-equation-gauss", "eq:GenPDESurf, eq:firstFund, eq:signGC",
          "the Gamma equation is Gauss's equation: with I = A_eff^T A_eff(theta(x)) (lattice-coordinate metric "
          "E = |u|^2, F = u.v, G = |v|^2), the intrinsic (Brioschi) Gauss curvature satisfies "
          "A K = nabla_0^perp.[Gamma nabla_0 theta] identically in the jet of theta; with K = (k,t).Lambda(k,t)/A "
          "(gauss-curvature) this is the Gamma equation", "design", _TOWER + _JET)
def _gamma_gauss(g):
    m = g["mechanism"]
    T = m.tower
    du, dv = _directional_rules(T)
    E, F, G = (Jet.const(T, x) for x in (dot(m.u, m.u), dot(m.u, m.v), dot(m.v, m.v)))
    num = brioschi_numerator(E, F, G, lambda P: _d(P, du), lambda P: _d(P, dv), Jet(T))
    A = g["A"]
    AK = num * (A * A * A).inverse()  # (EG - F^2)^2 = A^4
    Gm = g["Gamma"]
    g1, g2 = jet_vars(T, ("g1", "g2"))
    Gg = [g1 * Gm[i][0] + g2 * Gm[i][1] for i in range(2)]
    div = _d(Gg[0], dv) - _d(Gg[1], du)
    items = jet_items("A K (Brioschi) = nabla_0^perp.[Gamma nabla_0 theta]", AK, div)
    items.append(("EG - F^2 = A^2", E.coefficient(()) * G.coefficient(()) - F.coefficient(()) ** 2, A * A))
    return Residuals(items)
