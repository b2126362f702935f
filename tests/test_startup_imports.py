"""What the command line imports (issue 15: `--help` and `eval` import only what they need).

Each case runs in a fresh interpreter and reads ``sys.modules`` afterwards: `origami-sym
--help` needs no NumPy, SymPy, SciPy or Matplotlib; `eval` needs the algebra (SymPy parses the
design) but neither SciPy nor Matplotlib; `soft-mode` draws its figure without pyplot, and
`soft-mode --no-figure` without Matplotlib at all; `soft-mode` imports no SciPy (its DOP853 is
origami_sym.surface.dop853).
"""

from __future__ import annotations

import json
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
HEAVY = ("numpy", "sympy", "scipy", "matplotlib", "mpmath", "flint")


def loaded_after(code: str) -> set:
    probe = (code + "\nimport json, sys\n"
             "print(json.dumps(sorted({m for m in sys.modules if m.split('.')[0] in "
             f"{HEAVY!r} or m == 'matplotlib.pyplot'}})))")
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, cwd=ROOT)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return set(json.loads(proc.stdout.strip().splitlines()[-1]))


def tops(modules: set) -> set:
    return {m.split(".")[0] for m in modules}


@pytest.mark.parametrize("argv", [["--help"], ["--version"], ["soft-mode", "--help"]])
def test_help_imports_no_numeric_or_symbolic_library(argv):
    code = ("import contextlib, io\nfrom origami_sym.cli import main\n"
            f"with contextlib.redirect_stdout(io.StringIO()): main({argv!r})")
    assert tops(loaded_after(code)) == set()


def test_top_level_help_text_still_lists_the_design_syntax():
    code = ("import contextlib, io\nfrom origami_sym.cli import main\nbuf = io.StringIO()\n"
            "with contextlib.redirect_stdout(buf): main(['--help'])\n"
            "assert 'sector_angles(angles=' in buf.getvalue() and 'exit status' in buf.getvalue()")
    assert "sympy" not in tops(loaded_after(code))


def test_eval_imports_neither_scipy_nor_matplotlib():
    code = ("import contextlib, io\nfrom origami_sym.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    assert main(['eval', 'miura()', '--quantity', 'nu', '--theta', '0.3']) == 0")
    loaded = tops(loaded_after(code))
    assert "sympy" in loaded  # the design is parsed exactly: this probe does run the command
    assert not loaded & {"scipy", "matplotlib"}


def test_soft_mode_figure_without_pyplot_and_no_figure_without_matplotlib(tmp_path):
    base = ("import contextlib, io\nfrom origami_sym.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    assert main(['soft-mode', 'eggbox()', '--kind', 'mixed', '--n', '9', '9', '--out', {out!r}{extra}]) == 0")
    with_figure = loaded_after(base.format(out=str(tmp_path / "a"), extra=""))
    assert "matplotlib" in tops(with_figure) and "matplotlib.pyplot" not in with_figure
    assert "scipy" not in tops(with_figure)  # the ODEs are integrated by origami_sym.surface.dop853
    assert (tmp_path / "a" / "mode.png").stat().st_size > 1000
    without = loaded_after(base.format(out=str(tmp_path / "b"), extra=", '--no-figure'"))
    assert "matplotlib" not in tops(without) and (tmp_path / "b" / "checks.json").exists()
