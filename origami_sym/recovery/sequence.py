"""Origami deformations built from a soft mode of the surface theory, and their energies.

This module samples a computed 1D soft mode (:mod:`origami_sym.surface`) on the cell
centres of a pattern of cell size l, builds the cell-based construction of Sec. 4.2
and evaluates the bar-and-hinge energy, for two ansatzes:

* ``"corrected"``: the construction of the paper, with the auxiliary fields omega, xi,
  d = R_eff delta solving eq:theAuxPDE0 / eq:dSolve (:mod:`origami_sym.recovery.auxiliary`);
  the gaps of eq:theGapsDef are O(l^3) and the panel strains O(l^2);
* ``"naive"``: omega = xi = d = 0, for comparison (gaps O(l^2), strains O(l)).
"""

from __future__ import annotations

import numpy as np

from origami_sym.barhinge.energy import BarHingeModel, energies
from origami_sym.barhinge.pattern import Pattern
from origami_sym.errors import BarHingeError
from origami_sym.recovery.construct import CellFields, build
from origami_sym.surface.fields1d import Lines


def pattern_in_domain(mode, ell):
    """The largest M x N block of cells of size ``ell`` inside the mode's parallelogram domain,
    and the in-plane position of its cell (0, 0) centre."""
    dom = mode.domain
    U0 = mode.coeffs.U0  # columns u0~, v0~
    L1, L2 = lattice_extent(mode)
    M, N = int(np.floor(L1 / ell)) - 1, int(np.floor(L2 / ell)) - 1
    if M < 2 or N < 2:
        raise BarHingeError(f"cell size l = {ell} is too large for the domain (fits {M + 1} x {N + 1} cells; "
                         "need at least 3 x 3)")
    corner = dom.center - 0.5 * (U0 @ np.array([L1, L2]))
    origin = corner + ell * U0 @ np.array([1.0, 1.0])
    t_r = np.array(mode.design.floats, dtype=float)
    return Pattern(float(ell), M, N, t_r), origin


def lattice_extent(mode):
    """(L1, L2): the extent of the mode's domain in lattice coordinates (units of u0~, v0~);
    the pattern of cell size l has floor(L / l) - 1 cells along each (memory estimates use it)."""
    lam = np.linalg.solve(mode.coeffs.U0, np.stack([mode.domain.d1, mode.domain.d2], axis=1))
    return float(abs(lam[0, 0]) + abs(lam[0, 1])), float(abs(lam[1, 0]) + abs(lam[1, 1]))


def covered_domain(mode, pattern, origin):
    """The parallelogram the M x N cells tile (cell (m, n) is x_bar + l [-1/2, 1/2]^2 in lattice
    coordinates, up to the zigzag of its crease boundary, which has zero net area): the domain
    on which E_eff is compared with E_bend at fixed l, free of the O(l) margin that
    :func:`pattern_in_domain` leaves and whose size jumps with floor(L / l)."""
    from origami_sym.surface.reconstruct import Domain

    U0, ell = mode.coeffs.U0, pattern.ell
    return Domain(origin - 0.5 * ell * (U0[:, 0] + U0[:, 1]), pattern.M * ell * U0[:, 0], pattern.N * ell * U0[:, 1],
                  "parallelogram")


ANSATZES = ("corrected", "naive")


