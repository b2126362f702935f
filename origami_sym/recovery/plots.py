"""The figure of a Theorem 2.1 study: each quantity on its own axis, with the predicted slopes.

One panel per physical kind, so that no axis mixes strains with lengths or energies:
(a) strains and angles (dimensionless / radians), (b) lengths (gaps of eq:theGapsDef and the
distance to y_eff), (c) the stretching and fold energies, whose scalings are the content of
Theorem 2.1, and (d) the bending-energy limit |E_bend - E_eff|. The corrected construction is
drawn solid, the naive one dashed with open markers; grey dotted lines are the predicted orders
l^p, anchored at the finest level, so a reader sees at once where the data reach their slope.
"""

from __future__ import annotations

import re

PANELS = (
    ("(a) strains and angles", "dimensionless / rad",
     (("max_strain", r"$\max|\varepsilon|$"), ("max_psi", r"$\max|\psi|$"))),
    ("(b) lengths", "length (units of the domain)",
     (("max_gap", r"$\max|g|$ (intercell gap)"), ("max_dist", r"$\max|y - y_{\mathrm{eff}}|$"))),
    ("(c) stretching and fold energies", "energy",
     (("E_str", r"$E_{\mathrm{str}}$"), ("E_fold", r"$E_{\mathrm{fold}}$"))),
    ("(d) bending-energy limit", "energy",
     (("abs_E_bend_minus_E_eff", r"$|E_{\mathrm{bend}} - E_{\mathrm{eff}}|$"),
      ("abs_E_bend_minus_E_eff_covered", r"$|E_{\mathrm{bend}} - E_{\mathrm{eff}}|$ on the tiled cells"))),
)
COLORS = ("#1f77b4", "#d62728")


GUIDE_OFFSET = 0.4  # guides run this factor below the finest data point, so both stay visible


def _predicted(value):
    """(order, is an upper bound) from an expected-order entry: a number, or "<= C l^p"."""
    if isinstance(value, (int, float)):
        return float(value), False
    m = re.fullmatch(r"<= C l\^(-?[0-9.]+)", str(value))
    return (float(m.group(1)), True) if m else (None, False)


def _guide(ax, ells, finest, order, bound):
    """The line through GUIDE_OFFSET * (finest l, finest value) with slope ``order``."""
    lo, hi = min(ells), max(ells)
    y0 = GUIDE_OFFSET * finest
    ax.loglog([lo, hi], [y0, y0 * (hi / lo) ** order], ":", color="0.45", lw=1.2)
    ax.annotate(("$\\leq$ " if bound else "") + rf"$\ell^{{{order:g}}}$", (hi, y0 * (hi / lo) ** order),
                textcoords="offset points", xytext=(3, 0), fontsize=7, color="0.35", va="center")


def orders_figure(result, series):
    """The study figure (a matplotlib Figure; the caller saves and closes it).

    ``series(result, ansatz)``: the per-level dictionaries of one ansatz.
    """
    import matplotlib.pyplot as plt

    m = result["model"]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7.6))
    for ax, (title, unit, keys) in zip(axes.ravel(), PANELS):
        for ci, (key, label) in enumerate(keys):
            for ansatz in result["ansatzes"]:
                rows = series(result, ansatz)
                ells = [r["ell"] for r in rows]
                vals = [abs(r[key]) for r in rows]
                solid = ansatz == "corrected"
                ax.loglog(ells, vals, "o-" if solid else "s--", color=COLORS[ci], mfc=COLORS[ci] if solid else "none",
                          lw=1.4 if solid else 1.0, ms=4.5, label=f"{label}, {ansatz}")
                order, bound = _predicted(result["expected_orders"].get(ansatz, {}).get(key))
                if order is not None and vals[-1] > 0:
                    _guide(ax, ells, vals[-1], order, bound)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(r"cell size $\ell$")
        ax.set_ylabel(unit)
        ax.grid(True, which="both", alpha=0.25)
        ax.legend(fontsize=7, loc="best")
    fig.suptitle(f"Theorem 2.1 study: {result['design']} {result['mode']} mode  "
                 rf"($E_{{\mathrm{{eff}}}}$ = {result['E_eff']:.6g}; $\alpha_s$ = {m['alpha_s']:g}, "
                 rf"$\alpha_b$ = {m['alpha_b']:g}, $\alpha_f$ = {m['alpha_f']:g}; "
                 "dotted: predicted orders)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    return fig
