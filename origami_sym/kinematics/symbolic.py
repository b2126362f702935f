"""The mechanism t_i(theta) of Appendix A as SymPy expressions in theta (for code generation).

A third form of the mechanism of :mod:`origami_sym.kinematics.exact` (same branch, same
gauge, same frame): SymPy expressions in ONE symbol ``theta`` that follow, step by step,
the cancellation-free construction of :mod:`origami_sym.kinematics.numeric` (see its
docstring and docs/accuracy-endpoints.md), so that code generated from them inherits its
accuracy near the interval ends. Canonical tower forms are NOT used here: they have
spurious poles at the zeros of conjugates (see :mod:`origami_sym.tensors.evaluate`).

Design constants are exact SymPy numbers (Float entries are replaced by the decimal rationals
they print as, as :func:`origami_sym.kinematics.interval.mechanism_interval` does); the code
generator later lifts every maximal constant subexpression to one named constant evaluated
to 60 digits (float64) or recomputed from its exact form (mpmath twin). The dependence on
theta goes only through three opaque functions, so that the generated code can evaluate
them stably:

* ``HalfSin(theta, c)`` = sin((theta - c)/2) and ``HalfCos(theta, c)`` = cos((theta - c)/2)
  for an exact constant angle c; the code generator forms theta - c in double-double from
  the 60-digit value of c (and cos((theta - c)/2) as sin((theta - (c - pi))/2)), so that
  the half-angle factors of the linear forms E0 + E1 cos(theta - eps) have relative
  accuracy eps even at their zeros (``_Shift`` / ``_TrigLinear`` of numeric.py);
* ``SqrtPos(x)`` = sqrt(max(x, 0)) (the branch w = sign(c(0)) sqrt(Delta), where rounding
  may make Delta slightly negative at a branch end; numeric.py clips it the same way).

Their derivatives are closed (d HalfSin = HalfCos/2, d HalfCos = -HalfSin/2, d SqrtPos(x) =
x'/(2 SqrtPos(x))), so ``sympy.diff`` works on every expression.

:class:`SymbolicMechanism` exposes what :class:`~origami_sym.tensors.graph.DerivationGraph`
reads from a mechanism (``t, dt, u, v, du, dv, tower, reference_lattice, poisson_ratio``)
as :class:`SymElem` objects, which follow the tower element API (``+ - * / **``,
``inverse()``, ``d_dtheta()``, ``.tower`` with ``zero()/one()/const()``), so the graph's
node formulas are reused unchanged: ``DerivationGraph(design, backend="symbolic")``.
"""

from __future__ import annotations

import hashlib
from functools import cached_property

import mpmath
import sympy as sp
from sympy.core.function import ArgumentIndexError

from origami_sym.algebra.vec3 import cross as _cross
from origami_sym.algebra.vec3 import dot as _dot
from origami_sym.designs.design import Design
from origami_sym.errors import DesignError

THETA = sp.Symbol("theta", real=True)
_DPS = 60


# -- the opaque functions of theta -------------------------------------------------------
class HalfSin(sp.Function):
    """sin((theta - c)/2) for a constant angle c (evaluated with a double-double shift)."""

    nargs = 2

    def fdiff(self, argindex=1):
        if argindex != 1:
            raise ArgumentIndexError(self, argindex)
        return HalfCos(*self.args) / 2


class HalfCos(sp.Function):
    """cos((theta - c)/2) = sin((theta - (c - pi))/2) for a constant angle c."""

    nargs = 2

    def fdiff(self, argindex=1):
        if argindex != 1:
            raise ArgumentIndexError(self, argindex)
        return -HalfSin(*self.args) / 2


class SqrtPos(sp.Function):
    """sqrt(max(x, 0))."""

    nargs = 1

    def fdiff(self, argindex=1):
        if argindex != 1:
            raise ArgumentIndexError(self, argindex)
        return 1 / (2 * SqrtPos(self.args[0]))


_NAMED = {}  # name -> [value expression, derivative expression or None (= sympy.diff of the value)]


