"""Derived quantities as nodes of a dependency graph, derived on demand and cached.

``DerivationGraph(design).get("K_u0")`` derives K_u0 and exactly the nodes it
depends on; ``graph.derived`` records what was computed, so asking for ``nu``
provably never touches the stiffness nodes. Values are exact elements of the
quadratic tower (matrices as nested lists).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from origami_sym.algebra.numbers import to_tower
from origami_sym.kinematics.exact import ExactMechanism, cross, dot
from origami_sym.kinematics.quantities import QUANTITIES
from origami_sym.tensors import bending


@dataclass(frozen=True)
class Node:
    name: str
    label: str
    description: str
    deps: tuple
    compute: Callable  # (graph) -> value
    shape: tuple = ()


NODES: dict = {}


def node(name, deps=()):
    """Register the compute function of graph node ``name``; what the node is (label,
    description, shape) comes from the one registry, :data:`origami_sym.kinematics.quantities.QUANTITIES`."""
    q = QUANTITIES.get(name)
    if q is None or not q.node:
        raise RuntimeError(f"graph node {name!r} is not a node of the quantity registry")

    def register(fn):
        NODES[name] = Node(name, q.label, q.description, tuple(deps), fn, q.shape)
        return fn

    return register


# "exact": ExactMechanism (quadratic tower, the proof path); "symbolic": SymbolicMechanism
# (SymPy expressions in theta of the stable construction, for origami_sym.codegen).
BACKENDS = ("exact", "symbolic")


class DerivationGraph:
    """Lazily derived nodes for one design; ``cache=True`` uses the on-disk cache.

    ``backend="symbolic"`` builds the same nodes from
    :class:`origami_sym.kinematics.symbolic.SymbolicMechanism` (elements are SymPy
    expressions in theta, used by the code generator); the default is the exact tower.
    """

    def __init__(self, design, hessians=None, cache=False, backend="exact"):
        if backend not in BACKENDS:
            raise ValueError(f"backend must be one of {', '.join(BACKENDS)}, got {backend!r}")
        if cache and backend != "exact":
            raise ValueError("the disk cache stores exact tower nodes only (backend='exact')")
        self.design = design
        self.hessian_spec = hessians
        self.backend = backend
        self._values = {}
        self.derived = []  # names in the order they were derived in this process
        self.loaded = []  # names read from the disk cache
        self._disk = None
        if cache:
            from origami_sym.tensors import cache as disk

            self._disk = disk.Entry.for_design(design, hessians)  # None: no usable cache directory

    def get(self, name):
        if name not in self._values:
            if name not in NODES:
                raise KeyError(f"unknown quantity '{name}'; known: {', '.join(NODES)}")
            spec = NODES[name]
            for dep in spec.deps:
                self.get(dep)
            value = self._load(name)
            if value is None:
                value = spec.compute(self)
                self.derived.append(name)
                self._store(name, value)
            else:
                self.loaded.append(name)
            self._values[name] = value
        return self._values[name]

    # the disk cache: nodes are stored as data and decoded into this graph's tower (the
    # mechanism itself is rebuilt: it is cheap and it defines the tower the entries refer to)
    def _load(self, name):
        if self._disk is None or name == "mechanism":
            return None
        from origami_sym.tensors import cache as disk

        return disk.load_node(self._disk, name, self.get("mechanism").tower, Stiffness)

    def _store(self, name, value):
        if self._disk is None or name == "mechanism":
            return
        from origami_sym.tensors import cache as disk

        disk.store_node(self._disk, name, self.get("mechanism").tower, value)

    def __getitem__(self, name):
        return self.get(name)


def _mat_d(m):
    return [[x.d_dtheta() for x in row] for row in m]


# kinematics ----------------------------------------------------------------------
@node("mechanism")
def _mechanism(g):
    if getattr(g, "backend", "exact") == "symbolic":
        from origami_sym.kinematics.symbolic import SymbolicMechanism

        return SymbolicMechanism(g.design)
    return ExactMechanism(g.design)


@node("A", deps=("mechanism",))
def _area(g):
    m = g["mechanism"]
    u, v = m.u, m.v
    return u[0] * v[1] - u[1] * v[0]


@node("nu", deps=("mechanism",))
def _nu(g):
    return g["mechanism"].poisson_ratio


# local bending kinematics -------------------------------------------------------
@node("B", deps=("mechanism",))
def _B(g):
    m = g["mechanism"]
    t, dt, T = m.t, m.dt, m.tower
    z = T.zero()
    V = lambda i, j, k: dot(t[i - 1], cross(t[j - 1], t[k - 1]))
    # one inverse per row (a tower inverse costs a norm per level; the rows share their V)
    i1, i2, i3, i4 = (V(*ijk).inverse() for ijk in ((1, 2, 3), (2, 3, 4), (3, 1, 4), (4, 2, 1)))
    r1 = [x * i1 for x in cross(t[1], t[2])] + [dot(t[2], dt[1]) * i1] + [z] * 4
    r2 = [z] * 4 + [x * i2 for x in cross(t[2], t[3])] + [dot(dt[2], t[3]) * i2]
    r3 = [x * i3 for x in cross(t[3], t[0])] + [dot(t[0], dt[3]) * i3] + [z] * 4
    r4 = [z] * 4 + [x * i4 for x in cross(t[0], t[1])] + [dot(dt[0], t[1]) * i4]
    return [r1, r2, r3, r4]


# surface theory coefficients (eq:omegaParamsSolveAlg, eq:GenPDESurf) -------------
@node("lattice_dots", deps=("mechanism",))
def _dots(g):
    m = g["mechanism"]
    return {"uu": dot(m.u, m.du), "uv": dot(m.u, m.dv), "vv": dot(m.v, m.dv), "vu": dot(m.v, m.du)}


@node("Gamma", deps=("lattice_dots", "A"))
def _Gamma(g):
    d, A = g["lattice_dots"], g["A"]
    return [[d["uv"] / A, -d["uu"] / A], [d["vv"] / A, -d["vu"] / A]]


@node("Gamma_u0", deps=("Gamma",))
def _Gamma_u0(g):
    return list(g["Gamma"][0])


@node("Gamma_v0", deps=("Gamma",))
def _Gamma_v0(g):
    return list(g["Gamma"][1])


@node("Lambda", deps=("lattice_dots", "A"))
def _Lambda(g):
    d, A = g["lattice_dots"], g["A"]
    z = A.tower.zero()
    return [[-A * d["uu"] * d["vv"], z], [z, -A]]


@node("M_u0", deps=("mechanism", "lattice_dots"))
def _M_u0(g):
    m, d = g["mechanism"], g["lattice_dots"]
    u, v = m.u, m.v
    return [[d["vv"] * u[0], -v[0]], [d["vv"] * u[1], -v[1]]]


@node("M_v0", deps=("mechanism", "lattice_dots"))
def _M_v0(g):
    m, d = g["mechanism"], g["lattice_dots"]
    u, v = m.u, m.v
    return [[d["uu"] * v[0], u[0]], [d["uu"] * v[1], u[1]]]


@node("dM_u0", deps=("M_u0",))
def _dM_u0(g):
    return _mat_d(g["M_u0"])


@node("dM_v0", deps=("M_v0",))
def _dM_v0(g):
    return _mat_d(g["M_v0"])


@node("M", deps=("mechanism", "Gamma", "lattice_dots", "dM_u0", "dM_v0"))
def _M(g):
    m, G, d = g["mechanism"], g["Gamma"], g["lattice_dots"]
    dMu, dMv = g["dM_u0"], g["dM_v0"]
    u, v = m.u, m.v
    T = m.tower
    out = []
    for k in range(2):  # coefficient of g_k: (Gamma g)_i -> Gamma[i][k], g.e_j -> delta_jk
        G1, G2 = G[0][k], G[1][k]
        gu, gv = (T.one(), T.zero()) if k == 0 else (T.zero(), T.one())
        M11 = -G1 * d["vv"] * u[1] + G2 * d["uu"] * v[1] + gu * dMu[0][0] - gv * dMv[0][0]
        M21 = G1 * d["vv"] * u[0] - G2 * d["uu"] * v[0] + gu * dMu[1][0] - gv * dMv[1][0]
        M12 = G1 * v[1] + G2 * u[1] + gu * dMu[0][1] - gv * dMv[0][1]
        M22 = -G1 * v[0] - G2 * u[0] + gu * dMu[1][1] - gv * dMv[1][1]
        out.append([[M11, M12], [M21, M22]])
    return out


# stiffness (eq:stiffnessTensor) ---------------------------------------------------
@node("b_pm")
def _b_pm(g):
    vecs = g.design.intrinsic_vectors
    return [list(bending.b_pm(vecs, i, j)) for i, j in bending.PANELS]


@node("b")
def _b(g):
    return bending.bending_moduli(g.design.intrinsic_vectors, g.hessian_spec)


@dataclass
class Stiffness:
    """K = sum_k b_k P_k with P_k = a_k a_k^T / V_k^2 exact in the tower and the moduli
    b_k exact SymPy numbers (kept apart so that the radicals of the moduli never
    enter the tower; identities are checked term by term)."""

    terms: dict  # k -> 4x4 nested list of tower elements
    moduli: dict  # k -> SymPy number


def _modulus(b, tower):
    """A bending modulus (exact SymPy number) as an element of ``tower`` (any backend)."""
    number = getattr(tower, "number", None)
    return number(b) if number is not None else to_tower(b, tower, where="bending modulus")


def stiffness_vectors(m):
    """k -> (a_k, V_k) of eq:stiffnessTensor: K_u0 uses k = 1, 3 and K_v0 uses k = 2, 4."""
    t, dt = m.t, m.dt
    return {
        1: (cross(t[1], t[2]) + [dot(t[2], dt[1])], dot(t[0], cross(t[1], t[2]))),
        3: (cross(t[0], t[3]) + [-dot(t[0], dt[3])], dot(t[2], cross(t[3], t[0]))),
        2: (cross(t[2], t[3]) + [dot(dt[2], t[3])], dot(t[1], cross(t[2], t[3]))),
        4: (cross(t[1], t[0]) + [-dot(dt[0], t[1])], dot(t[3], cross(t[0], t[1]))),
    }


def _stiffness(g, pairs):
    vecs = stiffness_vectors(g["mechanism"])
    terms = {}
    for k in pairs:
        a, V = vecs[k]
        inv = (V * V).inverse()
        scaled = [inv * x for x in a]
        P = [[None] * 4 for _ in range(4)]
        for i in range(4):  # symmetric: each entry once (canonical forms make P[j][i] identical)
            for j in range(i, 4):
                P[i][j] = P[j][i] = scaled[i] * a[j]
        terms[k] = P
    return Stiffness(terms, {k: g["b"][k - 1] for k in pairs})


@node("K_u0", deps=("mechanism", "b"))
def _K_u0(g):
    return _stiffness(g, (1, 3))


@node("K_v0", deps=("mechanism", "b"))
def _K_v0(g):
    return _stiffness(g, (2, 4))


@node("omega_map", deps=("mechanism", "Gamma", "A"))
def _omega_map(g):
    m, G, A = g["mechanism"], g["Gamma"], g["A"]
    T = m.tower
    (a, c), (b, d) = m.reference_lattice  # u0~ = (a, c), v0~ = (b, d)
    u, v = m.u, m.v
    z = T.zero()
    # columns: II11, II12, II21, II22, dtheta/dx1, dtheta/dx2 ;  q . II p = sum q_i II_ij p_j
    bil = lambda q, p: [q[0] * p[0], q[0] * p[1], q[1] * p[0], q[1] * p[1], z, z]
    grad = lambda p: [z, z, z, z, p[0], p[1]]
    U0, V0 = (a, c), (b, d)
    vIIu, uIIu, vIIv, uIIv = bil(V0, U0), bil(U0, U0), bil(V0, V0), bil(U0, V0)
    du0, dv0 = grad(U0), grad(V0)  # d_u0 theta = grad theta . u0~
    rows = []
    for comp in range(3):
        rows.append([(vIIu[k] * u[comp] - uIIu[k] * v[comp]) / A + (comp == 2) *
                     (G[0][0] * du0[k] + G[0][1] * dv0[k]) for k in range(6)])
    rows.append(du0)
    for comp in range(3):
        rows.append([(vIIv[k] * u[comp] - uIIv[k] * v[comp]) / A + (comp == 2) *
                     (G[1][0] * du0[k] + G[1][1] * dv0[k]) for k in range(6)])
    rows.append(dv0)
    return rows


@node("KK", deps=("omega_map", "K_u0", "K_v0"))
def _KK(g):
    L = g["omega_map"]
    T = L[0][0].tower
    terms, moduli = {}, {}
    for K, offset in ((g["K_u0"], 0), (g["K_v0"], 4)):
        for k, P in K.terms.items():
            rows = L[offset:offset + 4]
            PL = [[sum((P[i][q] * rows[q][j] for q in range(4)), T.zero()) for j in range(6)] for i in range(4)]
            terms[k] = [[sum((rows[q][i] * PL[q][j] for q in range(4)), T.zero()) for j in range(6)]
                        for i in range(6)]
            moduli[k] = K.moduli[k]
    return Stiffness(terms, moduli)
