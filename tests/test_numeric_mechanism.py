"""NumericMechanism (direct geometry, float64 / mpmath) against the exact quadratic tower.

Two different algorithms for the same mechanism (Appendix A): the exact one evaluates
rational functions of s = tan(theta/2) over a tower of square roots, the numeric one
rotates vectors and uses the stable half-angle/invariant forms of numeric.py. The
reference is always the exact tower evaluated with mpmath at >= 50 digits at the *same*
(float) theta. The endpoint bounds are justified in docs/accuracy-endpoints.md.
"""


import mpmath
import numpy as np
import pytest
import sympy as sp

from origami_sym.designs import Design, miura  # noqa: E402
from origami_sym.errors import IntervalError  # noqa: E402
from origami_sym.kinematics import numeric  # noqa: E402
from origami_sym.kinematics.numeric import MechanismState, NumericMechanism  # noqa: E402
from origami_sym.testing import endpoints as ea

EPS = ea.EPS
DESIGNS = list(ea.DESIGNS)  # miura, eggbox, generic (Euclidean), non-Euclidean, branch-loss
KEYS = ["t", "dt", "u", "v", "du", "dv", "V", "nu", "A_eff", "A", "norm_u", "norm_v", "u_sq", "v_sq",
        "gamma_prime"]


def _f(x):
    return np.array(np.array(x, dtype=object), dtype=float)


def _mp_rel(got, ref):
    g, r = np.array(got, dtype=object).ravel(), np.array(ref, dtype=object).ravel()
    den = mpmath.sqrt(sum(y * y for y in r))
    return mpmath.sqrt(sum((x - y) ** 2 for x, y in zip(g, r))) / den


def _random_thetas(name, n, seed):
    lo, hi = (float(x) for x in ea.interval(name))
    return np.random.default_rng(seed).uniform(lo + 1e-3, hi - 1e-3, n)


@pytest.fixture(scope="module", params=DESIGNS)
def name(request):
    return request.param


def test_designs_are_what_the_cross_check_needs():
    gen = ea.design("generic")
    assert float(sp.N(gen.u0.dot(gen.v0))) != 0  # not an orthogonal lattice
    sector = [float(sp.acos(sp.N(a.dot(b) / (a.norm() * b.norm()))))
              for a, b in zip(gen.t_r, gen.t_r[1:] + gen.t_r[:1])]
    assert len({round(x, 6) for x in sector}) > 2
    assert len({round(float(sp.N(t.norm())), 6) for t in gen.t_r}) > 2
    # the design suggested first, (pi/2, 2pi/5, pi/2, 3pi/5), has u0.v0 = 0 exactly (not generic)
    from origami_sym.algebra.numbers import to_tower
    from origami_sym.algebra.tower import Tower
    from origami_sym.designs import from_sector_angles

    first = from_sector_angles((sp.pi / 2, 2 * sp.pi / 5, sp.pi / 2, 3 * sp.pi / 5), (1, 1, 1, 1), sp.pi / 5)
    assert to_tower(first.u0.dot(first.v0), Tower()).is_zero()
    # the non-Euclidean design really needs the radical w (Delta is not a square)
    assert "w" in [lv["name"] for lv in ea.exact_mechanism("non-Euclidean").tower.describe()]


def test_intervals_of_the_presets_match_the_exact_mechanism():
    for n in ("miura", "eggbox"):
        found = ea.exact_interval(ea.exact_mechanism(n))
        for a, b in zip(found, ea.interval(n)):
            assert abs(a - b) < mpmath.mpf(10) ** -40


def test_float64_matches_exact_tower_at_random_theta(name):
    M = ea.exact_mechanism(name)
    thetas = _random_thetas(name, 50, seed=sum(map(ord, name)))
    st = NumericMechanism(ea.design(name), interval=ea.interval(name)).state(thetas)
    for i, th in enumerate(thetas):
        ref = ea.exact_values(M, th, KEYS + ["gamma"])
        for key in KEYS:
            got, r = getattr(st, key)[i], ref[key]
            if key in ("t", "dt", "V"):  # row by row (each crease / each triple product)
                errs = [ea.rel_err(g, rr) for g, rr in zip(got, r)]
            elif key == "A_eff":  # column by column: A_eff u0~ = u, A_eff v0~ = v
                errs = [ea.rel_err(got[:, c], [row[c] for row in r]) for c in range(2)]
            else:
                errs = [ea.rel_err(got, r)]
            assert max(errs) < 1e-12, (name, key, th, errs)
        assert abs(st.gamma[i] - float(ref["gamma"])) < 1e-13


