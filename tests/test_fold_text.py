"""The FOLD text layer (orjson, origami_sym/barhinge/fold_export.py): every double reads back
bit-identical - checked with CPython's own correctly rounded parser (json.loads), not orjson's -
including zeros of both signs, subnormals and the extremes of the double range; NaN and
infinity are refused before anything is written (orjson alone would write null); output is
deterministic and streaming across chunk boundaries does not change the text."""

import io
import json

import numpy as np
import orjson
import pytest

from origami_sym.barhinge import fold_export
from origami_sym.barhinge.energy import BarHingeModel, Quadratic
from origami_sym.barhinge.fold import fold_document, write_crease_pattern, write_fold, write_fold_frames
from origami_sym.barhinge.pattern import Pattern, mechanism_deformation, pattern_for
from origami_sym.errors import FoldError
from origami_sym.kinematics.numeric import NumericMechanism

SPECIAL = [0.0, -0.0, 5e-324, -5e-324, 1e-323, 2.225073858507201e-308, 2.2250738585072014e-308,
           1.7976931348623157e308, -1.7976931348623157e308, 1e-300, 1e300, 1e-7, 1e-5, 1e16, 1e21, 1e22,
           0.1, 1 / 3, 2.0**53, 2.0**53 + 2, 2.0**-1074 * 3, 123456789.125, -2.5e-310, np.nextafter(1.0, 2.0),
           np.nextafter(0.0, 1.0), np.nextafter(1e-300, 0.0)]


def _bits(a):
    return np.asarray(a, dtype=np.float64).view(np.uint64)


def _text(value):
    buffer = io.BytesIO()
    fold_export._stream(buffer, value)
    return buffer.getvalue()


def _doubles(n, seed=3):
    """Random finite doubles over the whole range: uniformly drawn bit patterns (every exponent,
    subnormals included, both signs) plus the special values."""
    bits = np.random.default_rng(seed).integers(0, 2**64, size=n, dtype=np.uint64)
    values = bits.view(np.float64)
    return np.concatenate([np.array(SPECIAL), values[np.isfinite(values)]])


