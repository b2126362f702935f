"""Regression tests for issue 11 ("every valid design works") and issue 10 item 3 (one design
signature, one exact-evaluation helper). Each test is named after what it guards; expected
values come from the geometry (a Miura vertex is flat at theta = -fold and folded flat at
pi - fold), from scale invariance, or from an independent algorithm (the exact tower versus
the direct numeric geometry)."""

import ast
import pathlib
import time

import mpmath
import numpy as np
import pytest
import sympy as sp

from origami_sym.algebra.evaluate import TowerPoint, exact_value, numeric_sign
from origami_sym.algebra.numbers import to_tower
from origami_sym.algebra.tower import MAX_CONSTANT_LEVELS, Tower
from origami_sym.designs import miura, vectors
from origami_sym.designs.parse import parse_design
from origami_sym.designs.signature import canonical_text, design_signature
from origami_sym.errors import DesignError, InexactDesignError, NonConstructibleError, ParseError
from origami_sym.kinematics.exact import ExactMechanism
from origami_sym.kinematics.interval import mechanism_interval
from origami_sym.kinematics.numeric import NumericMechanism
from origami_sym.kinematics.tiers import exact_tier_unavailable_reason, rationalized

R = sp.Rational
ROOT = pathlib.Path(__file__).resolve().parents[1]
GENERIC = ([1, R(-1, 2), 0], [R(1, 3), 1, R(1, 2)], [-1, R(-1, 2), 0], [0, -1, R(1, 2)])


def _nu(design, theta):
    return float(NumericMechanism(design).state(np.array([theta])).nu[0])


# -- item 1: no overflow, no absolute zero threshold, bounded numbers, deep TOML ----------------
def test_huge_float_lengths_do_not_overflow_validation():
    d = parse_design("miura(l=1e300, w=1e300)")
    iv = mechanism_interval(d)
    assert abs(float(iv.theta_minus) + np.pi / 6) < 1e-14 and abs(float(iv.theta_plus) - 5 * np.pi / 6) < 1e-14
    assert abs(_nu(d, 0.1) - _nu(miura(), 0.1)) < 1e-13  # nu is scale-free
    parse_design("miura(l=1.5**999)")  # 7.5e175: validated in mpmath


@pytest.mark.parametrize("exponent", [-20, -7, 5, 300])
def test_scale_does_not_change_validity_interval_or_nu(exponent):
    c = R(10) ** exponent
    base = vectors(*GENERIC)
    scaled = vectors(*[[c * x for x in t] for t in GENERIC])
    assert scaled.validate() == base.validate()
    iv0, iv = mechanism_interval(base), mechanism_interval(scaled)
    assert iv.minus.exact == iv0.minus.exact and iv.plus.s_minimal_polynomial == iv0.plus.s_minimal_polynomial
    assert abs(_nu(scaled, 0.3) - _nu(base, 0.3)) < 1e-13
    invalid = {  # the same rejection at every scale (condition and, for floats, relative test)
        "eq:tangentsConstraints": ([1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 1]),
        "eq:selfConstraint": ([1, 0, 0], [0, 1, 0], [1, 1, -1], [0, 0, 1]),
        "eq:bravaisConstraints": ([1, 0, R(1, 2)], [0, 1, R(-1, 2)], [-1, 0, R(1, 5)], [0, -1, R(-1, 2)]),
    }
    for condition, ts in invalid.items():
        for factor in (c, sp.Float(float(c))):
            with pytest.raises(DesignError) as info:
                vectors(*[[factor * x for x in t] for t in ts])
            assert info.value.condition == condition


def test_scaled_exact_miura_keeps_its_exact_interval():
    for c in ("1/10**20", "10**300"):
        iv = mechanism_interval(parse_design(f"miura(l={c}, w={c})"))
        assert iv.minus.exact == -sp.pi / 6 and iv.plus.exact == 5 * sp.pi / 6


def test_numeric_sign_is_relative_to_the_elements_terms():
    T = Tower()
    r2 = T.sqrt(T.const(2), "r2", "constant", numeric_sign)
    tiny = (r2 - T.const(R(14142135623730950488, 10**19))) * T.const(R(1, 10**60))
    assert numeric_sign(tiny) == 1  # sqrt(2) > 1.4142135623730950488; the old 1e-40 threshold raised


def test_long_products_of_big_integers_are_refused_in_one_line():
    big = "*".join(["10**99"] * 45)
    with pytest.raises(ParseError, match="bits"):
        parse_design(f"vectors(t1=[{big},0,1], t2=[0,1,1], t3=[-1,0,1], t4=[0,-1,1])")


