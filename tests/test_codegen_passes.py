"""Each code-generation pass on its own (issue 10 item 5), and the completeness of
``generate --check`` (issue 11, Security 3).

Expected values are independent of the passes: exact SymPy identities (sqrt(8) = 2 sqrt(2),
sqrt(2)^2 - 2 = 0), the binary representability of dyadic rationals, and the bytes of the
committed generated modules.
"""

from __future__ import annotations

import pathlib
import shutil

import pytest
import sympy as sp

from origami_sym.codegen.check import check_directory
from origami_sym.codegen.constants import Lifter, double_double, lift_constants, reduce_angle
from origami_sym.codegen.cse import common_subexpressions
from origami_sym.codegen.emit import TEMPLATE
from origami_sym.codegen.header import header_lines, read_header, spec_from_header
from origami_sym.codegen.plan import constant_table, plan_kernel
from origami_sym.codegen.spec import BUNDLED, GeneratedModule, ModuleSpec
from origami_sym.kinematics.symbolic import THETA, HalfSin

GENERATED = pathlib.Path(__file__).resolve().parent.parent / "generated"


# -- pass 1: constants ------------------------------------------------------------------------
def test_lift_names_equal_constants_once_and_drops_exact_zeros():
    lifter = Lifter()
    a = lifter.lift(sp.sqrt(2) * THETA)
    b = lifter.lift(sp.sqrt(8) / 2 * THETA)  # the same constant written differently
    assert a == b and len(lifter.consts) == 1
    zero = sp.Add(sp.sqrt(2) * sp.sqrt(3), -sp.sqrt(6), evaluate=False)  # exactly zero, not evaluated
    assert lifter.const(zero) == 0
    assert lifter.const(sp.Rational(3, 4)) == sp.Rational(3, 4)  # dyadic: exact in binary, stays
    k = lifter.const(sp.Rational(1, 3))
    assert isinstance(k, sp.Symbol)  # not exact in binary: a named 60-digit constant
    assert lifter.const(-sp.sqrt(2)) == -lifter.const(sp.sqrt(2))  # signs stay outside the table
    with pytest.raises(TypeError, match="inexact"):
        lifter.const(sp.Float(0.5) * sp.sqrt(2))


def test_lift_angles_and_their_double_double_split():
    lifter, (lifted,) = lift_constants([[HalfSin(THETA, sp.pi / 3), HalfSin(THETA, 2 * sp.pi / 6)]])
    assert lifted[0] == lifted[1] and len(lifter.angles) == 1
    import mpmath

    with mpmath.workdps(80):
        x = mpmath.mpf(1) / 3
        hi, lo = double_double(x)
        assert abs(mpmath.mpf(hi) + mpmath.mpf(lo) - x) < mpmath.mpf(2) ** -100
        r, k = reduce_angle(7 * mpmath.pi / 2)
        assert k == 2 and abs(r + mpmath.pi / 2) < mpmath.mpf(10) ** -60  # 7 pi/2 = -pi/2 + 2 pi * 2


# -- pass 2: CSE ---------------------------------------------------------------------------------
def _pipeline(exprs):
    lifter, lifted = lift_constants(exprs)
    return lifter, common_subexpressions(lifted, lifter)


def test_cse_splits_theta_free_prelude_and_is_deterministic():
    s = sp.sqrt(THETA + 1)
    exprs = [[s * sp.sqrt(3) + s ** 2, s * sp.sqrt(3) - THETA]]
    _, cse = _pipeline(exprs)
    assert all(cse.dep_theta[sym] for sym, _ in cse.reps if (sym, _) not in cse.prelude)
    assert all(not cse.dep_theta[sym] for sym, _ in cse.prelude)
    # the shared s*sqrt(3) is computed once
    assert len(cse.reps) >= 1 and len(cse.reduced) == 2
    _, again = _pipeline(exprs)
    assert again.reps == cse.reps and again.reduced == cse.reduced


# -- pass 3: plan ---------------------------------------------------------------------------------
class _Q:
    def __init__(self, name, size):
        self.name, self.size, self.shape = name, size, (size,)


