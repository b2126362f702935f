"""Generated modules (issue 4): accuracy vs the exact tower, shapes, input policy, staleness,
determinism, laziness, and the no-SymPy-at-run-time promise.

References are the EXACT DerivationGraph's tower elements evaluated at 50 digits
(origami_sym.codegen.accuracy.reference: a different algorithm - canonical tower forms -
from the generated construction DAG), at the same float64 theta.
"""

from __future__ import annotations

import json
import os
import pathlib
import subprocess
import sys

import mpmath
import numpy as np
import pytest
import sympy as sp

from origami_sym.cli import main as _main
from origami_sym.codegen import generator, load
from origami_sym.codegen.accuracy import DELTAS, end_thetas, reference, relative_error
from origami_sym.designs.parse import parse_design
from origami_sym.errors import IntervalError
from origami_sym.tensors.graph import DerivationGraph

ROOT = pathlib.Path(__file__).resolve().parent.parent


def codegen_main(argv):
    return _main(["generate", *argv])


GENERATED = ROOT / "generated"
EPS = np.finfo(float).eps
SLUGS = ("miura", "eggbox", "generic")
# (design, end) -> quantities whose floor grows like C eps/delta towards that end (measured in
# docs/accuracy-codegen.md); every other quantity must stay within 64 eps at every delta
GROWING = {
    ("eggbox", "minus"): {"KK"},
    ("eggbox", "plus"): {"KK"},
    ("generic", "plus"): {"gamma_prime", "nu", "B", "K_v0", "KK"},
}


def _env():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    return env


@pytest.fixture(scope="module")
def modules():
    return {slug: load(slug, GENERATED) for slug in SLUGS}


@pytest.fixture(scope="module")
def graphs(modules):
    return {slug: DerivationGraph(parse_design(m.DESIGN)) for slug, m in modules.items()}


# -- accuracy ------------------------------------------------------------------------------------
@pytest.mark.parametrize("slug", SLUGS)
def test_every_function_matches_the_exact_tower(slug, modules, graphs):
    """>= 200 theta in [theta- + 1e-3, theta+ - 1e-3]: normwise relative error <= 1e-12; and the
    floor towards the ends (delta = 1e-3 .. 1e-12): <= 64 eps, or 64 eps + 8 eps/delta for the
    quantities listed in GROWING (a zero not known in closed form, or a cancelling formula)."""
    mod, graph = modules[slug], graphs[slug]
    lo, hi = mod.INTERVAL
    interior = np.linspace(lo + 1e-3, hi - 1e-3, 200)
    tm, tp = end_thetas(mod)
    th = np.concatenate([interior, tm, tp])
    nd = len(DELTAS)
    deltas = np.array(DELTAS)
    assert set(mod.QUANTITIES) == set(generator.DEFAULT_QUANTITIES)
    for q in mod.QUANTITIES:
        err = relative_error(mod.FUNCTIONS[q](th), reference(graph, q, th))
        assert np.all(np.isfinite(err)), q
        assert err[:200].max() <= 1e-12, (q, err[:200].max())
        for end, part in (("minus", err[200:200 + nd]), ("plus", err[200 + nd:])):
            bound = 64 * EPS + (8 * EPS / deltas if q in GROWING.get((slug, end), ()) else 0)
            assert np.all(part <= bound), (q, end, part)


def test_kk_node_itself(modules, graphs):
    """The KK reference above is L^T K L at 50 digits; here the KK node's own tower form."""
    from origami_sym.tensors.evaluate import node_array

    for slug in SLUGS:
        mod, graph = modules[slug], graphs[slug]
        th = np.linspace(mod.INTERVAL[0] + 0.05, mod.INTERVAL[1] - 0.05, 3)
        assert relative_error(mod.KK(th), node_array(graph, "KK", th, dps=50)).max() <= 1e-13


