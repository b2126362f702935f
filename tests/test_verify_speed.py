"""What makes `verify` fast (issue 11, "Claims that hold"), guarded without timing anything:
the Q(s) fast paths agree with full normalisation, identities of one run share their
intermediate results, and the committed benchmark covers what the README claims."""

import json
import pathlib
import random

import flint

from origami_sym.algebra.ratfunc import RatFunc
from origami_sym.identities import sec3_local_bending as LB
from origami_sym.identities import verify

ROOT = pathlib.Path(__file__).resolve().parents[1]


def _poly(rng):
    return flint.fmpq_poly([flint.fmpq(rng.randint(-4, 4), rng.randint(1, 3)) for _ in range(rng.randint(1, 4))])


def _ratfunc(rng):
    common = _poly(rng)
    den = _poly(rng)
    while den.is_zero():
        den = _poly(rng)
    if common.is_zero():
        common = flint.fmpq_poly([1])
    return RatFunc(_poly(rng) * common, den * common)  # shared factors exercise the gcd paths


def test_henrici_sum_and_product_equal_full_normalisation():
    rng = random.Random(20261216)
    for _ in range(2000):
        x, y = _ratfunc(rng), _ratfunc(rng)
        cases = [(x + y, x.num * y.den + y.num * x.den, x.den * y.den),
                 (x - y, x.num * y.den - y.num * x.den, x.den * y.den),
                 (x * y, x.num * y.num, x.den * y.den)]
        for got, num, den in cases:
            ref = RatFunc(num, den)  # the general constructor: gcd of the whole product, monic denominator
            assert (got.num, got.den) == (ref.num, ref.den)


def test_prop33_identities_share_the_compbendequiv_columns(paper_miura, monkeypatch):
    calls = []
    original = LB.comp_bend_equiv
    monkeypatch.setattr(LB, "comp_bend_equiv", lambda m, z: calls.append(1) or original(m, z))
    results = verify(paper_miura, keys=["prop3.3-B-node", "prop3.3-micon1-necessity", "prop3.3-equivalence"])
    assert [r.status for r in results] == ["proved"] * 3
    assert len(calls) == 12  # one evaluation per unit vector of R^12, for all three identities


def test_committed_benchmark_covers_the_bundled_and_random_generic_designs():
    data = json.loads((ROOT / "benchmarks" / "results" / "verify_time.json").read_text())
    rows = {r["name"]: r for r in data["designs"]}
    assert {"miura", "eggbox", "generic", "issue11-generic"} <= set(rows)
    assert sum(name.startswith("random-") for name in rows) >= 2
    for r in rows.values():
        assert r["warm_equals_cold"] and r["proved"] + r["not_applicable"] == r["identities"]
        assert r["warm_cpu_s"] < r["cold_cpu_s"]
    assert {"nproc", "cpu", "python", "sympy", "python-flint"} <= set(data["machine"])