class Named(sp.Function):
    """A named mechanism quantity f(theta) with a registered value and derivative.

    ``Named(theta, Symbol(name))`` stands for ``_NAMED[name][0]``; its derivative is the
    registered closed form (e.g. t_i -> t_i', v -> v' of numeric.py), NOT the derivative of
    the value expression: differentiating the gauge forms directly cancels near the ends
    (v = (A/|u|) f2 at the Miura theta+: (A/|u|)' = A'/|u| - A |u|'/|u|^2, two O(1) terms
    cancelling to O(delta)). The graph's node formulas stay small expressions in these
    atoms; :func:`expand_named` (memoized) substitutes the values for code generation.
    """

    nargs = 2

    def fdiff(self, argindex=1):
        if argindex != 1:
            raise ArgumentIndexError(self, argindex)
        entry = _NAMED[self.args[1].name]
        if entry[1] is None:
            entry[1] = sp.diff(entry[0], THETA)
        return entry[1]


def named_value(atom):
    return _NAMED[atom.args[1].name][0]


OPAQUE = (HalfSin, HalfCos, SqrtPos)


# -- exact constants -----------------------------------------------------------------------
def _n(x, dps=_DPS):
    """mpf value of an exact constant, to ``dps`` digits."""
    with mpmath.workdps(dps + 10):
        return mpmath.mpf(str(sp.N(x, dps + 10)))


def _is_zero(x) -> bool:
    """Exact zero test of a real constant: 60-digit value, then the quadratic tower.

    Thresholds are relative to the size of x's terms (a design scaled by 1e-20 or 1e300
    gets the same answers).
    """
    x = sp.sympify(x)
    if x.is_Rational:
        return x == 0
    value = abs(_n(x))
    size = sum((abs(_n(a)) for a in x.args), mpmath.mpf(0)) if x.is_Add else value
    if value > mpmath.mpf(10) ** (-40) * size:
        return False
    from origami_sym.algebra.numbers import to_tower
    from origami_sym.algebra.tower import Tower
    from origami_sym.errors import InexactDesignError

    try:
        return to_tower(x, Tower()).is_zero()
    except InexactDesignError:  # not constructible (transcendental) or too deep: decide at 60 digits
        return value <= mpmath.mpf(10) ** (-55) * size


def _clean(x):
    """Expanded exact constant, exactly 0 when it is 0."""
    x = sp.expand(sp.sympify(x))
    return sp.Integer(0) if _is_zero(x) else x


def _sign(x) -> int:
    x = sp.sympify(x)
    if _is_zero(x):
        return 0
    return 1 if _n(x) > 0 else -1


def _vec(xs):
    return [_clean(x) for x in xs]


def _lin(*terms):
    """sum c_k v_k for (scalar, 3-vector) pairs."""
    return [sum((c * v[i] for c, v in terms), sp.Integer(0)) for i in range(3)]


def rationalized_vectors(design):
    """The vectors the mechanism starts from (source, else t_r), Floats as decimal rationals."""
    vecs = design.source if design.source is not None else design.t_r
    return [[sp.nsimplify(x, rational=True) if x.has(sp.Float) else sp.sympify(x) for x in t] for t in vecs]


# -- tower-like element API ------------------------------------------------------------------
class SymbolicTower:
    """``zero()/one()/const(q)`` for :class:`SymElem` (the ``tower`` attribute graph.py uses)."""

    def zero(self):
        return SymElem(sp.Integer(0), self)

    def one(self):
        return SymElem(sp.Integer(1), self)

    def const(self, q):
        q = sp.sympify(q)
        if q.has(sp.Float):
            q = sp.nsimplify(q, rational=True)
        if q.free_symbols:
            raise TypeError(f"a tower constant must be a number, got {q}")
        return SymElem(q, self)

    number = const  # the bending moduli (graph.Stiffness.combined)

    def wrap(self, expr):
        return SymElem(sp.sympify(expr), self)


