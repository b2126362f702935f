"""FOLD import for the bar-and-hinge model (issue 12 item 4): round trips give the same pattern,
coordinates and energies (energy.py); files as other tools save them (quadrilaterals, the other
diagonal, any vertex order, no origami-sym metadata) are indexed as in Fig:oridom; bad files
give one-line FoldErrors."""

import json

import numpy as np
import pytest

from origami_sym.barhinge.energy import BarHingeModel, energies
from origami_sym.barhinge.fold import fold_document, fold_frames_document, pattern_from_fold, read_fold, write_fold
from origami_sym.barhinge.pattern import mechanism_deformation, pattern_for
from origami_sym.errors import FoldError
from origami_sym.kinematics.numeric import NumericMechanism

KEYS = ("E_str", "E_bend", "E_fold")


def _setup(design, ell=0.25, M=3, N=2):
    pattern = pattern_for(design, ell=ell, M=M, N=N)
    y = mechanism_deformation(pattern, NumericMechanism(design).state(-0.2))
    y = y + 0.01 * ell * np.random.default_rng(3).normal(size=y.shape)
    return pattern, y


def _foreign(doc):
    """The document without any origami-sym custom property (as another tool would save it)."""
    out = {k: v for k, v in doc.items() if "origamisym" not in k}
    if "file_frames" in out:
        out["file_frames"] = [{k: v for k, v in f.items() if "origamisym" not in k} for f in out["file_frames"]]
    return out


def _quads(doc):
    """Quadrilateral faces (i,j), (i+1,j), (i+1,j+1), (i,j+1) from the exporter's triangle pairs."""
    tri = np.array(doc["faces_vertices"])
    n = len(tri) // 2
    return np.stack([tri[:n, 0], tri[:n, 1], tri[n:, 1], tri[:n, 2]], axis=1)


def test_round_trip_same_pattern_coordinates_energies(tmp_path, any_design):
    pattern, y = _setup(any_design)
    model = BarHingeModel(alpha_s=-3.5, alpha_f=0.5,
                          bending_hessians=np.stack([np.diag([1.0, 2.0]), np.eye(2), [[2, 0.5], [0.5, 1]], np.eye(2)]))
    clamped = np.zeros(pattern.shape, dtype=bool)
    clamped[:2] = True
    write_fold(tmp_path / "s.fold", pattern, y, clamped=clamped, model=model)
    got = read_fold(tmp_path / "s.fold")
    assert (got.pattern.ell, got.pattern.M, got.pattern.N) == (pattern.ell, pattern.M, pattern.N)
    assert np.array_equal(got.pattern.t_r, pattern.t_r)
    assert np.array_equal(got.y, y) and np.array_equal(got.clamped, clamped)
    assert np.array_equal(got.vertex_index, np.arange(y.shape[0] * y.shape[1]).reshape(pattern.shape))
    assert (got.model.alpha_s, got.model.alpha_b, got.model.alpha_f) == (-3.5, -2.0, 0.5)
    assert np.array_equal(got.model.phi_bend.H, model.phi_bend.H)
    a = energies(pattern, y, model, arrays=False)
    b = energies(got.pattern, got.y, got.model, arrays=False)
    assert all(a[k] == b[k] for k in KEYS) and a["E_bend"] > 0 and a["E_str"] > 0


def test_foreign_file_pattern_from_the_reference_frame(any_design):
    """Without origami-sym metadata the pattern is inferred from the reference frame (t_k of cell
    (0, 0) over the given l): the same crease vectors, and energies to rounding."""
    pattern, y = _setup(any_design)
    doc = _foreign(fold_frames_document(pattern, [("reference", pattern.reference()), ("bent", y)],
                                        crease_pattern=False))
    got = pattern_from_fold(doc, frame=1, reference_frame=0, ell=pattern.ell)
    assert np.allclose(got.pattern.t_r, pattern.t_r, rtol=0, atol=1e-15)
    assert np.array_equal(got.y, y) and got.clamped is None and got.model is None
    a = energies(pattern, y, BarHingeModel(), arrays=False)
    b = energies(got.pattern, got.y, BarHingeModel(), arrays=False)
    for k in KEYS:
        assert b[k] == pytest.approx(a[k], rel=1e-9)


