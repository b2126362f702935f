"""Identities of the effective surface theory (Sec. 5.1, eq:signGC, Appendix C).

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
  polynomial variables *outside* the tower (class :class:`Jet`); coefficients are
  tower elements and are compared monomial by monomial.
* Appendix C: the 1D reduction eq:theODEForExamples (with s~ in R^2), and for
  u.v = 0 designs the reduced ODEs, eq:tauKappaAnalytical and eq:finalODE,
  checked against the general 1D form built from the graph's Gamma, Lambda, M.

Every identity exists in a design-level form (tower; graph nodes) and, where the
statement holds for every design, also in a structural form (SymPy jets in
generic symbols, proved by expand/cancel).
"""

from __future__ import annotations

import itertools

import sympy as sp

from origami_sym.algebra.numbers import numeric_sign, to_tower
from origami_sym.identities.registry import NotApplicable, Residuals, identity
from origami_sym.kinematics.exact import cross, dot

_TOWER = "canonical form in the quadratic tower Q(s)[r_1..r_n], s = tan(theta/2)"
_BASIS = "; linear in (kappa, tau, d_u0 theta, d_v0 theta): checked on a basis"
_POLAR = "; quadratic in (kappa, tau, d_u0 theta, d_v0 theta): polarization on all basis pairs"
_JET = ("; the jet (kappa, tau, nabla_0 theta, first derivatives of kappa, tau, second derivatives of "
        "theta) is a set of formal polynomial variables outside the tower, coefficients compared monomial "
        "by monomial")
PARAMS = ("kappa", "tau", "g1", "g2")  # g = nabla_0 theta = (d_u0 theta, d_v0 theta)


# -----------------------------------------------------------------------------------
# Jet polynomials: formal variables outside the tower, tower-element coefficients
# -----------------------------------------------------------------------------------
class Jet:
    """A polynomial in named formal variables with coefficients in the tower.

    Monomials are sorted tuples of variable names (with repetition); ``terms`` maps
    monomial -> :class:`~origami_sym.algebra.tower.Elem`. The variables never enter
    the tower, so comparing coefficients is an exact (and complete) test.
    """

    __slots__ = ("tower", "terms")

    def __init__(self, tower, terms=None):
        self.tower = tower
        self.terms = {k: v for k, v in (terms or {}).items() if not v.is_zero()}

    @classmethod
    def const(cls, tower, c):
        c = c if hasattr(c, "is_zero") else tower.const(c)
        return cls(tower, {(): c})

    @classmethod
    def var(cls, tower, name):
        return cls(tower, {(name,): tower.one()})

    def _lift(self, other):
        if isinstance(other, Jet):
            return other
        return Jet.const(self.tower, other)

    def __add__(self, other):
        other = self._lift(other)
        out = dict(self.terms)
        for k, v in other.terms.items():
            out[k] = out[k] + v if k in out else v
        return Jet(self.tower, out)

    __radd__ = __add__

    def __neg__(self):
        return Jet(self.tower, {k: -v for k, v in self.terms.items()})

    def __sub__(self, other):
        return self + (-self._lift(other))

    def __rsub__(self, other):
        return self._lift(other) - self

    def __mul__(self, other):
        if not isinstance(other, Jet):
            c = other if hasattr(other, "is_zero") else self.tower.const(other)
            return Jet(self.tower, {k: v * c for k, v in self.terms.items()})
        out = {}
        for k1, v1 in self.terms.items():
            for k2, v2 in other.terms.items():
                k = tuple(sorted(k1 + k2))
                p = v1 * v2
                out[k] = out[k] + p if k in out else p
        return Jet(self.tower, out)

    __rmul__ = __mul__

    def is_zero(self):
        return not self.terms

    def d_dtheta_coefficients(self):
        return Jet(self.tower, {k: v.d_dtheta() for k, v in self.terms.items()})

    def total_derivative(self, theta_rate, rules):
        """d/dx along a direction: coefficients depend on theta (rate ``theta_rate``,
        a Jet), variables x -> rules[x] (Jets). Unknown variables raise KeyError."""
        out = Jet(self.tower)
        for mono, c in self.terms.items():
            rest = Jet(self.tower, {mono: c.d_dtheta()})
            out = out + rest * theta_rate
            for i, name in enumerate(mono):
                others = mono[:i] + mono[i + 1:]
                out = out + Jet(self.tower, {others: c}) * rules[name]
        return out

    def substitute(self, mapping):
        """Compose: each variable x -> mapping[x] (a Jet); unmapped variables stay."""
        out = Jet(self.tower)
        for mono, c in self.terms.items():
            term = Jet.const(self.tower, c)
            for name in mono:
                term = term * (mapping[name] if name in mapping else Jet.var(self.tower, name))
            out = out + term
        return out

    def coefficient(self, mono):
        return self.terms.get(tuple(sorted(mono)), self.tower.zero())


