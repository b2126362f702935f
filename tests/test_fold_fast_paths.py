"""The FOLD writer's fast paths give the bytes of the plain ones (benchmarks/FOLD_WRITE.md).

* the edge angles, taken a block of grid rows at a time, have the bits of the whole-grid
  computation (the formula of fold_grid._signed_angle on the whole grid, written out here);
* the vertex labels joined from column texts, and the one-letter assignments put together as a
  byte table, are the text orjson writes for the same arrays;
* a whole file (several streaming chunks, all frames) is byte for byte ``orjson.dumps`` of
  :func:`fold_frames_document`, the plain dict of Python lists.
"""

from __future__ import annotations

import io

import numpy as np
import orjson
import pytest

from origami_sym.algebra.vec3 import cross, dot
from origami_sym.barhinge import fold_export, fold_grid
from origami_sym.barhinge.fold import fold_frames_document, write_fold_frames
from origami_sym.barhinge.pattern import mechanism_deformation, pattern_for
from origami_sym.kinematics.numeric import NumericMechanism


def whole_grid_angles(topology, y):
    """fold_grid.edge_angles as it was before the blocks: every slot family over the whole grid."""
    def signed(d, n, m):
        return -np.arctan2(dot(d, cross(n, m)) / np.sqrt(dot(d, d)), dot(n, m))

    def part(v, index):
        return [c[index] for c in v]

    Y = np.ascontiguousarray(np.moveaxis(np.asarray(y, dtype=float), -1, 0))
    x00, x10, x01, x11 = Y[:, :-1, :-1], Y[:, 1:, :-1], Y[:, :-1, 1:], Y[:, 1:, 1:]
    t1, t2 = cross(x10 - x00, x01 - x00), cross(x11 - x10, x01 - x10)
    n1, n2 = topology.shape
    slots = np.zeros((n1, n2, 3))
    slots[1:-1, :-1, 0] = signed(Y[:, 1:-1, :-1] - Y[:, 1:-1, 1:], part(t1, np.s_[1:]), part(t2, np.s_[:-1]))
    slots[:-1, 1:, 1] = signed(x01 - x10, t1, t2)
    slots[:-1, 1:-1, 2] = signed(Y[:, 1:, 1:-1] - Y[:, :-1, 1:-1], part(t1, np.s_[:, 1:]), part(t2, np.s_[:, :-1]))
    return np.degrees(slots[topology.mask])


@pytest.mark.parametrize("block", [1, 7, 64, fold_grid._BLOCK_VALUES])
@pytest.mark.parametrize("shape", [(2, 2), (2, 9), (9, 2), (3, 3), (17, 5), (40, 33)])
def test_blocked_edge_angles_have_the_bits_of_the_whole_grid(monkeypatch, shape, block):
    monkeypatch.setattr(fold_grid, "_BLOCK_VALUES", block)  # 1: one panel row per block
    rng = np.random.default_rng(sum(shape) + block)
    y = rng.normal(size=shape + (3,)) * 10.0 ** rng.integers(-3, 4)
    topology = fold_grid.grid_topology(shape)
    got, want = fold_grid.edge_angles(topology, y), whole_grid_angles(topology, y)
    assert got.shape == want.shape == (len(topology.edges),)
    assert np.array_equal(got.view(np.uint64), want.view(np.uint64))


def test_blocked_edge_angles_of_a_folded_pattern(monkeypatch, paper_eggbox):
    pattern = pattern_for(paper_eggbox, ell=2.0**-5, M=70, N=9)  # 141 x 19 vertices
    monkeypatch.setattr(fold_grid, "_BLOCK_VALUES", 10 * pattern.shape[1])  # 15 blocks of 10 panel rows
    y = mechanism_deformation(pattern, NumericMechanism(paper_eggbox).state(0.4))
    topology = fold_grid.grid_topology(pattern.shape)
    angles = fold_grid.edge_angles(topology, y)
    assert np.array_equal(angles.view(np.uint64), whole_grid_angles(topology, y).view(np.uint64))
    assert np.count_nonzero(angles) > len(angles) // 2  # a folded state: most edges turn


@pytest.mark.parametrize("shape", [(2, 2), (2, 13), (13, 2), (5, 7), (130, 11)])
def test_labels_text_is_orjsons(shape):
    labels = fold_export._Mesh(shape, "labels").array()
    assert fold_export._labels_text(shape) == orjson.dumps(labels, option=orjson.OPT_SERIALIZE_NUMPY)


@pytest.mark.parametrize("letters", [["B", "F", "M", "V", "U"], ['"', "a"], ["\\"], ["\u00e4", "b"], ["", "x"],
                                     ["ab", "c"], ["\x07", "z"], ["~", " "]])
def test_assignment_text_is_orjsons_for_any_strings(letters):
    """The byte-table path takes printable ASCII one-letter arrays; anything else (quotes, escapes,
    non-ASCII, empty or longer strings) goes through orjson's list path: the same text either way."""
    block = np.array(letters * 3)
    buffer = io.BytesIO()
    fold_export._stream(buffer, block)
    assert buffer.getvalue() == orjson.dumps(block.tolist())


def test_assignments_are_one_letter_strings(paper_miura):
    pattern = pattern_for(paper_miura, ell=0.25, M=3, N=3)
    y = mechanism_deformation(pattern, NumericMechanism(paper_miura).state(0.3))
    topology = fold_grid.grid_topology(pattern.shape)
    frame = fold_export.folded_frame(topology, y, "t")
    assignment = frame["edges_assignment"]
    assert assignment.dtype == np.dtype("<U1")
    kinds = topology.kinds
    assert set(assignment[kinds == fold_grid.BOUNDARY].tolist()) == {"B"}
    assert set(assignment[kinds == fold_grid.DIAGONAL].tolist()) == {"F"}
    crease = kinds == fold_grid.CREASE
    assert np.array_equal(assignment[crease] == "V", frame["edges_foldAngle"][crease] > 0)
    assert np.array_equal(assignment[crease] == "M", frame["edges_foldAngle"][crease] < 0)


@pytest.mark.parametrize("chunk", [4999, fold_export.CHUNK])
def test_big_file_is_the_plain_document_byte_for_byte(monkeypatch, tmp_path, paper_miura, chunk):
    """All frames (crease pattern, reference, folded) of a pattern with more edges than three
    streaming chunks, from cold (no kept mesh text)."""
    monkeypatch.setattr(fold_export, "CHUNK", chunk)
    pattern = pattern_for(paper_miura, ell=2.0**-6, M=64 if chunk < 10**4 else 128, N=40)
    assert 3 * fold_export.CHUNK < len(fold_grid.grid_topology(pattern.shape).edges)
    states = [("reference", pattern.reference()),
              ("folded", mechanism_deformation(pattern, NumericMechanism(paper_miura).state(0.3)))]
    fold_grid.grid_topology.cache_clear()
    fold_export._mesh_text.cache_clear()
    text = write_fold_frames(tmp_path / "a.fold", pattern, states, warn=False).read_bytes()
    assert text == orjson.dumps(fold_frames_document(pattern, states))
