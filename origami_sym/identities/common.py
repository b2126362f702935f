"""What the identity modules share: the method strings, the graph-level residual cache,
symbolic 3-vectors and the panel labels of one cell (Sec. 3.2, Fig:oridom).

Paper conventions used throughout (see docs/paper-errata.md for the errata):

* unknowns z = (omega_u0, dtheta_u0, omega_v0, dtheta_v0) in R^8 (the column order of
  B in eq:theKappas1) and kappa = (kappa_1..kappa_4);
* the bent cell (eq:bentBoundaries1, eq:cellwise1-3): y0 = centre, y_i = y0 + l t_i,
  y5 = y1 + l t_{2,+}, y6 = y2 + l t_{3,+}, y7 = y3 + l t_{4,-}, y8 = y4 + l t_{1,-};
* lattice labels (Fig:oridom): x_{i+1,j} - x_{i,j} runs along t1 (and -t3), x_{i,j+1} -
  x_{i,j} along t2 (and -t4), so the panels' corners ((i,j), (i+1,j), (i,j+1),
  (i+1,j+1)) are P1: (y0, y1, y2, y5), P2: (y3, y0, y6, y2), P3: (y7, y4, y3, y0),
  P4: (y4, y8, y0, y1).
"""

from __future__ import annotations

import functools

import sympy as sp

TOWER = "canonical form in the quadratic tower Q(s)[r_1..r_n], s = tan(theta/2)"
KERNEL = ("kernel certificate in the quadratic tower: A K = 0, an explicit inverse of a maximal minor of A "
          "and of a k x k minor of K (X A_minor = I, Y K_minor = I), minors found by exact Gaussian elimination")
EXPAND = "expand/cancel of polynomial identities in generic symbols"

PANELS = ((1, 2), (2, 3), (3, 4), (4, 1))
# panel corners ((i,j), (i+1,j), (i,j+1), (i+1,j+1)) as cell vertex numbers
PANEL_CORNERS = {1: (0, 1, 2, 5), 2: (3, 0, 6, 2), 3: (7, 4, 3, 0), 4: (4, 8, 0, 1)}


def graph_cached(build):
    """Cache a design builder's Residuals on the graph (exact, sampled and perturbed runs share them)."""

    @functools.wraps(build)
    def wrapper(g):
        cache = g.__dict__.setdefault("_identity_cache", {})
        key = id(build)
        if key not in cache:
            cache[key] = build(g)
        return cache[key]

    return wrapper


def shared(g, name, build):
    """An intermediate result several identities of one run use (e.g. eq:compBendEquiv on the unit
    basis), built once per graph: canonical forms are unique, so sharing cannot change a verdict."""
    store = g.__dict__.setdefault("_shared", {})
    if name not in store:
        store[name] = build()
    return store[name]


def svec(name):
    """The generic real 3-vector (name_1, name_2, name_3)."""
    return sp.Matrix(sp.symbols(f"{name}_1:4", real=True))


def free_symbols(items):
    """The free symbols of residual items, sorted by name (the sampled tier draws them)."""
    syms = set()
    for _, a, b in items:
        syms |= sp.sympify(a).free_symbols | sp.sympify(b).free_symbols
    return tuple(sorted(syms, key=str))
