"""Origami deformations from soft modes (Sec. 4.2), naive ansatz omega = xi = d = 0, and the
limit of the bar-and-hinge bending energy - the discrete computation that decides between
the printed and the corrected eq:bendingModuli."""

import numpy as np
import pytest

from origami_sym.barhinge.recovery import fitted_order, recover
from origami_sym.surface.fields1d import LineFields
from origami_sym.surface.output import compute_mode

LEVELS = [2.0**-k for k in range(3, 7)]


@pytest.fixture(scope="module", params=["miura", "eggbox"])
def study(request):
    from origami_sym.designs import eggbox, miura

    design = {"miura": miura(), "eggbox": eggbox()}[request.param]
    mode = compute_mode(design, "bend", n=(21, 21))
    return mode, [recover(mode, ell) for ell in LEVELS]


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
    order = lambda key: fitted_order(LEVELS, [r[key] for r in rows])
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
