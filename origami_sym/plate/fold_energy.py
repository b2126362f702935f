"""The folding energy density W_fold(theta) of the uniformly folded mechanism state (remark after
Theorem 2.1; eq:foldBarHinge, eq:getBetas, eq:getGammas).

For a locally uniform mechanism state at theta every cell of the pattern is the same cell with
creases t_1..t_4(theta) (origami_sym.kinematics.numeric), so the fold energy eq:foldBarHinge per
unit reference area is the cell average

    W_fold(theta) = (1 / |u0 x v0|) sum over the four vertex types (a, b) of a cell of
                    A_ab Phi_fold(beta_ab(theta) - beta_ab(0), gamma_ab(theta) - gamma_ab(0)),

A_ab = |t_k^r x t_(k+1)^r| the reference area of the panel (i, j) the vertex (i, j) is attached to
(the panel whose area weights it in eq:foldBarHinge), Phi_fold(z) = z.H_f z / 2 (H_f default the
identity, as origami_sym.barhinge.energy.BarHingeModel), every interior vertex carrying both its
horizontal and its vertical fold angle (fold convention "both"). Independent of the cell size l:
A_ab and the cell area are both O(l^2). The bar-and-hinge energy of a sheet at cell size l carries
l^alpha_f W_fold(theta) per unit area to leading order.

The fold angles are computed here from the crease vectors directly (the panel normals of one cell),
not through the pattern code, so the bar-and-hinge E_fold of a pattern built at the mechanism state
is an independent check (tests/test_plate_fold_energy.py). Vertex (i, j) = (2m + a, 2n + b) sits at
l(m u + n v) + l (0, t1, t2, t1 + t2)[a + 2b] (origami_sym.barhinge.pattern); its horizontal crease
(i, j) -> (i+1, j) is t1 (a = 0) or -t3 (a = 1), its vertical crease (i, j) -> (i, j+1) is t2
(b = 0) or -t4 (b = 1); the panel normals are n_P1 ~ t1 x t2, n_P2 ~ t2 x t3, n_P3 ~ t3 x t4,
n_P4 ~ t4 x t1 (panel variants P1 (even, even), P2 (odd, even), P3 (odd, odd), P4 (even, odd)).
beta_ij is the signed angle from the normal of panel (i, j) to that of panel (i, j-1) about the
horizontal crease, gamma_ij from panel (i, j) to panel (i-1, j) about the vertical crease, in the
stable atan2 form of origami_sym.barhinge.energy (the printed arcsin agrees below pi/2).

The Newton solve needs W, dW/dphi and d2W/dphi2 in the plate's variable phi (theta = theta(phi),
origami_sym.plate.moduli): a Chebyshev interpolant of W(theta(phi)) (moduli.PhiInterpolant) on the
trust interval in phi, differentiated spectrally - the same construction as the plate moduli.
"""

from __future__ import annotations

import numpy as np

from origami_sym.errors import PlateError
from origami_sym.plate.moduli import PhiInterpolant

# vertex type (a, b) -> (horizontal crease, vertical crease, own panel, panel (i, j-1), panel (i-1, j)),
# creases as (index into t, sign), panels as variant index 0..3 (P1..P4)
_VERTEX_TYPES = {
    (0, 0): ((0, 1.0), (1, 1.0), 0, 3, 1),
    (1, 0): ((2, -1.0), (1, 1.0), 1, 2, 0),
    (1, 1): ((2, -1.0), (3, -1.0), 2, 1, 3),
    (0, 1): ((0, 1.0), (3, -1.0), 3, 0, 2),
}


def _signed_angle(edge, n, m):
    """atan2(e.(n x m) / |e|, n.m) along the last axis."""
    sine = np.sum(edge * np.cross(n, m), -1) / np.linalg.norm(edge, axis=-1)
    return np.arctan2(sine, np.sum(n * m, -1))


def cell_fold_angles(t):
    """beta, gamma (..., 4) of the four vertex types (order of ``vertex_types()``) for creases t (..., 4, 3)."""
    t = np.asarray(t, dtype=float)
    normals = np.stack([np.cross(t[..., k, :], t[..., (k + 1) % 4, :]) for k in range(4)], -2)
    beta, gamma = [], []
    for (h, hs), (v, vs), own, below, left in _VERTEX_TYPES.values():
        beta.append(_signed_angle(hs * t[..., h, :], normals[..., own, :], normals[..., below, :]))
        gamma.append(_signed_angle(vs * t[..., v, :], normals[..., own, :], normals[..., left, :]))
    return np.stack(beta, -1), np.stack(gamma, -1)


def vertex_types():
    return list(_VERTEX_TYPES)


def _hessian(H):
    H = np.eye(2) if H is None else np.asarray(H, dtype=float)
    if H.shape != (2, 2) or not np.all(np.isfinite(H)) or not np.allclose(H, H.T):
        raise PlateError(f"the fold Hessian must be a finite symmetric 2x2 matrix, got {H.tolist()!r}")
    if np.min(np.linalg.eigvalsh(H)) < 0:
        raise PlateError("the fold Hessian must be positive semi-definite (Phi_fold >= 0)")
    return H


class FoldEnergy:
    """W_fold(theta) of ``design`` (see the module docstring); ``fold_hessian`` H_f (2x2, default I)."""

    def __init__(self, design, fold_hessian=None, mechanism=None):
        from origami_sym.kinematics.numeric import NumericMechanism

        self.H = _hessian(fold_hessian)
        self.mechanism = mechanism or NumericMechanism(design)
        t_r = np.array(design.floats, dtype=float)
        self.areas = np.array([np.linalg.norm(np.cross(t_r[k], t_r[(k + 1) % 4])) for k in range(4)])
        self.cell_area = float(np.linalg.norm(np.cross(t_r[0] - t_r[2], t_r[1] - t_r[3])))
        self.beta0, self.gamma0 = cell_fold_angles(t_r)
        self._weights = self.areas[[spec[2] for spec in _VERTEX_TYPES.values()]] / self.cell_area
        self._interpolant = None

    def __call__(self, theta):
        """W_fold at theta (any shape, inside the mechanism interval), from the mechanism directly."""
        theta = np.asarray(theta, dtype=float)
        t = self.mechanism.state(theta.reshape(-1)).t
        beta, gamma = cell_fold_angles(t)
        z = np.stack([beta - self.beta0, gamma - self.gamma0], -1)  # (n, 4, 2)
        phi = 0.5 * np.einsum("nki,ij,nkj->nk", z, self.H, z)
        return (phi @ self._weights).reshape(theta.shape)

    # -- the interpolant in phi (for the Newton solve) ----------------------------------------------
    def fit(self, moduli):
        """Chebyshev interpolant of W(theta(phi)) on the trust interval of ``moduli`` (PlateModuli)."""
        self._interpolant = PhiInterpolant(moduli.phi_trust, lambda phi: self(moduli.theta_of_phi(phi)[0]))
        self.tail = self._interpolant.tail
        return self

    def phi_jets(self, phi):
        """W, dW/dphi, d2W/dphi2 at phi (any shape) from the interpolant of :meth:`fit`."""
        if self._interpolant is None:
            raise PlateError("FoldEnergy.phi_jets needs fit(moduli) first")
        return tuple(self._interpolant(phi))