def jet_items(name, lhs, rhs):
    """Residual items lhs == rhs coefficient by coefficient (every monomial of either side)."""
    monos = sorted(set(lhs.terms) | set(rhs.terms), key=lambda m: (len(m), m))
    if not monos:
        monos = [()]
    return [(f"{name} [{'*'.join(m) or '1'}]", lhs.coefficient(m), rhs.coefficient(m)) for m in monos]


def _jets(tower, names):
    return [Jet.var(tower, n) for n in names]


# directional derivatives d_u0 = u0~.grad, d_v0 = v0~.grad acting on the jet at a point
JET_VARS = ("k", "t", "g1", "g2", "ku", "kv", "tu", "tv", "huu", "huv", "hvv")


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


def _matvec(M, x):
    return [sum((M[i][j] * x[j] for j in range(len(x))), x[0].tower.zero()) for i in range(len(M))]


def _transpose(M):
    return [list(col) for col in zip(*M)]


def _matmul(A, B):
    T = A[0][0].tower
    return [[sum((A[i][k] * B[k][j] for k in range(len(B))), T.zero()) for j in range(len(B[0]))]
            for i in range(len(A))]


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
    for n1, n2, p, q, K_pq, F in _gauss_pairs(m):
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
    for n1, n2, p, q, K_pq, F in _gauss_pairs(m):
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
    k, t, g1, g2 = _jets(T, ("k", "t", "g1", "g2"))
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
    k, t, g1, g2 = _jets(T, ("k", "t", "g1", "g2"))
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
    g1, g2 = _jets(T, ("g1", "g2"))
    Gg = [g1 * Gm[i][0] + g2 * Gm[i][1] for i in range(2)]
    div = _d(Gg[0], dv) - _d(Gg[1], du)
    items = jet_items("A K (Brioschi) = nabla_0^perp.[Gamma nabla_0 theta]", AK, div)
    items.append(("EG - F^2 = A^2", E.coefficient(()) * G.coefficient(()) - F.coefficient(()) ** 2, A * A))
    return Residuals(items)


# -----------------------------------------------------------------------------------
# 5. Appendix C
# -----------------------------------------------------------------------------------
ODE_VARS = ("th1", "th2", "k", "t", "k1", "t1")  # theta', theta'', kappa, tau, kappa', tau' (d/ds)


def ansatz_map(T, sigma):
    """Jet substitution of eq:1d-ansatz-def, theta(x) = theta(x.s~) etc.:
    d_u0 = sigma_1 d/ds, d_v0 = sigma_2 d/ds, sigma = (u0~.s~, v0~.s~) (Jets or tower elements)."""
    J = lambda n: Jet.var(T, n)
    s1, s2 = sigma
    return {"g1": J("th1") * s1, "g2": J("th1") * s2, "huu": J("th2") * s1 * s1, "huv": J("th2") * s1 * s2,
            "hvv": J("th2") * s2 * s2, "ku": J("k1") * s1, "kv": J("k1") * s2, "tu": J("t1") * s1,
            "tv": J("t1") * s2}


