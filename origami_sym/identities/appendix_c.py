"""Identities of Appendix C: the 1D reduction of the surface theory.

* eq:theODEForExamples: with theta, kappa, tau functions of s = x.s~ (s~ in R^2), the
  PDE system eq:GenPDESurf becomes the ODE system, checked identically in the 1D jet
  (formal variables outside the tower, :class:`origami_sym.algebra.jets.Jet`).
* For u.v = 0 designs (u = lambda_u e1, v = lambda_v e2) the reduced ODEs as printed,
  eq:tauKappaAnalytical and eq:finalODE, checked against the general 1D form built
  from the graph's Gamma, Lambda, M.
"""

from __future__ import annotations

from origami_sym.algebra.jets import Jet, jet_items, jet_vars
from origami_sym.identities.common import TOWER as _TOWER
from origami_sym.identities.registry import NotApplicable, Residuals, identity
from origami_sym.identities.sec5_surface import gen_pde_jets, orthogonal_lambdas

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
    th1, th2, k, t, k1, t1 = jet_vars(T, ODE_VARS)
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
    th1, th2, k, t, k1, t1 = jet_vars(T, ODE_VARS)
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
