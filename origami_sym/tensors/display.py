"""Closed forms of derived quantities as SymPy expressions (for `origami-sym show`).

Expressions are in s = tan(theta/2) and the tower's radical symbols; the radicals
are listed with their definitions (each a square root of an expression in the
lower levels), so nothing is hidden and nothing is simplified heuristically.
"""

from __future__ import annotations

import sympy as sp

from origami_sym.algebra.tower import Elem
from origami_sym.kinematics.exact import dot
from origami_sym.tensors.graph import Stiffness


def _kinematic(m, name):
    simple = {"u": m.u, "v": m.v, "du": m.du, "dv": m.dv, "u_sq": m.u_sq, "v_sq": m.v_sq,
              "norm_u": m.norm_u, "u_dot_v": dot(m.u, m.v), "A": m.A, "A_eff": m.A_eff, "nu": m.poisson_ratio,
              "u_dot_du": m.u_dot_du, "v_dot_dv": m.v_dot_dv}
    for i in range(4):
        simple[f"t{i + 1}"] = m.t[i]
        simple[f"dt{i + 1}"] = m.dt[i]
    for ijk in ("123", "234", "341", "412"):
        simple[f"V_{ijk}"] = m.V(tuple(int(c) for c in ijk))
    if name == "gamma":
        return [m.cos_gamma, m.sin_gamma]  # (cos gamma, sin gamma)
    if name not in simple:
        raise KeyError(f"no closed form registered for '{name}'")
    return simple[name]


def _to_expr(value, symbols):
    if isinstance(value, Elem):
        return value.to_sympy(symbols)
    if isinstance(value, (list, tuple)):
        return sp.Matrix([_to_expr(v, symbols) for v in value]) if not isinstance(value[0], (list, tuple)) \
            else sp.Matrix([[_to_expr(x, symbols) for x in row] for row in value])
    return sp.sympify(value)


def closed_form(graph, name):
    """(expression, [(radical symbol, definition), ...]) for a quantity or graph node."""
    m = graph["mechanism"]
    symbols = [lv.symbol for lv in m.tower.levels]
    from origami_sym.tensors.graph import NODES

    if name in NODES and name not in ("mechanism",):
        value = graph.get(name)
    else:
        value = _kinematic(m, name)
    if isinstance(value, Stiffness):
        expr = sum((sp.Symbol(f"b{k}") * _to_expr(P, symbols) for k, P in value.terms.items()), sp.zeros(4, 4)
                   if len(value.terms[next(iter(value.terms))]) == 4 else sp.zeros(6, 6))
        extra = [(sp.Symbol(f"b{k}"), sp.sympify(b)) for k, b in value.moduli.items()]
    else:
        expr, extra = _to_expr(value, symbols), []
    radicals = [(lv.symbol, lv.sign * sp.sqrt(lv.D.to_sympy(symbols), evaluate=False)) for lv in m.tower.levels]
    used = expr.free_symbols if hasattr(expr, "free_symbols") else set()
    # keep the radicals that appear, and everything they depend on
    needed = [r for r in radicals if r[0] in used]
    changed = True
    while changed:
        changed = False
        for sym, definition in radicals:
            if (sym, definition) not in needed and any(sym in d.free_symbols for _, d in needed):
                needed.append((sym, definition))
                changed = True
    order = {lv.symbol: k for k, lv in enumerate(m.tower.levels)}
    needed.sort(key=lambda r: order[r[0]])
    return expr, needed + extra
