"""Vertex fields, the JSON summary, plate.vtu (meshio) and PNG figures of a plate solution.

At a mesh vertex the Argyris dofs ARE the jet of y_eff (value, gradient, Hessian), so the vertex
fields are exact functions of the discrete solution (no recovery or averaging): y_eff, theta,
the Gauss curvature K = det II / det I, the metric residual |F^T F - G(theta)|_F and the coupling
residual (v'.v)(u0~.II u0~) + (u'.u)(v0~.II v0~).
"""

from __future__ import annotations

import json
import pathlib

import numpy as np

from origami_sym.errors import PlateError
from origami_sym.outputs import atomic_write_with


def _vertex_jet(disc, U):
    nd = disc.by.nodal_dofs
    y = np.stack([U[i * disc.ny + nd[0]] for i in range(3)])
    F = np.stack([np.stack([U[i * disc.ny + nd[1]], U[i * disc.ny + nd[2]]]) for i in range(3)])
    H = np.stack([np.stack([np.stack([U[i * disc.ny + nd[3]], U[i * disc.ny + nd[4]]]),
                            np.stack([U[i * disc.ny + nd[4]], U[i * disc.ny + nd[5]]])]) for i in range(3)])
    phi = U[3 * disc.ny + disc.bp.nodal_dofs[0]]
    return y, F, H, phi


def second_form(F, H):
    N = np.cross(F[:, 0].T, F[:, 1].T).T
    n = N / np.linalg.norm(N, axis=0)
    return np.einsum("in,iabn->abn", n, H)


def vertex_fields(res):
    disc, model = res.disc, res.model
    y, F, H, phi = _vertex_jet(disc, res.U)
    theta = model.moduli.theta_of_phi(phi)[0]
    II = second_form(F, H)
    I = np.einsum("ian,ibn->abn", F, F)
    K = (II[0, 0] * II[1, 1] - II[0, 1] ** 2) / (I[0, 0] * I[1, 1] - I[0, 1] ** 2)
    _, G, cpl = model.moduli.theta_values(theta)
    metric = np.sqrt(np.sum((I - G) ** 2, axis=(0, 1)))
    a1, a2, b1, b2 = model.lattice
    u0, v0 = np.array([a1, a2]), np.array([b1, b2])
    coupling = cpl[0] * np.einsum("a,abn,b->n", u0, II, u0) + cpl[1] * np.einsum("a,abn,b->n", v0, II, v0)
    return {"x": disc.pmesh.mesh.p.copy(), "y_eff": y, "theta": theta, "gauss_curvature": K,
            "metric_residual": metric, "coupling_residual": coupling}


def constraint_residuals(res):
    """Max and L2 norms over the domain (quadrature) of the two constraint residuals."""
    disc, model = res.disc, res.model
    J = disc.jet(res.U)[0]
    F = J[:6].reshape(3, 2, *J.shape[1:])
    Hs = J[6:15].reshape(3, 3, *J.shape[1:])
    H = np.stack([np.stack([Hs[:, 0], Hs[:, 1]], 1), np.stack([Hs[:, 1], Hs[:, 2]], 1)], 2)  # (3, 2, 2, ...)
    theta = model.moduli.theta_of_phi(J[15])[0]
    _, G, cpl = model.moduli.theta_values(theta)
    I = np.einsum("ia...,ib...->ab...", F, F)
    N = np.cross(F[:, 0], F[:, 1], axis=0)
    n = N / np.linalg.norm(N, axis=0)
    II = np.einsum("i...,iab...->ab...", n, H)
    metric = np.sqrt(np.sum((I - G) ** 2, axis=(0, 1)))
    a1, a2, b1, b2 = model.lattice
    u0, v0 = np.array([a1, a2]), np.array([b1, b2])
    coupling = (cpl[0] * np.einsum("a,ab...,b->...", u0, II, u0)
                + cpl[1] * np.einsum("a,ab...,b->...", v0, II, v0))
    dx = disc.dx
    return {"metric_max": float(np.max(metric)), "metric_l2": float(np.sqrt(np.sum(metric ** 2 * dx))),
            "coupling_max": float(np.max(np.abs(coupling))),
            "coupling_l2": float(np.sqrt(np.sum(coupling ** 2 * dx)))}


def summary(res):
    e = res.energy
    out = {
        "design": getattr(res.design, "label", "design"),
        "scene": res.scene.describe(),
        "energy": {k: e[k] for k in ("plate", "penalty_metric", "penalty_coupling", "loads", "fold")},
        "energy_total": e["total"],
        "constraint_residuals": constraint_residuals(res),
        "newton_iterations": res.newton_iterations,
        "converged": bool(res.converged),
        "dofs": res.dofs,
        "mesh": res.pmesh.describe(),
        "theta_range": [float(res.fields["theta"].min()), float(res.fields["theta"].max())],
        "theta_interval": list(res.model.moduli.interval),
        "moduli_source": res.model.moduli.source,
        "regularization": res.model.regularization,
        "fold_energy_scale": res.model.fold_scale,
        "delta": {"metric": 1.0 / res.model.w_metric, "coupling": 1.0 / res.model.w_coupling},
        "residual_history": res.residual_history,
        "seconds": res.timings.get("total_s"),
    }
    if res.E_eff is not None:
        out["E_eff"] = res.E_eff
    return out