def ode_jets(g, sigma):
    """eq:theODEForExamples as residual Jets (lhs - rhs) in ODE_VARS, from the graph nodes."""
    m = g["mechanism"]
    T = m.tower
    G, L, Mu, Mv, M = g["Gamma"], g["Lambda"], g["M_u0"], g["M_v0"], g["M"]
    s1, s2 = sigma
    th1, th2, k, t, k1, t1 = _jets(T, ODE_VARS)
    x, dx = [k, t], [k1, t1]
    # phi(theta) = (sigma_2, -sigma_1).Gamma(theta) sigma ; d/ds[theta' phi] = theta'' phi + theta'^2 dphi/dtheta
    phi = Jet(T)
    for i, wi in enumerate((s2, -1 * s1)):
        for j, sj in enumerate((s1, s2)):
            phi = phi + wi * sj * G[i][j]
    lam = sum((x[i] * x[j] * L[i][j] for i in range(2) for j in range(2)), Jet(T))
    gamma_ode = th2 * phi + th1 * th1 * phi.d_dtheta_coefficients() - lam
    mode = []
    for i in range(2):
        e = Jet(T)
        for j in range(2):
            e = e + dx[j] * (s2 * Mv[i][j] - s1 * Mu[i][j])
            for kk, sk in enumerate((s1, s2)):
                e = e - th1 * sk * x[j] * M[kk][i][j]
        mode.append(e)
    return gamma_ode, mode


@identity("ode-1d-reduction", "eq:theODEForExamples, eq:1d-ansatz-def, eq:GenPDESurf",
          "with theta, kappa, tau functions of s = x.s~ (s~ in R^2), eq:GenPDESurf becomes eq:theODEForExamples: "
          "Gamma equation -> d/ds{theta' (v0~.s~, -u0~.s~).Gamma (u0~.s~, v0~.s~)} = (k,t).Lambda(k,t), "
          "M system -> -{[(s~.v0~) M_v0 - (s~.u0~) M_u0](k',t')' - theta' M(theta, (u0~.s~, v0~.s~))(k,t)}",
          "design", _TOWER + "; s~ = (s1, s2) and the 1D jet are formal polynomial variables outside the tower")
def _ode1d(g):
    m = g["mechanism"]
    T = m.tower
    s1, s2 = Jet.var(T, "s1"), Jet.var(T, "s2")
    (p1, p2), (q1, q2) = m.reference_lattice
    sigma = (s1 * p1 + s2 * p2, s1 * q1 + s2 * q2)
    gamma_eq, msys = gen_pde_jets(g)
    amap = ansatz_map(T, sigma)
    gamma_ode, mode = ode_jets(g, sigma)
    items = jet_items("Gamma equation under the ansatz = ODE", gamma_eq.substitute(amap), gamma_ode)
    for i in range(2):
        items += jet_items(f"(M system)_{i + 1} under the ansatz = -(ODE)_{i + 1}", msys[i].substitute(amap),
                           -mode[i])
    return Residuals(items)


def _orthogonal_sigma(m):
    """sigma = (u0~.s~, v0~.s~) for s~ = v0~^r = v0~/|v0~|^2 (= lambda_v(0)^-1 e2~)."""
    (p1, p2), (q1, q2) = m.reference_lattice
    if not (p2.is_zero() and q1.is_zero()):
        raise NotApplicable("reference lattice is not u0~ || e1~, v0~ || e2~")
    nv = q1 * q1 + q2 * q2
    return ((p1 * q1 + p2 * q2) / nv, (q1 * q1 + q2 * q2) / nv)


def printed_orthogonal_odes(m):
    """The three reduced ODEs of Appendix C (s~ = v0~^r) as residual Jets (lhs - rhs), as printed."""
    T = m.tower
    lu, lv, dlu, dlv = orthogonal_lambdas(m)
    th1, th2, k, t, k1, t1 = _jets(T, ODE_VARS)
    phi = dlu / lv  # d/ds[phi theta'] = phi theta'' + phi' theta'^2
    first = th2 * phi + th1 * th1 * phi.d_dtheta() - (t * t + k * k * (lu * lv * dlu * dlv)) * (lu * lv)
    lul = lu * dlu
    c_kappa = -2 * dlv / lv - lul.d_dtheta() / lul
    c_tau = -2 * dlu / lu
    kappa_eq = k1 - th1 * k * c_kappa
    tau_eq = t1 - th1 * t * c_tau
    return first, kappa_eq, tau_eq, (c_kappa, c_tau)


