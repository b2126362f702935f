"""Soft modes of the effective surface theory (issue 5): solver, reconstruction, checks, energy.

Tolerances are those of origami_sym.surface.presets.TOLERANCES (stated there and in checks.json).
Independent references: the exact derivation graph at 40 digits (coefficients, K_u0, K_v0),
finite differences of the numeric mechanism (second derivatives), the reduced route
eq:tauKappaAnalytical/eq:finalODE vs the general eq:theODEForExamples, finite differences of
the reconstructed y_eff/R_eff vs eq:bendingTwistingModes, eq:signGC, eq:curvaturesToStrains.
"""

import json

import numpy as np
import pytest
import sympy as sp

from origami_sym.designs import eggbox, miura, vectors
from origami_sym.surface.checks import TOLERANCES, run_checks
from origami_sym.surface.coefficients import Coefficients, m_matrix, m_matrix_printed
from origami_sym.surface.presets import compute_mode
from origami_sym.surface.profile_ode import SoftModeError, constants_from_initial, solve_profile, solve_profile_reduced
from origami_sym.surface.reconstruct import Domain

R = sp.Rational
N = (15, 15)


def generic_design():
    return vectors([1, R(-1, 2), 0], [R(1, 3), 1, R(1, 2)], [-1, R(-1, 2), 0], [0, -1, R(1, 2)])


@pytest.fixture(scope="module")
def designs():
    return {"Miura": miura(), "Eggbox": eggbox(), "generic": generic_design()}


# -- coefficients ------------------------------------------------------------------------------
def test_coefficients_match_exact_graph(designs):
    """Every coefficient (incl. M_u0', M_v0' = the second-derivative closed forms) vs the exact graph."""
    from origami_sym.tensors.evaluate import node_array
    from origami_sym.tensors.graph import DerivationGraph

    d = designs["generic"]
    C, G = Coefficients(d), DerivationGraph(d)
    th = np.array([-0.3, 0.2, 1.1])
    c = C.evaluate(th)
    for name in ("Gamma", "Lambda", "M_u0", "M_v0", "dM_u0", "dM_v0", "K_u0", "K_v0", "B"):
        ref = node_array(G, name, th)
        assert np.max(np.abs(ref - getattr(c, name))) <= 1e-12 * max(1, np.max(np.abs(ref))), name
    Mref = node_array(G, "M", th)  # the printed M as transcribed in graph.py
    for k in range(2):
        e = np.eye(2)[k]
        assert np.max(np.abs(Mref[:, k] - m_matrix(c, e))) < 1e-12
        assert np.max(np.abs(m_matrix_printed(c, e) - m_matrix(c, e))) < 1e-13


def test_second_derivatives_against_finite_differences(designs):
    for d in designs.values():
        C = Coefficients(d)
        th, h = np.array([0.1, 0.3]), 1e-4
        cp, cm, c0 = C.evaluate(th + h), C.evaluate(th - h), C.evaluate(th)
        assert np.allclose((cp.p - cm.p) / (2 * h), c0.dp, atol=1e-7)
        assert np.allclose((cp.q - cm.q) / (2 * h), c0.dq, atol=1e-7)
        assert np.allclose((cp.A - cm.A) / (2 * h), c0.dA, atol=1e-7)


# -- two routes ----------------------------------------------------------------------------------
@pytest.mark.parametrize("name,which,theta0", [("Miura", "v", 1.0), ("Eggbox", "v", 0.0), ("Eggbox", "u", 0.1),
                                               ("Miura", "u", 0.8)])
def test_reduced_route_agrees_with_general(designs, name, which, theta0):
    C = Coefficients(designs[name])
    kappa0, tau0, zeta0 = 0.2, 0.15, 0.1
    P = solve_profile(C, which, theta0, zeta0, kappa0, tau0, (-1.0, 1.0))
    ck, ct = constants_from_initial(C, which, theta0, kappa0, tau0)
    Q = solve_profile_reduced(C, which, theta0, zeta0, ck, ct, (-1.0, 1.0))
    s = np.linspace(-1, 1, 21)
    a, b = np.array(P.state(s)), np.array(Q.state(s))
    assert np.max(np.abs(a - b)) < 1e-9
    assert np.ptp(a[0]) > 1e-2  # theta really varies


