"""Preset designs: Miura, Eggbox, a generic sector-angle builder, raw vectors.

Crease labels (seen from +e3, counterclockwise around the central vertex)::

            t2
            |
     P2     |     P1          P1 = conv(0, t1, t2, t1+t2)
            |                 P2 = conv(0, t2, t3, t2+t3)
  t3 ------ 0 ------ t1       P3 = conv(0, t3, t4, t3+t4)
            |                 P4 = conv(0, t4, t1, t4+t1)
     P3     |     P4
            |                 u0 = t1 - t3,  v0 = t2 - t4
            t4

theta is the change of the dihedral angle of the t4 crease (Section 2.1):
t3 turns about t4 by theta (eq:getDefCreases) while t1, t4 stay fixed.
"""

from __future__ import annotations

import sympy as sp

from origami_sym.designs.design import Design
from origami_sym.designs.frame import canonical, to_bravais_frame
from origami_sym.errors import DesignError


def _rot_x(angle):
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]])


def vectors(t1, t2, t3, t4, frame="check"):
    """A design from four crease vectors.

    ``frame="check"`` validates eq:bravaisConstraints as given; ``frame="auto"``
    first rotates the vertex with :func:`~origami_sym.designs.frame.to_bravais_frame`.
    """
    ts = tuple(sp.Matrix([sp.sympify(x) for x in t]) for t in (t1, t2, t3, t4))
    if frame == "auto":
        source = Design.from_vectors(*ts, validate=False).t_r  # shape/entry checks first
        return Design.from_vectors(*to_bravais_frame(source), label="vectors", parameters={"frame": frame},
                                   source=source)
    if frame != "check":
        raise DesignError("input", f"frame must be 'check' or 'auto', got {frame!r}")
    return Design.from_vectors(*ts, label="vectors", parameters={"frame": frame})


def from_sector_angles(sector_angles, lengths=(1, 1, 1, 1), fold=sp.pi / 6, branch=1, label="generic"):
    """A vertex from its sector angles, crease lengths and the fold of the t4 crease.

    ``sector_angles = (a12, a23, a34, a41)`` are the angles between consecutive
    creases (Euclidean if they sum to 2 pi). The flat placement has t4 on +e1,
    t1 at angle a41 counterclockwise and t3 at angle a34 clockwise from t4; t3 is
    then turned about t4 by ``fold`` (so theta = -fold is the flat state of a
    Euclidean vertex). t2 is the vector with the required length and angles to
    t1 and t3; of the two mirror solutions ``branch=+1`` takes the one with
    t1r . (t2r x t3r) < 0 and ``branch=-1`` the other. The vertex is finally
    placed in the frame of eq:bravaisConstraints.
    """
    a12, a23, a34, a41 = (sp.sympify(a) for a in sector_angles)
    l1, l2, l3, l4 = (sp.sympify(x) for x in lengths)
    for name, a in zip(("a12", "a23", "a34", "a41"), (a12, a23, a34, a41)):
        if not (0 < float(a) < float(sp.pi)):
            raise DesignError("input", f"sector angle {name} must lie in (0, pi)", value=a)
    for i, x in enumerate((l1, l2, l3, l4), start=1):
        if not float(x) > 0:
            raise DesignError("input", f"crease length l{i} must be positive", value=x)
    if branch not in (1, -1):
        raise DesignError("input", "branch must be +1 or -1", value=branch)
    t4 = sp.Matrix([l4, 0, 0])
    t1 = l1 * sp.Matrix([sp.cos(a41), sp.sin(a41), 0])
    t3 = _rot_x(sp.sympify(fold)) * (l3 * sp.Matrix([sp.cos(a34), -sp.sin(a34), 0]))
    t3 = sp.Matrix([canonical(x) for x in t3])
    # t2 = a t1 + b t3 + c (t1 x t3) with t2.t1, t2.t3, |t2| prescribed
    n = t1.cross(t3)
    g11, g13, g33 = t1.dot(t1), t1.dot(t3), t3.dot(t3)
    rhs1, rhs3 = l1 * l2 * sp.cos(a12), l2 * l3 * sp.cos(a23)
    det = g11 * g33 - g13**2
    a = (rhs1 * g33 - rhs3 * g13) / det
    b = (rhs3 * g11 - rhs1 * g13) / det
    in_plane = a * t1 + b * t3
    c2 = (l2**2 - in_plane.dot(in_plane)) / n.dot(n)
    c2 = canonical(c2)
    if float(sp.N(c2, 30)) < 0:
        raise DesignError(
            "input",
            "no crease t2 has these sector angles a12, a23 with the given fold of t4",
            value=float(sp.N(c2)),
            hint="change the fold or the sector angles (a12 + a23 must exceed the angle between t1 and t3)",
        )
    c = -branch * sp.sqrt(c2)
    t2 = in_plane + c * n
    ts = tuple(sp.Matrix([canonical(x) for x in t]) for t in (t1, t2, t3, t4))
    params = {
        "sector_angles": [str(x) for x in (a12, a23, a34, a41)],
        "lengths": [str(x) for x in (l1, l2, l3, l4)],
        "fold": str(fold),
        "branch": branch,
    }
    return Design.from_vectors(*to_bravais_frame(ts), label=label, parameters=params, source=ts)