def cell_fields(mode, pattern, origin, ansatz="corrected", auxiliary=None):
    """The fields of eq:cellwise1-3 at the cell centres (eq:theKappaFields for kappa).
    ``auxiliary``: the solver of eq:theAuxPDE0 (default :class:`Auxiliary1D` of the mode), any
    object whose ``fields_at(x)`` gives delta, omega, xi at in-plane points, d = R_eff delta."""
    if ansatz not in ANSATZES:
        raise BarHingeError(f"ansatz must be one of {ANSATZES}, got {ansatz!r}")
    U0 = mode.coeffs.U0
    m, n = np.meshgrid(np.arange(pattern.M), np.arange(pattern.N), indexing="ij")
    xbar = origin + pattern.ell * (m[..., None] * U0[:, 0] + n[..., None] * U0[:, 1])
    # the profile depends on s only: evaluate it once per distinct s and broadcast
    lines = Lines(xbar @ np.asarray(mode.params["direction"]))
    f = mode.profile.fields(lines.values)
    z = np.concatenate([f.omega_u0, f.dtheta_u0[..., None], f.omega_v0, f.dtheta_v0[..., None]], axis=-1)
    kappa = np.einsum("...ij,...j->...i", f.c.B, z)
    R, y = _line_fields(mode).at(xbar)
    fields = CellFields(theta=lines.spread(f.theta, copy=False), R=R, y=y, kappa=lines.spread(kappa, copy=False))
    if ansatz == "corrected":
        delta, fields.omega, fields.xi = (auxiliary or _auxiliary(mode)).fields_at(xbar)
        fields.d = np.einsum("...ij,...j->...i", R, delta)
    return fields, xbar


def _auxiliary(mode):
    from origami_sym.recovery.auxiliary import Auxiliary1D

    cached = mode.__dict__.get("_auxiliary")
    if cached is None:
        cached = mode.__dict__["_auxiliary"] = Auxiliary1D(mode)
    return cached


def _line_fields(mode):
    from origami_sym.surface.fields1d import LineFields

    cached = mode.__dict__.get("_line_fields")
    if cached is None:
        cached = mode.__dict__["_line_fields"] = LineFields(mode)
    return cached


def recover(mode, ell, model=None, ansatz="corrected", keep=False, auxiliary=None):
    """One level of the convergence study: the deformed pattern's energies and error measures
    (eq:MainEsts). ``keep=True`` also returns the pattern and the reference and deformed
    vertices (in-plane origin applied) under ``"arrays"``."""
    from origami_sym.kinematics.numeric import NumericMechanism

    pattern, origin = pattern_in_domain(mode, ell)
    fields, _ = cell_fields(mode, pattern, origin, ansatz=ansatz, auxiliary=auxiliary)
    fields.check(mode.coeffs.interval)
    y, max_gap = build(pattern, NumericMechanism(mode.design), fields)
    del fields  # the largest temporaries; the energies need the memory
    out = energies(pattern, y, model or BarHingeModel(), arrays=False)
    row = {
        "ell": ell, "cells": [pattern.M, pattern.N], "vertices": int(np.prod(pattern.shape)),
        "max_strain": out["max_abs_strain"], "max_psi": out["max_abs_psi"],
        "max_dist": _max_dist(mode, pattern, origin, y), "max_gap": max_gap,
        "E_str": out["E_str"], "E_bend": out["E_bend"], "E_fold": out["E_fold"],
        "E_eff_covered": mode.energy(domain=covered_domain(mode, pattern, origin))[0],
    }
    if keep:
        x = pattern.reference()
        x[..., :2] += origin
        row["arrays"] = {"pattern": pattern, "x": x, "y": y}
    return row


def _max_dist(mode, pattern, origin, y):
    """max |y - y_eff(x^)| over the vertices (eq:MainEsts), in blocks of ~2M vertices."""
    lf = _line_fields(mode)
    step = max(1, (1 << 21) // pattern.shape[1])
    best = 0.0
    for r0 in range(0, pattern.shape[0], step):
        r1 = min(pattern.shape[0], r0 + step)
        y_eff = lf.y_at(origin + pattern.reference_rows(r0, r1)[..., :2])
        best = max(best, float(np.max(np.linalg.norm(y[r0:r1] - y_eff, axis=-1))))
    return best


def fitted_order(ells, values):
    """Least-squares slope of log(value) against log(l)."""
    return float(np.polyfit(np.log(ells), np.log(values), 1)[0])