def test_mpmath_backend_matches_exact_tower_to_45_digits(name):
    M = ea.exact_mechanism(name)
    iv = ea.interval(name)
    thetas = list(_random_thetas(name, 6, seed=7))
    # and two points near the ends; there the 1/delta conditioning of nu at a simple zero of
    # V_234 or V_412 (see test_accuracy_floor_near_the_endpoints) applies with eps = 1e-50
    near = {float(iv[0] + mpmath.mpf("1e-9")): 1e-9, float(iv[1] - mpmath.mpf("1e-6")): 1e-6}
    st = NumericMechanism(ea.design(name), dps=50, interval=iv).state(thetas + list(near))
    assert st.t.dtype == object and isinstance(st.t[0, 0, 0], mpmath.mpf)
    for i, th in enumerate(thetas + list(near)):
        ref = ea.exact_values(M, th, KEYS + ["gamma"], dps=70)
        tol = mpmath.mpf(10) ** -45 if th not in near else mpmath.mpf(10) ** -49 * (16 + 8 / near[th])
        with mpmath.workdps(70):
            for key in KEYS:
                assert _mp_rel(getattr(st, key)[i], ref[key]) < tol, (name, key, th)
            assert abs(st.gamma[i] - ref["gamma"]) < mpmath.mpf(10) ** -45


def test_reference_state_and_invariants(name):
    N = NumericMechanism(ea.design(name), interval=ea.interval(name))
    st0 = N.state(0.0)
    np.testing.assert_allclose(st0.t, np.array(ea.design(name).floats), atol=4 * EPS)
    assert abs(st0.gamma) < 4 * EPS
    st = N.state(_random_thetas(name, 20, seed=3))
    g = ea.design(name)
    np.testing.assert_allclose(st.u, st.t[..., 0, :] - st.t[..., 2, :], atol=1e-14)
    np.testing.assert_allclose(st.v, st.t[..., 1, :] - st.t[..., 3, :], atol=1e-14)
    np.testing.assert_allclose(st.du, st.dt[..., 0, :] - st.dt[..., 2, :], atol=1e-13)
    np.testing.assert_allclose(st.dv, st.dt[..., 1, :] - st.dt[..., 3, :], atol=1e-13)
    np.testing.assert_allclose(st.u[..., 2], 0, atol=1e-15)  # eq:MechConstruct2
    np.testing.assert_allclose(st.v[..., 2], 0, atol=1e-15)
    np.testing.assert_allclose(st.u_dot_v, float(sp.N(g.u0.dot(g.v0))), atol=1e-14)
    np.testing.assert_allclose(st.A, np.cross(st.u, st.v)[..., 2], rtol=1e-14)
    assert np.all(st.A > 0)
    np.testing.assert_allclose(st.A_eff @ np.array([[g.floats[0][0] - g.floats[2][0]],
                                                      [g.floats[0][1] - g.floats[2][1]]]), st.u[..., None],
                               atol=1e-14)
    np.testing.assert_allclose(np.sign(st.V), np.broadcast_to(N.reference_signs, st.V.shape))  # eq:MVAssign


def test_shapes_scalar_1d_2d():
    N = NumericMechanism(miura(), interval=ea.interval("miura"))
    th2 = np.array([[0.1, -0.2, 0.3], [0.4, 0.5, -0.45]])
    s0, s1, s2 = N.state(0.3), N.state(th2[0]), N.state(th2)
    shapes = {"t": (4, 3), "dt": (4, 3), "u": (3,), "v": (3,), "du": (3,), "dv": (3,), "V": (4,),
              "A_eff": (3, 2), "u_sq": (), "v_sq": (), "u_dot_v": (), "norm_u": (), "norm_v": (), "A": (),
              "nu": (), "gamma": (), "gamma_prime": (), "theta": ()}
    assert set(shapes) == set(MechanismState.__dataclass_fields__)
    for key, trailing in shapes.items():
        assert getattr(s0, key).shape == trailing, key
        assert getattr(s1, key).shape == (3,) + trailing, key
        assert getattr(s2, key).shape == (2, 3) + trailing, key
        # elementwise evaluation: batching changes nothing beyond SIMD-vs-scalar libm ulps
        np.testing.assert_allclose(getattr(s2, key)[0], getattr(s1, key), rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(getattr(s1, key)[0], getattr(N.state(0.1), key), rtol=1e-14, atol=1e-15)
    assert N.state(np.empty((0, 2))).t.shape == (0, 2, 4, 3)
    sm = NumericMechanism(miura(), dps=30, interval=ea.interval("miura")).state(th2)
    assert sm.t.shape == (2, 3, 4, 3) and sm.nu.shape == (2, 3)
    np.testing.assert_allclose(_f(sm.t), s2.t, atol=1e-15)
    assert NumericMechanism(miura(), dps=30).state(0.25).t.shape == (4, 3)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf, [0.1, np.nan], [[0.0], [np.inf]]])
