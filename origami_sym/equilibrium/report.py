"""Tables, JSON and figures of a ``run_relax`` result (``--out DIR``); written atomically."""

from __future__ import annotations

import json
import pathlib

import numpy as np

from origami_sym.outputs import atomic_write_text


def _clean(result):
    """The JSON-able part of a result (no arrays)."""
    out = dict(result)
    out["levels"] = [{k: v for k, v in r.items() if k != "arrays"} for r in result["levels"]]
    return out


def _e(d):
    return f"{d['str']:.4g} / {d['bend']:.6g} / {d['fold']:.4g} / {d['total']:.6g}"


def _f(x):
    return "n/a" if x is None else f"{x:.3f}"


def _inv(r):
    nu = r.get("nu_reference")
    return "n/a" if not nu else f"{1 / nu:.3f}"


def markdown_table(result):
    m = result["model"]
    mode = f" ({result['mode']} mode)" if "mode" in result else ""
    lines = [f"# Relaxation: {result['design']}, scene {result['scene']}{mode}",
             "", f"alpha_s = {m['alpha_s']:g}, alpha_b = {m['alpha_b']:g}, alpha_f = {m['alpha_f']:g}; "
             f"fold convention: {m['fold_convention']}; solver: {result['solver']}", ""]
    if result["scene"] == "recovery":
        lines += [f"E_eff (integral of eq:Weff over the mode's domain) = {result['E_eff']:.8g}", "",
                  "| l | vertices | free dofs | E_constructed (str/bend/fold/total) | E_relaxed (str/bend/fold/total) "
                  "| E_rel/E_con | E_eff on the cells | max strain (con -> rel) | max psi (con -> rel) "
                  "| max dist to y_eff (con -> rel) | Newton its | grad norm | converged |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in result["levels"]:
            c, x = r["constructed"], r["relaxed"]
            lines.append(f"| 2^-{r['level']} | {r['vertices']} | {r['free_dofs']} | {_e(r['E_initial'])} | {_e(r['E_final'])} "
                         f"| {r['E_relaxed_over_E_constructed']:.5f} | {r['E_eff_covered']:.6g} "
                         f"| {c['max_strain']:.2e} -> {x['max_strain']:.2e} | {c['max_psi']:.3e} -> {x['max_psi']:.3e} "
                         f"| {c['max_dist']:.3e} -> {x['max_dist']:.3e} | {r['iterations']} | {r['grad_norm']:.2e} "
                         f"| {r['converged']} |")
        if result.get("orders"):
            lines += ["", "| quantity | fitted order in l |", "|---|---|"]
            lines += [f"| {k} | {'n/a' if v is None else f'{v:.2f}'} |" for k, v in result["orders"].items()]
    else:
        lines += [f"angle = {result.get('angle', 'from the scene file')}", "",
                  "| l | vertices | free dofs | clamped | E_final (str/bend/fold/total) | work | Newton its (steps) "
                  "| grad norm | converged | K median (sign, expected bend / twist) | fraction K < 0 "
                  "| -eps_u/eps_v | nu(0) | -eps_v/eps_u | 1/nu(0) | -k_v/k_u |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in result["levels"]:
            s = r["effective_surface"]
            if s is None:
                lines.append(f"| 2^-{r['level']} | {r['vertices']} | {r['free_dofs']} | {r['clamped']} | {_e(r['E_final'])} "
                             f"| {r['work']:.3g} | {r['iterations']} ({r['load_steps']}) | {r['grad_norm']:.2e} "
                             f"| {r['converged']} | (too few cells) | | | {_f(r['nu_reference'])} | | {_inv(r)} | |")
                continue
            ratio, oop = _f(s["in_plane_ratio_median"]), _f(s["out_of_plane_ratio_median"])
            lines.append(f"| 2^-{r['level']} | {r['vertices']} | {r['free_dofs']} | {r['clamped']} | {_e(r['E_final'])} "
                         f"| {r['work']:.3g} | {r['iterations']} ({r['load_steps']}) | {r['grad_norm']:.2e} | {r['converged']} "
                         f"| {s['gauss_curvature_median']:.3e} ({s['gauss_curvature_sign']:+d}; {r['signGC_bend_expected']:+d} / "
                         f"{r['signGC_twist_expected']:+d}) | {s['gauss_curvature_fraction_negative']:.2f} | {ratio} "
                         f"| {_f(r['nu_reference'])} | {_f(s.get('stretch_ratio_median'))} | {_inv(r)} | {oop} |")
    return "\n".join(lines)


def _savefig(fig, path):
    import os

    tmp = path.with_name(path.name + ".tmp.png")
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, path)


def _plot_recovery(out, result):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = result["levels"]
    ells = [r["ell"] for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    ax = axes[0]
    ax.semilogx(ells, [r["E_initial"]["total"] for r in rows], "o-", label="E_constructed (total)")
    ax.semilogx(ells, [r["E_final"]["total"] for r in rows], "s-", label="E_relaxed (total)")
    ax.semilogx(ells, [r["E_final"]["bend"] for r in rows], "^--", label="E_relaxed bend")
    ax.semilogx(ells, [r["E_eff_covered"] for r in rows], "k:", label="E_eff on the cells")
    ax.set_xlabel("cell size l")
    ax.set_ylabel("energy")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    ax.set_title(f"{result['design']} {result.get('mode', '')}: energies")
    ax = axes[1]
    for key, get in (("gain E_con - E_rel", lambda r: r["relaxation_gain"]),
                     ("E_relaxed str", lambda r: r["E_final"]["str"]),
                     ("E_relaxed fold", lambda r: r["E_final"]["fold"]),
                     ("max strain (relaxed)", lambda r: r["relaxed"]["max_strain"]),
                     ("max dist to y_eff (relaxed)", lambda r: r["relaxed"]["max_dist"])):
        ax.loglog(ells, [get(r) for r in rows], "o-", label=key)
    ax.set_xlabel("cell size l")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    ax.set_title("relaxation gain and relaxed measures")
    fig.tight_layout()
    _savefig(fig, out / "energies.png")
    plt.close(fig)


def _plot_shape(out, result, r):
    """Relaxed sheet (red: clamped vertices) and, for loaded scenes, the Gauss curvature of the
    cell-averaged surface (blue < 0 < red, symmetric colour limits)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    a = r["arrays"]
    y = a["relaxed"]
    surf = a.get("surface")
    fig = plt.figure(figsize=(11 if surf is not None else 6, 5))
    ax = fig.add_subplot(1, 2 if surf is not None else 1, 1, projection="3d")
    step = max(1, y.shape[0] // 64)
    ax.plot_surface(y[::step, ::step, 0], y[::step, ::step, 1], y[::step, ::step, 2], color="0.8",
                    edgecolor="0.4", linewidth=0.2, shade=True)
    cl = a["clamped"]
    ax.scatter(*y[cl][::max(1, int(cl.sum()) // 400)].T, s=2, c="r")
    ax.set_title(f"{result['design']} {result['scene']}: relaxed, l = 2^-{r['level']} (red: clamped)", fontsize=9)
    ax.set_box_aspect((np.ptp(y[..., 0]), np.ptp(y[..., 1]), max(np.ptp(y[..., 2]), 1e-3)))
    if surf is not None:
        K = surf["K"]
        lim = float(np.max(np.abs(K))) or 1.0
        ax2 = fig.add_subplot(1, 2, 2)
        im = ax2.imshow(K.T, origin="lower", cmap="coolwarm", vmin=-lim, vmax=lim)
        ax2.set_xlabel("cell m (along u0)")
        ax2.set_ylabel("cell n (along v0)")
        ax2.set_title(f"Gauss curvature of the cell-averaged surface (median {np.median(K):.2e})", fontsize=9)
        fig.colorbar(im, ax=ax2, shrink=0.8)
    fig.tight_layout()
    _savefig(fig, out / f"relaxed_{r['level']}.png")
    plt.close(fig)


def export_fold(path, pattern, y, clamped, model_info, title):
    """FOLD 1.2 file of vertices y (origami_sym.barhinge.fold: the (i, j) labels of Fig:oridom and
    the clamped set per vertex), with the relaxation's model and fold convention as
    ``file_origamisym:model``; written atomically."""
    from origami_sym.barhinge.fold_export import write_fold

    write_fold(pathlib.Path(path), pattern, y, title=title, clamped=np.asarray(clamped, dtype=bool), model_info=model_info)


def write_outputs(out, result, model_info):
    out = pathlib.Path(out)
    for r in result["levels"]:
        a = r.get("arrays")
        if a is None:
            continue
        K, p = r["level"], a["pattern"]
        title = f"{result['design']} {result['scene']} l = 2^-{K}"
        export_fold(out / f"reference_{K}.fold", p, a["x"], a["clamped"], model_info, f"{title}: reference")
        export_fold(out / f"initial_{K}.fold", p, a["initial"], a["clamped"], model_info, f"{title}: initial")
        export_fold(out / f"relaxed_{K}.fold", p, a["relaxed"], a["clamped"], model_info, f"{title}: relaxed")
        _plot_shape(out, result, r)
    atomic_write_text(out / "table.json", json.dumps(_clean(result), indent=1, default=float))
    atomic_write_text(out / "table.md", markdown_table(result) + "\n")
    if result["scene"] == "recovery" and len(result["levels"]) > 0:
        _plot_recovery(out, result)


__all__ = ["export_fold", "markdown_table", "write_outputs"]
