"""Safe parsing of DESIGN strings and TOML design files.

A DESIGN string is one builder call (keyword or positional arguments)::

    miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)
    eggbox(l=1, w=1, alpha=2*pi/3)                  # optional fold=...
    vectors(t1=[1, 0, 1/2], t2=[...], t3=[...], t4=[...], frame="check")   # or "auto"
    sector_angles(angles=[pi/2, pi/2, pi/2, 3*pi/5], lengths=[1, 1, 1, 1], fold=pi/5, branch=1)

Values are built directly from the ``ast`` tree (no eval/sympify): integers
(exact), float literals (make the design inexact), ``pi``, ``E``, ``+ - * / **``
(``1/3`` stays a Rational), unary ``+ -`` and ``sqrt sin cos tan asin acos atan
Rational``. Lists are only allowed as vector arguments, strings only as ``frame``.

Alternatively the text is the path of a ``.toml`` file, in one of two forms::

    preset = "miura"          # or "eggbox", "sector_angles" (also "vectors")
    [parameters]              # optional; missing parameters take the builder default
    l = 1
    w = 1
    alpha = "2*pi/3"          # strings use the same safe expression parser
    fold = "pi/6"

    [vectors]
    t1 = ["sqrt(2)/2", 0, "sqrt(2)/2"]
    t2 = [0, "sqrt(2)/2", "-sqrt(2)/2"]
    t3 = ["-sqrt(2)/2", 0, "sqrt(2)/2"]
    t4 = [0, "-sqrt(2)/2", "-sqrt(2)/2"]
    frame = "check"           # optional

TOML integers are exact, TOML floats become ``sp.Float``. Malformed input raises
:class:`ParseError` naming the problem and its place (0-based column in the
stripped input, as in the AST; file and key for TOML). A :class:`DesignError`
from a builder (invalid geometry) propagates unchanged. Resource limits: input
length, integer-literal digits, exponent size and exact-power size (MAX_* below).
"""

from __future__ import annotations

import ast
import difflib
import math
import tomllib
from pathlib import Path

import sympy as sp

from origami_sym.designs import presets
from origami_sym.designs.design import Design
from origami_sym.designs.syntax import DESIGN_SYNTAX_HELP  # noqa: F401 - where callers found it
from origami_sym.errors import ParseError

MAX_TEXT_LENGTH = 10_000
MAX_INT_DIGITS = 100
MAX_EXPONENT = 1000
MAX_POWER_BITS = 100_000  # estimated size of an exact power, blocks (2**1000)**1000 etc.
MAX_FILE_BYTES = 1_000_000
# any exact rational built by + - * / (e.g. a long product of 99-digit literals): about 3000
# digits, below Python's int-to-str limit (4300 digits) that printing a design would hit
MAX_NUMBER_BITS = 10_000


_NAMES = {"pi": sp.pi, "E": sp.E}


# name -> (function, allowed numbers of arguments)
_FUNCTIONS = {name: (getattr(sp, name), (1,)) for name in ("sqrt", "sin", "cos", "tan", "asin", "acos", "atan")}
_FUNCTIONS["Rational"] = (sp.Rational, (1, 2))

_BINOPS = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b,
           ast.Mult: lambda a, b: a * b, ast.Div: lambda a, b: a / b}
_NODE_NAMES = {ast.Attribute: "attribute access", ast.Subscript: "subscripts (indexing)",
               ast.Lambda: "lambda expressions", ast.ListComp: "comprehensions", ast.SetComp: "comprehensions",
               ast.DictComp: "comprehensions", ast.GeneratorExp: "comprehensions", ast.Starred: "'*' unpacking",
               ast.BinOp: "operator", ast.UnaryOp: "operator"}

# Argument kinds of the builders.
SCALAR, VEC3, LIST4, FRAME, BRANCH = "scalar", "vec3", "list4", "frame", "branch"


def _sector_angles(angles, **kwargs):
    return presets.from_sector_angles(angles, **kwargs)


# design name -> (builder, ((parameter, kind), ...) in positional order, required parameters)
_BUILDERS = {
    "miura": (presets.miura, (("l", SCALAR), ("w", SCALAR), ("alpha", SCALAR), ("fold", SCALAR)), ()),
    "eggbox": (presets.eggbox, (("l", SCALAR), ("w", SCALAR), ("alpha", SCALAR), ("fold", SCALAR)), ()),
    "vectors": (presets.vectors, (("t1", VEC3), ("t2", VEC3), ("t3", VEC3), ("t4", VEC3), ("frame", FRAME)),
                ("t1", "t2", "t3", "t4")),
    "sector_angles": (_sector_angles, (("angles", LIST4), ("lengths", LIST4), ("fold", SCALAR),
                                       ("branch", BRANCH)), ("angles",)),
}