def test_huge_exact_numbers_leave_the_exact_tier_instead_of_hanging():
    big = "*".join(["10**99"] * 30)  # 2970 digits: allowed by the parser, too big for the tower
    d = parse_design(f"vectors(t1=[{big},0,1], t2=[0,1,1], t3=[-1,0,1], t4=[0,-1,1])")
    assert "bits" in exact_tier_unavailable_reason(d)
    with pytest.raises(DesignError, match="2\\^300"):  # float64 cannot resolve it: said, not NaN
        NumericMechanism(d)


def test_deeply_nested_toml_is_a_parse_error(tmp_path):
    path = tmp_path / "deep.toml"
    path.write_text('preset = "miura"\n[parameters]\nl = ' + "[" * 3000 + "]" * 3000 + "\n")
    with pytest.raises(ParseError, match="nested too deeply"):
        parse_design(str(path))


# -- item 2: exact but non-constructible inputs work numerically ---------------------------------
@pytest.mark.parametrize("text, what", [
    ("miura(l=1, w=13/10, alpha=19/10, fold=2/5)", "cos(19/10)"),
    ("miura(fold=1/2)", "cos(1/2)"),
    ("miura(l=2**(1/3))", "2**(2/3)"),
])
def test_non_constructible_designs_work_numerically(text, what):
    d = parse_design(text)
    reason = exact_tier_unavailable_reason(d)
    assert what in reason and "constructible" in reason and "sampled" not in reason
    fold = {"cos(19/10)": R(2, 5), "cos(1/2)": R(1, 2)}.get(what, sp.pi / 6)
    iv = mechanism_interval(d)
    with mpmath.workdps(50):
        flat, folded = -mpmath.mpf(sp.N(fold, 60)), mpmath.pi - mpmath.mpf(sp.N(fold, 60))
        assert abs(iv.theta_minus - flat) < mpmath.mpf(10) ** -40
        assert abs(iv.theta_plus - folded) < mpmath.mpf(10) ** -40
    assert iv.minus.error_bound < 1e-40 and "Delta" in iv.minus.vanishing
    # nu from the direct geometry (numeric.py) against the exact tower of the rational stand-in
    theta = 0.7 * float(iv.theta_plus)
    exact = ExactMechanism(rationalized(d))
    assert abs(_nu(d, theta) - float(exact_value(exact.poisson_ratio, theta))) < 1e-12


def test_nested_square_roots_are_constructible():
    d = parse_design("miura(l=sqrt(sqrt(2)))")
    assert exact_tier_unavailable_reason(d) is None
    T = Tower()
    x = to_tower(sp.root(2, 4), T)
    with mpmath.workdps(50):
        assert abs(TowerPoint(T, 0)(x) - mpmath.root(2, 4)) < mpmath.mpf(10) ** -45


def test_exact_verification_refusal_names_the_entry():
    with pytest.raises(InexactDesignError, match="cos\\(1/2\\)"):
        ExactMechanism(parse_design("miura(fold=1/2)"))
    with pytest.raises(NonConstructibleError):
        to_tower(sp.cos(R(1, 2)), Tower())


# -- item 3: float designs take a path that cannot explode ---------------------------------------
@pytest.mark.parametrize("text", ["miura(alpha=2.0)", "miura(l=0.5)", "eggbox(alpha=2.1)"])
def test_float_designs_are_fast_and_never_mix_floats_with_radicals(text):
    start = time.perf_counter()
    d = parse_design(text)
    assert all(x.is_Float or x.is_Rational for t in d.t_r for x in t)
    mechanism_interval(d)
    _nu(d, 0.05)
    assert time.perf_counter() - start < 20  # alpha=2.0 ran for > 10 minutes before


def test_float_and_rational_designs_agree():
    assert abs(_nu(parse_design("miura(l=0.5)"), 0.2) - _nu(parse_design("miura(l=1/2)"), 0.2)) < 1e-13


# -- item 4: interval ends of float designs are accurate and carry a bound -----------------------
def test_float_double_root_located_at_the_flat_state():
    iv = mechanism_interval(parse_design("miura(l=1, w=1.3, alpha=1.9, fold=0.4)"))
    assert abs(float(iv.theta_minus) + 0.4) < 1e-14  # was -0.39999999443 (sqrt(eps) off)
    assert abs(float(iv.theta_plus) - (np.pi - 0.4)) < 1e-14
    for end in (iv.minus, iv.plus):
        assert 0 < end.error_bound < 1e-12
        assert set(end.vanishing) >= {"Delta", (3, 4, 1)}
        digits = len(mpmath.nstr(end.theta, end.significant_digits()).lstrip("-").replace(".", "").lstrip("0"))
        assert 10 ** (digits - 1) <= abs(float(end.theta)) / float(end.error_bound) * 10
        assert "+-" in end.theta_text() and "error_bound" in end.as_dict()


