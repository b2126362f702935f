"""The bar-and-hinge side of the plate validation (issue 13, item 4): bend 0.5, twist 0.4, stretch
0.02 for miura / eggbox / generic at every level that was run. Reads
docs/relax/scenes/<design>_<scene>[_l<K>]/table.json and writes validation.md (the table) and
validation.png (the trends with l). Where the run's reference_<K>.fold and relaxed_<K>.fold are
present (they are not committed: rerun the command to get them), the statistics over the central
half of the cells (cells at least M/4 from every border, where the free edges' boundary layers
have decayed) are added from them and kept in validation.json (an earlier run's values are kept
when the FOLD files are gone). From the repository root:

    PYTHONPATH=. python3 docs/relax/scenes/validation.py [--fold-dir DIR]

(--fold-dir: a directory with more <folder>/reference_<K>.fold, relaxed_<K>.fold, e.g. a rerun of
the committed 2^-3 cases with --out DIR/<design>_<scene>.)
"""

from __future__ import annotations

import argparse
import json
import pathlib
from types import SimpleNamespace

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
DESIGNS = ("miura", "eggbox", "generic")
SCENES = ("bend", "twist", "stretch")


def rows():
    out = []
    for d in DESIGNS:
        for s in SCENES:
            for suffix in ("", "_l4", "_l5", "_l6"):
                p = HERE / f"{d}_{s}{suffix}" / "table.json"
                if p.exists():
                    r = json.loads(p.read_text())
                    out += [(d, s, r, dict(lv, folder=p.parent.name)) for lv in r["levels"]]
    return out


def _vertices(path):
    doc = json.loads(path.read_text())
    ij = np.asarray(doc["vertices_origamisym:ij"]) + 1
    out = np.zeros(tuple(ij.max(axis=0) + 1) + (3,))
    out[ij[:, 0], ij[:, 1]] = doc["vertices_coords"]
    return out


def centre_half(folders, level):
    """K median, fraction K < 0, k_u, k_v over the central half of the cells, or None."""
    from origami_sym.equilibrium.surface import effective_surface

    for folder in folders:
        ref, rel = folder / f"reference_{level}.fold", folder / f"relaxed_{level}.fold"
        if ref.exists() and rel.exists():
            break
    else:
        return None
    x, y = _vertices(ref), _vertices(rel)
    M, N = (x.shape[0] - 1) // 2, (x.shape[1] - 1) // 2
    s = effective_surface(SimpleNamespace(M=M, N=N), x, y, interior=min(M, N) // 4)
    return {k: s[k] for k in ("cells", "gauss_curvature_median", "gauss_curvature_fraction_negative", "k_u_median",
                              "k_v_median", "stretch_ratio_median", "in_plane_ratio_median")}


def _g(x, f="{:+.3f}"):
    return "n/a" if x is None else f.format(x)


def table(data):
    lines = ["| design | scene | l | converged | Newton its (steps) | Newton s | E_final str / bend / fold / total "
             "| E_str/E_bend | K median | fraction K < 0 | sign eq:signGC | k_u median | k_v median | -k_v/k_u "
             "| -eps_u/eps_v (nu(0)) | -eps_v/eps_u (1/nu(0)) | eps_u median |",
             "|" + "---|" * 17]
    for d, s, r, lv in data:
        e, sf, nu = lv["E_final"], lv["effective_surface"], lv["nu_reference"]
        expected = -1 if s == "twist" else (int(nu > 0) * 2 - 1 if s == "bend" else None)
        stretch = sf.get("stretch_ratio_median")
        lines.append(
            f"| {d} | {s} {r.get('angle', '')} | 2^-{lv['level']} | {lv['converged']} | {lv['iterations']} ({lv['load_steps']}) "
            f"| {lv['seconds']:.0f} | {e['str']:.4g} / {e['bend']:.4g} / {e['fold']:.3g} / {e['total']:.5g} "
            f"| {e['str'] / e['bend']:.2f} | {sf['gauss_curvature_median']:+.3e} | {sf['gauss_curvature_fraction_negative']:.2f} "
            f"| {_g(expected, '{:+d}')} | {sf['k_u_median']:+.3e} | {sf['k_v_median']:+.3e} "
            f"| {_g(sf['out_of_plane_ratio_median'])} | {_g(sf['in_plane_ratio_median'])} ({nu:+.3f}) "
            f"| {_g(stretch)} ({1 / nu:+.3f}) | {sf['eps_u_median']:+.2e} |")
    return "\n".join(lines)


def plot(data, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    colours = {"miura": "C0", "eggbox": "C1", "generic": "C2"}
    for d in DESIGNS:
        for ax, s, key, label in ((axes[0], "bend", "out_of_plane_ratio_median", "-k_v/k_u (bend)"),
                                  (axes[1], "twist", "gauss_curvature_median", "K median (twist)"),
                                  (axes[2], "stretch", "stretch_ratio_median", "-eps_v/eps_u (stretch)")):
            pts = sorted((lv["ell"], lv["effective_surface"][key], lv["nu_reference"], lv["converged"])
                         for dd, ss, _, lv in data
                         if dd == d and ss == s and lv["effective_surface"].get(key) is not None)
            if not pts:
                continue
            ells, vals, nus, conv = zip(*pts)
            ax.semilogx(ells, vals, "-", color=colours[d], label=d)
            for e, v, c in zip(ells, vals, conv):  # open marker: the solve did not converge
                ax.plot(e, v, "o", color=colours[d], mfc=colours[d] if c else "none")
            target = {"bend": -1 / nus[0], "twist": None, "stretch": 1 / nus[0]}[s]
            if target is not None:
                ax.axhline(target, color=colours[d], ls=":", lw=1)
            ax.set_title(label + ("; dotted: soft mode -1/nu" if s == "bend" else
                                  "; dotted: mechanism 1/nu" if s == "stretch" else ""), fontsize=9)
    for ax in axes:
        ax.set_xlim(0.025, 0.16)
        ax.set_xlabel("cell size l (open marker: not converged)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[0].set_ylim(-3, 4.5)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def centre_table(data, fold_dir):
    store = HERE / "validation.json"
    known = json.loads(store.read_text()) if store.exists() else {}
    lines = ["| design | scene | l | cells (central half) | K median | fraction K < 0 | k_u median | k_v median "
             "| -eps_v/eps_u |", "|" + "---|" * 9]
    for d, s, _, lv in data:
        key = f"{lv['folder']}:{lv['level']}"
        folders = [HERE / lv["folder"]] + ([pathlib.Path(fold_dir) / lv["folder"]] if fold_dir else [])
        c = centre_half(folders, lv["level"]) or known.get(key)
        if c is None:
            continue
        known[key] = c
        lines.append(f"| {d} | {s} | 2^-{lv['level']} | {c['cells'][0] - 2 - 2 * (min(c['cells']) // 4)}^2 "
                     f"| {c['gauss_curvature_median']:+.3e} | {c['gauss_curvature_fraction_negative']:.2f} "
                     f"| {c['k_u_median']:+.3e} | {c['k_v_median']:+.3e} | {_g(c['stretch_ratio_median'])} |")
    store.write_text(json.dumps(known, indent=1, sort_keys=True) + "\n")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fold-dir", default=None)
    data = rows()
    text = (table(data) + "\n\nCentral half of the cells (from the FOLD files):\n\n"
            + centre_table(data, ap.parse_args().fold_dir))
    (HERE / "validation.md").write_text("<!-- written by docs/relax/scenes/validation.py -->\n" + text + "\n")
    plot(data, HERE / "validation.png")


if __name__ == "__main__":
    main()