@pytest.mark.parametrize("variant", ["quads", "other_diagonal", "shuffled"])
def test_other_tools_layouts_give_the_same_labelling(variant, paper_eggbox):
    pattern, _ = _setup(paper_eggbox, M=2, N=3)
    x = pattern.reference()
    doc = _foreign(fold_document(pattern, x))
    quads = _quads(doc)
    coords = np.array(doc["vertices_coords"])
    if variant == "quads":
        doc = {"vertices_coords": coords.tolist(), "faces_vertices": np.roll(quads, 1, axis=1).tolist()}
    elif variant == "other_diagonal":  # split along (i,j)-(i+1,j+1) instead
        tri = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
        diag = {tuple(sorted(e)) for e in quads[:, [0, 2]].tolist()}
        sides = {tuple(sorted(e)) for f in tri.tolist() for e in zip(f, f[1:] + f[:1])}
        edges = sorted(sides)
        doc = {"vertices_coords": coords.tolist(), "faces_vertices": tri.tolist(), "edges_vertices": [list(e) for e in edges],
               "edges_assignment": ["F" if e in diag else "V" for e in edges]}
    else:  # another vertex order and another face order
        rng = np.random.default_rng(5)
        perm = rng.permutation(len(coords))
        new_id = np.argsort(perm)  # old vertex id -> new id
        doc = {"vertices_coords": coords[perm].tolist(), "faces_vertices": new_id[quads][rng.permutation(len(quads))].tolist()}
    got = pattern_from_fold(doc, ell=pattern.ell)
    assert np.array_equal(got.y, x)
    assert np.allclose(got.pattern.t_r, pattern.t_r, rtol=0, atol=1e-15)


def _bad(doc, match, **kwargs):
    with pytest.raises(FoldError, match=match) as info:
        pattern_from_fold(doc, **kwargs)
    assert "\n" not in str(info.value)


def test_bad_topologies_are_named(paper_miura):
    pattern, y = _setup(paper_miura)
    doc = _foreign(fold_document(pattern, pattern.reference()))
    quads = _quads(doc)
    coords = doc["vertices_coords"]
    _bad({"vertices_coords": coords, "faces_vertices": [[0, 1, 2, 3, 4]]}, "quadrilateral")
    _bad({"vertices_coords": coords, "faces_vertices": [[0, 1, 2], [0, 1, 2, 3]]}, "quadrilateral")
    _bad({"vertices_coords": coords, "faces_vertices": quads[1:].tolist()}, "vertex 0 belongs to no face")
    holed = np.delete(quads, len(quads) // 2 + 2, axis=0)
    _bad({"vertices_coords": coords, "faces_vertices": holed.tolist()}, "grid|4-valent")
    bad_index = quads.copy()
    bad_index[3, 2] = len(coords) + 4
    _bad({"vertices_coords": coords, "faces_vertices": bad_index.tolist()}, r"faces_vertices\[3\].*outside")
    flipped = quads.copy()
    flipped[0] = flipped[0, ::-1]
    _bad({"vertices_coords": coords, "faces_vertices": flipped.tolist()}, "consistently oriented|grid")
    two_flat = dict(doc, edges_assignment=["F" if a != "B" else a for a in doc["edges_assignment"]])
    _bad(two_flat, "flat .'F'. sides")
    _bad({k: v for k, v in doc.items() if k != "edges_assignment"}, "edges_assignment")
    even = pattern_for(paper_miura, ell=0.25, M=3, N=2).reference()[:-1, :-1]  # 6 x 4 vertices
    idx = np.arange(even.shape[0] * even.shape[1]).reshape(even.shape[:2])
    q = np.stack([idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]], axis=-1).reshape(-1, 4)
    _bad({"vertices_coords": even.reshape(-1, 3).tolist(), "faces_vertices": q.tolist()}, "whole cells")


