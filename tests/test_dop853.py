"""origami_sym.surface.dop853 against SciPy's solve_ivp(method="DOP853"), bit for bit.

The soft-mode path integrates with its own copy of DOP853 so that it need not import
``scipy.integrate`` (benchmarks/SOFT_MODE.md). The claim is that it is the same integrator: the same
tableau, steps, dense output, events and output points. So every comparison here is of the bytes of
the float64 results against SciPy's, the independent reference (SciPy itself is a dependency).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.integrate._ivp import dop853_coefficients as scipy_tableau
from scipy.optimize import brentq as scipy_brentq

from origami_sym.designs import eggbox, miura, vectors
from origami_sym.surface import dop853
from origami_sym.surface import dop853_tableau as tableau
from origami_sym.surface.presets import compute_mode
from origami_sym.surface.profile_ode import SoftModeError


def same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def assert_same_result(ours, ref, probe=None):
    assert ours.status == ref.status and ours.nfev == ref.nfev
    assert same(ours.t, ref.t) and same(ours.y, ref.y)
    if ref.t_events is not None:
        assert len(ours.t_events) == len(ref.t_events)
        for a, b, c, d in zip(ours.t_events, ref.t_events, ours.y_events, ref.y_events):
            assert same(a, b) and same(c, d)
    if ref.sol is not None:
        lo, hi = sorted((float(ref.sol.ts[0]), float(ref.sol.ts[-1])))
        pts = np.linspace(lo, hi, 37) if probe is None else probe
        assert same(ours.sol(pts), ref.sol(pts))
        assert same(ours.sol(pts[5]), ref.sol(pts[5]))
        assert same(ours.sol(ref.sol.ts[1]), ref.sol(ref.sol.ts[1]))  # a breakpoint: the lower step


def test_tableau_is_scipys():
    for name in ("A", "B", "C", "D", "E3", "E5"):
        assert same(getattr(tableau, name), getattr(scipy_tableau, name)), name
    assert (tableau.N_STAGES, tableau.N_STAGES_EXTENDED, tableau.INTERPOLATOR_POWER) == (
        scipy_tableau.N_STAGES, scipy_tableau.N_STAGES_EXTENDED, scipy_tableau.INTERPOLATOR_POWER)


def _pendulum(t, y):
    return [y[1], -math.sin(y[0]) - 0.1 * y[1]]


@pytest.mark.parametrize("span", [(0.0, 20.0), (3.0, -17.0)])
@pytest.mark.parametrize("rtol", [1e-3, 1e-9, 1e-13])
def test_dense_output_and_events(span, rtol):
    def crossing(t, y):
        return y[0]

    def stop(t, y):
        return y[0] + 1.0

    stop.terminal, stop.direction = True, -1
    for events in ([crossing], [crossing, stop]):
        args = dict(rtol=rtol, atol=1e-3 * rtol, dense_output=True, events=events)
        ref = solve_ivp(_pendulum, span, [2.5, 0.0], method="DOP853", **args)
        ours = dop853.solve(_pendulum, span, [2.5, 0.0], **args)
        assert sum(len(t) for t in ref.t_events) >= 1  # an event was found, so their location is compared
        assert_same_result(ours, ref)


def test_output_points_and_complex():
    t_eval = np.linspace(0, 5, 23)
    ref = solve_ivp(_pendulum, (0, 5), [1.0, 0.5], method="DOP853", rtol=1e-11, atol=1e-13, t_eval=t_eval)
    assert_same_result(dop853.solve(_pendulum, (0, 5), [1.0, 0.5], rtol=1e-11, atol=1e-13, t_eval=t_eval), ref)
    back = t_eval[::-1]
    ref = solve_ivp(_pendulum, (5, 0), [1.0, 0.5], method="DOP853", rtol=1e-11, atol=1e-13, t_eval=back)
    assert_same_result(dop853.solve(_pendulum, (5, 0), [1.0, 0.5], rtol=1e-11, atol=1e-13, t_eval=back), ref)

    def rotation(t, y):
        return 1j * y

    ref = solve_ivp(rotation, (0, 3), [1 + 0j], method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True)
    assert_same_result(dop853.solve(rotation, (0, 3), [1 + 0j], rtol=1e-10, atol=1e-12, dense_output=True), ref)


def test_step_too_small_and_tiny_rtol():
    def blow_up(t, y):  # y = 1 / (1 - t): no solution past t = 1
        return y ** 2

    ref = solve_ivp(blow_up, (0, 2), [1.0], method="DOP853", rtol=1e-10, atol=1e-12)
    ours = dop853.solve(blow_up, (0, 2), [1.0], rtol=1e-10, atol=1e-12)
    assert ref.status == -1 and ours.status == -1
    assert same(ours.t, ref.t) and same(ours.y, ref.y) and ours.nfev == ref.nfev
    with pytest.warns(UserWarning, match="rtol"):  # clamped to 100 eps, as SciPy does
        ours = dop853.solve(_pendulum, (0, 1), [1.0, 0.0], rtol=1e-16, atol=1e-16)
    with pytest.warns(UserWarning, match="rtol"):
        ref = solve_ivp(_pendulum, (0, 1), [1.0, 0.0], method="DOP853", rtol=1e-16, atol=1e-16)
    assert_same_result(ours, ref)


@pytest.mark.parametrize("f, a, b", [(lambda x: x ** 3 - 2 * x - 5, 2.0, 3.0), (math.cos, 0.0, 3.0),
                                     (lambda x: math.exp(x) - 1e-8, -30.0, 1.0), (lambda x: x - 0.1, 0.1, 1.0),
                                     (lambda x: math.atan(x - 1e-7), -1e3, 1e4)])
def test_brentq_is_scipys(f, a, b):
    for tol in (4 * dop853.EPS, 1e-12):
        assert dop853.brentq(f, a, b, tol, 4 * dop853.EPS) == scipy_brentq(f, a, b, xtol=tol, rtol=4 * dop853.EPS)
    with pytest.raises(ValueError, match="different signs"):
        dop853.brentq(lambda x: x * x + 1, -1.0, 1.0, 1e-12, 1e-12)


@pytest.fixture
def with_scipy_reference(monkeypatch):
    """Every dop853.solve call of the soft mode also runs SciPy's solve_ivp and compares."""
    calls = []
    own = dop853.solve

    def both(fun, t_span, y0, **options):
        ours = own(fun, t_span, y0, **options)
        ref = solve_ivp(fun, t_span, y0, method="DOP853", **options)
        assert_same_result(ours, ref)
        calls.append(options.get("events") is not None)
        return ours

    monkeypatch.setattr(dop853, "solve", both)
    return calls


@pytest.mark.parametrize("design, kind", [(miura, "mixed"), (eggbox, "twist")])
def test_soft_mode_integrations_are_scipys(with_scipy_reference, design, kind):
    compute_mode(design(), kind, n=(9, 9))
    # the profile (2 directions, with events), the base line (2) and the two half grids (2)
    assert len(with_scipy_reference) >= 6 and any(with_scipy_reference)


def test_event_that_stops_the_mode_is_scipys(with_scipy_reference):
    generic = vectors(t1=[1, -0.5, 0], t2=[1 / 3, 1, 0.5], t3=[-1, -0.5, 0], t4=[0, -1, 0.5])
    with pytest.raises(SoftModeError, match="theta approaches theta-"):
        compute_mode(generic, "bend", n=(9, 9), theta0=0.3, kappa0=0.25,
                     domain=("parallelogram", (-1.5, 1.5), (-1.5, 1.5)))
    assert any(with_scipy_reference)
