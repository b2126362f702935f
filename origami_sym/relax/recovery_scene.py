"""The energy limit from below (issue 12, item 5): relax the recovery sequence with its boundary.

For a soft mode and l = 2^-K: build the corrected construction of Sec. 4.2 (an upper bound of
Theorem 2.1, E_constructed), clamp the boundary strip one cell wide at the constructed
positions, relax the interior with Newton, and compare E_relaxed with E_constructed, with
E_eff (the integral of eq:Weff on the mode's domain) and with E_eff on the tiled cells
(``E_eff_covered``, free of the floor(L/l) boundary margin). E_relaxed <= E_constructed holds
by construction (Newton only accepts energy-decreasing steps from the constructed state).
"""

from __future__ import annotations

import numpy as np

from origami_sym.barhinge.energy import energies
from origami_sym.barhinge.recovery import _line_fields, fitted_order, recover
from origami_sym.relax.assembly import System
from origami_sym.relax.boundary import Clamp, strip
from origami_sym.relax.solve import relax


def measures(mode, pattern, origin, y, model, clamped):
    """max |strain|, max |psi| over the panels with a free corner, max |y - y_eff| over the free
    vertices (eq:MainEsts restricted to the relaxed interior)."""
    out = energies(pattern, y, model, arrays=True)
    free = ~clamped
    panel_free = free[:-1, :-1] | free[1:, :-1] | free[:-1, 1:] | free[1:, 1:]
    y_eff = _line_fields(mode).y_at(origin + pattern.reference()[..., :2])
    dist = np.linalg.norm(y - y_eff, axis=-1)
    return {"max_strain": float(np.max(np.abs(out["strain"][panel_free]))),
            "max_psi": float(np.max(np.abs(out["psi"][panel_free]))),
            "max_dist": float(np.max(dist[free]))}


def recovery_level(mode, level, model, fold_convention="both", options=None, keep=False):
    ell = 2.0 ** -level
    row = recover(mode, ell, model=model, ansatz="corrected", keep=True)
    arrays = row.pop("arrays")
    pattern, y_c = arrays["pattern"], arrays["y"]
    origin = arrays["x"][0, 0, :2] - pattern.reference()[0, 0, :2]
    system = System(pattern, model, fold_convention=fold_convention)
    clamps = [Clamp(strip(pattern, 1), None, "boundary strip (1 cell)")]
    y, summary = relax(system, y_c, clamps, options=options)
    interior = ~clamps[0].mask
    E_c, E_r = summary["E_initial"]["total"], summary["E_final"]["total"]
    result = {"ell": ell, "level": level, **summary,
              "E_eff_covered": row["E_eff_covered"],
              "E_relaxed_over_E_constructed": E_r / E_c,
              "relaxation_gain": E_c - E_r,
              "max_gap_constructed": row["max_gap"],
              "constructed": measures(mode, pattern, origin, y_c, model, ~interior),
              "relaxed": measures(mode, pattern, origin, y, model, ~interior)}
    if keep:
        x = arrays["x"]
        result["arrays"] = {"pattern": pattern, "x": x, "initial": y_c, "relaxed": y,
                            "clamped": system.clamped.reshape(pattern.shape), "origin": origin}
    return result


def recovery_study(mode, levels, model, fold_convention="both", options=None, keep=False):
    E_eff = mode.energy()[0]
    rows = []
    for k in levels:
        r = recovery_level(mode, k, model, fold_convention, options, keep)
        r["E_eff"] = E_eff
        r["abs_E_relaxed_minus_E_eff"] = abs(r["E_final"]["total"] - E_eff)
        r["abs_E_relaxed_minus_E_eff_covered"] = abs(r["E_final"]["total"] - r["E_eff_covered"])
        rows.append(r)
    orders = {}
    if len(rows) > 1:
        ells = [r["ell"] for r in rows]
        for key, get in (("relaxation_gain", lambda r: r["relaxation_gain"]),
                         ("abs_E_relaxed_minus_E_eff_covered", lambda r: r["abs_E_relaxed_minus_E_eff_covered"]),
                         ("relaxed.max_strain", lambda r: r["relaxed"]["max_strain"]),
                         ("relaxed.max_psi", lambda r: r["relaxed"]["max_psi"]),
                         ("relaxed.max_dist", lambda r: r["relaxed"]["max_dist"]),
                         ("E_final.str", lambda r: r["E_final"]["str"])):
            vals = [get(r) for r in rows]
            orders[key] = fitted_order(ells, vals) if all(v > 0 for v in vals) else None
    return {"E_eff": E_eff, "levels": rows, "orders": orders}


__all__ = ["measures", "recovery_level", "recovery_study"]
