"""Combined table and plot of the committed relaxation studies (docs/relax/energy-limit/*/table.json,
docs/relax/scenes/*/table.json). Run from the repository root:

    PYTHONPATH=. python3 docs/relax/summarize.py

writes docs/relax/energy-limit/summary.md, summary.png, docs/relax/scenes/summary.md and
docs/relax/scenes/moment_ratio.png, moment_shapes.png.
"""

from __future__ import annotations

import json
import os
import pathlib

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent


def _load(folder):
    """Results per study; a folder <study>_l<K> (a level run on its own) joins <study>'s levels."""
    out = {}
    for p in sorted((HERE / folder).glob("*/table.json")):
        name, r = p.parent.name, json.loads(p.read_text())
        base, _, tail = name.rpartition("_l")
        if base and tail.isdigit() and base in out:
            out[base]["levels"] = sorted(out[base]["levels"] + r["levels"], key=lambda row: row["level"])
            out[base]["orders"] = {}  # refitted below over all levels
            continue
        out[name] = r
    for r in out.values():
        if not r.get("orders") and len(r["levels"]) > 1 and "relaxation_gain" in r["levels"][0]:
            ells = np.log([row["ell"] for row in r["levels"]])
            for key, get in (("relaxation_gain", lambda row: row["relaxation_gain"]),
                             ("relaxed.max_strain", lambda row: row["relaxed"]["max_strain"]),
                             ("relaxed.max_psi", lambda row: row["relaxed"]["max_psi"]),
                             ("relaxed.max_dist", lambda row: row["relaxed"]["max_dist"]),
                             ("E_final.str", lambda row: row["E_final"]["str"])):
                r["orders"][key] = float(np.polyfit(ells, np.log([get(row) for row in r["levels"]]), 1)[0])
    return out


