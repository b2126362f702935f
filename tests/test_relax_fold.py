"""`relax FILE.fold` (issue 12 item 4): a pattern read from FOLD relaxes like the design it came
from, and bad FOLD input is one line."""

from __future__ import annotations

import json

import numpy as np
import pytest

from origami_sym.cli import main
from origami_sym.equilibrium.run import run_relax
from origami_sym.errors import FoldError, SceneError


def test_fold_round_trip_relaxes_to_the_same_energies(tmp_path):
    direct = run_relax("miura()", scene="twist", angle=0.08, levels=[2], cells=(3, 3), out=tmp_path / "out")
    again = run_relax(str(tmp_path / "out" / "reference_2.fold"), scene="twist", angle=0.08)
    a, b = direct["levels"][0], again["levels"][0]
    assert b["ell"] == a["ell"] == 0.25 and b["converged"] and a["converged"]
    for part in ("str", "bend", "fold", "total"):
        assert np.isclose(b["E_final"][part], a["E_final"][part], rtol=1e-9, atol=1e-14), part
    assert np.isclose(b["nu_reference"], a["nu_reference"], rtol=1e-12)
    # the relaxed file written by the first run is itself a valid FOLD pattern of the same grid
    doc = json.loads((tmp_path / "out" / "relaxed_2.fold").read_text())
    assert len(doc["vertices_coords"]) == 7 * 7 and sum(doc["vertices_origamisym:clamped"]) > 0


def test_fold_input_refuses_the_recovery_scene_and_bad_files(tmp_path, capsys):
    run_relax("miura()", scene="bend", angle=0.05, levels=[2], cells=(3, 3), out=tmp_path / "out")
    with pytest.raises(SceneError, match="no soft mode"):
        run_relax(str(tmp_path / "out" / "reference_2.fold"), scene="recovery")
    bad = tmp_path / "bad.fold"
    bad.write_text('{"vertices_coords": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces_vertices": [[0, 1, 2]]}')
    with pytest.raises(FoldError):
        run_relax(str(bad), scene="bend")
    assert main(["relax", str(bad), "--scene", "bend"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and len(err.strip().splitlines()) == 1