# -- the Fig. 9 modes and the generic design --------------------------------------------------------
def _assert_checks(ch):
    failed = {k: v for k, v in ch["verdict"].items() if not v["pass"]}
    assert not failed, failed
    assert ch["all_passed"]


@pytest.fixture(scope="module")
def fig9(designs):
    out = {}
    for name in ("Miura", "Eggbox", "generic"):
        for kind in ("bend", "mixed", "twist"):
            mode = compute_mode(designs[name], kind, n=N)
            out[(name, kind)] = (mode, run_checks(mode))
    return out


@pytest.mark.parametrize("name", ["Miura", "Eggbox", "generic"])
@pytest.mark.parametrize("kind", ["bend", "mixed", "twist"])
def test_mode_checks_pass(fig9, name, kind):
    mode, ch = fig9[(name, kind)]
    _assert_checks(ch)
    assert ch["rotation"]["orthogonality_max"] <= 1e-12
    assert ch["derivatives"]["dy_fd_vs_R_Aeff_max"] <= 1e-9
    assert ch["derivatives"]["dR_fd_vs_R_omega_max"] <= 1e-9
    assert ch["surface_theory"]["compatibility_rel"] <= 1e-8
    assert ch["energy"]["E"] > 0
    # the printed middle expressions of eq:bendingTwistingModes have the wrong sign (erratum)
    ff = ch["fundamental_forms"]
    assert ff["minus_printed_middle_vs_fd_max"] < 1e-7 < 1e-3 * ff["II_scale"] < ff["printed_middle_vs_fd_max"]


def test_gauss_curvature_signs(fig9):
    K = {k: (v[1]["gauss_curvature"]["K_fd_min"], v[1]["gauss_curvature"]["K_fd_max"]) for k, v in fig9.items()}
    assert K[("Miura", "bend")][1] < 0  # saddle
    assert K[("Eggbox", "bend")][0] > 0  # cap
    for name in ("Miura", "Eggbox", "generic"):
        assert K[(name, "twist")][1] < 0
    assert K[("Miura", "mixed")][1] < 0
    assert K[("Eggbox", "mixed")][0] < 0 < K[("Eggbox", "mixed")][1]  # both signs in one sample
    for k, (_mode, ch) in fig9.items():
        assert ch["gauss_curvature"]["sign_agrees_signGC"], k


def test_pure_modes_stay_pure(fig9):
    """tau = 0 (bend) and kappa = 0 (twist) are preserved for u.v = 0 designs (eq:tauKappaAnalytical)."""
    for name in ("Miura", "Eggbox"):
        assert np.max(np.abs(fig9[(name, "bend")][0].fields["tau"])) < 1e-14
        assert np.max(np.abs(fig9[(name, "twist")][0].fields["kappa"])) < 1e-14
    assert fig9[("Miura", "bend")][1]["poisson"]["n_points"] > 0


def test_energy_density_against_exact_stiffness(fig9):
    from origami_sym.tensors.evaluate import node_array
    from origami_sym.tensors.graph import DerivationGraph

    mode, _ = fig9[("generic", "mixed")]
    G = DerivationGraph(mode.design)
    x = mode.domain.point(np.array([0.2, 0.5, 0.9]), np.array([0.3, 0.5, 0.7]))
    f = mode.cheb(x @ mode.profile.s_tilde)
    Ku, Kv = node_array(G, "K_u0", f["theta"]), node_array(G, "K_v0", f["theta"])
    vu = np.concatenate([f["omega_u0"], (mode.profile.a * f["zeta"])[:, None]], -1)
    vv = np.concatenate([f["omega_v0"], (mode.profile.b * f["zeta"])[:, None]], -1)
    W = np.einsum("ni,nij,nj->n", vu, Ku, vu) + np.einsum("ni,nij,nj->n", vv, Kv, vv)
    assert np.allclose(mode.energy_density(x), W, rtol=1e-12, atol=1e-14)
    E, err = mode.energy()
    E2, _ = mode.energy(hessians=(2, 0, 2))  # the moduli are linear in the Hessian
    assert err < 1e-8 * E and abs(E2 - 2 * E) < 1e-9 * E


# -- gauge independence ---------------------------------------------------------------------------
def _kabsch(P, Q):
    """Best rigid motion Q ~ Rm P + t; returns the residual max norm."""
    Pc, Qc = P - P.mean(0), Q - Q.mean(0)
    U, S, Vt = np.linalg.svd(Pc.T @ Qc)
    dd = np.sign(np.linalg.det(Vt.T @ U.T))
    Rm = Vt.T @ np.diag([1, 1, dd]) @ U.T
    return np.max(np.abs(Pc @ Rm.T - Qc))


