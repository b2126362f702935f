"""FOLD 1.2 export (origami_sym/barhinge/fold_export.py): spec rules checked by the independent
checker fold_spec.py on every written file, angles against closed forms and against the
bar-and-hinge bending angles of energy.py, the crease pattern of developable designs, frames,
streaming, atomic writes and the Origami Simulator size warning."""

import copy
import json

import numpy as np
import orjson
import pytest

from origami_sym.barhinge.energy import BarHingeModel, bending_angles
from origami_sym.barhinge.fold import (
    ORIGAMI_SIMULATOR_VERTEX_LIMIT,
    check_fold,
    flat_crease_vectors,
    fold_document,
    fold_frames_document,
    write_crease_pattern,
    write_fold,
    write_fold_frames,
)
from origami_sym.barhinge.fold_grid import edge_angles, grid_topology
from origami_sym.barhinge.pattern import Pattern, mechanism_deformation, pattern_for
from origami_sym.errors import FoldError
from origami_sym.kinematics.numeric import NumericMechanism
from origami_sym.recovery.study import _write_fold


def _states(design, ell=0.25, M=3, N=2):
    """Reference, a rigid mechanism state and a perturbed (stretched and bent) state."""
    pattern = pattern_for(design, ell=ell, M=M, N=N)
    x = pattern.reference()
    folded = mechanism_deformation(pattern, NumericMechanism(design).state(0.3))
    bent = folded + 0.02 * ell * np.random.default_rng(7).normal(size=folded.shape)
    return pattern, {"reference": x, "mechanism": folded, "bent": bent}


def _load(path):
    return json.loads(path.read_text())


def test_valley_sign_and_magnitude_closed_form():
    """One unit-square panel, corners (0,0) and (1,1) lifted by h: the two triangles turn about the
    diagonal (1,0)-(0,1), each by atan(h / (1/sqrt 2)), towards their +e3 normals: a valley of
    2 atan(sqrt(2) h) (positive in FOLD)."""
    h = 0.3
    y = np.array([[[0, 0, h], [0, 1, 0]], [[1, 0, 0], [1, 1, h]]], dtype=float)
    topology = grid_topology((2, 2))
    angles = edge_angles(topology, y)
    diagonal = [k for k, e in enumerate(topology.edges.tolist()) if e == [1, 2]]
    assert len(diagonal) == 1
    assert angles[diagonal[0]] == pytest.approx(np.degrees(2 * np.arctan(np.sqrt(2) * h)), rel=1e-13)
    y[0, 0, 2] = y[1, 1, 2] = -h  # the mirror image is a mountain
    assert edge_angles(topology, y)[diagonal[0]] == pytest.approx(-np.degrees(2 * np.arctan(np.sqrt(2) * h)), rel=1e-13)


def test_edge_table_is_sorted_unique_and_euler(any_design):
    pattern, _ = _states(any_design)
    t = grid_topology(pattern.shape)
    keys = t.edges[:, 0] * 10**6 + t.edges[:, 1]
    assert np.all(t.edges[:, 0] < t.edges[:, 1]) and np.all(np.diff(keys) > 0)
    sides = np.sort(np.stack([t.faces, np.roll(t.faces, -1, axis=1)], axis=-1), axis=-1).reshape(-1, 2)
    assert {tuple(e) for e in sides.tolist()} == {tuple(e) for e in t.edges.tolist()}
    nv = pattern.shape[0] * pattern.shape[1]
    assert nv - len(t.edges) + len(t.faces) == 1  # a disk


@pytest.mark.parametrize("state", ["reference", "mechanism", "bent"])
def test_every_document_passes_the_spec_checker(any_design, state):
    pattern, states = _states(any_design)
    doc = fold_document(pattern, states[state], title=state)
    assert check_fold(doc) == []
    assert doc["file_spec"] == 1.2 and doc["file_creator"].startswith("origami-sym")
    assert doc["frame_classes"] == ["foldedForm"]
    assert set(doc["frame_attributes"]) == {"3D", "manifold", "orientable", "noCuts", "noJoins"}
    kinds = np.array(doc["edges_assignment"])
    fold = np.array(doc["edges_foldAngle"])
    assert np.all(fold[kinds == "F"] == 0) and np.all(fold[kinds == "B"] == 0)
    if state == "reference":
        assert set(kinds) == {"B", "F", "M", "V"}


