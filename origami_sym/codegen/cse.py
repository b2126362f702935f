"""Pass 2 of code generation: ONE common-subexpression elimination over all outputs.

``sympy.cse`` runs with ``order="none"``: canonical ordering walks the shared DAG as a tree,
which is exponential here; the argument order of SymPy expressions is itself canonical, so the
result is deterministic (tested across PYTHONHASHSEED values). The pass then splits the
intermediates into the theta-free prelude (evaluated once per module) and the theta-dependent
ones, and names the non-dyadic rationals that rebuilding expressions inside cse can form.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from origami_sym.codegen.printer import is_dyadic
from origami_sym.kinematics.symbolic import THETA


@dataclass(frozen=True)
class CSEResult:
    reps: list  # (Symbol x<i>, expression) in dependency order
    reduced: list  # the outputs in terms of the intermediates, flattened over quantities
    prelude: list  # the theta-free (Symbol, expression) pairs of reps
    dep_theta: dict  # Symbol -> does it depend on theta (directly or through intermediates)
    rep_deps: dict  # Symbol -> the intermediates it uses, in order
    order: dict  # Symbol -> position in reps
    rationals: dict  # non-dyadic |q| -> name of the constant that holds it


def common_subexpressions(lifted, lifter) -> CSEResult:
    """CSE of the lifted outputs (a list of lists); ``lifter`` names the new rationals."""
    flat = [e for ex in lifted for e in ex]
    reps, reduced = sp.cse(flat, symbols=sp.numbered_symbols("x"), order="none")
    rep_syms = {s for s, _ in reps}
    dep_theta, rep_deps = {}, {}
    for sym, ex in reps:
        fs = ex.free_symbols
        rep_deps[sym] = sorted((s for s in fs if s in rep_syms), key=lambda s: int(s.name[1:]))
        dep_theta[sym] = THETA in fs or any(dep_theta[s] for s in rep_deps[sym])
    prelude = [(s, e) for s, e in reps if not dep_theta[s]]
    order = {s: i for i, (s, _) in enumerate(reps)}

    # rebuilding expressions inside cse can form new rational coefficients (2*x/(3*y) ->
    # 2/3 * x/y): those that are not exact in binary become named constants as well
    rationals = {}
    for ex in [e for _, e in reps] + list(reduced):
        for q in sorted(ex.atoms(sp.Rational), key=lambda r: (r.q, r.p)):
            if not (q.is_Integer or is_dyadic(q)):
                rationals.setdefault(abs(q), lifter.const(abs(q)).name)
    return CSEResult(reps, list(reduced), prelude, dep_theta, rep_deps, order, rationals)