def _at(node):
    """' at column N' (0-based, as in the AST) for a node; '' for TOML values."""
    if not isinstance(node, ast.AST) or not hasattr(node, "col_offset"):
        return ""
    line = f"line {node.lineno}, " if getattr(node, "lineno", 1) > 1 else ""
    return f" at {line}column {node.col_offset}"


def _suggest(name, choices):
    close = difflib.get_close_matches(name, choices, n=1)
    return f"did you mean '{close[0]}'?" if close else f"expected one of {', '.join(choices)}"


def _disallowed(node, hint=""):
    """ParseError for a node outside the whitelist, quoting (up to 40 characters of) it."""
    what = _NODE_NAMES.get(type(node), f"{type(node).__name__} expressions")
    return ParseError(f"{what} ('{ast.unparse(node)[:40]}') not allowed{_at(node)}{hint}")


def _parse(text):
    """ast.parse in eval mode, with every failure turned into a ParseError."""
    if not isinstance(text, str):
        raise ParseError(f"expected a string, got {type(text).__name__}")
    if len(text) > MAX_TEXT_LENGTH:
        raise ParseError(f"input is {len(text)} characters long; the limit is {MAX_TEXT_LENGTH}")
    if not text.strip():
        raise ParseError("empty input")
    try:
        return ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        col = max((exc.offset or 1) - 1, 0)
        line = f"line {exc.lineno}, " if (exc.lineno or 1) > 1 else ""
        shown = text.strip()  # echo short printable one-line input with a caret under the error
        caret = f"\n  {shown}\n  {' ' * col}^" if shown.isprintable() and len(shown) <= 200 else ""
        raise ParseError(f"syntax error at {line}column {col}: {exc.msg}{caret}") from None
    except ValueError as exc:  # e.g. null bytes
        raise ParseError(f"cannot parse input: {exc}") from None
    except (MemoryError, RecursionError):
        raise ParseError("cannot parse input: it is too deeply nested") from None


def _number(value, node=None):
    """sp.Integer / sp.Float from a Python int / float literal (bools are rejected by the callers)."""
    if isinstance(value, int):
        if abs(value) >= 10**MAX_INT_DIGITS:
            raise ParseError(f"integer literal{_at(node)} has more than {MAX_INT_DIGITS} digits")
        return sp.Integer(value)
    if not math.isfinite(value):
        raise ParseError(f"float literal{_at(node)} is not finite ({value})")
    return sp.Float(value)


def _power(base, exp, node):
    """base**exp, refusing exponents beyond MAX_EXPONENT and exact powers that would be huge."""
    if exp.is_number and not exp.has(sp.zoo, sp.oo, sp.S.NegativeInfinity, sp.nan):
        try:
            mag = abs(complex(sp.N(exp, 15)))
        except (TypeError, ValueError):
            raise ParseError(f"cannot bound the exponent{_at(node)}") from None
        if mag > MAX_EXPONENT:
            raise ParseError(f"exponent {exp}{_at(node)} exceeds the limit |exponent| <= {MAX_EXPONENT}")
        # exact rationals inside the base grow ~linearly in bits with the exponent
        bits = max((max(abs(r.p).bit_length(), r.q.bit_length()) for r in base.atoms(sp.Rational)), default=1)
        if bits * mag > MAX_POWER_BITS:
            raise ParseError(f"power{_at(node)} would produce a number with about {int(bits * mag)} bits; "
                             f"the limit is {MAX_POWER_BITS}")
    return base**exp


def _sized(expr, node):
    """``expr``, unless one of its exact rationals exceeds MAX_NUMBER_BITS."""
    bits = max((max(abs(r.p).bit_length(), r.q.bit_length()) for r in expr.atoms(sp.Rational)), default=1)
    if bits > MAX_NUMBER_BITS:
        raise ParseError(f"expression{_at(node)} produces an exact number with {bits} bits "
                         f"(about {int(bits * 0.30103)} digits); the limit is {MAX_NUMBER_BITS} bits")
    return expr


