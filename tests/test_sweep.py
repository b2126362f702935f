"""``sweep(...)`` / ``origami-sym sweep`` (issue 14 items 2 and 4), in-process execution.

Expected values come from elsewhere: ``origami-sym eval``'s path (parse the DESIGN text of the
row, numeric mechanism) at hidden, randomly sampled points; the Miura family invariant of the
issue, (1 - |u|^2/4|t1|^2) |v|^2/4|t2|^2 = cos^2 alpha (|t1 + t3|^2 = 4 w^2 - |u|^2 as |t1| = |t3|:
a statement about the rigid kinematics that the kernels never use); the presets' DesignError
conditions; eq:dichotomy / eq:signGC (Miura: auxetic saddles; Eggbox: domes).
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from origami_sym.atlas import sweep
from origami_sym.atlas.family import parse_family
from origami_sym.atlas.samples import parse_param, points
from origami_sym.designs.parse import parse_design
from origami_sym.errors import DesignError, OrigamiSymError, ParseError
from origami_sym.kinematics.numeric import NumericMechanism


def _run(tmp_path, family, params, name="out", **kw):
    kw.setdefault("workers", 0)
    kw.setdefault("progress", False)
    kw.setdefault("figures", False)
    return sweep(family, params, out=tmp_path / name, **kw)


def _eval(design_text, names, theta):
    """eval's numeric path on the row's DESIGN text; the vectors are passed without the Design, so
    the mechanism decides 'inside' from the branch and the V_ijk signs, not from the sweep's interval
    (the exact interval of a float design takes minutes; test_parametric checks it at exact points)."""
    design = parse_design(design_text)
    state = NumericMechanism(design.t_r).state(np.asarray(theta, float))
    from origami_sym.kinematics.quantities import QUANTITIES

    return {n: np.asarray(QUANTITIES[n].numeric(state), float) for n in names}


def test_rows_equal_eval_at_hidden_sampled_points(tmp_path):
    r = _run(tmp_path, "miura(l=L, w=1, alpha=A, fold=F)", ["L=0.5:2", "A=0.4:2.7", "F=0.1:2.5"], samples=12, seed=5,
             theta_fraction=[0.13, 0.71], quantities=["norm_u", "norm_v", "t1"])
    t = r.table
    assert len(t) == 24 and t["valid"].all() and t["inside"].all()
    for _, row in t.iloc[::5].iterrows():
        ref = _eval(row["design"], ["nu", "norm_u", "norm_v", "t1"], [row["theta"]])
        np.testing.assert_allclose(row["nu"], ref["nu"][0], rtol=1e-10)
        np.testing.assert_allclose(row["norm_v"], ref["norm_v"][0], rtol=1e-12)
        np.testing.assert_allclose(row["t1"], ref["t1"][0], rtol=1e-12, atol=1e-14)  # eval path column
        np.testing.assert_allclose([row["theta_minus"], row["theta_plus"]], [-row["F"], np.pi - row["F"]],
                                   rtol=1e-15)


def test_sector_angle_rows_equal_eval(tmp_path):
    r = _run(tmp_path, "sector_angles(angles=[A, 2*pi/5, 2*pi/3, B], lengths=[1, 2, 1, 3/2], fold=pi/5)",
             ["A=1.3:1.8:3", "B=1.7:2.0:2"], theta=[0.05, -0.1])
    t = r.table[r.table["inside"]]
    assert len(t) >= 8
    for _, row in t.iterrows():
        ref = _eval(row["design"], ["nu"], [row["theta"]])
        np.testing.assert_allclose(row["nu"], ref["nu"][0], rtol=1e-9)


def test_sector_angle_rows_carry_certified_ends_or_a_reason(tmp_path, monkeypatch):
    """Each row has the error bounds of its interval ends; where the float64 sign checks cannot
    decide an end (forced: margins huge) the design stays valid, its ends are NaN, no row is
    inside and the reason says why, counted in the summary: the sweep never guesses an end."""
    from origami_sym.atlas.evaluate import parametric_module

    family = "sector_angles(angles=[A, 2*pi/5, 2*pi/3, 3*pi/5], lengths=[1, 2, 1, 3/2], fold=pi/5)"
    r = _run(tmp_path, family, ["A=1.3:1.8:3"], theta=[0.05])
    t = r.table
    assert t["valid"].all() and (t["reason"] == "").all() and t["inside"].all()
    assert (t["theta_minus_error"] < 1e-10).all() and (t["theta_plus_error"] < 1e-10).all()
    assert r.summary["uncertified_intervals"] == 0
    monkeypatch.setattr(parametric_module("sector_angles"), "_MARGIN", 1e300)
    r = _run(tmp_path, family, ["A=1.3:1.8:3"], name="forced", theta=[0.05])
    t = r.table
    assert t["valid"].all() and not t["inside"].any() and t["nu"].isna().all()
    assert t["theta_minus"].isna().all() and t["theta_plus"].isna().all()
    assert t["reason"].str.startswith("interval: a zero of ").all() and t["reason"].str.contains("cannot decide").all()
    assert r.summary["uncertified_intervals"] == 3


def test_the_miura_invariant_and_saddles_across_the_sweep(tmp_path):
    r = _run(tmp_path, "miura(l=L, w=W, alpha=A, fold=F)", ["L=0.7,1.6", "W=0.5,1.3", "A=0.5:2.6:5", "F=0.3:2.0:4"],
             theta_fraction=[0.1, 0.5, 0.93], quantities=["norm_u", "norm_v"])
    t = r.table[r.table["inside"]]
    assert len(t) > 200
    lhs = (1 - t["norm_u"] ** 2 / (4 * t["W"] ** 2)) * t["norm_v"] ** 2 / (4 * t["L"] ** 2)
    np.testing.assert_allclose(lhs, np.cos(t["A"]) ** 2, rtol=1e-10, atol=1e-13)
    assert (t["nu"] < 0).all() and (t["gauss_sign_bend"] == -1).all()  # eq:dichotomy: auxetic, saddles
    assert (t["gauss_sign_twist"] == -1).all() and t["euclidean"].all()


def test_eggbox_domes_and_non_auxetic(tmp_path):
    r = _run(tmp_path, "eggbox(alpha=A)", ["A=1.7:2.9:7"], theta_fraction=[0.2, 0.8])
    t = r.table
    assert t["valid"].all() and (t["nu"] > 0).all() and (t["gauss_sign_bend"] == 1).all()
    assert not t["euclidean"].any()


def test_invalid_regions_have_the_design_layer_reasons(tmp_path):
    r = _run(tmp_path, "eggbox(alpha=A)", ["A=1.0,1.4,2.0"])
    t = r.table
    assert list(t["valid"]) == [False, False, True]
    assert set(t["reason"][:2]) == {"input: the symmetric Eggbox reference needs alpha must lie in (pi/2, pi)"}
    with pytest.raises(DesignError) as exc:
        parse_design(t["design"][0])
    assert exc.value.condition == "input" and np.isnan(t["nu"][0]) and np.isnan(t["theta_minus"][0])
    r = _run(tmp_path, "miura(alpha=A, fold=F)", ["A=pi/2,2.0", "F=0.5,3.5"], name="m")
    by = {(round(a, 3), round(f, 3)): (v, s) for a, f, v, s in r.table[["A", "F", "valid", "reason"]].itertuples(False)}
    assert by[(2.0, 0.5)] == (True, "")
    assert by[(2.0, 3.5)] == (False, "input: miura fold must lie in (0, pi)")
    assert by[(1.571, 0.5)][1].startswith("eq:tangentsConstraints")  # float pi/2: V_234 ~ 1e-16
    for (a, f), (valid, reason) in by.items():  # the presets agree point by point
        text = r.table.loc[(r.table["A"].round(3) == a) & (r.table["F"].round(3) == f), "design"].iloc[0]
        try:
            parse_design(text)
            assert valid
        except DesignError as exc:
            assert not valid and reason.startswith(exc.condition + ": ")


def test_theta_outside_the_interval_gives_nan_rows(tmp_path):
    t = _run(tmp_path, "miura(fold=F)", ["F=0.2,0.6"], theta=[-0.4, 0.0]).table
    assert list(t["inside"]) == [False, True, True, True]  # -0.4 < -fold only for fold = 0.2
    assert np.isnan(t["nu"][0]) and t["valid"].all()


def test_grids_and_samples_are_deterministic():
    axes = [parse_param("A=1:2:3"), parse_param("B=5,6")]
    g = points(axes, ("A", "B"))
    np.testing.assert_array_equal(g["A"], [1, 1, 1.5, 1.5, 2, 2])
    np.testing.assert_array_equal(g["B"], [5, 6, 5, 6, 5, 6])
    s1 = points([parse_param("A=1:2"), parse_param("B=pi/3")], ("A", "B"), samples=4, seed=9)
    s2 = points([parse_param("A=1:2"), parse_param("B=pi/3")], ("A", "B"), samples=4, seed=9)
    np.testing.assert_array_equal(s1["A"], s2["A"])
    assert ((1 <= s1["A"]) & (s1["A"] <= 2)).all() and np.allclose(s1["B"], np.pi / 3)


@pytest.mark.parametrize("family,params,message", [
    ("miura(alpha=A)", ["A=1:2:x"], "N must be a positive integer"),
    ("miura(alpha=A)", [], "free parameter A has no --param"),
    ("miura(alpha=A)", ["A=1", "B=2"], "B is not a free parameter"),
    ("miura(alpha=__import__('os'))", [], "unknown function '__import__'"),
    ("miura(alpha=A, beta=1)", ["A=1"], "no argument 'beta'"),
    ("kite(alpha=A)", ["A=1"], "no parametric family 'kite'"),
])
def test_bad_input_is_a_one_line_error(tmp_path, family, params, message):
    with pytest.raises((ParseError, OrigamiSymError), match=message):
        _run(tmp_path, family, params)
    assert not (tmp_path / "out").exists()  # validated before anything is written


def test_an_existing_sweep_needs_resume_and_the_same_configuration(tmp_path):
    _run(tmp_path, "miura(alpha=A)", ["A=1.9,2.0"])
    with pytest.raises(OrigamiSymError, match="pass --resume"):
        _run(tmp_path, "miura(alpha=A)", ["A=1.9,2.0"])
    with pytest.raises(OrigamiSymError, match="another configuration"):
        _run(tmp_path, "miura(alpha=A)", ["A=1.9,2.0"], theta=[0.2], resume=True)
    r = _run(tmp_path, "miura(alpha=A)", ["A=1.9,2.0"], resume=True)
    assert r.summary["chunks_resumed"] == r.summary["chunks"] == 1


def test_family_parsing():
    f = parse_family("sector_angles(angles=[A, B, pi/2, 3*pi/5], lengths=[1, L, 1, L], fold=F)")
    assert f.family == "sector_angles" and f.free == ("A", "B", "L", "F")
    assert f.design_text({"A": 1.0, "B": 1.25, "L": 2.0, "F": 0.5}) == (
        "sector_angles(angles=[1.0, 1.25, 1.5707963267948966, 1.8849555921538759], lengths=[1.0, 2.0, 1.0, 2.0], "
        "fold=0.5, branch=1)")
    assert parse_family("eggbox(alpha=A)").family == "eggbox_symmetric"
    assert parse_family("eggbox(alpha=A, fold=F)").family == "eggbox"


def test_cli_sweep_writes_table_figure_and_json(tmp_path):
    out = tmp_path / "cli"
    proc = subprocess.run([sys.executable, "-m", "origami_sym.cli", "sweep", "miura(l=1, w=W, alpha=A, fold=F)",
                           "--param", "A=1.2:2.0:6", "--param", "F=0.1:1.2:5", "--param", "W=1",
                           "--theta-fraction", "0.25", "0.5", "--quantity", "nu", "norm_u", "--workers", "0",
                           "--out", str(out), "--json", "--no-progress"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    summary = json.loads(proc.stdout)
    assert summary["designs"] == 30 and summary["rows"] == 60 and summary["valid"] == 30
    t = pd.read_parquet(out / "table.parquet")
    for col in ("W", "A", "F", "theta", "valid", "reason", "theta_minus", "theta_plus", "nu", "norm_u",
                "gauss_sign_bend", "b_1", "K_u0_eig_max", "K_v0_eig_min", "signature", "error"):
        assert col in t.columns, col
    assert (out / "atlas.png").stat().st_size > 10_000
    bad = subprocess.run([sys.executable, "-m", "origami_sym.cli", "sweep", "miura(alpha=A)", "--param", "A=1:2:0",
                          "--out", str(tmp_path / "bad")], capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and bad.stderr.startswith("error: ")


def test_soft_mode_column(tmp_path):
    t = _run(tmp_path, "eggbox(alpha=A)", ["A=2.0,2.2"], soft_mode="bend").table
    assert t["soft_mode_checks"].all() and (t["soft_mode_energy"] > 0).all() and (t["error"] == "").all()
