"""A parallelogram origami design: four reference crease vectors t1r..t4r.

Validation follows Section 2.1: eq:tangentsConstraints (no three adjacent
creases coplanar), eq:selfConstraint (no self-intersecting panels) and
eq:bravaisConstraints (u0, v0 in the e1-e2 plane, right-handed). Exact designs
are checked without floating point when their entries are constructible (the
quadratic tower decides every zero test); exact non-constructible entries
(cos(1/2), 2**(1/3)) are decided at 50 digits with a relative threshold. A design
with Float entries is accepted but marked inexact; each such entry is rounded once
to an IEEE double (so it is serialised exactly and never mixes floats with
radicals downstream). All magnitudes are compared relative to the design's own
scale (computed in mpmath: no overflow at 1e300, no false zero at 1e-20).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import mpmath
import sympy as sp

from origami_sym.errors import DesignError, InexactDesignError

TRIPLES = ((1, 2, 3), (2, 3, 4), (3, 4, 1), (4, 1, 2))  # eq:MVPreserve
_FLOAT_REL_TOL = 1e-12
_EXACT_REL_TOL = mpmath.mpf(10) ** (-40)  # non-constructible exact entries, decided at 50 digits
_DPS = 50


def _as_float(x, where):
    """A Float-containing entry as ONE SymPy Float at the precision of its Float atoms.

    A float literal mixed with radicals (0.5*sqrt(3)) becomes one correctly rounded double,
    so no float/radical tree reaches the mechanism; a builder's 50-digit Float stays as is.
    """
    x = sp.sympify(x)
    if x.is_Float:
        value = x
    else:
        prec = max(f._prec for f in x.atoms(sp.Float))
        value = sp.Float(x.evalf(n=mpmath.libmp.prec_to_dps(prec) + 15), precision=prec)
    if not mpmath.isfinite(mpmath.mpf(value._mpf_)) or abs(mpmath.mpf(value._mpf_)) > mpmath.mpf(2) ** 1000:
        raise DesignError("input", f"{where} = {sp.N(x, 6)} is outside the floating-point range",
                          hint="enter it exactly (e.g. 10**300) or rescale the design")
    return value


def mp_value(x, dps=_DPS):
    """An exact or Float SymPy number as mpf at ``dps`` digits (any exponent, no overflow)."""
    x = sp.sympify(x)
    if x.is_Rational:
        with mpmath.workdps(dps):
            return mpmath.mpf(int(x.p)) / int(x.q)
    value = sp.N(x, dps)
    if value.is_Rational:  # N() of an expression that is exactly an integer (e.g. 0.5*0)
        return mp_value(value, dps)
    if not value.is_Float:
        raise DesignError("input", "a design entry is not a real number", value=x)
    with mpmath.workdps(dps):
        return mpmath.mpf(value._mpf_)


def triple(a, b, c):
    """a . (b x c) for SymPy 3-vectors."""
    return sp.Matrix(a).dot(sp.Matrix(b).cross(sp.Matrix(c)))


@dataclass(frozen=True)
class Design:
    """Reference crease vectors ``t_r[0..3]`` = t1r..t4r (SymPy 3x1 matrices).

    Construct with :func:`Design.from_vectors` (validates) or a preset from
    :mod:`origami_sym.designs.presets`.
    """

    t_r: tuple
    label: str = "vectors"
    parameters: dict = field(default_factory=dict, compare=False)
    # The vertex before :func:`~origami_sym.designs.frame.to_bravais_frame` (if it was
    # placed by the helper): same intrinsic geometry, simpler radicals. The exact
    # mechanism starts from it and absorbs the frame rotation into R0.
    source: tuple | None = None
    # Set by the builders when EXACT inputs had to be built numerically (50-digit Floats):
    # why the quadratic tower cannot hold them (e.g. "entry cos(1/2) is not constructible").
    numeric_reason: str | None = field(default=None, compare=False)

    @classmethod
    def from_vectors(cls, t1, t2, t3, t4, label="vectors", parameters=None, validate=True, source=None,
                     numeric_reason=None):
        vecs = []
        for i, t in enumerate((t1, t2, t3, t4), start=1):
            if isinstance(t, str):
                raise DesignError("input", f"t{i}r is a string; parse it first", value=t)
            try:
                m = sp.ImmutableMatrix([sp.sympify(x) for x in t])
            except (TypeError, sp.SympifyError) as exc:
                raise DesignError("input", f"t{i}r must be three real numbers", value=t) from exc
            if m.shape != (3, 1):
                raise DesignError("input", f"t{i}r must have exactly 3 components", value=list(t))
            for x in m:
                if not x.is_number or x.is_real is False or x.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
                    raise DesignError("input", f"t{i}r has a non-real or non-finite entry", value=x)
            if any(x.has(sp.Float) for x in m):
                m = sp.ImmutableMatrix([_as_float(x, f"t{i}r entry") if x.has(sp.Float) else x for x in m])
            vecs.append(m)
        if source is not None:
            source = tuple(sp.ImmutableMatrix([_as_float(x, "source entry") if sp.sympify(x).has(sp.Float)
                                               else sp.sympify(x) for x in t]) for t in source)
        design = cls(tuple(vecs), label=label, parameters=dict(parameters or {}), source=source,
                     numeric_reason=numeric_reason)
        if validate:
            design.validate()
        return design

    # basic properties ---------------------------------------------------------
    @property
    def exact(self) -> bool:
        return not any(x.has(sp.Float) for t in self.t_r for x in t)

    def require_exact(self, what="exact verification"):
        if self.numeric_reason is not None:
            raise InexactDesignError(f"{what} refused: design '{self.label}': {self.numeric_reason}")
        if not self.exact:
            raise InexactDesignError(
                f"{what} refused: design '{self.label}' has floating-point entries "
                f"{[str(x) for t in self.t_r for x in t if x.has(sp.Float)][:3]}; "
                "enter them exactly (integers, fractions like 1/3, sqrt(2), cos(pi/5)) "
                "or use the sampled/numeric tier"
            )

    @property
    def u0(self):
        return self.t_r[0] - self.t_r[2]

    @property
    def v0(self):
        return self.t_r[1] - self.t_r[3]

    @property
    def intrinsic_vectors(self):
        """The vectors to use for rotation-invariant quantities (simplest radicals)."""
        return self.source if self.source is not None else self.t_r

    def V_r(self, ijk):
        i, j, k = ijk
        t = self.intrinsic_vectors
        return triple(t[i - 1], t[j - 1], t[k - 1])

    @cached_property
    def floats(self):
        """The reference vectors as a (4, 3) list of Python floats (inf beyond the double range)."""
        return [[float(sp.N(x, 30)) for x in t] for t in self.t_r]

    @cached_property
    def mp_intrinsic(self):
        """The intrinsic vectors (see :attr:`intrinsic_vectors`) as mpf at 50 digits."""
        return [[mp_value(x) for x in t] for t in self.intrinsic_vectors]

    def exact_strings(self):
        return [[str(x) for x in t] for t in self.t_r]

    # validation -----------------------------------------------------------------
    def _sign(self, expr, scale):
        """-1, 0, +1 of a number built from the entries, ``scale`` its natural size (mpf).

        Exact constructible: decided in the quadratic tower (the sign by
        :func:`~origami_sym.algebra.evaluate.numeric_sign`, relative and adaptive).
        Otherwise relative to ``scale``: 1e-40 at 50 digits for exact entries, 1e-12 for floats.
        """
        expr = sp.sympify(expr)
        if self.exact:
            from origami_sym.algebra.numbers import numeric_sign, to_tower
            from origami_sym.algebra.tower import MAX_CONSTANT_LEVELS, Tower

            try:
                elem = to_tower(expr, Tower(MAX_CONSTANT_LEVELS))
            except InexactDesignError:  # not constructible, or too many roots: 50 digits, relative
                elem = None
            if elem is not None:
                return 0 if elem.is_zero() else numeric_sign(elem)
        tol = _EXACT_REL_TOL if self.exact else _FLOAT_REL_TOL
        value = mp_value(expr)
        if abs(value) <= tol * scale:
            return 0
        return 1 if value > 0 else -1

    def validate(self):
        vecs = self.intrinsic_vectors
        with mpmath.workdps(_DPS):
            norms = [mpmath.sqrt(sum(x * x for x in t)) for t in self.mp_intrinsic]
            for i, n in enumerate(norms, start=1):
                if n == 0 or self._sign(vecs[i - 1].dot(vecs[i - 1]), n * n) == 0:
                    raise DesignError("input", f"t{i}r is the zero vector", hint="every crease needs a length")
            signs = {}
            for ijk in TRIPLES:
                i, j, k = ijk
                sgn = self._sign(self.V_r(ijk), norms[i - 1] * norms[j - 1] * norms[k - 1])
                if sgn == 0:
                    raise DesignError(
                        "eq:tangentsConstraints",
                        f"t{i}r . (t{j}r x t{k}r) = 0: creases t{i}, t{j}, t{k} are coplanar, "
                        "so the cell is flat or degenerate at that vertex",
                        value=0 if self.exact else _short_float(self.V_r(ijk)),
                        hint="fold the reference state partly (choose fold strictly between 0 and pi) "
                        "or use a non-Euclidean vertex",
                    )
                signs[ijk] = sgn
            self._check_self_intersection(norms)
            if self.source is None:  # to_bravais_frame satisfies eq:bravaisConstraints by construction
                self._check_bravais(norms)
        return signs

    def _check_self_intersection(self, norms):
        # a t1 + b t2 + c t3 + d t4 = 0 has the 1-D solution space spanned by
        # n = (V_234, -V_134, V_124, -V_123); triangles conv{0,ti,tj} and
        # conv{0,tk,tl} meet away from 0 iff the relation can be written with
        # nonnegative weights on both sides.
        t1, t2, t3, t4 = self.intrinsic_vectors
        n = [triple(t2, t3, t4), -triple(t1, t3, t4), triple(t1, t2, t4), -triple(t1, t2, t3)]
        left_out = ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2))  # the creases in each triple product
        sg = [self._sign(x, norms[a] * norms[b] * norms[c]) for x, (a, b, c) in zip(n, left_out)]
        for (i, j), (k, l) in (((1, 2), (3, 4)), ((1, 4), (2, 3))):
            si, sj, sk, sl = sg[i - 1], sg[j - 1], sg[k - 1], sg[l - 1]
            if si == sj and sk == sl and si == -sk and si != 0:
                raise DesignError(
                    "eq:selfConstraint",
                    f"panels conv(0, t{i}r, t{j}r) and conv(0, t{k}r, t{l}r) intersect away from the vertex "
                    f"(a t{i} + b t{j} = c t{k} + d t{l} with a, b, c, d > 0)",
                    value=[_short_float(x) for x in n],
                    hint="reorder the creases counterclockwise around the vertex or reduce the sector angles",
                )

    def _check_bravais(self, norms):
        u0, v0 = self.u0, self.v0
        size_u = norms[0] + norms[2]
        size_v = norms[1] + norms[3]
        for name, vec, size in (("u0 = t1r - t3r", u0, size_u), ("v0 = t2r - t4r", v0, size_v)):
            if self._sign(vec[2], size) != 0:
                raise DesignError(
                    "eq:bravaisConstraints",
                    f"{name} must lie in the e1-e2 plane but its e3 component is nonzero",
                    value=vec[2] if self.exact else _short_float(vec[2]),
                    hint="place the vertex with origami_sym.designs.frame.to_bravais_frame "
                    "(or pass frame='auto' / use a preset)",
                )
        area = u0[0] * v0[1] - u0[1] * v0[0]
        sgn = self._sign(area, size_u * size_v)
        if sgn <= 0:
            raise DesignError(
                "eq:bravaisConstraints",
                "e3 . (u0 x v0) must be > 0 (right-handed lattice)" if sgn < 0 else "u0 and v0 are parallel",
                value=area if self.exact else _short_float(area),
                hint="list the creases counterclockwise seen from +e3, or use to_bravais_frame",
            )

    def __str__(self):
        rows = ", ".join(f"t{i + 1}r={list(t)}" for i, t in enumerate(self.t_r))
        return f"{self.label}: {rows}"


def _short_float(x):
    """A value for an error message: 6 significant digits, any exponent (no float overflow)."""
    return mpmath.nstr(mp_value(x), 6)
