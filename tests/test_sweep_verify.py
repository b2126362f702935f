"""The sweep's exact-tier column (``--verify``) against ``origami-sym verify`` run per design.

A small Miura family with one invalid point (alpha = pi/2 rounded to a double: V_234 ~ 1e-16,
eq:tangentsConstraints). The sweep verifies each valid design at the exact rational value of its
float source vertex, framed exactly (``atlas.per_design.exact_source_design``); the reference is
the command line run on that same vertex written out as ``vectors([...], frame='auto')`` with
the rationals as text, in a separate process, without the cache: the verdict counts and the
identities not proved must be equal, and the invalid design's row reason must name the
condition the command line refuses the design with.
"""

from __future__ import annotations

import json
import math
import os
import pathlib
import subprocess
import sys

import pandas as pd
import pytest
import sympy as sp

from origami_sym.atlas import sweep
from origami_sym.designs.parse import parse_design

ROOT = pathlib.Path(__file__).resolve().parent.parent
ALPHAS = (1.8, 2.05, math.pi / 2)


def _cli(*args):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "origami_sym.cli", *args], capture_output=True, text=True,
                          cwd=ROOT, env=env, timeout=600)


def _exact_vertex_text(design_text):
    """The design's float source vertex as exact rationals, in the DESIGN syntax."""
    d = parse_design(design_text)
    src = d.source if d.source is not None else d.t_r
    rows = ["[" + ", ".join(str(sp.Rational(float(x)) if isinstance(x, sp.Float) else x) for x in t) + "]" for t in src]
    return f"vectors({', '.join(rows)}, frame='auto')"


@pytest.mark.slow
def test_verify_column_equals_the_verify_command_per_design(tmp_path):
    r = sweep("miura(l=1, w=1, alpha=A, fold=pi/6)", ["A=" + ",".join(repr(a) for a in ALPHAS)], out=tmp_path / "s",
              workers=0, verify=True, figures=False, progress=False)
    table = r.table
    assert list(table["valid"]) == [True, True, False]
    for _, valid in table.iloc[:2].iterrows():
        # a valid design: the same verdicts as the command line on the same exact vertex
        out = _cli("verify", _exact_vertex_text(valid["design"]), "--json", "--no-cache")
        assert out.returncode == 0, out.stderr[-2000:]
        results = [x for x in json.loads(out.stdout)["results"] if x["status"] != "n/a"]
        assert len(results) > 40 and all(x["tier"] == "exact" for x in results)
        proved = [x["key"] for x in results if x["status"] == "proved"]
        not_proved = [x["key"] for x in results if x["status"] != "proved"]
        expected = f"{len(proved)}/{len(results)} proved" + (f"; not proved: {', '.join(not_proved)}" if not_proved else "")
        assert valid["verify"] == expected and valid["error"] == ""
    invalid = table.iloc[2]
    # the invalid design: no verification, and the reason the command line gives for refusing it
    assert pd.isna(invalid["verify"])
    refused = _cli("verify", invalid["design"])
    assert refused.returncode != 0
    message = refused.stderr.strip().splitlines()[-1]
    condition, what = invalid["reason"].split(": ")[:2]  # "eq:tangentsConstraints", "t2r . (t3r x t4r) = 0"
    assert condition == "eq:tangentsConstraints"
    assert message.startswith(f"error: {condition}: {what}"), (invalid["reason"], message)
