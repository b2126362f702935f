"""A straight-line program of small SymPy assignments, with lazy forward derivatives in theta.

Parametric kernels take design parameters as arguments, so nothing is constant-folded per
design; instead every step of the construction is one short assignment ``name = expr`` in
earlier names (``let``). ``d(name)`` appends, on demand and memoized, the derivative lines
d name/d theta by the chain rule over the assignments (forward mode), so derivatives never
expand the expressions (no swell, no CSE needed). ``lines_for(outputs)`` keeps only the
assignments an output depends on, in program order: a kernel per quantity evaluates exactly
what that quantity needs.
"""

from __future__ import annotations

import sympy as sp


class Program:
    """Assignments over ``inputs`` (SymPy symbols); ``theta`` is the one differentiated input."""

    def __init__(self, theta, parameters):
        self.theta = theta
        self.parameters = tuple(parameters)
        self.lines = []  # (Symbol, expr), each expr in inputs and earlier symbols
        self._expr = {}
        self._d = {theta: sp.Integer(1), **{p: sp.Integer(0) for p in self.parameters}}

    def let(self, name, expr):
        """Bind ``expr`` to a new symbol ``name`` (returned); a plain number stays inline."""
        expr = sp.sympify(expr)
        if expr.is_Number or expr.is_Symbol:
            return expr
        sym = sp.Symbol(name, real=True)
        if sym in self._expr:
            raise ValueError(f"parametric program: {name} assigned twice")
        self.lines.append((sym, expr))
        self._expr[sym] = expr
        return sym

    def vec(self, name, components):
        return tuple(self.let(f"{name}_{c}", x) for c, x in zip("xyz", components))

    def d(self, x):
        """d x / d theta for an expression in program symbols (derivative lines added as needed)."""
        x = sp.sympify(x)
        if x.is_Number:
            return sp.Integer(0)
        if x in self._d:
            return self._d[x]
        if x in self._expr:
            expr = self._expr[x]
            self._d[x] = self.let(f"d_{x.name}", self._chain(expr))
            return self._d[x]
        return self._chain(x)

    def _chain(self, expr):
        terms = []
        for s in sorted(expr.free_symbols, key=lambda s: s.name):
            ds = self.d(s)
            if ds != 0:
                terms.append(sp.diff(expr, s) * ds)
        return sp.Add(*terms)

    def lines_for(self, outputs):
        """The assignments the ``outputs`` (symbols or expressions) depend on, in program order."""
        need = set()
        stack = [s for o in outputs for s in sp.sympify(o).free_symbols]
        while stack:
            s = stack.pop()
            if s in need or s not in self._expr:
                continue
            need.add(s)
            stack.extend(self._expr[s].free_symbols)
        return [(s, e) for s, e in self.lines if s in need]


# vector helpers on 3-tuples of expressions --------------------------------------------
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def sub(a, b):
    return tuple(x - y for x, y in zip(a, b))


def scale(c, a):
    return tuple(c * x for x in a)
