"""Pass 4 of code generation: emit the module text from a template.

The template holds every fixed line of a generated module; the blocks that vary (constant
table, prelude, kernels, public functions) are rendered from the typed results of the earlier
passes. User text never reaches the output: the design appears only as the canonical
re-serialisation the caller passes in (see :func:`origami_sym.codegen.header.design_line`).
"""

from __future__ import annotations

import string

import mpmath
from sympy.printing.pycode import MpmathPrinter

from origami_sym.codegen.constants import double_double
from origami_sym.codegen.linear import FUNCTIONS
from origami_sym.codegen.plan import constants_read
from origami_sym.codegen.printer import KernelPrinter
from origami_sym.codegen.runtime import RUNTIME

TEMPLATE = string.Template('''\
$header
"""Generated numeric module for design $slug_repr: $design

theta interval (theta-, theta+) = ($end_minus, $end_plus)$exact_ends

Functions (float64, vectorized: theta of any shape -> theta.shape + trailing shape):

$quantity_table

``NAME(theta, outside='raise', rtol=None)``: with rtol, values whose documented error bound
``floor_bound(theta)`` (64 eps + 8 eps/delta, delta = distance to the nearer end) exceeds rtol
are recomputed by the mpmath twin. Each ``NAME`` has an mpmath twin ``NAME_mp(theta, dps=50,
outside='raise')``
(the same kernel run on mpf numbers; object arrays of mpf). ``evaluate(theta)`` /
``evaluate_mp(theta, dps)`` return all of them at once in a dict, sharing intermediates.
theta outside the open interval: IntervalError (a ValueError) with outside='raise' (alias
'error'), NaN with outside='nan'. Non-finite or non-real theta: ValueError. Matrices of the
tensor graph are row-major as in origami_sym.tensors.graph (K = sum_k b_k P_k combined).
Imports NumPy only (mpmath inside the _mp functions). Load with
``origami_sym.codegen.load($slug_repr)`` or import this file by path.
"""

import numpy as _np

SLUG = $slug_repr
DESIGN = $design_repr
GENERATOR_VERSION = $generator_version_repr
SYMPY_VERSION = $sympy_version_repr
INPUT_HASH = $input_hash_repr
DESIGN_SIGNATURE = $signature_repr
INTERVAL = $interval64
INTERVAL_DIGITS = $interval_digits
INTERVAL_EXACT = $interval_exact
QUANTITIES = {$quantity_shapes}
_ENDS64 = $ends64

# -- constants: float64 values (60-digit values rounded once) ---------------------------
_BASE64 = (
$base64
)


def _base_mp(mpmath):
    """The base constants from their exact forms, at the current mpmath precision."""
    return (
$base_mp
    )


def _ends_mp(mpmath):
    """(theta-, theta+) at the current mpmath precision."""
    return (
$ends_mp
    )


def _prelude(B, F):
    """Base constants B plus their theta-free common subexpressions."""
$prelude


$runtime


# -- kernels (one per quantity, and _k_all for evaluate) --------------------------------
$kernels
OPERATIONS = {$operations}


# -- public functions ------------------------------------------------------------------
$functions
def evaluate(theta, outside="raise", rtol=None):
    """All quantities of this module at once (shared intermediates): dict name -> array."""
    return dict(zip(QUANTITIES, _run64(_k_all, $shapes, theta, outside, rtol)))


def evaluate_mp(theta, dps=50, outside="raise"):
    """mpmath twin of evaluate."""
    return dict(zip(QUANTITIES, _run_mp(_k_all, $shapes, theta, dps, outside)))


FUNCTIONS = {$functions_map}
MP_FUNCTIONS = {$mp_functions_map}
__all__ = [$all_names]
''')

FUNCTION_TEMPLATE = string.Template('''\
def $name(theta, outside="raise", rtol=None):
    """$description [$label]; float64 array of shape $trailing.

    rtol: values whose floor_bound(theta) exceeds rtol are computed by the mpmath twin.
    """
    return _run64(_k_$name, ($shape,), theta, outside, rtol)[0]


def ${name}_mp(theta, dps=50, outside="raise"):
    """mpmath twin of $name: object array of mpf (dps digits) of shape $trailing."""
    return _run_mp(_k_$name, ($shape,), theta, dps, outside)[0]

''')


def _float(x):
    return repr(float(x))


def _unpack(pairs, indent, fmt):
    """Lines ``a, b, c = K[1], K[2], K[3]`` (6 names a line) for (name, index) pairs."""
    return [indent + ", ".join(n for n, _ in pairs[i:i + 6]) + " = "
            + ", ".join(fmt.format(j) for _, j in pairs[i:i + 6]) for i in range(0, len(pairs), 6)]


def kernel_text(plan, table, doc) -> str:
    lines = [f"def {plan.name}(theta, O, K, F, B):", f'    """{doc}"""', "    " + ", ".join(FUNCTIONS) + " = F"]
    lines += _unpack([(n, table.index[n]) for n in plan.k_names], "    ", "K[{}]")
    lines += _unpack([(f"B{i}", i) for i in range(plan.n_buffers)], "    ", "B[{}]")
    lines.append("    " + ", ".join(plan.slots) + (" = O" if len(plan.slots) > 1 else ", = O"))
    lines += plan.code
    lines += ["", "", f"{plan.name}.nbuf = {plan.n_buffers}", "", ""]
    return "\n".join(lines)