@identity("ode-orthogonal", "eq:orthogonalForSolving, eq:theODEForExamples, eq:tauKappaAnalytical, eq:finalODE",
          "u = lambda_u e1, v = lambda_v e2, s~ = v0~^r: the general 1D form (graph Gamma, Lambda, M) equals the "
          "printed reduced ODEs (first: general = -printed; (kappa', tau') equations: general = M_v0 printed); "
          "kappa = c_k/(lambda_u lambda_v^2 lambda_u'), tau = c_t/lambda_u^2 solve the kappa', tau' equations; "
          "substituting them gives eq:finalODE", "design", _TOWER + "; 1D jet as formal variables; only for "
                                                                    "u = lambda_u e1, v = lambda_v e2 designs")
def _ode_orth(g):
    m = g["mechanism"]
    T = m.tower
    sigma = _orthogonal_sigma(m)
    gamma_ode, mode = ode_jets(g, sigma)
    first, kappa_eq, tau_eq, (c_kappa, c_tau) = printed_orthogonal_odes(m)
    items = jet_items("general 1D Gamma ODE = -(printed first ODE)", gamma_ode, -first)
    Mv = g["M_v0"]
    printed = [kappa_eq, tau_eq]
    for i in range(2):
        rhs = sum((printed[j] * Mv[i][j] for j in range(2)), Jet(T))
        items += jet_items(f"general (M ODE)_{i + 1} = (M_v0 printed)_{i + 1}", mode[i], rhs)
    # eq:tauKappaAnalytical: F(theta(s)) solves F' = theta' c F  <=>  dF/dtheta = c F
    lu, lv, dlu, dlv = orthogonal_lambdas(m)
    Fk = (lu * lv * lv * dlu).inverse()
    Ft = (lu * lu).inverse()
    items.append(("d/dtheta [1/(lu lv^2 lu')] = c_kappa /(lu lv^2 lu')", Fk.d_dtheta(), c_kappa * Fk))
    items.append(("d/dtheta [1/lu^2] = c_tau/lu^2", Ft.d_dtheta(), c_tau * Ft))
    # eq:finalODE: lu lv [tau^2 + kappa^2 lu lv lu' lv'] with kappa = c_k Fk, tau = c_t Ft
    items.append(("finalODE: coefficient of c_tau^2", lu * lv * Ft * Ft, lv / (lu * lu * lu)))
    items.append(("finalODE: coefficient of c_kappa^2", lu * lv * Fk * Fk * (lu * lv * dlu * dlv),
                  dlv / (lv * lv * dlu)))
    return Residuals(items)


# -----------------------------------------------------------------------------------
# Structural forms (generic symbols; true for every design)
# -----------------------------------------------------------------------------------
def _sym_jet_functions(order=3):
    """Symbols f_j = d^j f/dtheta^j at theta(x0) for f = u1, u2, v1, v2 (u, v planar)."""
    return {f: sp.symbols(f"{f}_0:{order + 1}", real=True) for f in ("u1", "u2", "v1", "v2")}


