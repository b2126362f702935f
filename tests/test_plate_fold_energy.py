"""The folding energy W_fold(theta) of the plate (remark after Theorem 2.1; eq:foldBarHinge) and the
plate option fold_energy_scale (docs/plate/model.md).

W_fold is computed from the crease vectors of one cell (origami_sym.plate.fold_energy); the
independent reference is the bar-and-hinge E_fold (origami_sym.barhinge.energy.energies, fold
convention "both", l = 1 so that l^alpha_f = 1) of patterns of K x K cells built at the mechanism
state theta. The vertices carrying both fold angles form a block whose count per vertex type is
(K + c_1)(K + c_2) with constants c_i, so E_fold(K) = sum_types (K + c1)(K + c2) A Phi is a quadratic
in K whose second difference is exactly 2 |u0 x v0| W_fold: no boundary layer to estimate.
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("skfem")

from origami_sym.barhinge.energy import BarHingeModel, energies  # noqa: E402
from origami_sym.barhinge.pattern import mechanism_deformation, pattern_for  # noqa: E402
from origami_sym.designs.parse import parse_design  # noqa: E402
from origami_sym.errors import PlateError  # noqa: E402
from origami_sym.kinematics.numeric import NumericMechanism  # noqa: E402
from origami_sym.plate.fold_energy import FoldEnergy  # noqa: E402
from origami_sym.plate.moduli import PlateModuli  # noqa: E402
from origami_sym.plate.scene import load_scene_file  # noqa: E402
from origami_sym.plate.solve import solve_plate  # noqa: E402

MIURA = "miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)"
EGGBOX = "eggbox(l=1, w=1, alpha=2*pi/3)"
GENERIC = "vectors(t1=[1, -1/2, 0], t2=[1/3, 1, 1/2], t3=[-1, -1/2, 0], t4=[0, -1, 1/2])"
DESIGNS = (MIURA, EGGBOX, GENERIC)


def _bar_hinge_W(design, mech, theta, cell_area):
    state = mech.state(theta)
    E = []
    for K in (3, 4, 5):
        p = pattern_for(design, 1.0, K, K)
        E.append(energies(p, mechanism_deformation(p, state), BarHingeModel(alpha_f=1.0), arrays=False)["E_fold"])
    return (E[2] - 2 * E[1] + E[0]) / (2 * cell_area), E


@pytest.mark.parametrize("text", DESIGNS)
def test_W_fold_equals_the_bar_and_hinge_fold_energy_per_area(text):
    design = parse_design(text)
    mech = NumericMechanism(design)
    W = FoldEnergy(design, mechanism=mech)
    lo, hi = (float(x) for x in mech.interval)
    for theta in (0.6 * lo, 0.2 * lo, 0.1 * hi, 0.5 * hi, 0.8 * hi):
        ref, E = _bar_hinge_W(design, mech, theta, W.cell_area)
        assert W(theta) == pytest.approx(ref, rel=1e-11)
        assert W(theta) > 1e-4
        # the plain quotient E_fold / (area of the vertices with both angles) tends to W like 1/K
        assert E[2] / (W.cell_area * 4 ** 2) == pytest.approx(W(theta), rel=0.3)


@pytest.mark.parametrize("text", DESIGNS)
def test_W_fold_vanishes_only_at_the_reference_state_with_zero_slope(text):
    design = parse_design(text)
    moduli = PlateModuli(design)
    W = FoldEnergy(design, mechanism=moduli.coeffs.mechanism).fit(moduli)
    lo, hi = moduli.trust
    theta = np.linspace(lo, hi, 201)
    w = W(theta)
    assert np.all(w >= 0)
    assert abs(float(W(0.0))) < 1e-28
    assert np.all(w[np.abs(theta) > 1e-2] > 0)
    # W'(0) = 0: the interpolant's phi-derivative at theta = 0, against the slope scale of W
    phi = moduli.phi_of_theta(np.array([0.0, 0.5 * hi]))
    w0, w1, w2 = W.phi_jets(phi)
    assert abs(w1[0]) < 1e-9 * abs(w1[1])
    assert w2[0] > 0  # a strict minimum
    # value, first and second phi-derivatives of the interpolant against the direct evaluation and
    # central differences of it (step 1e-3 in phi: truncation ~1e-7 relative)
    p = np.linspace(moduli.phi_trust[0] + 0.1, moduli.phi_trust[1] - 0.1, 7)
    h = 1e-3
    direct = [W(moduli.theta_of_phi(p + k * h)[0]) for k in (-1, 0, 1)]
    v, d1, d2 = W.phi_jets(p)
    scale = np.max(np.abs(direct[1]))
    np.testing.assert_allclose(v, direct[1], atol=1e-10 * scale)
    np.testing.assert_allclose(d1, (direct[2] - direct[0]) / (2 * h), atol=1e-5 * np.max(np.abs(d1)))
    np.testing.assert_allclose(d2, (direct[2] - 2 * direct[1] + direct[0]) / h ** 2, atol=1e-4 * np.max(np.abs(d2)))


def test_fold_hessian_scales_the_density():
    design = parse_design(GENERIC)
    mech = NumericMechanism(design)
    W1, W3 = FoldEnergy(design, mechanism=mech), FoldEnergy(design, 3 * np.eye(2), mechanism=mech)
    assert W3(0.3) == pytest.approx(3 * W1(0.3), rel=1e-14)
    with pytest.raises(PlateError, match="positive semi-definite"):
        FoldEnergy(design, -np.eye(2), mechanism=mech)


# -- the plate with S > 0 -------------------------------------------------------------------------------
S = 1.0


@pytest.fixture(scope="module")
def fold_bend_pair():
    return [solve_plate(MIURA, "bend", mesh=2, angle=a, delta=1e-4, tol=1e-13, fold_energy_scale=S)
            for a in (0.1, -0.1)]


def test_newton_converges_quadratically_with_the_fold_energy(fold_bend_pair):
    r = fold_bend_pair[0]
    assert r.converged
    hist = r.residual_history
    tail = [x for x in hist if x > 1e-13 * hist[0]]
    assert len(tail) >= 3
    r0, r1, r2 = tail[-3:]
    assert np.log(r2 / r1) / np.log(r1 / r0) > 1.7, hist


def test_energy_is_the_plate_energy_plus_S_times_the_quadrature_of_W(fold_bend_pair):
    r = fold_bend_pair[0]
    disc, moduli = r.disc, r.model.moduli
    J = disc.jet(r.U)[0]
    theta = moduli.theta_of_phi(J[15])[0]
    W = FoldEnergy(r.design)  # a fresh one, evaluated through the mechanism (no interpolant)
    fold = S * float(np.sum(W(theta) * disc.dx))
    e = r.energy
    assert fold > 1e-6
    assert e["fold"] == pytest.approx(fold, rel=1e-9)
    assert e["total"] == pytest.approx(e["plate"] + e["penalty_metric"] + e["penalty_coupling"] + e["loads"] + fold,
                                       rel=1e-12)
    # the solution is stationary for the total energy including the fold term: along a move of the
    # interior phi dofs the odd part e(t) - e(-t) is cubic in t (linear if the fold term's gradient
    # were missing from the residual Newton zeroed)
    free_phi = np.arange(3 * disc.ny, disc.N)
    interior = np.setdiff1d(free_phi, 3 * disc.ny + disc.bp.get_dofs().flatten())
    d = np.zeros(disc.N)
    d[interior] = np.random.default_rng(1).standard_normal(len(interior))

    def odd(t):
        return disc.evaluate(r.U + t * d, r.model, need=0)[0]["total"] - disc.evaluate(r.U - t * d, r.model, need=0)[0]["total"]

    assert abs(odd(2e-2) / odd(1e-2)) > 7.0


def test_fold_residual_and_tangent_match_finite_differences(fold_bend_pair):
    r = fold_bend_pair[0]
    disc, model = r.disc, r.model
    rng = np.random.default_rng(2)
    d = np.zeros(disc.N)
    d[disc.p_block] = rng.standard_normal(disc.np_)
    U = r.U + 0.05 * d
    e, res, K, _ = disc.evaluate(U, model)
    h = 1e-5
    ep, em = (disc.evaluate(U + s * h * d, model, need=0)[0]["total"] for s in (1, -1))
    assert (ep - em) / (2 * h) == pytest.approx(res @ d, rel=1e-6)
    rp, rm = (disc.evaluate(U + s * h * d, model, need=1)[1] for s in (1, -1))
    np.testing.assert_allclose((rp - rm) / (2 * h), K @ d, atol=1e-5 * np.max(np.abs(K @ d)))


def test_mirror_loads_give_mirror_solutions_with_the_fold_energy(fold_bend_pair):
    a, b = fold_bend_pair
    assert a.converged and b.converged
    for k in ("plate", "penalty_metric", "penalty_coupling", "fold"):
        assert a.energy[k] == pytest.approx(b.energy[k], rel=1e-8, abs=1e-12)
    np.testing.assert_allclose(a.fields["y_eff"][2], -b.fields["y_eff"][2], atol=2e-5)
    np.testing.assert_allclose(a.fields["theta"], b.fields["theta"], atol=2e-4)


def test_the_fold_energy_is_off_by_default():
    r = solve_plate(MIURA, "bend", mesh=2, angle=0.05, delta=1e-2)
    assert r.model.fold is None and r.energy["fold"] == 0.0
    assert r.energy["total"] == r.energy["plate"] + r.energy["penalty_metric"] + r.energy["penalty_coupling"] \
        + r.energy["loads"]


def test_fold_energy_scale_from_the_scene_file_and_bad_values(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('[model]\nalpha_f = 1.0\nfold_energy_scale = 0.125\n[[clamp]]\nside = "left"\ncells = 1\n')
    assert load_scene_file(f).settings["fold_energy_scale"] == 0.125
    f.write_text('[model]\nfold_energy_scale = -1\n[[clamp]]\nside = "left"\ncells = 1\n')
    with pytest.raises(PlateError, match="fold_energy_scale must be >= 0"):
        load_scene_file(f)
    f.write_text('[model]\nfold_scale = 1\n[[clamp]]\nside = "left"\ncells = 1\n')
    with pytest.raises(PlateError, match="unknown key 'fold_scale'"):
        load_scene_file(f)
    with pytest.raises(PlateError, match="fold_energy_scale must be a finite number >= 0") as exc:
        solve_plate(MIURA, "bend", mesh=2, fold_energy_scale=-0.5)
    assert "\n" not in str(exc.value)
    with pytest.raises(PlateError, match="max_phi_step must be a positive"):
        solve_plate(MIURA, "bend", mesh=2, max_phi_step=0.0)
    with pytest.raises(PlateError, match="fold_hessian is given but fold_energy_scale is 0"):
        solve_plate(MIURA, "bend", mesh=2, fold_hessian=np.eye(2))


def test_cli_fold_energy_scale_and_max_iter():
    import json
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-m", "origami_sym.cli", "plate", MIURA, "--scene", "bend", "--angle", "0.05",
                          "--mesh", "2", "--delta", "1e-2", "--fold-energy-scale", "1", "--max-iter", "60", "--json"],
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["fold_energy_scale"] == 1.0 and data["energy"]["fold"] > 0
    assert data["energy_total"] == pytest.approx(sum(data["energy"].values()), rel=1e-12)
    bad = subprocess.run([sys.executable, "-m", "origami_sym.cli", "plate", MIURA, "--mesh", "2",
                          "--fold-energy-scale", "-1"], capture_output=True, text=True, timeout=600)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "fold_energy_scale" in bad.stderr
