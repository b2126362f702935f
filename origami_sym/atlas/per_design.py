"""The per-design columns of a sweep that the parametric kernels do not provide.

* any ``eval`` quantity (:data:`origami_sym.kinematics.quantities.QUANTITIES`): kinematic ones
  from the numeric mechanism (with the row's interval), tensor ones from the exact derivation
  graph at 40 digits, as ``origami-sym eval`` computes them (slow for float designs: the tower
  of a rationalized float vertex has large rationals); non-scalar values are flattened lists;
* ``verify``: the exact tier of the identity registry. Grid points are floats, so the design is
  verified at the exact rational value of its (float) source vertex, placed in the Bravais frame
  exactly (the identities hold for every vertex; this makes the proof path available for any
  point); the cell records ``proved/total`` and the keys of identities that are false or error;
* ``soft_mode``: the standard mode of that kind (``surface.presets.compute_mode``): its energy
  (integral of eq:Weff) and whether all its checks pass.

Each design is independent: an exception is recorded in the design's ``error`` cell.
"""

from __future__ import annotations

import numpy as np


def _kinematic(design, names, theta, inside, interval):
    from origami_sym.kinematics.numeric import NumericMechanism
    from origami_sym.kinematics.quantities import QUANTITIES

    # the interval of the row (the exact one of a float design costs seconds to minutes)
    mech = NumericMechanism(design, interval=interval)
    state = mech.state(np.where(inside, theta, 0.0), outside="nan")
    return {n: np.asarray(QUANTITIES[n].numeric(state), dtype=float) for n in names}


def _tensor(design, names, theta, inside):
    from origami_sym.kinematics.tiers import rationalized
    from origami_sym.tensors import DerivationGraph
    from origami_sym.tensors.evaluate import node_array

    graph = DerivationGraph(rationalized(design))
    return {n: np.array(node_array(graph, n, np.where(inside, theta, 0.0)), dtype=float) for n in names}


def _cells(array, inside):
    out = []
    for j, ok in enumerate(inside):
        if not ok:
            out.append(None)
            continue
        x = np.asarray(array[j], dtype=float)
        out.append(float(x) if x.ndim == 0 else x.ravel().tolist())
    return out


def exact_source_design(design):
    """The design at the exact rational value of its float source vertex, framed exactly."""
    import sympy as sp

    from origami_sym.designs.design import Design
    from origami_sym.designs.frame import to_bravais_frame

    src = design.source if design.source is not None else design.t_r
    exact = [[sp.Rational(float(x)) if isinstance(x, sp.Float) else x for x in t] for t in src]
    return Design.from_vectors(*to_bravais_frame(exact), label=design.label, parameters=design.parameters,
                               source=exact)


def verify_cell(design) -> str:
    from origami_sym.identities.runner import verify

    results = verify(exact_source_design(design), tier="exact")
    applicable = [r for r in results if r.status != "n/a"]
    bad = [r.key for r in applicable if r.status != "proved"]
    text = f"{len(applicable) - len(bad)}/{len(applicable)} proved"
    return text + (f"; not proved: {', '.join(bad)}" if bad else "")


def soft_mode_cells(design, kind):
    from origami_sym.surface.checks import run_checks
    from origami_sym.surface.presets import compute_mode

    mode = compute_mode(design, kind, n=(21, 21))
    checks = run_checks(mode)
    return float(checks["energy"]["E"]), bool(checks["all_passed"])


def design_columns(config, text, theta, inside, extra, interval) -> dict:
    """{"values": name -> list (one per theta), "error": ""} for one valid design."""
    from origami_sym.designs.parse import parse_design
    from origami_sym.kinematics.quantities import QUANTITIES

    k = len(theta)
    values, errors = {}, []
    try:
        design = parse_design(text)
        kin = [n for n in extra if QUANTITIES[n].numeric is not None]
        ten = [n for n in extra if QUANTITIES[n].numeric is None]
        if kin:
            for n, arr in _kinematic(design, kin, theta, inside, interval).items():
                values[n] = _cells(arr, inside)
        if ten and inside.any():
            for n, arr in _tensor(design, ten, theta, inside).items():
                values[n] = _cells(arr, inside)
    except Exception as exc:  # recorded in the rows, never stops the sweep
        errors.append(f"{type(exc).__name__}: {exc}")
        design = None
    if config.verify and design is not None:
        try:
            values["verify"] = [verify_cell(design)] * k
        except Exception as exc:
            errors.append(f"verify: {type(exc).__name__}: {exc}")
    if config.soft_mode and design is not None:
        try:
            energy, passed = soft_mode_cells(design, config.soft_mode)
            values["soft_mode_energy"], values["soft_mode_checks"] = [energy] * k, [passed] * k
        except Exception as exc:
            errors.append(f"soft_mode: {type(exc).__name__}: {exc}")
    return {"values": values, "error": "; ".join(errors)[:500]}
