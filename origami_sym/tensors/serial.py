"""Data-only serialisation of derived values (tower elements, nested lists, exact numbers).

The on-disk cache must never run code from a file, so it stores JSON made of tagged
lists and parses it back with explicit checks (no pickle, no eval, no sympify of file
text):

* ``["Q", num, den]``: an element of Q(s), coefficients as ``[p, q]`` decimal strings
  (lowest degree first); it must be in canonical form (den monic, gcd(num, den) = 1);
* ``["E", k, a, b]``: ``a + b r_k`` with a, b from below level k, ``b != 0``;
* ``["L", [...]]`` / ``["T", [...]]`` lists / tuples, ``["D", {...}]`` dicts with string keys;
* ``["K", {k: terms}, {k: number}]`` a :class:`~origami_sym.tensors.graph.Stiffness`
  (the class is passed in by the caller);
* ``["S", text]``: an exact SymPy number as ``srepr`` text, read back by :func:`parse_srepr`,
  a whitelist walk of the Python syntax tree (Integer, Rational, Add, Mul, Pow and the
  constants pi, E, I; nothing is evaluated).

Anything that does not decode into a canonical element of the given tower raises
:class:`SerialError`: a damaged or foreign entry is rejected, never half-used.
"""

from __future__ import annotations

import ast
import re

import flint
import sympy as sp

from origami_sym.algebra.ratfunc import RatFunc
from origami_sym.algebra.tower import Elem

_INT = re.compile(r"-?[0-9]+\Z")
MAX_SREPR = 100_000  # characters; exact moduli are short expressions


class SerialError(ValueError):
    """A stored value is malformed, not canonical, or does not belong to the tower."""


# encoding ---------------------------------------------------------------------------
def _coeffs(poly):
    return [[str(c.p), str(c.q)] for c in poly.coeffs()]


def _is_stiffness(value):
    # duck-typed: importing tensors.graph here would close the cycle graph -> cache -> serial -> graph
    return isinstance(getattr(value, "terms", None), dict) and isinstance(getattr(value, "moduli", None), dict)


def encode(value):
    """JSON-ready tagged form of a derived value; raises TypeError for anything else."""
    if isinstance(value, Elem):
        if value.k == 0:
            return ["Q", _coeffs(value.a.num), _coeffs(value.a.den)]
        return ["E", value.k, encode(value.a), encode(value.b)]
    if _is_stiffness(value):
        return ["K", {str(k): encode(v) for k, v in value.terms.items()},
                {str(k): encode(v) for k, v in value.moduli.items()}]
    if isinstance(value, tuple):
        return ["T", [encode(x) for x in value]]
    if isinstance(value, list):
        return ["L", [encode(x) for x in value]]
    if isinstance(value, dict) and all(isinstance(k, str) for k in value):
        return ["D", {k: encode(v) for k, v in value.items()}]
    if isinstance(value, sp.Basic) and value.is_number:
        return ["S", sp.srepr(value)]
    raise TypeError(f"cannot serialise a {type(value).__name__}")


# decoding ---------------------------------------------------------------------------
def _int(text):
    if not isinstance(text, str) or not _INT.match(text):
        raise SerialError(f"not an integer: {str(text)[:40]!r}")
    return flint.fmpz(text)


def _poly(coeffs):
    if not isinstance(coeffs, list):
        raise SerialError("polynomial coefficients must be a list")
    out = []
    for pair in coeffs:
        if not (isinstance(pair, list) and len(pair) == 2):
            raise SerialError("a coefficient must be a [p, q] pair")
        p, q = _int(pair[0]), _int(pair[1])
        if q <= 0:
            raise SerialError("a coefficient denominator must be positive")
        out.append(flint.fmpq(p, q))
    poly = flint.fmpq_poly(out)
    if out and poly.degree() != len(out) - 1:
        raise SerialError("polynomial has a zero leading coefficient")
    return poly


def _ratfunc(num, den):
    n, d = _poly(num), _poly(den)
    if d.is_zero():
        raise SerialError("zero denominator")
    canonical = RatFunc(n, d)
    if canonical.num != n or canonical.den != d:
        raise SerialError("rational function not in lowest terms with a monic denominator")
    return canonical