def test_non_finite_theta_is_rejected(bad):
    for dps in (None, 30):
        N = NumericMechanism(miura(), dps=dps, interval=ea.interval("miura"))
        with pytest.raises(ValueError, match=r"finite.*(nan|inf)"):
            N.state(bad)


def test_outside_the_interval_raises_or_gives_nan():
    iv = ea.interval("miura")
    N = NumericMechanism(miura(), interval=iv)
    beyond = [float(iv[1]) + 1e-9, float(iv[0]) - 0.2, 3.0]
    for th in beyond:
        with pytest.raises(IntervalError, match=r"theta = .*outside.*2\.6179938779914"):
            N.state([0.0, th])
    st = N.state([0.2] + beyond, outside="nan")
    assert np.all(np.isfinite(st.t[0])) and np.all(np.isnan(st.t[1:])) and np.all(np.isnan(st.nu[1:]))
    np.testing.assert_allclose(st.t[0], N.state(0.2).t, rtol=0, atol=0)
    with pytest.raises(ValueError, match="outside"):
        N.state(0.1, outside="clip")
    # the ends themselves are not in the open interval; the decision uses the 30+ digit ends
    with pytest.raises(IntervalError):
        NumericMechanism(miura(), interval=(-0.5, 0.5)).state(0.5)
    with pytest.raises(ValueError, match="contain theta = 0"):
        NumericMechanism(miura(), interval=(0.1, 0.5)).state(0.2)
    Nm = NumericMechanism(miura(), dps=40, interval=iv)
    with pytest.raises(IntervalError):
        Nm.state(iv[1] + mpmath.mpf(10) ** -35)
    assert mpmath.isnan(Nm.state([iv[1] + 1e-30], outside="nan").nu[0])


def test_without_an_interval_branch_loss_and_sign_changes_are_detected(monkeypatch):
    """Fallback (no interval known): outside = Delta < 0 (branch lost) or a V_ijk with the wrong
    sign (eq:MVAssign). branch-loss: theta- is a simple zero of Delta; Miura (Euclidean,
    Delta >= 0 everywhere) and non-Euclidean end by sign changes of the V_ijk."""
    monkeypatch.setattr(numeric, "_default_interval", lambda design: None)
    probes = np.linspace(-3.1, 3.1, 311)
    for name in ("branch-loss", "non-Euclidean", "miura"):
        N = NumericMechanism(ea.design(name))
        assert N.interval is None
        lo, hi = (float(x) for x in ea.interval(name))
        st = N.state(probes, outside="nan")
        inside = (probes > lo) & (probes < hi)
        assert np.all(np.isfinite(st.nu[inside]))
        assert np.all(np.isnan(st.nu[~inside]))  # (no other sign-preserving branch for these designs)
        with pytest.raises(IntervalError, match="branch lost"):
            N.state([0.0, probes[~inside][0]])
    N = NumericMechanism(ea.design("branch-loss"))
    lo = float(ea.interval("branch-loss")[0])
    assert N._K * N._Pp(np.array([lo - 1e-9])) * N._Pm(np.array([lo - 1e-9])) < 0  # Delta < 0 path
    assert np.isfinite(N.state(lo + 1e-9).nu)


