"""The front door: `import origami_sym as osym` (issue 10 item 1) and the README's Python API."""

import doctest
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import origami_sym as osym
from origami_sym.errors import OptionError, ParseError

ROOT = pathlib.Path(__file__).resolve().parent.parent
ISSUE_10_API = ("design", "miura", "eggbox", "vectors", "sector_angles", "interval", "evaluate", "verify",
                "soft_mode", "recovery_study", "generate")


def test_readme_python_api_examples_run():
    """Every `>>>` example of README.md runs and prints what the README says."""
    result = doctest.testfile(str(ROOT / "README.md"), module_relative=False, verbose=False,
                              optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 15 and result.failed == 0


def test_the_front_door_has_every_capability_with_docs_and_hints():
    import inspect

    for name in ISSUE_10_API:
        fn = getattr(osym, name)
        assert fn.__doc__ and inspect.signature(fn).return_annotation is not inspect.Signature.empty, name
    assert set(ISSUE_10_API) <= set(dir(osym)) and set(ISSUE_10_API) <= set(osym.__all__)
    with pytest.raises(AttributeError):
        osym.no_such_function  # noqa: B018


def test_import_is_cheap_and_typed():
    code = "import sys, origami_sym; print(sorted(m for m in ('sympy', 'numpy', 'scipy', 'matplotlib') if m in sys.modules))"
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip() == "[]"
    assert (ROOT / "origami_sym" / "py.typed").is_file()
    assert "py.typed" in (ROOT / "pyproject.toml").read_text()


def test_builders_take_expression_strings_and_match_the_design_syntax():
    assert osym.eggbox(alpha="2*pi/3") == osym.design("eggbox(l=1, w=1, alpha=2*pi/3)")
    generic = osym.vectors([1, "-1/2", 0], ["1/3", 1, "1/2"], [-1, "-1/2", 0], [0, -1, "1/2"])
    assert generic == osym.design("vectors(t1=[1,-1/2,0], t2=[1/3,1,1/2], t3=[-1,-1/2,0], t4=[0,-1,1/2])")
    assert osym.sector_angles(["pi/2", "2*pi/5", "2*pi/3", "3*pi/5"], fold="pi/5") == osym.design(
        "sector_angles(angles=[pi/2, 2*pi/5, 2*pi/3, 3*pi/5], fold=pi/5)")
    with pytest.raises(ParseError, match="__import__"):
        osym.miura(l="__import__('os')")
    with pytest.raises(ParseError, match="unknown argument"):
        osym.api._build("miura", alfa=1)


def test_evaluate_keeps_theta_shape_and_matches_the_paper():
    d = osym.miura()
    theta = np.array([[0.0, 0.1], [0.2, 0.3], [0.4, 0.5]])
    vals = osym.evaluate(d, ["norm_v", "u"], theta)
    assert vals["norm_v"].shape == (3, 2) and vals["u"].shape == (3, 2, 3)
    lam_v = 2 * np.sqrt(2) / np.sqrt(5 - 3 * np.cos(theta + np.pi / 6))  # eq:ExamplesBravParam
    assert np.allclose(vals["norm_v"], lam_v, rtol=1e-13, atol=0)
    assert osym.evaluate(d, "nu", 0.1)["nu"].shape == ()
    assert osym.evaluate(d, "nu", ["pi/12"])["nu"][0] == pytest.approx(osym.evaluate(d, "nu", np.pi / 12)["nu"])
    out = osym.evaluate(d, ["nu", "K_u0"], [0.1, 3.0], outside="nan")
    assert np.isnan(out["nu"][1]) and np.isnan(out["K_u0"][1]).all() and np.isfinite(out["K_u0"][0]).all()
    with pytest.raises(OptionError, match="outside"):
        osym.evaluate(d, "nu", 0.1, outside="clip")


def test_interval_object_unpacks_to_floats_with_exact_ends():
    iv = osym.interval(osym.eggbox())
    lo, hi = iv
    assert isinstance(lo, float) and lo == iv.theta_minus and iv.contains(0.0) and not iv.contains(hi + 1e-9)
    assert "acos(1/3)" in iv.text() and iv.as_dict()["theta_plus"]["exact"] is not None


def test_recovery_api_is_the_cli_json(capsys):
    """`osym.recovery` returns exactly what `origami-sym recovery --json` prints."""
    import json

    from origami_sym.cli import main
    from origami_sym.outputs import json_dumps

    assert main(["recovery", "eggbox()", "--levels", "3", "4", "--ansatz", "naive", "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    direct = json.loads(json_dumps(osym.recovery_study(osym.eggbox(), [3, 4], ansatz="naive")))
    assert printed == direct
