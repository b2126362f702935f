"""Origami deformations from soft modes (Sec. 4.2) and Theorem 2.1 (MainTheorem) numerically:
the corrected ansatz (auxiliary fields of eq:theAuxPDE0 / eq:dSolve) against the naive one
(omega = xi = d = 0), for an auxetic (Miura) and a non-auxetic (Eggbox) design, and the
limit of the bar-and-hinge bending energy - the discrete computation that decides between
the printed and the corrected eq:bendingModuli.

Tolerances: orders are least-squares slopes over l = 2^-3 .. 2^-6. The observed slopes are
2.00/3.00 (Eggbox) and 1.82/2.85 (Miura, whose larger theta variation is still
pre-asymptotic at l = 1/8: the slope between the last two levels is 1.91/2.93), so the
bands below are +-0.15 around the prediction, widened to 0.3 below for the Miura fitted
strain order, and the last-pair slope is checked separately."""

import numpy as np
import pytest

from origami_sym.recovery.sequence import fitted_order, recover
from origami_sym.surface.fields1d import LineFields
from origami_sym.surface.presets import compute_mode

LEVELS = [2.0**-k for k in range(3, 7)]


@pytest.fixture(scope="module", params=["miura", "eggbox"])
def study(request):
    from origami_sym.designs import eggbox, miura

    design = {"miura": miura(), "eggbox": eggbox()}[request.param]
    mode = compute_mode(design, "bend", n=(21, 21))
    return mode, {a: [recover(mode, ell, ansatz=a) for ell in LEVELS] for a in ("corrected", "naive")}


def _order(rows, key, last=False):
    if last:
        return float(np.log(rows[-2][key] / rows[-1][key]) / np.log(LEVELS[-2] / LEVELS[-1]))
    return fitted_order(LEVELS, [r[key] for r in rows])


def test_corrected_ansatz_orders(study):
    """Corrected ansatz: gaps O(l^3) before averaging (eq:cellwiseGapsFinal, Lemmas 4.2-4.4),
    hence panel strains O(l^2) (Prop. GlobalOrigamiProp (i)), bending angles and distance O(l),
    E_str ~ l^(4 + alpha_s) = l (alpha_s = -3), E_fold ~ l^alpha_f = l."""
    _, rows = study
    rows = rows["corrected"]
    assert 2.7 < _order(rows, "max_gap") < 3.15 and 2.85 < _order(rows, "max_gap", last=True) < 3.15
    assert 1.7 < _order(rows, "max_strain") < 2.15 and 1.85 < _order(rows, "max_strain", last=True) < 2.15
    assert 0.85 < _order(rows, "max_psi") < 1.15
    assert 0.85 < _order(rows, "max_dist") < 1.15
    assert 0.7 < _order(rows, "E_str") < 1.15 and 0.85 < _order(rows, "E_str", last=True) < 1.15
    assert 0.85 < _order(rows, "E_fold") < 1.15


def test_corrected_beats_naive_at_every_level(study):
    _, rows = study
    for c, n in zip(rows["corrected"], rows["naive"]):
        assert c["max_strain"] < 0.2 * n["max_strain"] and c["max_gap"] < 0.2 * n["max_gap"]


def test_line_fields_agree_with_pfaff_integration(study):
    """Closed-form transport along s = const (fields1d) vs the two-step ODE integration."""
    mode, _ = study
    R, y = LineFields(mode).at(mode.x)
    assert np.max(np.abs(R - mode.R_eff)) < 1e-10 and np.max(np.abs(y - mode.y_eff)) < 1e-10


def test_naive_ansatz_orders(study):
    """Naive ansatz: gaps O(l^2) (Lemma LemmaCell2 with omega = xi = d = 0: the l^2 term
    1/2 d_u0[R(t1 + t3)] does not vanish), hence strains O(l), not O(l^2); bending angles and
    the distance to y_eff are O(l) as in eq:MainEsts."""
    _, rows = study
    rows = rows["naive"]
    order = lambda key: _order(rows, key)  # noqa: E731
    assert 1.85 < order("max_gap") < 2.15
    assert 0.85 < order("max_strain") < 1.15
    assert 0.85 < order("max_psi") < 1.15
    assert 0.85 < order("max_dist") < 1.15
    # E_str ~ l^(2 + 2 - 2 * 1 + alpha_s) = l^(2 + alpha_s) for O(l) strains, alpha_s = -3: grows like 1/l
    assert -1.15 < order("E_str") < -0.85
    assert 0.85 < order("E_fold") < 1.15  # E_fold ~ l^alpha_f, alpha_f = 1


