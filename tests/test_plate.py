"""The effective plate solver (issue 13): kernel, moduli, verification (a) (b), Newton, symmetry, errors, CLI.

Coarse meshes only (2 cores shared); the studies with finer meshes are in docs/plate/ with the
commands that reproduce them.
"""

from __future__ import annotations

import json
import subprocess
import sys

import mpmath
import numpy as np
import pytest

pytest.importorskip("skfem")  # the plate extra; declared in the test extra, so CI has it

from origami_sym.designs.parse import parse_design  # noqa: E402
from origami_sym.errors import PlateError  # noqa: E402
from origami_sym.plate.moduli import PlateModuli  # noqa: E402
from origami_sym.plate.output import constraint_residuals  # noqa: E402
from origami_sym.plate.solve import solve_plate  # noqa: E402

MIURA = "miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)"
EGGBOX = "eggbox(l=1, w=1, alpha=2*pi/3)"
GENERIC = "vectors(t1=[1, -1/2, 0], t2=[1/3, 1, 1/2], t3=[-1, -1/2, 0], t4=[0, -1, 1/2])"


@pytest.fixture(scope="module")
def miura_moduli():
    return PlateModuli(parse_design(MIURA))


@pytest.fixture(scope="module")
def kernel():
    from origami_sym.plate.discrete import load_kernel

    return load_kernel()


def _random_state(rng, moduli, n=5):
    J = np.empty((18, n))
    F = np.array([[1.0, 0.1], [-0.05, 1.0], [0.2, -0.1]])[:, :, None] + 0.05 * rng.standard_normal((3, 2, n))
    J[:6] = F.reshape(6, n)
    J[6:15] = 0.3 * rng.standard_normal((9, n))
    J[15] = moduli.phi_of_theta(0.3 * rng.uniform(-1, 1, n))
    J[16:] = 0.4 * rng.standard_normal((2, n))
    return J


# -- the generated weak form ------------------------------------------------------------------------
def test_kernel_plate_density_is_z_KK_z_and_penalties_as_stated(kernel, miura_moduli):
    """W_plate = z.KK z with II = n . D^2 y computed here with NumPy (independent of the SymPy path);
    the metric and coupling penalties as written in docs/plate/model.md."""
    rng = np.random.default_rng(1)
    M = miura_moduli
    J = _random_state(rng, M)
    C = M.phi_jets(J[15])
    lat = np.array([M.U0[0, 0], M.U0[1, 0], M.U0[0, 1], M.U0[1, 1]])
    parts, _, _ = kernel.evaluate("plate", J, C, lat, 7.0, 3.0)
    F = J[:6].reshape(3, 2, -1)
    Hs = J[6:15].reshape(3, 3, -1)
    H = np.stack([np.stack([Hs[:, 0], Hs[:, 1]], 1), np.stack([Hs[:, 1], Hs[:, 2]], 1)], 2)
    N = np.cross(F[:, 0], F[:, 1], axis=0)
    n = N / np.linalg.norm(N, axis=0)
    II = np.einsum("in,iabn->abn", n, H)
    theta, dth, _ = M.theta_of_phi(J[15])
    KK, G, cpl = M.theta_values(theta)
    z = np.stack([II[0, 0], II[0, 1], II[1, 0], II[1, 1], dth * J[16], dth * J[17]])
    np.testing.assert_allclose(parts[0], np.einsum("in,ijn,jn->n", z, KK, z), rtol=1e-12)
    E = np.einsum("ian,ibn->abn", F, F) - G
    np.testing.assert_allclose(parts[1], 7.0 * np.sum(E ** 2, axis=(0, 1)), rtol=1e-12)
    u0, v0 = M.U0[:, 0], M.U0[:, 1]
    c = cpl[0] * np.einsum("a,abn,b->n", u0, II, u0) + cpl[1] * np.einsum("a,abn,b->n", v0, II, v0)
    np.testing.assert_allclose(parts[2], 3.0 * c ** 2, rtol=1e-11)