@pytest.mark.parametrize("shape", [(-1,), (-1, 3)])
def test_every_double_reads_back_bit_identical(shape):
    """Longer than one streaming chunk, so the chunk seams are crossed too."""
    values = _doubles(3 * fold_export.CHUNK + 30)
    values = values[: len(values) // 3 * 3].reshape(shape)
    assert len(values) > fold_export.CHUNK
    back = np.array(json.loads(_text(values)))
    assert back.shape == values.shape
    assert np.array_equal(_bits(back), _bits(values))
    assert np.signbit(back.ravel()[1]) and back.ravel()[1] == 0  # -0.0 stays negative


def test_python_floats_and_numpy_rows_are_written_alike():
    """Scalars in nested lists (t_r, Hessians) take orjson's float path, arrays its NumPy path:
    the same text for the same double (so fold_document and the file agree byte for byte)."""
    values = _doubles(2000)
    assert _text(values) == _text(values.tolist())
    assert _text({"a": values[:5]}) == _text({"a": values[:5].tolist()})


def test_integers_and_assignments_text(paper_miura):
    assert _text(np.array([[0, 1], [2**40, -3]], dtype=np.int64)) == b"[[0,1],[1099511627776,-3]]"
    assert _text(np.array([1, 0, 1], dtype=np.int8)) == b"[1,0,1]"
    assert _text(np.array(["B", "F", "M", "V"])) == b'["B","F","M","V"]'
    assert _text({"t": "Fold \u00e4 \"q\""}) == '{"t":"Fold \u00e4 \\"q\\""}'.encode()


def test_written_file_round_trips_every_double_of_the_document(tmp_path, generic):
    """Coordinates with -0.0, subnormal and tiny offsets, t_r and the model's Hessians: every
    double of the file reads back to the same bits."""
    pattern = pattern_for(generic, ell=0.25, M=3, N=2)
    y = mechanism_deformation(pattern, NumericMechanism(generic).state(0.3))
    y[0, :, 2] = -0.0
    y[1, 1, 0] += 5e-324 if y[1, 1, 0] == 0 else y[1, 1, 0] * 2.0**-52
    y[2, 2, 1] = np.nextafter(y[2, 2, 1], np.inf)
    y[3, 3, 2] = 1e-310
    hessian = np.array([[1.0, 1e-300], [1e-300, 2.0**-1074 * 7]])
    model = BarHingeModel(phi_fold=Quadratic(hessian))
    path = write_fold(tmp_path / "a.fold", pattern, y, model=model)
    doc = json.loads(path.read_bytes())
    assert np.array_equal(_bits(doc["vertices_coords"]), _bits(y.reshape(-1, 3)))
    assert np.signbit(np.array(doc["vertices_coords"])[: pattern.shape[1], 2]).all()
    assert np.array_equal(_bits(doc["file_origamisym:pattern"]["t_r"]), _bits(pattern.t_r))
    assert np.array_equal(_bits(doc["file_origamisym:model"]["fold_hessian"]), _bits(hessian))
    expected = fold_document(pattern, y, model=model)
    assert np.array_equal(_bits(doc["edges_foldAngle"]), _bits(expected["edges_foldAngle"]))
    assert np.array_equal(_bits(doc["edges_origamisym:bendAngle"]), _bits(expected["edges_origamisym:bendAngle"]))


def test_same_input_gives_byte_identical_files(tmp_path, paper_miura):
    pattern = pattern_for(paper_miura, ell=0.125, M=6, N=5)
    x = pattern.reference()
    y = mechanism_deformation(pattern, NumericMechanism(paper_miura).state(0.3))
    states = [("reference", x), ("folded", y)]
    a = write_fold_frames(tmp_path / "a.fold", pattern, states).read_bytes()
    b = write_fold_frames(tmp_path / "b.fold", pattern, [(t, v.copy()) for t, v in states]).read_bytes()
    assert a == b


def test_mesh_text_kept_between_files_is_the_right_grid(tmp_path, paper_eggbox):
    """The faces/edges/labels text is formatted once per grid and reused: files of different
    grids written in turn each carry their own mesh."""
    patterns = [pattern_for(paper_eggbox, ell=0.25, M=m, N=n) for m, n in ((2, 3), (3, 2), (2, 3), (4, 4), (2, 3))]
    for k, pattern in enumerate(patterns):
        y = pattern.reference()
        text = write_fold(tmp_path / f"{k}.fold", pattern, y).read_bytes()
        assert text == orjson.dumps(fold_document(pattern, y))
        doc = json.loads(text)
        assert len(doc["vertices_origamisym:ij"]) == len(doc["vertices_coords"]) == y.shape[0] * y.shape[1]
        assert doc["vertices_origamisym:ij"][-1] == [2 * pattern.M - 1, 2 * pattern.N - 1]


def _refused(tmp_path, write, match):
    target = tmp_path / "keep.fold"
    target.write_bytes(b"old")
    with pytest.raises(FoldError, match=match):
        write(target)
    assert target.read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.fold"]  # no temporary file left


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_coordinates_are_refused_before_writing(tmp_path, paper_eggbox, bad):
    pattern = pattern_for(paper_eggbox, ell=0.25, M=2, N=2)
    y = pattern.reference()
    y[2, 1, 1] = bad
    _refused(tmp_path, lambda t: write_fold(t, pattern, y), "non-finite")


def test_non_finite_angles_are_refused_before_writing(tmp_path, paper_eggbox):
    """Finite coordinates so large that the face normals overflow: the angles are NaN, which
    orjson would write as null; the writer names the problem instead."""
    pattern = pattern_for(paper_eggbox, ell=0.25, M=2, N=2)
    _refused(tmp_path, lambda t: write_fold(t, pattern, pattern.reference() * 1e200), "fold angles are not finite")
    flat = pattern.reference()
    flat[1, 1] = flat[1, 2]  # an edge of zero length
    _refused(tmp_path, lambda t: write_fold(t, pattern, flat), "fold angles are not finite")


def test_non_finite_numbers_anywhere_in_the_document_are_refused_by_name(tmp_path, paper_miura):
    pattern = pattern_for(paper_miura, ell=0.25, M=2, N=2)
    model = BarHingeModel(phi_str=Quadratic(np.full((4, 4), np.nan)))
    _refused(tmp_path, lambda t: write_fold(t, pattern, pattern.reference(), model=model),
             r"file_origamisym:model\.stretching_hessian holds a non-finite number")
    broken = Pattern(pattern.ell, pattern.M, pattern.N, np.where(np.eye(4, 3) == 1, np.inf, pattern.t_r))
    _refused(tmp_path, lambda t: write_crease_pattern(t, broken), "crease vectors t_r of the pattern are not finite")
    with pytest.raises(FoldError, match=r"file_frames\.vertices_coords holds a non-finite number"):
        fold_export._check_finite({"file_frames": [{"vertices_coords": np.array([[0.0, np.nan]])}]})
