"""Parametric generated modules: kernels with the design parameters as explicit arguments.

``generated/parametric_<family>.py`` holds, for one preset family of
:mod:`origami_sym.codegen.parametric_families`, NumPy kernels ``NAME(theta, *parameters)`` in the
documented argument order ``ARGUMENTS = ("theta", <family parameters>)`` (as PyDy's generated
ODE functions take state, then parameters), vectorized over theta and parameters together
(all arguments broadcast), plus the validity of each parameter point (the named conditions of
:class:`~origami_sym.designs.design.Design`), the interval ends (closed forms for Miura and
Eggbox, the certified solve of the event structure for sector angles, with error bounds) and the theta-free moduli. Nothing is
imported at run time but NumPy.

Passes, as for the per-design modules: the family's straight-line program (with forward
derivatives) -> pruning per kernel -> printing -> the module from a template, with the same
kind of header (generator version, SymPy version, input hash of the program text, no
timestamps). ``check_parametric(directory)`` regenerates and diffs (``generate --check``).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import sympy as sp
from sympy.printing.numpy import NumPyPrinter

from origami_sym.codegen.parametric_families import FAMILIES, QUANTITY_DOC, REFERENCE_DOC, STIFFNESS, STRUCTURE, build
from origami_sym.codegen.parametric_runtime import RUNTIME

PARAMETRIC_VERSION = "1.0"
PREFIX = "parametric_"


class _Printer(NumPyPrinter):
    """numpy.* calls; x**-1 as a division and Max as nested numpy.maximum (no functools)."""

    def __init__(self):
        super().__init__({"fully_qualified_modules": True})

    def _print_Pow(self, expr, rational=False):
        b, e = expr.args
        if e == -1:
            return f"(1/{self.parenthesize(b, 1000)})"
        if e.is_Integer and e < 0:
            return f"(1/{self.parenthesize(b, 1000)}**{-e})"
        return super()._print_Pow(expr, rational=rational)

    def _print_Max(self, expr):
        args = sorted(expr.args, key=sp.default_sort_key)
        text = self._print(args[0])
        for a in args[1:]:
            text = f"numpy.maximum({text}, {self._print(a)})"
        return text


@dataclass
class ParametricModule:
    family: str
    source: str

    @property
    def slug(self):
        return PREFIX + self.family

    @property
    def filename(self):
        return f"{self.slug}.py"


def _kernel(name, prog, args, outputs, printer):
    lines = prog.lines_for(outputs)
    body = [f"    {s.name} = {printer.doprint(e)}" for s, e in lines]
    ret = ", ".join(printer.doprint(sp.sympify(o)) for o in outputs)
    doc = f'    """{len(lines)} assignments."""'
    return "\n".join([f"def {name}({', '.join(args)}):", doc, *body, f"    return {ret}", ""])


def generate_parametric(family_name: str) -> ParametricModule:
    family = FAMILIES[family_name]
    prog, params, out = build(family)
    printer = _Printer()
    args = ["theta", *family.parameters]
    quantities = list(QUANTITY_DOC)
    checks = family.checks(params)
    program_text = "\n".join(f"{s.name} = {sp.srepr(e)}" for s, e in prog.lines)
    program_text += "\n" + "\n".join(f"{m} | {sp.srepr(c)}" for m, c in checks)
    ihash = hashlib.sha256(f"{PARAMETRIC_VERSION}\n{family.name}\n{args}\n{program_text}".encode()).hexdigest()
    # validity margins become outputs of the reference kernel
    margin_names = []
    for k, (_msg, margin) in enumerate(checks):
        margin_names.append(f"check_{k}")
        out[f"check_{k}"] = prog.let(f"check_{k}", margin)
    kernels = []
    for q in quantities:
        kernels.append(_kernel(f"_k_{q}", prog, args, [out[q]], printer))
    kernels.append(_kernel("_k_all", prog, args, [out[q] for q in quantities], printer))
    # the four K eigenvalues in one pass: the mechanism, the gauge frame and omega are shared
    kernels.append(_kernel("_k_stiffness", prog, args, [out[q] for q in STIFFNESS], printer))
    reference = [*REFERENCE_DOC, *margin_names]
    kernels.append(_kernel("_k_reference", prog, args, [out[r] for r in reference], printer))
    kernels.append(_kernel("_k_events", prog, args, [out[q] for q in ("V_123", "V_234", "V_341", "V_412", "delta_rel")],
                           printer))
    kernels.append(_kernel("_k_structure", prog, args, [out[q] for q in STRUCTURE], printer))
    if family.interval is not None:
        kernels.append(_kernel("_k_interval", prog, args, [out["theta_minus"], out["theta_plus"]], printer))
    reasons = [m for m, _ in checks]
    reasons += [
        "input: no crease t2 has these sector angles a12, a23 with the given fold of t4",
        "eq:bravaisConstraints: u0 = t1r - t3r and v0 = t2r - t4r are parallel",
        *[f"eq:tangentsConstraints: t{i}r . (t{j}r x t{k}r) = 0: creases t{i}, t{j}, t{k} are coplanar"
          for i, j, k in ((1, 2, 3), (2, 3, 4), (3, 4, 1), (4, 1, 2))],
        "eq:selfConstraint: panels conv(0, t1r, t2r) and conv(0, t3r, t4r) intersect away from the vertex",
        "eq:selfConstraint: panels conv(0, t1r, t4r) and conv(0, t2r, t3r) intersect away from the vertex",
    ]
    header = [
        "# Generated by origami_sym.codegen.parametric -- DO NOT EDIT. Regenerate: origami-sym generate",
        "# kind: parametric",
        f"# generator-version: {PARAMETRIC_VERSION}",
        f"# sympy-version: {sp.__version__}",
        f"# input-hash: sha256:{ihash}",
        f"# slug: {PREFIX}{family.name}",
        f"# family: {family.name}",
        f"# quantities: {' '.join(quantities)}",
    ]
    doc_rows = "\n".join(f"    {q:<16} {d} [{label}]" for q, (d, label) in QUANTITY_DOC.items())
    text = "\n".join([
        *header,
        f'"""Parametric kernels for the {family.name} family: {family.description}.',
        "",
        f"Every kernel takes ARGUMENTS = {tuple(args)!r} (in this order; all broadcast",
        "together, float64) and returns an array of the broadcast shape. A point of the family is",
        f"the design {family.preset_call}.",
        "",
        "Quantities (``NAME(theta, *parameters)`` or ``evaluate(names, theta, *parameters)``):",
        "",
        doc_rows,
        "",
        "``validity(*parameters)``: 0 where the design is valid, else 1 + index into REASONS (the first",
        "violated condition, in the order Design validation checks them); ``interval(*parameters)``:",
        "(theta-, theta+)" + (" in closed form;" if family.interval is not None else " by the certified solve;"),
        "``interval_with_errors(*parameters)``: the ends with their error bounds and the code of an",
        "uncertified end (INTERVAL_REASONS); ``interval_solve``: the certified solve for any family.",
        "``reference(*parameters)``: theta-free values of the reference vertex. NumPy only.",
        '"""',
        "",
        "import numpy",
        "",
        f"FAMILY = {family.name!r}",
        f"ARGUMENTS = {tuple(args)!r}",
        f"PARAMETERS = {tuple(family.parameters)!r}",
        f"QUANTITIES = {tuple(quantities)!r}",
        f"GENERATOR_VERSION = {PARAMETRIC_VERSION!r}",
        f"INPUT_HASH = {ihash!r}",
        f"CLOSED_FORM_INTERVAL = {family.interval is not None!r}",
        "REASONS = (\n" + "".join(f"    {r!r},\n" for r in reasons) + ")",
        f"_REFERENCE = {tuple(reference)!r}",
        f"_STRUCTURE = {STRUCTURE!r}",
        f"_CHECKS = {tuple((m, n) for (m, _), n in zip(checks, margin_names))!r}",
        "",
        "",
        *kernels,
        "",
        "_KERNELS = {" + ", ".join(f"{q!r}: _k_{q}" for q in quantities) + "}",
        f"_GROUPS = (({STIFFNESS!r}, _k_stiffness), (QUANTITIES, _k_all))  # smallest first",
        f"_CLOSED_INTERVAL = {'_k_interval' if family.interval is not None else 'None'}",
        RUNTIME.rstrip("\n"),
        "",
        "",
        *[_public_function(q, args) for q in quantities],
    ]) + "\n"
    return ParametricModule(family.name, text)


def _public_function(q, args):
    desc, label = QUANTITY_DOC[q]
    params = ", ".join(args[1:])
    return (f"def {q}({', '.join(args)}, outside='nan'):\n"
            f'    """{desc} [{label}]."""\n'
            f"    return evaluate([{q!r}], theta, {params}, outside=outside)[{q!r}]\n\n")


def all_modules():
    return [generate_parametric(name) for name in FAMILIES]


def generated_files() -> list:
    """Every parametric module as a :class:`~origami_sym.codegen.spec.GeneratedFile`:
    ``origami-sym generate`` writes them and ``generate --check`` compares them byte for byte."""
    from origami_sym.codegen.spec import GeneratedFile

    return [GeneratedFile(m.filename, m.source) for m in all_modules()]


