"""Load stepping around :func:`~origami_sym.equilibrium.newton.newton`, and the per-solve summary.

At load factor s = 1/n, 2/n, ..., 1 the clamped sets are put at their rigid motion at s
(rotation angle s phi, translation s t, applied to their positions in the initial state) and
the dead loads are s f. Vertices of a moved clamp set are carried along rigidly; the free ones
start from

* ``predictor="none"``: the previous equilibrium y_{k-1} (their neighbours' previous
  displacement left alone, so a step must be small enough for Newton to recover - the default
  step count grows with the prescribed rotation, one step per ``MAX_STEP_ANGLE`` radians);
* ``predictor="secant"`` (default): the extrapolation y_{k-1} + (y_{k-1} - y_{k-2}) of the last
  two equilibria (y_0 = the initial state), second-order accurate in the step for a smooth load
  path; the clamped vertices stay exactly at their motion at s. It is used only when both earlier
  solves converged and its potential Pi = E - s f.y is finite and not above the plain start's
  (otherwise the plain start runs: a predictor must never make a step worse). Newton's stopping
  test is relative to the gradient at its start; with the predictor the start is closer, so the
  relative tolerance is rescaled by |g(plain start)| / |g(predictor)| - the same absolute
  target as without it, hence the same equilibria to the solver tolerance.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from origami_sym.equilibrium.boundary import check_pins_rigid_motions
from origami_sym.equilibrium.newton import NewtonOptions, newton
from origami_sym.errors import BarHingeError, SceneError

MAX_STEP_ANGLE = 0.05
PREDICTORS = ("secant", "none")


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


def _potential_and_gradient(system, y, f):
    """(Pi, |g_free|) at y for dead loads f (None: no loads); Pi = +inf outside the kernels' domain."""
    try:
        E, g = system.gradient(y)
    except BarHingeError:
        return np.inf, np.inf
    g = g[system.free]
    if f is None:
        return E, float(np.linalg.norm(g))
    f = f.reshape(-1)
    return E - float(f @ y.reshape(-1)), float(np.linalg.norm(g - f[system.free]))


def _secant_start(system, plain, y_prev, y_prev2, clamped, f, options):
    """The secant predictor of a load step (module docstring): (start, options, used)."""
    trial = plain.copy()
    free = ~clamped
    trial[free] = 2 * y_prev[free] - y_prev2[free]
    pi_plain, g_plain = _potential_and_gradient(system, plain, f)
    pi_trial, g_trial = _potential_and_gradient(system, trial, f)
    if not (np.isfinite(pi_trial) and pi_trial <= pi_plain and 0 < g_trial < np.inf):
        return plain, options, False
    gtol = options.gtol * g_plain / g_trial  # the plain start's absolute target
    return trial, replace(options, gtol=gtol), True


def relax(system, y0, clamps, forces=None, load_steps=None, options=None, predictor="secant"):
    """Equilibrium of ``system`` from ``y0`` under ``clamps`` (list of Clamp) and dead ``forces``;
    ``predictor``: "secant" or "none" (module docstring).
    Returns (y, summary) with the energies before and after, iterations, gradient norms per step."""
    if predictor not in PREDICTORS:
        raise SceneError(f"unknown predictor {predictor!r}; predictors are {', '.join(PREDICTORS)}")
    options = options or NewtonOptions()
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
    y, reports, used = y0.copy(), [], []
    y_prev2 = None  # the equilibrium before y (y0 counts as the one at s = 0)
    for k in range(1, steps + 1):
        s = k / steps
        f = None if forces is None else s * np.asarray(forces, dtype=float)
        start = y.copy()
        for c in clamps:
            if c.motion is not None:
                start[c.mask] = c.motion.apply(y0[c.mask], s)
        opts, use = options, False
        if predictor == "secant" and y_prev2 is not None and all(r.converged for r in reports[-2:]):
            start, opts, use = _secant_start(system, start, y, y_prev2, mask, f, options)
        y_prev2 = y
        y, rep = newton(system, start, f, options=opts)
        reports.append(rep)
        used.append(use)
    last = reports[-1]
    summary = {
        "vertices": system.n_vertices, "free_dofs": system.n_free, "clamped": int(mask.sum()),
        "E_initial": energies_dict(E0), "E_final": energies_dict(last.energies),
        "work": 0.0 if forces is None else float(np.sum(np.asarray(forces) * (y - y0))),
        "iterations": int(sum(r.iterations for r in reports)),
        "load_steps": steps, "grad_norm": last.grad_norm, "grad_ref": last.grad_ref, "grad_floor": last.grad_floor,
        "converged": bool(all(r.converged for r in reports)), "stop_reason": last.reason,
        "predictor": predictor, "predicted_steps": int(sum(used)),
        "step_iterations": [int(r.iterations) for r in reports],
        "solver": last.solver, "fold_convention": system.fold_convention,
        "seconds": float(sum(r.seconds for r in reports)),
        "timings": {k: float(sum(r.timings.get(k, 0.0) for r in reports)) for k in last.timings},
        "history": [h for r in reports for h in r.history],
    }
    return y, summary


__all__ = ["MAX_STEP_ANGLE", "PREDICTORS", "clamped_mask", "default_steps", "energies_dict", "relax"]