def _eval(node):
    """Build the SymPy value of a scalar expression node (whitelist only)."""
    if isinstance(node, ast.Constant):
        value = node.value
        if type(value) in (int, float):  # not bool
            return _number(value, node)
        if isinstance(value, str):
            raise ParseError(f"string {value!r}{_at(node)} not allowed here; strings are only allowed "
                             'as frame="check" or frame="auto" of vectors(...)')
        raise ParseError(f"constant {value!r}{_at(node)} not allowed; use integers, fractions or floats")
    if isinstance(node, ast.Name):
        if node.id in _NAMES:
            return _NAMES[node.id]
        if node.id in _FUNCTIONS:
            raise ParseError(f"function '{node.id}'{_at(node)} must be called, e.g. {node.id}(2)")
        raise ParseError(f"unknown name '{node.id}'{_at(node)}; allowed: {', '.join(_NAMES)}")
    if isinstance(node, ast.BinOp):
        left, right = _eval(node.left), _eval(node.right)
        if isinstance(node.op, ast.Pow):
            return _sized(_power(left, right, node), node)
        if type(node.op) in _BINOPS:
            return _sized(_BINOPS[type(node.op)](left, right), node)
        raise _disallowed(node, "; use + - * / **")
    if isinstance(node, ast.UnaryOp):
        if isinstance(node.op, (ast.UAdd, ast.USub)):
            value = _eval(node.operand)
            return -value if isinstance(node.op, ast.USub) else value
        raise _disallowed(node, "; use unary + or -")
    if isinstance(node, ast.Call):
        if not isinstance(node.func, ast.Name):
            raise _disallowed(node.func)
        name = node.func.id
        if name not in _FUNCTIONS:
            raise ParseError(f"unknown function '{name}'{_at(node)}; allowed: {', '.join(_FUNCTIONS)}")
        if node.keywords:
            raise ParseError(f"function '{name}'{_at(node)} takes no keyword arguments")
        func, nargs = _FUNCTIONS[name]
        if len(node.args) not in nargs:
            raise ParseError(f"function '{name}'{_at(node)} takes {' or '.join(map(str, nargs))} "
                             f"argument(s), got {len(node.args)}")
        args = [_eval(a) for a in node.args]  # a Starred arg is rejected here
        if name == "Rational" and not all(isinstance(a, sp.Rational) for a in args):
            raise ParseError(f"Rational(){_at(node)} takes integers or fractions, e.g. Rational(1, 3)")
        return func(*args)
    if isinstance(node, (ast.List, ast.Tuple)):
        raise ParseError(f"a list{_at(node)} is only allowed as a vector argument (t1..t4, angles, lengths)")
    raise _disallowed(node)


def _checked(expr, what):
    if expr.has(sp.zoo, sp.oo, sp.S.NegativeInfinity, sp.nan):
        raise ParseError(f"{what} is not finite ({expr}); check for a division by zero")
    if expr.is_real is False:
        raise ParseError(f"{what} is not a real number ({expr})")
    return expr


def _scalar(value, what):
    """A finite real SymPy number from an AST node or a TOML value (int, float, expression string)."""
    try:
        if isinstance(value, ast.AST):
            expr = _eval(value)
        elif isinstance(value, str):
            expr = _eval(_parse(value).body)
        elif isinstance(value, bool):
            raise ParseError(f"{what} must be a number, got a boolean")
        elif isinstance(value, (int, float)):
            expr = _number(value)
        else:
            raise ParseError(f"{what} must be a number or an expression string, got {type(value).__name__}")
    except RecursionError:
        raise ParseError(f"{what} is too deeply nested") from None
    return _checked(expr, what)


def _convert(value, kind, what):
    """The builder argument of the given kind from an AST node or a TOML value."""
    if kind in (VEC3, LIST4):
        size = 3 if kind == VEC3 else 4
        if isinstance(value, (ast.List, ast.Tuple)):
            items = value.elts
        elif isinstance(value, list):
            items = value
        else:
            raise ParseError(f"{what}{_at(value)} must be a list of {size} numbers, e.g. "
                             f"{'[1, 0, 1/2]' if size == 3 else '[pi/2, pi/2, pi/2, pi/2]'}")
        if len(items) != size:
            need = "a crease vector needs exactly 3" if size == 3 else "exactly 4 are needed"
            raise ParseError(f"{what}{_at(value)} has {len(items)} component(s); {need}")
        return [_scalar(x, f"{what}[{i}]") for i, x in enumerate(items)]
    if kind == FRAME:
        frame = value.value if isinstance(value, ast.Constant) else value
        if not isinstance(frame, str) or frame not in ("check", "auto"):
            raise ParseError(f'{what}{_at(value)} must be the string "check" or "auto"')
        return frame
    expr = _scalar(value, what)
    if kind == BRANCH:
        if not expr.is_Integer:
            raise ParseError(f"{what}{_at(value)} must be the integer 1 or -1, got {expr}")
        return int(expr)
    return expr


def _check_unknown(design, name, where=""):
    allowed = [p for p, _ in _BUILDERS[design][1]]
    if name not in allowed:
        close = difflib.get_close_matches(name, allowed, n=1)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        raise ParseError(f"unknown argument '{name}' for {design}{where}; expected {', '.join(allowed)}{hint}")


