"""`verify` on designs without an exact tier (issue 11, "Every valid design works"): float designs and
exact but non-constructible ones get "n/a" exact rows with the reason, and a clean sampled tier."""

import mpmath
import pytest
import sympy as sp

from origami_sym.designs.design import Design
from origami_sym.designs.parse import parse_design
from origami_sym.identities import verify
from origami_sym.identities.runner import selected
from origami_sym.kinematics.tiers import exact_tier_unavailable_reason as exact_tier_reason
from origami_sym.kinematics.tiers import rationalized as sampling_design

FLOAT_GENERIC = "vectors(t1=[1, -0.5, 0], t2=[0.3333, 1, 0.5], t3=[-1, -0.5, 0], t4=[0, -1, 0.5])"
DESIGN_KEYS = [i.key for i in selected() if i.kind == "design"]


def test_float_design_exact_tier_is_not_applicable_with_the_reason():
    d = parse_design("miura(l=0.5)")
    results = [r for r in verify(d, tier="exact", keys=DESIGN_KEYS) if r.tier == "exact"]
    assert results and {r.status for r in results} == {"n/a"}
    assert len({r.detail for r in results}) == 1
    assert "floating-point" in results[0].detail and "sampled tier" in results[0].detail
    assert all(len(r.detail) < 300 for r in results)  # a reason, not an expression dump


def test_float_entries_are_sampled_at_their_exact_binary_values():
    d = parse_design(FLOAT_GENERIC)
    s = sampling_design(d)
    assert exact_tier_reason(d) is not None and exact_tier_reason(s) is None
    for t, ts in zip(d.t_r, s.t_r):
        for x, xs in zip(t, ts):
            assert xs.is_Rational and xs == sp.Rational(float(x))  # the same double, written exactly
    assert s.t_r[1][0] != sp.Rational(3333, 10000)  # 0.3333 is not 3333/10000 in binary


@pytest.mark.slow
@pytest.mark.parametrize("text", ["miura(l=0.5)", FLOAT_GENERIC])
def test_float_design_sampled_tier_is_clean(text):
    results = verify(parse_design(text), tier="sampled")
    bad = [(r.key, r.status, r.detail[:200]) for r in results if r.status not in ("proved", "n/a")]
    assert bad == []
    assert sum(r.status == "proved" for r in results) >= 40


def test_non_constructible_design_gets_a_reason_and_a_close_rational_surrogate():
    cbrt2 = sp.Integer(2) ** sp.Rational(1, 3)
    R = sp.Rational
    d = Design.from_vectors([1, R(-1, 2), 0], [R(1, 3), 1, cbrt2 / 2], [-1, R(-1, 2), 0], [0, -1, cbrt2 / 2],
                            validate=False)
    reason = exact_tier_reason(d)
    assert "constructible" in reason and "\n" not in reason
    s = sampling_design(d)
    assert exact_tier_reason(s) is None
    with mpmath.workdps(80):
        err = abs(mpmath.mpf(sp.N(s.t_r[1][2] - cbrt2 / 2, 80)))
    assert 0 < err < mpmath.mpf(2) ** -80  # the stand-in's documented accuracy (kinematics.tiers)
    results = verify(d, tier="all", keys=["crease-lengths", "lattice-angle", "lemma3.1-taylor"])
    assert [(r.key, r.tier, r.status) for r in results] == [
        ("crease-lengths", "exact", "n/a"), ("crease-lengths", "sampled", "proved"),
        ("lattice-angle", "exact", "n/a"), ("lattice-angle", "sampled", "proved"),
        ("lemma3.1-taylor", "exact", "proved"), ("lemma3.1-taylor", "sampled", "proved")]  # structural: any design


def test_cli_verify_float_design_states_the_reason_once(capsys):
    from origami_sym import cli

    assert cli.main(["verify", "miura(l=0.5)", "--tier", "exact"]) == 0
    out = capsys.readouterr().out
    assert out.count("floating-point") == 1 and " error " not in out
    summary = next(line for line in out.splitlines() if " proved in " in line)  # a cache line may follow
    assert "not applicable" in summary
