"""The files of a soft mode: mode.npz, checks.json and the figure.

``write_mode_files`` writes ``mode.png``/``mode.svg`` (surface coloured by Gauss curvature),
``mode.npz`` and ``checks.json`` (``origami_sym.soft_mode`` / ``write_soft_mode`` validate the
options and stage the directory).

mode.npz keys: x (n1,n2,2) reference points; y_eff (n1,n2,3); R_eff (n1,n2,3,3); theta,
zeta (= d theta/ds), kappa, tau, gauss_curvature (n1,n2); omega_u0, omega_v0 (n1,n2,3);
dy_du0 = R_eff u(theta), dy_dv0 = R_eff v(theta) (n1,n2,3) (the exact derivatives of y_eff
along u0~, v0~, eq:effPDE3); s_tilde (2,); U0 (2,2) (columns u0~, v0~).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from origami_sym.surface.plotting import gauss_curvature_grid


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
        from origami_sym.surface.plotting import mode_figure, save_figure

        # a bare Figure drawn by Agg straight into the files: no pyplot, no GUI backend, nothing to close
        fig = mode_figure(mode, mode.params.get("kind"), checks.get("energy", {}).get("E", float("nan")),
                          pyplot=False)
        save_figure(fig, out / "mode")
        checks["figures"] = ["mode.png", "mode.svg"]  # beside checks.json (the directory is staged)
    atomic_write_text(out / "checks.json", json_dumps(checks))
    return checks
