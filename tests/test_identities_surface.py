"""Surface-theory identities (Sec. 5.1, eq:signGC, Appendix C): origami_sym/identities/sec5_surface.py,
appendix_c.py and sec5_surface_generic.py.

* every identity is proved in the exact and the sampled tier (Miura, Eggbox, the generic
  u.v != 0 design; structural ones once);
* every perturbed identity (runner.perturbed) is reported false by every tier;
* the erratum eq:bendingTwistingModes: printed middle expressions false, corrected true;
* M(theta, g) of eq:GenPDESurf: the coefficients derived from the compatibility condition
  equal graph.py's (printed) M, and every single-entry change of M is detected;
* an end-to-end numerical check of Appendix C that does not use the tower: the paper's
  closed-form Miura/Eggbox lattices (eq:ExamplesBravParam), eq:finalODE integrated by
  scipy, eq:tauKappaAnalytical, and the ORIGINAL eq:SurfaceTheory compatibility condition
  evaluated along the solution.
"""

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from origami_sym.algebra.evaluate import TowerPoint
from origami_sym.identities import sec5_surface as S
from origami_sym.identities import sec5_surface_generic as SG
from origami_sym.identities import verify
from origami_sym.identities.registry import IDENTITIES
from origami_sym.identities.runner import perturbed, selected

DESIGN_KEYS = ["bending-twisting-modes", "curvatures-to-strains", "final-omega-param", "gauss-curvature",
               "surface-theory-algebraic", "surface-theory-pde", "gamma-equation-gauss", "ode-1d-reduction"]
ORTHOGONAL_KEYS = ["sign-gauss-curvature", "ode-orthogonal"]  # u = lambda_u e1, v = lambda_v e2 only
STRUCTURAL_KEYS = ["surface-theory-pde-generic", "surface-theory-algebraic-generic",
                   "bending-twisting-modes-generic", "gauss-curvature-generic", "sign-gauss-curvature-generic",
                   "gamma-equation-gauss-generic"]


def _keys_for(name):
    return DESIGN_KEYS + (ORTHOGONAL_KEYS if name in ("miura", "eggbox") else [])


@pytest.fixture(scope="module")
def designs(paper_miura, paper_eggbox, generic):
    return {"miura": paper_miura, "eggbox": paper_eggbox, "generic": generic}


def test_all_surface_identities_are_listed():
    selected()  # loads the modules
    modules = {S.__name__, SG.__name__, "origami_sym.identities.appendix_c"}
    mine = {k for k, v in IDENTITIES.items() if v.build.__module__ in modules}
    assert mine == set(DESIGN_KEYS + ORTHOGONAL_KEYS + STRUCTURAL_KEYS)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["miura", "eggbox", "generic"])
def test_design_identities_proved_in_both_tiers(designs, name):
    keys = _keys_for(name)
    results = verify(designs[name], tier="all", keys=keys)
    assert {(r.key, r.tier) for r in results} == {(k, t) for k in keys for t in ("exact", "sampled")}
    bad = [(r.key, r.tier, r.detail) for r in results if r.status != "proved"]
    assert not bad


def test_structural_identities_proved_in_both_tiers():
    results = verify(None, tier="all", keys=STRUCTURAL_KEYS)
    assert len(results) == 2 * len(STRUCTURAL_KEYS)
    bad = [(r.key, r.tier, r.detail) for r in results if r.status != "proved"]
    assert not bad


def test_orthogonal_identities_refuse_a_non_orthogonal_design(designs):
    results = verify(designs["generic"], tier="exact", keys=ORTHOGONAL_KEYS)
    assert results and all(r.status == "n/a" and "lattice" in r.detail for r in results)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["miura", "eggbox", "generic"])
