"""What Origami Simulator and Rabbit Ear rely on in our FOLD files (docs/fold-interop.md; the
node check interop/check.mjs exercises the tools themselves, outside this suite).

Origami Simulator (github amandaghassaei/OrigamiSimulator, js/importer.js, js/pattern.js,
js/model.js, index.html) reads only the top level: it needs vertices_coords, edges_vertices,
edges_assignment, faces_vertices (and takes edges_foldAngle as the targets when present), keys
its line buffers by U V M B F C, makes an angular spring for each M / V / F edge from the two
faces it finds on it (face 1 being the one that runs along the edge from its first vertex to its
second) and reads dihedral angles as atan2((n1 x d) . n2, n1 . n2) with n = (b - a) x (c - a).
Rabbit Ear 0.9.32 names B M V F U and folds a crease pattern about each edge by its foldAngle."""

import json

import numpy as np
import pytest

from origami_sym.barhinge.pattern import mechanism_deformation, pattern_for
from origami_sym.kinematics.numeric import NumericMechanism
from origami_sym.recovery.study import _write_fold

SIMULATOR_KEYS = ("vertices_coords", "edges_vertices", "edges_assignment", "faces_vertices", "edges_foldAngle")


def _files(tmp_path, design):
    pattern = pattern_for(design, ell=0.25, M=3, N=2)
    x = pattern.reference()
    y = mechanism_deformation(pattern, NumericMechanism(design).state(0.3))
    y = y + 0.01 * pattern.ell * np.random.default_rng(11).normal(size=y.shape)
    _write_fold(tmp_path, 3, {"pattern": pattern, "x": x, "y": y}, design.label)
    return {p.name: json.loads(p.read_text()) for p in sorted(tmp_path.iterdir())}


def simulator_creases(fold):
    """js/pattern.js getFacesAndVerticesForEdges: (face1, face2, edge) for every M / V / F edge,
    face1 the face in which the edge's second vertex follows its first."""
    out = []
    faces = fold["faces_vertices"]
    for e, ((v1, v2), a) in enumerate(zip(fold["edges_vertices"], fold["edges_assignment"])):
        if a not in "MVF":
            continue
        found = [(f, face) for f, face in enumerate(faces) if v1 in face and v2 in face]
        assert len(found) == 2, f"edge {e} ({a}) has {len(found)} faces; the simulator needs two"
        (f1, _), (f2, second) = found
        step = second.index(v2) - second.index(v1)
        out.append((f2, f1, e) if step in (1, -2) else (f1, f2, e))
    return out


def simulator_theta(coords, fold, creases):
    """index.html normalCalc and thetaCalcShader, in degrees."""
    x = np.asarray(coords, dtype=float)
    faces = np.asarray(fold["faces_vertices"])
    n = np.cross(x[faces[:, 1]] - x[faces[:, 0]], x[faces[:, 2]] - x[faces[:, 0]])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    f1, f2, e = (np.array(c) for c in zip(*creases))
    edges = np.asarray(fold["edges_vertices"])[e]
    d = x[edges[:, 1]] - x[edges[:, 0]]
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return np.degrees(np.arctan2(np.einsum("ij,ij->i", np.cross(n[f1], d), n[f2]), np.einsum("ij,ij->i", n[f1], n[f2])))


@pytest.mark.parametrize("name", ["paper_miura", "paper_eggbox", "generic"])
def test_top_level_is_what_the_tools_read(tmp_path, request, name):
    for file, fold in _files(tmp_path, request.getfixturevalue(name)).items():
        assert all(key in fold for key in SIMULATOR_KEYS), file
        assert all(len(face) == 3 for face in fold["faces_vertices"]), file  # no re-triangulation by the tools
        assert set(fold["edges_assignment"]) <= set("BMVFU"), file  # the simulator's and Rabbit Ear's names
        assert len(fold["vertices_coords"]) <= 65536, file  # the simulator's 16-bit index buffers


@pytest.mark.parametrize("name", ["paper_miura", "paper_eggbox", "generic"])
def test_simulator_reads_our_dihedral_angles(tmp_path, request, name):
    """In 3D states the simulator's angle of every M / V / F edge is our foldAngle (+ bendAngle on
    the panel diagonals), so at 100 % fold its M / V targets are the state's own angles."""
    for file, fold in _files(tmp_path, request.getfixturevalue(name)).items():
        if len(fold["vertices_coords"][0]) != 3:
            continue
        creases = simulator_creases(fold)
        e = np.array([c[2] for c in creases])
        ours = np.array(fold["edges_foldAngle"])[e] + np.array(fold["edges_origamisym:bendAngle"])[e]
        assert np.allclose(simulator_theta(fold["vertices_coords"], fold, creases), ours, rtol=0, atol=1e-9), file


def test_simulator_folds_the_crease_pattern_to_the_reference(tmp_path, paper_miura):
    """The simulator lays a 2D sheet out as (x, 0, y); on the sheet's plane that is the rotation
    (x, y, z) -> (x, -z, y), so the state its targets describe is our reference so rotated: its
    angles there are the crease pattern's targets (and zero on the flat panel diagonals)."""
    files = _files(tmp_path, paper_miura)
    cp, reference = files["crease_pattern_3.fold"], files["reference_3.fold"]
    creases = simulator_creases(cp)
    x = np.array(reference["vertices_coords"])
    rotated = np.stack([x[:, 0], -x[:, 2], x[:, 1]], axis=1)
    targets = np.array(cp["edges_foldAngle"])[[c[2] for c in creases]]
    assert np.abs(targets).max() > 10
    assert np.allclose(simulator_theta(rotated, cp, creases), targets, rtol=0, atol=1e-9)
    mirrored = np.stack([x[:, 0], x[:, 2], x[:, 1]], axis=1)  # the sheet's own map applied to 3D: a mirror
    assert np.allclose(simulator_theta(mirrored, cp, creases), -targets, rtol=0, atol=1e-9)
