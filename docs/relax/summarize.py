"""Combined table and plot of the committed relaxation studies (docs/relax/energy-limit/*/table.json,
docs/relax/scenes/*/table.json). Run from the repository root:

    PYTHONPATH=. python3 docs/relax/summarize.py

writes docs/relax/energy-limit/summary.md, summary.png and docs/relax/scenes/summary.md.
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


def scenes():
    studies = _load("scenes")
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
    _write(HERE / "scenes" / "summary.md", "\n".join(L) + "\n")


if __name__ == "__main__":
    energy_limit()
    scenes()
