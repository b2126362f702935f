"""The bar-and-hinge energy of Sec. 2.2 (eq:TotalBarHingeEnergy), fully vectorized.

* panel strains eq:PanelStrain (two edges and two diagonals per panel);
* bending angles eq:getBendAngles, eq:getBendAngles2;
* fold angles eq:getBetas, eq:getGammas.

Angles use the stable form atan2((d.(n x m)), n.m) instead of the printed
arcsin(d.(n x m)). Both agree for |angle| < pi/2 (n, m unit, n x m parallel to the
unit edge d), where arcsin is however ill-conditioned near pi/2; beyond pi/2 arcsin
folds the angle back to pi - angle, which matters for the fold angles of strongly
folded patterns (the Miura near theta+). Bending angles are O(l) and identical.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def _unit(x):
    return x / np.linalg.norm(x, axis=-1, keepdims=True)


def _signed_angle(d, n, m):
    """atan2(d.(n x m), n.m) for unit d, n, m (the stable form of arcsin(d.(n x m)))."""
    return np.arctan2(np.einsum("...i,...i", d, np.cross(n, m)), np.einsum("...i,...i", n, m))


def _corners(y):
    """y_{i,j}, y_{i+1,j}, y_{i,j+1}, y_{i+1,j+1} for every panel (arrays (2M, 2N, 3))."""
    return y[:-1, :-1], y[1:, :-1], y[:-1, 1:], y[1:, 1:]


def panel_strains(x, y):
    """eq:PanelStrain: (2M, 2N, 4) strains of edges (i,j)-(i+1,j), (i,j)-(i,j+1) and the
    diagonals (i,j)-(i+1,j+1), (i+1,j)-(i,j+1)."""
    out = []
    cx, cy = _corners(x), _corners(y)
    for a, b in ((0, 1), (0, 2), (0, 3), (1, 2)):
        ref = np.linalg.norm(cx[b] - cx[a], axis=-1)
        out.append((np.linalg.norm(cy[b] - cy[a], axis=-1) - ref) / ref)
    return np.stack(out, axis=-1)


def panel_normals(y):
    """n_{i,j,1} of eq:getNormals for every panel, (2M, 2N, 3)."""
    y00, y10, y01, _ = _corners(y)
    return _unit(np.cross(y10 - y00, y01 - y00))


def bending_angles(y):
    """(2M, 2N, 2): psi_1 (across the diagonal (i+1,j)-(i,j+1)) and psi_2 (across (i,j)-(i+1,j+1))."""
    y00, y10, y01, y11 = _corners(y)
    n1 = _unit(np.cross(y10 - y00, y01 - y00))
    m1 = _unit(np.cross(y01 - y11, y10 - y11))
    psi1 = _signed_angle(_unit(y01 - y10), n1, m1)
    n2 = _unit(np.cross(y11 - y10, y00 - y10))
    m2 = _unit(np.cross(y00 - y01, y11 - y01))
    psi2 = _signed_angle(_unit(y11 - y00), n2, m2)
    return np.stack([psi1, psi2], axis=-1)


def fold_angles(y):
    """beta (horizontal creases, eq:getBetas) and gamma (vertical creases, eq:getGammas) at the
    vertices that have the panels they need: beta[i, j] uses panels (i, j), (i, j-1) and the
    edge (i,j)-(i+1,j); gamma[i, j] uses panels (i, j), (i-1, j) and the edge (i,j)-(i,j+1).
    Shapes (2M, 2N-1) and (2M-1, 2N) (panel index ranges i >= -1 resp. j >= -1 shifted by one)."""
    n = panel_normals(y)
    e_h = _unit(y[1:, :-1] - y[:-1, :-1])  # edge (i,j)->(i+1,j) for panels (i,j)
    e_v = _unit(y[:-1, 1:] - y[:-1, :-1])  # edge (i,j)->(i,j+1)
    beta = _signed_angle(e_h[:, 1:], n[:, 1:], n[:, :-1])
    gamma = _signed_angle(e_v[1:, :], n[1:, :], n[:-1, :])
    return beta, gamma


def quadratic(H):
    """Phi(z) = z.H z / 2 for a stack of symmetric matrices H (..., k, k) applied per panel."""
    H = np.asarray(H, dtype=float)
    return lambda z, variant=None: 0.5 * np.einsum("...i,...ij,...j->...", z, H if variant is None else H[variant], z)


@dataclass
class BarHingeModel:
    """Energy densities and exponents (eq:alphaAssumptions: alpha_s in (-4,-2), alpha_b = -2, alpha_f > 0).

    Defaults: quadratic densities, identity stretching Hessian, per-variant bending
    Hessians (4, 2, 2) (default identity, as in ``tensors.bending.DEFAULT_HESSIAN``) and
    unit fold stiffness.
    """

    alpha_s: float = -3.0
    alpha_b: float = -2.0
    alpha_f: float = 1.0
    phi_str: object = None
    phi_bend: object = None
    phi_fold: object = None
    bending_hessians: np.ndarray = field(default_factory=lambda: np.stack([np.eye(2)] * 4))

    def __post_init__(self):
        if not -4 < self.alpha_s < -2:
            raise ValueError(f"alpha_s must lie in (-4, -2) (eq:alphaAssumptions), got {self.alpha_s}")
        if self.alpha_f <= 0:
            raise ValueError(f"alpha_f must be > 0 (eq:alphaAssumptions), got {self.alpha_f}")
        self.phi_str = self.phi_str or quadratic(np.eye(4))
        self.phi_bend = self.phi_bend or quadratic(self.bending_hessians)
        self.phi_fold = self.phi_fold or quadratic(np.eye(2))


def energies(pattern, y, model: BarHingeModel):
    """E_str, E_bend, E_fold of eq:TotalBarHingeEnergy and the strain/angle fields."""
    x = pattern.reference()
    if not np.all(np.isfinite(y)):
        raise ValueError("deformed vertex positions contain non-finite values")
    if y.shape != x.shape:
        raise ValueError(f"deformed vertices have shape {y.shape}, the pattern needs {x.shape}")
    ell = pattern.ell
    area = pattern.panel_areas()
    variant = pattern.panel_variants()
    eps = panel_strains(x, y)
    psi = bending_angles(y)
    beta, gamma = fold_angles(y)
    beta0, gamma0 = fold_angles(x)
    # fold energy per vertex with both a beta and a gamma crease: interior vertices
    dfold = np.stack([(beta - beta0)[1:, :], (gamma - gamma0)[:, 1:]], axis=-1)
    E_str = np.sum(area * ell**model.alpha_s * model.phi_str(eps))
    E_bend = np.sum(area * ell**model.alpha_b * model.phi_bend(psi, variant))
    E_fold = np.sum(area[1:, 1:] * ell**model.alpha_f * model.phi_fold(dfold))
    return {"E_str": float(E_str), "E_bend": float(E_bend), "E_fold": float(E_fold),
            "strain": eps, "psi": psi, "beta": beta, "gamma": gamma, "beta0": beta0, "gamma0": gamma0}