class SymElem:
    """A SymPy expression in ``theta`` with the tower element operators."""

    __slots__ = ("expr", "tower", "_d")

    def __init__(self, expr, tower):
        self.expr = expr
        self.tower = tower
        self._d = None

    def _other(self, other):
        if isinstance(other, SymElem):
            return other.expr
        if isinstance(other, (bool, int)):
            return sp.Integer(int(other))
        if isinstance(other, sp.Basic) and not other.free_symbols:
            return other
        return NotImplemented

    def _op(self, other, fn):
        o = self._other(other)
        return NotImplemented if o is NotImplemented else SymElem(fn(self.expr, o), self.tower)

    def __add__(self, other):
        return self._op(other, lambda a, b: a + b)

    def __radd__(self, other):
        return self._op(other, lambda a, b: b + a)

    def __sub__(self, other):
        return self._op(other, lambda a, b: a - b)

    def __rsub__(self, other):
        return self._op(other, lambda a, b: b - a)

    def __mul__(self, other):
        return self._op(other, lambda a, b: a * b)

    def __rmul__(self, other):
        return self._op(other, lambda a, b: b * a)

    def __truediv__(self, other):
        return self._op(other, lambda a, b: a / b)

    def __rtruediv__(self, other):
        return self._op(other, lambda a, b: b / a)

    def __neg__(self):
        return SymElem(-self.expr, self.tower)

    def __pow__(self, n):
        if not isinstance(n, int):
            raise TypeError("only integer powers")
        return SymElem(self.expr ** n, self.tower)

    def inverse(self):
        return SymElem(1 / self.expr, self.tower)

    def d_dtheta(self):
        if self._d is None:
            self._d = SymElem(sp.diff(self.expr, THETA), self.tower)
        return self._d

    def is_zero(self) -> bool:
        """Structural test only (the expression is the number 0); NOT a proof."""
        return self.expr == 0

    def to_sympy(self):
        return self.expr

    def __repr__(self):
        return f"SymElem({self.expr})"


# -- the mechanism -----------------------------------------------------------------------------
class _Angles:
    """Exact angle constants, with their 60-digit values."""

    def __init__(self):
        self.values = {}

    def add(self, expr):
        expr = sp.sympify(expr)
        self.values.setdefault(expr, _n(expr))
        return expr