def decode(obj, tower, stiffness=None):
    """The value encoded by :func:`encode`, as elements of ``tower`` (validated); ``stiffness``
    is the class that "K" entries become (``tensors.graph.Stiffness``; without it they are refused)."""
    if not isinstance(obj, list) or not obj or not isinstance(obj[0], str):
        raise SerialError("malformed entry")
    tag = obj[0]
    if tag == "Q" and len(obj) == 3:
        return Elem(tower, 0, _ratfunc(obj[1], obj[2]), None)
    if tag == "E" and len(obj) == 4:
        k = obj[1]
        if not isinstance(k, int) or isinstance(k, bool) or not 1 <= k <= len(tower.levels):
            raise SerialError(f"tower level {k!r} out of range")
        a, b = decode(obj[2], tower, stiffness), decode(obj[3], tower, stiffness)
        if not (isinstance(a, Elem) and isinstance(b, Elem)) or a.k >= k or b.k >= k or b.is_zero():
            raise SerialError("level element not in canonical form")
        return Elem(tower, k, a, b)
    if tag in ("L", "T") and len(obj) == 2 and isinstance(obj[1], list):
        items = [decode(x, tower, stiffness) for x in obj[1]]
        return items if tag == "L" else tuple(items)
    if tag == "D" and len(obj) == 2 and isinstance(obj[1], dict):
        return {k: decode(v, tower, stiffness) for k, v in obj[1].items()}
    if tag == "K" and stiffness is not None and len(obj) == 3 and isinstance(obj[1], dict) \
            and isinstance(obj[2], dict):
        if set(obj[1]) != set(obj[2]) or not all(k in ("1", "2", "3", "4") for k in obj[1]):
            raise SerialError("stiffness terms and moduli disagree")
        return stiffness({int(k): decode(v, tower) for k, v in obj[1].items()},
                         {int(k): decode(v, tower) for k, v in obj[2].items()})
    if tag == "S" and len(obj) == 2 and isinstance(obj[1], str):
        return parse_srepr(obj[1])
    raise SerialError(f"unknown or malformed tag {tag[:10]!r}")


# a whitelist reader for srepr text of exact numbers -----------------------------------
_CONSTANTS = {"pi": sp.pi, "E": sp.E, "I": sp.I, "Half": sp.S.Half, "One": sp.S.One, "Zero": sp.S.Zero,
              "NegativeOne": sp.S.NegativeOne}
_OPS = {"Add": sp.Add, "Mul": sp.Mul, "Pow": sp.Pow}


def parse_srepr(text):
    """An exact SymPy number from ``srepr`` text, by walking its syntax tree (no evaluation
    of the text): only Integer(n), Rational(p, q), Add, Mul, Pow and pi, E, I are accepted."""
    if len(text) > MAX_SREPR:
        raise SerialError("srepr text too long")
    try:
        tree = ast.parse(text, mode="eval")
    except (SyntaxError, RecursionError, MemoryError, ValueError) as exc:
        raise SerialError(f"unreadable number: {type(exc).__name__}") from None
    value = _node(tree.body)
    if not value.is_number:
        raise SerialError("not a number")
    return value


def _node(node):
    if isinstance(node, ast.Name) and node.id in _CONSTANTS:
        return _CONSTANTS[node.id]
    if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "S" \
            and node.attr in _CONSTANTS:
        return _CONSTANTS[node.attr]
    if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and not node.keywords):
        raise SerialError(f"unexpected syntax {type(node).__name__} in a stored number")
    name, args = node.func.id, node.args
    if name in ("Integer", "Rational"):
        ints = [_literal_int(a) for a in args]
        if name == "Integer" and len(ints) == 1:
            return sp.Integer(ints[0])
        if name == "Rational" and len(ints) == 2 and ints[1] != 0:
            return sp.Rational(ints[0], ints[1])
        raise SerialError(f"bad {name} in a stored number")
    if name in _OPS and args:
        return _OPS[name](*[_node(a) for a in args])
    raise SerialError(f"{name!r} is not allowed in a stored number")


def _literal_int(node):
    sign = 1
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        sign, node = -1, node.operand
    if isinstance(node, ast.Constant) and type(node.value) is int:
        return sign * node.value
    raise SerialError("expected an integer literal")
