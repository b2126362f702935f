"""Parametric generated kernels (issue 14 item 1) against independent paths.

References: the numeric mechanism at 50 digits on the exact preset design (a different
algorithm: stable half-angle forms, the Bravais frame), the exact mechanism interval
(quadratic tower, certified roots, closed forms), the exact tensor graph at 40 digits for
K_u0/K_v0, Design validation (DesignError.condition) for the reasons, and the committed
generated files for determinism.
"""

from __future__ import annotations

import pathlib
import subprocess
import sys

import mpmath
import numpy as np
import pytest
import sympy as sp

from origami_sym.codegen.check import check_module
from origami_sym.codegen.loader import load
from origami_sym.codegen.parametric import generate_parametric, generated_files
from origami_sym.codegen.parametric_families import FAMILIES
from origami_sym.designs.presets import eggbox, from_sector_angles, miura
from origami_sym.errors import DesignError
from origami_sym.kinematics.interval import mechanism_interval
from origami_sym.kinematics.numeric import NumericMechanism

GENERATED = pathlib.Path(__file__).resolve().parent.parent / "generated"
pi = sp.pi
KIN = ("nu", "norm_u", "norm_v", "A", "V_123", "V_234", "V_341", "V_412", "u_dot_du", "v_dot_dv")


def _reference(state):
    d = {"nu": state.nu, "norm_u": state.norm_u, "norm_v": state.norm_v, "A": state.A,
         "u_dot_du": np.einsum("...i,...i->...", state.u, state.du),
         "v_dot_dv": np.einsum("...i,...i->...", state.v, state.dv)}
    for k, ijk in enumerate(("123", "234", "341", "412")):
        d[f"V_{ijk}"] = state.V[..., k]
    return {n: np.array([float(x) for x in np.ravel(v)]) for n, v in d.items()}


def _preset(family, p):
    if family == "miura":
        return miura(l=p["l"], w=p["w"], alpha=p["alpha"], fold=p["fold"])
    if family == "eggbox":
        return eggbox(l=p["l"], w=p["w"], alpha=p["alpha"], fold=p["fold"])
    if family == "eggbox_symmetric":
        return eggbox(l=p["l"], w=p["w"], alpha=p["alpha"])
    return from_sector_angles([p[k] for k in ("a12", "a23", "a34", "a41")], [p[k] for k in ("l1", "l2", "l3", "l4")],
                              p["fold"], branch=int(p["branch"]))


# hidden exact points (not grid corners): constructible angles, rational lengths
POINTS = [
    ("miura", dict(l=sp.Rational(3, 2), w=1, alpha=pi / 4, fold=pi / 3)),
    ("miura", dict(l=1, w=sp.Rational(1, 2), alpha=3 * pi / 5, fold=2 * pi / 5)),
    ("miura", dict(l=sp.Rational(2, 3), w=sp.Rational(5, 4), alpha=5 * pi / 12, fold=pi / 10)),
    ("eggbox", dict(l=1, w=sp.Rational(3, 2), alpha=pi / 3, fold=pi / 4)),
    ("eggbox", dict(l=sp.Rational(4, 5), w=1, alpha=7 * pi / 12, fold=2 * pi / 3)),
    ("eggbox_symmetric", dict(l=1, w=sp.Rational(3, 2), alpha=sp.acos(-sp.Rational(1, 3)))),
    ("eggbox_symmetric", dict(l=sp.Rational(1, 2), w=1, alpha=2 * pi / 3)),
    ("sector_angles", dict(a12=pi / 2, a23=2 * pi / 5, a34=2 * pi / 3, a41=3 * pi / 5, l1=1, l2=2, l3=1,
                           l4=sp.Rational(3, 2), fold=pi / 5, branch=1)),
    ("sector_angles", dict(a12=pi / 3, a23=2 * pi / 5, a34=3 * pi / 4, a41=pi / 2, l1=1, l2=1, l3=sp.Rational(1, 2),
                           l4=1, fold=pi / 4, branch=-1)),
    ("sector_angles", dict(a12=2 * pi / 5, a23=pi / 2, a34=3 * pi / 5, a41=pi / 3, l1=1, l2=1, l3=sp.Rational(1, 2),
                           l4=1, fold=pi / 4, branch=-1)),
]