def test_bend_angle_is_minus_psi1_of_the_energy(any_design):
    """edges_origamisym:bendAngle on the diagonal of panel (i, j) is -psi_{i,j,1} (eq:getBendAngles)
    in degrees, psi_1 computed by energy.py's own (blocked, quad-normal) code."""
    pattern, states = _states(any_design)
    y = states["bent"]
    doc = fold_document(pattern, y)
    psi1 = bending_angles(y)[..., 0]
    n2 = pattern.shape[1]
    kinds = np.array(doc["edges_assignment"])
    bend = np.array(doc["edges_origamisym:bendAngle"])
    edges = np.array(doc["edges_vertices"])
    diag = np.flatnonzero(kinds == "F")
    r, c = edges[diag, 0] // n2, edges[diag, 0] % n2 - 1  # the diagonal's smaller end is (r, c + 1)
    assert np.abs(psi1).max() > 1e-3
    assert np.allclose(bend[diag], -np.degrees(psi1[r, c]), rtol=1e-9, atol=1e-11)
    assert np.all(bend[kinds != "F"] == 0)


def test_checker_rejects_broken_documents(paper_miura):
    pattern, states = _states(paper_miura)
    good = fold_document(pattern, states["bent"])
    assert check_fold(good) == []

    def broken(change):
        doc = copy.deepcopy(good)
        change(doc)
        return " | ".join(check_fold(doc))

    crease = good["edges_assignment"].index("V")
    flat = good["edges_assignment"].index("F")
    assert "one entry per edge" in broken(lambda d: d["edges_assignment"].pop())
    assert "out of range" in broken(lambda d: d["faces_vertices"][0].__setitem__(0, 10**6))
    assert "not one of" in broken(lambda d: d["edges_assignment"].__setitem__(crease, "X"))
    assert "does not match assignment" in broken(lambda d: d["edges_foldAngle"].__setitem__(flat, 1.0))
    assert "does not match assignment" in broken(lambda d: d["edges_assignment"].__setitem__(crease, "M"))
    assert "same direction" in broken(lambda d: d["faces_vertices"][0].reverse())
    assert "faces meet at" in broken(lambda d: d["edges_foldAngle"].__setitem__(crease, d["edges_foldAngle"][crease] + 1))
    assert "faces meet at" in broken(lambda d: d["edges_origamisym:bendAngle"].__setitem__(flat, 5.0))
    assert "unknown property" in broken(lambda d: d.__setitem__("edges_foldAngles", []))
    assert "contradict" in broken(lambda d: d["frame_attributes"].append("nonManifold"))
    assert "repeats edge" in broken(lambda d: d["edges_vertices"].__setitem__(1, list(d["edges_vertices"][0])))
    assert "edge neighbours" in broken(lambda d: d.__setitem__("vertices_vertices", [[] for _ in d["vertices_coords"]]))
    assert "exactly the edges with one face" in broken(lambda d: d["edges_assignment"].__setitem__(
        d["edges_assignment"].index("B"), "U"))
    assert "earlier frame" in broken(lambda d: d.__setitem__("file_frames", [{"frame_parent": 5, "frame_inherit": True}]))


def test_checker_accepts_correct_adjacency(paper_eggbox):
    pattern, states = _states(paper_eggbox)
    doc = fold_document(pattern, states["mechanism"])
    nbrs = {}
    for a, b in doc["edges_vertices"]:
        nbrs.setdefault(a, []).append(b)
        nbrs.setdefault(b, []).append(a)
    doc["vertices_vertices"] = [nbrs[v] for v in range(len(doc["vertices_coords"]))]
    doc["vertices_faces"] = [[f for f, face in enumerate(doc["faces_vertices"]) if v in face]
                             for v in range(len(doc["vertices_coords"]))]
    assert check_fold(doc) == []