def test_bad_labels_and_geometry_are_named(paper_miura):
    pattern, y = _setup(paper_miura)
    doc = fold_document(pattern, pattern.reference())
    swapped = [list(v) for v in doc["vertices_origamisym:ij"]]
    swapped[0], swapped[5] = swapped[5], swapped[0]
    _bad(dict(doc, **{"vertices_origamisym:ij": swapped}), "is not the panel")
    _bad(dict(doc, **{"vertices_origamisym:ij": doc["vertices_origamisym:ij"][:-1]}), "one \\[i, j\\] per vertex")
    foreign = _foreign(doc)
    moved = [list(v) for v in foreign["vertices_coords"]]
    moved[17][2] += 0.01
    _bad(dict(foreign, vertices_coords=moved), "not a periodic parallelogram pattern", ell=pattern.ell)
    _bad(foreign, "ell must be a positive", ell=-1.0)
    _bad(dict(doc, **{"file_origamisym:pattern": {"ell": 0.25, "M": 7, "N": 2, "t_r": pattern.t_r.tolist()}}),
         "does not fit")
    _bad(dict(doc, **{"file_origamisym:model": {"alpha_s": -1.0, "alpha_b": -2.0, "alpha_f": 1.0,
                                                 "stretching_hessian": np.eye(4).tolist(),
                                                 "bending_hessians": [np.eye(2).tolist()] * 4,
                                                 "fold_hessian": np.eye(2).tolist()}}), "alpha_s")
    _bad(dict(doc, **{"vertices_origamisym:clamped": [2] * len(doc["vertices_coords"])}), "0 or 1")
    _bad(doc, "frame 3 does not exist", frame=3)


def test_bad_types_are_named(paper_miura):
    pattern, _ = _setup(paper_miura)
    doc = fold_document(pattern, pattern.reference())
    coords = doc["vertices_coords"]
    _bad(dict(doc, vertices_coords="many"), "vertices_coords must be an array")
    _bad(dict(doc, vertices_coords=[["0", "1", "2"]] + coords[1:]), "vertices_coords must be an array of arrays")
    _bad(dict(doc, vertices_coords=[[True, 0.0, 0.0]] + coords[1:]), "vertices_coords must be an array of arrays")
    _bad(dict(doc, vertices_coords=[[0.0, 1.0]] + coords[1:]), "mixes")
    _bad(dict(doc, faces_vertices=[[0.5, 1, 2]] + doc["faces_vertices"][1:]), "faces_vertices must be an array of arrays")
    _bad({k: v for k, v in doc.items() if k != "faces_vertices"}, "no faces_vertices")
    _bad(dict(doc, file_frames="x"), "file_frames")


def test_files_are_parsed_as_json_only_and_bounded(tmp_path, paper_miura):
    pattern, y = _setup(paper_miura)
    path = write_fold(tmp_path / "p.fold", pattern, y)
    with pytest.raises(FoldError, match="more than the 1,000 accepted"):
        read_fold(path, max_bytes=1000)
    assert np.array_equal(read_fold(path).y, y)
    for text, match in [('{"vertices_coords": [[NaN, 0, 0]]}', "not JSON"), ("[1, 2]", "JSON object"),
                        ('{"a": 1, "a": 2}', "repeats the key 'a'"), ("{'a': 1}", "not valid JSON"),
                        ("__import__('os')", "not valid JSON"), ("[" * 100000, "not valid JSON|too deeply")]:
        bad = tmp_path / "bad.fold"
        bad.write_text(text)
        with pytest.raises(FoldError, match=match) as info:
            read_fold(bad)
        assert "\n" not in str(info.value)
    (tmp_path / "bin.fold").write_bytes(b"\xff\xfe\x00")
    with pytest.raises(FoldError, match="UTF-8"):
        read_fold(tmp_path / "bin.fold")
    with pytest.raises(FoldError, match="does not exist"):
        read_fold(tmp_path / "nope.fold")
    json.loads(path.read_text())  # the good file is plain JSON