@pytest.mark.parametrize("reg", ["plate", "simple"])
def test_kernel_gradient_and_hessian_match_finite_differences(kernel, miura_moduli, reg):
    rng = np.random.default_rng(2)
    M = miura_moduli
    J = _random_state(rng, M, 3)
    lat = np.array([M.U0[0, 0], M.U0[1, 0], M.U0[0, 1], M.U0[1, 1]])

    def ev(Jx):
        parts, g, H = kernel.evaluate(reg, Jx, M.phi_jets(Jx[15]), lat, 5.0, 2.0, 0.7)
        return parts.sum(0), g, H

    W, g, H = ev(J)
    h = 1e-6
    for a in range(18):
        Jp, Jm = J.copy(), J.copy()
        Jp[a] += h
        Jm[a] -= h
        Wp, gp, _ = ev(Jp)
        Wm, gm, _ = ev(Jm)
        np.testing.assert_allclose((Wp - Wm) / (2 * h), g[a], rtol=1e-5, atol=1e-6 * (1 + np.abs(W).max()))
        np.testing.assert_allclose((gp - gm) / (2 * h), H[:, a], rtol=1e-5, atol=1e-5 * (1 + np.abs(H).max()))


@pytest.mark.parametrize("reg", ["plate", "simple"])
def test_chain_rule_derivation_equals_the_direct_derivation_at_40_digits(reg):
    """weak_form.derive (intermediates N, r, II, C with a chain-rule table) against plain sp.diff of
    weak_form.density (coefficient functions of phi, n = N/|N| expanded), sampled at a random
    rational jet at 40 digits: the energy, every gradient entry and a spread of Hessian entries."""
    import random

    import sympy as sp

    from origami_sym.plate import weak_form as wf

    J, funcs, lattice, weights, parts = wf.density(reg)
    W = sum(parts)
    Jf, Csym, lattice_f, weights_f, definitions, exprs = wf.derive(reg)
    rnd = random.Random(7)
    point = {s: sp.Rational(rnd.randint(-40, 40), 37) for s in J}
    for s, one in zip(J[:6], [1, 0, 0, 1, 0, 0]):
        point[s] += one
    point.update({s: sp.Rational(rnd.randint(1, 60), 29) for s in [*lattice, *weights]})
    coeff = {key: sp.Rational(rnd.randint(-50, 50), 31) for key in Csym}
    hess_keys = [(i, j) for i in range(wf.N_JET) for j in range(i, wf.N_JET)]
    picked = [(0, 0), (0, 7), (3, 15), (7, 16), (15, 15), (15, 17), (10, 13), (16, 17), (5, 5)]
    direct = [W] + [sp.diff(W, x) for x in J] + [sp.diff(W, J[i], J[j]) for i, j in picked]
    direct, C_direct = wf._replace_functions(direct, J, funcs)
    fast = [sum(exprs[:3])] + exprs[3:3 + wf.N_JET] + [exprs[3 + wf.N_JET + hess_keys.index(k)] for k in picked]
    sub_direct = dict(point)
    sub_direct.update({C_direct[key]: v for key, v in coeff.items()})
    by_name = {str(s): v for s, v in point.items()}
    sub_fast = {s: by_name[str(s)] for s in [*Jf, *lattice_f, *weights_f]}
    sub_fast.update({Csym[key]: v for key, v in coeff.items()})
    for sym, definition in definitions:
        sub_fast[sym] = definition.xreplace(sub_fast)
    for a, b in zip(direct, fast, strict=True):
        va, vb = sp.N(a.xreplace(sub_direct), 40), sp.N(b.xreplace(sub_fast), 40)
        assert abs(va - vb) <= sp.Float("1e-30", 40) * (1 + abs(va)), (a, va, vb)


def test_kernel_is_up_to_date():
    """generated/plate_weak_form.py records the input hash of the derivation it came from."""
    from origami_sym.codegen.loader import repo_generated_dir
    from origami_sym.plate import kernel_codegen

    assert kernel_codegen.up_to_date(repo_generated_dir())