def _check_missing(design, given):
    missing = [p for p in _BUILDERS[design][2] if p not in given]
    if missing:
        raise ParseError(f"{design}(...) is missing required argument(s) {', '.join(missing)}")


def parse_expression(text: str) -> sp.Expr:
    """A finite real SymPy number from a safe expression string such as ``'2*pi/3'``."""
    if not isinstance(text, str):
        raise ParseError(f"expected a string, got {type(text).__name__}")
    return _scalar(text, "expression")


def parse_design(text: str) -> Design:
    """A :class:`Design` from a DESIGN string or a ``.toml`` file path (see the module docstring)."""
    if isinstance(text, (str, Path)) and str(text).strip().lower().endswith(".toml"):
        return _parse_toml_file(str(text).strip())
    call = _parse(text).body
    if not isinstance(call, ast.Call):
        if isinstance(call, ast.Name) and call.id in _BUILDERS:
            raise ParseError(f"design '{call.id}' needs parentheses, e.g. {call.id}(...)")
        if isinstance(call, (ast.Name, ast.Constant, ast.BinOp, ast.UnaryOp, ast.List, ast.Tuple)):
            raise ParseError("expected a design call such as miura(...), eggbox(...), vectors(...), "
                             "sector_angles(...) or the path of a .toml file")
        raise _disallowed(call)
    if not isinstance(call.func, ast.Name):
        raise _disallowed(call.func)
    design = call.func.id
    if design not in _BUILDERS:
        raise ParseError(f"unknown design '{design}'{_at(call)}; {_suggest(design, list(_BUILDERS))}")
    builder, params, _ = _BUILDERS[design]
    for arg in call.args:
        if isinstance(arg, ast.Starred):
            raise _disallowed(arg)
    if len(call.args) > len(params):
        raise ParseError(f"{design} takes at most {len(params)} positional arguments "
                         f"({', '.join(p for p, _ in params)}), got {len(call.args)}")
    nodes = {param: arg for (param, _), arg in zip(params, call.args)}  # parameter -> AST node
    for kw in call.keywords:
        if kw.arg is None:
            raise ParseError(f"'**' keyword unpacking{_at(kw.value)} not allowed")
        if kw.arg in nodes:
            raise ParseError(f"argument '{kw.arg}' for {design} given twice{_at(kw.value)}")
        _check_unknown(design, kw.arg, _at(kw.value))
        nodes[kw.arg] = kw.value
    kinds = dict(params)
    kwargs = {p: _convert(node, kinds[p], f"argument '{p}'") for p, node in nodes.items()}
    _check_missing(design, kwargs)
    return builder(**kwargs)  # DesignError propagates unchanged


def _parse_toml_file(name):
    path = Path(name).expanduser()
    if not path.is_file():
        raise ParseError(f"design file not found: {name}")
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise ParseError(f"{name}: design file is larger than {MAX_FILE_BYTES} bytes")
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ParseError(f"{name}: invalid TOML: {exc}") from None
    except (RecursionError, MemoryError):
        raise ParseError(f"{name}: invalid design file: it is nested too deeply") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ParseError(f"{name}: cannot read design file: {exc}") from None
    unknown = sorted(set(data) - {"preset", "parameters", "vectors"})
    if unknown:
        raise ParseError(f"{name}: unknown key(s) {', '.join(unknown)}; "
                         "expected preset = ... with [parameters], or a [vectors] table")
    if "vectors" in data:
        if "preset" in data or "parameters" in data:
            raise ParseError(f"{name}: use either a [vectors] table or preset + [parameters], not both")
        design, table_name = "vectors", "vectors"
    elif "preset" in data:
        design, table_name = data["preset"], "parameters"
        if not isinstance(design, str) or design not in _BUILDERS:
            hint = _suggest(design, list(_BUILDERS)) if isinstance(design, str) else "it must be a string"
            raise ParseError(f"{name}: key 'preset': unknown preset {design!r}; {hint}")
    else:
        raise ParseError(f"{name}: missing key 'preset' (or a [vectors] table)")
    table = data.get(table_name, {})
    if not isinstance(table, dict):
        raise ParseError(f"{name}: key '{table_name}' must be a table ([{table_name}])")
    builder, params, _ = _BUILDERS[design]
    kinds = dict(params)
    kwargs = {}
    for key, value in table.items():
        try:
            _check_unknown(design, key)
            kwargs[key] = _convert(value, kinds[key], "value")
        except ParseError as exc:
            raise ParseError(f"{name}: key '{table_name}.{key}': {exc}") from None
    try:
        _check_missing(design, kwargs)
    except ParseError as exc:
        raise ParseError(f"{name}: [{table_name}]: {exc}") from None
    return builder(**kwargs)  # DesignError propagates unchanged