def test_gauge_independence(designs):
    d = designs["generic"]
    gauge = lambda th: (0.3 * np.asarray(th), 0.3 + 0 * np.asarray(th))  # noqa: E731
    m0 = compute_mode(d, "mixed", n=N)
    m1 = compute_mode(d, "mixed", n=N, gauge=gauge)
    for k in ("theta", "kappa", "tau", "zeta"):
        assert np.max(np.abs(m0.fields[k] - m1.fields[k])) < 1e-10, k
    # the gauge changes omega_u0 (e3 part, in-plane rotation) and R_eff, but not the surface
    assert np.max(np.abs(m0.fields["omega_u0"] - m1.fields["omega_u0"])) > 1e-3
    assert _kabsch(m0.y_eff.reshape(-1, 3), m1.y_eff.reshape(-1, 3)) < 1e-10
    E0, E1 = m0.energy()[0], m1.energy()[0]
    assert abs(E0 - E1) < 1e-10 * E0
    _assert_checks(run_checks(m1))


# -- domains ---------------------------------------------------------------------------------------
def test_rectangle_domain_and_normalisation(designs):
    mode = compute_mode(designs["Miura"], "mixed", n=(13, 17), domain=Domain.rectangle((-1.5, 2.5), (-2, 1)))
    ch = run_checks(mode)
    _assert_checks(ch)
    assert mode.x.shape == (13, 17, 2) and mode.y_eff.shape == (13, 17, 3) and mode.R_eff.shape == (13, 17, 3, 3)
    assert ch["normalisation"]["R_center_minus_I"] < 1e-14 and ch["normalisation"]["y_center"] < 1e-14


# -- bad input --------------------------------------------------------------------------------------
def test_bad_initial_theta(designs):
    C = Coefficients(designs["Miura"])
    with pytest.raises(SoftModeError, match="outside the admissible interval"):
        solve_profile(C, "v", 3.0, 0, 0.1, 0, (-1, 1))


def test_degenerate_direction(designs):
    C = Coefficients(designs["Eggbox"])
    with pytest.raises(SoftModeError, match="s~ = 0"):
        solve_profile(C, [0, 0], 0.0, 0, 0.1, 0, (-1, 1))
    c = C.evaluate(np.array([0.0]))
    ab = np.array([1.0, np.sqrt(-c.q[0] / c.p[0])])  # b^2 p + a^2 q = 0 (needs p q < 0: Eggbox)
    s = np.linalg.solve(C.U0.T, ab)
    with pytest.raises(SoftModeError, match="degenerate direction"):
        solve_profile(C, s, 0.0, 0, 0.1, 0, (-1, 1))


def test_non_finite_data(designs):
    C = Coefficients(designs["Miura"])
    with pytest.raises(SoftModeError, match="kappa must be finite"):
        solve_profile(C, "v", 1.0, 0, float("nan"), 0, (-1, 1))
    with pytest.raises(SoftModeError, match="finite"):
        solve_profile(C, [np.inf, 1], 1.0, 0, 0.1, 0, (-1, 1))
    with pytest.raises(SoftModeError, match="finite"):
        Domain.rectangle((0, np.nan), (0, 1))


def test_integration_hits_interval_end(designs):
    with pytest.raises(SoftModeError, match="integration stopped at s = .*theta approaches theta-"):
        compute_mode(designs["generic"], "bend", n=N, theta0=0.3, kappa0=0.25,
                     domain=("parallelogram", (-1.5, 1.5), (-1.5, 1.5)))


def test_reduced_form_rejects_non_orthogonal(designs):
    C = Coefficients(designs["generic"])
    with pytest.raises(SoftModeError, match="u.v = 0"):
        solve_profile_reduced(C, "v", 0.0, 0.0, 0.1, 0.0, (-1, 1))


