"""The command line as a hostile or careless user meets it (issue 11, issue 15 "CLI habits").

Every test is named after what it guards. Failures must be exactly one line on stderr with a
documented exit status (origami_sym.cli.common), never a traceback, and outputs must be
validated before any work and never left mixed or half-written.
"""

import json
import math
import os
import subprocess
import sys

import pytest

from origami_sym import api
from origami_sym.cli import build_parser, common, main

MIURA = "miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)"


def run(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def one_line_error(err):
    lines = err.strip().splitlines()
    return len(lines) == 1 and "Traceback" not in err


# -- usage, help, version --------------------------------------------------------------------------
def test_usage_error_is_one_line_with_its_own_exit_status(capsys):
    code, out, err = run(capsys, "eval", MIURA, "--bogus")
    assert code == common.EXIT_USAGE != common.EXIT_INPUT and one_line_error(err) and out == ""
    assert "--bogus" in err and "--help" in err


def test_version_and_python_dash_m():
    from origami_sym import __version__

    for module in ("origami_sym", "origami_sym.cli"):
        res = subprocess.run([sys.executable, "-m", module, "--version"], capture_output=True, text=True)
        assert res.returncode == 0 and res.stdout.strip() == f"origami-sym {__version__}"


def _subparsers(parser):
    import argparse

    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            yield from action.choices.items()


def test_every_option_has_help_and_shows_its_default():
    parser = build_parser()
    for name, sub in _subparsers(parser):
        text = sub.format_help()
        for action in sub._actions:
            if not action.option_strings or action.dest == "help":
                continue
            assert action.help, f"{name} {action.option_strings} has no help"
            if action.default not in (None, False):
                help_text = sub._get_formatter()._get_help_string(action) % {"default": action.default}
                assert "default" in help_text, f"{name} {action.option_strings} hides its default"
        assert "usage" in text


def test_help_documents_exit_statuses():
    text = build_parser().format_help()
    for status in ("0 ", "1 ", "2 ", "3 ", "4 ", "64 ", "70 ", "130"):
        assert f"  {status}" in text


def test_help_does_not_import_sympy():
    """`origami-sym --version` and parsing stay cheap: SymPy is imported only for the work."""
    code = ("import sys; from origami_sym.cli import build_parser; build_parser().parse_args(['interval', 'x']); "
            "print('sympy' in sys.modules)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert res.stdout.strip() == "False"


# -- CLI habits ------------------------------------------------------------------------------------
def test_negative_theta_values_work_as_written(capsys):
    code, out, err = run(capsys, "eval", MIURA, "--theta", "-pi/12", "-0.25", "0.1", "-q", "nu", "--json")
    assert code == 0, err
    theta = json.loads(out)["theta"]
    assert theta == pytest.approx([-math.pi / 12, -0.25, 0.1], abs=1e-15)


def test_repeated_list_options_accumulate(capsys):
    code, out, _ = run(capsys, "eval", MIURA, "-q", "u", "--quantity", "nu", "-t", "0.1", "--theta", "0.2", "--json")
    data = json.loads(out)
    assert code == 0 and "u" in data and "nu" in data and data["theta"] == [0.1, 0.2]


def test_outside_error_names_the_cli_option_not_the_keyword(capsys):
    code, _, err = run(capsys, "eval", MIURA, "--theta", "3", "-q", "nu")
    assert code == 2 and one_line_error(err) and "--outside nan" in err and "outside='nan'" not in err


def test_show_interval_like_eval(capsys):
    code, out, _ = run(capsys, "show", MIURA, "interval")
    assert code == 0 and "theta- = " in out and "-pi/6" in out and "5*pi/6" in out
    code, out, _ = run(capsys, "show", MIURA, "u_sq", "--json")
    assert code == 0 and json.loads(out)["quantity"] == "u_sq"


def test_show_of_a_quantity_without_closed_form_is_one_line(capsys):
    code, _, err = run(capsys, "show", MIURA, "norm_v")
    assert code == 2 and one_line_error(err) and "norm_v" in err


# -- one Hessian parser ----------------------------------------------------------------------------
@pytest.mark.parametrize("text", ["1,2,1", "0,0,-1", "-1,0,0", "1,0", "1,x,1", "nan,0,1"])
def test_one_hessian_validation_for_every_command(capsys, tmp_path, text):
    """eval, soft-mode, recovery and generate all refuse what is not symmetric PSD (generate used to
    accept indefinite Hessians; H11 = 0 > H22 slipped through the old H11 >= 0, det >= 0 test)."""
    for argv in (["eval", MIURA, "-q", "b"], ["soft-mode", MIURA, "--out", str(tmp_path / "m")],
                 ["recovery", MIURA, "--levels", "3"], ["generate", "miura", "-o", str(tmp_path / "g")]):
        code, _, err = run(capsys, *argv, "--bending-hessian", text)
        assert code == 2 and one_line_error(err) and "--bending-hessian" in err, (argv, err)
    assert not (tmp_path / "m").exists() and not (tmp_path / "g").exists()


def test_hessian_parser_keeps_exact_values():
    import sympy as sp

    from origami_sym.designs.hessian import hessian_text, parse_hessian

    values = parse_hessian("2, 1/2, sqrt(2)")
    assert values == (2, sp.Rational(1, 2), sp.sqrt(2)) and hessian_text(values) == "2,1/2,sqrt(2)"
    assert parse_hessian("1,1,1") == (1, 1, 1)  # singular PSD is allowed


# -- soft-mode options and outputs -----------------------------------------------------------------
@pytest.mark.parametrize("argv, words", [
    (["--n", "0", "0"], "at least 3"), (["--n", "1", "1"], "at least 3"), (["--n", "-5", "-5"], "at least 3"),
    (["--n", "30000", "30000"], "at most"), (["--rtol", "nan"], "--rtol"), (["--rtol", "0"], "--rtol"),
    (["--tau0", "1e300"], "--tau0"), (["--kappa0", "inf"], "--kappa0"), (["--theta0", "pi/0"], "--theta0"),
    (["--direction", "0,0"], "--direction"), (["--domain", "parallelogram:1,0,0,1"], "--domain"),
    (["--domain", "disc:0,1,0,1"], "--domain"),
])
def test_soft_mode_bad_options_are_named_before_any_work(capsys, tmp_path, argv, words):
    out = tmp_path / "mode"
    code, stdout, err = run(capsys, "soft-mode", MIURA, "--out", str(out), *argv)
    assert code == 2 and one_line_error(err) and words in err and stdout == ""
    assert not out.exists() and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("where", ["", "file", "file/sub", "/proc/x"])
def test_output_locations_are_refused_before_computing(capsys, tmp_path, monkeypatch, where):
    import origami_sym.surface.presets as output

    def no_work(*args, **kwargs):
        raise AssertionError("computed before checking the output location")

    monkeypatch.setattr(output, "compute_mode", no_work)
    (tmp_path / "file").write_text("keep me")
    path = where if where in ("", "/proc/x") else str(tmp_path / where)
    for argv in (["soft-mode", MIURA, "--out", path], ["recovery", MIURA, "--levels", "3", "--out", path],
                 ["recovery", MIURA, "--levels", "3", "--fold-dir", path]):
        code, _, err = run(capsys, *argv)
        assert code == 2 and one_line_error(err) and ("--out" in err or "--fold-dir" in err), err
    assert (tmp_path / "file").read_text() == "keep me"


def test_unwritable_directory_is_refused(tmp_path, monkeypatch):
    """The probe creates a directory for real (os.access says yes to root); simulate the failure."""
    import tempfile

    from origami_sym.errors import OutputError
    from origami_sym.outputs import check_output_dir

    def denied(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(tempfile, "mkdtemp", denied)
    with pytest.raises(OutputError, match="cannot create files in .*Permission denied"):
        check_output_dir(tmp_path / "new" / "dir")


def test_soft_mode_replaces_only_its_own_files_and_says_so(capsys, tmp_path):
    out = tmp_path / "mode"
    out.mkdir()
    for name in ("mode.png", "checks.json", "notes.txt"):
        (out / name).write_text("old")
    code, stdout, err = run(capsys, "soft-mode", "eggbox()", "--out", str(out), "--n", "9", "9", "--no-figure")
    assert code == 0
    assert (out / "notes.txt").read_text() == "old"  # not ours: untouched
    assert not (out / "mode.png").exists()  # ours, not produced this time: no stale figure beside new data
    assert json.loads((out / "checks.json").read_text())["all_passed"] is True
    assert "replaced checks.json" in err and "removed stale mode.png" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mode"]  # no staging directory left


def test_failed_soft_mode_leaves_the_old_directory_untouched(capsys, tmp_path, monkeypatch):
    import origami_sym.surface.files as files

    out = tmp_path / "mode"
    out.mkdir()
    (out / "checks.json").write_text("old")

    def broken(mode, path):
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr(files, "write_npz", broken)
    code, _, err = run(capsys, "soft-mode", "eggbox()", "--out", str(out), "--n", "9", "9")
    assert code == common.EXIT_IO and one_line_error(err) and "No space left" in err
    assert [p.name for p in out.iterdir()] == ["checks.json"] and (out / "checks.json").read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mode"]


def test_failed_soft_mode_into_a_new_directory_leaves_nothing(capsys, tmp_path, monkeypatch):
    import origami_sym.surface.files as files

    def broken(mode, path):
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr(files, "write_npz", broken)
    code, _, _ = run(capsys, "soft-mode", "eggbox()", "--out", str(tmp_path / "new"), "--n", "9", "9")
    assert code == common.EXIT_IO and list(tmp_path.iterdir()) == []


# -- recovery options, memory, partial results -----------------------------------------------------
@pytest.mark.parametrize("argv, words", [
    (["--levels", "3", "3"], "distinct"), (["--alpha-f", "nan"], "--alpha-f"), (["--alpha-s", "inf"], "--alpha-s"),
    (["--auxiliary", "grid", "--grid-n", "0"], "--grid-n"), (["--levels", "60"], "largest level that fits"),
    (["--levels", "1075"], "largest level that fits"), (["--levels", "3", "20"], "--levels 20"),
])
def test_recovery_bad_options_are_refused_up_front(capsys, argv, words):
    code, out, err = run(capsys, "recovery", "eggbox()", *argv)
    assert code == 2 and one_line_error(err) and words in err and out == ""


def test_memory_estimate_uses_the_real_vertex_count():
    """The estimate counts the vertices pattern_in_domain builds (independently: a real level)."""
    from origami_sym.api.modes import BASE_BYTES, BYTES_PER_VERTEX
    from origami_sym.recovery.sequence import pattern_in_domain

    mode = api.soft_mode(api.eggbox(), "bend", n=(21, 21))
    for k in (2, 3, 6, 9):
        pattern, _ = pattern_in_domain(mode, 2.0 ** -k)
        vertices = pattern.shape[0] * pattern.shape[1]
        assert api.estimate_recovery_memory(mode, k) == BASE_BYTES + BYTES_PER_VERTEX * vertices
    big = api.estimate_recovery_memory(mode, 1075)  # exact integers: no float underflow of 2^-1075
    assert big > 10**600


def test_recovery_refuses_levels_beyond_a_memory_limit_and_names_the_largest_that_fits():
    from origami_sym.errors import OptionError

    mode = api.soft_mode(api.eggbox(), "bend", n=(21, 21))
    limit = api.estimate_recovery_memory(mode, 5)
    with pytest.raises(OptionError, match=r"--levels 6: needs about .* the largest level that fits is 5"):
        api.recovery_study(mode, [3, 6], memory=limit)


def test_killed_recovery_keeps_the_completed_levels(capsys, tmp_path, monkeypatch):
    """table.md/table.json are written after each level (issue 15); an interrupted run keeps them
    in the staging directory, names it, and leaves --out itself untouched."""
    import origami_sym.recovery.study as study

    real = study.recover
    calls = []

    def interrupted(mode, ell, **kwargs):
        calls.append(ell)
        if ell < 2.0 ** -3:
            raise KeyboardInterrupt
        return real(mode, ell, **kwargs)

    monkeypatch.setattr(study, "recover", interrupted)
    out = tmp_path / "study"
    code, _, err = run(capsys, "recovery", "eggbox()", "--levels", "3", "4", "--ansatz", "naive", "--out", str(out))
    assert code == common.EXIT_INTERRUPTED and one_line_error(err) and "completed levels are in" in err
    assert not out.exists()
    (partial,) = [p for p in tmp_path.iterdir() if p.name.startswith("study.partial-")]
    assert partial.name in err
    table = json.loads((partial / "table.json").read_text())
    assert [r["level"] for r in table["levels"]] == [3] and "2^-3" in (partial / "table.md").read_text()


def test_recovery_out_is_complete_and_valid_json(capsys, tmp_path):
    out = tmp_path / "study"
    code, stdout, _ = run(capsys, "recovery", "eggbox()", "--levels", "3", "4", "--ansatz", "naive",
                          "--out", str(out), "--json")
    assert code == 0
    printed = json.loads(stdout)
    stored = json.loads((out / "table.json").read_text())
    assert stored["levels"] == printed["levels"] and sorted(p.name for p in out.iterdir()) == \
        ["orders.png", "table.json", "table.md"]


def test_json_never_contains_nan_or_infinity():
    import numpy as np

    from origami_sym.outputs import json_dumps

    text = json_dumps({"a": float("nan"), "b": [1.0, float("inf")], "c": np.array([np.nan, 2.0]),
                       "d": np.float64(-np.inf), "e": {"f": (np.float32(1.5),)}})
    assert json.loads(text) == {"a": None, "b": [1.0, None], "c": [None, 2.0], "d": None, "e": {"f": [1.5]}}
    assert "NaN" not in text and "Infinity" not in text


# -- generate --------------------------------------------------------------------------------------
def test_generate_refuses_long_and_non_identifier_names(capsys, tmp_path):
    for name in ("a" * 300, "1abc", "a-b", "é", "../x"):
        code, _, err = run(capsys, "generate", "miura", "--name", name, "-o", str(tmp_path / "g"))
        assert code == 2 and one_line_error(err) and "--name" in err and len(err) < 300
    assert not (tmp_path / "g").exists()


def test_generate_output_dir_that_is_a_file(capsys, tmp_path):
    (tmp_path / "f").write_text("x")
    code, _, err = run(capsys, "generate", "miura", "-q", "u", "-o", str(tmp_path / "f"))
    assert code == 2 and one_line_error(err) and "existing file" in err


def test_generate_check_with_a_directory_named_like_a_module(capsys, tmp_path):
    (tmp_path / "x.py").mkdir()
    code, out, err = run(capsys, "generate", "--check", "-o", str(tmp_path))
    assert code == 1 and "Traceback" not in err and f"UNEXPECTED {tmp_path / 'x.py'}" in out


def test_generate_check_accounts_for_every_file(capsys, tmp_path):
    """A module with its header stripped is not silently ignored."""
    import pathlib

    root = pathlib.Path(__file__).resolve().parent.parent / "generated"
    for slug in ("miura", "eggbox", "generic"):
        (tmp_path / f"{slug}.py").write_text((root / f"{slug}.py").read_text())
    (tmp_path / "edited.py").write_text("def nu(theta):\n    return 0.0\n")
    code, out, err = run(capsys, "generate", "--check", "-o", str(tmp_path))
    assert code == 1 and f"NO-HEADER {tmp_path / 'edited.py'}" in out


def test_generate_check_outside_a_checkout_says_so(capsys, tmp_path):
    code, out, err = run(capsys, "generate", "--check", "-o", str(tmp_path / "none"))
    assert code == 2 and one_line_error(err) and "no generated/ directory" in err and out == ""


@pytest.mark.parametrize("payload", [
    'miura() # """ + str(__import__("os").system("touch PWNED")) + """',
    "miura() # ''' + str(__import__('os').system('touch PWNED')) + '''",
    'miura(l=1) # \\""" \\\\ \\x00',
    "miura(l=1,\n w=1) # \n\"\"\"\nimport os; os.system('touch PWNED')\n\"\"\"",
    "miura(l=1)\x0b\x1b[2J",
])
def test_generated_modules_never_embed_user_text(capsys, tmp_path, monkeypatch, payload):
    from origami_sym.codegen import load

    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, "generate", payload, "--name", "evil", "-q", "u", "nu", "-o", str(tmp_path / "g"))
    if code != 0:
        assert code == 2 and one_line_error(err)
        return
    source = (tmp_path / "g" / "evil.py").read_text()
    assert "PWNED" not in source and "#" not in source.split("# design: ")[1].split("\n")[0]
    module = load("evil", directory=tmp_path / "g", reload=True)
    assert not (tmp_path / "PWNED").exists()
    assert module.nu(0.1) == pytest.approx(api.evaluate(api.miura(), "nu", 0.1)["nu"], rel=1e-12)


# -- the top-level handler -------------------------------------------------------------------------
@pytest.mark.parametrize("exc, status, words", [
    (MemoryError(), common.EXIT_RESOURCES, "out of memory"),
    (RecursionError(), common.EXIT_RESOURCES, "nested too deeply"),
    (OverflowError("int too large"), common.EXIT_RESOURCES, "OverflowError"),
    (ZeroDivisionError("division by zero"), common.EXIT_RESOURCES, "ZeroDivisionError"),
    (PermissionError(13, "Permission denied", "/x/y"), common.EXIT_IO, "/x/y: Permission denied"),
    (KeyboardInterrupt(), common.EXIT_INTERRUPTED, "interrupted"),
    (RuntimeError("boom\nsecond line\n" + "x" * 5000), common.EXIT_INTERNAL, "internal error: RuntimeError"),
])
def test_every_failure_is_one_line_with_a_documented_status(capsys, monkeypatch, exc, status, words):
    import origami_sym.cli.interval as command

    def fail(args):
        raise exc

    monkeypatch.setattr(command, "run", fail)
    code, out, err = run(capsys, "interval", MIURA)
    assert code == status and one_line_error(err) and words in err and len(err) < 1000


def test_broken_pipe_is_quiet():
    """`origami-sym ... | head -1`: no traceback, no 'Exception ignored' message."""
    code = ("import subprocess, sys\n"
            "p = subprocess.Popen([sys.executable, '-m', 'origami_sym', 'eval', 'miura()', '--theta', "
            + ", ".join(f"'{0.01 * k}'" for k in range(40)) +
            "], stdout=subprocess.PIPE, stderr=subprocess.PIPE)\n"
            "p.stdout.readline(); p.stdout.close(); err = p.stderr.read().decode(); p.wait()\n"
            "print(p.returncode, repr(err))\n")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    status, err = res.stdout.split(" ", 1)
    assert int(status) == common.EXIT_BROKEN_PIPE and err.strip() == "''"


def test_no_module_outside_cli_imports_the_cli():
    """The CLI is the top layer: nothing below imports it (AST, function-local imports included)."""
    import ast
    import pathlib

    package = pathlib.Path(__file__).resolve().parent.parent / "origami_sym"
    offenders = []
    for path in package.rglob("*.py"):
        rel = path.relative_to(package)
        if rel.parts[0] == "cli" or rel.name == "__main__.py":
            continue
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            if any(n == "origami_sym.cli" or n.startswith("origami_sym.cli.") for n in names):
                offenders.append(str(rel))
    assert offenders == []


def test_recovery_reports_progress_per_level_through_the_api():
    rows = []
    result = api.recovery_study(api.eggbox(), [3, 4], ansatz="naive", progress=rows.append)
    assert [r["level"] for r in rows] == [3, 4] and rows == result["levels"]


def test_recovery_progress_is_silent_without_a_terminal(capsys):
    """Under pytest stderr is not a TTY: nothing extra beside the result."""
    code, out, err = run(capsys, "recovery", "eggbox()", "--levels", "3", "--ansatz", "naive")
    assert code == 0 and err == "" and "2^-3" in out


def test_run_json_is_one_object_with_the_scene_results(capsys):
    import numpy as np

    code, out, err = run(capsys, "run", "--json")
    data = json.loads(out)
    assert code == 0 and err == "" and data["agrees_with_paper"] and data["fig9_all_passed"]
    assert len(data["fig9_modes"]) == 6 and {r["ansatz"] for r in data["theorem_2_1"]} == {"corrected", "naive"}
    miura = data["mechanisms"][0]
    theta = np.array(miura["theta"])
    assert np.allclose(miura["norm_u"], np.sqrt(3) * np.cos((theta + np.pi / 6) / 2), rtol=1e-12)  # eq:ExamplesBravParam


def test_failed_run_into_new_nested_directories_leaves_no_empty_parents(tmp_path):
    from origami_sym.outputs import StagedDirectory

    target = tmp_path / "a" / "b" / "out"
    with pytest.raises(RuntimeError), StagedDirectory(target, owned=lambda name: True) as stage:
        (stage.path / "x.txt").write_text("partial")
        raise RuntimeError("failed midway")
    assert list(tmp_path.iterdir()) == []


def test_staged_directory_appears_at_once_when_new(tmp_path):
    from origami_sym.outputs import StagedDirectory

    with StagedDirectory(tmp_path / "new" / "out", owned=lambda name: True) as stage:
        (stage.path / "x.txt").write_text("done")
        assert not (tmp_path / "new" / "out").exists()  # nothing visible until publish
        stage.publish()
    assert (tmp_path / "new" / "out" / "x.txt").read_text() == "done" and stage.summary() == ""
    assert sorted(p.name for p in (tmp_path / "new").iterdir()) == ["out"]