def test_mpmath_twin_at_high_precision(modules, graphs):
    """The twin runs the same kernels on mpf: 40+ correct digits at dps=50 vs the tower at 60."""
    from origami_sym.tensors.evaluate import node_value

    for slug in ("miura", "generic"):
        mod, graph = modules[slug], graphs[slug]
        th = np.array([mod.INTERVAL[0] + 1e-6, 0.1, mod.INTERVAL[1] - 1e-6])
        for q in ("K_u0", "B"):
            twin = mod.MP_FUNCTIONS[q](th, dps=50)
            assert twin.dtype == object and isinstance(twin.flat[0], mpmath.mpf)
            with mpmath.workdps(60):
                ref = np.array(node_value(graph, q, th, dps=60), dtype=object)
                num = max(abs(a - b) for a, b in zip(twin.ravel(), ref.ravel()))
                den = max(abs(b) for b in ref.ravel())
                assert num / den < mpmath.mpf(10) ** -40, (slug, q)
            # and it is the same computation as the float64 path (away from the ends: the float64
            # floor of generic B near theta+ is eps/delta, see GROWING)
            mid = np.array(mod.MP_FUNCTIONS[q]([0.1, 0.2], dps=30), dtype=float)
            assert relative_error(mod.FUNCTIONS[q]([0.1, 0.2]), mid).max() < 1e-14
        low = mod.K_u0_mp(0.3, dps=15)
        assert abs(float(low[0, 0]) - mod.K_u0(0.3)[0, 0]) <= 1e-12 * abs(mod.K_u0(0.3)).max()


def test_rtol_switches_to_the_twin_where_float64_cannot_meet_it(modules, graphs):
    """generic K_v0 near theta+ (a V_234 zero not known in closed form): float64 alone has
    error ~ eps/delta there; with rtol the values beyond floor_bound come from the twin."""
    mod, graph = modules["generic"], graphs["generic"]
    _, tp = end_thetas(mod, (1e-9, 1e-11))
    th = np.concatenate([[0.2], tp])
    ref = reference(graph, "K_v0", th)
    plain = relative_error(mod.K_v0(th), ref)
    assert plain[1:].min() > 1e-10  # the float64 floor (docs/accuracy-codegen.md)
    fixed = relative_error(mod.K_v0(th, rtol=1e-13), ref)
    assert fixed.max() < 1e-13
    np.testing.assert_array_equal(mod.K_v0(0.2, rtol=1e-13), mod.K_v0(0.2))  # far from the ends: float64
    assert mod.floor_bound(0.2) < 1e-13 < mod.floor_bound(tp[0])
    assert relative_error(mod.evaluate(th, rtol=1e-13)["K_v0"], ref).max() < 1e-13
    # rtol=0: everything through the twin (40 digits), which rounds like the 50-digit reference
    assert relative_error(mod.K_v0(th, rtol=0), ref).max() < 1e-15
    with pytest.raises(ValueError, match="rtol"):
        mod.K_v0(0.2, rtol=-1)


# -- shapes and input policy -------------------------------------------------------------------------
def test_vectorized_shapes(modules):
    mod = modules["generic"]
    th2 = np.array([[0.1, -0.2, 0.3], [0.0, 0.4, -0.1]])
    for q, shape in mod.QUANTITIES.items():
        f = mod.FUNCTIONS[q]
        assert f(0.1).shape == shape
        assert f([0.1, 0.2]).shape == (2,) + shape
        v2 = f(th2)
        assert v2.shape == (2, 3) + shape
        np.testing.assert_array_equal(v2.reshape((6,) + shape), f(th2.ravel()))
        assert f(np.array([])).shape == (0,) + shape
    assert mod.evaluate(th2)["K_u0"].shape == (2, 3, 4, 4)
    big = np.linspace(-0.4, 1.5, 20000)  # several chunks, the last one shorter
    np.testing.assert_array_equal(mod.K_v0(big)[12345], mod.K_v0(big[12345]))
    for q in ("t", "K_u0", "M", "KK"):  # evaluate() shares intermediates but computes the same
        np.testing.assert_allclose(mod.evaluate(th2)[q], mod.FUNCTIONS[q](th2), rtol=1e-14, atol=1e-14)
    assert mod.evaluate_mp([0.1], dps=20)["u"].shape == (1, 3)