def _args(family, p):
    return [float(sp.N(p[k], 30)) for k in FAMILIES[family].parameters]


@pytest.mark.parametrize("family,p", POINTS, ids=[f"{f}-{i}" for i, (f, _) in enumerate(POINTS)])
def test_kernels_match_the_50_digit_mechanism(family, p):
    design = _preset(family, p)
    iv = mechanism_interval(design)
    m = load(f"parametric_{family}")
    lo, hi, err_lo, err_hi, code = m.interval_with_errors(*_args(family, p))
    # the interval (closed form or certified solve) against the certified exact ends, within the
    # printed error bounds, which are small (parameters rounded to float64: ~1e-16 each)
    assert code == 0 and max(err_lo, err_hi) <= 1e-10
    assert abs(float(lo) - float(iv.theta_minus)) <= err_lo + 1e-15
    assert abs(float(hi) - float(iv.theta_plus)) <= err_hi + 1e-15
    solved = m.interval_solve(*_args(family, p))  # the solve on the closed-form families too
    assert abs(float(solved[0]) - float(iv.theta_minus)) <= solved[2] + 1e-15
    assert abs(float(solved[1]) - float(iv.theta_plus)) <= solved[3] + 1e-15
    rng = np.random.default_rng(abs(hash(family)) % 1000)
    fr = np.sort(rng.uniform(0.05, 0.95, 5))
    with mpmath.workdps(60):
        th = [iv.theta_minus + mpmath.mpf(f) * (iv.theta_plus - iv.theta_minus) for f in fr]
    state = NumericMechanism(design, dps=50, interval=iv).state(np.array(th, dtype=object))
    ref = _reference(state)
    got = m.evaluate(list(KIN), np.array([float(t) for t in th]), *_args(family, p), outside="nan")
    for name in KIN:
        # parameters enter rounded to float64 (relative 1e-16, amplified by conditioning)
        np.testing.assert_allclose(got[name], ref[name], rtol=2e-12, atol=1e-14, err_msg=name)
    assert m.validity(*_args(family, p)) == 0


def test_accuracy_near_the_interval_ends_has_the_documented_floor():
    """Relative error <= 5e3 eps/delta^2 at distance delta from an end where Delta has a double zero
    (the Miura's flat and fully folded states): docs/atlas/README.md, Accuracy."""
    design = miura(l=1, w=1, alpha=2 * pi / 3, fold=pi / 6)
    iv = mechanism_interval(design)
    mech = NumericMechanism(design, dps=50, interval=iv)
    m = load("parametric_miura")
    eps = np.finfo(float).eps
    for delta in (0.3, 1e-2, 1e-3, 1e-4):
        with mpmath.workdps(60):
            th = [iv.theta_minus + delta, iv.theta_plus - delta]
        ref = _reference(mech.state(np.array(th, dtype=object)))
        got = m.evaluate(list(KIN), np.array([float(t) for t in th]), 1.0, 1.0, 2 * np.pi / 3, np.pi / 6,
                         outside="ignore")
        for name in KIN:
            err = np.max(np.abs(got[name] - ref[name]) / np.abs(ref[name]))
            assert err <= max(5e3 * eps / delta ** 2, 64 * eps), (name, delta, err)


def _K_from_state(state, b, name):
    """eq:stiffnessTensor from the numeric mechanism's t, t' (its own gauge-frame derivatives)."""
    t, dt = [state.t[..., i, :] for i in range(4)], [state.dt[..., i, :] for i in range(4)]
    d = lambda a, c: np.einsum("...i,...i->...", a, c)  # noqa: E731
    vecs = {1: (np.cross(t[1], t[2]), d(t[2], dt[1]), d(t[0], np.cross(t[1], t[2]))),
            3: (np.cross(t[0], t[3]), -d(t[0], dt[3]), d(t[2], np.cross(t[3], t[0]))),
            2: (np.cross(t[2], t[3]), d(dt[2], t[3]), d(t[1], np.cross(t[2], t[3]))),
            4: (np.cross(t[1], t[0]), -d(dt[0], t[1]), d(t[3], np.cross(t[0], t[1])))}
    K = 0
    for k in ((1, 3) if name == "K_u0" else (2, 4)):
        a = np.concatenate([vecs[k][0], vecs[k][1][..., None]], axis=-1)
        K = K + b[k - 1] * np.einsum("...i,...j->...ij", a, a) / vecs[k][2][..., None, None] ** 2
    return K


