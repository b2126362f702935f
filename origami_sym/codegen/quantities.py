"""The quantities the code generator can emit, with their trailing shapes and sources.

Mechanism quantities are read from the symbolic mechanism (the graph's ``mechanism``
node); every other name is a node of :data:`origami_sym.tensors.graph.NODES` and is
derived through the graph (so only its dependencies are derived). Stiffness nodes
(``K_u0``, ``K_v0``, ``KK``) are emitted combined, K = sum_k b_k P_k.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import prod

import sympy as sp

from origami_sym.tensors.graph import NODES, Stiffness, _modulus


@dataclass(frozen=True)
class CodegenQuantity:
    name: str
    shape: tuple
    label: str
    description: str
    mechanism_attr: str | None = None  # read from the mechanism instead of a graph node

    @property
    def size(self):
        return prod(self.shape)


_MECHANISM = [
    CodegenQuantity("t", (4, 3), "eq:MechConstruct1", "deformed crease vectors t_1..t_4(theta) (row i-1 is t_i)", "t"),
    CodegenQuantity("dt", (4, 3), "eq:MechConstruct1", "t_i'(theta) = d t_i / d theta (row i-1)", "dt"),
    CodegenQuantity("u", (3,), "eq:shapeTensor", "lattice vector u(theta) = t1 - t3 (gauge: parallel to u0)", "u"),
    CodegenQuantity("v", (3,), "eq:shapeTensor", "lattice vector v(theta) = t2 - t4", "v"),
    CodegenQuantity("du", (3,), "Lemma SignsLemma", "u'(theta)", "du"),
    CodegenQuantity("dv", (3,), "Lemma SignsLemma", "v'(theta)", "dv"),
    CodegenQuantity("V", (4,), "eq:MVPreserve", "(V_123, V_234, V_341, V_412)(theta), V_ijk = t_i.(t_j x t_k)", "V"),
    CodegenQuantity("gamma_prime", (), "eq:gammaPrime", "gamma'(theta) = |t1r|/|t4r| V_234/V_123", "gamma_prime"),
]
MECHANISM_QUANTITIES = {q.name: q for q in _MECHANISM}
_SKIP_NODES = ("mechanism", "lattice_dots")  # not arrays

# the list emitted for the bundled designs and by default (explicit, so that a node added
# to the graph does not silently change the committed modules)
DEFAULT_QUANTITIES = (
    "t", "dt", "u", "v", "du", "dv", "V", "gamma_prime", "A", "nu", "B", "Gamma", "Gamma_u0", "Gamma_v0",
    "Lambda", "M_u0", "M_v0", "dM_u0", "dM_v0", "M", "b_pm", "b", "K_u0", "K_v0", "omega_map", "KK",
)


def catalogue() -> dict:
    """name -> CodegenQuantity for every quantity that can be generated."""
    out = dict(MECHANISM_QUANTITIES)
    for name, nd in NODES.items():
        if name not in _SKIP_NODES and name not in out:
            out[name] = CodegenQuantity(name, tuple(nd.shape), nd.label, nd.description)
    return out


def check_names(names):
    cat = catalogue()
    unknown = [n for n in names if n not in cat]
    if unknown:
        import difflib

        hints = []
        for n in unknown:
            close = difflib.get_close_matches(n, list(cat), n=2)
            hints.append(f"'{n}'" + (f" (did you mean {', '.join(close)}?)" if close else ""))
        raise ValueError(f"unknown quantity {', '.join(hints)}; known: {', '.join(cat)}")
    if len(set(names)) != len(names):
        raise ValueError(f"quantity listed twice: {names}")


def _flatten(value):
    if isinstance(value, (list, tuple)):
        return [y for x in value for y in _flatten(x)]
    if hasattr(value, "expr"):  # SymElem
        return [value.expr]
    return [sp.sympify(value)]


def _combined(K: Stiffness, tower):
    """sum_k b_k P_k for terms of any size (Stiffness.combined assumes 4x4; KK is 6x6)."""
    out = None
    for k, P in K.terms.items():
        bk = _modulus(K.moduli[k], tower)
        part = [[bk * x for x in row] for row in P]
        out = part if out is None else [[a + b for a, b in zip(r1, r2)] for r1, r2 in zip(out, part)]
    return out


def build(graph, q: CodegenQuantity) -> list:
    """The flat (row-major) list of SymPy expressions of quantity ``q`` (symbolic graph)."""
    if q.mechanism_attr is not None:
        value = getattr(graph["mechanism"], q.mechanism_attr)
        if isinstance(value, dict):  # V: (1,2,3), (2,3,4), (3,4,1), (4,1,2)
            value = [value[k] for k in ((1, 2, 3), (2, 3, 4), (3, 4, 1), (4, 1, 2))]
    else:
        value = graph[q.name]
        if isinstance(value, Stiffness):
            value = _combined(value, graph["mechanism"].tower)
    flat = _flatten(value)
    if len(flat) != q.size:
        raise ValueError(f"quantity {q.name}: expected {q.size} entries for shape {q.shape}, got {len(flat)}")
    return flat