def test_outside_and_bad_input(modules):
    mod = modules["miura"]
    lo, hi = mod.INTERVAL  # -pi/6, 5 pi/6
    with pytest.raises(IntervalError, match="outside the mechanism interval") as info:
        mod.K_u0([0.1, 3.0])
    assert isinstance(info.value, ValueError) and info.value.theta == 3.0
    for end in (lo, hi):  # the open interval: the floats nearest to its ends lie outside
        with pytest.raises(IntervalError):
            mod.t(end)
    # -np.pi/6 (NumPy's pi rounded down, then divided) is 6e-17 above -pi/6: inside, decided exactly
    assert -np.pi / 6 > lo and np.isfinite(mod.t(-np.pi / 6)).all()
    out = mod.K_u0([0.1, 3.0, -1.0], outside="nan")
    assert np.isnan(out[1]).all() and np.isnan(out[2]).all() and np.isfinite(out[0]).all()
    np.testing.assert_array_equal(out[0], mod.K_u0(0.1))
    assert np.isfinite(mod.t(np.nextafter(lo, 1))).all()  # the first float inside
    for bad in (np.nan, np.inf, [0.1, -np.inf]):
        with pytest.raises(ValueError, match="finite"):
            mod.K_u0(bad)
    for bad in (1j, "abc", [0.1, "x"]):
        with pytest.raises(ValueError):
            mod.K_u0(bad)
    with pytest.raises(ValueError, match="outside must be"):
        mod.K_u0(0.1, outside="clip")
    # the twin follows the same policy
    with pytest.raises(IntervalError):
        mod.K_u0_mp(3.0, dps=20)
    assert all(mpmath.isnan(x) for x in mod.K_u0_mp([3.0], dps=20, outside="nan").ravel())
    with pytest.raises(ValueError, match="finite"):
        mod.K_u0_mp(float("nan"))
    with pytest.raises(ValueError, match="dps"):
        mod.K_u0_mp(0.1, dps=0)
    # inside by less than 1e-16 at 40 digits: the twin decides with the exact ends
    with mpmath.workdps(40):
        just_inside = str(mpmath.mpf(mod.INTERVAL_DIGITS[1]) - mpmath.mpf("1e-30"))
    assert mod.u_mp(just_inside, dps=40).shape == (3,)


# -- build integration ----------------------------------------------------------------------------------
def test_committed_modules_are_up_to_date(capsys):
    """`origami-sym generate --check` on the repository's generated/ passes."""
    assert codegen_main(["--check"]) == 0
    out = capsys.readouterr().out
    for slug in SLUGS:
        assert f"ok    {GENERATED / (slug + '.py')}" in out


def test_check_reports_stale_and_missing(tmp_path, capsys):
    src = (GENERATED / "miura.py").read_text()
    (tmp_path / "miura.py").write_text(src.replace("_CHUNK = 8192", "_CHUNK = 1024"))
    assert codegen_main(["miura", "--check", "-o", str(tmp_path)]) == 1
    out = capsys.readouterr().out
    assert "-_CHUNK = 1024" in out and "+_CHUNK = 8192" in out and "STALE" in out
    assert codegen_main(["eggbox", "--check", "-o", str(tmp_path)]) == 1  # missing file
    assert "missing" in capsys.readouterr().out
    # a user module records its design in the header; --check without DESIGN regenerates it
    assert codegen_main(["vectors(t1=[1, -1/2, 0], t2=[1/3, 1, 1/2], t3=[-1, -1/2, 0], t4=[0, -1, 1/2])",
                         "--name", "mine", "-q", "u", "nu", "-o", str(tmp_path)]) == 0
    hdr = generator.read_header(tmp_path / "mine.py")
    assert hdr["quantities"] == "u nu" and hdr["slug"] == "mine"
    capsys.readouterr()
    (tmp_path / "miura.py").write_text(src)
    for slug in ("eggbox", "generic"):
        (tmp_path / f"{slug}.py").write_text((GENERATED / f"{slug}.py").read_text())
    assert codegen_main(["--check", "-o", str(tmp_path)]) == 0
    assert "ok    " + str(tmp_path / "mine.py") in capsys.readouterr().out


def test_header_and_hash():
    text = (GENERATED / "generic.py").read_text()
    head = text.split('"""', 1)[0]
    assert f"# generator-version: {generator.GENERATOR_VERSION}" in head
    assert f"# sympy-version: {sp.__version__}" in head
    assert "# input-hash: sha256:" in head
    import re

    assert not re.search(r"\d{4}-\d{2}-\d{2}|\d\d:\d\d:\d\d", text)  # no timestamps
    design = parse_design(generator.BUNDLED["generic"][0])
    a = generator.ModuleSpec("x", generator.BUNDLED["generic"][0], ("t", "K_u0"))
    b = generator.ModuleSpec("x", generator.BUNDLED["generic"][0], ("t",))
    assert generator.input_hash(a, design) != generator.input_hash(b, design)
    assert generator.input_hash(a, design) == generator.input_hash(a, design)


_SNIPPET = """
import sys, hashlib
from origami_sym.codegen import generator
spec = generator.ModuleSpec("probe", generator.BUNDLED["generic"][0], ("t", "dt", "B", "K_u0"))
print(hashlib.sha256(generator.generate(spec).source.encode()).hexdigest())
"""


