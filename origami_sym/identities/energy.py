"""Identities of the bending energy density (eq:stiffnessTensor, eq:LimBendEnergy, eq:MainLim).

The stiffness tensors are kept as K = sum_k b_k P_k (graph nodes ``K_u0``, ``K_v0``: exact
P_k in the tower, b_k exact SymPy numbers), so every identity is checked term by term
in the moduli b_k and no radical of a modulus enters the tower. Quadratic identities
are checked by polarization on all basis pairs.
"""

from __future__ import annotations

from origami_sym.algebra.tower_linalg import inverse, kernel_certificate, matmul, transpose
from origami_sym.identities.common import KERNEL as _KERNEL
from origami_sym.identities.common import TOWER as _TOWER
from origami_sym.identities.common import graph_cached
from origami_sym.identities.registry import Residuals, identity
from origami_sym.identities.sec3_local_bending import bend_kernel
from origami_sym.kinematics.exact import cross, dot

U_TERMS, V_TERMS = (1, 3), (2, 4)  # K_u0 = b1 P1 + b3 P3 acts on z_u, K_v0 = b2 P2 + b4 P4 on z_v


def _embedded(P, offset, T):
    """P_k (4 x 4 on z_u or z_v) as an 8 x 8 matrix on z = (z_u, z_v)."""
    out = [[T.zero()] * 8 for _ in range(8)]
    for i in range(4):
        for j in range(4):
            out[offset + i][offset + j] = P[i][j]
    return out


@identity("energy-kappa-quadratic", "eq:LimBendEnergy, eq:MainLim, eq:stiffnessTensor, eq:theKappaFields",
          "sum_k b_k kappa_k^2 = z_u.K_u0 z_u + z_v.K_v0 z_v for kappa = B z, z = (omega_u0, dth_u0, omega_v0, "
          "dth_v0): term by term in b_k, kappa_k(e_a) kappa_k(e_b) = (P_k)_ab on all basis pairs a <= b of R^8",
          "design", _TOWER + "; polarization on the 36 basis pairs of R^8, term by term in the moduli b_k")
@graph_cached
def _energy(g):
    B = g["B"]
    T = g["mechanism"].tower
    terms = dict(g["K_u0"].terms)
    terms.update(g["K_v0"].terms)
    items = []
    for k in range(1, 5):
        P = _embedded(terms[k], 0 if k in U_TERMS else 4, T)
        for a in range(8):
            for b in range(a, 8):
                items.append((f"kappa_{k}(e_{a}) kappa_{k}(e_{b}) = (P_{k})_{a}{b}",
                              B[k - 1][a] * B[k - 1][b], P[a][b]))
    return Residuals(items)


def stiffness_kernel(g, which):
    """A basis (4 x 2) of ker K_u0 (``which="u0"``) or ker K_v0: the z with kappa_i(z) = kappa_j(z) = 0.

    u0: kappa_1 = [omega.(t2 x t3) + dth t3.t2']/V_123, kappa_3 = [omega.(t4 x t1) + dth t1.t4']/V_314, so
    ker = span{(n23 x n41, 0), (alpha n23 + beta n41, 1)} with n_ij = t_i x t_j and (alpha, beta) solving
    omega.n23 = -t3.t2', omega.n41 = -t1.t4': a rotation about the common direction of the planes of P2 and
    P4, and a mechanism increment with its compensating rotation (the second vector is returned scaled by
    the Gram determinant |n23 x n41|^2). v0 likewise with n34, n12 and -t3'.t4, -t1'.t2."""
    m = g["mechanism"]
    t, dt, T = m.t, m.dt, m.tower
    if which == "u0":
        n1, n2 = cross(t[1], t[2]), cross(t[3], t[0])
        c1, c2 = -dot(t[2], dt[1]), -dot(t[0], dt[3])
    else:
        n1, n2 = cross(t[2], t[3]), cross(t[0], t[1])
        c1, c2 = -dot(dt[2], t[3]), -dot(dt[0], t[1])
    g11, g12, g22 = dot(n1, n1), dot(n1, n2), dot(n2, n2)
    det = g11 * g22 - g12 * g12  # = |n1 x n2|^2 > 0; z_b is scaled by it to avoid a division
    alpha, beta = g22 * c1 - g12 * c2, g11 * c2 - g12 * c1
    za = cross(n1, n2) + [T.zero()]
    zb = [alpha * x + beta * y for x, y in zip(n1, n2)] + [det]
    return transpose([za, zb])


def _kernel_items(g, which):
    K = g["K_u0"] if which == "u0" else g["K_v0"]
    B = g["B"]
    Z = stiffness_kernel(g, which)
    # P_k = B_k^T B_k (energy-kappa-quadratic), so ker P_i cap ker P_j = ker of the two B rows on z_u (z_v)
    ks = U_TERMS if which == "u0" else V_TERMS
    off = 0 if which == "u0" else 4
    rows = [B[k - 1][off:off + 4] for k in ks]
    items = kernel_certificate(f"ker K_{which}: rows kappa_{ks[0]}, kappa_{ks[1]} of B", rows, Z)
    for k, P in K.terms.items():
        items += [(f"P_{k} symmetric [{i},{j}]", P[i][j], P[j][i]) for i in range(4) for j in range(i + 1, 4)]
    return items


@identity("stiffness-kernel", "eq:stiffnessTensor",
          "K_u0 = b1 P1 + b3 P3 and K_v0 = b2 P2 + b4 P4 are symmetric with P_k = B_k^T B_k (energy-kappa-quadratic), "
          "and the common kernel of the B rows kappa_1, kappa_3 on z_u (kappa_2, kappa_4 on z_v) is exactly the "
          "explicit 2-dim space of stiffness_kernel: for b_k > 0, K_u0 and K_v0 are PSD of rank 2 with these kernels",
          "design", _KERNEL)
@graph_cached
def _stiffness_kernel(g):
    return Residuals(_kernel_items(g, "u0") + _kernel_items(g, "v0"))


@identity("energy-definite-on-micon1", "eq:MainLim, eq:micon1, eq:theKappas1",
          "B restricted to the solutions of eq:micon1 is injective: B G (4 x 4, G the eq:genParamOmega basis) has an "
          "explicit inverse, so kappa = 0 only for omega = 0, dtheta = 0 and the energy density is positive definite "
          "on compatible (omega, dtheta) when b_k > 0", "design", _TOWER + "; explicit inverse X (B G) = I")
@graph_cached
def _definite(g):
    T = g["mechanism"].tower
    BG = bend_kernel(g)[8:12]
    X = inverse(BG)
    XBG = matmul(X, BG)
    items = [(f"(X B G)[{i},{j}]", XBG[i][j], T.one() if i == j else T.zero()) for i in range(4) for j in range(4)]
    return Residuals(items)