def test_perturbed_design_identities_are_false_in_every_tier(designs, name):
    idents = [perturbed(IDENTITIES[k]) for k in _keys_for(name)]
    results = verify(designs[name], tier="all", identities=idents)
    assert len(results) == 2 * len(idents)
    assert all(r.status == "false" for r in results), [(r.key, r.tier, r.status, r.detail) for r in results
                                                        if r.status != "false"]


def test_perturbed_structural_identities_are_false_in_every_tier():
    idents = [perturbed(IDENTITIES[k]) for k in STRUCTURAL_KEYS]
    results = verify(None, tier="all", identities=idents)
    assert len(results) == 2 * len(idents)
    assert all(r.status == "false" for r in results), [(r.key, r.tier, r.detail) for r in results]


# erratum eq:bendingTwistingModes ----------------------------------------------------
@pytest.mark.parametrize("name", ["miura", "eggbox", "generic"])
def test_bending_twisting_printed_middle_is_false_corrected_true(designs, name):
    keys = ["bending-twisting-modes"]
    printed = verify(designs[name], tier="all", keys=keys, use_printed=True)
    assert [r.status for r in printed] == ["false", "false"]
    assert "+middle" in printed[0].detail
    corrected = verify(designs[name], tier="all", keys=keys)
    assert [r.status for r in corrected] == ["proved", "proved"]
    assert IDENTITIES["bending-twisting-modes"].erratum == "eq:bendingTwistingModes"


def test_bending_twisting_printed_middle_is_false_structurally():
    printed = verify(None, tier="all", keys=["bending-twisting-modes-generic"], use_printed=True)
    assert [r.status for r in printed] == ["false", "false"]


def test_printed_middle_is_exactly_minus_the_derived_one(designs, graph_for):
    """Not just 'different': u.(omega_u0 x e3) = +A (u'.u) kappa, the negative of II(u0~, u0~)."""
    g = graph_for(designs["generic"])
    m = g["mechanism"]
    T = m.tower
    F, wu, _ = S._forms_for(m, (T.one(), T.const(2), T.const(3), T.const(-1)))  # kappa=1, tau=2, g=(3,-1)
    e3 = [T.zero(), T.zero(), T.one()]
    from origami_sym.kinematics.exact import cross, dot

    assert (F.II_ab(F.u0, F.u0) + dot(m.u, cross(wu, e3))).is_zero()
    assert not (F.II_ab(F.u0, F.u0) - dot(m.u, cross(wu, e3))).is_zero()
    assert (F.II_ab(F.u0, F.v0) - 2 * g["A"]).is_zero()  # = A tau


# M(theta, g) -------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["miura", "eggbox", "generic"])
def test_M_derived_from_compatibility_equals_graph_M(designs, name, graph_for):
    g = graph_for(designs[name])
    Md, Mg = S.derived_M(g["mechanism"]), g["M"]
    assert all((Md[k][i][j] - Mg[k][i][j]).is_zero() for k in range(2) for i in range(2) for j in range(2))


@pytest.mark.parametrize("name", ["eggbox", "generic"])
def test_every_single_entry_change_of_M_is_detected(designs, name, graph_for):
    g = graph_for(designs[name])
    m = g["mechanism"]
    M = g["M"]
    for k, i, j in [(k, i, j) for k in range(2) for i in range(2) for j in range(2)]:
        bad = [[[M[a][b][c] for c in range(2)] for b in range(2)] for a in range(2)]
        bad[k][i][j] = bad[k][i][j] + m.u[0]  # u.e1 never vanishes
        assert any(not (lhs - rhs).is_zero() for _, lhs, rhs in S._pde_items(g, M=bad)), (k, i, j)