# -- moduli -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("text", [MIURA, EGGBOX])
def test_moduli_derivatives_match_30_digit_finite_differences(text):
    """The interpolant's theta-derivatives of KK (through phi) against central differences of the
    generated mpmath twin KK_mp at 30 digits (h = 1e-10: truncation ~1e-20)."""
    M = PlateModuli(parse_design(text))
    mod = M.module
    for theta in (0.0, 0.21, M.trust[0] + 0.05, M.trust[1] - 0.05):
        phi = float(M.phi_of_theta(theta))
        C = M.phi_jets(np.array([phi]))[:, :, 0]
        h = mpmath.mpf("1e-10")
        with mpmath.workdps(30):
            def kk(t):
                return mpmath.matrix(mod.KK_mp(np.array([mpmath.mpf(t)], dtype=object), dps=30)[0].tolist())
            t0 = mpmath.mpf(theta)
            d1 = (kk(t0 + h) - kk(t0 - h)) / (2 * h)
            d2 = (kk(t0 + h) - 2 * kk(t0) + kk(t0 - h)) / h ** 2
        _, tp, tpp = M.theta_of_phi(phi)
        scale = float(mpmath.norm(kk(t0), p=mpmath.inf))
        for i, j in [(0, 0), (0, 1), (1, 1), (4, 4), (2, 5)]:
            from origami_sym.plate.weak_form import KK_PAIRS

            idx = KK_PAIRS.index((i, j))
            dphi = float(d1[i, j]) * tp
            dphi2 = float(d2[i, j]) * tp ** 2 + float(d1[i, j]) * tpp
            assert abs(C[idx, 1] - dphi) <= 1e-9 * scale * (1 + abs(tp)), (theta, i, j)
            assert abs(C[idx, 2] - dphi2) <= 1e-7 * scale * (1 + tp ** 2 + abs(tpp)), (theta, i, j)


def test_numeric_and_generated_moduli_agree():
    d = parse_design(EGGBOX)
    a, b = PlateModuli(d), PlateModuli(d, source="numeric")
    assert (a.source, b.source) == ("generated", "numeric")
    phi = np.linspace(*a.phi_trust, 7)
    np.testing.assert_allclose(b.phi_jets(phi), a.phi_jets(phi), rtol=1e-6, atol=1e-7)


# -- (a) the Appendix C soft modes imposed on the boundary --------------------------------------------
@pytest.fixture(scope="module")
def miura_recovery():
    return {n: solve_plate(MIURA, "recovery", mesh=n, mode="bend", delta=1e-6) for n in (2, 4)}


def test_soft_mode_reproduced_energy_and_residual_converge(miura_recovery):
    """The Fig. 9 Miura bend mode: the plate energy tends to its E_eff and the penalty residuals
    to 0 as h -> 0 (predicted: energy error and residuals O(h^3) or better; measured orders in
    docs/plate/convergence.md)."""
    r2, r4 = miura_recovery[2], miura_recovery[4]
    assert r2.converged and r4.converged
    assert r2.E_eff == pytest.approx(r4.E_eff, rel=1e-12)
    err = [abs(r.energy["plate"] - r.E_eff) / r.E_eff for r in (r2, r4)]
    assert err[1] < 1e-4
    assert err[0] / err[1] > 2 ** 3
    c2, c4 = constraint_residuals(r2), constraint_residuals(r4)
    for key in ("metric_l2", "coupling_l2"):
        assert c2[key] / c4[key] > 2 ** 2.5, key
    assert c4["metric_l2"] < 2e-3 and c4["coupling_l2"] < 2e-3


def test_generic_design_soft_mode_reproduced():
    r = solve_plate(GENERIC, "recovery", mesh=3, mode="bend", delta=1e-6)
    assert r.converged
    assert abs(r.energy["plate"] - r.E_eff) / r.E_eff < 5e-3
    assert r.model.moduli.source == "generated"


# -- (b) manufactured solution ------------------------------------------------------------------------
def test_manufactured_solution_converges_at_the_element_rate():
    from origami_sym.plate.manufactured import solve_manufactured

    d = parse_design(MIURA)
    r3, r6 = solve_manufactured(d, 3), solve_manufactured(d, 6)
    assert r3["converged"] and r6["converged"]
    # predicted: theta (P3) O(h^4) in the max norm asymptotically, y at least as fast; at these
    # meshes we measure >= 3.3 (docs/plate/convergence.md)
    assert r3["theta_error_max"] / r6["theta_error_max"] > 2 ** 3
    assert r3["y_error_max"] / r6["y_error_max"] > 2 ** 3.5
    assert r6["y_error_max"] < 1e-6


