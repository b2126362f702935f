"""Mode presets (Fig. 9 kinds), tolerances, figures and the mode files.

``compute_mode(design, kind)`` computes a soft mode of kind "bend", "twist" or "mixed";
``write_mode_files`` writes ``mode.png``/``mode.svg`` (surface coloured by Gauss curvature),
``mode.npz`` and ``checks.json`` (``origami_sym.soft_mode`` / ``write_soft_mode`` validate the
options and stage the directory).

mode.npz keys: x (n1,n2,2) reference points; y_eff (n1,n2,3); R_eff (n1,n2,3,3); theta,
zeta (= d theta/ds), kappa, tau, gauss_curvature (n1,n2); omega_u0, omega_v0 (n1,n2,3);
dy_du0 = R_eff u(theta), dy_dv0 = R_eff v(theta) (n1,n2,3) (the exact derivatives of y_eff
along u0~, v0~, eq:effPDE3); s_tilde (2,); U0 (2,2) (columns u0~, v0~).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from origami_sym.surface.modes import SoftModeError
from origami_sym.surface.plotting import gauss_curvature_grid
from origami_sym.surface.reconstruct import Domain
from origami_sym.surface.soft_mode import SoftMode

KINDS = ("bend", "twist", "mixed")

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


def _preset(design, kind):
    """Default parameters per design label and kind (Fig. 9 for Miura/Eggbox)."""
    label = getattr(design, "label", "vectors")
    if kind not in KINDS:
        raise SoftModeError(f"kind must be one of {', '.join(KINDS)}, got {kind!r}")
    if label == "miura":
        base = {"theta0": 1.0, "zeta0": 0.0, "domain": ("parallelogram", (-2, 2), (-2, 2))}
        amp = {"bend": (0.35, 0.0), "twist": (0.0, 0.25), "mixed": (0.3, 0.15)}[kind]
    elif label == "eggbox":
        base = {"theta0": 0.0, "zeta0": 0.0, "domain": ("parallelogram", (-2, 2), (-2, 2))}
        amp = {"bend": (0.25, 0.0), "twist": (0.0, 0.2), "mixed": (0.25, None)}[kind]
        if kind == "mixed":
            base["zeta0"] = 0.25
    else:
        base = {"theta0": 0.6, "zeta0": 0.0, "domain": ("parallelogram", (-1.2, 1.2), (-1.2, 1.2))}
        amp = {"bend": (0.2, 0.0), "twist": (0.0, 0.15), "mixed": (0.15, 0.1)}[kind]
    base["kappa0"], base["tau0"] = amp
    base["direction"] = "v"
    return base


def _balanced_tau(coeffs, theta0, kappa0):
    """tau with p q kappa^2 + tau^2 = 0 at theta0 (Gauss curvature 0 at s = 0; needs p q < 0)."""
    c = coeffs.evaluate(np.array([theta0]))
    pq = float(c.p[0] * c.q[0])
    if pq >= 0:
        return 0.6 * kappa0
    return float(np.sqrt(-pq) * abs(kappa0))


def _domain(spec, U0):
    if isinstance(spec, Domain):
        return spec
    kind, r1, r2 = spec
    if kind == "parallelogram":
        return Domain.parallelogram(U0, r1, r2)
    if kind == "rectangle":
        return Domain.rectangle(r1, r2)
    raise SoftModeError(f"domain kind must be 'parallelogram' or 'rectangle', got {kind!r}")


def compute_mode(design, kind, n=(41, 41), hessians=None, gauge=None, **overrides):
    from origami_sym.surface.coefficients import Coefficients

    p = _preset(design, kind)
    p.update({k: v for k, v in overrides.items() if v is not None})
    C = Coefficients(design, hessians=hessians, gauge=gauge)
    if p.get("tau0") is None:
        p["tau0"] = _balanced_tau(C, p["theta0"], p["kappa0"])
    dom = _domain(p.pop("domain"), C.U0)
    mode = SoftMode.compute(design, domain=dom, n=n, coeffs=C, **p)
    mode.params["kind"] = kind
    return mode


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


def write_npz(mode, path):
    """The mode's arrays (keys in the module docstring) as a compressed .npz, atomically."""
    import io

    from origami_sym.outputs import atomic_write_bytes

    f = mode.fields
    c = mode.coeffs.evaluate(f["theta"])
    buffer = io.BytesIO()
    np.savez_compressed(
        buffer, x=mode.x, y_eff=mode.y_eff, R_eff=mode.R_eff, theta=f["theta"], zeta=f["zeta"], kappa=f["kappa"],
        tau=f["tau"], gauss_curvature=gauss_curvature_grid(mode), omega_u0=f["omega_u0"], omega_v0=f["omega_v0"],
        dy_du0=np.einsum("...ab,...b->...a", mode.R_eff, c.u), dy_dv0=np.einsum("...ab,...b->...a", mode.R_eff, c.v),
        s_tilde=np.asarray(mode.profile.s_tilde), U0=mode.coeffs.U0)
    atomic_write_bytes(path, buffer.getvalue())


def write_mode_files(mode, checks, directory, figure=True):
    """mode.npz, checks.json (non-finite values as null) and, with ``figure``, mode.png/mode.svg
    into ``directory`` (which exists); ``checks["figures"]`` records the figure file names."""
    from origami_sym.outputs import atomic_write_text, json_dumps

    out = Path(directory)
    write_npz(mode, out / "mode.npz")
    if figure:
        os.environ.setdefault("MPLBACKEND", "Agg")
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from origami_sym.surface.plotting import mode_figure, save_figure

        fig = mode_figure(mode, mode.params.get("kind"), checks.get("energy", {}).get("E", float("nan")))
        save_figure(fig, out / "mode")
        plt.close(fig)
        checks["figures"] = ["mode.png", "mode.svg"]  # beside checks.json (the directory is staged)
    atomic_write_text(out / "checks.json", json_dumps(checks))
    return checks


__all__ = ["KINDS", "TOLERANCES", "compute_mode", "run_checks", "write_mode_files", "write_npz"]
