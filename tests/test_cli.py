"""The command line: default scene, eval/interval/verify/show, and clear errors for bad input."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from origami_sym.cli import main

MIURA = "miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)"
EGGBOX = "eggbox(l=1, w=1, alpha=2*pi/3)"


def run(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_default_scene(capsys):
    code, out, _ = run(capsys, "run")
    assert code == 0
    assert "agrees with the paper" in out and "-pi/6" in out and "5*pi/6" in out
    assert "nu is negative (auxetic)" in out and "nu is positive (non-auxetic)" in out


def test_eval_json_matches_paper_miura(capsys):
    code, out, _ = run(capsys, "eval", MIURA, "--theta", "0", "pi/12", "0.5", "--json")
    assert code == 0
    data = json.loads(out)
    for key in ("design", "theta", "interval", "t1", "t2", "t3", "t4", "u", "v", "du", "dv", "nu"):
        assert key in data
    theta = np.array(data["theta"])
    assert np.allclose(theta, [0, math.pi / 12, 0.5], rtol=0, atol=1e-15)
    lam_u = np.sqrt(3) * np.cos((theta + np.pi / 6) / 2)   # eq:ExamplesBravParam
    lam_v = 2 * np.sqrt(2) / np.sqrt(5 - 3 * np.cos(theta + np.pi / 6))
    u, v = np.array(data["u"]), np.array(data["v"])
    assert np.allclose(np.linalg.norm(u, axis=1), lam_u, rtol=1e-13)
    assert np.allclose(np.linalg.norm(v, axis=1), lam_v, rtol=1e-13)
    assert data["interval"]["theta_minus"]["exact"] == "-pi/6"
    assert data["interval"]["theta_plus"]["exact"] == "5*pi/6"
    assert len(data["design"]["t_r"]) == 4 and data["design"]["t_r_exact"] is not None


def test_eval_eggbox_reference(capsys):
    code, out, _ = run(capsys, "eval", EGGBOX, "--theta", "0", "--quantity", "norm_u", "norm_v", "--json")
    data = json.loads(out)
    assert code == 0
    assert abs(data["norm_u"][0] - math.sqrt(2)) < 1e-15 and abs(data["norm_v"][0] - math.sqrt(2)) < 1e-15


def test_theta_outside_interval_is_an_error(capsys):
    code, _, err = run(capsys, "eval", MIURA, "--theta", "3")
    assert code == 2 and "outside" in err and "-0.5235987755" in err and "2.617993877" in err


def test_theta_outside_interval_nan_on_request(capsys):
    code, out, _ = run(capsys, "eval", MIURA, "--theta", "0.1", "3", "--quantity", "nu", "--outside", "nan", "--json")
    data = json.loads(out)
    assert code == 0 and data["nu"][1] is None and data["nu"][0] < 0


@pytest.mark.parametrize("design, words", [
    ("__import__('os').system('true')", "__import__"),
    ("miura(alfa=1)", "alfa"),
    ("miuraa()", "miura"),
    ("vectors(t1=[1,0,0], t2=[0,1,0], t3=[-1,0,0], t4=[0,-1,0])", "eq:tangentsConstraints"),
    ("miura(fold=0)", "fold"),
])
def test_bad_designs_give_one_line_errors(capsys, design, words):
    code, out, err = run(capsys, "eval", design)
    assert code == 2 and words in err and "Traceback" not in err and out == ""


def test_bad_theta_and_quantity(capsys):
    code, _, err = run(capsys, "eval", MIURA, "--theta", "pi/0")
    assert code == 2 and "theta" in err.lower()
    code, _, err = run(capsys, "eval", MIURA, "--quantity", "nuu")
    assert code == 2 and "did you mean" in err


def test_tensor_quantities_and_hessian_echo(capsys):
    code, out, _ = run(capsys, "eval", MIURA, "--theta", "0.2", "--quantity", "K_u0", "B", "b",
                       "--bending-hessian", "2,1/2,1", "--json")
    data = json.loads(out)
    assert code == 0
    assert np.array(data["K_u0"]).shape == (1, 4, 4) and np.array(data["B"]).shape == (1, 4, 8)
    assert data["bending_hessians"] == [[[2.0, 0.5], [0.5, 1.0]]] * 4
    K = np.array(data["K_u0"][0])
    assert np.allclose(K, K.T, atol=1e-14)


def test_bad_hessian(capsys):
    code, _, err = run(capsys, "eval", MIURA, "--quantity", "K_u0", "--bending-hessian", "1,2,1")
    assert code == 2 and "positive semidefinite" in err


def test_interval_and_verify_and_show(capsys):
    code, out, _ = run(capsys, "interval", EGGBOX)
    assert code == 0 and "acos(1/3)" in out
    code, out, _ = run(capsys, "verify", EGGBOX)
    assert code == 0 and "proved" in out
    code, out, _ = run(capsys, "show", EGGBOX, "u_sq", "--latex")
    assert code == 0 and "u_sq =" in out


def test_help_documents_syntax_and_quantities():
    out = subprocess.run([sys.executable, "-m", "origami_sym.cli", "eval", "--help"], capture_output=True,
                         text=True, check=True).stdout
    assert "miura(" in out and "sector_angles(" in out and "K_u0" in out and "nu" in out


def test_recovery_json_and_fold(capsys, tmp_path):
    code, out, _ = run(capsys, "recovery", EGGBOX, "--levels", "3", "4", "--json", "--fold-dir", str(tmp_path))
    assert code == 0
    data = json.loads(out)
    rows = data["levels"]
    assert isinstance(rows, list) and [r["level"] for r in rows] == [3, 4]
    for key in ("ell", "max_strain", "max_psi", "max_dist", "E_str", "E_bend", "E_fold"):
        assert all(key in r and key in r["naive"] for r in rows)
    assert data["ansatz"] == "corrected" and data["E_eff"] > 0
    # the corrected construction strains less than the naive one, and both shrink with l
    assert rows[1]["max_strain"] < rows[0]["max_strain"] and rows[1]["naive"]["max_strain"] < rows[0]["naive"]["max_strain"]
    assert rows[0]["max_strain"] < rows[0]["naive"]["max_strain"]
    assert set(data["orders"]) >= {"max_strain", "E_str", "naive"}
    ref = json.loads((tmp_path / "reference_3.fold").read_text())
    dfm = json.loads((tmp_path / "deformed_3.fold").read_text())
    assert len(ref["vertices_coords"]) == len(dfm["vertices_coords"]) == rows[0]["vertices"]


def test_recovery_bad_input_is_named(capsys):
    code, _, err = run(capsys, "recovery", EGGBOX, "--levels", "3", "--alpha-s", "-1")
    assert code == 2 and "alpha_s must lie in (-4, -2)" in err and "Traceback" not in err
    code, _, err = run(capsys, "recovery", EGGBOX, "--levels", "-3")
    assert code == 2 and "too large for the domain" in err
