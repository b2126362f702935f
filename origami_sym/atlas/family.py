"""A preset family with free parameters: ``"miura(l=1, w=W, alpha=A, fold=F)"``.

The text is a DESIGN call (the syntax of :func:`origami_sym.designs.parse.parse_design`) whose
arguments are either constant expressions (parsed by the same safe whitelist parser) or the
bare name of a free parameter (an identifier that is not ``pi`` or ``E``). The same free name
may appear in several places (e.g. ``lengths=[L, 1, L, 1]``). The family maps to one of the
parametric generated modules (:mod:`origami_sym.codegen.parametric_families`):
``eggbox(...)`` without ``fold`` is the symmetric Eggbox.
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass

import sympy as sp

from origami_sym.errors import ParseError

_CONSTANT_NAMES = {"pi", "E"}
_FREE = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,31}")
_RESERVED_COLUMNS = {"theta", "theta_fraction", "valid", "reason", "theta_minus", "theta_plus", "theta_minus_error",
                     "theta_plus_error", "design", "signature", "error", "inside", "euclidean", "design_index", "theta_index"}

# builder -> (parametric family, {argument: default}); list arguments expand to several parameters
_PRESETS = {
    "miura": ("miura", {"l": "1", "w": "1", "alpha": "2*pi/3", "fold": "pi/6"}),
    "eggbox": ("eggbox", {"l": "1", "w": "1", "alpha": "2*pi/3", "fold": None}),
    "sector_angles": ("sector_angles", {"angles": None, "lengths": ["1", "1", "1", "1"], "fold": "pi/6",
                                        "branch": "1"}),
}
_LISTS = {"angles": ("a12", "a23", "a34", "a41"), "lengths": ("l1", "l2", "l3", "l4")}


@dataclass(frozen=True)
class FamilySpec:
    """A parsed family: the parametric module, and each module parameter as a constant or a free name."""

    text: str
    family: str  # parametric family (module generated/parametric_<family>.py)
    bindings: tuple  # ((module parameter, ("const", float) | ("free", name)), ...) in module order
    constants_exact: tuple  # ((module parameter, exact text), ...) for the constants

    @property
    def free(self) -> tuple:
        """Free parameter names in order of first appearance."""
        return tuple(dict.fromkeys(v for _, (kind, v) in self.bindings if kind == "free"))

    def values(self, columns: dict) -> list:
        """The module's parameter arrays from ``columns`` (free name -> array)."""
        return [columns[v] if kind == "free" else v for _, (kind, v) in self.bindings]

    def design_text(self, point: dict) -> str:
        """The DESIGN text of one point (free name -> float), parseable by parse_design (floats)."""
        # every value as the float the kernels used: the design is the same point, and a design
        # mixing floats with exact radicals makes the presets' canonical forms very slow
        vals = {p: repr(float(point[v]) if kind == "free" else float(v)) for p, (kind, v) in self.bindings}
        if self.family == "miura":
            return f"miura(l={vals['l']}, w={vals['w']}, alpha={vals['alpha']}, fold={vals['fold']})"
        if self.family == "eggbox":
            return f"eggbox(l={vals['l']}, w={vals['w']}, alpha={vals['alpha']}, fold={vals['fold']})"
        if self.family == "eggbox_symmetric":
            return f"eggbox(l={vals['l']}, w={vals['w']}, alpha={vals['alpha']})"
        vals["branch"] = str(int(float(vals["branch"])))
        a = ", ".join(vals[k] for k in _LISTS["angles"])
        ln = ", ".join(vals[k] for k in _LISTS["lengths"])
        return f"sector_angles(angles=[{a}], lengths=[{ln}], fold={vals['fold']}, branch={vals['branch']})"


def _value(node, text, where):
    """("free", name) for a bare non-constant name, else ("const", exact text)."""
    if isinstance(node, ast.Name) and node.id not in _CONSTANT_NAMES:
        if not _FREE.fullmatch(node.id) or node.id in _RESERVED_COLUMNS:
            raise ParseError(f"free parameter name '{node.id}' in {where} is reserved or too long; "
                             "use another name (letters, digits, _)")
        return ("free", node.id)
    from origami_sym.designs.parse import parse_expression

    segment = ast.get_source_segment(text, node)
    try:
        value = parse_expression(segment)
    except ParseError as exc:
        raise ParseError(f"{where}: {exc}") from None
    return ("const", value)


def _default(text):
    from origami_sym.designs.parse import parse_expression

    return parse_expression(text)


def parse_family(text: str) -> FamilySpec:
    """Parse ``text``; ParseError names what is wrong (unknown builder, argument, bad expression)."""
    if not isinstance(text, str) or not text.strip():
        raise ParseError("a FAMILY is a design call with free parameters, e.g. "
                         "\"miura(l=1, w=W, alpha=A, fold=F)\"")
    if len(text) > 2000:
        raise ParseError("FAMILY text longer than 2000 characters")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ParseError(f"FAMILY is not a call expression: {exc.msg}") from None
    call = tree.body
    text = text.strip()
    if not (isinstance(call, ast.Call) and isinstance(call.func, ast.Name)):
        raise ParseError("FAMILY must be a call such as miura(...), eggbox(...) or sector_angles(...)")
    name = call.func.id
    if name not in _PRESETS:
        raise ParseError(f"no parametric family '{name}': sweeps support {', '.join(_PRESETS)}")
    family, defaults = _PRESETS[name]
    if call.args:
        raise ParseError(f"{name}(...) in a FAMILY takes keyword arguments only ({', '.join(defaults)})")
    given = {}
    for kw in call.keywords:
        if kw.arg is None or kw.arg not in defaults:
            raise ParseError(f"{name}(...) has no argument '{kw.arg}'; arguments: {', '.join(defaults)}")
        if kw.arg in given:
            raise ParseError(f"argument '{kw.arg}' given twice")
        given[kw.arg] = kw.value
    bindings = {}
    for arg, default in defaults.items():
        if arg in _LISTS:
            if arg not in given and default is None:
                raise ParseError(f"{name}(...) needs {arg}=[..4 values..]")
            node = given.get(arg)
            items = default if node is None else None
            if node is not None:
                if not isinstance(node, (ast.List, ast.Tuple)) or len(node.elts) != 4:
                    raise ParseError(f"{arg} must be a list of 4 values")
                items = node.elts
            for sub, item in zip(_LISTS[arg], items):
                bindings[sub] = (("const", _default(item)) if isinstance(item, str)
                                 else _value(item, text, f"{arg} entry {sub}"))
        elif arg in given:
            bindings[arg] = _value(given[arg], text, f"argument '{arg}'")
        elif default is not None:
            bindings[arg] = ("const", _default(default))
    if family == "eggbox" and "fold" not in given:
        family = "eggbox_symmetric"
        bindings.pop("fold", None)
    from origami_sym.codegen.parametric_families import FAMILIES

    order = FAMILIES[family].parameters
    exact = tuple((p, str(v)) for p, (k, v) in ((p, bindings[p]) for p in order) if k == "const")
    resolved = []
    for p in order:
        kind, v = bindings[p]
        if kind == "const":
            v = float(sp.N(v, 30))
        resolved.append((p, (kind, v)))
    return FamilySpec(text, family, tuple(resolved), exact)
