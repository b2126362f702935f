"""THE quantity registry: every named quantity of the engine, once.

Each entry says what the quantity is (name, paper label, description, trailing shape) and
where it comes from:

- ``numeric``: a getter on a numeric mechanism state (:mod:`origami_sym.kinematics.numeric`),
  the fast path of ``eval``;
- ``symbolic``: the attribute of the symbolic mechanism that code generation reads;
- ``node``: a node of the tensor graph (:mod:`origami_sym.tensors.graph`, which takes its
  label, description and shape from here and refuses to register a name missing here).

``public`` quantities are the ones users ask for by name (``eval``, ``show``, ``generate``,
the help); the others are structural nodes of the graph. ``eval``, the tensor graph, code
generation and the command-line help all read this one table.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass
from math import prod

import numpy as np


@dataclass(frozen=True)
class Quantity:
    name: str
    label: str  # paper equation label(s)
    description: str
    shape: tuple = ()
    numeric: Callable | None = None  # numeric mechanism state -> array (trailing shape ``shape``)
    symbolic: str | None = None  # attribute of the symbolic mechanism read by code generation
    node: bool = False  # derived by the tensor graph
    public: bool = True

    @property
    def size(self) -> int:
        return prod(self.shape)

    @property
    def generable(self) -> bool:
        """Can ``origami-sym generate`` emit it (an array the symbolic path can build)?"""
        return self.public and (self.symbolic is not None or self.node)


def _attr(name):
    return lambda st: getattr(st, name)


def _t(i):
    return lambda st: st.t[..., i, :]


def _dt(i):
    return lambda st: st.dt[..., i, :]


def _V(k):
    return lambda st: st.V[..., k]


def _dot(a, b):
    return lambda st: np.einsum("...i,...i->...", getattr(st, a), getattr(st, b))


_MECHANISM = [
    *[Quantity(f"t{i + 1}", "eq:MechConstruct1", f"deformed crease vector t{i + 1}(theta)", (3,), _t(i))
      for i in range(4)],
    *[Quantity(f"dt{i + 1}", "eq:MechConstruct1", f"d t{i + 1}/d theta", (3,), _dt(i)) for i in range(4)],
    Quantity("t", "eq:MechConstruct1", "deformed crease vectors t_1..t_4(theta) (row i-1 is t_i)", (4, 3),
             _attr("t"), "t"),
    Quantity("dt", "eq:MechConstruct1", "t_i'(theta) = d t_i / d theta (row i-1)", (4, 3), _attr("dt"), "dt"),
    Quantity("u", "eq:shapeTensor", "lattice vector u(theta) = t1 - t3 (gauge: parallel to u0)", (3,),
             _attr("u"), "u"),
    Quantity("v", "eq:shapeTensor", "lattice vector v(theta) = t2 - t4", (3,), _attr("v"), "v"),
    Quantity("du", "Lemma SignsLemma", "u'(theta)", (3,), _attr("du"), "du"),
    Quantity("dv", "Lemma SignsLemma", "v'(theta)", (3,), _attr("dv"), "dv"),
    Quantity("u_sq", "Sec. 2.1", "|u(theta)|^2", (), _attr("u_sq")),
    Quantity("v_sq", "Sec. 2.1", "|v(theta)|^2", (), _attr("v_sq")),
    Quantity("norm_u", "eq:ExamplesBravParam", "|u(theta)| (lambda_u for Miura/Eggbox)", (), _attr("norm_u")),
    Quantity("norm_v", "eq:ExamplesBravParam", "|v(theta)| (lambda_v for Miura/Eggbox)", (), _attr("norm_v")),
    Quantity("u_dot_v", "Sec. 2.1", "u(theta).v(theta) (= u0.v0)", (), _attr("u_dot_v")),
    Quantity("u_dot_du", "SignsLemma", "u'(theta).u(theta)", (), _dot("du", "u")),
    Quantity("v_dot_dv", "SignsLemma", "v'(theta).v(theta)", (), _dot("dv", "v")),
    Quantity("A_eff", "eq:shapeTensor", "shape tensor A_eff(theta), A_eff u0~ = u, A_eff v0~ = v", (3, 2),
             _attr("A_eff")),
    Quantity("gamma", "eq:getDefCreases", "rotation angle gamma(theta) of t2 about t1r", (), _attr("gamma")),
    Quantity("gamma_prime", "eq:gammaPrime", "gamma'(theta) = |t1r|/|t4r| V_234/V_123", (), _attr("gamma_prime"),
             "gamma_prime"),
    Quantity("V", "eq:MVPreserve", "(V_123, V_234, V_341, V_412)(theta), V_ijk = t_i.(t_j x t_k)", (4,),
             _attr("V"), "V"),
    *[Quantity(f"V_{ijk}", "eq:MVPreserve", f"V_{ijk}(theta) = t{ijk[0]}.(t{ijk[1]} x t{ijk[2]})", (), _V(k))
      for k, ijk in enumerate(("123", "234", "341", "412"))],
]

# the tensor graph's nodes, in derivation order (compute functions: origami_sym.tensors.graph)
_GRAPH = [
    Quantity("mechanism", "eq:MechConstruct1", "exact mechanism t_i(theta) (Appendix A)", node=True, public=False),
    Quantity("A", "eq:GenPDESurf", "A(theta) = e3.(u x v)", (), _attr("A"), node=True),
    Quantity("nu", "eq:PoissonsRatioDesign", "Poisson ratio", (), _attr("nu"), node=True),
    Quantity("B", "eq:theKappas1", "B(theta): (omega_u0, dtheta_u0, omega_v0, dtheta_v0) -> kappa_1..4", (4, 8),
             node=True),
    Quantity("lattice_dots", "Sec. 5.1", "u.u', u.v', v.v', v.u'", node=True, public=False),
    Quantity("Gamma", "eq:GenPDESurf", "Gamma(theta) (2x2)", (2, 2), node=True),
    Quantity("Gamma_u0", "eq:omegaParamsSolveAlg", "Gamma_u0(theta) (2)", (2,), node=True),
    Quantity("Gamma_v0", "eq:omegaParamsSolveAlg", "Gamma_v0(theta) (2)", (2,), node=True),
    Quantity("Lambda", "eq:GenPDESurf", "Lambda(theta) (2x2)", (2, 2), node=True),
    Quantity("M_u0", "eq:GenPDESurf", "M_u0(theta) (2x2)", (2, 2), node=True),
    Quantity("M_v0", "eq:GenPDESurf", "M_v0(theta) (2x2)", (2, 2), node=True),
    Quantity("dM_u0", "eq:GenPDESurf", "M_u0'(theta)", (2, 2), node=True),
    Quantity("dM_v0", "eq:GenPDESurf", "M_v0'(theta)", (2, 2), node=True),
    Quantity("M", "eq:GenPDESurf", "M(theta, g) = g1 M[0] + g2 M[1] as printed (linear in g)", (2, 2, 2),
             node=True),
    Quantity("b_pm", "eq:bijpm", "b_ij^-, b_ij^+ for ij = 12, 23, 34, 41 (exact numbers)", (4, 2), node=True),
    Quantity("b", "eq:bendingModuli", "bending moduli b_1..b_4 (corrected, see errata)", (4,), node=True),
    Quantity("K_u0", "eq:stiffnessTensor", "K_u0(theta) = b1 P1 + b3 P3 (4x4)", (4, 4), node=True),
    Quantity("K_v0", "eq:stiffnessTensor", "K_v0(theta) = b2 P2 + b4 P4 (4x4)", (4, 4), node=True),
    Quantity("omega_map", "eq:finalOmegaParam",
             "L(theta): (II (2x2), grad theta) -> (omega_u0, d_u0 theta, omega_v0, d_v0 theta), 8x6", (8, 6),
             node=True),
    Quantity("KK", "eq:finalEnergyForm",
             "KK(theta) = sum_k b_k L^T P_k L, a 6x6 form on (II11, II12, II21, II22, dtheta_1, dtheta_2)", (6, 6),
             node=True),
]

QUANTITIES: dict = {q.name: q for q in [*_MECHANISM, *_GRAPH]}
if len(QUANTITIES) != len(_MECHANISM) + len(_GRAPH):
    raise RuntimeError("a quantity is registered twice")

DEFAULT_EVAL = ("t1", "t2", "t3", "t4", "u", "v", "du", "dv", "nu")
EXTRA_NAMES = ("interval",)  # not an array: eval prints the mechanism interval for it


def public_names() -> list:
    return [q.name for q in QUANTITIES.values() if q.public]


def unknown_quantity_message(name):
    known = [*EXTRA_NAMES, *public_names()]
    close = difflib.get_close_matches(name, known, n=3)
    hint = f"; did you mean {', '.join(close)}?" if close else ""
    return f"unknown quantity '{name}'{hint} Known: {', '.join(known)}"


def check_public(names):
    """Raise ParseError naming the first name that is neither public nor ``interval``."""
    from origami_sym.errors import ParseError

    for name in names:
        if name not in EXTRA_NAMES and not (name in QUANTITIES and QUANTITIES[name].public):
            raise ParseError(unknown_quantity_message(name))


def quantity_help() -> str:
    """The ``Quantities:`` block of the command-line help."""
    lines = ["  interval     (theta-, theta+) with closed forms and reasons [Lemma A.1, eq:MVPreserve]"]
    lines += [f"  {q.name:<12} {q.description} [{q.label}]" for q in QUANTITIES.values() if q.public]
    return "\n".join(lines)