def test_exact_ends_print_as_before():
    end = mechanism_interval(miura()).minus
    assert end.error_bound is None and end.theta_text() == mpmath.nstr(end.theta, 30)


# -- item 5: the tower cap ---------------------------------------------------------------------
def test_many_square_roots_hit_the_tower_cap_and_fall_back_to_numerics():
    roots = "+".join(f"sqrt({p})" for p in (2, 3, 5, 7, 11, 13, 17, 19))
    start = time.perf_counter()
    d = parse_design(f"miura(l={roots})")
    reason = exact_tier_unavailable_reason(d)
    assert f"more than {MAX_CONSTANT_LEVELS}" in reason
    iv = mechanism_interval(d)
    with mpmath.workdps(50):
        assert abs(iv.theta_minus + mpmath.pi / 6) < mpmath.mpf(10) ** -40
    assert time.perf_counter() - start < 30  # 8 roots took 101 s before


# -- item 6: the soft-mode checks are well conditioned ----------------------------------------------
def test_poisson_check_is_well_conditioned(tmp_path):
    from origami_sym.cli import main

    design = "vectors(t1=[1/4, -1/5, 1/3], t2=[-1/5, 3/2, 2/5], t3=[-1/2, -2/5, 1/3], t4=[-1/2, -2/5, 2/5])"
    assert main(["soft-mode", design, "--kind", "twist", "--tau0", "0.08", "--out", str(tmp_path / "m")]) == 0
    import json

    checks = json.loads((tmp_path / "m" / "checks.json").read_text())
    assert checks["poisson"]["link_rel"] < 1e-6 and checks["all_passed"]


# -- item 7: one design signature ----------------------------------------------------------------
def test_signature_is_canonical_ascii_and_injection_safe():
    a, b = parse_design("miura(l=1/2)"), parse_design("miura( l = 2/4 )")
    assert canonical_text(a) == canonical_text(b) and design_signature(a) == design_signature(b)
    text = canonical_text(parse_design("miura(l=0.5)"))
    assert text.isascii() and text.isprintable() and not set(text) & set("\"'\\\n\r")
    assert design_signature(parse_design("miura(l=0.5)")) != design_signature(a)  # float != exact
    assert design_signature(parse_design("miura(l=0.5000000000000001)")) != design_signature(
        parse_design("miura(l=0.5)"))  # floats are serialised exactly
    evil = vectors(*GENERIC)
    object.__setattr__(evil, "label", '""" + __import__("os").system("x") + """\n')
    assert canonical_text(evil).isprintable() and '"' not in canonical_text(evil)
    assert len(design_signature(a)) == 64


# -- item 8: one exact-evaluation helper, no import cycle -------------------------------------------
def test_exact_value_helper_matches_mpmath():
    T = Tower()
    r3 = T.sqrt(T.const(3), "r3", "constant", numeric_sign)
    x = T.cos_theta() * r3
    value = exact_value(x, "0.3", dps=50)
    with mpmath.workdps(60):
        expected = mpmath.cos(mpmath.mpf("0.3")) * mpmath.sqrt(3)
        assert abs(value - expected) < mpmath.mpf(10) ** -48


def test_algebra_numbers_and_tower_have_no_import_cycle():
    def imports(name):
        tree = ast.parse((ROOT / "origami_sym" / "algebra" / f"{name}.py").read_text())
        return {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}

    assert "origami_sym.algebra.numbers" not in imports("tower")
    assert not {m for m in imports("evaluate") if m.startswith("origami_sym")}


@pytest.mark.parametrize("text", ["miura(fold=1/2)", "miura(l=0.5)"])
def test_generate_accepts_designs_outside_the_exact_tier(text, tmp_path):
    from origami_sym.cli import main
    from origami_sym.codegen import load

    assert main(["generate", text, "--name", "outside", "-q", "nu", "-o", str(tmp_path)]) == 0
    module = load("outside", directory=tmp_path, reload=True)
    design = parse_design(text)
    assert abs(float(module.nu(0.2)) - _nu(design, 0.2)) < 1e-12
    assert abs(module.INTERVAL[0] - float(mechanism_interval(design).theta_minus)) < 1e-12


def test_verify_reports_the_exact_tier_not_applicable_with_the_reason():
    from origami_sym.identities import verify

    design = parse_design("miura(fold=1/2)")
    from origami_sym.identities.runner import selected

    ident = [i for i in selected() if i.kind == "design"][0]
    for tier in ("all", "exact"):  # asked for the exact tier only, it still runs the one that applies
        rows = verify(design, tier=tier, identities=[ident])
        exact = [r for r in rows if r.tier == "exact"][0]
        sampled = [r for r in rows if r.tier == "sampled"][0]
        assert exact.status == "n/a" and "cos(1/2)" in exact.detail
        assert sampled.status == "proved"
