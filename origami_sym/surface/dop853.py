"""DOP853 with dense output, events and output points: the one ODE integrator of a soft mode.

Why not ``scipy.integrate.solve_ivp``: importing ``scipy.integrate`` loads ``scipy.special``,
``scipy.optimize``, ``scipy.sparse.linalg`` and SciPy's array-API layer (with ``numpy.f2py``), about
0.3-0.6 s of a ~2 s ``soft-mode`` command (benchmarks/SOFT_MODE.md), for one explicit Runge-Kutta
method. This module is that method and nothing else: the same tableau (:mod:`dop853_tableau`), the
same step-size control, initial step, error norm, 7th-order dense output, event location (Brent's
method with ``xtol = rtol = 4 eps``) and output points, operation for operation as SciPy 1.x
computes them, so that a mode takes the same steps and gives the same numbers bit for bit
(tests/test_dop853.py runs both on the soft-mode systems and on problems with events). The
independent cross-check of the Pfaff integration, ``surface/fields1d.py``, keeps SciPy's integrator.

A port of SciPy's ``scipy/integrate/_ivp`` DOP853 and its C ``brentq``: BSD-3-Clause, Copyright (c)
2001-2002 Enthought, Inc. 2003-2024, SciPy Developers; its notice is at the end of this file.

Reference: E. Hairer, S. P. Norsett, G. Wanner, "Solving Ordinary Differential Equations I:
Nonstiff Problems", Sec. II.4 (initial step), II.6 (dense output), II.10 (DOP853).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from origami_sym.surface import dop853_tableau as tab

EPS = np.finfo(float).eps
SAFETY = 0.9  # steps from the asymptotic error behaviour are multiplied by this
MIN_FACTOR = 0.2  # the largest decrease of the step in one go
MAX_FACTOR = 10.0  # the largest increase
ERROR_EXPONENT = -1.0 / 8.0  # -1 / (error estimator order 7 + 1)

_A = tab.A[:tab.N_STAGES, :tab.N_STAGES]
_C = tab.C[:tab.N_STAGES]
_A_EXTRA = tab.A[tab.N_STAGES + 1:]
_C_EXTRA = tab.C[tab.N_STAGES + 1:]


def _rms(x):
    return np.linalg.norm(x) / x.size ** 0.5


class DenseStep:
    """The 7th-order interpolant of one step from ``t_old`` to ``t``."""

    def __init__(self, t_old, t, y_old, F):
        self.t_old, self.t, self.h, self.y_old, self.F = t_old, t, t - t_old, y_old, F

    def __call__(self, t):
        t = np.asarray(t)
        x = (t - self.t_old) / self.h
        if t.ndim == 0:
            y = np.zeros_like(self.y_old)
        else:
            x = x[:, None]
            y = np.zeros((len(x), len(self.y_old)), dtype=self.y_old.dtype)
        for i, f in enumerate(reversed(self.F)):
            y += f
            if i % 2 == 0:
                y *= x
            else:
                y *= 1 - x
        y += self.y_old
        return y.T


class Solution:
    """The continuous solution: one :class:`DenseStep` per step, the lower step chosen at a
    breakpoint. ``sol(t)`` gives (n,) for a scalar t and (n, m) for m points."""

    def __init__(self, ts, steps):
        self.ts, self.steps, self.n_segments = np.asarray(ts), steps, len(steps)
        self.ascending = bool(self.ts[-1] >= self.ts[0])
        self.side = "left" if self.ascending else "right"
        self.ts_sorted = self.ts if self.ascending else self.ts[::-1]

    def _segment(self, index):
        segment = min(max(index - 1, 0), self.n_segments - 1)
        return segment if self.ascending else self.n_segments - 1 - segment

    def __call__(self, t):
        t = np.asarray(t)
        if t.ndim == 0:
            return self.steps[self._segment(int(np.searchsorted(self.ts_sorted, t, side=self.side)))](t)
        order = np.argsort(t)
        reverse = np.empty_like(order)
        reverse[order] = np.arange(order.shape[0])
        t_sorted = t[order]
        segments = np.searchsorted(self.ts_sorted, t_sorted, side=self.side) - 1
        segments = np.clip(segments, 0, self.n_segments - 1)
        if not self.ascending:
            segments = self.n_segments - 1 - segments
        ys, start = [], 0
        cuts = np.flatnonzero(np.diff(segments)) + 1
        for end in (*cuts.tolist(), len(segments)):
            ys.append(self.steps[segments[start]](t_sorted[start:end]))
            start = end
        return np.hstack(ys)[:, reverse]


@dataclass
class Result:
    """What :func:`solve` found (the fields of SciPy's ``OdeResult`` that this package reads)."""

    t: np.ndarray
    y: np.ndarray
    sol: Solution | None
    t_events: list | None
    y_events: list | None
    nfev: int
    status: int  # 0: reached the end, 1: a terminal event, -1: the step became too small
    message: str


class _Stepper:
    """The state of one DOP853 integration (SciPy's ``DOP853`` and its ``RungeKutta`` base)."""

    def __init__(self, fun, t0, y0, t_bound, rtol, atol):
        self.nfev = 0
        self._fun = fun
        self.t, self.y, self.t_bound, self.t_old = t0, y0, t_bound, None
        self.direction = np.sign(t_bound - t0) if t_bound != t0 else 1
        if np.any(rtol < 100 * EPS):
            warnings.warn(f"At least one element of `rtol` is too small. Setting `rtol = np.maximum(rtol, "
                          f"{100 * EPS})`.", stacklevel=4)
            rtol = np.maximum(rtol, 100 * EPS)
        self.rtol, self.atol = rtol, np.asarray(atol)
        if np.any(self.atol < 0):
            raise ValueError("atol must be >= 0")
        self.f = self.fun(self.t, self.y)
        self.h_abs = self._initial_step()
        self.K_extended = np.empty((tab.N_STAGES_EXTENDED, y0.size), dtype=y0.dtype)
        self.K = self.K_extended[:tab.N_STAGES + 1]
        self.h_previous = self.y_old = None
        self.finished = False

    def fun(self, t, y):
        self.nfev += 1
        return np.asarray(self._fun(t, y), dtype=self.y.dtype)

    def _initial_step(self):
        """Hairer-Norsett-Wanner II.4, as SciPy's ``select_initial_step`` (no maximum step)."""
        y0, f0, t0 = self.y, self.f, self.t
        length = abs(self.t_bound - t0)
        if y0.size == 0:
            return np.inf
        if length == 0.0:
            return 0.0
        scale = self.atol + np.abs(y0) * self.rtol
        d0, d1 = _rms(y0 / scale), _rms(f0 / scale)
        h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
        h0 = min(h0, length)
        f1 = self.fun(t0 + h0 * self.direction, y0 + h0 * self.direction * f0)
        d2 = _rms((f1 - f0) / scale) / h0
        h1 = max(1e-6, h0 * 1e-3) if d1 <= 1e-15 and d2 <= 1e-15 else (0.01 / max(d1, d2)) ** (1 / 8)
        return min(100 * h0, h1, length, np.inf)

    def _rk_step(self, t, y, h):
        K = self.K
        K[0] = self.f
        for s, (a, c) in enumerate(zip(_A[1:], _C[1:]), start=1):
            dy = np.dot(K[:s].T, a[:s]) * h
            K[s] = self.fun(t + c * h, y + dy)
        y_new = y + h * np.dot(K[:-1].T, tab.B)
        f_new = self.fun(t + h, y_new)
        K[-1] = f_new
        return y_new, f_new

    def _error_norm(self, h, scale):
        K = self.K
        err5 = np.dot(K.T, tab.E5) / scale
        err3 = np.dot(K.T, tab.E3) / scale
        err5_norm_2 = np.linalg.norm(err5) ** 2
        err3_norm_2 = np.linalg.norm(err3) ** 2
        if err5_norm_2 == 0 and err3_norm_2 == 0:
            return 0.0
        denom = err5_norm_2 + 0.01 * err3_norm_2
        return np.abs(h) * err5_norm_2 / np.sqrt(denom * len(scale))

    def step(self):
        """One accepted step (False if the step size fell below 10 ulp of t)."""
        t, y = self.t, self.y
        if self.y.size == 0 or t == self.t_bound:
            self.t_old, self.t, self.finished = t, self.t_bound, True
            return True
        min_step = 10 * np.abs(np.nextafter(t, self.direction * np.inf) - t)
        h_abs = min_step if self.h_abs < min_step else self.h_abs
        rejected = False
        while True:
            if h_abs < min_step:
                return False
            t_new = t + h_abs * self.direction
            if self.direction * (t_new - self.t_bound) > 0:
                t_new = self.t_bound
            h = t_new - t
            h_abs = np.abs(h)
            y_new, f_new = self._rk_step(t, y, h)
            scale = self.atol + np.maximum(np.abs(y), np.abs(y_new)) * self.rtol
            error_norm = self._error_norm(h, scale)
            if error_norm < 1:
                factor = MAX_FACTOR if error_norm == 0 else min(MAX_FACTOR, SAFETY * error_norm ** ERROR_EXPONENT)
                h_abs *= min(1, factor) if rejected else factor
                break
            h_abs *= max(MIN_FACTOR, SAFETY * error_norm ** ERROR_EXPONENT)
            rejected = True
        self.h_previous, self.y_old = h, y
        self.t_old, self.t, self.y, self.h_abs, self.f = t, t_new, y_new, h_abs, f_new
        self.finished = bool(self.direction * (self.t - self.t_bound) >= 0)
        return True

    def dense(self):
        """The interpolant of the last step (three more stages)."""
        if self.y.size == 0 or self.t == self.t_old:
            return _Constant(self.y)
        K, h = self.K_extended, self.h_previous
        for s, (a, c) in enumerate(zip(_A_EXTRA, _C_EXTRA), start=tab.N_STAGES + 1):
            dy = np.dot(K[:s].T, a[:s]) * h
            K[s] = self.fun(self.t_old + c * h, self.y_old + dy)
        F = np.empty((tab.INTERPOLATOR_POWER, self.y.size), dtype=self.y_old.dtype)
        f_old = K[0]
        delta_y = self.y - self.y_old
        F[0] = delta_y
        F[1] = h * f_old - delta_y
        F[2] = 2 * delta_y - h * (self.f + f_old)
        F[3:] = h * np.dot(tab.D, K)
        return DenseStep(self.t_old, self.t, self.y_old, F)


class _Constant:
    def __init__(self, y):
        self.y = y

    def __call__(self, t):
        t = np.asarray(t)
        return self.y if t.ndim == 0 else np.repeat(self.y[:, None], t.shape[0], axis=1)


def brentq(f, xa, xb, xtol, rtol, maxiter=100):
    """A root of f in [xa, xb] (f(xa), f(xb) of opposite signs) by Brent's method, step for step as
    SciPy's C ``brentq`` (Charles Harris), so an event lands on the same double."""
    xpre, xcur = xa, xb
    xblk = fblk = spre = scur = 0.0
    fpre, fcur = f(xpre), f(xcur)
    if fpre == 0:
        return xpre
    if fcur == 0:
        return xcur
    if math.copysign(1, fpre) == math.copysign(1, fcur):
        raise ValueError("brentq: f(a) and f(b) must have different signs")
    for _ in range(maxiter):
        if fpre != 0 and fcur != 0 and math.copysign(1, fpre) != math.copysign(1, fcur):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2
        sbis = (xblk - xcur) / 2
        if fcur == 0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # interpolate
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # extrapolate
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2 * abs(stry) < min(abs(spre), 3 * abs(sbis) - delta):  # good short step
                spre, scur = scur, stry
            else:
                spre = scur = sbis
        else:
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = f(xcur)
    raise RuntimeError(f"brentq: no convergence in {maxiter} iterations")


def _active(g, g_new, direction):
    g, g_new = np.asarray(g), np.asarray(g_new)
    up = (g <= 0) & (g_new >= 0)
    down = (g >= 0) & (g_new <= 0)
    return np.nonzero(up & (direction > 0) | down & (direction < 0) | (up | down) & (direction == 0))[0]


def _roots(step, events, active, count, max_events, t_old, t):
    """The events of ``active`` inside the step, in time order, cut after the first terminal one."""
    roots = np.asarray([brentq(lambda s, e=events[k]: float(e(s, step(s))), t_old, t, 4 * EPS, 4 * EPS)
                        for k in active])
    if np.any(count[active] >= max_events[active]):
        order = np.argsort(roots) if t > t_old else np.argsort(-roots)
        active, roots = active[order], roots[order]
        last = np.nonzero(count[active] >= max_events[active])[0][0]
        return active[:last + 1], roots[:last + 1], True
    return active, roots, False


def solve(fun, t_span, y0, *, rtol=1e-3, atol=1e-6, dense_output=False, t_eval=None, events=None):
    """Integrate y' = fun(t, y) over ``t_span`` with DOP853 (the arguments and the result as
    ``scipy.integrate.solve_ivp(..., method="DOP853")``; events are callables ``e(t, y)`` with
    optional ``terminal`` and ``direction`` attributes)."""
    t0, tf = map(float, t_span)
    y0 = np.asarray(y0)
    y0 = y0.astype(complex if np.issubdtype(y0.dtype, np.complexfloating) else float, copy=False)
    if y0.ndim != 1:
        raise ValueError("y0 must be 1-dimensional")
    if t_eval is not None:
        t_eval = np.asarray(t_eval, dtype=float)
        if t_eval.ndim != 1 or np.any(t_eval < min(t0, tf)) or np.any(t_eval > max(t0, tf)):
            raise ValueError("t_eval must be 1-dimensional and within t_span")
        d = np.diff(t_eval)
        if tf > t0 and np.any(d <= 0) or tf < t0 and np.any(d >= 0):
            raise ValueError("t_eval must be sorted in the direction of integration")
        if tf > t0:
            t_eval_i = 0
        else:
            t_eval = t_eval[::-1]
            t_eval_i = t_eval.shape[0]
    stepper = _Stepper(fun, t0, y0, tf, rtol, atol)
    ts, ys, ti, steps = ([t0], [y0], None, []) if t_eval is None else ([], [], [t0], [])
    if events is not None:
        events = (events,) if callable(events) else tuple(events)
        max_events = np.array([np.inf if not getattr(e, "terminal", False) else float(e.terminal) for e in events])
        event_dir = np.array([float(getattr(e, "direction", 0)) for e in events])
        count = np.zeros(len(events))
        g = [e(t0, y0) for e in events]
        t_events, y_events = [[] for _ in events], [[] for _ in events]
    else:
        t_events = y_events = None
    status, message = None, "The solver successfully reached the end of the integration interval."
    while status is None:
        if not stepper.step():
            status = -1
            message = f"Required step size is less than spacing between numbers at t = {stepper.t}."
            break
        if stepper.finished:
            status = 0
        t_old, t, y = stepper.t_old, stepper.t, stepper.y
        step = stepper.dense() if dense_output else None
        if dense_output:
            steps.append(step)
        if events is not None:
            g_new = [e(t, y) for e in events]
            active = _active(g, g_new, event_dir)
            if active.size > 0:
                step = step if step is not None else stepper.dense()
                count[active] += 1
                hit, roots, terminate = _roots(step, events, active, count, max_events, t_old, t)
                for e, te in zip(hit, roots):
                    t_events[e].append(te)
                    y_events[e].append(step(te))
                if terminate:
                    status, message = 1, "A termination event occurred."
                    t = roots[-1]
                    y = step(t)
            g = g_new
        if t_eval is None:
            if len(ts) > 1 and ts[-1] == t and dense_output:
                steps.pop()
            else:
                ts.append(t)
                ys.append(y)
        else:
            if stepper.direction > 0:
                t_eval_i_new = np.searchsorted(t_eval, t, side="right")
                t_eval_step = t_eval[t_eval_i:t_eval_i_new]
            else:
                t_eval_i_new = np.searchsorted(t_eval, t, side="left")
                t_eval_step = t_eval[t_eval_i_new:t_eval_i][::-1]
            if t_eval_step.size > 0:
                step = step if step is not None else stepper.dense()
                ts.append(t_eval_step)
                ys.append(step(t_eval_step))
                t_eval_i = t_eval_i_new
            if dense_output:
                ti.append(t)
    if t_events is not None:
        t_events = [np.asarray(te) for te in t_events]
        y_events = [np.asarray(ye) for ye in y_events]
    if t_eval is None:
        ts, ys = np.array(ts), np.vstack(ys).T
    elif ts:
        ts, ys = np.hstack(ts), np.hstack(ys)
    else:
        ts, ys = np.array([]), np.empty((y0.size, 0))
    sol = Solution(ts if t_eval is None else ti, steps) if dense_output else None
    return Result(ts, ys, sol, t_events, y_events, stepper.nfev, status, message)


__all__ = ["DenseStep", "Result", "Solution", "brentq", "solve"]

# SciPy's license, which applies to the parts of this module and of dop853_tableau.py that follow
# scipy/integrate/_ivp (rk.py, dop853_coefficients.py, common.py, ivp.py) and scipy/optimize's brentq.c:
#
# Copyright (c) 2001-2002 Enthought, Inc. 2003-2024, SciPy Developers.
# All rights reserved.
#
# Redistribution and use in source and binary forms, with or without
# modification, are permitted provided that the following conditions
# are met:
#
# 1. Redistributions of source code must retain the above copyright
#    notice, this list of conditions and the following disclaimer.
#
# 2. Redistributions in binary form must reproduce the above
#    copyright notice, this list of conditions and the following
#    disclaimer in the documentation and/or other materials provided
#    with the distribution.
#
# 3. Neither the name of the copyright holder nor the names of its
#    contributors may be used to endorse or promote products derived
#    from this software without specific prior written permission.
#
# THIS SOFTWARE IS PROVIDED BY THE COPYRIGHT HOLDERS AND CONTRIBUTORS
# "AS IS" AND ANY EXPRESS OR IMPLIED WARRANTIES, INCLUDING, BUT NOT
# LIMITED TO, THE IMPLIED WARRANTIES OF MERCHANTABILITY AND FITNESS FOR
# A PARTICULAR PURPOSE ARE DISCLAIMED. IN NO EVENT SHALL THE COPYRIGHT
# OWNER OR CONTRIBUTORS BE LIABLE FOR ANY DIRECT, INDIRECT, INCIDENTAL,
# SPECIAL, EXEMPLARY, OR CONSEQUENTIAL DAMAGES (INCLUDING, BUT NOT
# LIMITED TO, PROCUREMENT OF SUBSTITUTE GOODS OR SERVICES; LOSS OF USE,
# DATA, OR PROFITS; OR BUSINESS INTERRUPTION) HOWEVER CAUSED AND ON ANY
# THEORY OF LIABILITY, WHETHER IN CONTRACT, STRICT LIABILITY, OR TORT
# (INCLUDING NEGLIGENCE OR OTHERWISE) ARISING IN ANY WAY OUT OF THE USE
# OF THIS SOFTWARE, EVEN IF ADVISED OF THE POSSIBILITY OF SUCH DAMAGE.