def test_bending_energy_limit_decides_moduli(study):
    """E_bend(l) -> integral of eq:Weff with the *corrected* b_i (tensors/bending.py): the error
    is O(l) (fitted order ~ 1), the Richardson extrapolation 2 E(l/2) - E(l) matches E_eff to
    1e-3 relative, while E_eff with eq:bendingModuli as printed is off by more than 10 %."""
    from origami_sym.surface.coefficients import Coefficients
    from origami_sym.surface.soft_mode import SoftMode

    mode, rows = study
    rows = rows["corrected"]
    E_eff, quad_err = mode.energy()
    err = [abs(r["E_bend"] - E_eff) for r in rows]
    assert 0.85 < fitted_order(LEVELS, err) < 1.15
    extrapolated = 2 * rows[-1]["E_bend"] - rows[-2]["E_bend"]
    assert abs(extrapolated - E_eff) < 1e-3 * E_eff
    printed = SoftMode.compute(mode.design, coeffs=Coefficients(mode.design, printed_moduli=True),
                               domain=mode.domain, n=(21, 21), **{k: mode.params[k] for k in
                                                                  ("direction", "theta0", "zeta0", "kappa0", "tau0")})
    E_printed, _ = printed.energy()
    assert abs(E_printed - extrapolated) > 0.1 * E_eff


def test_cell_size_too_large(study):
    mode, _ = study
    with pytest.raises(ValueError, match="too large for the domain"):
        recover(mode, 2.0)


def test_energy_scaling_for_a_second_alpha(paper_eggbox):
    """alpha_s = -2.5, alpha_f = 0.5 through the whole study: E_str ~ l^(4 + alpha_s) = l^1.5 for
    the corrected ansatz (O(l^2) strains on O(l^2) panels) and l^(2 + alpha_s) = l^-0.5 for the
    naive one; E_fold <= C l^alpha_f (fold-angle changes are O(1))."""
    from origami_sym.barhinge.energy import BarHingeModel
    from origami_sym.recovery.study import convergence_study

    mode = compute_mode(paper_eggbox, "bend", n=(21, 21))
    res = convergence_study(mode, [3, 4, 5, 6], BarHingeModel(alpha_s=-2.5, alpha_f=0.5))
    assert res["expected_orders"]["corrected"]["E_str"] == 1.5
    assert 1.35 < res["orders"]["E_str"] < 1.65
    assert -0.65 < res["orders"]["naive"]["E_str"] < -0.35
    scaled = [r["E_fold"] / r["ell"] ** 0.5 for r in res["levels"]]
    assert max(scaled) < 1.5 * min(scaled)
    assert 0.35 < res["orders"]["E_fold"] < 0.65


def test_bending_energy_on_the_covered_cells(study, generic):
    """E_bend(l) against E_eff integrated over the parallelogram the cells tile
    (recovery.covered_domain): the remaining difference is the interior O(l) error, regular in
    l (last-pair slope near 1) and far below the margin-dominated |E_bend - E_eff|; also for
    the generic design, whose domain is not a whole number of cells at any l."""
    from origami_sym.recovery.sequence import covered_domain, pattern_in_domain

    mode, rows = study
    rows = rows["corrected"]
    diff = [abs(r["E_bend"] - r["E_eff_covered"]) for r in rows]
    assert 0.85 < _order([{"d": d} for d in diff], "d", last=True) < 1.15
    E_eff, _ = mode.energy()
    assert all(d < 0.25 * abs(r["E_bend"] - E_eff) for d, r in zip(diff, rows))  # observed 0.05-0.17
    # the covered domain has the area of the M x N cells
    pattern, origin = pattern_in_domain(mode, LEVELS[1])
    cell_area = abs(np.linalg.det(mode.coeffs.U0)) * LEVELS[1] ** 2
    assert abs(covered_domain(mode, pattern, origin).area - pattern.M * pattern.N * cell_area) < 1e-12
    gmode = compute_mode(generic, "bend", n=(21, 21))
    g = [recover(gmode, 2.0**-k) for k in (5, 6, 7)]
    gd = [abs(r["E_bend"] - r["E_eff_covered"]) for r in g]
    assert gd[2] < gd[1] < gd[0] and 0.75 < np.log2(gd[1] / gd[2]) < 1.15
