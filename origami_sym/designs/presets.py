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

Two paths build the same geometry. Exact constructible inputs are built in SymPy and
kept in canonical radical form (the exact tier proves identities on them). Any other
input - a float, or an exact number the quadratic tower cannot hold (cos(1/2),
2**(1/3), more square roots than the tower cap) - is built in mpmath at 60 digits and
stored as SymPy Floats: IEEE doubles when an input was a float (the data are no more
precise than that), 50 digits for exact inputs (``Design.numeric_reason`` then says why
the exact tier does not apply). SymPy arithmetic on trees mixing floats or transcendental
constants with radicals swells without bound, so it is never used for them.
"""

from __future__ import annotations

import mpmath
import sympy as sp

from origami_sym.designs.design import Design, mp_value
from origami_sym.designs.frame import canonical, rotate_numeric, to_bravais_frame
from origami_sym.errors import DesignError, InexactDesignError

_NUMERIC_DPS = 60  # working precision of the numeric builders
_EXACT_INPUT_DPS = 50  # stored precision of exact inputs built numerically


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _scaled(c, a):
    return [c * x for x in a]


def _plus(a, b):
    return [x + y for x, y in zip(a, b)]


class _ExactOps:
    """SymPy numbers in canonical radical form (raises InexactDesignError past the tower)."""

    cos, sin, sqrt = staticmethod(sp.cos), staticmethod(sp.sin), staticmethod(sp.sqrt)

    @staticmethod
    def clean(x):
        x = sp.sympify(x)
        if x.has(sp.Float):
            raise InexactDesignError("a float input takes the numeric builder")
        return canonical(x)

    @staticmethod
    def negative(x):
        return float(sp.N(x, 30)) < 0

    @staticmethod
    def finish(vectors):
        ts = tuple(sp.Matrix([canonical(x) for x in t]) for t in vectors)
        return to_bravais_frame(ts), ts


class _NumericOps:
    """mpmath at the working precision; ``finish`` rounds once to SymPy Floats."""

    cos, sin, sqrt = staticmethod(mpmath.cos), staticmethod(mpmath.sin), staticmethod(mpmath.sqrt)

    def __init__(self, float_input):
        self.float_input = float_input

    @staticmethod
    def clean(x):
        return x

    @staticmethod
    def negative(x):
        return x < 0

    def _float(self, x):
        return sp.Float(float(x)) if self.float_input else sp.Float(x, _EXACT_INPUT_DPS)

    def finish(self, vectors):
        framed = rotate_numeric(vectors)
        as_matrix = lambda vs: tuple(sp.Matrix([self._float(x) for x in t]) for t in vs)  # noqa: E731
        return as_matrix(framed), as_matrix(vectors)


def _build(geometry, inputs):
    """Run ``geometry(ops, *values)`` exactly, else numerically; returns (t_r, source, reason)."""
    values = [sp.sympify(x) for x in inputs]
    if not any(v.has(sp.Float) for v in values):
        try:
            t_r, source = geometry(_ExactOps, *values)
            return t_r, source, None
        except InexactDesignError as exc:
            reason = str(exc)
    else:
        reason = None
    with mpmath.workdps(_NUMERIC_DPS):
        numbers = [mp_value(v, _NUMERIC_DPS) for v in values]
        t_r, source = geometry(_NumericOps(reason is None), *numbers)
    return t_r, source, reason


def _numeric_design(t_r, source, reason, **kwargs):
    return Design.from_vectors(*t_r, source=source, numeric_reason=reason, **kwargs)


def _rot_x(ops, angle, vec):
    c, s = ops.cos(angle), ops.sin(angle)
    return [vec[0], c * vec[1] - s * vec[2], s * vec[1] + c * vec[2]]


def vectors(t1, t2, t3, t4, frame="check"):
    """A design from four crease vectors.

    ``frame="check"`` validates eq:bravaisConstraints as given; ``frame="auto"``
    first rotates the vertex with :func:`~origami_sym.designs.frame.to_bravais_frame`.
    """
    ts = tuple(sp.Matrix([sp.sympify(x) for x in t]) for t in (t1, t2, t3, t4))
    if frame == "auto":
        source = Design.from_vectors(*ts, validate=False).t_r  # shape/entry checks first
        try:
            if any(x.has(sp.Float) for t in source for x in t):
                raise InexactDesignError("floats are rotated numerically")
            framed, reason = to_bravais_frame(source), None
        except InexactDesignError as exc:
            exact_input = not any(x.has(sp.Float) for t in source for x in t)
            reason = str(exc) if exact_input else None
            with mpmath.workdps(_NUMERIC_DPS):
                ops = _NumericOps(not exact_input)
                framed = tuple(sp.Matrix([ops._float(x) for x in t])
                               for t in rotate_numeric([[mp_value(x, _NUMERIC_DPS) for x in t] for t in source]))
        return Design.from_vectors(*framed, label="vectors", parameters={"frame": frame}, source=source,
                                   numeric_reason=reason)
    if frame != "check":
        raise DesignError("input", f"frame must be 'check' or 'auto', got {frame!r}")
    return Design.from_vectors(*ts, label="vectors", parameters={"frame": frame})


def _sector_geometry(ops, a12, a23, a34, a41, l1, l2, l3, l4, fold, branch):
    t4 = [l4, 0 * l4, 0 * l4]
    t1 = [l1 * ops.cos(a41), l1 * ops.sin(a41), 0 * l1]
    t3 = _rot_x(ops, fold, [l3 * ops.cos(a34), -l3 * ops.sin(a34), 0 * l3])
    t3 = [ops.clean(x) for x in t3]
    # t2 = a t1 + b t3 + c (t1 x t3) with t2.t1, t2.t3, |t2| prescribed
    n = _cross(t1, t3)
    g11, g13, g33 = _dot(t1, t1), _dot(t1, t3), _dot(t3, t3)
    rhs1, rhs3 = l1 * l2 * ops.cos(a12), l2 * l3 * ops.cos(a23)
    det = g11 * g33 - g13**2
    a = (rhs1 * g33 - rhs3 * g13) / det
    b = (rhs3 * g11 - rhs1 * g13) / det
    in_plane = _plus(_scaled(a, t1), _scaled(b, t3))
    c2 = ops.clean((l2**2 - _dot(in_plane, in_plane)) / _dot(n, n))
    if ops.negative(c2):
        raise DesignError(
            "input",
            "no crease t2 has these sector angles a12, a23 with the given fold of t4",
            value=mpmath.nstr(mp_value(c2) if not isinstance(c2, mpmath.mpf) else c2, 6),
            hint="change the fold or the sector angles (a12 + a23 must exceed the angle between t1 and t3)",
        )
    t2 = _plus(in_plane, _scaled(-branch * ops.sqrt(c2), n))
    return ops.finish((t1, t2, t3, t4))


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
        if not (0 < mp_value(a) < mpmath.pi):
            raise DesignError("input", f"sector angle {name} must lie in (0, pi)", value=a)
    for i, x in enumerate((l1, l2, l3, l4), start=1):
        if not mp_value(x) > 0:
            raise DesignError("input", f"crease length l{i} must be positive", value=x)
    if branch not in (1, -1):
        raise DesignError("input", "branch must be +1 or -1", value=branch)
    t_r, source, reason = _build(lambda ops, *v: _sector_geometry(ops, *v, branch),
                                 (a12, a23, a34, a41, l1, l2, l3, l4, fold))
    params = {
        "sector_angles": [str(x) for x in (a12, a23, a34, a41)],
        "lengths": [str(x) for x in (l1, l2, l3, l4)],
        "fold": str(fold),
        "branch": branch,
    }
    return _numeric_design(t_r, source, reason, label=label, parameters=params)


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
    if not 0 < mp_value(fold) < mpmath.pi:
        raise DesignError("input", "miura fold must lie in (0, pi): fold = 0 is the flat, degenerate state",
                          value=fold)
    design = from_sector_angles((alpha, alpha, sp.pi - alpha, sp.pi - alpha), (w, l, w, l), fold,
                                branch=_MIURA_BRANCH, label="miura")
    return Design(design.t_r, label="miura", source=design.source, numeric_reason=design.numeric_reason,
                  parameters={"l": str(l), "w": str(w), "alpha": str(alpha), "fold": str(fold)})


_MIURA_BRANCH = 1


def _eggbox_geometry(ops, l, w, alpha):
    cos_psi = ops.sqrt(-ops.cos(alpha))
    sin_psi = ops.sqrt(1 + ops.cos(alpha))
    ts = (
        [w * sin_psi, 0 * w, w * cos_psi],
        [0 * l, l * sin_psi, -l * cos_psi],
        [-w * sin_psi, 0 * w, w * cos_psi],
        [0 * l, -l * sin_psi, -l * cos_psi],
    )
    return ops.finish(ts)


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
        return Design(design.t_r, label="eggbox", source=design.source, numeric_reason=design.numeric_reason,
                      parameters={"l": str(l), "w": str(w), "alpha": str(alpha), "fold": str(fold)})
    if not mpmath.pi / 2 < mp_value(alpha) < mpmath.pi:
        raise DesignError(
            "input",
            "the symmetric Eggbox reference needs alpha in (pi/2, pi) (vertex angle sum 4 alpha > 2 pi)",
            value=alpha,
            hint="use pi - alpha (the same pattern seen from the neighbouring vertex) or pass fold=...",
        )
    l, w = sp.sympify(l), sp.sympify(w)
    for name, x in (("l", l), ("w", w)):
        if not mp_value(x) > 0:
            raise DesignError("input", f"eggbox length {name} must be positive", value=x)
    _framed, ts, reason = _build(_eggbox_geometry, (l, w, alpha))
    # the symmetric Eggbox is already in the frame of eq:bravaisConstraints (no rotation)
    return Design.from_vectors(*ts, label="eggbox", numeric_reason=reason,
                               parameters={"l": str(l), "w": str(w), "alpha": str(alpha), "fold": "symmetric"})