# -- CLI and files ---------------------------------------------------------------------------------
def test_cli_soft_mode_writes_files(tmp_path):
    from origami_sym.cli import main

    assert main(["soft-mode", "eggbox()", "--kind", "mixed", "--out", str(tmp_path), "--n", "11", "9"]) == 0
    data = np.load(tmp_path / "mode.npz")
    assert data["x"].shape == (11, 9, 2) and data["y_eff"].shape == (11, 9, 3)
    assert data["R_eff"].shape == (11, 9, 3, 3)
    for k in ("theta", "kappa", "tau"):
        assert data[k].shape == (11, 9)
    checks = json.loads((tmp_path / "checks.json").read_text())
    assert checks["all_passed"] and set(TOLERANCES) <= set(checks["verdict"])
    assert checks["params"]["coefficient_table"]["error"] < 1e-10  # the ODE's table, recorded
    assert (tmp_path / "mode.png").stat().st_size > 1000 and (tmp_path / "mode.svg").exists()


# -- the fast paths (issue 15) agree with the direct ones ---------------------------------------------
def test_theta_table_against_closed_form():
    """Piecewise Chebyshev table of functions with a square-root branch point 1e-4 beyond the
    range end (the pieces must shrink there) and an identically zero channel."""
    from origami_sym.surface.theta_table import build

    def fun(th):
        return np.stack([np.sqrt(1.0001 - th), np.sin(3 * th) + 2, 0 * th], -1)

    table = build(fun, -1.0, 1.0)
    assert table is not None and table.pieces > 4
    assert min(np.diff(table.breaks)) < 0.05  # halved towards the singular end only
    th = np.random.default_rng(7).uniform(-1, 1, 2000)
    exact = fun(th)
    size = np.max(np.abs(exact), axis=0)[:2]
    assert np.max(np.abs(table.many(th)[:, :2] - exact[:, :2]) / size) < 1e-13
    assert np.max(np.abs([table(t) - e for t, e in zip(th[:50], exact[:50])])) < 1e-13
    assert np.all(table.many(th)[:, 2] == 0)
    assert table.error < 1e-13
    pole = build(lambda th: np.stack([1 / (th - 0.3 - 1e-9)], -1), -1.0, 1.0)  # refused, or its error says so
    assert pole is None or pole.error > 1e-6


@pytest.mark.parametrize("name,theta0", [("Miura", 1.0), ("Eggbox", 0.0), ("generic", 0.6)])
def test_tabulated_profile_agrees_with_direct_evaluation(designs, name, theta0, monkeypatch):
    """The ODE with its theta-coefficients from the table vs evaluated through the mechanism at
    every right-hand-side call (the route before issue 15)."""
    import origami_sym.surface.profile_ode as profile_ode

    C = Coefficients(designs[name])
    args = (C, "v", theta0, 0.05, 0.2, 0.1, (-1.0, 1.0))
    fast = solve_profile(*args)
    info = fast.params["coefficient_table"]
    assert info is not None and info["error"] < 1e-11 and info["pieces"] >= 1
    monkeypatch.setattr(profile_ode, "build_table", lambda *a, **k: None)
    direct = solve_profile(*args)
    assert direct.params["coefficient_table"] is None
    s = np.linspace(-1.0, 1.0, 41)
    a, b = np.array(fast.state(s)), np.array(direct.state(s))
    assert np.max(np.abs(a - b)) < 1e-10
    assert np.ptp(a[0]) > 1e-2  # theta really varies


def test_float_moduli_against_exact(designs):
    from origami_sym.surface.coefficients import float_moduli
    from origami_sym.tensors.bending import bending_moduli

    for d in designs.values():
        for spec, printed in ((None, False), ((2, R(1, 3), 1), False), (None, True)):
            exact = np.array([float(sp.N(b, 30)) for b in bending_moduli(d.intrinsic_vectors, spec, printed=printed)])
            assert np.max(np.abs(float_moduli(d.floats, spec, printed=printed) - exact) / exact) < 1e-14


def test_chebyshev_profile_against_clenshaw(fig9):
    from numpy.polynomial import chebyshev as npcheb

    cheb = fig9[("Miura", "mixed")][0].cheb
    s = np.linspace(cheb.lo, cheb.hi, 333)
    ref = np.moveaxis(npcheb.chebval(cheb._to_x(s), cheb.coef, tensor=True), 0, -1)
    assert np.max(np.abs(cheb(s, raw=True) - ref)) < 1e-13 * max(1.0, np.max(np.abs(ref)))
    d = cheb(s, derivative=True, channels=("theta",))["theta"]
    assert np.max(np.abs(d - npcheb.chebval(cheb._to_x(s), cheb.dcoef[:, 0]))) < 1e-12