def test_K_eigenvalues_and_moduli_match_the_tensor_graph_and_the_numeric_mechanism():
    from origami_sym.tensors import DerivationGraph
    from origami_sym.tensors.bending import bending_moduli
    from origami_sym.tensors.evaluate import node_array

    for family, p in (POINTS[0], POINTS[3], POINTS[7]):
        design = _preset(family, p)
        iv = mechanism_interval(design)
        th = np.array([0.0, float(iv.theta_minus) * 0.4, float(iv.theta_plus) * 0.7])
        m = load(f"parametric_{family}")
        got = m.evaluate(["K_u0_eig_min", "K_u0_eig_max", "K_v0_eig_min", "K_v0_eig_max", "b_1", "b_2", "b_3",
                          "b_4"], th, *_args(family, p))
        b = [float(sp.N(x, 30)) for x in bending_moduli(design.intrinsic_vectors)]
        state = NumericMechanism(design, interval=iv).state(th)
        graph = DerivationGraph(design) if family == "miura" else None  # the exact graph: slow for others
        for name in ("K_u0", "K_v0"):
            K = node_array(graph, name, th) if graph is not None else _K_from_state(state, b, name)
            eig = np.linalg.eigvalsh(K)  # ascending; K = b_i P_i + b_j P_j has rank 2
            np.testing.assert_allclose(eig[:, :2], 0, atol=1e-12 * eig[:, 3:].max())
            np.testing.assert_allclose(got[f"{name}_eig_min"], eig[:, 2], rtol=1e-11)
            np.testing.assert_allclose(got[f"{name}_eig_max"], eig[:, 3], rtol=1e-11)
        b = [float(sp.N(x, 30)) for x in bending_moduli(design.intrinsic_vectors)]
        for k in range(4):
            np.testing.assert_allclose(got[f"b_{k + 1}"], b[k], rtol=1e-13)


def test_K_eigenvalues_at_random_sector_designs_match_eq_stiffnessTensor():
    """The Gram-invariant form (gauge-frame angular velocity, no frame derivatives) against
    eq:stiffnessTensor assembled from the numeric mechanism's own t, t' in the gauge frame, at
    seeded random valid sector-angle designs and thetas across their intervals."""
    from origami_sym.tensors.bending import bending_moduli

    m = load("parametric_sector_angles")
    names, P = _sector_points(np.random.default_rng(21), 200)
    ok = np.nonzero(m.validity(*[P[k] for k in names]) == 0)[0][:10]
    assert len(ok) == 10
    for i in ok:
        p = {k: float(P[k][i]) for k in names}
        args = [p[k] for k in names]
        lo, hi = m.interval(*args)
        th = lo + np.array([0.1, 0.35, 0.6, 0.9]) * (hi - lo)
        design = _sector_float_design(p)
        b = [float(sp.N(x, 30)) for x in bending_moduli(design.intrinsic_vectors)]
        state = NumericMechanism(design.t_r).state(th)
        got = m.evaluate(["K_u0_eig_min", "K_u0_eig_max", "K_v0_eig_min", "K_v0_eig_max"], th, *args)
        assert all(np.isfinite(v).all() for v in got.values())
        for name in ("K_u0", "K_v0"):
            eig = np.linalg.eigvalsh(_K_from_state(state, b, name))
            np.testing.assert_allclose(got[f"{name}_eig_max"], eig[:, 3], rtol=1e-9, err_msg=str(p))
            np.testing.assert_allclose(got[f"{name}_eig_min"], eig[:, 2], rtol=1e-8, atol=1e-12 * eig[:, 3].max(),
                                       err_msg=str(p))