# -- Newton -----------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def bend_pair():
    return [solve_plate(MIURA, "bend", mesh=2, angle=a, delta=1e-4, tol=1e-13) for a in (0.1, -0.1)]


def test_newton_converges_quadratically(bend_pair):
    hist = bend_pair[0].residual_history
    floor = 1e-13 * hist[0]
    tail = [r for r in hist if r > floor]
    assert len(tail) >= 3
    r0, r1, r2 = tail[-3:]
    order = np.log(r2 / r1) / np.log(r1 / r0)
    assert order > 1.7, hist


def test_mirror_loads_give_mirror_solutions(bend_pair):
    """z -> -z maps a bend by +a to the bend by -a: energies equal, y3 and II flip, theta equal."""
    a, b = bend_pair
    assert a.converged and b.converged
    for k in ("plate", "penalty_metric", "penalty_coupling"):
        assert a.energy[k] == pytest.approx(b.energy[k], rel=1e-8, abs=1e-12)
    # fields agree to residual / (smallest tangent eigenvalue): the soft directions make that ~1e-6
    # at residual 1e-10 (measured), energies (quadratic in the error) to 1e-8
    np.testing.assert_allclose(a.fields["y_eff"][2], -b.fields["y_eff"][2], atol=2e-5)
    np.testing.assert_allclose(a.fields["y_eff"][:2], b.fields["y_eff"][:2], atol=2e-5)
    np.testing.assert_allclose(a.fields["theta"], b.fields["theta"], atol=2e-4)
    assert np.max(np.abs(a.fields["y_eff"][2])) > 0.05  # it did bend


# -- refusals -----------------------------------------------------------------------------------------
def test_load_driving_theta_out_of_the_interval_is_stopped():
    """A 20 % stretch of the Miura along u0 needs |u| beyond its largest value |u(theta-)|
    (sqrt(3) vs sqrt(3) cos(pi/12) at theta = 0: +3.5 %): theta is driven to the end."""
    with pytest.raises(PlateError, match="leaves the mechanism interval"):
        solve_plate(MIURA, "stretch", mesh=2, angle=0.2, delta=1e-2)


@pytest.mark.parametrize("kwargs, match", [
    ({"delta": -1.0}, "delta must be a positive"),
    ({"mesh": 0}, "mesh resolution"),
    ({"regularization": "other"}, "regularization"),
    ({"scene": "wobble"}, "scene must be one of"),
])
def test_bad_input_is_refused_with_one_line(kwargs, match):
    args = {"scene": "bend", "mesh": 2, **kwargs}
    with pytest.raises(PlateError, match=match) as exc:
        solve_plate(MIURA, args.pop("scene"), args.pop("mesh"), **args)
    assert "\n" not in str(exc.value)


def test_scene_file_uses_the_relax_vocabulary(tmp_path):
    from origami_sym.plate.scene import load_scene_file

    f = tmp_path / "s.toml"
    f.write_text('design = "miura()"\nlevels = [3]\ncells = [31, 31]\n[[clamp]]\nside = "left"\ncells = 1\n'
                 '[[clamp]]\nside = "right"\ncells = 1\n[clamp.rotate]\naxis = [1, 0, 0]\nangle = 0.1\n')
    sc = load_scene_file(f)
    assert [c.side for c in sc.clamps] == ["left", "right"] and sc.clamps[1].angle == 0.1
    f.write_text('[[clamp]]\nstrip = 2\n')
    with pytest.raises(PlateError, match="pattern vertices"):
        load_scene_file(f)
    f.write_text('[[clamp]]\nside = "left"\nwobble = 1\n')
    with pytest.raises(PlateError, match="unknown key 'wobble'"):
        load_scene_file(f)