def test_float_and_array_designs_agree_with_the_exact_mechanism():
    exact = ea.exact_mechanism("miura")
    floats = miura().floats
    d_float = Design.from_vectors(*[[sp.Float(x) for x in row] for row in floats], label="float miura")
    assert not d_float.exact
    thetas = _random_thetas("miura", 10, seed=11)
    for design in (d_float, floats, np.array(floats)):
        st = NumericMechanism(design, interval=ea.interval("miura")).state(thetas)
        for i, th in enumerate(thetas):
            ref = ea.exact_values(exact, th, ["t", "nu", "v"])
            assert ea.rel_err(st.t[i], ref["t"]) < 1e-13
            assert ea.rel_err(st.v[i], ref["v"]) < 1e-13
            assert ea.rel_err(st.nu[i], ref["nu"]) < 1e-12


def _vanishing(name, side):
    """Which V_ijk vanish at an end (from the exact reference 1e-6 inside)."""
    iv = ea.interval(name)
    th = float(iv[0] + mpmath.mpf("1e-6")) if side == "theta-" else float(iv[1] - mpmath.mpf("1e-6"))
    V = [abs(x) for x in ea.exact_values(ea.exact_mechanism(name), th, ["V"])["V"]]
    return {k for k in range(4) if V[k] < 1e-4}


def test_accuracy_floor_near_the_endpoints(name):
    """docs/accuracy-endpoints.md: |u|, |v|, u, v are computed in closed forms without
    cancellation, so their error stays at a few eps for every delta. nu = (|v|^2/|u|^2)
    V_341 V_123/(V_234 V_412) keeps that accuracy wherever the vanishing factors are the
    stable V_123 = |t1| w, V_341 = |t4| R sin(theta - phi), |u|, |v| (all ends of Miura and
    Eggbox, the flat state of the generic design). Where V_234 or V_412 alone has a simple
    zero (no flat state), that V is a sum of two O(1) terms cancelling to O(delta), and nu
    ~ 1/V: its relative condition number is |theta|/delta (the end moves by O(eps) when the
    design entries are rounded), so the bound is C eps (1 + 1/delta)."""
    for side, delta, _th, errs, _ in ea.measure(name):
        for q in ("norm_u", "norm_v", "u", "v"):
            assert errs[q] <= 16 * EPS, (name, side, delta, q, errs[q])
        simple_mv_zero = _vanishing(name, side) in ({1}, {3})
        bound = 16 * EPS + (8 * EPS / delta if simple_mv_zero else 0)
        assert errs["nu"] <= bound, (name, side, delta, errs["nu"], bound)
        if delta >= 1e-3:
            assert max(errs.values()) <= 1e-12


def test_derivatives_frame_and_V_near_the_endpoints(name):
    """The same floors for t, t', u', v', A_eff, A and V_ijk, gamma' (the latter two with the
    C eps/delta allowance at a simple zero of V_234 or V_412 that is not a flat state)."""
    M, iv = ea.exact_mechanism(name), ea.interval(name)
    N = NumericMechanism(ea.design(name), interval=iv)
    keys = ["t", "dt", "du", "dv", "A_eff", "A", "V", "gamma_prime"]
    for side, end, sgn in (("theta-", iv[0], 1), ("theta+", iv[1], -1)):
        loose = _vanishing(name, side) in ({1}, {3})
        for delta in (1e-6, 1e-12):
            th = float(end + sgn * mpmath.mpf(delta))
            st, ref = N.state(th), ea.exact_values(M, th, keys)
            for key in keys:
                errs = [ea.rel_err(g, r) for g, r in zip(st.V, ref["V"])] if key == "V" else \
                    [ea.rel_err(getattr(st, key), ref[key])]
                bound = 32 * EPS + (8 * EPS / delta if loose and key in ("V", "gamma_prime") else 0)
                assert max(errs) <= bound, (name, side, delta, key, errs)


def test_naive_formulas_are_what_the_stable_forms_fix():
    """The textbook b^2 + c^2 - d^2 loses sqrt(eps) at the double zero of Delta (Miura's
    flat state), u = t1 - t3 loses eps/delta where |u| -> 0 (Miura theta+)."""
    rows = {(r[0], r[1]): r for r in ea.measure("miura", deltas=[1e-4, 1e-10], naive=True)}
    assert rows["theta-", 1e-10][4]["nu"] > 1e-2 and rows["theta-", 1e-10][3]["nu"] < 16 * EPS
    assert rows["theta+", 1e-10][4]["norm_u"] > 1e-9 and rows["theta+", 1e-10][3]["norm_u"] < 16 * EPS