@pytest.mark.parametrize("family,cases", [
    ("miura", [dict(alpha=2 * pi / 3, fold=pi / 6), dict(alpha=pi / 4, fold=pi / 3),
               dict(alpha=3 * pi / 5, fold=sp.acos(sp.Rational(1, 3)))]),
    ("eggbox", [dict(alpha=pi / 3, fold=pi / 4), dict(alpha=2 * pi / 3, fold=pi / 3), dict(alpha=pi / 5, fold=pi / 2)]),
    ("eggbox_symmetric", [dict(alpha=2 * pi / 3), dict(alpha=sp.acos(-sp.Rational(1, 3))),
                          dict(alpha=sp.acos(-sp.Rational(3, 5)))]),
])
def test_closed_form_interval_ends_are_exact(family, cases):
    fam = FAMILIES[family]
    syms = {n: sp.Symbol(n, real=True) for n in fam.parameters}
    lo, hi = fam.interval(syms)
    for case in cases:
        p = {"l": sp.Rational(3, 2), "w": 1, **case}
        iv = mechanism_interval(_preset(family, p))
        for closed, end in ((lo, iv.minus), (hi, iv.plus)):
            value = closed.subs({syms[k]: v for k, v in p.items()})
            if end.exact is not None:  # both exact: the difference is exactly zero
                assert sp.simplify(sp.cos(value) - sp.cos(end.exact)) == 0 and sp.sign(value) == sp.sign(end.exact)
            with mpmath.workdps(50):
                assert abs(mpmath.mpf(sp.N(value, 50)) - end.theta) < mpmath.mpf(10) ** -40


