"""The cell-averaged effective surface of a (relaxed) pattern and its curvature and Poisson effect.

Cell (m, n) is the 3 x 3 vertex block with centre (2m, 2n) (Fig:oridom); its average is the
mean of its four panel centroids (weights 1/16 corner, 1/8 edge, 1/4 centre), a point of the
coarse surface Y(m, n) over the lattice coordinates (m, n) (spacing l u0, l v0). Derivatives
are central differences in (m, n); the fundamental forms I, II of Y give the Gauss
curvature K = det II / det I (coordinate invariant), compared with eq:signGC: bending has
sign K = sign(-lambda_u' lambda_v') = sign(nu) (Miura nu < 0: saddle, Eggbox nu > 0: dome),
twist K < 0.

Poisson effect: the stretches of Y along the lattice directions relative to the reference,
eps_u = |Y_m| / |X_m| - 1 and eps_v = |Y_n| / |X_n| - 1, give -eps_u / eps_v, to compare with
nu(theta) of eq:PoissonsRatioDesign (the ratio of a mechanism motion), and its inverse
-eps_v / eps_u, the Poisson ratio of a stretch along u0 (the ``stretch`` scene; a mechanism
gives 1 / nu); and the normal
curvatures k_u = II(Y_m, Y_m)/I(Y_m, Y_m), k_v along the two directions give the out-of-plane
ratio -k_v / k_u. A soft bending mode of the effective theory (tau = 0) has
k_u / k_v = nu(theta) (eq:curvaturesToStrains, from the bending rows of eq:bendingTwistingModes),
i.e. -k_v / k_u = -1 / nu; an ordinary plate with in-plane Poisson ratio nu bent about v0 has
-k_v / k_u = nu instead. The principal curvatures are the eigenvalues of I^-1 II.
"""

from __future__ import annotations

import numpy as np


def cell_average(pattern, y):
    """(M, N, 3) cell averages of a vertex array y (pattern.shape + (3,))."""
    w = np.array([0.25, 0.5, 0.25])
    W = np.outer(w, w)  # bilinear weights, sum 1
    M, N = pattern.M, pattern.N
    out = np.zeros((M, N, 3))
    for a in range(3):
        for b in range(3):
            out += W[a, b] * y[a:a + 2 * M:2, b:b + 2 * N:2]
    return out


def _forms(Y):
    Ym = 0.5 * (Y[2:, 1:-1] - Y[:-2, 1:-1])
    Yn = 0.5 * (Y[1:-1, 2:] - Y[1:-1, :-2])
    Ymm = Y[2:, 1:-1] - 2 * Y[1:-1, 1:-1] + Y[:-2, 1:-1]
    Ynn = Y[1:-1, 2:] - 2 * Y[1:-1, 1:-1] + Y[1:-1, :-2]
    Ymn = 0.25 * (Y[2:, 2:] - Y[2:, :-2] - Y[:-2, 2:] + Y[:-2, :-2])
    nrm = np.cross(Ym, Yn)
    nrm /= np.linalg.norm(nrm, axis=-1, keepdims=True)
    E, F, G = (np.einsum("...i,...i", p, q) for p, q in ((Ym, Ym), (Ym, Yn), (Yn, Yn)))
    L, Mf, Nf = (np.einsum("...i,...i", nrm, p) for p in (Ymm, Ymn, Ynn))
    return Ym, Yn, (E, F, G), (L, Mf, Nf)


def effective_surface(pattern, x, y, interior=1):
    """Gauss curvature, normal curvatures and Poisson ratios of the cell-averaged surface of y
    (x the reference vertices); statistics over the cells at least ``interior`` + 1 cells from
    the border (the finite differences need one neighbour); None for fewer than 2 interior + 3 cells."""
    if min(pattern.M, pattern.N) < 2 * interior + 3:
        return None  # too few cells for centred differences away from the border
    Y, X = cell_average(pattern, y), cell_average(pattern, x)
    Ym, Yn, (E, F, G), (L, Mf, Nf) = _forms(Y)
    Xm, Xn, _, _ = _forms(X)
    K = (L * Nf - Mf**2) / (E * G - F**2)
    k_u, k_v = L / E, Nf / G
    mean = (E * Nf - 2 * F * Mf + G * L) / (2 * (E * G - F**2))
    root = np.sqrt(np.maximum(mean**2 - K, 0.0))
    k_min, k_max = mean - root, mean + root
    eps_u = np.linalg.norm(Ym, axis=-1) / np.linalg.norm(Xm, axis=-1) - 1
    eps_v = np.linalg.norm(Yn, axis=-1) / np.linalg.norm(Xn, axis=-1) - 1
    s = slice(interior, -interior) if interior else slice(None)
    K, k_u, k_v, k_min, k_max, eps_u, eps_v = (a[s, s] for a in (K, k_u, k_v, k_min, k_max, eps_u, eps_v))
    big = np.abs(eps_v) > 0.1 * np.max(np.abs(eps_v))
    along = np.abs(eps_u) > 0.1 * np.max(np.abs(eps_u))
    curved = np.abs(k_u) > 0.1 * np.max(np.abs(k_u))
    return {
        "cells": list(Y.shape[:2]),
        "gauss_curvature_median": float(np.median(K)),
        "gauss_curvature_fraction_negative": float(np.mean(K < 0)),
        "gauss_curvature_sign": int(np.sign(np.median(K))),
        "k_u_median": float(np.median(k_u)), "k_v_median": float(np.median(k_v)),
        "principal_curvatures_median": [float(np.median(k_min)), float(np.median(k_max))],
        "out_of_plane_ratio_median": float(np.median(-k_v[curved] / k_u[curved])) if curved.any() else None,
        "eps_u_median": float(np.median(eps_u)), "eps_v_median": float(np.median(eps_v)),
        "in_plane_ratio_median": float(np.median(-eps_u[big] / eps_v[big])) if big.any() else None,
        # the stretch scene's Poisson ratio, over the cells where eps_u is not small
        "stretch_ratio_median": float(np.median(-eps_v[along] / eps_u[along])) if along.any() else None,
        "stretch_ratio_of_medians": float(-np.median(eps_v) / np.median(eps_u)) if np.median(eps_u) else None,
        "arrays": {"Y": Y, "K": K},
    }


__all__ = ["cell_average", "effective_surface"]