class SymJet:
    """Structural jets: total directional derivatives of SymPy expressions in jet symbols."""

    def __init__(self, order=3):
        self.F = F = _sym_jet_functions(order)
        names = "k t g1 g2 ku kv tu tv huu huv hvv"
        (self.k, self.t, self.g1, self.g2, self.ku, self.kv, self.tu, self.tv, self.huu, self.huv,
         self.hvv) = sp.symbols(names, real=True)
        self.u = [F["u1"][0], F["u2"][0], 0]
        self.v = [F["v1"][0], F["v2"][0], 0]
        self.du = [F["u1"][1], F["u2"][1], 0]
        self.dv = [F["v1"][1], F["v2"][1], 0]
        self.A = self.u[0] * self.v[1] - self.u[1] * self.v[0]
        self.order = order

    def dtheta(self, expr):
        """d/dtheta of an expression in the lattice jets."""
        out = 0
        for js in self.F.values():
            for j in range(self.order):
                out += sp.diff(expr, js[j]) * js[j + 1]
        return out

    def D(self, expr, direction):
        rate, rules = ((self.g1, {self.k: self.ku, self.t: self.tu, self.g1: self.huu, self.g2: self.huv})
                       if direction == "u" else
                       (self.g2, {self.k: self.kv, self.t: self.tv, self.g1: self.huv, self.g2: self.hvv}))
        out = self.dtheta(expr) * rate
        for x, dx in rules.items():
            out += sp.diff(expr, x) * dx
        return out

    def omega(self, kappa=None, tau=None, g=None):
        k = self.k if kappa is None else kappa
        t = self.t if tau is None else tau
        g1, g2 = (self.g1, self.g2) if g is None else g
        u, v, du, dv, A = self.u, self.v, self.du, self.dv, self.A
        a, b = sym_dot(du, u), sym_dot(dv, v)
        cu = (g1 * sym_dot(u, dv) - g2 * a) / A
        cv = (g1 * b - g2 * sym_dot(v, du)) / A
        wu = [t * u[i] + k * a * v[i] for i in range(3)]
        wv = [k * b * u[i] - t * v[i] for i in range(3)]
        wu[2] += cu
        wv[2] += cv
        return wu, wv

    def symbols(self):
        out = [s for js in self.F.values() for s in js]
        return tuple(out) + (self.k, self.t, self.g1, self.g2, self.ku, self.kv, self.tu, self.tv, self.huu,
                             self.huv, self.hvv)


def _c(expr):
    """cancel: an exact normal form p/q of a rational function (no simplify)."""
    return sp.cancel(expr)


def sym_dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def sym_cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def printed_gen_pde(J):
    """eq:GenPDESurf typed from the paper in generic symbols (M12's stray comma dropped)."""
    u, v, du, dv, A = J.u, J.v, J.du, J.dv, J.A
    a, b = sym_dot(du, u), sym_dot(dv, v)
    Gam = [[sym_dot(u, dv) / A, -a / A], [b / A, -sym_dot(v, du) / A]]
    Lam = [[-A * a * b, 0], [0, -A]]
    Mu = [[b * u[0], -v[0]], [b * u[1], -v[1]]]
    Mv = [[a * v[0], u[0]], [a * v[1], u[1]]]
    dMu = [[J.dtheta(x) for x in row] for row in Mu]
    dMv = [[J.dtheta(x) for x in row] for row in Mv]
    gvec = [J.g1, J.g2]
    Gg = [Gam[i][0] * gvec[0] + Gam[i][1] * gvec[1] for i in range(2)]  # e_i.Gamma g
    g1, g2 = gvec
    M = [[-Gg[0] * b * u[1] + Gg[1] * a * v[1] + g1 * dMu[0][0] - g2 * dMv[0][0],
          Gg[0] * v[1] + Gg[1] * u[1] + g1 * dMu[0][1] - g2 * dMv[0][1]],
         [Gg[0] * b * u[0] - Gg[1] * a * v[0] + g1 * dMu[1][0] - g2 * dMv[1][0],
          -Gg[0] * v[0] - Gg[1] * u[0] + g1 * dMu[1][1] - g2 * dMv[1][1]]]
    x = [J.k, J.t]
    gamma_eq = J.D(Gg[0], "v") - J.D(Gg[1], "u") - sum(x[i] * Lam[i][j] * x[j] for i in range(2) for j in range(2))
    msys = [sum(Mu[i][j] * J.D(x[j], "u") - Mv[i][j] * J.D(x[j], "v") + M[i][j] * x[j] for j in range(2))
            for i in range(2)]
    return gamma_eq, msys, dict(Gamma=Gam, Lambda=Lam, M_u0=Mu, M_v0=Mv, M=M)


def _cached(build):
    """Structural builders are deterministic and slow-ish: build once per process."""
    import functools

    return functools.lru_cache(maxsize=None)(build)