def _quantity_row(q):
    if q.shape:
        shape = ", ".join(map(str, q.shape)) + ("," if len(q.shape) == 1 else "")
        return f"    {q.name:<12} (..., {shape})  {q.description} [{q.label}]"
    return f"    {q.name:<12} (...)  {q.description} [{q.label}]"


def _prelude_text(cse, table, printer):
    if not cse.prelude:
        return "    return tuple(B)"
    lines = ["    sin, sqrt, pos = F"]
    names = [n for n in constants_read([e for _, e in cse.prelude], cse, table) if table.index[n] < table.n_base]
    lines += _unpack([(n, table.index[n]) for n in names], "    ", "B[{}]")
    lines += [f"    {s.name} = {printer.doprint(e)}" for s, e in cse.prelude]
    lines.append("    return tuple(B) + (" + ", ".join(s.name for s, _ in cse.prelude) + ",)")
    return "\n".join(lines)


def emit_module(*, header, slug, design, signature, quantities, interval, lifter, cse, table, kernels, input_hash,
                generator_version, sympy_version) -> str:
    """The module source. ``kernels``: (per-quantity plans, the evaluate plan)."""
    per_quantity, all_plan = kernels
    mp_printer = MpmathPrinter({"fully_qualified_modules": True, "inline": True})
    printer = KernelPrinter(table.angle_info, cse.rationals)
    digits = [mpmath.nstr(x, 50) for x in (interval.theta_minus, interval.theta_plus)]
    exact_ends = [e.exact for e in (interval.minus, interval.plus)]

    base64 = [f"    {_float(value)},  # {sym.name}" for sym, _, value in lifter.consts]
    base64 += [f"    {', '.join(_float(v) for v in vals)},  # {', '.join(names)}"
               for names, vals, _, _ in table.angle_rows]
    base_mp = [f"        {mp_printer.doprint(exact)},  # {sym.name} = {exact}" for sym, exact, _ in lifter.consts]
    for names, _, (er, epr), exact in table.angle_rows:
        base_mp.append(f"        {mp_printer.doprint(er)}, mpmath.mpf(0),  # {names[0]}, {names[1]}: ({exact}) - 2 pi k")
        base_mp.append(f"        {mp_printer.doprint(epr)}, mpmath.mpf(0),  # {names[2]}, {names[3]}")
    ends_mp = [f"        {mp_printer.doprint(ex) if ex is not None else f'mpmath.mpf({d!r})'},"
               for d, ex in zip(digits, exact_ends)]

    kernel_blocks = [kernel_text(p, table, f"{q.name}: {q.size} entries, {p.n_intermediates} intermediates, "
                                           f"{p.n_operations} array operations.")
                     for q, p in zip(quantities, per_quantity)]
    kernel_blocks.append(kernel_text(all_plan, table, f"All quantities: {all_plan.n_intermediates} intermediates, "
                                                      f"{all_plan.n_operations} array operations."))
    operations = ", ".join(f"{q.name!r}: {p.n_operations}" for q, p in zip(quantities, per_quantity))
    functions = "\n".join(FUNCTION_TEMPLATE.substitute(
        name=q.name, description=q.description, label=q.label, shape=repr(q.shape),
        trailing="theta.shape" + (f" + {q.shape!r}" if q.shape else ""))
        for q in quantities)
    names = [*(q.name for q in quantities), *(f"{q.name}_mp" for q in quantities),
             "evaluate", "evaluate_mp", "floor_bound", "IntervalError"]
    interval_exact = ", ".join("None" if e is None else repr(str(e)) for e in exact_ends)
    return TEMPLATE.substitute(
        header="\n".join(header),
        slug_repr=repr(slug),
        design=design,
        design_repr=repr(design),
        end_minus=digits[0][:22], end_plus=digits[1][:22],
        exact_ends=f" = ({exact_ends[0]}, {exact_ends[1]})" if None not in exact_ends else "",
        quantity_table="\n".join(_quantity_row(q) for q in quantities),
        generator_version_repr=repr(generator_version),
        sympy_version_repr=repr(sympy_version),
        input_hash_repr=repr(input_hash),
        signature_repr=repr(signature),
        interval64=f"({_float(interval.theta_minus)}, {_float(interval.theta_plus)})",
        interval_digits=f"({digits[0]!r}, {digits[1]!r})",
        interval_exact=f"({interval_exact})",
        quantity_shapes=", ".join(f"{q.name!r}: {q.shape!r}" for q in quantities),
        ends64="(" + ", ".join(f"({_float(h)}, {_float(lo)})" for h, lo in
                               (double_double(interval.theta_minus), double_double(interval.theta_plus))) + ")",
        base64="\n".join(base64),
        base_mp="\n".join(base_mp),
        ends_mp="\n".join(ends_mp),
        prelude=_prelude_text(cse, table, printer),
        runtime=RUNTIME.strip("\n"),
        kernels="\n".join(kernel_blocks),
        operations=operations + f", 'evaluate': {all_plan.n_operations}",
        functions=functions,
        shapes="(" + ", ".join(repr(q.shape) for q in quantities) + ("," if len(quantities) == 1 else "") + ")",
        functions_map=", ".join(f"{q.name!r}: {q.name}" for q in quantities),
        mp_functions_map=", ".join(f"{q.name!r}: {q.name}_mp" for q in quantities),
        all_names=", ".join(repr(n) for n in names),
    )
