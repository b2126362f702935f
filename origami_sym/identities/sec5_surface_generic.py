"""Structural forms of the surface-theory identities (Sec. 5.1): generic SymPy jets.

The statements of :mod:`origami_sym.identities.sec5_surface` that hold for every design
are proved once more in generic symbols (planar u(theta), v(theta) and their
theta-derivatives, the jet of kappa, tau, theta, a generic reference lattice) by
``cancel``; total derivatives along u0~, v0~ follow the chain rule (:class:`SymJet`).
"""

from __future__ import annotations

import functools

import sympy as sp

from origami_sym.identities.registry import Residuals, identity
from origami_sym.identities.sec5_surface import CAYLEY, brioschi_numerator, cayley_rotation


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
