"""The bar-and-hinge energy of Sec. 2.2 (eq:TotalBarHingeEnergy), vectorized.

* panel strains eq:PanelStrain (two edges and two diagonals per panel);
* bending angles eq:getBendAngles, eq:getBendAngles2;
* fold angles eq:getBetas, eq:getGammas.

Angles use the stable form atan2((d.(n x m)), n.m) instead of the printed
arcsin(d.(n x m)). Both agree for |angle| < pi/2 (n, m unit, n x m parallel to the
unit edge d), where arcsin is however ill-conditioned near pi/2; beyond pi/2 arcsin
folds the angle back to pi - angle, which matters for the fold angles of strongly
folded patterns (the Miura near theta+). Bending angles are O(l) and identical.

Evaluation. Panel rows are processed in blocks of about ``BLOCK`` panels, on contiguous
coordinate arrays (x, y, z separately), so that the few dozen temporaries stay in the CPU
caches and every vector operation is a plain SIMD loop; the reference pattern is rebuilt
per block (``Pattern.reference_rows``, bit for bit), never stored whole. Each edge vector is
formed once and shared: with a, b the bottom and left edges of a panel, c, d its right and
top edges and p, q its diagonals, n1 ~ a x b, m1 ~ d x c, n2 ~ a x c, m2 ~ d x b (the cross
products of eq:getBendAngles with the signs of their factors cancelled, bit for bit), none
of them normalized (atan2 is invariant under scaling both arguments). The strains use |a|,
|b|, |p|, |q|; the fold angles n1 of both panels and a.(n x m)/|a|. The quadratic
densities of :func:`quadratic` are summed through area-weighted Gram matrices (sum of
z z^T, one matrix product per block and panel variant).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from origami_sym.barhinge.pattern import VARIANT
from origami_sym.errors import BarHingeError

BLOCK = 1 << 14  # panels per block (measured best; larger blocks spill the L2 cache)

# Vectors are stored "extended", as (5, ...) arrays with components x, y, z, x, y: the cyclic
# shifts of a cross product are then slices, u x v = u[1:4] v[2:5] - u[2:5] v[1:4] - the
# operation order of np.cross, hence its rounding - in three calls instead of nine.


def _extended(v3):
    """(3, ...) components -> (5, ...) extended."""
    out = np.empty((5,) + v3.shape[1:])
    out[:3] = v3
    out[3:] = out[:2]
    return out


def _dot(u, v):
    return np.add.reduce(u[:3] * v[:3], axis=0)


def _norm(v):
    return np.sqrt(_dot(v, v))


def _cross(u, v, extend=True):
    out = np.empty((5 if extend else 3,) + np.broadcast_shapes(u.shape[1:], v.shape[1:]))
    np.multiply(u[1:4], v[2:5], out=out[:3])
    out[:3] -= u[2:5] * v[1:4]
    if extend:
        out[3:] = out[:2]
    return out


def _angle(d, n, m, d_norm):
    """atan2(d.(n x m) / |d|, n.m): the signed angle from n to m about d, for n, m of any positive
    lengths - scaling both arguments of atan2 leaves it unchanged, so the normals of
    eq:getNormals are never normalized."""
    sine = _dot(d, _cross(n, m, extend=False))
    sine /= d_norm
    return np.arctan2(sine, _dot(n, m))


class _Panels:
    """Edges, lengths and normals of panel rows [i0, i1) of a vertex array (..., 3), with
    the normals (and left edges) of one more row when it exists (for the gamma crease below it)."""

    def __init__(self, y, i0, i1):
        last = min(i1 + 1, y.shape[0] - 1)  # panel rows i0 .. last - 1 get normals
        Y = _extended(np.moveaxis(y[i0:last + 1], -1, 0))  # (5, rows, cols), contiguous
        self.r = i1 - i0
        H = Y[:, 1:] - Y[:, :-1]  # edges (i, j) -> (i+1, j)
        V = Y[:, :, 1:] - Y[:, :, :-1]  # edges (i, j) -> (i, j+1)
        self.Y, self.H, self.V = Y, H, V
        self.a, self.b = H[:, :, :-1], V[:, :-1]
        self.la, self.lb = _norm(self.a), _norm(self.b)
        self.n = _cross(self.a, self.b)  # n1 of eq:getNormals times |a x b|
        self._diagonals = None

    def diagonals(self):
        """p = y11 - y00, q = y01 - y10 and their lengths, panel rows [i0, i1)."""
        if self._diagonals is None:
            Y, r = self.Y, self.r
            p = Y[:3, 1:r + 1, 1:] - Y[:3, :r, :-1]
            q = Y[:3, :r, 1:] - Y[:3, 1:r + 1, :-1]
            self._diagonals = p, q, _norm(p), _norm(q)
        return self._diagonals

    def lengths(self):
        """|a|, |b|, |p|, |q|: the four bars of eq:PanelStrain."""
        _, _, lp, lq = self.diagonals()
        return self.la[:self.r], self.lb[:self.r], lp, lq

    def bending(self):
        """psi_1, psi_2 (2, r, cols)."""
        r = self.r
        p, q, lp, lq = self.diagonals()
        a, b, c, d = self.a[:, :r], self.b[:, :r], self.V[:, 1:r + 1], self.H[:, :r, 1:]
        out = np.empty((2,) + lp.shape)
        out[0] = _angle(q, self.n[:, :r], _cross(d, c), lq)
        out[1] = _angle(p, _cross(a, c), _cross(d, b), lp)
        return out

    def folds(self):
        """beta rows [i0, i1) and the gamma rows [i0, i1) that exist."""
        r, n = self.r, self.n
        beta = _angle(self.a[:, :r, 1:], n[:, :r, 1:], n[:, :r, :-1], self.la[:r, 1:])
        gamma = _angle(self.b[:, 1:], n[:, 1:], n[:, :-1], self.lb[1:])
        return beta, gamma


def _max_abs(a):
    return max(float(np.max(a)), -float(np.min(a)))


def _row_blocks(y):
    """(i0, i1) blocks of the panel rows of a vertex array y (rows, cols, 3)."""
    rows = y.shape[0] - 1
    step = 2 * max(1, BLOCK // (2 * max(1, y.shape[1] - 1)))  # even, so a pattern's blocks have even row counts
    return [(i0, min(rows, i0 + step)) for i0 in range(0, rows, step)]


def _interleave(out, values):
    """Store component-major ``values`` (k, rows, cols) into ``out`` (rows, cols, k)."""
    np.copyto(out, np.moveaxis(values, 0, -1))


def panel_strains(x, y):
    """eq:PanelStrain: (2M, 2N, 4) strains of edges (i,j)-(i+1,j), (i,j)-(i,j+1) and the
    diagonals (i,j)-(i+1,j+1), (i+1,j)-(i,j+1)."""
    out = np.empty((y.shape[0] - 1, y.shape[1] - 1, 4))
    for i0, i1 in _row_blocks(y):
        _interleave(out[i0:i1], _strains(_Panels(x, i0, i1).lengths(), _Panels(y, i0, i1).lengths()))
    return out


def _strains(ref, cur):
    out = np.empty((4,) + ref[0].shape)
    for k in range(4):
        np.subtract(cur[k], ref[k], out=out[k])
        out[k] /= ref[k]
    return out


def panel_normals(y):
    """n_{i,j,1} of eq:getNormals for every panel, (2M, 2N, 3)."""
    out = np.empty((y.shape[0] - 1, y.shape[1] - 1, 3))
    for i0, i1 in _row_blocks(y):
        n = _Panels(y, i0, i1).n[:3, :i1 - i0]
        _interleave(out[i0:i1], n / _norm(n))
    return out


def bending_angles(y):
    """(2M, 2N, 2): psi_1 (across the diagonal (i+1,j)-(i,j+1)) and psi_2 (across (i,j)-(i+1,j+1))."""
    out = np.empty((y.shape[0] - 1, y.shape[1] - 1, 2))
    for i0, i1 in _row_blocks(y):
        _interleave(out[i0:i1], _Panels(y, i0, i1).bending())
    return out


def _fold_arrays(y):
    P, Q = y.shape[0] - 1, y.shape[1] - 1
    return np.empty((P, Q - 1)), np.empty((P - 1, Q))


def fold_angles(y):
    """beta (horizontal creases, eq:getBetas) and gamma (vertical creases, eq:getGammas) at the
    vertices that have the panels they need: beta[i, j] uses panels (i, j), (i, j-1) and the
    edge (i,j)-(i+1,j); gamma[i, j] uses panels (i, j), (i-1, j) and the edge (i,j)-(i,j+1).
    Shapes (2M, 2N-1) and (2M-1, 2N) (panel index ranges i >= -1 resp. j >= -1 shifted by one)."""
    beta, gamma = _fold_arrays(y)
    for i0, i1 in _row_blocks(y):
        b, g = _Panels(y, i0, i1).folds()
        beta[i0:i1], gamma[i0:i0 + len(g)] = b, g
    return beta, gamma


class Quadratic:
    """Phi(z) = z.H z / 2 for a symmetric H (k, k), or a stack (4, k, k) picked per panel variant."""

    def __init__(self, H):
        self.H = np.asarray(H, dtype=float)

    def __call__(self, z, variant=None):
        H = self.H if variant is None else self.H[variant]
        return 0.5 * np.einsum("...i,...ij,...j->...", z, H, z)


def quadratic(H):
    """Phi(z) = z.H z / 2 for a stack of symmetric matrices H (..., k, k) applied per panel."""
    return Quadratic(H)


def _variants(parity, rows, cols):
    """Panel variants of a block whose first panel has index parities ``parity``."""
    return VARIANT[(parity[0] + np.arange(rows)) % 2][:, (parity[1] + np.arange(cols)) % 2]


def _density_sum(phi, z, parity, areas, variants):
    """sum over a block of panels of area * phi(z), z component-major (k, rows, cols); the block's
    first panel has index parities ``parity``; ``variants``: phi takes the panel variant.

    For :class:`Quadratic` densities this is 1/2 sum_ij H_ij G_ij with the area-weighted Gram
    matrix G = sum area z z^T (one matrix product), per parity class when H depends on the variant."""
    k, rows, cols = z.shape
    H = phi.H if isinstance(phi, Quadratic) else None
    if H is None or H.shape[-2:] != (k, k) or H.ndim != (3 if variants else 2):
        var = _variants(parity, rows, cols)
        zz = np.moveaxis(z, 0, -1)
        return float(np.sum(areas[var] * (phi(zz, var) if variants else phi(zz))))
    if not variants:
        G = (z * areas[_variants(parity, rows, cols)]).reshape(k, -1) @ z.reshape(k, -1).T
        return 0.5 * float(np.sum(H * G))
    total = 0.0
    for a in (0, 1):
        for b in (0, 1):
            zc = z[:, a::2, b::2].reshape(k, -1)
            v = VARIANT[(parity[0] + a) % 2, (parity[1] + b) % 2]
            total += areas[v] * 0.5 * float(np.sum(H[v] * (zc @ zc.T)))
    return total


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
            raise BarHingeError(f"alpha_s must lie in (-4, -2) (eq:alphaAssumptions), got {self.alpha_s}")
        if self.alpha_f <= 0:
            raise BarHingeError(f"alpha_f must be > 0 (eq:alphaAssumptions), got {self.alpha_f}")
        self.phi_str = self.phi_str or quadratic(np.eye(4))
        self.phi_bend = self.phi_bend or quadratic(self.bending_hessians)
        self.phi_fold = self.phi_fold or quadratic(np.eye(2))


def energies(pattern, y, model: BarHingeModel, arrays=True):
    """E_str, E_bend, E_fold of eq:TotalBarHingeEnergy, max_abs_strain, max_abs_psi and (unless
    ``arrays=False``, which saves 10 numbers per panel of memory) the strain/angle fields."""
    if not np.all(np.isfinite(y)):
        raise BarHingeError("deformed vertex positions contain non-finite values")
    if y.shape != pattern.shape + (3,):
        raise BarHingeError(f"deformed vertices have shape {y.shape}, the pattern needs {pattern.shape + (3,)}")
    ell = pattern.ell
    t = pattern.t_r
    areas = ell**2 * np.array([np.linalg.norm(np.cross(t[k], t[(k + 1) % 4])) for k in range(4)])
    P, Q = 2 * pattern.M, 2 * pattern.N
    if arrays:
        eps, psi = np.empty((P, Q, 4)), np.empty((P, Q, 2))
        (beta, gamma), (beta0, gamma0) = _fold_arrays(y), _fold_arrays(y)
    out = {"E_str": 0.0, "E_bend": 0.0, "E_fold": 0.0, "max_abs_strain": 0.0, "max_abs_psi": 0.0}
    carry = None  # the last gamma - gamma0 row of the previous block
    for i0, i1 in _row_blocks(y):
        # the reference rows are rebuilt per block (bit for bit pattern.reference()), never stored whole
        ref = _Panels(pattern.reference_rows(i0, min(i1 + 1, P) + 1), 0, i1 - i0)
        cur = _Panels(y, i0, i1)
        strain, bend = _strains(ref.lengths(), cur.lengths()), cur.bending()
        parity = ((i0 - 1) % 2, 1)  # panel (i, j) has index i = row - 1, j = column - 1
        out["E_str"] += _density_sum(model.phi_str, strain, parity, areas, False)
        out["E_bend"] += _density_sum(model.phi_bend, bend, parity, areas, True)
        out["max_abs_strain"] = max(out["max_abs_strain"], _max_abs(strain))
        out["max_abs_psi"] = max(out["max_abs_psi"], _max_abs(bend))
        (b, g), (b0, g0) = cur.folds(), ref.folds()
        if arrays:
            _interleave(eps[i0:i1], strain)
            _interleave(psi[i0:i1], bend)
            beta[i0:i1], gamma[i0:i0 + len(g)], beta0[i0:i1], gamma0[i0:i0 + len(g)] = b, g, b0, g0
        # fold energy per interior vertex f (beta row f + 1, gamma row f, area of panel (f+1, j+1)),
        # for the rows f whose beta and gamma are both known now: f0 = i0 - 1 (carried) .. i1 - 2
        dg = g - g0
        rows_g = dg if carry is None else np.concatenate([carry[None], dg])
        f0, f1 = max(i0 - 1, 0), min(i1 - 1, P - 1)
        if f1 > f0:
            dfold = np.stack([(b - b0)[f0 + 1 - i0:f1 + 1 - i0], rows_g[:f1 - f0, 1:]])
            out["E_fold"] += _density_sum(model.phi_fold, dfold, (f0 % 2, 0), areas, False)
        carry = dg[-1] if len(dg) else None
    out["E_str"] *= ell**model.alpha_s
    out["E_bend"] *= ell**model.alpha_b
    out["E_fold"] *= ell**model.alpha_f
    if arrays:
        out.update(strain=eps, psi=psi, beta=beta, gamma=gamma, beta0=beta0, gamma0=gamma0)
    return out