def test_plausible_misprints_of_M_are_false(designs, graph_for):
    """Swapping the Gamma terms of M12 and M21, or flipping the sign of [e1.Gamma g](v.e2) in M12, breaks the
    identity. (Terms with u.e2 vanish in the gauge u || e1 of the exact mechanism; the structural
    identity surface-theory-pde-generic, with generic u, pins those.)"""
    g = graph_for(designs["generic"])
    m, G, d = g["mechanism"], g["Gamma"], g["lattice_dots"]
    u, v = m.u, m.v
    M = g["M"]
    for variant in ("flip", "swap"):
        bad = [[[M[a][b][c] for c in range(2)] for b in range(2)] for a in range(2)]
        for k in range(2):
            G1, G2 = G[0][k], G[1][k]
            if variant == "flip":  # M12: + [e1.Gamma g](v.e2) -> - [e1.Gamma g](v.e2)
                bad[k][0][1] = M[k][0][1] - 2 * G1 * v[1]
            else:  # exchange the Gamma parts of M12 and M21
                t12 = G1 * v[1] + G2 * u[1]
                t21 = G1 * d["vv"] * u[0] - G2 * d["uu"] * v[0]
                bad[k][0][1] = M[k][0][1] - t12 + t21
                bad[k][1][0] = M[k][1][0] - t21 + t12
        assert any(not (lhs - rhs).is_zero() for _, lhs, rhs in S._pde_items(g, M=bad)), variant


def test_structural_M_system_coefficients_are_derived_not_assumed():
    """Extract M_u0, M_v0, M from the in-plane compatibility residual (generic symbols) and
    compare with the printed formulas entry by entry."""
    J = SG.SymJet()
    wu, wv = J.omega()
    wxw = SG.sym_cross(wu, wv)
    comp = [sp.expand(J.D(wu[i], "v") - J.D(wv[i], "u") - wxw[i]) for i in range(2)]
    _, _, printed = SG.printed_gen_pde(J)
    x, dux, dvx = (J.k, J.t), (J.ku, J.tu), (J.kv, J.tv)
    for i in range(2):
        for j in range(2):
            assert sp.cancel(-comp[i].coeff(dux[j]) - printed["M_u0"][i][j]) == 0
            assert sp.cancel(comp[i].coeff(dvx[j]) - printed["M_v0"][i][j]) == 0
            Mij = -sum(comp[i].coeff(gk).coeff(x[j]) * gk for gk in (J.g1, J.g2))
            assert sp.cancel(Mij - printed["M"][i][j]) == 0


# erratum eq:1d-ansatz-def (s~ in R^3 -> R^2) ---------------------------------------------
def test_one_d_ansatz_needs_s_in_R2():
    x = sp.Matrix(sp.symbols("x1 x2"))
    with pytest.raises(sp.ShapeError):
        x.dot(sp.Matrix(sp.symbols("s1 s2 s3")))  # printed: s~ in R^3 - x.s~ is undefined for x in R^2
    assert IDENTITIES["ode-1d-reduction"].statement.count("s~ in R^2") == 1


# eq:dichotomy and eq:signGC (numeric tier, labelled) -------------------------------------
@pytest.mark.parametrize("name, sign", [("miura", 1), ("eggbox", -1)])
def test_dichotomy_sign_of_lambda_primes_numeric(designs, name, sign, graph_for):
    """eq:dichotomy at 25 points of the interval (numeric, 50 digits): Miura lambda_u' lambda_v' > 0,
    Eggbox < 0; so by the proved sign-gauss-curvature pure bending has K < 0 (Miura) / K > 0 (Eggbox)."""
    import mpmath

    from origami_sym.kinematics.interval import mechanism_interval

    g = graph_for(designs[name])
    m = g["mechanism"]
    lu, lv, dlu, dlv = S.orthogonal_lambdas(m)
    iv = mechanism_interval(designs[name])
    lo, hi = float(iv.theta_minus), float(iv.theta_plus)
    with mpmath.workdps(50):
        for th in np.linspace(lo, hi, 27)[1:-1]:
            val = TowerPoint(m.tower, mpmath.tan(mpmath.mpf(th) / 2))(dlu * dlv * lu * lv)
            assert sign * val > 0, (name, th)