def test_miura_crease_pattern_is_flat_isometric_with_target_angles(tmp_path, paper_miura):
    """The Miura (sector angles alpha, alpha, pi - alpha, pi - alpha add up to 2 pi) unfolds to a
    flat sheet; every edge keeps its length and the target angles are the reference state's fold
    angles: the t4 creases by exactly fold = pi/6 (theta = -fold is the flat state)."""
    pattern, states = _states(paper_miura, M=3, N=3)
    path = write_crease_pattern(tmp_path / "cp.fold", pattern)
    cp = _load(path)
    assert check_fold(cp) == []
    assert cp["frame_classes"] == ["creasePattern"] and "2D" in cp["frame_attributes"]
    flat = np.array(cp["vertices_coords"])
    assert flat.shape[1] == 2
    ref = fold_document(pattern, states["reference"])
    assert cp["edges_vertices"] == ref["edges_vertices"] and cp["faces_vertices"] == ref["faces_vertices"]
    x = np.array(ref["vertices_coords"])
    e = np.array(cp["edges_vertices"])
    flat3 = np.concatenate([flat, np.zeros((len(flat), 1))], axis=1)
    assert np.allclose(np.linalg.norm(flat3[e[:, 0]] - flat3[e[:, 1]], axis=1),
                       np.linalg.norm(x[e[:, 0]] - x[e[:, 1]], axis=1), rtol=1e-13)
    assert np.allclose(cp["edges_foldAngle"], ref["edges_foldAngle"], rtol=0, atol=1e-12)
    assert cp["edges_assignment"] == ref["edges_assignment"]
    # t4 creases: (i, j) = (2m, 2n-1) -> (2m, 2n), array (r, c) = (2m+1, 2n) -> (2m+1, 2n+1), interior m
    n1, n2 = pattern.shape
    t4 = {(r * n2 + c, r * n2 + c + 1) for r in range(1, n1 - 1, 2) for c in range(0, n2 - 1, 2)}
    angles = [a for (u, v), a in zip(cp["edges_vertices"], cp["edges_foldAngle"]) if (u, v) in t4]
    assert len(angles) == len(t4) > 0
    assert np.allclose(np.abs(angles), 30.0, rtol=0, atol=1e-11)
    # u0 of the sheet lies along +e1
    t_flat = flat_crease_vectors(pattern.t_r)
    assert abs((t_flat[0] - t_flat[2])[1]) < 1e-15 and (t_flat[0] - t_flat[2])[0] > 0


def test_non_developable_designs_have_no_crease_pattern(tmp_path, paper_eggbox, generic):
    for design in (paper_eggbox, generic):
        pattern, states = _states(design)
        assert flat_crease_vectors(pattern.t_r) is None
        assert write_crease_pattern(tmp_path / "cp.fold", pattern) is None
        assert not (tmp_path / "cp.fold").exists()
        doc = fold_frames_document(pattern, [("ref", states["reference"]), ("bent", states["bent"])])
        assert doc["frame_classes"] == ["foldedForm"] and len(doc["file_frames"]) == 1


def test_frames_file_holds_crease_pattern_reference_and_deformed(tmp_path, paper_miura):
    pattern, states = _states(paper_miura)
    path = write_fold_frames(tmp_path / "frames.fold", pattern,
                             [("reference", states["reference"]), ("bent", states["bent"])])
    doc = _load(path)
    assert check_fold(doc) == []
    assert doc["frame_classes"] == ["creasePattern"]
    assert [f["frame_title"] for f in doc["file_frames"]] == ["reference", "bent"]
    for frame, key in zip(doc["file_frames"], ("reference", "bent")):
        assert frame["frame_parent"] == 0 and frame["frame_inherit"] is True
        assert "edges_vertices" not in frame  # inherited: the same mesh and vertex order
        assert np.array_equal(np.array(frame["vertices_coords"]), states[key].reshape(-1, 3))
        single = fold_document(pattern, states[key])
        assert frame["edges_foldAngle"] == single["edges_foldAngle"]
    assert doc["file_classes"] == ["singleModel", "animation"]


