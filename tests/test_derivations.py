"""Every derivation notebook (jupytext percent script in derivations/) runs top to bottom."""

import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "derivations").glob("*.py"))


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_runs(path):
    env = dict(os.environ, PYTHONPATH=str(ROOT), MPLBACKEND="Agg")
    proc = subprocess.run([sys.executable, str(path)], cwd=ROOT, env=env, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]


def test_notebooks_are_percent_scripts():
    assert NOTEBOOKS, "derivations/ must hold at least the Appendix A notebook"
    for path in NOTEBOOKS:
        text = path.read_text()
        assert "format_name: percent" in text and "# %%" in text, path.name
