"""Dirichlet data on the Argyris / P3 degrees of freedom: clamped sides and imposed soft modes.

A boundary function is given by its jet (value, gradient, Hessian) at the boundary vertices and
its gradient at the boundary facet midpoints; the Argyris dofs are then set exactly (u, u_x, u_y,
u_xx, u_xy, u_yy at vertices; u_n = grad u . n_out at facet midpoints, n_out the outward normal,
skfem's orientation of boundary facet dofs). Clamping a side therefore also fixes the second
derivatives at its vertices (for a rigid motion of the flat sheet they are 0): a point constraint on
second derivatives, which is not a bounded functional on H^2, so its influence is local and vanishes
as h -> 0 (docs/plate/discretization.md). phi (theta) is set at the P3 dofs on the facets.
"""

from __future__ import annotations

import numpy as np

from origami_sym.errors import PlateError
from origami_sym.plate.scene import Motion, rotation


def outward_normals(mesh, facets):
    p, f = mesh.p, mesh.facets[:, facets]
    t = p[:, f[1]] - p[:, f[0]]
    n = np.array([t[1], -t[0]]) / np.linalg.norm(t, axis=0)
    # orient away from the element's third vertex
    elem = mesh.f2t[0, facets]
    centroid = p[:, mesh.t[:, elem]].mean(axis=1)
    mid = 0.5 * (p[:, f[0]] + p[:, f[1]])
    flip = np.sum(n * (mid - centroid), axis=0) < 0
    n[:, flip] *= -1
    return n


class Dirichlet:
    """Accumulates (dof index -> value) for the unknown vector of a Discretization."""

    def __init__(self, disc):
        self.disc = disc
        self.values = {}

    def set(self, dofs, vals):
        for d, v in zip(np.asarray(dofs).ravel(), np.asarray(vals, dtype=float).ravel()):
            self.values[int(d)] = float(v)

    def y_from_jet(self, facets, jet_fn):
        """jet_fn(points (2, n)) -> (y (3, n), F (3, 2, n), H (3, 2, 2, n))."""
        d = self.disc
        m = d.pmesh.mesh
        verts = np.unique(m.facets[:, facets])
        y, F, H = jet_fn(m.p[:, verts])
        nd = d.by.nodal_dofs  # (6, vertices)
        mid = 0.5 * (m.p[:, m.facets[0, facets]] + m.p[:, m.facets[1, facets]])
        _, Fm, _ = jet_fn(mid)
        nrm = outward_normals(m, facets)
        fd = d.by.facet_dofs[0, facets]
        for i in range(3):
            off = i * d.ny
            for k, val in enumerate((y[i], F[i, 0], F[i, 1], H[i, 0, 0], H[i, 0, 1], H[i, 1, 1])):
                self.set(off + nd[k, verts], val)
            self.set(off + fd, np.sum(Fm[i] * nrm, axis=0))

    def phi_from(self, facets, phi_fn):
        d = self.disc
        dofs = d.bp.get_dofs(facets).all()
        x = d.bp.doflocs[:, dofs]
        self.set(3 * d.ny + dofs, phi_fn(x))

    def arrays(self):
        keys = np.array(sorted(self.values), dtype=int)
        return keys, np.array([self.values[k] for k in keys])


def rigid_jet(motion):
    """The jet of y(x) = motion(X(x)), X(x) = (x1, x2, 0): the rigidly moved flat reference sheet."""

    def fn(x):
        X = np.vstack([x, np.zeros(x.shape[1])])
        y = motion.apply(X.T).T
        F = np.repeat(motion.Q[:, :2, None], x.shape[1], axis=2)
        H = np.zeros((3, 2, 2, x.shape[1]))
        return y, F, H

    return fn


def _centroid(mesh, facets):
    f = mesh.facets[:, facets]
    p = mesh.p
    lengths = np.linalg.norm(p[:, f[1]] - p[:, f[0]], axis=0)
    mid = 0.5 * (p[:, f[0]] + p[:, f[1]])
    c = (mid * lengths).sum(axis=1) / lengths.sum()
    return np.array([c[0], c[1], 0.0])


def clamp_motion(clamp, pmesh, s, lattice_axes):
    """The rigid motion of a clamped side at load factor s in [0, 1]."""
    m = pmesh.mesh
    facets = pmesh.side_facets(clamp.side)
    if len(facets) == 0:
        raise PlateError(f"side {clamp.side!r} has no boundary facets on this mesh")
    c = _centroid(m, facets) if isinstance(clamp.centre, str) else np.asarray(clamp.centre, dtype=float)
    if clamp.arc is not None:  # bend: the end of a circular arc of turning angle s*phi (relax's ArcMotion)
        u, v = lattice_axes
        n = np.cross(u, v)
        n /= np.linalg.norm(n)
        c_left = _centroid(m, pmesh.side_facets("left"))
        a = s * clamp.arc["angle"]
        L = float(np.dot(c - c_left, u))
        along = L * np.sinc(a / np.pi)
        up = L * (a / 2) * np.sinc(a / (2 * np.pi)) ** 2
        end = c_left + along * u + up * n + (c - c_left - L * u)
        Q = rotation(np.cross(u, n), a)
        return Motion(Q, c, end - c), facets
    if clamp.axis is not None:
        axis = np.asarray(clamp.axis, dtype=float)
        if clamp.side in ("left", "right") and np.allclose(axis, [1.0, 0, 0]) and lattice_axes is not None:
            axis = lattice_axes[0]  # twist: about u0
        Q = rotation(axis, s * clamp.angle)
    else:
        Q = np.eye(3)
    shift = s * np.asarray(clamp.shift, dtype=float)
    return Motion(Q, c, shift), facets


def stretch_shift(clamp, pmesh, lattice_axes):
    """stretch(strain): the right side moves by strain * L1 |u0~| along u0."""
    u = lattice_axes[0]
    L1 = pmesh.lengths[0] * float(np.linalg.norm(pmesh.U[:, 0]))
    return clamp.shift[0] * L1 * u
