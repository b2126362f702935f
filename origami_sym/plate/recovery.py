"""The 1D soft modes of Appendix C as boundary data of the plate (verification case (a)).

A soft mode (origami_sym.surface: the Fig. 9 presets for the Miura and the Eggbox, the generic
design's) satisfies both constraints of A_ori exactly, so imposed on the whole boundary of its
domain it is an admissible state of the relaxed plate with zero penalty and plate energy E_eff.

Its jet, in lattice directions (d_u0 = u0~ . grad, eq:effectiveDecomp, eq:rotDerivatives):
d_u0 y = R u, d_v0 y = R v, and

    d_u0 d_u0 y = R (omega_u0 x u + (d_u0 theta) u'),  d_v0 d_u0 y = R (omega_v0 x u + (d_v0 theta) u'),
    d_v0 d_v0 y = R (omega_v0 x v + (d_v0 theta) v'),

with d_u0 theta = a zeta, d_v0 theta = b zeta (theta = theta(s), s = x . s~, a = u0~ . s~,
b = v0~ . s~); Cartesian derivatives follow from grad = U0^-T (d_u0, d_v0).
"""

from __future__ import annotations

import numpy as np

from origami_sym.plate import mesh as meshes


def mode_and_mesh(design, kind, n):
    from origami_sym.surface.presets import compute_mode

    mode = compute_mode(design, kind, n=(9, 9))
    dom = mode.domain
    U = np.stack([dom.d1, dom.d2], axis=1)
    pm = meshes.parallelogram(U, n, (1.0, 1.0), origin=dom.origin)
    return mode, pm


class ModeJet:
    def __init__(self, mode):
        from origami_sym.surface.fields1d import LineFields

        self.mode = mode
        self.lines = LineFields(mode)
        self.s_t = np.asarray(mode.params["direction"], dtype=float)
        self.a, self.b = mode.profile.a, mode.profile.b
        self.U0 = mode.coeffs.U0
        self.Uinv = np.linalg.inv(self.U0)

    def theta(self, x):
        return self.mode.cheb(np.asarray(x).T @ self.s_t)["theta"]

    def __call__(self, x):
        """y (3, n), F (3, 2, n), H (3, 2, 2, n) at points x (2, n)."""
        pts = np.asarray(x, dtype=float).T
        R, y = self.lines.at(pts)
        f = self.mode.cheb(pts @ self.s_t)
        c = self.mode.coeffs.evaluate(f["theta"])
        mv = lambda A, w: np.einsum("nij,nj->ni", A, w)  # noqa: E731
        th_u, th_v = self.a * f["zeta"], self.b * f["zeta"]
        du0 = mv(R, c.u)
        dv0 = mv(R, c.v)
        uu = mv(R, np.cross(f["omega_u0"], c.u) + th_u[:, None] * c.du)
        uv = mv(R, np.cross(f["omega_v0"], c.u) + th_v[:, None] * c.du)
        vv = mv(R, np.cross(f["omega_v0"], c.v) + th_v[:, None] * c.dv)
        Fl = np.stack([du0, dv0], axis=-1)  # (n, 3, 2) lattice derivatives
        F = np.einsum("nil,lj->nij", Fl, self.Uinv)
        Hl = np.stack([np.stack([uu, uv], -1), np.stack([uv, vv], -1)], -1)  # (n, 3, 2, 2)
        H = np.einsum("ka,nikl,lb->niab", self.Uinv, Hl, self.Uinv)
        return y.T, np.moveaxis(F, 0, -1), np.moveaxis(H, 0, -1)


def impose_mode(D, disc, mode, moduli):
    jet = _jet(mode)
    facets = disc.pmesh.mesh.boundary_facets()
    D.y_from_jet(facets, jet)
    D.phi_from(facets, lambda x: moduli.phi_of_theta(jet.theta(x)))


def _jet(mode):
    if not hasattr(mode, "_plate_jet"):
        mode._plate_jet = ModeJet(mode)
    return mode._plate_jet


def project_mode(disc, mode, moduli):
    """The L2 projections of the mode's y_eff and phi(theta) (the initial state of the solve)."""
    jet = _jet(mode)
    U = np.zeros(disc.N)

    def comp(i):
        def f(x):
            shape = x.shape[1:]
            return jet(x.reshape(2, -1))[0][i].reshape(shape)
        return f

    for i in range(3):
        U[disc.y_block(i)] = disc.by.project(comp(i))
    U[disc.p_block] = disc.bp.project(lambda x: moduli.phi_of_theta(jet.theta(x.reshape(2, -1))).reshape(x.shape[1:]))
    return U