def write_vtu(res, path):
    try:
        import meshio
    except ImportError as exc:
        raise PlateError("writing plate.vtu needs meshio: pip install 'origami-sym[plate]'") from exc
    f = res.fields
    m = res.pmesh.mesh
    points = np.vstack([m.p, np.zeros(m.p.shape[1])]).T
    data = {"y_eff": f["y_eff"].T.copy(), "displacement": (f["y_eff"] - points.T).T.copy(),
            "theta": f["theta"], "gauss_curvature": f["gauss_curvature"],
            "metric_residual": f["metric_residual"], "coupling_residual": f["coupling_residual"]}
    mesh = meshio.Mesh(points, [("triangle", m.t.T.astype(np.int64))], point_data=data)
    return atomic_write_with(path, lambda tmp: meshio.write(tmp, mesh, file_format="vtu"))


def write_json(res, path):
    text = json.dumps(summary(res), indent=2, sort_keys=True) + "\n"

    def w(tmp):
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)

    return atomic_write_with(path, w)


def plot(res, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import colors

    f = res.fields
    m = res.pmesh.mesh
    K, th = f["gauss_curvature"], f["theta"]
    # the surface drawn on a 3x refined triangulation (the Argyris field evaluated there), coloured by
    # K interpolated linearly from the vertices (where K is exact)
    disc = res.disc
    fine = m.refined(2)
    try:
        P = disc.by.probes(fine.p)
    except ValueError:  # refined circle meshes put new boundary points on the circle, outside the mesh
        fine, P = m, disc.by.probes(m.p)
    y = np.stack([P @ res.U[disc.y_block(i)] for i in range(3)])
    from matplotlib.tri import LinearTriInterpolator, Triangulation

    Kf = np.asarray(LinearTriInterpolator(Triangulation(m.p[0], m.p[1], m.t.T), K)(fine.p[0], fine.p[1]))
    fig = plt.figure(figsize=(11, 4.6))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    tri = fine.t.T
    kmax = float(np.max(np.abs(K))) or 1.0
    norm = colors.TwoSlopeNorm(vmin=-kmax, vcenter=0.0, vmax=kmax)
    surf = ax.plot_trisurf(y[0], y[1], y[2], triangles=tri, cmap="coolwarm", norm=norm, linewidth=0.0,
                           antialiased=True, shade=True)
    surf.set_array(Kf[tri].mean(axis=1))
    span = max(np.ptp(y[0]), np.ptp(y[1]))
    ax.set_box_aspect((np.ptp(y[0]) or 1, np.ptp(y[1]) or 1, max(np.ptp(y[2]), 0.25 * span)))
    ax.set_zticks(np.round(np.linspace(y[2].min(), y[2].max(), 3), 2))
    ax.set_title(f"y_eff, coloured by Gauss curvature ({res.scene.kind})")
    fig.colorbar(surf, ax=ax, shrink=0.6, pad=0.15, label="K")
    ax2 = fig.add_subplot(1, 2, 2)
    tc = ax2.tripcolor(m.p[0], m.p[1], m.t.T, th, shading="gouraud", cmap="viridis")
    ax2.set_aspect("equal")
    ax2.set_title("theta on the reference domain")
    ax2.set_xlabel("x1")
    ax2.set_ylabel("x2")
    fig.colorbar(tc, ax=ax2, shrink=0.8, label="theta")
    fig.tight_layout()
    out = atomic_write_with(path, lambda tmp: fig.savefig(tmp, dpi=120, format="png", metadata={"Software": None}))
    plt.close(fig)
    return out


def write_outputs(res, out_dir):
    out_dir = pathlib.Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise PlateError(f"--out {out_dir} exists and is not a directory")
    out_dir.mkdir(parents=True, exist_ok=True)
    return [write_vtu(res, out_dir / "plate.vtu"), write_json(res, out_dir / "plate.json"),
            plot(res, out_dir / "plate.png")]


def surface_stats(res, ell, cells):
    """Curvature statistics of a plate solution on the cells at least two cells from the boundary of a
    ``cells`` x ``cells`` sheet of cell size ``ell`` (what the bar-and-hinge comparison reads):
    the Gauss-curvature median and negative fraction, and the normal curvatures along u0 and v0."""
    f = res.fields
    pm = res.pmesh
    eta = pm.eta(f["x"])
    L = cells * ell
    inner = np.all((eta >= 2 * ell - 1e-12) & (eta <= L - 2 * ell + 1e-12), axis=0)
    disc = res.disc
    _, F, H, _ = _vertex_jet(disc, res.U)
    II = second_form(F, H)
    I = np.einsum("ian,ibn->abn", F, F)
    u0, v0 = pm.U[:, 0], pm.U[:, 1]
    q = lambda A, p: np.einsum("a,abn,b->n", p, A, p)  # noqa: E731
    k_u, k_v = q(II, u0) / q(I, u0), q(II, v0) / q(I, v0)
    K = f["gauss_curvature"][inner]
    # in-plane stretches along the lattice directions and their ratio -eps_u/eps_v where eps_v is not
    # negligible (the definitions of origami_sym.equilibrium.surface.effective_surface)
    eps_u = (np.sqrt(q(I, u0)) / np.linalg.norm(u0) - 1)[inner]
    eps_v = (np.sqrt(q(I, v0)) / np.linalg.norm(v0) - 1)[inner]
    big = np.abs(eps_v) > 0.1 * np.max(np.abs(eps_v))
    return {"K_median": float(np.median(K)), "K_fraction_negative": float(np.mean(K < 0)),
            "k_u_median": float(np.median(k_u[inner])), "k_v_median": float(np.median(k_v[inner])),
            "eps_u_median": float(np.median(eps_u)), "eps_v_median": float(np.median(eps_v)),
            "in_plane_ratio_median": float(np.median(-eps_u[big] / eps_v[big])) if big.any() else None,
            "vertices_used": int(inner.sum())}