# Appendix C end to end, without the tower -----------------------------------------------------
def _paper_lattice(name):
    th = sp.Symbol("theta")
    if name == "miura":
        lu = sp.sqrt(3) * sp.cos((th + sp.pi / 6) / 2)
        lv = 2 * sp.sqrt(2) / sp.sqrt(5 - 3 * sp.cos(th + sp.pi / 6))
    else:
        lu = 2 * sp.sin((th + sp.acos(1 - sp.cos(th))) / 2)
        lv = lu.subs(th, -th)
    return [sp.lambdify(th, e, "numpy") for e in (lu, sp.diff(lu, th), lv, sp.diff(lv, th))]


@pytest.mark.parametrize("name, theta0", [("miura", 0.3), ("eggbox", 0.2)])
def test_appendix_c_solution_solves_the_original_surface_theory(name, theta0):
    """Integrate eq:finalODE (c_k = 0.3, c_t = 0.2), build kappa, tau by eq:tauKappaAnalytical and
    omega_u0, omega_v0 by eq:omegaParamsSolveAlg (s~ = v0~^r: d_u0 = 0, d_v0 = d/ds); check
    d_v0 omega_u0 - d_u0 omega_v0 = omega_u0 x omega_v0 and the two algebraic constraints of
    eq:SurfaceTheory along the solution (independent of the tower and of eq:GenPDESurf)."""
    Lu, dLu, Lv, dLv = _paper_lattice(name)
    ck, ct = 0.3, 0.2

    def rhs(s, y):
        th, p = y  # p = (lu'/lv) theta'
        f = dLu(th) / Lv(th)
        return [p / f, ct**2 * Lv(th) / Lu(th) ** 3 + ck**2 * dLv(th) / (Lv(th) ** 2 * dLu(th))]

    sol = solve_ivp(rhs, (0, 0.3), [theta0, 0.1 * dLu(theta0) / Lv(theta0)], method="DOP853", rtol=1e-12,
                    atol=1e-13, dense_output=True)
    assert sol.success

    def fields(s, tau_power=2):
        th, p = sol.sol(s)
        thp = p * Lv(th) / dLu(th)
        lu, lv, dlu, dlv = Lu(th), Lv(th), dLu(th), dLv(th)
        kappa = ck / (lu * lv**2 * dlu)
        tau = ct / lu**tau_power
        u, v = np.array([lu, 0, 0]), np.array([0, lv, 0])
        du, dv = np.array([dlu, 0, 0]), np.array([0, dlv, 0])
        A = lu * lv
        g1, g2 = 0.0, thp
        wu = tau * u + kappa * (du @ u) * v + np.array([0, 0, (g1 * (u @ dv) - g2 * (u @ du)) / A])
        wv = kappa * (dv @ v) * u - tau * v + np.array([0, 0, (g1 * (v @ dv) - g2 * (v @ du)) / A])
        return wu, wv, (u, v, du, dv, g1, g2)

    h = 1e-4
    for s in (0.05, 0.15, 0.25):
        wu, wv, (u, v, du, dv, g1, g2) = fields(s)
        d_wu = (fields(s + h)[0] - fields(s - h)[0]) / (2 * h)  # d_v0 omega_u0 (d_u0 omega_v0 = 0)
        assert np.allclose(d_wu, np.cross(wu, wv), atol=1e-7, rtol=0), (s, d_wu, np.cross(wu, wv))
        assert abs(wu @ dv - wv @ du) < 1e-12
        assert np.allclose(np.cross(wu, v) + g1 * dv, np.cross(wv, u) + g2 * du, atol=1e-12)
    # and a wrong closed form (tau ~ 1/lambda_u instead of 1/lambda_u^2) is caught by the same check
    wu, wv, _ = fields(0.15, tau_power=1)
    d_wu = (fields(0.15 + h, tau_power=1)[0] - fields(0.15 - h, tau_power=1)[0]) / (2 * h)
    assert not np.allclose(d_wu, np.cross(wu, wv), atol=1e-5)
