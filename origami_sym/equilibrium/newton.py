"""Newton's method with a backtracking line search for the bar-and-hinge equilibrium problem.

Minimizes Pi(y) = E_tot(y) - f.y (eq:TotalBarHingeEnergy plus the work of dead loads f) over
the free dofs; the clamped dofs keep their values.

* Direction: solve (H + mu I) dx = -g with a sparse direct solver (:mod:`.linear`; the default
  ``"auto"`` is CHOLMOD's supernodal Cholesky with its AMD ordering when cvxopt is installed,
  else SciPy's SuperLU with the lattice nested-dissection ordering; the choice is measured in
  benchmarks/RELAX.md). The ordering and CHOLMOD's symbolic analysis are computed once per solve
  (the pattern is fixed) and reused for every iteration and shift. Indefinite Hessians
  (buckling, saddles of the initial guess) are handled by a shift: mu starts at 0 (or a tenth of
  the last accepted shift); while the factorization fails (singular; not positive definite for
  Cholesky) or dx is not a descent direction (g.dx >= -1e-12 |g| |dx|), mu grows by 10x from
  1e-8 mean|diag H|. An LU factorization of an indefinite matrix can still give a descent
  direction; the line search keeps it safe.
* Step: Armijo backtracking (c = 1e-4, halving) on Pi; a trial point outside the kernels'
  domain (degenerate panel, angle at +-pi) counts as Pi = +inf. Every accepted step lowers Pi.
* Convergence: |g_free|_2 <= max(gtol g_ref, floor), g_ref = |g_free(y0)|_2 (the gradient of
  the starting point of this solve), floor = 64 eps |s_free|_2 with s the per-dof sum of the
  magnitudes of all element gradient contributions (the size of the gradient's own round-off),
  or Pi stagnating at round-off (|dPi| <= 64 eps |Pi|) once the gradient is within 1e3 x floor.
* Cost: after an accepted full step (t = 1, the quadratic phase) the gradient is evaluated
  first with the first-order kernels (``System.gradient``, ~10x cheaper than the Hessian), and
  the Hessian is assembled only when the gradient test fails: the Hessian at the converged point
  is never used. The round-off floor of that test is the previous iterate's (the scale is a sum
  of element gradient magnitudes, continuous in y; it moves by the step's relative size).
* Chord steps (memory-tight solves only): while the last step lowered |g| at least
  1 / CHORD_CONTRACTION-fold, the next direction reuses the factor of the last Hessian (a solve
  instead of an assembly and a factorization; recorded as ``chord`` in the history); a chord
  direction that is not a descent direction, or weaker contraction, gives a Newton step again.
  At 2^-5 (Miura bend recovery) chord steps contracted |g| by ~0.03 each and reached the same
  energy to 1e-16 with 2 factorizations instead of 3.
* Memory: before the first factorization :func:`~.linear.check_memory` refuses (one line with
  the estimate) a solve whose factor and Hessian copies would not fit in the available memory;
  the CSR Hessian is dropped once the solver holds its copy; when that estimate exceeds a quarter
  of the available memory, the factor is dropped after each direction so the next Hessian
  assembly does not run next to it (one symbolic analysis per iteration instead of one per solve),
  and the assembly's CSR index arrays are rebuilt at each assembly instead of kept.
* Round-off regime: when the predicted decrease -g.dx is below 1e3 eps |Pi|, Armijo cannot
  decide; the full step is then accepted if it at least halves |g| and raises Pi by at most that
  round-off (recorded as ``roundoff_step`` in the history), otherwise the solve stops (at 2^-7
  the gradient's own round-off, from strains of bars of length l between coordinates of size 1,
  reached ~1.4e-10 g_ref and steps lowered |g| by 0.1 % each: halving tells progress from noise).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from origami_sym.equilibrium.linear import (
    NEEDS_ORDERING,
    SOLVERS,
    Factorization,
    available_memory,
    check_memory,
    check_solver,
    default_solver,
    dof_permutation,
    trim_heap,
)
from origami_sym.errors import BarHingeError

EPS = np.finfo(float).eps
ROUNDOFF = 1e3 * EPS  # relative size of the round-off of Pi (a sum of many element energies)
CHORD_CONTRACTION = 0.25  # chord steps continue while each lowers |g| 4x (a solve: ~1/10 of a factorization at 2^-7)
SOLVER = SOLVERS["superlu"]  # the always-available fallback


@dataclass
class NewtonOptions:
    gtol: float = 1e-10
    max_iter: int = 60
    armijo: float = 1e-4
    max_backtracks: int = 40
    solver: str = "auto"  # "auto" (resolved here: see linear.default_solver) or a key of linear.SOLVERS

    def __post_init__(self):
        if self.solver == "auto":
            self.solver = default_solver()
        check_solver(self.solver)


@dataclass
class NewtonReport:
    converged: bool
    iterations: int
    grad_norm: float
    grad_ref: float
    grad_floor: float
    energies: tuple  # (E_str, E_bend, E_fold) at the end
    work: float  # f.(y - y0)
    history: list = field(default_factory=list)  # per iteration: Pi, |g|, step, shift
    solver: str = SOLVER
    seconds: float = 0.0
    reason: str = ""
    timings: dict = field(default_factory=dict)  # seconds: derivatives (Hessian assembly), gradient_first, linear, rest


class _Problem:
    def __init__(self, system, forces, y0):
        self.system = system
        self.f = None if forces is None else np.asarray(forces, dtype=float).reshape(-1)
        self.y0 = y0.reshape(-1).copy()

    def potential(self, y):
        try:
            E = self.system.energy(y.reshape(self.system.x.shape))
        except BarHingeError:
            return np.inf, None
        work = 0.0 if self.f is None else float(self.f @ (y - self.y0))
        return sum(E) - work, E


def _descends(g, dx):
    """dx is finite and a descent direction for the gradient g (beyond round-off of g.dx)."""
    return bool(np.all(np.isfinite(dx)) and float(g @ dx) < -1e-12 * np.linalg.norm(g) * np.linalg.norm(dx))


def _direction(dscale, g, mu_start, factorization):
    """Newton direction from the Hessian loaded into ``factorization``; dscale = mean |diag H|."""
    mu = mu_start
    for _ in range(40):
        try:
            dx = -factorization.solve(None, mu, g)
            if _descends(g, dx):
                return dx, mu
        except ArithmeticError:  # singular, or not positive definite (Cholesky)
            pass
        mu = max(10 * mu, 1e-8 * dscale)
    raise BarHingeError("Newton: no descent direction even with a large shift (the Hessian is not finite?)")


def newton(system, y0, forces=None, options=None, callback=None):
    """Relax ``y0`` (vertex array) with the clamped vertices of ``system`` fixed at their values in
    ``y0``; ``forces`` (same shape) are dead loads. Returns (y, NewtonReport)."""
    opt = options or NewtonOptions()
    t0 = time.perf_counter()
    y = np.array(y0, dtype=float).reshape(-1)
    if not np.all(np.isfinite(y)):
        raise BarHingeError("initial vertex positions contain non-finite values")
    prob = _Problem(system, forces, y)
    free = system.free
    perm = dof_permutation(system.pattern.shape, system.clamped) if opt.solver in NEEDS_ORDERING else None
    factorization = Factorization(opt.solver, perm)
    # refuse before factorizing what cannot fit; keep the factor between iterations only when
    # it is small next to the free memory (else it is dropped while the next Hessian is assembled)
    available = available_memory()
    estimate = check_memory(system, opt.solver, available) if system.n_free else None
    release = estimate is not None and available is not None and estimate[0] > available / 4
    pi, E = prob.potential(y)
    if not np.isfinite(pi):
        system.energy(y.reshape(system.x.shape))  # raises the kernel's message
    history, mu, g_ref, reason = [], 0.0, None, "max_iter"
    converged = False
    timings = {"derivatives": 0.0, "gradient_first": 0.0, "linear": 0.0}
    f_free = 0.0 if prob.f is None else prob.f[free]
    full_step, floor = False, 0.0

    def assemble():
        if release:
            factorization.release()  # the old factor is not alive next to the new Hessian
            trim_heap()
        clock = time.perf_counter()
        E, g_full, H, scale = system.derivatives(y.reshape(system.x.shape))
        timings["derivatives"] += time.perf_counter() - clock
        dscale = float(np.mean(np.abs(H.diagonal()))) if H.shape[0] else 1.0
        factorization.load(H)
        del H  # CHOLMOD holds its own copy: the CSR values are not alive next to the factor
        if release:
            system.release_csr()
        g = g_full[free] - f_free
        floor = 64 * EPS * float(np.linalg.norm(scale[free] + (0 if prob.f is None else np.abs(prob.f[free]))))
        return E, g, float(np.linalg.norm(g)), floor, dscale

    for it in range(opt.max_iter + 1):
        clock = time.perf_counter()
        chord = False
        if full_step:  # quadratic phase: the cheap gradient first (see the module docstring)
            g_cheap = system.gradient(y.reshape(system.x.shape))[1][free] - f_free
            gn = float(np.linalg.norm(g_cheap))
            timings["gradient_first"] += time.perf_counter() - clock
            # memory-tight solves reuse the last factor while it contracts the gradient (chord step)
            chord = release and factorization.factored() and gn <= CHORD_CONTRACTION * history[-1]["grad_norm"]
        if not full_step or (gn > max(opt.gtol * g_ref, floor) and it < opt.max_iter and system.n_free):
            if chord:
                g = g_cheap
            else:
                E, g, gn, floor, dscale = assemble()
        if g_ref is None:
            g_ref = gn
        history.append({"iteration": it, "Pi": pi, "grad_norm": gn, "shift": mu})
        if callback is not None:
            callback(it, y, gn)
        if gn <= max(opt.gtol * g_ref, floor) or system.n_free == 0:
            converged, reason = True, "gradient"
            break
        if it == opt.max_iter:
            break
        clock = time.perf_counter()
        if chord:
            dx = -factorization.solve(None, mu, g)  # the factor of an earlier iterate's Hessian: no factorization
            if _descends(g, dx):
                history[-1]["chord"] = True
            else:  # not a descent direction: a Newton step after all
                E, g, gn, floor, dscale = assemble()
                chord = False
        if not chord:
            dx, mu = _direction(dscale, g, mu / 10, factorization)
        timings["linear"] += time.perf_counter() - clock
        slope = float(g @ dx)
        t, accepted = 1.0, False
        if -slope <= ROUNDOFF * abs(pi):
            # the predicted decrease is below the energy's round-off: Armijo cannot tell, so the
            # full step is taken when it lowers the gradient norm without raising Pi beyond round-off
            trial = y.copy()
            trial[free] += dx
            pi_t, E_t = prob.potential(trial)
            if np.isfinite(pi_t) and pi_t <= pi + ROUNDOFF * abs(pi):
                g_t = system.gradient(trial.reshape(system.x.shape))[1][free] - (0.0 if prob.f is None else prob.f[free])
                if np.linalg.norm(g_t) < 0.5 * gn:  # progress, not round-off noise of the gradient
                    history[-1]["step"] = 1.0
                    history[-1]["roundoff_step"] = True
                    y, pi, E, full_step = trial, pi_t, E_t, False  # its gradient is known: no cheap test
                    continue
            converged, reason = gn <= 1e3 * floor, "round-off stagnation"
            break
        for _ in range(opt.max_backtracks):
            trial = y.copy()
            trial[free] += t * dx
            pi_t, E_t = prob.potential(trial)
            if pi_t <= pi + opt.armijo * t * slope:
                accepted = True
                break
            t *= 0.5
        if not accepted:
            if gn <= 1e3 * floor or abs(pi_t - pi) <= 64 * EPS * abs(pi):
                converged, reason = gn <= 1e3 * floor, "round-off stagnation"
            else:
                reason = "line search failed"
            break
        history[-1]["step"] = t
        stagnated = abs(pi - pi_t) <= 64 * EPS * abs(pi)
        y, pi, E, full_step = trial, pi_t, E_t, t == 1.0
        if stagnated and gn <= 1e3 * floor:
            gn = float(np.linalg.norm(system.gradient(y.reshape(system.x.shape))[1][free] - f_free))
            converged, reason = True, "round-off stagnation"
            history.append({"iteration": it + 1, "Pi": pi, "grad_norm": gn, "shift": mu})
            break
    work = 0.0 if prob.f is None else float(prob.f @ (y - prob.y0))
    seconds = time.perf_counter() - t0
    timings["rest"] = seconds - sum(timings.values())
    report = NewtonReport(converged, history[-1]["iteration"], gn, g_ref, floor, tuple(E), work, history,
                          solver=SOLVERS[opt.solver], seconds=seconds, reason=reason, timings=timings)
    return y.reshape(system.x.shape), report


__all__ = ["NewtonOptions", "NewtonReport", "SOLVER", "newton"]
