"""Design validation (eq:tangentsConstraints, eq:selfConstraint, eq:bravaisConstraints),
presets and the Bravais-frame helper."""

import pytest
import sympy as sp

from origami_sym.algebra.numbers import to_tower
from origami_sym.algebra.tower import Tower
from origami_sym.designs import eggbox, from_sector_angles, miura, vectors
from origami_sym.designs.design import Design
from origami_sym.designs.frame import to_bravais_frame
from origami_sym.errors import DesignError, InexactDesignError

R = sp.Rational


def exact_zero(expr):
    return to_tower(expr, Tower()).is_zero()


def test_zero_vector_rejected():
    with pytest.raises(DesignError, match="zero vector"):
        vectors([0, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0])


def test_wrong_shape_rejected():
    with pytest.raises(DesignError, match="exactly 3 components"):
        Design.from_vectors([1, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0])


def test_nonfinite_entry_rejected():
    with pytest.raises(DesignError, match="non-finite"):
        Design.from_vectors([sp.oo, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0])


def test_flat_vertex_violates_tangents_constraint():
    # all four creases in the plane: every V_ijk = 0
    with pytest.raises(DesignError) as info:
        vectors([1, 0, 0], [0, 1, 0], [-1, 0, 0], [0, -1, 0])
    assert info.value.condition == "eq:tangentsConstraints"
    assert "t1r . (t2r x t3r) = 0" in str(info.value)
    assert "fold" in info.value.hint


def test_self_intersection_rejected():
    # t1 + t2 = t3 + t4: the triangles conv(0,t1,t2) and conv(0,t3,t4) share the point (t1+t2)/2,
    # while every V_ijk is nonzero (V_123 = V_234 = -1, V_341 = V_412 = 1)
    with pytest.raises(DesignError) as info:
        Design.from_vectors([1, 0, 0], [0, 1, 0], [1, 1, -1], [0, 0, 1])
    assert info.value.condition == "eq:selfConstraint"
    assert "conv(0, t1r, t2r) and conv(0, t3r, t4r) intersect" in str(info.value)


def test_bravais_plane_violation_names_helper():
    with pytest.raises(DesignError) as info:
        vectors([1, 0, R(1, 2)], [0, 1, R(-1, 2)], [-1, 0, R(1, 5)], [0, -1, R(-1, 2)])
    assert info.value.condition == "eq:bravaisConstraints"
    assert "e3 component" in str(info.value)
    assert "to_bravais_frame" in info.value.hint


def test_left_handed_lattice_rejected():
    # the paper Eggbox mirrored in e2: u0 x v0 points along -e3
    e = eggbox()
    mirrored = [[t[0], -t[1], t[2]] for t in e.t_r]
    with pytest.raises(DesignError) as info:
        Design.from_vectors(*mirrored)
    assert info.value.condition == "eq:bravaisConstraints"
    assert "right-handed" in str(info.value) and info.value.value == -2


def test_auto_frame_places_vertex():
    # the paper Eggbox, rotated out of its frame, is put back by frame="auto"
    e = eggbox()
    c, s = R(3, 5), R(4, 5)
    rot = sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]]) * sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    tilted = [list(rot * sp.Matrix(t)) for t in e.t_r]
    with pytest.raises(DesignError):
        vectors(*tilted)
    d = vectors(*tilted, frame="auto")
    u0, v0 = d.u0, d.v0
    assert exact_zero(u0[1]) and exact_zero(u0[2]) and exact_zero(v0[2])
    assert float(u0[0]) > 0 and float(u0[0] * v0[1] - u0[1] * v0[0]) > 0
    # a rotation: all Gram entries preserved exactly
    for i in range(4):
        for j in range(4):
            assert exact_zero(sp.Matrix(d.t_r[i]).dot(sp.Matrix(d.t_r[j])) - e.t_r[i].dot(e.t_r[j]))


def test_to_bravais_frame_of_a_raw_vertex_is_exact():
    ts = ([1, 2, 3], [-2, 1, 1], [-1, -1, 2], [2, -1, 1])
    framed = to_bravais_frame(ts)
    assert exact_zero((framed[0] - framed[2])[2]) and exact_zero((framed[1] - framed[3])[2])
    assert exact_zero((framed[0] - framed[2])[1])


def test_float_design_is_inexact_and_exact_tier_refuses():
    d = vectors([0.7071067811865476, 0, 0.7071067811865476], [0, 0.7071067811865476, -0.7071067811865476],
                [-0.7071067811865476, 0, 0.7071067811865476], [0, -0.7071067811865476, -0.7071067811865476])
    assert not d.exact
    with pytest.raises(InexactDesignError, match="floating-point"):
        d.require_exact()


def test_presets_are_valid_and_exact(paper_miura, paper_eggbox, generic):
    for d in (paper_miura, paper_eggbox, generic):
        assert d.exact
        d.validate()


def test_miura_fold_range():
    with pytest.raises(DesignError, match="fold"):
        miura(fold=0)


def test_eggbox_needs_obtuse_alpha():
    with pytest.raises(DesignError, match=r"alpha in \(pi/2, pi\)"):
        eggbox(alpha=sp.pi / 3)


def test_sector_angle_builder_rejects_impossible_vertex():
    with pytest.raises(DesignError, match="no crease t2"):
        from_sector_angles((sp.pi / 10, sp.pi / 10, sp.pi / 2, sp.pi / 2), (1, 1, 1, 1), sp.pi / 2)


def test_generic_sector_angle_design_is_not_orthogonal():
    d = from_sector_angles((sp.pi / 2, 2 * sp.pi / 5, 2 * sp.pi / 3, 3 * sp.pi / 5), (1, 2, 1, R(3, 2)),
                           sp.pi / 5)
    assert abs(float(sp.N(d.u0.dot(d.v0)))) > 0.1
