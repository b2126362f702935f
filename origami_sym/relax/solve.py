"""Load stepping around :func:`~origami_sym.relax.newton.newton`, and the per-solve summary.

At load factor s = 1/n, 2/n, ..., 1 the clamped sets are put at their rigid motion at s
(rotation angle s phi, translation s t, applied to their positions in the initial state) and
the dead loads are s f; each step starts from the previous equilibrium. Vertices of a moved
clamp set are carried along rigidly with their neighbours' previous displacement left alone,
so a step must be small enough for Newton to recover - the default step count grows with the
prescribed rotation (one step per ``MAX_STEP_ANGLE`` radians).
"""

from __future__ import annotations

import numpy as np

from origami_sym.errors import SceneError
from origami_sym.relax.boundary import check_pins_rigid_motions
from origami_sym.relax.newton import NewtonOptions, newton

MAX_STEP_ANGLE = 0.05


def clamped_mask(clamps, shape):
    mask = np.zeros(shape, bool)
    for c in clamps:
        mask |= c.mask
    return mask


def default_steps(clamps):
    angles = [abs(getattr(c.motion, "angle", 0.0)) for c in clamps if c.motion is not None]
    return max(1, int(np.ceil(max(angles, default=0.0) / MAX_STEP_ANGLE)))


def energies_dict(E):
    return {"str": E[0], "bend": E[1], "fold": E[2], "total": E[0] + E[1] + E[2]}


def relax(system, y0, clamps, forces=None, load_steps=None, options=None):
    """Equilibrium of ``system`` from ``y0`` under ``clamps`` (list of Clamp) and dead ``forces``.
    Returns (y, summary) with the energies before and after, iterations, gradient norms per step."""
    y0 = np.asarray(y0, dtype=float)
    mask = clamped_mask(clamps, system.pattern.shape)
    check_pins_rigid_motions(system.x, mask)
    if not np.array_equal(mask.reshape(-1), system.clamped):
        system.set_clamped(mask)
    steps = default_steps(clamps) if load_steps is None else int(load_steps)
    if steps < 1:
        raise SceneError(f"load steps must be >= 1, got {load_steps!r}")
    if forces is not None and not np.all(np.isfinite(forces)):
        raise SceneError("forces contain non-finite values")
    E0 = system.energy(y0)
    y, reports = y0.copy(), []
    for k in range(1, steps + 1):
        s = k / steps
        for c in clamps:
            if c.motion is not None:
                y[c.mask] = c.motion.apply(y0[c.mask], s)
        y, rep = newton(system, y, None if forces is None else s * np.asarray(forces, dtype=float),
                        options=options or NewtonOptions())
        reports.append(rep)
    last = reports[-1]
    summary = {
        "vertices": system.n_vertices, "free_dofs": system.n_free, "clamped": int(mask.sum()),
        "E_initial": energies_dict(E0), "E_final": energies_dict(last.energies),
        "work": 0.0 if forces is None else float(np.sum(np.asarray(forces) * (y - y0))), "iterations": int(sum(r.iterations for r in reports)),
        "load_steps": steps, "grad_norm": last.grad_norm, "grad_ref": last.grad_ref, "grad_floor": last.grad_floor,
        "converged": bool(all(r.converged for r in reports)), "stop_reason": last.reason,
        "solver": last.solver, "fold_convention": system.fold_convention,
        "seconds": float(sum(r.seconds for r in reports)),
        "history": [h for r in reports for h in r.history],
    }
    return y, summary


__all__ = ["MAX_STEP_ANGLE", "clamped_mask", "default_steps", "energies_dict", "relax"]
