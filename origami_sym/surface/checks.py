"""The checks of a soft mode with their stated tolerances (every mode's checks.json records
the tolerances and the verdicts)."""

from __future__ import annotations

# Tolerances of the checks (stated; every mode's checks.json records them and the verdicts).
TOLERANCES = {
    "surface_theory.alg_constraint_max": 1e-12,
    "surface_theory.local_bend_constraint_max": 1e-12,
    "surface_theory.compatibility_rel": 1e-8,
    "rotation.orthogonality_max": 1e-12,
    "normalisation.R_center_minus_I": 1e-12,
    "normalisation.y_center": 1e-12,
    "derivatives.dy_fd_vs_R_Aeff_max": 1e-9,
    "derivatives.dR_fd_vs_R_omega_max": 1e-9,
    "metric.first_fund_fd_vs_AtA_max": 1e-9,
    "metric.grid_RA_metric_max": 1e-12,
    "fundamental_forms.II_fd_vs_derived_rel": 1e-7,
    "gauss_curvature.K_fd_vs_formula_rel": 1e-7,
    "poisson.link_rel": 1e-6,
    "energy.rel_error": 1e-8,
}


def _get(d, dotted):
    for k in dotted.split("."):
        d = d[k]
    return d


def run_checks(mode, energy_n=24):
    ch = mode.checks()
    E, err = mode.energy(n=energy_n)
    ch["energy"] = {"E": E, "quadrature_error_estimate": err, "rel_error": err / max(abs(E), 1e-300),
                    "moduli_b": mode.coeffs.moduli.tolist()}
    verdict = {}
    for key, tol in TOLERANCES.items():
        val = _get(ch, key)
        verdict[key] = {"value": val, "tol": tol, "pass": bool(val is None or val <= tol)}
    verdict["surface_theory.theta_in_interval"] = {"pass": ch["surface_theory"]["theta_in_interval"]}
    verdict["gauss_curvature.sign_agrees_signGC"] = {"pass": ch["gauss_curvature"]["sign_agrees_signGC"]}
    ch["verdict"] = verdict
    ch["all_passed"] = all(v["pass"] for v in verdict.values())
    return ch