def _write(path, text):
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def energy_limit():
    studies = _load("energy-limit")
    L = ["| study | l | E_constructed | E_relaxed | E_rel / E_con | E_eff (cells) | E_relaxed - E_eff (cells) "
         "| E_relaxed str / bend / fold | relaxed max strain | relaxed max psi | relaxed max dist |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in studies.items():
        for row in r["levels"]:
            e0, e1 = row["E_initial"], row["E_final"]
            L.append(f"| {name} | 2^-{row['level']} | {e0['total']:.5g} | {e1['total']:.5g} | "
                     f"{row['E_relaxed_over_E_constructed']:.4f} | {row['E_eff_covered']:.5g} | "
                     f"{e1['total'] - row['E_eff_covered']:+.4g} | {e1['str']:.3g} / {e1['bend']:.4g} / {e1['fold']:.3g} | "
                     f"{row['relaxed']['max_strain']:.2e} | {row['relaxed']['max_psi']:.2e} | {row['relaxed']['max_dist']:.2e} |")
    L += ["", "| study | fitted orders (relaxed) |", "|---|---|"]
    for name, r in studies.items():
        o = ", ".join(f"{k} {v:.2f}" for k, v in r.get("orders", {}).items() if v is not None)
        L.append(f"| {name} | {o} |")
    _write(HERE / "energy-limit" / "summary.md", "\n".join(L) + "\n")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for name, r in studies.items():
        ells = [row["ell"] for row in r["levels"]]
        axes[0].semilogx(ells, [row["E_relaxed_over_E_constructed"] for row in r["levels"]], "o-", label=name)
        axes[1].semilogx(ells, [(row["E_final"]["total"] - row["E_final"]["fold"]) / row["E_eff_covered"]
                                for row in r["levels"]], "o-", label=name)
    axes[0].set_title("E_relaxed / E_constructed")
    axes[1].set_title("(E_relaxed - E_fold,relaxed) / E_eff on the cells")
    for ax in axes:
        ax.set_xlabel("cell size l")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[1].axhline(1.0, color="k", lw=0.8, ls=":")
    fig.tight_layout()
    tmp = HERE / "energy-limit" / "summary.tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, HERE / "energy-limit" / "summary.png")
    plt.close(fig)


def _moment(result):
    """The moment magnitude of a moment scene (its TOML file), or None for the built-in scenes."""
    import tomllib

    if not str(result["scene"]).endswith(".toml"):
        return None
    data = tomllib.loads((HERE.parent.parent / result["scene"]).read_text())
    return max(abs(m["magnitude"]) for m in data.get("moment", [])) if data.get("moment") else None


def _soft_prediction(nu):
    """-k_v/k_u of a soft bending mode (tau = 0): k_u/k_v = nu (eq:curvaturesToStrains)."""
    return -1.0 / nu


def _worst_step_gradient(row):
    """Largest final |g| / |g_0| over the load steps (each step's history starts at iteration 0)."""
    worst, first, last = 0.0, None, None
    for h in row["history"] + [{"iteration": 0}]:
        if h["iteration"] == 0:
            if first is not None:
                worst = max(worst, last / first)
            first = h.get("grad_norm")
        last = h.get("grad_norm")
    return worst


def moment_scenes(studies):
    L = ["| scene | l | alpha_s | M | converged (worst step: final grad / grad_0) | Newton its (steps) "
         "| E_final str / bend / fold "
         "| E_str / E_bend "
         "| K median | fraction K < 0 | sign eq:signGC | k_u median | k_v median | -k_v/k_u | soft mode -1/nu "
         "| plate nu | principal curvatures (median) |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in studies.items():
        M = _moment(r)
        if M is None:
            continue
        for row in r["levels"]:
            s, e, nu = row["effective_surface"], row["E_final"], row["nu_reference"]
            pc = s.get("principal_curvatures_median")
            pc = "n/a" if pc is None else f"{pc[0]:+.2e}, {pc[1]:+.2e}"
            oop = np.nan if s["out_of_plane_ratio_median"] is None else s["out_of_plane_ratio_median"]
            L.append(f"| {name} | 2^-{row['level']} | {r['model']['alpha_s']:g} | {M:g} | "
                     f"{row['converged']} ({_worst_step_gradient(row):.1e}) | "
                     f"{row['iterations']} ({row['load_steps']}) | {e['str']:.3g} / {e['bend']:.3g} / {e['fold']:.3g} | "
                     f"{e['str'] / e['bend'] if e['bend'] > 0 else np.nan:.2f} | {s['gauss_curvature_median']:+.3e} | "
                     f"{s['gauss_curvature_fraction_negative']:.2f} | {row['signGC_bend_expected']:+d} | "
                     f"{s['k_u_median']:+.3e} | {s['k_v_median']:+.3e} | {oop:+.3f} | {_soft_prediction(nu):+.3f} | "
                     f"{nu:+.3f} | {pc} |")
    return L


def moment_plot(studies):
    """-k_v/k_u and E_str/E_bend of the moment scenes against the stretching-to-bending modulus
    ratio l^(alpha_s - alpha_b) = l^(alpha_s + 2), with the soft-mode (-1/nu) and plate (nu) values."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    colours = {}
    for name, r in sorted(studies.items()):
        if _moment(r) is None:
            continue
        design = name.split("_")[0]
        c = colours.setdefault(design, f"C{len(colours)}")
        for row in r["levels"]:
            ratio = row["ell"] ** (r["model"]["alpha_s"] + 2)
            s, e = row["effective_surface"], row["E_final"]
            if s["out_of_plane_ratio_median"] is None or e["bend"] <= 0:
                continue  # a failed solve (the loose-corner rows): in the table, not in the plot
            marker = {"moment_bend_small.toml": "v", "moment_bend_large.toml": "^"}.get(pathlib.Path(r["scene"]).name, "o")
            marker = "s" if row["level"] == 4 else marker
            axes[0].semilogx(ratio, s["out_of_plane_ratio_median"], marker, color=c, ms=7)
            axes[1].loglog(ratio, e["str"] / e["bend"], marker, color=c, ms=7)
            nu = row["nu_reference"]
            axes[0].axhline(_soft_prediction(nu), color=c, ls="--", lw=0.9)
            axes[0].axhline(nu, color=c, ls=":", lw=0.9)
    for design, c in colours.items():
        axes[0].plot([], [], "o", color=c, label=design)
    axes[0].plot([], [], "k--", lw=0.9, label="soft bending mode: -1/nu (eq:curvaturesToStrains)")
    axes[0].plot([], [], "k:", lw=0.9, label="ordinary plate: nu")
    axes[0].set_title("-k_v / k_u of the cell-averaged surface (end moments)")
    axes[1].set_title("E_str / E_bend")
    for ax in axes:
        ax.set_xlabel("l^(alpha_s + 2) (o: l = 2^-3, M = 0.04; v/^: M = 0.01/0.16; s: l = 2^-4)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    tmp = HERE / "scenes" / "moment_ratio.tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, HERE / "scenes" / "moment_ratio.png")
    plt.close(fig)


def _cell_heights(fold_path):
    """Height of the cell-averaged surface above its best-fit plane, (M, N), from a relaxed FOLD file."""
    doc = json.loads(fold_path.read_text())
    ij = np.array(doc["vertices_origamisym:ij"]) + 1
    y = np.zeros(tuple(ij.max(axis=0) + 1) + (3,))
    y[ij[:, 0], ij[:, 1]] = doc["vertices_coords"]
    w = np.array([0.25, 0.5, 0.25])
    M, N = (y.shape[0] - 1) // 2, (y.shape[1] - 1) // 2
    Y = sum(w[a] * w[b] * y[a:a + 2 * M:2, b:b + 2 * N:2] for a in range(3) for b in range(3))
    P = Y.reshape(-1, 3) - Y.reshape(-1, 3).mean(axis=0)
    normal = np.linalg.svd(P, full_matrices=False)[2][-1]
    return (P @ normal).reshape(M, N) * np.sign(normal[2])


def moment_shapes(names):
    """Contours of the cell-averaged height of relaxed moment scenes: dome or saddle at a glance."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 3.8))
    for ax, name in zip(np.atleast_1d(axes), names):
        h = _cell_heights(HERE / "scenes" / name / "relaxed_3.fold")
        h = h - h[h.shape[0] // 2, h.shape[1] // 2]
        lim = np.abs(h).max()
        cs = ax.contourf(h.T, levels=21, cmap="coolwarm", vmin=-lim, vmax=lim)
        ax.contour(h.T, levels=[0], colors="k", linewidths=0.8)
        fig.colorbar(cs, ax=ax, shrink=0.8)
        ax.set_title(f"{name}: height (cell average)", fontsize=9)
        ax.set_xlabel("cell m (along u0)")
        ax.set_ylabel("cell n (along v0)")
        ax.set_aspect("equal")
    fig.tight_layout()
    tmp = HERE / "scenes" / "moment_shapes.tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, HERE / "scenes" / "moment_shapes.png")
    plt.close(fig)


def scenes():
    studies = _load("scenes")
    moments = moment_scenes(studies)
    moment_plot(studies)
    # the FOLD files are not committed (1 MB each): the figure is redrawn only where they exist
    shapes = ("miura_moment", "eggbox_moment", "generic_moment", "miura_moment_as39")
    if all((HERE / "scenes" / n / "relaxed_3.fold").exists() for n in shapes):
        moment_shapes(shapes)
    studies = {k: v for k, v in studies.items() if _moment(v) is None}
    L = ["| scene | l | converged | Newton its (steps) | E_final str / bend / fold | K median | fraction K < 0 "
         "| expected sign (eq:signGC) | -eps_u/eps_v | nu(0) | k_u median | k_v median | -k_v/k_u |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in studies.items():
        for row in r["levels"]:
            s, e = row["effective_surface"], row["E_final"]
            exp = row["signGC_bend_expected"] if r["scene"] == "bend" else row["signGC_twist_expected"]
            L.append(f"| {name} | 2^-{row['level']} | {row['converged']} | {row['iterations']} ({row['load_steps']}) | "
                     f"{e['str']:.3g} / {e['bend']:.3g} / {e['fold']:.3g} | {s['gauss_curvature_median']:+.3e} | "
                     f"{s['gauss_curvature_fraction_negative']:.2f} | {exp:+d} | "
                     f"{np.nan if s['in_plane_ratio_median'] is None else s['in_plane_ratio_median']:.3f} | "
                     f"{row['nu_reference']:.3f} | {s['k_u_median']:+.3e} | {s['k_v_median']:+.3e} | "
                     f"{np.nan if s['out_of_plane_ratio_median'] is None else s['out_of_plane_ratio_median']:.3f} |")
    L += ["", "Moment-loaded bends (scene files docs/relax/scenes/moment_bend*.toml):", ""] + moments
    _write(HERE / "scenes" / "summary.md", "\n".join(L) + "\n")


if __name__ == "__main__":
    energy_limit()
    scenes()