def test_streamed_file_is_the_document_byte_for_byte_and_deterministic(tmp_path, generic):
    pattern, states = _states(generic)
    clamped = np.zeros(pattern.shape, dtype=bool)
    clamped[:, 0] = True
    a = write_fold(tmp_path / "a.fold", pattern, states["bent"], clamped=clamped).read_bytes()
    b = write_fold(tmp_path / "b.fold", pattern, states["bent"], clamped=clamped).read_bytes()
    assert a == b
    doc = fold_document(pattern, states["bent"], clamped=clamped)
    assert a == orjson.dumps(doc)
    assert json.loads(a) == doc
    assert doc["vertices_origamisym:clamped"][: pattern.shape[1]] == [1] + [0] * (pattern.shape[1] - 1)
    i, j = pattern.indices()
    assert doc["vertices_origamisym:ij"][:3] == [[-1, -1], [-1, 0], [-1, 1]]
    assert len(doc["vertices_origamisym:ij"]) == i.size and doc["vertices_origamisym:ij"][-1] == [i.max(), j.max()]


def test_bad_output_and_input_leave_nothing_behind(tmp_path, paper_miura):
    pattern, states = _states(paper_miura)
    target = tmp_path / "keep.fold"
    target.write_text("old")
    bad = states["bent"].copy()
    bad[1, 1, 0] = np.nan
    with pytest.raises(FoldError, match="non-finite"):
        write_fold(target, pattern, bad)
    assert target.read_text() == "old" and sorted(p.name for p in tmp_path.iterdir()) == ["keep.fold"]
    with pytest.raises(FoldError, match="shape"):
        write_fold(target, pattern, bad[:-1])
    with pytest.raises(FoldError, match="is a directory"):
        write_fold(tmp_path, pattern, states["bent"])
    with pytest.raises(FoldError, match="does not exist"):
        write_fold(tmp_path / "missing" / "x.fold", pattern, states["bent"])
    with pytest.raises(FoldError, match="clamped"):
        write_fold(target, pattern, states["bent"], clamped=np.full(pattern.shape, 0.5))
    with pytest.raises(FoldError, match="bending density is not quadratic"):
        write_fold(target, pattern, states["bent"], model=BarHingeModel(phi_bend=lambda z, variant=None: 0 * z[..., 0]))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.fold"]


def test_origami_simulator_warning_is_one_line_above_the_16_bit_limit(tmp_path, capsys, paper_eggbox):
    small = pattern_for(paper_eggbox, ell=0.25, M=2, N=2)
    write_fold(tmp_path / "small.fold", small, small.reference())
    assert capsys.readouterr().err == ""
    big = Pattern(2.0**-7, 128, 128, small.t_r)  # 257 x 257 = 66,049 vertices
    assert big.shape[0] * big.shape[1] > ORIGAMI_SIMULATOR_VERTEX_LIMIT
    write_fold(tmp_path / "big.fold", big, big.reference())
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "66,049 vertices" in err and "16-bit" in err and "65,536" in err
    write_fold(tmp_path / "big.fold", big, big.reference(), warn=False)
    assert capsys.readouterr().err == ""


def test_recovery_fold_dir_files_pass_the_checker(tmp_path, paper_miura, paper_eggbox):
    for design in (paper_miura, paper_eggbox):
        pattern, states = _states(design)
        out = tmp_path / design.label
        _write_fold(out, 3, {"pattern": pattern, "x": states["reference"], "y": states["bent"]}, design.label)
        names = sorted(p.name for p in out.iterdir())
        expected = ["deformed_3.fold", "frames_3.fold", "reference_3.fold"]
        assert names == sorted(expected + (["crease_pattern_3.fold"] if design is paper_miura else []))
        for name in names:
            assert check_fold(_load(out / name)) == [], name
        assert _load(out / "reference_3.fold")["edges_vertices"] == _load(out / "deformed_3.fold")["edges_vertices"]