def test_one_scene_file_drives_both_models(tmp_path):
    """kind/angle and both models' [model] keys are read alike by relax and the plate."""
    from origami_sym.equilibrium.scene import load_scene_file as relax_scene
    from origami_sym.plate.scene import builtin, load_scene_file

    f = tmp_path / "s.toml"
    f.write_text('kind = "stretch"\nangle = 0.03\n[model]\nalpha_s = -3.0\nfold_energy_scale = 0.125\n')
    plan, settings = relax_scene(f)
    assert (plan.kind, plan.angle, settings["alpha_s"]) == ("stretch", 0.03, -3.0)
    sc = load_scene_file(f)
    ref = builtin("stretch", 0.03)
    assert (sc.kind, sc.angle, sc.settings["fold_energy_scale"]) == ("stretch", 0.03, 0.125)
    assert [(c.side, c.clamped, tuple(c.shift)) for c in sc.clamps] == [(c.side, c.clamped, tuple(c.shift))
                                                                       for c in ref.clamps]
    f.write_text('kind = "bend"\n')  # no angle: relax's default in both
    assert relax_scene(f)[0].angle == load_scene_file(f).angle == 0.2
    for text, match in (('kind = "bend"\n[[clamp]]\nside = "left"\n', "clamps its own sides"),
                        ('kind = "shear"\n', "kind must be one of"),
                        ('angle = 0.1\n[[clamp]]\nside = "left"\n', "angle needs kind"),
                        ('[[clamp]]\nside = "left"\n[[moment]]\nside = "right"\n', "pattern vertices")):
        f.write_text(text)
        with pytest.raises(PlateError, match=match):
            load_scene_file(f)


# -- CLI and files ------------------------------------------------------------------------------------
def test_cli_json_and_vtu(tmp_path):
    meshio = pytest.importorskip("meshio")
    out = subprocess.run([sys.executable, "-m", "origami_sym.cli", "plate", MIURA, "--scene", "recovery",
                          "--mesh", "2", "--delta", "1e-6", "--json", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert set(data["energy"]) == {"plate", "penalty_metric", "penalty_coupling", "loads", "fold"}
    for key in ("constraint_residuals", "newton_iterations", "converged", "dofs", "mesh", "E_eff"):
        assert key in data
    m = meshio.read(tmp_path / "plate.vtu")
    for key in ("y_eff", "theta", "gauss_curvature", "metric_residual", "coupling_residual"):
        assert key in m.point_data
    assert m.point_data["y_eff"].shape == (m.points.shape[0], 3)
    assert (tmp_path / "plate.png").stat().st_size > 10_000
    bad = subprocess.run([sys.executable, "-m", "origami_sym.cli", "plate", MIURA, "--mesh", "0"],
                         capture_output=True, text=True, timeout=300)
    assert bad.returncode == 2 and bad.stderr.startswith("error: ") and bad.stderr.count("\n") == 1


# -- against the bar-and-hinge solver (coarse version of docs/plate/validation.md) -------------------
def test_eggbox_twist_against_bar_and_hinge_at_l_quarter():
    """Eggbox, twist by 0.4 (sides rotated -0.2 / +0.2 about u0), l = 2^-2 (15 x 15 cells; relax) and
    the plate on the domain the pattern covers (eta in [0, 3.75]^2, N = 3, delta = l). Bands (stated
    from the measurement, docs/plate/validation.md): both K < 0 in >= 90 % of the interior
    (eq:signGC, pure twist), the Gauss-curvature medians within a factor 1.5 of each other
    (measured 1.10), the plate's total energy 1 - 4 times the bar-and-hinge energy (measured 2.6:
    the relaxed plate is stiffer at this l)."""
    from origami_sym.equilibrium import run_relax
    from origami_sym.plate.output import surface_stats

    lv = run_relax("eggbox()", "twist", angle=0.4, levels=(2,))["levels"][0]
    es = lv["effective_surface"]
    r = solve_plate("eggbox()", "twist", mesh=3, angle=0.4, delta=0.25, size=(3.75, 3.75), load_steps=4)
    st = surface_stats(r, ell=0.25, cells=15)
    assert lv["converged"] and r.converged
    assert es["gauss_curvature_fraction_negative"] >= 0.9 and st["K_fraction_negative"] >= 0.9
    ratio_K = st["K_median"] / es["gauss_curvature_median"]
    assert 1 / 1.5 < ratio_K < 1.5, ratio_K
    ratio_E = r.energy["total"] / lv["E_final"]["total"]
    assert 1.0 < ratio_E < 4.0, ratio_E
