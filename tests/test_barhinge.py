"""Bar-and-hinge energies (Sec. 2.2) on exact mechanism deformations, and FOLD export."""

import json

import numpy as np
import pytest

from origami_sym.barhinge.energy import BarHingeModel, energies
from origami_sym.barhinge.fold import write_fold
from origami_sym.barhinge.pattern import mechanism_deformation, pattern_for
from origami_sym.kinematics.numeric import NumericMechanism


@pytest.fixture(params=["miura", "eggbox", "generic"])
def setup(request, paper_miura, paper_eggbox, generic):
    design = {"miura": paper_miura, "eggbox": paper_eggbox, "generic": generic}[request.param]
    return design, pattern_for(design, ell=0.25, M=4, N=3), NumericMechanism(design)


def test_reference_has_no_energy(setup):
    design, pattern, _ = setup
    out = energies(pattern, pattern.reference(), BarHingeModel())
    assert out["E_str"] == 0 and out["E_bend"] < 1e-28 and out["E_fold"] == 0


def test_mechanism_is_a_zero_strain_zero_bending_motion(setup):
    """Prop. MechProp: folding every cell to the same theta is rigid; panel strains and bending
    angles vanish (to rounding), and the t4 creases change their fold angle by theta."""
    design, pattern, mech = setup
    theta = 0.2
    y = mechanism_deformation(pattern, mech.state(theta))
    out = energies(pattern, y, BarHingeModel())
    assert np.max(np.abs(out["strain"])) < 1e-14
    assert np.max(np.abs(out["psi"])) < 1e-13
    assert out["E_bend"] < 1e-20 * pattern.ell ** -2
    # t4 crease: vertical edge (2m, 2n-1)->(2m, 2n) between panels P3 and P4 -> gamma at (2m, 2n-1);
    # gamma[i+1, j+1] is the vertex (i, j) (arrays start at i = j = -1; gamma drops i = -1)
    dgamma = out["gamma"] - out["gamma0"]
    change = dgamma[0::2, 0::2]  # vertices i = 0, 2, ..., j = -1, 1, ...
    assert np.allclose(np.abs(change), theta, atol=1e-12)
    assert out["E_fold"] > 0


def test_rigid_motion_invariance(setup):
    design, pattern, mech = setup
    y = mechanism_deformation(pattern, mech.state(-0.1))
    c, s = np.cos(0.7), np.sin(0.7)
    Q = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ np.array([[1, 0, 0], [0, c, s], [0, -s, c]])
    a = energies(pattern, y, BarHingeModel())
    b = energies(pattern, y @ Q.T + np.array([1.0, -2.0, 3.0]), BarHingeModel())
    for key in ("E_str", "E_bend", "E_fold"):
        assert abs(a[key] - b[key]) <= 1e-12 * max(1.0, abs(a[key]))


def test_bent_cell_bending_angle_is_first_order(paper_miura):
    """Lifting one corner by l*delta along the panel normal bends that panel by O(l*delta)."""
    pattern = pattern_for(paper_miura, ell=0.1, M=2, N=2)
    x = pattern.reference()
    for delta in (1e-3, 1e-4):
        y = x.copy()
        normal = np.cross(pattern.t_r[0], pattern.t_r[1])
        y[2, 2] += pattern.ell * delta * normal / np.linalg.norm(normal)  # corner x5 of cell (0, 0)
        psi = energies(pattern, y, BarHingeModel())["psi"]
        assert 0 < np.max(np.abs(psi)) < 3 * delta


def test_bad_inputs(paper_miura):
    pattern = pattern_for(paper_miura, ell=0.5, M=1, N=1)
    with pytest.raises(ValueError, match="non-finite"):
        energies(pattern, np.full(pattern.shape + (3,), np.nan), BarHingeModel())
    with pytest.raises(ValueError, match="alpha_s"):
        BarHingeModel(alpha_s=-2.0)
    with pytest.raises(ValueError, match="cell size"):
        pattern_for(paper_miura, ell=0.0, M=1, N=1)


def test_fold_export_structure(tmp_path, paper_miura):
    pattern = pattern_for(paper_miura, ell=0.5, M=2, N=2)
    mech = NumericMechanism(paper_miura)
    ref, deformed = pattern.reference(), mechanism_deformation(pattern, mech.state(0.4))
    write_fold(tmp_path / "reference_0.fold", pattern, ref)
    write_fold(tmp_path / "deformed_0.fold", pattern, deformed)
    a = json.loads((tmp_path / "reference_0.fold").read_text())
    b = json.loads((tmp_path / "deformed_0.fold").read_text())
    for doc in (a, b):
        assert doc["file_spec"] == 1.2
        nv = len(doc["vertices_coords"])
        assert all(len(v) == 3 for v in doc["vertices_coords"])
        assert all(len(f) == 3 and all(0 <= k < nv for k in f) for f in doc["faces_vertices"])
        assert len(doc["edges_vertices"]) == len(doc["edges_assignment"]) == len(doc["edges_foldAngle"])
        assert set(doc["edges_assignment"]) <= {"M", "V", "B", "F"}
        # Euler characteristic of a disk: V - E + F = 1
        assert nv - len(doc["edges_vertices"]) + len(doc["faces_vertices"]) == 1
    assert a["edges_vertices"] == b["edges_vertices"] and a["faces_vertices"] == b["faces_vertices"]
    # reference faces are counterclockwise seen from +e3
    coords = np.array(a["vertices_coords"])
    for f in a["faces_vertices"]:
        p, q, r = coords[f]
        assert np.cross(q - p, r - p)[2] > 0
    # diagonals stay flat in the rigid mechanism; panel creases carry the folds
    angles = np.array(b["edges_foldAngle"])
    kinds = np.array(b["edges_assignment"])
    assert np.max(np.abs(angles[kinds == "F"])) < 1e-9
    assert set(kinds[np.abs(angles) > 1]) <= {"M", "V"} and {"M", "V"} <= set(kinds)


def test_uniform_fields_reproduce_the_mechanism(paper_eggbox):
    """Constant theta, R = I, kappa = 0, y_eff = A_eff x: the construction is exactly the rigid
    mechanism deformation (all gaps vanish, eq:theGapsDef)."""
    from origami_sym.recovery.construct import CellFields, assemble, cell_centres, cellwise_points, gaps

    pattern = pattern_for(paper_eggbox, ell=0.2, M=3, N=4)
    mech = NumericMechanism(paper_eggbox)
    theta = 0.3
    st = mech.state(theta)
    xbar = cell_centres(pattern)
    M, N = pattern.M, pattern.N
    fields = CellFields(theta=np.full((M, N), theta), R=np.broadcast_to(np.eye(3), (M, N, 3, 3)),
                        y=np.einsum("ij,mnj->mni", st.A_eff, xbar), kappa=np.zeros((M, N, 4)))
    pts = cellwise_points(pattern, mech, fields)
    assert max(np.max(np.abs(g)) for g in gaps(pattern, pts).values()) < 1e-14
    y = assemble(pattern, pts)
    expected = mechanism_deformation(pattern, st)
    assert np.allclose(y, expected, atol=1e-14)


def test_fields_outside_interval_rejected(paper_miura):
    from origami_sym.recovery.construct import CellFields

    f = CellFields(theta=np.array([[0.1, 3.0]]), R=np.zeros((1, 2, 3, 3)), y=np.zeros((1, 2, 3)),
                   kappa=np.zeros((1, 2, 4)))
    with pytest.raises(ValueError, match="leaves the mechanism interval"):
        f.check((-0.5236, 2.618))
    f.theta[0, 1] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        f.check()