def test_byte_identical_across_processes_and_hash_seeds():
    spec = generator.ModuleSpec("probe", generator.BUNDLED["generic"][0], ("t", "dt", "B", "K_u0"))
    import hashlib

    here = hashlib.sha256(generator.generate(spec).source.encode()).hexdigest()
    generator.generate(generator.ModuleSpec("other", generator.BUNDLED["miura"][0], ("K_u0",)))
    assert hashlib.sha256(generator.generate(spec).source.encode()).hexdigest() == here  # same process
    for seed in ("0", "4242"):
        env = _env()
        env["PYTHONHASHSEED"] = seed
        out = subprocess.run([sys.executable, "-c", _SNIPPET], env=env, capture_output=True, text=True,
                             check=True, timeout=300)
        assert out.stdout.strip() == here, seed


def test_only_requested_quantities_and_their_dependencies(tmp_path):
    spec = generator.ModuleSpec("lazy", generator.BUNDLED["miura"][0], ("t",))
    gm = generator.generate(spec)
    assert gm.derived == ["mechanism"]
    gm = generator.generate(generator.ModuleSpec("lazy", generator.BUNDLED["miura"][0], ("K_u0",)))
    assert gm.derived == ["mechanism", "b", "K_u0"]  # no B, Gamma, omega_map, KK, ...
    path = generator.write(gm, tmp_path)
    mod = load("lazy", tmp_path)
    assert list(mod.QUANTITIES) == ["K_u0"] and not hasattr(mod, "B") and not hasattr(mod, "t")
    assert relative_error(mod.K_u0([0.2]), load("miura", GENERATED).K_u0([0.2]))[0] < 1e-14
    assert path.stat().st_size < (GENERATED / "miura.py").stat().st_size / 3


_NO_SYMPY = """
import sys, importlib.util
spec = importlib.util.spec_from_file_location("m", sys.argv[1])
m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m)
m.K_u0([0.1, 0.2]); m.K_u0_mp(0.1, dps=20); m.evaluate(0.3)
from origami_sym.codegen import load
load("eggbox").KK(0.2)
print(sorted(k for k in sys.modules if k == "sympy" or k.startswith("sympy.")))
"""


def test_importing_a_generated_module_does_not_import_sympy():
    out = subprocess.run([sys.executable, "-c", _NO_SYMPY, str(GENERATED / "generic.py")], env=_env(),
                         capture_output=True, text=True, check=True, timeout=120)
    assert json.loads(out.stdout.strip().replace("'", '"')) == []


# -- loader, CLI, backend switch -------------------------------------------------------------------
def test_loader(tmp_path, monkeypatch):
    with pytest.raises(FileNotFoundError, match="origami-sym generate"):
        load("no_such_design")
    with pytest.raises(ValueError):
        load("../miura")
    (tmp_path / "miura.py").write_text((GENERATED / "miura.py").read_text())
    monkeypatch.setenv("ORIGAMI_SYM_GENERATED", str(tmp_path))
    from origami_sym.codegen import find

    assert find("miura") == tmp_path / "miura.py"
    assert load("miura") is load("miura")


def test_cli_errors(tmp_path, capsys):
    assert codegen_main(["miura", "-q", "K_uu", "-o", str(tmp_path)]) == 2
    assert "did you mean K_u0" in capsys.readouterr().err
    assert codegen_main(["miura", "eggbox", "--name", "x", "-o", str(tmp_path)]) == 2
    assert codegen_main(["not_a_design(", "-o", str(tmp_path)]) == 2


def test_backend_switch():
    design = parse_design(generator.BUNDLED["miura"][0])
    g = DerivationGraph(design)
    assert g.backend == "exact" and type(g["mechanism"]).__name__ == "ExactMechanism"
    s = DerivationGraph(design, backend="symbolic")
    assert type(s["mechanism"]).__name__ == "SymbolicMechanism"
    assert s["K_u0"].moduli == g["K_u0"].moduli  # exact SymPy numbers in both backends
    with pytest.raises(ValueError, match="backend"):
        DerivationGraph(design, backend="float")
    with pytest.raises(ValueError, match="cache"):
        DerivationGraph(design, backend="symbolic", cache=True)
    # symbolic elements: SymPy expressions in theta; derivatives by sympy.diff (t' via its closed form)
    m = s["mechanism"]
    assert m.t[1][0].d_dtheta().expr == m.dt[1][0].expr
