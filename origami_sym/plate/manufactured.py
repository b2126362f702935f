"""A manufactured solution (verification case (b)): a smooth (y*, theta*) made an exact equilibrium.

The relaxed energy E(y, phi) has first variation DE[v] = int g(J) . jet(v), g = dW/dJ the kernel's
gradient. Adding the load - int g(J*) . J (J* the exact jet of the chosen fields) makes (y*, phi*)
an exact critical point of the loaded continuum energy for any smooth choice - no fourth
derivatives of y* are needed, because the load acts on the whole jet. With the exact fields
imposed on the whole boundary the discrete solutions must converge to (y*, theta*) at the rate of
the elements (docs/plate/convergence.md).

y*(x) = (x1 + a sin(x2), x2 + a x1^2 / 4, b sin(x1) cos(x2)),  theta*(x) = c sin(x1 + x2 / 2).
"""

from __future__ import annotations

import numpy as np

from origami_sym.plate import boundary as bnd
from origami_sym.plate import mesh as meshes
from origami_sym.plate.moduli import PlateModuli

A, B, C = 0.1, 0.2, 0.15


def exact_jet(x):
    """y (3, n), F (3, 2, n), H (3, 2, 2, n), theta (n) at points x (2, n)."""
    x1, x2 = x
    z = np.zeros_like(x1)
    y = np.stack([x1 + A * np.sin(x2), x2 + A * x1 ** 2 / 4, B * np.sin(x1) * np.cos(x2)])
    F = np.stack([np.stack([1 + z, A * np.cos(x2)]), np.stack([A * x1 / 2, 1 + z]),
                  np.stack([B * np.cos(x1) * np.cos(x2), -B * np.sin(x1) * np.sin(x2)])])
    H = np.stack([np.stack([np.stack([z, z]), np.stack([z, -A * np.sin(x2)])]),
                  np.stack([np.stack([A / 2 + z, z]), np.stack([z, z])]),
                  np.stack([np.stack([-B * np.sin(x1) * np.cos(x2), -B * np.cos(x1) * np.sin(x2)]),
                            np.stack([-B * np.cos(x1) * np.sin(x2), -B * np.sin(x1) * np.cos(x2)])])])
    theta = C * np.sin(x1 + x2 / 2)
    return y, F, H, theta


def solve_manufactured(design, n, delta=1e-2, size=(1.0, 1.0), tol=1e-10):
    """(PlateResult-like dict): vertex errors of y and theta against the exact fields."""
    from origami_sym.plate.discrete import Discretization
    from origami_sym.plate.output import _vertex_jet
    from origami_sym.plate.solve import PlateModel, _newton

    moduli = PlateModuli(design)
    U0 = moduli.U0
    pm = meshes.parallelogram(np.eye(2), n, size, kind="rectangle")
    disc = Discretization(pm)
    lattice = np.array([U0[0, 0], U0[1, 0], U0[0, 1], U0[1, 1]])
    model = PlateModel(moduli, lattice, 1.0 / delta, 1.0 / delta)
    xq = disc.quadrature_points()
    y, F, H, theta = exact_jet(xq.reshape(2, -1))
    shape = xq.shape[1:]
    phi = moduli.phi_of_theta(theta)
    tp = moduli.theta_of_phi(phi)[1]
    x1, x2 = xq.reshape(2, -1)
    dtheta = np.stack([C * np.cos(x1 + x2 / 2), C / 2 * np.cos(x1 + x2 / 2)])
    J = np.concatenate([F.reshape(6, -1), np.stack([H[i, a, b] for i in range(3) for a, b in ((0, 0), (0, 1), (1, 1))]),
                        phi[None], dtheta / tp]).reshape((18,) + shape)
    Cj = moduli.phi_jets(J[15])
    _, g, _ = disc.kernel.evaluate("plate", J, Cj, lattice, model.w_metric, model.w_coupling, 0.0)
    model.jet_load = g
    D = bnd.Dirichlet(disc)
    facets = pm.mesh.boundary_facets()
    D.y_from_jet(facets, lambda p: exact_jet(p)[:3])
    D.phi_from(facets, lambda p: moduli.phi_of_theta(exact_jet(p)[3]))
    dofs, vals = D.arrays()
    # start from the L2 projection of the exact fields (the test is of the discretization, not of the
    # globalization: from the flat sheet the jet load makes the landscape far from convex)
    U = np.zeros(disc.N)
    for i in range(3):
        U[disc.y_block(i)] = disc.by.project(lambda p, i=i: exact_jet(p.reshape(2, -1))[0][i].reshape(p.shape[1:]))
    U[disc.p_block] = disc.bp.project(
        lambda p: moduli.phi_of_theta(exact_jet(p.reshape(2, -1))[3]).reshape(p.shape[1:]))
    U[dofs] = vals
    free = np.setdiff1d(np.arange(disc.N), dofs)
    U, energy, it, hist, ok = _newton(disc, model, U, free, tol, 40)
    yv, _, _, phiv = _vertex_jet(disc, U)
    ye, _, _, te = exact_jet(pm.mesh.p)
    return {"converged": ok, "iterations": it, "h": pm.h, "dofs": disc.N, "residual_history": hist,
            "y_error_max": float(np.max(np.abs(yv - ye))),
            "theta_error_max": float(np.max(np.abs(moduli.theta_of_phi(phiv)[0] - te)))}