def _sample_lattice(sym):
    return (0.5, 2.0) if str(sym).endswith("_0") else (-2.0, 2.0)


@identity("surface-theory-pde-generic", "eq:SurfaceTheory, eq:GenPDESurf, eq:omegaParamsSolveAlg",
          "for any planar u(theta), v(theta) with A = e3.(u x v) != 0: substituting eq:omegaParamsSolveAlg into "
          "d_v0 omega_u0 - d_u0 omega_v0 = omega_u0 x omega_v0 gives e3: the Gamma equation, in-plane: minus "
          "the M system, with Gamma, Lambda, M_u0, M_v0, M(theta, g) exactly as printed (M12 without the comma)",
          "structural", "generic jet symbols (u_i, v_i and 3 theta-derivatives; kappa, tau, nabla_0 theta and "
                        "their derivatives), total derivatives by the chain rule; cancel")
@_cached
def _pde_generic():
    J = SymJet()
    wu, wv = J.omega()
    wxw = sym_cross(wu, wv)
    comp = [J.D(wu[i], "v") - J.D(wv[i], "u") - wxw[i] for i in range(3)]
    gamma_eq, msys, _ = printed_gen_pde(J)
    items = [("e3 compatibility = Gamma equation", comp[2], gamma_eq),
             ("e1 compatibility = -(M system)_1", comp[0], -msys[0]),
             ("e2 compatibility = -(M system)_2", comp[1], -msys[1])]
    return Residuals(items, symbols=J.symbols(), sample_domain=_sample_lattice)


@identity("surface-theory-algebraic-generic", "eq:SurfaceTheory, eq:algConstraints, eq:omegaParamsSolveAlg",
          "for any planar u, v (A != 0): omega_u0 x v + d_u0 theta v' = omega_v0 x u + d_v0 theta u' identically, "
          "and omega_u0.v' - omega_v0.u' = tau (u.v)' (= 0 since u.v = u0.v0 is constant)", "structural",
          "generic symbols; cancel")
@_cached
def _alg_generic():
    J = SymJet(order=1)
    wu, wv = J.omega()
    lhs = [x + J.g1 * y for x, y in zip(sym_cross(wu, J.v), J.dv)]
    rhs = [x + J.g2 * y for x, y in zip(sym_cross(wv, J.u), J.du)]
    items = [("omega_u0.v' - omega_v0.u' = tau (u.v)'", sym_dot(wu, J.dv) - sym_dot(wv, J.du),
              J.t * J.dtheta(sym_dot(J.u, J.v)))]
    items += [(f"(omega_u0 x v + d_u0 theta v')_{i + 1}", lhs[i], rhs[i]) for i in range(3)]
    return Residuals(items, symbols=J.symbols(), sample_domain=_sample_lattice)


def sym_fundamental_forms(J, wu, wv, r=CAYLEY):
    """Structural I, II (Cartesian) with generic reference lattice p = u0~, q = v0~.

    Entries are kept as (expanded polynomial)/(A0^k): [u0~ v0~]^-1 = adj/A0."""
    p1, p2, q1, q2 = sp.symbols("p1 p2 q1 q2", real=True)
    R = cayley_rotation(r)
    U0 = sp.Matrix([[p1, q1], [p2, q2]])
    A0 = U0.det()
    adj = U0.adjugate()
    UV = sp.Matrix([[J.u[0], J.v[0]], [J.u[1], J.v[1]], [0, 0]])
    ex = lambda M: M.applyfunc(sp.expand)
    gy = ex(R * UV * adj)  # grad y = R A_eff = gy/A0
    c = ex(gy[:, 0].cross(gy[:, 1]))  # d1 y x d2 y = c/A0^2
    e3 = sp.Matrix([0, 0, 1])
    dn = ex(sp.Matrix.hstack(R * sp.Matrix(wu).cross(e3), R * sp.Matrix(wv).cross(e3)) * adj)  # grad n = dn/A0
    II = ex(-gy.T * dn) / A0 ** 2
    I = ex(gy.T * gy) / A0 ** 2
    n = c / (A0 * J.A)  # c/A0^2 divided by |c/A0^2| = A/A0 (A, A0 > 0)
    return dict(I=I, II=II, n=n, c=c / A0 ** 2, R=R, Ae=UV * adj / A0, p=sp.Matrix([p1, p2]),
                q=sp.Matrix([q1, q2]), A0=A0, syms=(p1, p2, q1, q2))