def test_plan_gives_each_kernel_only_the_intermediates_it_needs():
    s = sp.sqrt(THETA + 2)
    c = THETA ** 3 + 1
    exprs = [[s * 3 + s ** 3], [c * 5 + c ** 2]]
    lifter, cse = _pipeline(exprs)
    table = constant_table(lifter, cse)
    qs = [_Q("first", 1), _Q("second", 1)]
    first = plan_kernel("_k_first", [0], qs, cse, table)
    both = plan_kernel("_k_all", [0, 1], qs, cse, table)
    assert first.n_intermediates < both.n_intermediates
    assert first.slots == ["o0"] and both.slots == ["o0", "o1"]
    assert "THETA" not in first.k_names


# -- pass 4: emit, and the header ---------------------------------------------------------------------
def test_template_names_every_block_once():
    names = {m.group("named") or m.group("braced") for m in TEMPLATE.pattern.finditer(TEMPLATE.template)
             if m.group("named") or m.group("braced")}
    for block in ("header", "kernels", "functions", "base64", "base_mp", "prelude", "runtime"):
        assert block in names


@pytest.mark.parametrize("payload", ['miura() # """ + str(__import__("os").system("touch PWNED")) + """',
                                     "miura()\nimport os", "miura() '''", "miura() \\ x", "miura()\x00\x1b"])
def test_header_refuses_unsafe_design_text(payload):
    spec = ModuleSpec("evil", "miura()")
    with pytest.raises(ValueError, match="safe single line"):
        header_lines(spec, payload, "0" * 64, sp.__version__, "1" * 64)


def test_header_round_trips_to_the_spec():
    spec = ModuleSpec("mine", BUNDLED["generic"][0], ("u", "nu"), "2,0,1")
    lines = header_lines(spec, spec.design, "0" * 64, sp.__version__, "1" * 64)
    path = pathlib.Path(__file__).parent / "_header_probe.tmp"
    try:
        path.write_text("\n".join(lines) + "\n")
        assert spec_from_header(read_header(path)) == spec
    finally:
        path.unlink()


# -- generate --check: every file accounted for ----------------------------------------------------------
def _committed(spec):
    return GeneratedModule(spec, (GENERATED / f"{spec.slug}.py").read_text(encoding="utf-8"), [])


def test_check_accounts_for_every_file(tmp_path):
    for slug in BUNDLED:
        shutil.copy(GENERATED / f"{slug}.py", tmp_path / f"{slug}.py")
    assert [r.status for r in check_directory(tmp_path, _committed)] == ["ok"] * 3
    # a generated module whose header was stripped cannot hide from the check
    text = (GENERATED / "miura.py").read_text()
    body = "\n".join(line for line in text.splitlines() if not line.startswith("# "))
    (tmp_path / "edited.py").write_text(body)
    (tmp_path / "notes.txt").write_text("x")
    (tmp_path / "x.py").mkdir()
    (tmp_path / "__pycache__").mkdir()
    status = {r.path.name: r.status for r in check_directory(tmp_path, _committed)}
    assert status == {"edited.py": "no-header", "notes.txt": "unexpected", "x.py": "unexpected",
                      "miura.py": "ok", "eggbox.py": "ok", "generic.py": "ok"}
    (tmp_path / "eggbox.py").unlink()
    assert {r.path.name: r.status for r in check_directory(tmp_path, _committed)}["eggbox.py"] == "missing"


def test_check_without_a_directory_says_so(tmp_path):
    with pytest.raises(FileNotFoundError, match="no generated/ directory"):
        check_directory(tmp_path / "nowhere", _committed)


def test_check_ignores_the_recorded_sympy_version_unless_asked(tmp_path):
    for slug in BUNDLED:
        text = (GENERATED / f"{slug}.py").read_text(encoding="utf-8")
        text = text.replace(f"# sympy-version: {sp.__version__}", "# sympy-version: 9.9.9")
        text = text.replace(f"SYMPY_VERSION = {sp.__version__!r}", "SYMPY_VERSION = '9.9.9'")
        (tmp_path / f"{slug}.py").write_text(text, encoding="utf-8")
    assert all(r.ok for r in check_directory(tmp_path, _committed))
    strict = check_directory(tmp_path, _committed, compare_sympy_version=True)
    assert [r.status for r in strict] == ["stale"] * 3 and "9.9.9" in strict[0].diff
