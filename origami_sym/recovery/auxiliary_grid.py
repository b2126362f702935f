r"""A 2D spectral solver for the auxiliary fields omega(x), xi(x), d(x) of Sec. 4.2.

The problem (Lemma LemmaCell3, eq:dSolve)
-----------------------------------------
The corrected cell-wise ansatz (eq:cellwise1-3) closes the O(l^2) intercell gaps of
Lemma LemmaCell2 (eq:gGapsIdent) when d(x) in R^3, omega(x) in R^3, xi(x) in R solve

    d_u0 d = R_eff [omega x u + xi u'] - 1/2 d_u0 [R_eff (t1 + t3)]
    d_v0 d = R_eff [omega x v + xi v'] - 1/2 d_v0 [R_eff (t2 + t4)]             (eq:dSolve)

with u = t1 - t3, v = t2 - t4, t_i = t_i(theta(x)), ' = d/dtheta and d_u0 f = grad f . u0~,
d_v0 f = grad f . v0~. Eliminating d gives the compatibility condition eq:theAuxPDE0
(d_v0 of the first line = d_u0 of the second), whose solvability is Prop. AuxPDEProp
(Appendix B, sec:ExistencePDE). Here the first-order system eq:dSolve is solved directly for
(d, omega, xi) - no elimination, no second-order PDE, no boundary conditions.

Derivation of the gap identity (checked, not copied). With y_0 = y_eff + l d (eq:cellwise1) and
y_i = y_0 + l R_eff (I + l omega x) t_i(theta + l xi) (eq:cellwise2), Taylor expansion of
g31 = y_{3, x+l u0~} - y_{1, x} (eq:theGapsDef) gives
    g31 = l (d_u0 y_eff - R_eff u) + l^2 { 1/2 d_u0^2 y_eff + d_u0 d + d_u0[R_eff t3]
          - R_eff [omega x u + xi u'] } + O(l^3),
the O(l) term vanishes by eq:effPDE3 and d_u0[R_eff t3] = 1/2 d_u0[R_eff (t1 + t3)] - 1/2 d_u0^2 y_eff
(again eq:effPDE3, d_u0 y_eff = R_eff u), so g31 = l^2 {d_u0 d + 1/2 d_u0[R_eff (t1 + t3)]
- R_eff [omega x u + xi u']} + O(l^3) as in eq:gGapsIdent; likewise g42 with v0~, t2, t4.
eq:dSolve is exactly "both braces vanish".

Local-frame reduction
---------------------
Write d = R_eff delta. By eq:effPDE3, d_u0 R_eff = R_eff (omega_u0 x), hence
d_u0 d = R_eff [d_u0 delta + omega_u0 x delta], and by the chain rule
d_u0 [R_eff (t1 + t3)] = R_eff [omega_u0 x (t1 + t3) + theta_u (t1' + t3')] with theta_u = d_u0 theta.
Multiplying eq:dSolve by R_eff^T (a rotation) gives the equivalent system

    d_u0 delta + omega_u0 x delta - omega x u - xi u' = -1/2 [omega_u0 x (t1 + t3) + theta_u (t1' + t3')]
    d_v0 delta + omega_v0 x delta - omega x v - xi v' = -1/2 [omega_v0 x (t2 + t4) + theta_v (t2' + t4')]

whose coefficients need only theta, its derivatives and omega_u0, omega_v0 (not R_eff).
These are 6 linear equations per point in 7 unknowns (delta, omega, xi); omega and xi enter
algebraically. In lattice coordinates eta, x = center + U0 eta (U0 = [u0~ | v0~]),
d_u0 = d/d eta1 and d_v0 = d/d eta2 exactly.

Non-uniqueness and the gauge
----------------------------
The system is underdetermined; its solutions form an affine space with an infinite-dimensional
linear part. Examples: (a) delta -> delta + R_eff^T c, c in R^3 constant (d -> d + c, a rigid
translation of every cell: d_u0 (R^T c) = -omega_u0 x R^T c); (b) pointwise, (omega, xi) -> (A1, A2)
= (omega x u + xi u', omega x v + xi v') is injective from R^4 into R^6 when u.u' != 0 (Lemma
LemmaPDE2), so any delta whose "defect" (d_u0 delta + omega_u0 x delta, d_v0 delta + omega_v0 x delta)
lies in that 4-dimensional range pointwise (2 scalar first-order constraints on 3 components)
can be added together with the corresponding (omega, xi). The gauge chosen here:

1. delta(center) = 0 exactly (so d(center) = 0 and y_0 = y_eff at the centre): removes (a).
2. Among all remaining solutions of the discrete equations, the one of minimal weighted norm

       sum over the 7 fields and k = (k1, k2) of exp(2 alpha1 k1 + 2 alpha2 k2) |c_k|^2,

   c_k the 2D Chebyshev coefficients on the box (the constant coefficient of delta is fixed by 1.
   and not counted). This is the discrete version of the minimal-norm solution in a Hilbert space
   of functions analytic in the Bernstein poly-ellipse exp(alpha): every admissible solution has
   |c_k| <= |z| exp(-alpha . k), i.e. the gauge itself enforces geometric decay of the Chebyshev
   tail and so spectral accuracy off the grid. alpha must not exceed the analyticity the data
   allow (then the continuous minimiser does not exist and the discrete ones do not converge as n
   grows - seen with alpha = 1 on the soft modes, whose fields have Chebyshev rate ~0.9 per
   degree), so by default ("auto", :func:`decay_alpha`) alpha_i = 1/2 of the geometric decay rate
   of the coefficient fields' Chebyshev coefficients in direction i, measured on a fixed 17 x 17
   probe grid (so the gauge does not depend on n), clipped to [0.05, 1].
   Measured: the solution then converges with n too (max change at 100 random points between
   n = 13 -> 17 -> 21: Miura bend 1e-4, 4e-6; Eggbox bend 6e-5, 2e-6; manufactured 2e-3, 4e-4).

Rejected alternatives (measured): the plain minimum l2 norm of the nodal values, whose continuous
analogue (the L^2-minimal solution) is not smooth up to the boundary: Chebyshev tails stay ~1e-4
and the off-grid residual converges only algebraically (2e-4, 6e-5, 4e-5, 2e-5 for n = 9..21,
Miura bend); Sobolev weights (1 + k1^2 + k2^2)^(s/2), s = 2, 4: existence is guaranteed but the
H^s-minimal solution has limited boundary regularity and the off-grid residual converges only
algebraically (manufactured data, s = 4: 4e-6, 3e-7, 5e-8, 8e-9 for n = 13..25; exponential
weights: 4e-6, 3e-8, 6e-10).

Discretisation
--------------
Each field is a polynomial of degree (n1 - 1, n2 - 1) in eta, represented by its Chebyshev
coefficients on the rectangle [-L1/2, L1/2] x [-L2/2, L2/2]; the six equations are collocated at
the n1 x n2 Chebyshev (extreme) points; derivatives are exact for the polynomials (Chebyshev
derivative Vandermonde matrices). The 6 N x (7 N - 3) dense system (N = n1 n2) is solved in the
weighted variables z = w c by LAPACK gelsd (SVD, minimum norm, singular values below
``rcond`` * sigma_max discarded). Cost (2 cores): n = 17 ~1 s, n = 21 ~4 s, n = 25 ~12-18 s
(SVD, O(N^3)).

Discrete solvability. The collocation matrix can be rank deficient by a few "checkerboard"
modes at the top Chebyshev degree (d/d eta1 lowers the eta1-degree, so where the algebraic
coupling is weak part of the top-degree collocation space is out of reach; measured: exactly one
such mode for the Miura and Eggbox bends, none for generic manufactured data). The component of a
smooth right-hand side along such modes is spectrally small, so the discrete residual is ~1e-15
for the soft modes tested; ``residual`` reports it and an error is raised above
``rtol`` * max|rhs|. Continuous solvability holds under the paper's hypotheses (Prop.
AuxPDEProp, which uses u.u' != 0 and v.v' != 0, Lemma SignsLemma), and is observed for generic
smooth data (arbitrary t_i, omega_u0, omega_v0 fields: full rank, off-grid residual converging
geometrically). It FAILS for degenerate coefficients: e.g. with u = v = u' = v' = 0 and
omega_u0 = omega_v0 = 0 the system is d_1 delta = g_u, d_2 delta = g_v, solvable iff
d_2 g_u = d_1 g_v; such a system gives an O(1) least-squares residual and raises
:class:`AuxiliarySolveError`.

Accuracy. The continuous equations are satisfied off the grid up to the spectral truncation
error, which is the smaller of the coefficient fields' own resolution on the grid and
~exp(-alpha n) of the gauge; ``residual_offgrid`` measures it at the (n1 - 1) x (n2 - 1) points
interlacing the Chebyshev nodes (derivatives by Chebyshev differentiation of the coefficients,
Clenshaw evaluation). Measured (box [-2, 2]^2 in eta, n = 9, 13, 17, 21): Miura bend 1.7e-4, 4.7e-6,
1.4e-7, 4.2e-9; Eggbox bend 1.3e-5, 5.7e-7, 1.7e-8, 4.1e-10; Miura mixed 5.5e-4, 2.3e-5, 1.0e-6,
4.4e-8 - the same rate as the Chebyshev tails of the modes' fields themselves - with the nodal
residual ~1e-15.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from numpy.polynomial import chebyshev as npcheb

from origami_sym.algebra.vec3 import skew as _skew
from origami_sym.recovery.auxiliary import AuxiliarySolveError

FIELDS = ("delta", "omega", "xi")
_LOCAL_KEYS = {"theta_u": (), "theta_v": (), "omega_u0": (3,), "omega_v0": (3,), "t": (4, 3), "dt": (4, 3)}
_COEFF_KEYS = {"omega_u0": (3,), "omega_v0": (3,), "u": (3,), "du": (3,), "v": (3,), "dv": (3,),
               "rhs_u": (3,), "rhs_v": (3,)}


# -- 1D Chebyshev tools ------------------------------------------------------------------------
def chebyshev_points(n):
    """The n Chebyshev extreme points cos(pi j / (n - 1)), j = 0..n-1 (descending) on [-1, 1]."""
    n = int(n)
    return np.cos(np.pi * np.arange(n) / (n - 1))


def _bary_weights(n):
    w = (-1.0) ** np.arange(n)
    w[0] *= 0.5
    w[-1] *= 0.5
    return w


def _lagrange_matrix(z, nodes, weights):
    """(P, n) values of the Lagrange basis at points z (P,) by the barycentric formula (2nd kind)."""
    diff = z[:, None] - nodes[None, :]
    hit = diff == 0.0
    diff[hit] = 1.0
    q = weights[None, :] / diff
    L = q / q.sum(axis=1, keepdims=True)
    rows = hit.any(axis=1)
    if rows.any():
        L[rows] = hit[rows].astype(float)
    return L


def _vander(z, n, der=0):
    """(P, n) matrix of T_k^(der)(z), k = 0..n-1."""
    if der == 0:
        return npcheb.chebvander(z, n - 1)
    coef = npcheb.chebder(np.eye(n), m=der, axis=0)  # (n - der, n): T_k^(der) in the T basis
    if coef.shape[0] == 0:
        return np.zeros((len(z), n))
    return npcheb.chebvander(z, coef.shape[0] - 1) @ coef


# -- the discrete solve ------------------------------------------------------------------------
@dataclass
class DiscreteSolution:
    """Result of :func:`solve`: Chebyshev coefficients ``coef`` (n1, n2, 7) of (delta, omega, xi)
    on the reference square [-1, 1]^2 (eta_i = h_i z_i), their nodal values ``values`` (n1, n2, 7),
    the max abs residual of the discrete equations, the numerical rank and max|rhs|."""

    coef: np.ndarray
    values: np.ndarray
    residual: float
    rank: int
    scale: float
    alpha: tuple | None = None


def _check_nodal(name, arr, shape):
    arr = np.asarray(arr, dtype=float)
    if arr.shape != shape:
        raise AuxiliarySolveError(f"coefficient field {name!r} has shape {arr.shape}, expected {shape}")
    bad = ~np.isfinite(arr)
    if bad.any():
        raise AuxiliarySolveError(f"coefficient field {name!r} has {int(bad.sum())} non-finite entries "
                                  "at the grid nodes (NaN/inf in the input fields)")
    return arr


PROBE_N = 17  # resolution of the probe grid on which the data's analyticity is estimated


def chebyshev_coefficients(values):
    """2D Chebyshev coefficients (n1, n2, ...) of nodal values (n1, n2, ...) at the points
    :func:`chebyshev_points` x :func:`chebyshev_points` (exact inverse of the tensor Vandermonde)."""
    values = np.asarray(values, dtype=float)
    n1, n2 = values.shape[:2]
    V1i = np.linalg.inv(_vander(chebyshev_points(n1), n1))
    V2i = np.linalg.inv(_vander(chebyshev_points(n2), n2))
    return np.einsum("ki,lj,ij...->kl...", V1i, V2i, values)


def decay_alpha(coeffs, factor=0.5, amax=1.0, amin=0.05, floor=1e-13):
    """Gauge exponents (alpha1, alpha2) from the geometric decay rate of the data's Chebyshev
    coefficients (all coefficient fields and right-hand sides at the nodes, dict of (n1, n2, 3)).

    rate_i = min over the upper half k of the degree range of -log(e_i(k)) / k, with e_i(k) the
    largest |coefficient| of degree k in direction i relative to the largest overall (clipped below
    at ``floor``); alpha_i = clip(factor * rate_i, amin, amax). The data are analytic in the
    Bernstein poly-ellipse rho_i ~ exp(rate_i); factor 1/2 leaves room for the solution to be less
    analytic than the data."""
    F = np.concatenate([np.asarray(v, dtype=float).reshape(v.shape[0], v.shape[1], -1)
                        for v in coeffs.values()], -1)
    C = np.abs(chebyshev_coefficients(F))
    top = C.max()
    rates = []
    for ax in (0, 1):
        n = C.shape[ax]
        e = C.max(axis=(1 - ax, 2)) / top if top > 0 else np.zeros(n)
        k = np.arange(max(1, n // 2), n)
        rates.append(float(np.min(-np.log(np.maximum(e[k], floor)) / k)))
    return np.clip(factor * np.array(rates), amin, amax)


def solve(coeffs, half_extent, n, alpha=None, weight=None, pin_center=True, rcond=1e-13, rtol=1e-6):
    """Solve the local-frame system at the Chebyshev nodes (see the module docstring).

    ``coeffs``: dict of nodal arrays of shape (n1, n2, 3) - "omega_u0", "omega_v0", "u", "du",
    "v", "dv" (u' = du, v' = dv) and the right-hand sides "rhs_u", "rhs_v" - at the nodes
    eta = (h1 z1_i, h2 z2_j), z = :func:`chebyshev_points`, h = ``half_extent``. Solves

        d_eta1 delta + omega_u0 x delta - omega x u - xi du = rhs_u
        d_eta2 delta + omega_v0 x delta - omega x v - xi dv = rhs_v

    in the gauge delta(0) = 0 (if ``pin_center``) + minimal weighted Chebyshev norm with weights
    exp(alpha1 k1 + alpha2 k2) (``alpha`` a number or pair; None: :func:`decay_alpha` of these
    nodal data) or ``weight(k1, k2)`` (a callable returning positive weights, overrides alpha).
    Raises :class:`AuxiliarySolveError` on bad input or when the max residual of the discrete
    equations exceeds ``rtol`` * max|rhs|.
    """
    n1, n2 = (int(k) for k in n)
    if n1 < 3 or n2 < 3:
        raise AuxiliarySolveError(f"need at least 3 Chebyshev points per direction, got n = {(n1, n2)}")
    h = np.asarray(half_extent, dtype=float)
    if h.shape != (2,) or not np.all(np.isfinite(h)) or np.any(h <= 0):
        raise AuxiliarySolveError(f"half_extent must be two finite positive numbers, got {half_extent!r}")
    missing = set(_COEFF_KEYS) - set(coeffs)
    if missing:
        raise AuxiliarySolveError(f"coefficient fields missing: {sorted(missing)}")
    c = {k: _check_nodal(k, coeffs[k], (n1, n2, 3)).reshape(-1, 3) for k in _COEFF_KEYS}
    N = n1 * n2
    z1, z2 = chebyshev_points(n1), chebyshev_points(n2)
    V1, V2 = _vander(z1, n1), _vander(z2, n2)
    G = np.kron(V1, V2)  # nodal values <- coefficients (row i*n2 + j, column k1*n2 + k2)
    G1 = np.kron(_vander(z1, n1, 1) / h[0], V2)  # d/d eta1
    G2 = np.kron(V1, _vander(z2, n2, 1) / h[1])  # d/d eta2
    k1, k2 = np.meshgrid(np.arange(n1), np.arange(n2), indexing="ij")
    if weight is not None:
        w = np.asarray(weight(k1, k2), dtype=float).ravel()
        alpha = None
        if w.shape != (n1 * n2,) or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise AuxiliarySolveError("weight(k1, k2) must return finite positive weights of shape (n1, n2)")
    else:
        alpha = decay_alpha({k: v.reshape(n1, n2, 3) for k, v in c.items()}) if alpha is None else alpha
        alpha = np.broadcast_to(np.asarray(alpha, dtype=float), (2,))
        if not np.all(np.isfinite(alpha)) or np.any(alpha < 0):
            raise AuxiliarySolveError(f"alpha must be finite and >= 0, got {alpha.tolist()}")
        w = np.exp(alpha[0] * k1.ravel() + alpha[1] * k2.ravel())
    Gs, G1s, G2s = G / w, G1 / w, G2 / w

    # B acts on z = (z_delta0, z_delta1, z_delta2, z_omega0..2, z_xi), each of length N
    B = np.zeros((6 * N, 7 * N))
    for blk, (Gd, om, a, da) in enumerate(((G1s, c["omega_u0"], c["u"], c["du"]),
                                           (G2s, c["omega_v0"], c["v"], c["dv"]))):
        Sw, Sa = _skew(om), _skew(a)  # (omega_u0 x delta)_k = Sw[k, j] delta_j; -(omega x u) = Sa omega
        for k in range(3):
            r = slice((3 * blk + k) * N, (3 * blk + k + 1) * N)
            B[r, k * N:(k + 1) * N] += Gd
            for j in range(3):
                B[r, j * N:(j + 1) * N] += Sw[:, k, j, None] * Gs
                B[r, (3 + j) * N:(4 + j) * N] += Sa[:, k, j, None] * Gs
            B[r, 6 * N:] -= da[:, k, None] * Gs
    b = np.concatenate([c["rhs_u"].T.ravel(), c["rhs_v"].T.ravel()])

    keep = np.ones(7 * N, dtype=bool)
    if pin_center:
        # delta_k(0) = sum_m a_m z_m with a_m = T_k1(0) T_k2(0) / w_m, a_0 = 1: eliminate z_0
        a = np.kron(_vander(np.zeros(1), n1), _vander(np.zeros(1), n2))[0] / w
        for k in range(3):
            p = k * N
            B[:, p + 1:p + N] -= np.outer(B[:, p], a[1:])
            keep[p] = False
    Bk = B[:, keep]
    zk, _, rank, _ = sla.lstsq(Bk, b, cond=rcond, lapack_driver="gelsd")
    z = np.zeros(7 * N)
    z[keep] = zk
    if pin_center:
        for k in range(3):
            z[k * N] = -a[1:] @ z[k * N + 1:(k + 1) * N]
    res = float(np.max(np.abs(Bk @ zk - b))) if b.size else 0.0
    scale = float(np.max(np.abs(b)))
    if not np.isfinite(res) or res > rtol * scale:
        raise AuxiliarySolveError(
            f"the auxiliary system eq:dSolve has no solution on this grid: least-squares residual "
            f"{res:.3e} > rtol * max|rhs| = {rtol:.1e} * {scale:.3e} (the coefficient fields are "
            "degenerate or the equations are inconsistent, e.g. a non-integrable gradient system)")
    coef = (z.reshape(7, N) / w).T.reshape(n1, n2, 7)
    values = np.einsum("ik,jl,klm->ijm", V1, V2, coef)
    return DiscreteSolution(coef=coef, values=values, residual=res, rank=int(rank), scale=scale,
                            alpha=None if alpha is None else tuple(float(a) for a in alpha))


def coefficients_from_local(f):
    """The coefficients of the local-frame system from the local fields of a mode:
    u = t1 - t3, v = t2 - t4 (and their theta-derivatives) and the right-hand sides
    rhs_u = -1/2 [omega_u0 x (t1 + t3) + theta_u (t1' + t3')], rhs_v likewise with t2, t4."""
    t, dt = f["t"], f["dt"]
    om_u, om_v = f["omega_u0"], f["omega_v0"]
    th_u, th_v = np.asarray(f["theta_u"])[..., None], np.asarray(f["theta_v"])[..., None]
    return {"omega_u0": om_u, "omega_v0": om_v,
            "u": t[..., 0, :] - t[..., 2, :], "du": dt[..., 0, :] - dt[..., 2, :],
            "v": t[..., 1, :] - t[..., 3, :], "dv": dt[..., 1, :] - dt[..., 3, :],
            "rhs_u": -0.5 * (np.cross(om_u, t[..., 0, :] + t[..., 2, :]) + th_u * (dt[..., 0, :] + dt[..., 2, :])),
            "rhs_v": -0.5 * (np.cross(om_v, t[..., 1, :] + t[..., 3, :]) + th_v * (dt[..., 1, :] + dt[..., 3, :]))}


def _checked_local(f, shape):
    if not isinstance(f, dict):
        raise AuxiliarySolveError(f"local_fields must return a dict, got {type(f).__name__}")
    missing = set(_LOCAL_KEYS) - set(f)
    if missing:
        raise AuxiliarySolveError(f"local_fields result lacks {sorted(missing)}")
    out = {}
    for k, tail in _LOCAL_KEYS.items():
        arr = np.asarray(f[k], dtype=float)
        if arr.shape != shape + tail:
            raise AuxiliarySolveError(f"local field {k!r} has shape {arr.shape}, expected {shape + tail}")
        bad = ~np.isfinite(arr)
        if bad.any():
            raise AuxiliarySolveError(f"local field {k!r} has {int(bad.sum())} non-finite entries")
        out[k] = arr
    return out


def mode_local_fields(mode):
    """local_fields(x) of a 1D soft mode of :func:`origami_sym.surface.presets.compute_mode`."""
    from origami_sym.kinematics.numeric import NumericMechanism

    mech = NumericMechanism(mode.design)
    s_t = np.asarray(mode.params["direction"], dtype=float)

    def local_fields(x):
        f = mode.profile.fields(np.asarray(x, dtype=float) @ s_t)
        st = mech.state(f.theta)
        return {"theta_u": f.dtheta_u0, "theta_v": f.dtheta_v0, "omega_u0": f.omega_u0,
                "omega_v0": f.omega_v0, "t": st.t, "dt": st.dt}

    return local_fields


def mode_box(mode):
    """(U0, center, half_extent) of the lattice-coordinate box around the mode's domain, with the
    extents of :func:`origami_sym.recovery.sequence.pattern_in_domain` (for a parallelogram domain
    in lattice coordinates the box is the domain)."""
    dom = mode.domain
    U0 = np.asarray(mode.coeffs.U0, dtype=float)
    lam = np.linalg.solve(U0, np.stack([dom.d1, dom.d2], axis=1))
    L1, L2 = abs(lam[0, 0]) + abs(lam[0, 1]), abs(lam[1, 0]) + abs(lam[1, 1])
    return U0, np.asarray(dom.center, dtype=float), (0.5 * L1, 0.5 * L2)


# -- the public grid object --------------------------------------------------------------------
class AuxiliaryGrid:
    """delta(x), omega(x), xi(x) solving the local-frame form of eq:dSolve on a lattice box.

    ``local_fields(x)``, x of shape (..., 2), returns a dict: "theta_u", "theta_v" (...),
    "omega_u0", "omega_v0" (..., 3), "t", "dt" (..., 4, 3) (crease vectors t_i(theta(x)) and
    their theta-derivatives). The box is x = center + U0 eta, |eta_i| <= half_extent[i], with
    n = (n1, n2) Chebyshev points. d = R_eff delta. Attributes: ``residual`` (max abs residual
    of the discrete equations), ``residual_offgrid`` (max abs residual of the continuous
    equations at the interlacing points), ``rank``, ``alpha`` (gauge exponents), ``nodes``
    (n1, n2, 2) in x, ``eta1``, ``eta2``, ``coef`` / ``values`` (n1, n2, 7): Chebyshev coefficients
    on [-1, 1]^2 / nodal values of (delta, omega, xi). ``alpha``: "auto" (:func:`decay_alpha` on a
    17 x 17 probe grid), a number or a pair; ``weight``: see :func:`solve`.
    Gauge, discretisation and accuracy: module docstring.
    """

    def __init__(self, local_fields, U0, center, half_extent, n=(17, 17), alpha="auto", weight=None,
                 pin_center=True, rcond=1e-13, rtol=1e-6):
        def coefficient_fields(x):
            return coefficients_from_local(_checked_local(local_fields(x), x.shape[:-1]))

        self._setup(coefficient_fields, U0, center, half_extent, n, alpha, weight, pin_center, rcond, rtol)

    @classmethod
    def from_coefficients(cls, coefficient_fields, U0, center, half_extent, n=(17, 17), **kw):
        """Same solver for an arbitrary system: ``coefficient_fields(x)`` returns "omega_u0",
        "omega_v0", "u", "du", "v", "dv", "rhs_u", "rhs_v", each (..., 3) (see :func:`solve`)."""
        self = cls.__new__(cls)
        opts = dict(alpha="auto", weight=None, pin_center=True, rcond=1e-13, rtol=1e-6)
        opts.update(kw)
        self._setup(coefficient_fields, U0, center, half_extent, n, **opts)
        return self

    @classmethod
    def from_mode(cls, mode, n=(17, 17), **kw):
        """The grid on the lattice box of a soft mode (:func:`mode_box`, :func:`mode_local_fields`)."""
        U0, center, h = mode_box(mode)
        return cls(mode_local_fields(mode), U0, center, h, n=n, **kw)

    def _setup(self, coefficient_fields, U0, center, half_extent, n, alpha, weight, pin_center, rcond, rtol):
        U0 = np.asarray(U0, dtype=float)
        center = np.asarray(center, dtype=float)
        if U0.shape != (2, 2) or not np.all(np.isfinite(U0)):
            raise AuxiliarySolveError(f"U0 must be a finite 2x2 matrix (columns u0~, v0~), got {U0!r}")
        if abs(np.linalg.det(U0)) <= 1e-12 * max(1.0, np.abs(U0).max()) ** 2:
            raise AuxiliarySolveError(f"U0 is singular (u0~, v0~ parallel): {U0.tolist()}")
        if center.shape != (2,) or not np.all(np.isfinite(center)):
            raise AuxiliarySolveError(f"center must be a finite point of R^2, got {center!r}")
        try:
            n1, n2 = (int(k) for k in n)
        except (TypeError, ValueError):
            raise AuxiliarySolveError(f"n must be a pair of integers, got {n!r}") from None
        h = np.asarray(half_extent, dtype=float)
        if h.shape != (2,) or not np.all(np.isfinite(h)) or np.any(h <= 0):
            raise AuxiliarySolveError(f"half_extent must be two finite positive numbers, got {half_extent!r}")
        self.U0, self.center, self.h, self.n = U0, center, h, (n1, n2)
        self._coefficient_fields = coefficient_fields
        self._z = (chebyshev_points(n1), chebyshev_points(n2))
        self._bw = (_bary_weights(n1), _bary_weights(n2))
        self.eta1, self.eta2 = h[0] * self._z[0], h[1] * self._z[1]
        E1, E2 = np.meshgrid(self.eta1, self.eta2, indexing="ij")
        self.nodes = self._to_x(np.stack([E1, E2], -1))
        coeffs = self._coefficients(self.nodes)
        if weight is None and isinstance(alpha, str):
            if alpha != "auto":
                raise AuxiliarySolveError(f"alpha must be 'auto', a number or a pair, got {alpha!r}")
            # the gauge exponents from a fixed-size probe grid, so that the gauge does not depend on n
            if (n1, n2) == (PROBE_N, PROBE_N):
                probe = coeffs
            else:
                zp = h[:, None] * chebyshev_points(PROBE_N)[None, :]
                P1, P2 = np.meshgrid(zp[0], zp[1], indexing="ij")
                probe = self._coefficients(self._to_x(np.stack([P1, P2], -1)))
            alpha = decay_alpha(probe)
        sol = solve(coeffs, h, (n1, n2), alpha=alpha, weight=weight, pin_center=pin_center, rcond=rcond,
                    rtol=rtol)
        self.alpha = sol.alpha
        self.coef, self.values = sol.coef, sol.values
        self.residual, self.rank, self.rhs_scale = sol.residual, sol.rank, sol.scale
        # off-grid check at the points interlacing the Chebyshev nodes
        m1 = h[0] * np.cos(np.pi * (np.arange(n1 - 1) + 0.5) / (n1 - 1))
        m2 = h[1] * np.cos(np.pi * (np.arange(n2 - 1) + 0.5) / (n2 - 1))
        M1, M2 = np.meshgrid(m1, m2, indexing="ij")
        r_u, r_v = self.continuous_residual(self._to_x(np.stack([M1, M2], -1)))
        self.residual_offgrid = float(max(np.abs(r_u).max(), np.abs(r_v).max()))

    # -- coordinates ---------------------------------------------------------------------------
    def _to_x(self, eta):
        return self.center + eta @ self.U0.T

    def _to_z(self, x, extrapolate):
        x = np.asarray(x, dtype=float)
        if x.shape[-1:] != (2,):
            raise AuxiliarySolveError(f"points must have shape (..., 2), got {x.shape}")
        if not np.all(np.isfinite(x)):
            raise AuxiliarySolveError("points must be finite")
        z = np.linalg.solve(self.U0, (x - self.center).reshape(-1, 2).T).T / self.h
        if not extrapolate and z.size and np.abs(z).max() > 1 + 1e-9:
            raise AuxiliarySolveError(f"point outside the lattice box |eta_i| <= {self.h.tolist()} "
                                      f"(max |eta_i|/h_i = {np.abs(z).max():.6g}); pass extrapolate=True "
                                      "to evaluate the polynomial there anyway")
        return z, x.shape[:-1]

    def _coefficients(self, x):
        shape = x.shape[:-1]
        c = self._coefficient_fields(x)
        if not isinstance(c, dict):
            raise AuxiliarySolveError(f"coefficient fields must be a dict, got {type(c).__name__}")
        out = {}
        for k in _COEFF_KEYS:
            if k not in c:
                raise AuxiliarySolveError(f"coefficient field {k!r} missing")
            arr = np.asarray(c[k], dtype=float)
            if arr.shape != shape + (3,):
                raise AuxiliarySolveError(f"coefficient field {k!r} has shape {arr.shape}, expected {shape + (3,)}")
            if not np.all(np.isfinite(arr)):
                raise AuxiliarySolveError(f"coefficient field {k!r} has {int((~np.isfinite(arr)).sum())} "
                                          "non-finite entries")
            out[k] = arr
        return out

    @staticmethod
    def _split(F, shape):
        F = F.reshape(shape + (7,))
        return F[..., :3], F[..., 3:6], F[..., 6]

    # -- evaluation ----------------------------------------------------------------------------
    def at(self, x, extrapolate=False):
        """delta (..., 3), omega (..., 3), xi (...) at points x (..., 2), by 2D barycentric
        interpolation of the nodal values."""
        z, shape = self._to_z(x, extrapolate)
        L1 = _lagrange_matrix(z[:, 0], self._z[0], self._bw[0])
        L2 = _lagrange_matrix(z[:, 1], self._z[1], self._bw[1])
        F = np.einsum("pi,pj,ijm->pm", L1, L2, self.values)
        return self._split(F, shape)

    def fields_at(self, x):
        """delta, omega, xi at in-plane points (the interface of the cell construction)."""
        return self.at(x)

    def derivatives(self, x, extrapolate=False):
        """(d_u0, d_v0) of (delta, omega, xi) at x: two tuples like :meth:`at`, from the
        Chebyshev coefficients (exact derivatives of the interpolating polynomial)."""
        z, shape = self._to_z(x, extrapolate)
        out = []
        for d1, d2 in ((1, 0), (0, 1)):
            A = _vander(z[:, 0], self.n[0], d1) / self.h[0] ** d1
            Bm = _vander(z[:, 1], self.n[1], d2) / self.h[1] ** d2
            out.append(self._split(np.einsum("pk,pl,klm->pm", A, Bm, self.coef), shape))
        return tuple(out)

    def continuous_residual(self, x, extrapolate=False):
        """Residuals (r_u, r_v), each (..., 3), of the continuous local-frame equations at x."""
        x = np.asarray(x, dtype=float)
        delta, omega, xi = self.at(x, extrapolate)
        (d1, _, _), (d2, _, _) = self.derivatives(x, extrapolate)
        c = self._coefficients(x)
        r_u = d1 + np.cross(c["omega_u0"], delta) - np.cross(omega, c["u"]) - xi[..., None] * c["du"] - c["rhs_u"]
        r_v = d2 + np.cross(c["omega_v0"], delta) - np.cross(omega, c["v"]) - xi[..., None] * c["dv"] - c["rhs_v"]
        return r_u, r_v
