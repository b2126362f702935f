"""The quantities the code generator can emit: the generable entries of the one registry.

Mechanism quantities (registry field ``symbolic``) are read from the symbolic mechanism (the
graph's ``mechanism`` node); every other generable name is a node of the tensor graph and is
derived through the graph (so only its dependencies are derived). Stiffness nodes (``K_u0``,
``K_v0``, ``KK``) are emitted combined, K = sum_k b_k P_k.
"""

from __future__ import annotations

import sympy as sp

from origami_sym.kinematics.quantities import QUANTITIES
from origami_sym.tensors.graph import Stiffness, _modulus

# the list emitted for the bundled designs and by default (explicit, so that a quantity added
# to the registry does not silently change the committed modules)
DEFAULT_QUANTITIES = (
    "t", "dt", "u", "v", "du", "dv", "V", "gamma_prime", "A", "nu", "B", "Gamma", "Gamma_u0", "Gamma_v0",
    "Lambda", "M_u0", "M_v0", "dM_u0", "dM_v0", "M", "b_pm", "b", "K_u0", "K_v0", "omega_map", "KK",
)


def catalogue() -> dict:
    """name -> registry Quantity for every quantity that can be generated."""
    return {name: q for name, q in QUANTITIES.items() if q.generable}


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


def build(graph, q) -> list:
    """The flat (row-major) list of SymPy expressions of quantity ``q`` (symbolic graph)."""
    if q.symbolic is not None:
        value = getattr(graph["mechanism"], q.symbolic)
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