def miura(l=1, w=1, alpha=2 * sp.pi / 3, fold=sp.pi / 6):
    """The Miura vertex of Fig. Fig:MiuraEggboxAuxeticity(a-b).

    Sector angles (a12, a23, a34, a41) = (alpha, alpha, pi - alpha, pi - alpha):
    t2 and t4 (length ``l``) form the straight crease line, t1 and t3 (length
    ``w``) the zigzag. The reference state is the flat vertex folded by ``fold``
    at the t4 crease, so theta is the change of the t4 dihedral angle and the
    flat state is theta = -fold. With l = w = 1, alpha = 2 pi/3, fold = pi/6 this
    is the paper's Miura (eq:ExamplesBravParam).
    """
    alpha, fold = sp.sympify(alpha), sp.sympify(fold)
    if not 0 < float(fold) < float(sp.pi):
        raise DesignError("input", "miura fold must lie in (0, pi): fold = 0 is the flat, degenerate state",
                          value=fold)
    design = from_sector_angles((alpha, alpha, sp.pi - alpha, sp.pi - alpha), (w, l, w, l), fold,
                                branch=_MIURA_BRANCH, label="miura")
    return Design(design.t_r, label="miura", source=design.source,
                  parameters={"l": str(l), "w": str(w), "alpha": str(alpha), "fold": str(fold)})


_MIURA_BRANCH = 1


def eggbox(l=1, w=1, alpha=2 * sp.pi / 3, fold=None):
    """The Eggbox vertex of Fig. Fig:MiuraEggboxAuxeticity(d-e): all sector angles alpha.

    t1, t3 have length ``w``; t2, t4 length ``l``. With ``fold=None`` the reference
    is the paper's symmetric state (angle(t1, t3) = angle(t2, t4)): the creases lie
    at azimuths 0, pi/2, pi, 3pi/2 with polar angles psi, pi - psi, psi, pi - psi,
    cos^2 psi = -cos alpha, which needs alpha in (pi/2, pi). Otherwise ``fold`` is
    the fold of the t4 crease as in :func:`from_sector_angles`.
    """
    alpha = sp.sympify(alpha)
    if fold is not None:
        # branch=-1: the other mirror image has t2 = t4 (v0 = 0) at the symmetric fold
        design = from_sector_angles((alpha,) * 4, (w, l, w, l), fold, branch=-1, label="eggbox")
        return Design(design.t_r, label="eggbox", source=design.source,
                      parameters={"l": str(l), "w": str(w), "alpha": str(alpha), "fold": str(fold)})
    if not float(sp.pi) / 2 < float(alpha) < float(sp.pi):
        raise DesignError(
            "input",
            "the symmetric Eggbox reference needs alpha in (pi/2, pi) (vertex angle sum 4 alpha > 2 pi)",
            value=alpha,
            hint="use pi - alpha (the same pattern seen from the neighbouring vertex) or pass fold=...",
        )
    cos_psi = sp.sqrt(-sp.cos(alpha))
    sin_psi = sp.sqrt(1 + sp.cos(alpha))
    l, w = sp.sympify(l), sp.sympify(w)
    ts = (
        w * sp.Matrix([sin_psi, 0, cos_psi]),
        l * sp.Matrix([0, sin_psi, -cos_psi]),
        w * sp.Matrix([-sin_psi, 0, cos_psi]),
        l * sp.Matrix([0, -sin_psi, -cos_psi]),
    )
    ts = tuple(sp.Matrix([canonical(x) for x in t]) for t in ts)
    return Design.from_vectors(*ts, label="eggbox",
                               parameters={"l": str(l), "w": str(w), "alpha": str(alpha), "fold": "symmetric"})