def test_closed_forms_agree_with_the_certified_solve_across_the_families():
    """The closed forms hold across the families (not only at the exact points above): the
    certified solve, which knows nothing of them, finds the same ends within its error bounds,
    also at the double zeros of Delta (the Miura's flat and fully folded states, the Eggbox's
    fully folded state), where the earlier bracketing solve lost half the digits (~3e-6)."""
    rng = np.random.default_rng(3)
    n = 2000
    for family in ("miura", "eggbox"):
        m = load(f"parametric_{family}")
        P = [rng.uniform(0.3, 3, n), rng.uniform(0.3, 3, n), rng.uniform(0.3, np.pi - 0.3, n),
             rng.uniform(0.02, np.pi - 0.02, n)]
        lo, hi = m.interval(*P)
        lo2, hi2, err_lo, err_hi, code = m.interval_solve(*P)
        ok = m.validity(*P) == 0
        assert ok.sum() > 0.9 * n and (code[ok] == 0).all()
        assert (np.abs(lo - lo2)[ok] <= err_lo[ok]).all() and (np.abs(hi - hi2)[ok] <= err_hi[ok]).all()
        assert np.max(np.abs(lo - lo2)[ok]) < 1e-14 and np.max(np.abs(hi - hi2)[ok]) < 1e-14
        # the bounds grow with the noise model near fold -> pi (t1 x t3 -> 0 in the t2 construction)
        assert np.max(err_lo[ok]) < 1e-7 and np.median(err_lo[ok]) < 1e-12
    m = load("parametric_eggbox_symmetric")
    # up to the edge of validity alpha -> pi/2 (where the ends -> 0)
    P = [rng.uniform(0.3, 3, n), rng.uniform(0.3, 3, n),
         np.pi / 2 + np.concatenate([10.0 ** rng.uniform(-9, -1, n // 2), rng.uniform(0.05, np.pi / 2 - 0.05, n // 2)])]
    (lo, hi), (lo2, hi2, err_lo, err_hi, code) = m.interval(*P), m.interval_solve(*P)
    assert (code == 0).all()
    assert (np.abs(lo - lo2) <= err_lo).all() and (np.abs(hi - hi2) <= err_hi).all()


def test_eggbox_symmetric_closed_form_is_accurate_at_the_edge_of_validity():
    """theta+ = acos(cot^2(alpha/2)) at 50 digits (mpmath, the printed form) against the kernel's
    2 asin(sqrt(-cos(alpha)/(1 - cos(alpha)))) as alpha -> pi/2: relative error ~ eps, where
    acos of the float argument would have an absolute error ~ sqrt(eps)."""
    m = load("parametric_eggbox_symmetric")
    for gap in (1e-2, 1e-5, 1e-8, 1e-11):
        alpha = np.pi / 2 + gap
        with mpmath.workdps(50):
            a = mpmath.mpf(alpha)  # the float parameter, exactly
            exact = mpmath.acos(mpmath.cot(a / 2) ** 2)
        lo, hi, err_lo, err_hi, _ = m.interval_with_errors(1.0, 1.0, alpha)
        assert abs(float(hi) - float(exact)) <= 4e-16 * float(exact) + 1e-300
        assert abs(float(hi) - float(exact)) <= err_hi and abs(float(lo) - float(exact - mpmath.pi)) <= err_lo


def _sector_float_design(p):
    return from_sector_angles([sp.Float(p[k]) for k in ("a12", "a23", "a34", "a41")],
                              [sp.Float(p[k]) for k in ("l1", "l2", "l3", "l4")], sp.Float(p["fold"]),
                              branch=int(p["branch"]))


def _sector_points(rng, n):
    names = FAMILIES["sector_angles"].parameters
    P = {k: rng.uniform(0.3, 2.8, n) for k in ("a12", "a23", "a34", "a41")}
    P.update({k: rng.uniform(0.5, 2, n) for k in ("l1", "l2", "l3", "l4")})
    P["fold"] = rng.uniform(0.02, np.pi - 0.02, n)
    P["branch"] = rng.choice([-1.0, 1.0], n)
    return names, P


def test_sector_angles_certified_solve_against_the_60_digit_interval():
    """Seeded random valid sector-angle designs, plus designs at and near double zeros of Delta
    (Euclidean angle sums: flat states; a12 = a23 with a34 = a41: fully folded states; and the
    same split by 1e-4 and 1e-7) and near the edges of validity (fold -> 0, pi): every end
    within its printed error bound of the 60-digit ends of kinematics.interval_numeric on the
    same float design (whose own bound is added), bounds <= 1e-8."""
    m = load("parametric_sector_angles")
    rng = np.random.default_rng(5)
    names, P = _sector_points(rng, 400)
    ok = m.validity(*[P[k] for k in names]) == 0
    rows = [{k: float(P[k][i]) for k in names} for i in np.nonzero(ok)[0][:8]]
    base = dict(l1=1.0, l2=1.3, l3=0.8, l4=1.1, branch=1.0)
    a, b, c = 1.1, 1.7, 2.3
    for split in (0.0, 1e-4, 1e-7):
        rows.append({**base, "a12": a, "a23": b, "a34": c, "a41": 2 * np.pi - a - b - c + split, "fold": 0.6})
        rows.append({**base, "a12": b, "a23": b + split, "a34": a, "a41": a, "fold": 0.9, "branch": -1.0})
    rows += [{**base, "a12": a, "a23": b, "a34": c, "a41": 2 * np.pi - a - b - c, "fold": f, "branch": br}
             for f, br in ((1e-3, 1.0), (np.pi - 1e-3, -1.0))]
    args = [np.array([r[k] for r in rows]) for k in names]
    assert (m.validity(*args) == 0).all()
    lo, hi, err_lo, err_hi, code = m.interval_solve(*args)
    assert (code == 0).all() and np.max(np.maximum(err_lo, err_hi)) <= 1e-8
    for i, r in enumerate(rows):
        iv = mechanism_interval(_sector_float_design(r))
        for got, err, end in ((lo[i], err_lo[i], iv.minus), (hi[i], err_hi[i], iv.plus)):
            assert abs(got - float(end.theta)) <= err + float(end.error_bound), (r, got, float(end.theta), err)


def test_double_root_ends_of_sector_angles_are_as_accurate_as_the_closed_forms():
    """Miura and Eggbox written as sector-angle designs: the ends are double zeros of Delta
    (flat / fully folded), whose closed forms -fold, pi - fold the certified solve does not
    know: agreement to 1e-14 across seeded random points (the bracketing solve: ~3e-6)."""
    m = load("parametric_sector_angles")
    rng = np.random.default_rng(9)
    n = 1000
    alpha, fold = rng.uniform(0.3, np.pi - 0.3, n), rng.uniform(0.02, np.pi - 0.02, n)
    w, ell = rng.uniform(0.5, 2, n), rng.uniform(0.5, 2, n)
    one = np.ones(n)
    for angles, branch in (((alpha, alpha, np.pi - alpha, np.pi - alpha), one),
                           ((alpha, alpha, alpha, alpha), -one)):
        args = [*angles, w, ell, w, ell, fold, branch]
        ok = m.validity(*args) == 0
        lo, hi, err_lo, err_hi, code = m.interval_solve(*args)
        assert ok.sum() > 0.8 * n and (code[ok] == 0).all()
        assert np.max(np.abs(lo + fold)[ok]) < 1e-14 and np.max(np.abs(hi - (np.pi - fold))[ok]) < 1e-14
        assert (np.abs(lo + fold)[ok] <= err_lo[ok]).all() and (np.abs(hi - (np.pi - fold))[ok] <= err_hi[ok]).all()


def test_an_undecided_end_is_marked_with_a_reason_not_guessed(monkeypatch):
    """Where the sign checks cannot decide (forced here: margins larger than any value), the
    end is NaN with the reason, and the kernels give NaN there instead of a guess."""
    m = load("parametric_sector_angles")
    p = _args(*POINTS[7])
    monkeypatch.setattr(m, "_MARGIN", 1e300)
    lo, hi, err_lo, err_hi, code = m.interval_solve(*p)
    assert np.isnan(lo) and np.isnan(hi) and code > 0
    reason = str(m.interval_reasons(code))
    assert reason.startswith("interval: a zero of ") and "cannot decide" in reason
    assert np.isnan(m.nu(0.1, *p))


def test_validity_reasons_are_the_design_layer_conditions():
    """Seeded random sector-angle points, valid and invalid: the kernel's first violated condition
    equals the DesignError the preset raises (or both are valid)."""
    m = load("parametric_sector_angles")
    rng = np.random.default_rng(11)
    seen = set()
    for _ in range(160):
        angles = rng.uniform(0.15, 3.0, 4)
        p = dict(zip(("a12", "a23", "a34", "a41"), angles))
        p.update(l1=1.0, l2=float(rng.uniform(0.5, 2)), l3=1.0, l4=1.3, fold=float(rng.uniform(0.05, 3.0)),
                 branch=float(rng.choice([-1, 1])))
        reason = str(m.reasons(m.validity(*[p[k] for k in FAMILIES["sector_angles"].parameters])))
        try:
            _preset("sector_angles", {k: (sp.Float(v) if k != "branch" else v) for k, v in p.items()})
            expected, message = "", ""
        except DesignError as exc:
            expected, message = exc.condition, str(exc)
        seen.add(expected)
        assert (reason.startswith(expected + ": ") if expected else reason == ""), (p, reason, expected)
        if expected == "input":
            assert "no crease t2" in reason and "no crease t2" in message
    assert {"", "input", "eq:selfConstraint"} <= seen  # the sample reaches several regions


def test_validity_of_the_preset_edges():
    m = load("parametric_miura")
    codes = m.validity([1, 1, 1, -1, 1], [1, 1, 1, 1, 0], [2, 2, np.pi / 2, 2, 2], [0.0, np.pi, 0.5, 0.5, 0.5])
    r = m.reasons(codes)
    assert r[0] == r[1] == "input: miura fold must lie in (0, pi)"
    # alpha = pi/2: t2 = -t4, u0 parallel to v0; in floats V_234 ~ 1e-16 is caught first, as by the preset
    assert r[2].startswith("eq:tangentsConstraints: t2r . (t3r x t4r) = 0")
    with pytest.raises(DesignError, match="tangentsConstraints"):
        miura(alpha=sp.Float(np.pi / 2), fold=sp.Float(0.5))
    with pytest.raises(DesignError, match="bravaisConstraints"):  # exactly: the frame fails first
        miura(alpha=pi / 2, fold=pi / 4)
    assert r[3] == "input: crease length l must be positive" and r[4] == "input: crease length w must be positive"
    e = load("parametric_eggbox_symmetric")
    assert e.reasons(e.validity(1, 1, 1.2)) == "input: the symmetric Eggbox reference needs alpha must lie in (pi/2, pi)"
    with pytest.raises(DesignError):
        eggbox(alpha=sp.Float(1.2))
    assert np.isnan(m.nu(0.1, 1, 1, 2.0, 0.0))  # invalid point: NaN, not an exception
    with pytest.raises(ValueError, match="outside"):
        m.nu(3.0, 1, 1, 2.0, 0.5, outside="raise")  # theta beyond pi - fold


def test_the_one_pass_kernels_give_the_single_kernels_values():
    """evaluate() runs the smallest kernel holding every name (the four K eigenvalues in one pass,
    else all quantities): the same assignments, so the same doubles as one kernel per name."""
    m = load("parametric_sector_angles")
    p = _args(*POINTS[8])
    th = np.linspace(-0.3, 0.3, 11)
    names = ["K_u0_eig_min", "K_u0_eig_max", "K_v0_eig_min", "K_v0_eig_max"]
    for group in (names, names[1:3], ["nu", "K_v0_eig_max", "b_2"]):
        got = m.evaluate(group, th, *p)
        for n in group:
            np.testing.assert_array_equal(got[n], m.evaluate([n], th, *p)[n])


def test_kernels_broadcast_theta_and_parameters_together():
    m = load("parametric_miura")
    th = np.linspace(-0.2, 0.9, 7)[:, None]
    alpha = np.linspace(1.3, 2.3, 5)[None, :]
    nu = m.nu(th, 1.0, 1.0, alpha, 0.5)
    assert nu.shape == (7, 5)
    for j in range(5):
        np.testing.assert_array_equal(nu[:, j], m.nu(th[:, 0], 1.0, 1.0, alpha[0, j], 0.5))
    assert m.ARGUMENTS == ("theta", "l", "w", "alpha", "fold")


def test_a_million_pairs_need_no_sympy():
    code = (
        "import sys, numpy as np\n"
        "from origami_sym.codegen.loader import load\n"
        "m = load('parametric_miura')\n"
        "th = np.linspace(0.0, 1.0, 1000)[:, None]\n"
        "alpha = np.linspace(1.3, 2.3, 1000)[None, :]\n"
        "lo, hi = m.interval(1.0, 1.0, alpha, 0.3)\n"
        "r = m.evaluate(['nu', 'K_u0_eig_max'], th, 1.0, 1.0, alpha, 0.3, outside='ignore')\n"
        "assert r['nu'].shape == (1000, 1000) and np.isfinite(r['nu']).all()\n"
        "assert 'sympy' not in sys.modules and 'mpmath' not in sys.modules, sorted(sys.modules)\n"
        "print('ok')\n"
    )
    root = str(pathlib.Path(__file__).resolve().parent.parent)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=root,
                         env={"PYTHONPATH": root, "PATH": "/usr/bin:/bin"}, timeout=300)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-2000:]


def test_generated_modules_are_up_to_date_and_deterministic():
    stale = [str(r.path) for r in (check_module(f, GENERATED) for f in generated_files()) if not r.ok]
    assert not stale, f"run origami-sym generate: {stale}"
    # the committed files were written by another process (another hash seed): same bytes again
    assert generate_parametric("miura").source == (GENERATED / "parametric_miura.py").read_text()


def test_generate_check_fails_on_an_edited_parametric_module(tmp_path):
    from origami_sym.codegen.check import check_directory
    from origami_sym.codegen.spec import BUNDLED, GeneratedModule

    for f in [*(f"{slug}.py" for slug in BUNDLED), *(f.filename for f in generated_files())]:
        (tmp_path / f).write_text((GENERATED / f).read_text())
    path = tmp_path / "parametric_miura.py"
    path.write_text(path.read_text().replace("BLOCK = 8192", "BLOCK = 8193"))
    (tmp_path / "parametric_other.py").write_text("print('not generated')\n")

    def committed(spec):  # the bundled modules as committed (their own regeneration is tested elsewhere)
        return GeneratedModule(spec, (GENERATED / f"{spec.slug}.py").read_text(), [])

    results = check_directory(tmp_path, committed, extra=generated_files())
    status = {r.path.name: (r.status, r.diff) for r in results}
    assert status["parametric_miura.py"][0] == "stale" and "BLOCK = 8193" in status["parametric_miura.py"][1]
    assert status["parametric_other.py"][0] == "no-header"
    assert status["parametric_eggbox.py"][0] == "ok"
