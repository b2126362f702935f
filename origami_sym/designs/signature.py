"""One signature of a design: a canonical re-serialisation of the PARSED design and its hash.

``canonical_text(design)`` writes the design as one ASCII line built only from the parsed
values - the builder label (checked against a fixed alphabet), the reference vectors
t1r..t4r and the source vertex - never from the text the user typed. Every number is
written as a tree of fixed constructors, the way SymPy's ``srepr`` does, with integers in
hexadecimal (exact, and free of Python's int-to-str digit limit) and Floats as their exact
binary value ``F(sign, mantissa, exponent, precision)``:

    origami-sym-design/1 label=miura t_r=[[Q(0x1,0x2),...],...] source=[[...]...]

so no quote, backslash, newline or control character can appear in it, and two designs get
the same text exactly when they have the same numbers. ``design_signature(design)`` is the
SHA-256 hex digest of that text: the single key for caches, generated headers and reports
(as UFL signs forms). The text is deterministic across processes and platforms (SymPy orders
the arguments of Add and Mul canonically).
"""

from __future__ import annotations

import hashlib
import re

import sympy as sp

VERSION = "origami-sym-design/1"
_LABEL = re.compile(r"[a-z][a-z0-9_]{0,39}")
_CONSTANTS = {sp.pi: "pi", sp.E: "E"}


def _hex(n: int) -> str:
    return ("-" if n < 0 else "") + hex(abs(int(n)))


def canonical_number(x) -> str:
    """The constructor tree of one real SymPy number (ASCII, no user text)."""
    x = sp.sympify(x)
    if x.is_Integer:
        return f"I({_hex(x.p)})"
    if x.is_Rational:
        return f"Q({_hex(x.p)},{_hex(x.q)})"
    if x.is_Float:
        sign, man, exp, _bc = x._mpf_
        return f"F({int(sign)},{_hex(man)},{_hex(exp)},{int(x._prec)})"
    if x in _CONSTANTS:
        return _CONSTANTS[x]
    if not x.args:
        raise TypeError(f"no canonical form for the number atom of type {type(x).__name__}")
    name = type(x).__name__
    if not name.isidentifier() or not name.isascii():
        raise TypeError("no canonical form for a non-ASCII SymPy node")
    return f"{name}({','.join(canonical_number(a) for a in x.args)})"


def _vectors(vs) -> str:
    return "[" + ",".join("[" + ",".join(canonical_number(x) for x in t) + "]" for t in vs) + "]"


def canonical_text(design) -> str:
    """One ASCII line that determines the design's numbers (see the module docstring)."""
    label = design.label if isinstance(design.label, str) and _LABEL.fullmatch(design.label) else \
        "x" + hashlib.sha256(str(design.label).encode("utf-8", "backslashreplace")).hexdigest()[:16]
    source = "none" if design.source is None else _vectors(design.source)
    return f"{VERSION} label={label} t_r={_vectors(design.t_r)} source={source}"


def design_signature(design) -> str:
    """SHA-256 hex digest of :func:`canonical_text`."""
    return hashlib.sha256(canonical_text(design).encode("ascii")).hexdigest()
