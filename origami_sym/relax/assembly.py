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

The sparsity pattern is built once: every (row, column) entry of every element Hessian that
couples two free dofs is mapped to its slot in a CSR matrix over the free dofs (sorted unique
keys), so an assembly is one ``np.bincount`` of the element values.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sps

from origami_sym.barhinge import kernels
from origami_sym.barhinge.energy import Quadratic
from origami_sym.errors import BarHingeError

CONVENTIONS = ("both", "each")


def _upper_pairs(k, mirror=True):
    """(I, J, column) index lists of the upper triangle (row by row) of a k x k Hessian, with the
    strictly upper entries repeated as (J, I) when ``mirror``."""
    iu = np.triu_indices(k)
    col = np.arange(len(iu[0]))
    if not mirror:
        return iu[0], iu[1], col
    off = iu[0] != iu[1]
    return (np.concatenate([iu[0], iu[1][off]]), np.concatenate([iu[1], iu[0][off]]),
            np.concatenate([col, col[off]]))


def _dofs(vertices):
    """(n, k) vertex indices -> (n, 3k) dof indices (x, y, z per vertex)."""
    return (3 * vertices[:, :, None] + np.arange(3)).reshape(len(vertices), -1)


class System:
    """The assembled bar-and-hinge energy of ``pattern`` (reference vertices ``x``, default the
    pattern's reference) for ``model``, over the dofs not in ``clamped`` (a boolean vertex mask)."""

    def __init__(self, pattern, model, clamped=None, x=None, fold_convention="both"):
        if fold_convention not in CONVENTIONS:
            raise BarHingeError(f"fold convention must be one of {CONVENTIONS}, got {fold_convention!r}")
        for name, phi, k in (("stretching", model.phi_str, 4), ("bending", model.phi_bend, 2),
                             ("fold", model.phi_fold, 2)):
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
        clamped = np.asarray(clamped, dtype=bool).reshape(-1)
        if clamped.shape != (self.n_vertices,):
            raise BarHingeError(f"clamped mask has {clamped.size} entries, the pattern has {self.n_vertices} vertices")
        self.clamped = clamped
        free_dof = np.repeat(~clamped, 3)
        self.free = np.flatnonzero(free_dof)
        self.n_free = len(self.free)
        fmap = -np.ones(3 * self.n_vertices, dtype=np.int64)
        fmap[self.free] = np.arange(self.n_free)
        self._fmap = fmap
        cross = (self.fold_beta >= 0) & (self.fold_gamma >= 0)
        self._cross = np.flatnonzero(cross) if self.Hf[0, 1] != 0 else np.zeros(0, dtype=np.int64)
        blocks = []
        pd, hd = _dofs(self.panel_vertices), _dofs(self.hinge_vertices)
        I, J, _ = _upper_pairs(12)
        blocks.append((pd[:, I], pd[:, J]))
        I, J, _ = _upper_pairs(15)
        blocks.append((hd[:, I], hd[:, J]))
        if len(self._cross):
            b, g = hd[self.fold_beta[self._cross]], hd[self.fold_gamma[self._cross]]
            I, J = np.meshgrid(np.arange(15), np.arange(15), indexing="ij")
            I, J = I.ravel(), J.ravel()
            blocks.append((np.concatenate([b[:, I], g[:, J]], 1), np.concatenate([g[:, J], b[:, I]], 1)))
        # source of every kept entry in the concatenated element values [panel upper (n, 78),
        # hinge upper (n, 120), cross blocks (n, 450)], so that an assembly is one gather + bincount
        cols = [_upper_pairs(12)[2], _upper_pairs(15)[2], np.arange(450)]
        widths = [78, 120, 450]
        keys, src, offset = [], [], 0
        nf = self.n_free
        for (R, C), col, w in zip(blocks, cols, widths):
            fr, fc = fmap[R.ravel()], fmap[C.ravel()]
            keep = (fr >= 0) & (fc >= 0)
            keys.append(fr[keep] * nf + fc[keep])
            n_el = R.shape[0]
            src.append((offset + np.arange(n_el)[:, None] * w + col[None, :]).ravel()[keep])
            offset += n_el * w
        uniq, inverse = np.unique(np.concatenate(keys), return_inverse=True)
        self._src = np.concatenate(src)
        self._slot = inverse
        self._indices = (uniq % nf).astype(np.int32)
        self._indptr = np.searchsorted(uniq, np.arange(nf + 1) * nf).astype(np.int64)
        self.nnz = len(uniq)
        self._gdofs = (pd, hd)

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
        grad = np.bincount(pd.ravel(), gp.ravel(), n) + np.bincount(hd.ravel(), (c1[:, None] * ga).ravel(), n)
        return float(np.sum(E)) + E_fold, grad

    def derivatives(self, y):
        """Energies (E_str, E_bend, E_fold), the full gradient (3 n_vertices,), the CSR Hessian over
        the free dofs, and the per-dof sum of |element gradient| (the round-off scale of the gradient)."""
        y = np.asarray(y, dtype=float)
        E, Es, gp, hp = kernels.panel(self._panel_args(y), self.inv_lengths, self.ws, self.wb, self.Hs, self.Hb)
        angle, ga, ha = kernels.hinge(y.reshape(-1, 3)[self.hinge_vertices])
        zb, zg, hb, hg, E_fold = self._fold_coefficients(angle)
        nh = len(angle)
        c1 = np.zeros(nh)  # gradient coefficient w (Hf z)_k of each hinge
        c2 = np.zeros(nh)  # Gauss-Newton coefficient w Hf_kk
        for ids, h, k in ((self.fold_beta, hb, 0), (self.fold_gamma, hg, 1)):
            m = ids >= 0
            c1[ids[m]] += self.fold_weight[m] * h[m]
            c2[ids[m]] += self.fold_weight[m] * self.Hf[k, k]
        gh = c1[:, None] * ga
        iu = np.triu_indices(15)
        hh = c1[:, None] * ha + c2[:, None] * (ga[:, iu[0]] * ga[:, iu[1]])
        pd, hd = self._gdofs
        n = 3 * self.n_vertices
        grad = np.bincount(pd.ravel(), gp.ravel(), n) + np.bincount(hd.ravel(), gh.ravel(), n)
        scale = np.bincount(pd.ravel(), np.abs(gp).ravel(), n) + np.bincount(hd.ravel(), np.abs(gh).ravel(), n)
        values = [hp.ravel(), hh.ravel()]
        if len(self._cross):
            v = self._cross
            w = self.fold_weight[v] * self.Hf[0, 1]
            blk = w[:, None, None] * ga[self.fold_beta[v]][:, :, None] * ga[self.fold_gamma[v]][:, None, :]
            values.append(np.concatenate([blk.reshape(len(v), -1)] * 2, 1).ravel())
        data = np.bincount(self._slot, np.concatenate(values)[self._src], self.nnz)
        H = sps.csr_matrix((data, self._indices, self._indptr), shape=(self.n_free, self.n_free))
        E_bend = float(np.sum(E) - np.sum(Es))
        return (float(np.sum(Es)), E_bend, E_fold), grad, H, scale


__all__ = ["CONVENTIONS", "System"]
