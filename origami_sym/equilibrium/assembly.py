"""Sparse assembly of the bar-and-hinge energy of eq:TotalBarHingeEnergy on a pattern.

Elements (generated kernels, :mod:`origami_sym.barhinge.kernels`): one panel per panel (i, j)
(strains and bending, eq:PanelStrain, eq:getBendAngles, eq:getBendAngles2) and one hinge per
crease angle beta_{i,j} (eq:getBetas) and gamma_{i,j} (eq:getGammas). The fold density of
eq:foldBarHinge, w/2 z.Hf z with z = (beta - beta0, gamma - gamma0) and w = A_{i,j} l^alpha_f,
is composed from the hinge jets by the chain rule: gradient w (Hf z)_k grad(angle_k), Hessian
w [Hf_kl grad_k grad_l^T + (Hf z)_k Hess(angle_k)].

Fold boundary convention (``fold_convention``):

* ``"both"`` (eq:foldBarHinge as printed, and :func:`origami_sym.barhinge.energy.energies`): a
  vertex carries fold energy only where both beta_{i,j} and gamma_{i,j} exist, i.e. the
  vertices (i, j) with panels (i, j), (i, j-1) and (i-1, j); the creases of the first vertex
  row and column (beta at i = -1, gamma at j = -1 in the labels of Fig:oridom) are free hinges;
* ``"each"``: every existing angle counts, a missing partner entering as 0.

The sparsity pattern is built once per clamp set, at the first Hessian assembly, as 3 x 3 blocks
over pairs of free vertices (:mod:`.blocks`: int32 block numbers per element vertex pair, no
per-entry keys and no sort). Symmetric (upper) assembly: every upper-triangle entry (i <= j) of
every element Hessian lands in the upper block of its two vertices (mirrored when their global
order is reversed), so an assembly sums only the element upper triangles, chunk by chunk of
elements (numba loop when installed, else np.bincount), and the full CSR matrix over the free dofs
is one gather of the upper sums through a precomputed map.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sps

from origami_sym.barhinge import kernels
from origami_sym.barhinge.energy import Quadratic
from origami_sym.equilibrium.blocks import CHUNK, BlockPattern, Kind, scatter
from origami_sym.errors import BarHingeError

CONVENTIONS = ("both", "each")


def _scatter_loop(slots, values, out):
    for e in range(values.shape[0]):
        for j in range(values.shape[1]):
            out[slots[e, j]] += values[e, j]


_COMPILED_SCATTER = []


def scatter_add(slots, values, n):
    """sum of ``values`` (n_el, k) into ``n`` bins by ``slots`` (n_el, k): np.bincount over the
    flattened arrays, or the same loop compiled by numba when available (no flattening copy of
    strided element arrays; the same order of additions, so the same sums bit for bit)."""
    out = np.zeros(n)
    _accumulate(slots, values, out)
    return out


def _dofs(vertices):
    """(n, k) vertex indices -> (n, 3k) dof indices (x, y, z per vertex)."""
    return (3 * vertices[:, :, None] + np.arange(3)).reshape(len(vertices), -1)


class System:
    """The assembled bar-and-hinge energy of ``pattern`` (reference vertices ``x``, default the
    pattern's reference) for ``model``, over the dofs not in ``clamped`` (a boolean vertex mask)."""

    def __init__(self, pattern, model, clamped=None, x=None, fold_convention="both"):
        if fold_convention not in CONVENTIONS:
            raise BarHingeError(f"fold convention must be one of {CONVENTIONS}, got {fold_convention!r}")
        for name, phi in (("stretching", model.phi_str), ("bending", model.phi_bend), ("fold", model.phi_fold)):
            if not isinstance(phi, Quadratic):
                raise BarHingeError(f"the solver's kernels need quadratic densities; the {name} density is {phi!r}")
        self.pattern, self.model, self.fold_convention = pattern, model, fold_convention
        x = pattern.reference() if x is None else np.asarray(x, dtype=float)
        if x.shape != pattern.shape + (3,):
            raise BarHingeError(f"reference vertices have shape {x.shape}, the pattern needs {pattern.shape + (3,)}")
        self.x = x
        n1, n2 = pattern.shape
        self.n_vertices = n1 * n2
        idx = np.arange(self.n_vertices).reshape(n1, n2)
        ell = pattern.ell
        # -- panels ------------------------------------------------------------------------
        self.panel_vertices = np.stack([idx[:-1, :-1], idx[1:, :-1], idx[:-1, 1:], idx[1:, 1:]], -1).reshape(-1, 4)
        variants = pattern.panel_variants().ravel()
        areas = pattern.panel_areas().ravel()
        X = x.reshape(-1, 3)[self.panel_vertices]
        bars = [X[:, 1] - X[:, 0], X[:, 2] - X[:, 0], X[:, 3] - X[:, 0], X[:, 2] - X[:, 1]]
        self.inv_lengths = 1.0 / np.stack([np.linalg.norm(b, axis=-1) for b in bars], axis=-1)
        self.ws = areas * ell**model.alpha_s
        self.wb = areas * ell**model.alpha_b
        Hb = np.asarray(model.phi_bend.H, dtype=float)
        self.Hb = Hb[variants] if Hb.ndim == 3 else Hb
        self.Hs = np.asarray(model.phi_str.H, dtype=float)
        if self.Hs.shape != (4, 4):
            raise BarHingeError(f"stretching Hessian must be 4 x 4 (one per panel type is not supported), got {self.Hs.shape}")
        self.Hf = np.asarray(model.phi_fold.H, dtype=float)
        if self.Hf.shape != (2, 2):
            raise BarHingeError(f"fold Hessian must be 2 x 2, got {self.Hf.shape}")
        kernels.panel_corners_check(X)
        # -- hinges: beta at (r, c), r < n1-1, 1 <= c < n2-1; gamma at 1 <= r < n1-1, c < n2-1 --
        r, c = np.meshgrid(np.arange(n1 - 1), np.arange(1, n2 - 1), indexing="ij")
        beta = np.stack([idx[r, c], idx[r + 1, c], idx[r, c + 1], idx[r, c - 1], idx[r + 1, c - 1]], -1)
        r, c = np.meshgrid(np.arange(1, n1 - 1), np.arange(n2 - 1), indexing="ij")
        gamma = np.stack([idx[r, c], idx[r, c + 1], idx[r + 1, c], idx[r - 1, c], idx[r - 1, c + 1]], -1)
        self.n_beta = beta.shape[0] * beta.shape[1]
        self.hinge_vertices = np.concatenate([beta.reshape(-1, 5), gamma.reshape(-1, 5)])
        self.angle0 = kernels.hinge_check(x.reshape(-1, 3)[self.hinge_vertices])
        # fold terms: vertex (r, c) -> its beta and gamma hinge (-1 when missing) and weight
        beta_id = -np.ones((n1, n2), dtype=np.int64)
        gamma_id = -np.ones((n1, n2), dtype=np.int64)
        beta_id[:n1 - 1, 1:n2 - 1] = np.arange(self.n_beta).reshape(n1 - 1, n2 - 2)
        gamma_id[1:n1 - 1, :n2 - 1] = self.n_beta + np.arange(len(self.hinge_vertices) - self.n_beta).reshape(n1 - 2, n2 - 1)
        rows = slice(1, n1 - 1) if fold_convention == "both" else slice(0, n1 - 1)
        cols = slice(1, n2 - 1) if fold_convention == "both" else slice(0, n2 - 1)
        fb, fg = beta_id[rows, cols].ravel(), gamma_id[rows, cols].ravel()
        w = pattern.panel_areas()[rows, cols].ravel() * ell**model.alpha_f
        keep = (fb >= 0) | (fg >= 0)
        self.fold_beta, self.fold_gamma, self.fold_weight = fb[keep], fg[keep], w[keep]
        self.set_clamped(np.zeros(self.n_vertices, bool) if clamped is None else clamped)

    # -- dofs and the sparsity pattern ---------------------------------------------------------
    def set_clamped(self, clamped):
        """Clamp the vertices of the boolean vertex mask ``clamped``; the sparsity pattern over the
        remaining dofs is built at the first Hessian assembly (not twice when a constructor's
        default mask is replaced before any assembly)."""
        clamped = np.asarray(clamped, dtype=bool).reshape(-1)
        if clamped.shape != (self.n_vertices,):
            raise BarHingeError(f"clamped mask has {clamped.size} entries, the pattern has {self.n_vertices} vertices")
        self.clamped = clamped
        self.free = np.flatnonzero(np.repeat(~clamped, 3))
        self.n_free = len(self.free)
        cross = (self.fold_beta >= 0) & (self.fold_gamma >= 0)
        self._cross = np.flatnonzero(cross) if self.Hf[0, 1] != 0 else np.zeros(0, dtype=np.int64)
        self._gdofs = (_dofs(self.panel_vertices).astype(np.int32), _dofs(self.hinge_vertices).astype(np.int32))
        self._kinds = None

    def _pattern(self):
        """The block pattern (:mod:`.blocks`) and the full CSR structure, built once per clamp set."""
        if self._kinds is None:
            kinds = [Kind(self.panel_vertices), Kind(self.hinge_vertices)]
            if len(self._cross):
                kinds.append(Kind(self.hinge_vertices[self.fold_beta[self._cross]],
                                  self.hinge_vertices[self.fold_gamma[self._cross]]))
            blocks = BlockPattern(self.n_vertices, self.clamped, kinds)
            self._blocks = (blocks.block_row.astype(np.int32), blocks.block_col.astype(np.int32))
            self._n_sums = 9 * blocks.n_blocks
            self._block_pattern, self._csr = blocks, None
            self._kinds = kinds
        if self._csr is None:
            self._csr = self._block_pattern.csr_structure()
            self._indptr, self._indices, self._full_from_upper = self._csr
        return self._kinds

    def release_csr(self):
        """Drop the full CSR's index arrays and gather map (8 bytes per entry) until the next
        assembly rebuilds them: for Newton while a large factor is alive."""
        self._csr = self._indptr = self._indices = self._full_from_upper = None

    def block_pattern(self):
        """(rows, cols): the upper 3 x 3 blocks (row <= col) of the Hessian over free-vertex ranks."""
        self._pattern()
        return self._blocks

    @property
    def nnz(self):
        """Stored entries of the full CSR Hessian over the free dofs."""
        self._pattern()
        return int(self._indptr[-1])

    # -- evaluation ----------------------------------------------------------------------------
    def _panel_args(self, y):
        return y.reshape(-1, 3)[self.panel_vertices]

    def _fold_coefficients(self, angle):
        """Per hinge: d = angle - angle0; per fold term z, Hf z; energy."""
        d = angle - self.angle0
        zb = np.where(self.fold_beta >= 0, d[self.fold_beta], 0.0)
        zg = np.where(self.fold_gamma >= 0, d[self.fold_gamma], 0.0)
        Hf = self.Hf
        hb = Hf[0, 0] * zb + Hf[0, 1] * zg
        hg = Hf[1, 0] * zb + Hf[1, 1] * zg
        energy = 0.5 * float(np.sum(self.fold_weight * (zb * hb + zg * hg)))
        return zb, zg, hb, hg, energy

    def energy(self, y):
        """(E_str, E_bend, E_fold) from the angle and strain formulas in NumPy (no derivatives)."""
        y = np.asarray(y, dtype=float)
        Y = self._panel_args(y)
        psi = kernels.panel_corners_check(Y)
        b = [Y[:, 1] - Y[:, 0], Y[:, 2] - Y[:, 0], Y[:, 3] - Y[:, 0], Y[:, 2] - Y[:, 1]]
        eps = np.stack([np.linalg.norm(v, axis=-1) for v in b], -1) * self.inv_lengths - 1
        E_str = 0.5 * float(np.sum(self.ws * np.einsum("ni,ij,nj->n", eps, self.Hs, eps)))
        Hb = self.Hb if self.Hb.ndim == 3 else np.broadcast_to(self.Hb, (len(psi), 2, 2))
        E_bend = 0.5 * float(np.sum(self.wb * np.einsum("ni,nij,nj->n", psi, Hb, psi)))
        angle = kernels.hinge_check(y.reshape(-1, 3)[self.hinge_vertices])
        return E_str, E_bend, self._fold_coefficients(angle)[-1]

    def gradient(self, y):
        """Total energy and full gradient (3 n_vertices,) from the first-order kernels (no Hessian)."""
        y = np.asarray(y, dtype=float)
        E, _, gp = kernels.panel_grad(self._panel_args(y), self.inv_lengths, self.ws, self.wb, self.Hs, self.Hb)
        angle, ga = kernels.hinge_grad(y.reshape(-1, 3)[self.hinge_vertices])
        _, _, hb, hg, E_fold = self._fold_coefficients(angle)
        c1 = np.zeros(len(angle))
        for ids, h in ((self.fold_beta, hb), (self.fold_gamma, hg)):
            m = ids >= 0
            c1[ids[m]] += self.fold_weight[m] * h[m]
        pd, hd = self._gdofs
        n = 3 * self.n_vertices
        grad = scatter_add(pd, gp, n) + scatter_add(hd, c1[:, None] * ga, n)
        return float(np.sum(E)) + E_fold, grad

    def derivatives(self, y):
        """Energies (E_str, E_bend, E_fold), the full gradient (3 n_vertices,), the CSR Hessian over
        the free dofs, and the per-dof sum of |element gradient| (the round-off scale of the gradient).

        The element kernels run on chunks of CHUNK elements, each scattered before the next is
        evaluated: no (elements x 78 / 120) arrays of the whole pattern are alive at once."""
        y = np.asarray(y, dtype=float)
        kinds = self._pattern()
        Yv = y.reshape(-1, 3)
        Yh = Yv[self.hinge_vertices]
        angle = kernels.hinge_check(Yh)
        del Yh
        kernels.panel_corners_check(self._panel_args(y))
        zb, zg, hb, hg, E_fold = self._fold_coefficients(angle)
        nh = len(angle)
        c1 = np.zeros(nh)  # gradient coefficient w (Hf z)_k of each hinge
        c2 = np.zeros(nh)  # Gauss-Newton coefficient w Hf_kk
        for ids, h, k in ((self.fold_beta, hb, 0), (self.fold_gamma, hg, 1)):
            m = ids >= 0
            c1[ids[m]] += self.fold_weight[m] * h[m]
            c2[ids[m]] += self.fold_weight[m] * self.Hf[k, k]
        pd, hd = self._gdofs
        n = 3 * self.n_vertices
        grad, scale, sums = np.zeros(n), np.zeros(n), np.zeros(self._n_sums)
        E_total = E_str = 0.0
        Hb3 = self.Hb.ndim == 3
        for s in _chunks(len(self.panel_vertices)):
            E, Es, gp, hp = kernels.panel(Yv[self.panel_vertices[s]], self.inv_lengths[s], _part(self.ws, s),
                                          _part(self.wb, s), self.Hs, self.Hb[s] if Hb3 else self.Hb, check=False)
            E_total, E_str = E_total + float(np.sum(E)), E_str + float(np.sum(Es))
            _accumulate(pd[s], gp, grad)
            _accumulate(pd[s], np.abs(gp), scale)
            scatter(kinds[0], hp, sums, s.start)
        for s in _chunks(nh):
            # the generated hinge kernel applies the weights while the chunk is in cache
            _, gh, hh = kernels.hinge(Yv[self.hinge_vertices[s]], check=False, c1=c1[s], c2=c2[s])
            _accumulate(hd[s], gh, grad)
            _accumulate(hd[s], np.abs(gh), scale)
            scatter(kinds[1], hh, sums, s.start)
        if len(self._cross):
            v = self._cross
            w = self.fold_weight[v] * self.Hf[0, 1]
            for s in _chunks(len(v)):
                # gh = c1 grad(angle): the cross block needs the unweighted gradients
                _, gb = kernels.hinge_grad(Yv[self.hinge_vertices[self.fold_beta[v[s]]]], check=False)
                _, gg = kernels.hinge_grad(Yv[self.hinge_vertices[self.fold_gamma[v[s]]]], check=False)
                blk = w[s, None, None] * gb[:, :, None] * gg[:, None, :]
                scatter(kinds[2], blk.reshape(len(blk), -1), sums, s.start)
        data = sums[self._full_from_upper]
        del sums
        H = sps.csr_matrix((data, self._indices, self._indptr), shape=(self.n_free, self.n_free))
        return (E_str, E_total - E_str, E_fold), grad, H, scale


def _chunks(n):
    return [slice(k, min(k + CHUNK, n)) for k in range(0, n, CHUNK)]


def _part(w, s):
    return w[s] if np.ndim(w) else w


def _accumulate(slots, values, out):
    """out += the sums of ``values`` (n_el, k) by dof ``slots`` (n_el, k) (see :func:`scatter_add`)."""
    if not _COMPILED_SCATTER:
        _COMPILED_SCATTER.append(kernels.jit(_scatter_loop))
    loop = _COMPILED_SCATTER[0]
    if loop is None:
        out += np.bincount(slots.ravel(), np.ascontiguousarray(values).ravel(), len(out))
    else:
        loop(slots, values, out)


__all__ = ["CONVENTIONS", "System", "scatter_add"]