@identity("bending-twisting-modes-generic", "eq:bendingTwistingModes, eq:theFunds",
          "for any planar u, v and reference lattice u0~, v0~ (A, A0 > 0): II = -(grad y)^T grad n gives "
          "u0~.II u0~ = -u.(omega_u0 x e3) = -A (u'.u) kappa, v0~.II v0~ = -v.(omega_v0 x e3) = A (v'.v) kappa, "
          "u0~.II v0~ = -u.(omega_v0 x e3) = v0~.II u0~ = -v.(omega_u0 x e3) = A tau; n = R e3",
          "structural", "generic symbols, R an exact rational rotation; cancel",
          erratum="eq:bendingTwistingModes",
          printed=_cached(lambda: _btm_generic(+1)))
@_cached
def _btm_generic_proved():
    return _btm_generic(-1)


def _btm_generic(sign):
    J = SymJet(order=1)
    wu, wv = J.omega()
    FF = sym_fundamental_forms(J, wu, wv)
    II, p, q = FF["II"], FF["p"], FF["q"]
    e3 = [0, 0, 1]
    a, b = sym_dot(J.du, J.u), sym_dot(J.dv, J.v)
    f = lambda x, y: _c((x.T * II * y)[0])
    items = [
        ("u0~.II u0~ = middle", f(p, p), sign * sym_dot(J.u, sym_cross(wu, e3))),
        ("v0~.II v0~ = middle", f(q, q), sign * sym_dot(J.v, sym_cross(wv, e3))),
        ("u0~.II v0~ = middle", f(p, q), sign * sym_dot(J.u, sym_cross(wv, e3))),
        ("v0~.II u0~ = middle", f(q, p), sign * sym_dot(J.v, sym_cross(wu, e3))),
    ]
    if sign < 0:
        items += [
            ("u0~.II u0~ = -A u'.u kappa", f(p, p), -J.A * a * J.k),
            ("v0~.II v0~ = A v'.v kappa", f(q, q), J.A * b * J.k),
            ("u0~.II v0~ = A tau", f(p, q), J.A * J.t),
            ("v0~.II u0~ = A tau", f(q, p), J.A * J.t),
        ]
        Re3 = FF["R"][:, 2]
        items += [(f"n_{i + 1} = (R e3)_{i + 1}", FF["n"][i], Re3[i]) for i in range(3)]
        items.append(("|d1 y x d2 y|^2 = (A/A0)^2", FF["c"].dot(FF["c"]), (J.A / FF["A0"]) ** 2))
        AtA = FF["Ae"].T * FF["Ae"]
        items += [(f"I_{i + 1}{j + 1} = (A_eff^T A_eff)_{i + 1}{j + 1}", FF["I"][i, j], AtA[i, j])
                  for i in range(2) for j in range(2)]
    return Residuals(items, symbols=J.symbols() + FF["syms"], sample_domain=_sample_lattice)


@identity("gauss-curvature-generic", "eq:signGC, eq:curvaturesToStrains, eq:importantImplication",
          "for any planar u, v: K = det II/det I = -(u'.u)(v'.v) kappa^2 - tau^2; (v'.v) u0~.II u0~ = "
          "-(u'.u) v0~.II v0~; kappa_u0 = nu kappa_v0 with nu = -(|v|^2/|u|^2)(u'.u)/(v'.v)",
          "structural", "generic symbols; cancel")