class SymbolicMechanism:
    """t_i(theta), t_i'(theta) and derived quantities as SymPy expressions (see module doc).

    Attributes are :class:`SymElem` (lists of them for vectors): ``t``, ``dt`` (4 x 3),
    ``u, v, du, dv`` (3), ``V`` (dict (i,j,k) -> V_ijk in the stable forms of numeric.py),
    ``gamma_prime``, ``poisson_ratio``, ``A``, ``norm_u``, ``u_sq``, ``v_sq``,
    ``reference_lattice``; ``interval`` is the MechanismInterval; ``theta`` the symbol.
    """

    def __init__(self, design: Design):
        self.design = design
        self.tower = SymbolicTower()
        self.theta = THETA
        self.angles = _Angles()
        self._T = rationalized_vectors(design)
        # names of the Named atoms: equal designs share them (same values), others never collide
        key = repr([[str(x) for x in t] for t in self._T]) + repr(design.source is not None)
        self._tag = "m" + hashlib.sha256(key.encode()).hexdigest()[:12]
        self._roots = {}  # perfect-square linear forms -> their square roots
        self._build()

    # -- constants (exact), then the construction of numeric._core ---------------------------
    def _trig_linear(self, E0, E1):
        """P = E0 + E1 cos(theta - phi) in the same-signed / product-of-roots form."""
        E0, E1 = _clean(E0), _clean(E1)
        phi, S, C = self._phi, self._hs, self._hc
        s1 = _sign(E1)
        if s1 == 0:
            return E0
        aE1 = E1 if s1 > 0 else -E1
        eps = phi if s1 > 0 else phi + sp.pi
        # sin((theta - eps)/2)^2 and sin((theta - eps + pi)/2)^2 in terms of HalfSin/HalfCos(phi)
        s_eps_sq, s_eps_pi_sq = (S ** 2, C ** 2) if s1 > 0 else (C ** 2, S ** 2)
        if _sign(E0 - aE1) >= 0:  # P >= E0 - |E1| >= 0
            slack = _clean(E0 - aE1)
            if slack == 0:  # P = 2|E1| Q^2: remember sqrt(P) = sqrt(2|E1|) |Q|; Q keeps its sign
                # on the interval (P > 0 there), so |Q| = sign(Q(0)) Q
                Q = C if s1 > 0 else S
                half_phi = self.angles.values[phi] / 2
                Q0 = mpmath.cos(half_phi) if Q is C else -mpmath.sin(half_phi)
                self._roots[2 * aE1 * Q ** 2] = (1 if Q0 > 0 else -1) * _clean(sp.sqrt(2 * aE1)) * Q
                return 2 * aE1 * Q ** 2
            return slack + 2 * aE1 * s_eps_pi_sq
        if _sign(E0 + aE1) <= 0:  # P <= E0 + |E1| <= 0
            return _clean(E0 + aE1) - 2 * aE1 * s_eps_sq
        rho = sp.acos(-E0 / aE1)
        r1, r2 = self.angles.add(eps + rho), self.angles.add(eps - rho)
        return -2 * aE1 * HalfSin(THETA, r1) * HalfSin(THETA, r2)

    def _build(self):
        T = [_vec(t) for t in self._T]
        t1, t2, t3, t4 = T
        g = {(i, j): _clean(_dot(T[i - 1], T[j - 1])) for i in range(1, 5) for j in range(i, 5)}
        for (i, j), val in list(g.items()):
            g[j, i] = val
        n1, n4 = _clean(sp.sqrt(g[1, 1])), _clean(sp.sqrt(g[4, 4]))
        a1, a4 = _vec([x / n1 for x in t1]), _vec([x / n4 for x in t4])
        c3 = _vec([g[3, 4] / g[4, 4] * x for x in t4])
        a3 = _vec([x - y for x, y in zip(t3, c3)])
        b3 = _vec(_cross(a4, t3))
        xa, xb = _clean(_dot(t1, a3)), _clean(_dot(t1, b3))
        R = _clean(sp.sqrt(xa ** 2 + xb ** 2))
        if R == 0:
            raise DesignError("eq:tangentsConstraints", "t1r is parallel to t4r")
        self._phi = phi = self.angles.add(sp.atan2(xb, xa))
        cphi, sphi = xa / R, xb / R
        a3p = _vec(_lin((cphi, a3), (sphi, b3)))  # a3, b3 turned by phi: t1 . b3p = 0
        b3p = _vec(_lin((-sphi, a3), (cphi, b3)))
        A0 = _clean(_dot(t1, c3))
        c12c23 = _clean(sp.sqrt(_clean((g[1, 1] * g[2, 2] - g[1, 2] ** 2) * (g[2, 2] * g[3, 3] - g[2, 3] ** 2))))
        x_p = _clean((g[1, 2] * g[2, 3] + c12c23) / g[2, 2])
        x_m = _clean((g[1, 2] * g[2, 3] - c12c23) / g[2, 2])
        m = _vec([t1[i] - c3[i] - a3p[i] for i in range(3)])  # t1 - t3d(phi)
        two_rho3_sq_a4 = _vec([2 * _dot(a3, a3) * x for x in a4])
        m13, h, k14 = _clean(g[3, 3] - g[1, 1]), _clean(g[1, 2] - g[2, 3]), _clean(g[1, 4] - g[3, 4])
        u0v0, t1v0 = _clean(g[1, 2] - g[2, 3] - g[1, 4] + g[3, 4]), _clean(g[1, 2] - g[1, 4])
        c22 = _clean((g[2, 2] - g[4, 4]) / 2)
        Vr = [_clean(_dot(T[i], _cross(T[j], T[k]))) for i, j, k in ((0, 1, 2), (1, 2, 3), (2, 3, 0), (3, 0, 1))]
        signs = [_sign(v) for v in Vr]
        if 0 in signs:
            raise DesignError("eq:tangentsConstraints", "a reference triple product vanishes", value=Vr)
        self.reference_signs = tuple(signs)
        sign_c0 = signs[0]  # c(0) = V_123^r/|t1r|
        if self.design.source is not None:
            f = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
        else:
            u0 = [t1[i] - t3[i] for i in range(3)]
            nu0 = _clean(sp.sqrt(_clean(_dot(u0, u0))))
            f1 = _vec([x / nu0 for x in u0])
            f = [f1, _vec(_cross([0, 0, 1], f1)), [0, 0, 1]]
        f = [[sp.sympify(x) for x in fk] for fk in f]
        self._consts = dict(g=g, n1=n1, n4=n4, R=R, u0v0=u0v0)

        # -- theta-dependent part (numeric._core) ----------------------------------------------
        self._hs = sh = HalfSin(THETA, phi)  # sin((theta - phi)/2)
        self._hc = ch = HalfCos(THETA, phi)
        sz = 2 * sh * ch  # sin(theta - phi)
        cz = 1 - 2 * sh ** 2
        u_d = [m[i] + 2 * sh ** 2 * a3p[i] - sz * b3p[i] for i in range(3)]
        du_d = [sz * a3p[i] - cz * b3p[i] for i in range(3)]
        t3d = [t1[i] - u_d[i] for i in range(3)]
        x = self._trig_linear(A0, R)  # t1 . t3d
        q = self._trig_linear(g[1, 1] - A0, -R)  # t1 . u_d
        usq = self._trig_linear(g[1, 1] + g[3, 3] - 2 * A0, -2 * R)  # |u_d|^2
        Pp, Pm = self._trig_linear(x_p - A0, -R), self._trig_linear(A0 - x_m, R)  # x+ - x, x - x-
        norm_ud = self._roots.get(usq, sp.sqrt(usq))
        V341 = _clean(R * n4) * sz  # = |t4| u_d . u_d'
        Delta = _clean(g[2, 2] / g[1, 1]) * Pp * Pm
        w = sign_c0 * SqrtPos(Delta)  # = V_123/|t1|, the branch
        V123 = n1 * w
        n1v = _cross(t1, u_d)
        D = _dot(n1v, n1v)
        m13q = m13 + q
        V412 = (-(h * g[1, 1] - g[1, 2] * q) * V341 + V123 * (g[1, 4] * q - k14 * g[1, 1])) / D
        V234 = ((g[1, 2] * m13q + h * x) * V341 + V123 * (g[1, 4] * m13q + k14 * x)) / D
        ca = (t1v0 * usq - u0v0 * q) / D
        cb = (u0v0 * g[1, 1] - t1v0 * q) / D
        ck = (V123 + V341) / D
        v_d = [ca * t1[i] + cb * u_d[i] + ck * n1v[i] for i in range(3)]
        t2d = [t4[i] + v_d[i] for i in range(3)]
        gp = _clean(n1 / n4) * V234 / V123  # eq:gammaPrime
        dt3d = _cross(a4, t3d)
        dt2d = [gp * y for y in _cross(a1, t2d)]
        v_sq = _dot(v_d, v_d)
        nvec = _cross(u_d, v_d)
        A = sp.sqrt(_dot(nvec, nvec))
        e1 = [y / norm_ud for y in u_d]
        e3 = [y / A for y in nvec]
        e2 = _cross(e3, e1)
        w1 = [a + sh ** 2 * b for a, b in zip(_cross(m, du_d), two_rho3_sq_a4)]  # u_d x u_d'
        w2 = [gp * ((c22 + v_sq / 2) * a1[i] - _clean(t1v0 / n1) * t2d[i]) for i in range(3)]
        w3 = [_dot(u_d, w2) * u_d[i] + _dot(v_d, w1) * v_d[i] for i in range(3)]  # n x n'
        de1 = [y / usq for y in _cross(w1, e1)]
        de3 = [y / A ** 2 for y in _cross(w3, e3)]
        de2 = [a + b for a, b in zip(_cross(de3, e1), _cross(e3, de1))]
        E, dE = (e1, e2, e3), (de1, de2, de3)
        zero = [sp.Integer(0)] * 3
        td, dtd = [t1, t2d, t3d, t4], [zero, dt2d, dt3d, zero]
        t = [[sum((_dot(E[k], td[i]) * f[k][c] for k in range(3)), sp.Integer(0)) for c in range(3)]
             for i in range(4)]
        dt = [[sum(((_dot(dE[k], td[i]) + _dot(E[k], dtd[i])) * f[k][c] for k in range(3)), sp.Integer(0))
               for c in range(3)] for i in range(4)]
        # gauge closed forms: u = |u_d| f1, v = ((u0.v0) f1 + A f2)/|u_d|
        f1, f2 = f[0], f[1]
        u = [norm_ud * f1[c] for c in range(3)]
        v = [(u0v0 * f1[c] + A * f2[c]) / norm_ud for c in range(3)]
        udu, vdv = V341 / n4, -gp * V412 / n1  # u.u', v.v' (proof of Lemma SignsLemma)
        du = [udu / norm_ud * f1[c] for c in range(3)]
        dv1 = -u0v0 * udu / (usq * norm_ud)
        dv2 = norm_ud * (vdv + u0v0 ** 2 * udu / usq ** 2) / A
        dv = [dv1 * f1[c] + dv2 * f2[c] for c in range(3)]
        nu = (v_sq / usq) * (V341 * V123) / (V234 * V412)

        W = self.tower.wrap
        wv = lambda vec: [W(y) for y in vec]  # noqa: E731
        tag = self._tag
        C = "xyz"

        def named(label, value, derivative=None):
            name = f"{tag}_{label}"
            _NAMED.setdefault(name, [value, derivative])
            return W(Named(THETA, sp.Symbol(name)))

        dt_n = [[named(f"dt{i + 1}{C[c]}", dt[i][c]) for c in range(3)] for i in range(4)]
        du_n = [named(f"du{C[c]}", du[c]) for c in range(3)]
        dv_n = [named(f"dv{C[c]}", dv[c]) for c in range(3)]
        self.dt, self.du, self.dv = dt_n, du_n, dv_n
        self.t = [[named(f"t{i + 1}{C[c]}", t[i][c], dt_n[i][c].expr) for c in range(3)] for i in range(4)]
        self.u = [named(f"u{C[c]}", u[c], du_n[c].expr) for c in range(3)]
        self.v = [named(f"v{C[c]}", v[c], dv_n[c].expr) for c in range(3)]
        self.V = {(1, 2, 3): W(V123), (2, 3, 4): W(V234), (3, 4, 1): W(V341), (4, 1, 2): W(V412)}
        # Triple products t_i.(t_j x t_k) as the graph's node formulas write them (exact.dot and
        # exact.cross on the t atoms) -> the stable V_ijk of numeric.py. Computed from the
        # rotated t_i, a product of O(1) vectors has absolute error eps, i.e. relative error
        # eps/delta where V_ijk -> 0 at the interval ends (B and K ~ 1/V); the stable forms keep
        # eps. The code generator applies these rewrites (an identity: V_ijk is rotation
        # invariant and the stable forms are V_ijk of t^d by construction).
        from origami_sym.kinematics.exact import cross as _xcross
        from origami_sym.kinematics.exact import dot as _xdot

        self.rewrites = {}
        for (i, j, k), val in self.V.items():
            atom = named(f"V{i}{j}{k}", val.expr).expr
            for (a, b, c), sgn in (((i, j, k), 1), ((j, k, i), 1), ((k, i, j), 1),
                                   ((i, k, j), -1), ((k, j, i), -1), ((j, i, k), -1)):
                e = _xdot(self.t[a - 1], _xcross(self.t[b - 1], self.t[c - 1])).expr
                self.rewrites.setdefault(e, sgn * atom)
        self.gamma_prime, self.poisson_ratio = W(gp), W(nu)
        self.A, self.norm_u, self.u_sq, self.v_sq = W(A), W(norm_ud), W(usq), W(v_sq)
        self.u_dot_du, self.v_dot_dv = W(udu), W(vdv)
        self.t_d = [wv(r) for r in td]
        self.Delta = W(Delta)

    @cached_property
    def reference_lattice(self):
        """(u0~, v0~) in the e1-e2 plane, exact (as exact.ExactMechanism.reference_lattice)."""
        C = self.tower.const
        if self.design.source is None:
            u0, v0 = self.design.u0, self.design.v0
            return [C(u0[0]), C(u0[1])], [C(v0[0]), C(v0[1])]
        t1, t2, t3, t4 = [_vec(t) for t in self._T]
        u0 = [t1[i] - t3[i] for i in range(3)]
        v0 = [t2[i] - t4[i] for i in range(3)]
        n0 = _cross(u0, v0)
        norm_u0 = _clean(sp.sqrt(_clean(_dot(u0, u0))))
        area0 = _clean(sp.sqrt(_clean(_dot(n0, n0))))
        return [C(norm_u0), C(0)], [C(_clean(_dot(u0, v0) / norm_u0)), C(_clean(area0 / norm_u0))]

    @cached_property
    def interval(self):
        from origami_sym.kinematics.interval import mechanism_interval

        return mechanism_interval(self.design)


__all__ = ["HalfCos", "HalfSin", "Named", "OPAQUE", "named_value", "SqrtPos", "SymElem", "SymbolicMechanism",
           "SymbolicTower", "THETA"]
