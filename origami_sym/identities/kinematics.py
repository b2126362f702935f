"""Identities of the mechanism kinematics (Sec. 2.1, Sec. 3.1, Appendix A)."""

from __future__ import annotations

import sympy as sp

from origami_sym.identities.registry import Residuals, identity
from origami_sym.kinematics.exact import cross, dot

_TOWER = "canonical form in the quadratic tower Q(s)[r_1..r_n], s = tan(theta/2)"
ADJACENT = ((1, 2), (2, 3), (3, 4), (4, 1))


def _m(g):
    return g["mechanism"]


@identity("crease-lengths", "eq:compatCreasesZero", "|t_i(theta)|^2 = |t_i^r|^2, i = 1..4", "design", _TOWER)
def _lengths(g):
    m = _m(g)
    return Residuals([(f"|t{i + 1}|^2", dot(m.t[i], m.t[i]), dot(m.t_r[i], m.t_r[i])) for i in range(4)])


@identity("sector-angles", "eq:compatCreasesZero", "t_i(theta).t_j(theta) = t_i^r.t_j^r, ij = 12, 23, 34, 41",
          "design", _TOWER)
def _angles(g):
    m = _m(g)
    return Residuals([(f"t{i}.t{j}", dot(m.t[i - 1], m.t[j - 1]), dot(m.t_r[i - 1], m.t_r[j - 1]))
                      for i, j in ADJACENT])


@identity("lattice-angle", "Sec. 2.1", "u(theta).v(theta) = u0.v0", "design", _TOWER)
def _uv(g):
    m = _m(g)
    t = m.t_r
    u0 = [a - b for a, b in zip(t[0], t[2])]
    v0 = [a - b for a, b in zip(t[1], t[3])]
    return Residuals([("u.v", dot(m.u, m.v), dot(u0, v0))])


@identity("tangent-orthogonality", "eq:compatBendFirst", "t_i'(theta).t_i(theta) = 0, i = 1..4", "design", _TOWER)
def _tangent(g):
    m = _m(g)
    zero = m.tower.zero()
    return Residuals([(f"t{i + 1}'.t{i + 1}", dot(m.dt[i], m.t[i]), zero) for i in range(4)])


@identity("planarity", "eq:MechConstruct2",
          "e3.u = e3.v = 0 and e3.(u x v) = A > 0 (A the positive root of |u_d x v_d|^2)", "design", _TOWER)
def _planar(g):
    m = _m(g)
    zero = m.tower.zero()
    uv = cross(m.u, m.v)
    return Residuals([("e3.u", m.u[2], zero), ("e3.v", m.v[2], zero), ("e3.(u x v) - A", uv[2], m.A)])


@identity("planar-derivatives", "eq:TrivialLemmaBend2", "e3.u'(theta) = e3.v'(theta) = 0", "design", _TOWER)
def _planar_d(g):
    m = _m(g)
    zero = m.tower.zero()
    return Residuals([("e3.u'", m.du[2], zero), ("e3.v'", m.dv[2], zero)])


@identity("gamma-prime", "eq:gammaPrime",
          "gamma'(theta) = |t1r|/|t4r| V_234/V_123 (checked through (cos gamma)' = -sin gamma gamma', "
          "(sin gamma)' = cos gamma gamma')", "design", _TOWER)
def _gamma_prime(g):
    m = _m(g)
    gp = m.gamma_prime
    return Residuals([("(cos gamma)'", m.cos_gamma.d_dtheta(), -m.sin_gamma * gp),
                      ("(sin gamma)'", m.sin_gamma.d_dtheta(), m.cos_gamma * gp)])


@identity("signs-lemma-u", "SignsLemma", "u'(theta).u(theta) = -|t4r|^-1 t1.(t4 x t3)", "design", _TOWER)
def _signs_u(g):
    m = _m(g)
    return Residuals([("u'.u", m.u_dot_du, -m.norm_t4.inverse() * dot(m.t[0], cross(m.t[3], m.t[2])))])


@identity("signs-lemma-v", "SignsLemma, eq:gammaPrime",
          "v'(theta).v(theta) = -gamma'(theta) |t1r|^-1 t4.(t1 x t2)", "design", _TOWER)
def _signs_v(g):
    m = _m(g)
    rhs = -m.gamma_prime * m.norm_t1.inverse() * dot(m.t[3], cross(m.t[0], m.t[1]))
    return Residuals([("v'.v", m.v_dot_dv, rhs)])


@identity("shape-tensor", "eq:shapeTensor", "A_eff(theta) u0~ = u(theta), A_eff(theta) v0~ = v(theta)",
          "design", _TOWER)
def _shape(g):
    m = _m(g)
    (a, c), (b, d) = m.reference_lattice
    Ae = m.A_eff
    items = []
    for name, vec, (p, q) in (("u", m.u, (a, c)), ("v", m.v, (b, d))):
        for r in range(3):
            items.append((f"(A_eff {name}0~)_{r + 1}", Ae[r][0] * p + Ae[r][1] * q, vec[r]))
    return Residuals(items)


@identity("poisson-ratio", "eq:PoissonsRatioDesign",
          "lim_{dtheta->0} -eps_u0/eps_v0 = -(|v|^2/|u|^2)(u'.u)/(v'.v)", "structural",
          "second-order Taylor data of |u|, |v| at theta (generic symbols); cancel, then dtheta -> 0")
def _poisson():
    d = sp.Symbol("dtheta")
    U0, U1, U2, W0, W1, W2 = syms = sp.symbols("U0 U1 U2 W0 W1 W2", positive=True)
    eps_u = (U1 * d + U2 * d**2 / 2) / U0  # (|u(theta+d)| - |u(theta)|)/|u(theta)| to O(d^2)
    eps_v = (W1 * d + W2 * d**2 / 2) / W0
    limit = sp.cancel(-eps_u / eps_v).subs(d, 0)
    # u'.u = |u| |u|', v'.v = |v| |v|'
    closed = -(W0**2 / U0**2) * (U0 * U1) / (W0 * W1)
    return Residuals([("nu", limit, closed)], symbols=syms, sample_domain=lambda sym: (0.5, 2))