@_cached
def _gauss_generic():
    J = SymJet(order=1)
    wu, wv = J.omega()
    FF = sym_fundamental_forms(J, wu, wv)
    II, I, p, q = FF["II"], FF["I"], FF["p"], FF["q"]
    a, b = sym_dot(J.du, J.u), sym_dot(J.dv, J.v)
    f = lambda F, x, y: _c((x.T * F * y)[0])
    nu = -(sym_dot(J.v, J.v) / sym_dot(J.u, J.u)) * a / b
    items = [("det II/det I = -(u'.u)(v'.v) k^2 - t^2", _c(II.det()) / _c(I.det()), -a * b * J.k ** 2 - J.t ** 2),
             ("(v'.v) u0~.II u0~ = -(u'.u) v0~.II v0~", b * f(II, p, p), -a * f(II, q, q)),
             ("kappa_u0 = nu kappa_v0", f(II, p, p) / f(I, p, p), nu * f(II, q, q) / f(I, q, q))]
    return Residuals(items, symbols=J.symbols() + FF["syms"], sample_domain=_sample_lattice)


@identity("sign-gauss-curvature-generic", "eq:signGC, eq:orthogonalForSolving",
          "u = lambda_u e1, v = lambda_v e2 (any such design, generic lambda's > 0 and derivatives, any "
          "orthogonal reference lattice): det II/det I = -lambda_u' lambda_v' lambda_u lambda_v kappa^2 - tau^2",
          "structural", "generic symbols; cancel")
@_cached
def _sign_gc_generic():
    J = SymJet(order=1)
    lu, lv, dlu, dlv = J.F["u1"][0], J.F["v2"][0], J.F["u1"][1], J.F["v2"][1]
    sub = {J.F["u2"][0]: 0, J.F["u2"][1]: 0, J.F["v1"][0]: 0, J.F["v1"][1]: 0}
    wu, wv = J.omega()
    FF = sym_fundamental_forms(J, wu, wv)
    K = (_c(FF["II"].det()) / _c(FF["I"].det())).subs(sub)
    items = [("K = -lu' lv' lu lv k^2 - t^2", K, -dlu * dlv * lu * lv * J.k ** 2 - J.t ** 2)]
    syms = (lu, lv, dlu, dlv, J.k, J.t, J.g1, J.g2) + FF["syms"]
    return Residuals(items, symbols=syms, sample_domain=_sample_lattice)


@identity("gamma-equation-gauss-generic", "eq:GenPDESurf, eq:firstFund",
          "for any planar u(theta), v(theta) with u.v constant: A K_Brioschi(E = |u|^2, F = u.v, G = |v|^2) = "
          "nabla_0^perp.[Gamma nabla_0 theta] (Gamma as printed), identically in the jet of theta",
          "structural", "generic jet symbols; u.v constant imposed as F = u0.v0 (a symbol), (u.v)' = 0 "
                        "eliminating v2'; cancel")
@_cached
def _gamma_gauss_generic():
    J = SymJet()
    c = sp.Symbol("c_uv", real=True)
    E, G = sym_dot(J.u, J.u), sym_dot(J.v, J.v)
    num = brioschi_numerator(E, c, G, lambda P: J.D(P, "u"), lambda P: J.D(P, "v"), 0)
    # u.v = c constant: its theta-derivatives vanish; use them to eliminate v2', v2''
    uv = sym_dot(J.u, J.v)
    d1 = J.dtheta(uv)
    d2 = J.dtheta(d1)
    v2 = J.F["v2"]
    s1 = sp.solve(d1, v2[1])[0]
    s2 = sp.solve(d2.subs(v2[1], s1), v2[2])[0]
    sub = {v2[2]: s2, v2[1]: s1}
    _, _, parts = printed_gen_pde(J)
    Gam = parts["Gamma"]
    Gg = [Gam[i][0] * J.g1 + Gam[i][1] * J.g2 for i in range(2)]
    div = J.D(Gg[0], "v") - J.D(Gg[1], "u")
    lhs = _c(num.subs(sub) / (E * G - c ** 2) ** 2 * J.A).subs(c, uv)
    items = [("A K (Brioschi) = nabla_0^perp.[Gamma nabla_0 theta]", _c(lhs.subs(sub)), _c(div.subs(sub)))]
    return Residuals(items, symbols=J.symbols(), sample_domain=_sample_lattice)
