"""The front door: every capability of origami-sym as one call (re-exported by ``origami_sym``).

    >>> import origami_sym as osym
    >>> d = osym.miura(l=1, w=1, alpha="2*pi/3", fold="pi/6")   # the paper's Miura
    >>> lo, hi = osym.interval(d)                                # (theta-, theta+) = (-pi/6, 5 pi/6)
    >>> round(lo, 12), round(hi, 12)
    (-0.523598775598, 2.617993877991)

Design -> :func:`interval` (Lemma A.1, eq:MVPreserve) -> :func:`evaluate` (mechanism of
eq:MechConstruct1, tensors of Sec. 3-4) -> :func:`verify` (the paper's identities, proved) ->
:func:`soft_mode` (Appendix C) -> :func:`recovery` (Sec. 4.2, Theorem 2.1) -> :func:`generate`
(fast NumPy modules). The command line (:mod:`origami_sym.cli`) is a thin layer over exactly
these functions. Heavy modules (SymPy, SciPy, matplotlib) are imported inside the functions,
so ``import origami_sym`` stays cheap.

Soft modes and the recovery study live in :mod:`origami_sym.api.modes` (re-exported here).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING, Any

from origami_sym.errors import OptionError, ParseError

if TYPE_CHECKING:
    import numpy as np

    from origami_sym.designs.design import Design
    from origami_sym.kinematics.interval import MechanismInterval

# -- designs ----------------------------------------------------------------------------------------
def design(text: str | os.PathLike) -> Design:
    """A design from the DESIGN syntax of the command line (``"miura(l=1, fold=pi/6)"``) or the
    path of a TOML file; parsed safely from the syntax tree (``origami-sym eval --help``)."""
    from origami_sym.designs.parse import parse_design

    return parse_design(os.fspath(text) if isinstance(text, os.PathLike) else text)


def _build(name: str, **kwargs: Any) -> Design:
    # the parser's own argument conversion: strings are safe expressions, lists of them vectors
    from origami_sym.designs import parse

    builder, params, _ = parse._BUILDERS[name]
    kinds = dict(params)
    given = {}
    for key, value in kwargs.items():
        if value is None:
            continue
        parse._check_unknown(name, key)
        given[key] = parse._convert(list(value) if isinstance(value, tuple) else value, kinds[key],
                                    f"argument '{key}'")
    parse._check_missing(name, given)
    return builder(**given)


def miura(l: Any = 1, w: Any = 1, alpha: Any = "2*pi/3", fold: Any = "pi/6") -> Design:
    """The Miura vertex (sector angles alpha, alpha, pi - alpha, pi - alpha; eq:ExamplesBravParam
    for the defaults). Numbers or expression strings (``"2*pi/3"`` stays exact)."""
    return _build("miura", l=l, w=w, alpha=alpha, fold=fold)


def eggbox(l: Any = 1, w: Any = 1, alpha: Any = "2*pi/3", fold: Any = None) -> Design:
    """The Eggbox vertex (all sector angles alpha); ``fold=None`` is the paper's symmetric state."""
    return _build("eggbox", l=l, w=w, alpha=alpha, fold=fold)


def vectors(t1: Sequence, t2: Sequence, t3: Sequence, t4: Sequence, frame: str = "check") -> Design:
    """A design from its four reference crease vectors (eq:tangentsConstraints, eq:selfConstraint,
    eq:bravaisConstraints are checked; ``frame="auto"`` rotates into the Bravais frame)."""
    return _build("vectors", t1=t1, t2=t2, t3=t3, t4=t4, frame=frame)


def sector_angles(angles: Sequence, lengths: Sequence = (1, 1, 1, 1), fold: Any = "pi/6",
                  branch: int = 1) -> Design:
    """A design from sector angles (a12, a23, a34, a41), crease lengths and the fold of t4."""
    return _build("sector_angles", angles=angles, lengths=lengths, fold=fold, branch=branch)


def design_summary(d: Design) -> dict:
    """The design as JSON-ready data (label, parameters, t_r floats and exact strings, and the
    design signature that keys caches and generated headers)."""
    exact = d.exact_strings() if d.exact else None
    if exact is not None and max(len(x) for row in exact for x in row) > 400:
        exact = None  # deeply nested radicals after framing: report the source vertex
    from origami_sym.designs.signature import design_signature

    out = {"label": d.label, "parameters": d.parameters, "t_r": d.floats, "t_r_exact": exact, "exact": d.exact,
           "signature": design_signature(d)}
    if d.source is not None:
        out["source_vertex_exact"] = [[str(x) for x in t] for t in d.source]
        out["frame"] = "source vertex rotated by to_bravais_frame (u0 along +e1, u0 x v0 along +e3)"
    return out


# -- interval ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Interval:
    """The mechanism interval (theta-, theta+) of Lemma A.1 / eq:MVPreserve.

    Unpacks to two floats; :attr:`exact` holds the certified endpoints (50+ digits, closed forms
    where the minimal polynomial allows, and why each end ends the interval)."""

    theta_minus: float
    theta_plus: float
    exact: MechanismInterval = field(repr=False, compare=False)

    def __iter__(self) -> Iterator[float]:
        return iter((self.theta_minus, self.theta_plus))

    def contains(self, theta: float) -> bool:
        return self.exact.contains(theta)

    def as_dict(self) -> dict:
        return self.exact.as_dict()

    def text(self) -> str:
        """Both ends to the digits their error bound certifies (at most 30), their closed forms
        and reasons (``origami-sym interval``)."""
        lines = []
        for name, end in (("theta-", self.exact.minus), ("theta+", self.exact.plus)):
            exact = f" = {end.exact}" if end.exact is not None else ""
            lines.append(f"{name} = {end.theta_text()}{exact}")
            lines += [f"    ends because {reason}" for reason in end.reasons]
        return "\n".join(lines)


def interval(d: Design) -> Interval:
    """The mechanism interval of ``d`` (Lemma A.1, eq:MVPreserve), certified."""
    from origami_sym.kinematics.interval import mechanism_interval

    m = mechanism_interval(d)
    return Interval(float(m.theta_minus), float(m.theta_plus), m)


# -- quantities -------------------------------------------------------------------------------------
def quantity_names() -> list[str]:
    """Every name :func:`evaluate` accepts: the public entries of the one quantity registry
    (:data:`origami_sym.kinematics.quantities.QUANTITIES`)."""
    from origami_sym.kinematics.quantities import public_names

    return public_names()


def quantity_help() -> str:
    """One line per quantity with its paper label (the CLI help lists these)."""
    from origami_sym.kinematics.quantities import quantity_help as registry_help

    return registry_help()


def check_quantity_names(names: Sequence[str], allow_interval: bool = True) -> list[str]:
    """``names`` as a list, after checking each is known (ParseError with suggestions otherwise)."""
    from origami_sym.kinematics.quantities import check_public, unknown_quantity_message

    names = [names] if isinstance(names, str) else list(names)
    if not allow_interval and "interval" in names:
        raise ParseError(unknown_quantity_message("interval"))
    check_public(names)
    return names


def theta_values(values: Any) -> np.ndarray:
    """theta as a float array of the same shape: numbers, or safe expression strings (``"pi/12"``)."""
    import numpy as np
    import sympy as sp

    from origami_sym.designs.parse import parse_expression

    arr = np.asarray(values, dtype=object)  # a scalar stays 0-d: the result has theta's shape
    out = np.empty(arr.shape, dtype=float)
    for index, value in np.ndenumerate(arr):
        if isinstance(value, str):
            try:
                expr = parse_expression(value)
            except ParseError as exc:
                raise ParseError(f"theta value '{value}': {exc}") from None
            if not expr.is_number or expr.is_real is False:
                raise ParseError(f"theta value '{value}' is not a real number")
            value = float(sp.N(expr, 30))
        try:
            value = float(value)
        except (TypeError, ValueError):
            raise ParseError(f"theta value {value!r} is not a real number") from None
        if not math.isfinite(value):
            raise ParseError(f"theta value '{value}' is not finite")
        out[index] = value
    return out


def evaluate(d: Design, names: str | Sequence[str], theta: Any, outside: str = "error",
             bending_hessian: Any = None) -> dict[str, np.ndarray]:
    """{name: float64 array of shape theta.shape + the quantity's shape} at ``theta``.

    Mechanism quantities (t1..t4, u, v, nu, ... of eq:MechConstruct1, eq:PoissonsRatioDesign)
    come from the numeric mechanism cross-checked against the exact one; tensors (B, Gamma,
    K_u0, b, ... of Sec. 3-4) from the exact tower at 40 digits. ``outside="nan"`` gives NaN
    for theta outside the interval instead of an IntervalError. ``bending_hessian`` is
    ``"H11,H12,H22"`` (or three numbers) for all four panels.
    """
    import numpy as np

    from origami_sym.kinematics.numeric import NumericMechanism
    from origami_sym.kinematics.quantities import QUANTITIES

    if outside not in ("error", "nan"):
        raise OptionError(f"outside must be 'error' or 'nan', got {outside!r}")
    names = [n for n in check_quantity_names(names) if n != "interval"]
    hessian = _hessian(bending_hessian)
    theta = theta_values(theta)
    flat = theta.ravel()
    ends = interval(d).exact
    state = NumericMechanism(d, interval=ends).state(flat, outside=outside)
    out = {n: np.asarray(QUANTITIES[n].numeric(state), dtype=float) for n in names
           if QUANTITIES[n].numeric is not None}
    tensors = [n for n in names if QUANTITIES[n].numeric is None]
    if tensors:
        out.update(_tensor_values(d, tensors, flat, hessian, ends, outside))
    return {n: out[n].reshape(theta.shape + out[n].shape[1:]) for n in names}


def _hessian(spec):
    from origami_sym.designs.hessian import parse_hessian

    return parse_hessian(spec)


def _tensor_values(d, names, theta, hessian, ends, outside):
    import numpy as np

    from origami_sym.kinematics.tiers import rationalized
    from origami_sym.tensors import DerivationGraph
    from origami_sym.tensors.evaluate import node_array

    inside = np.array([ends.contains(t) for t in theta], dtype=bool)
    if outside != "nan" and not inside.all():
        ends.check(theta[~inside][0])
    graph = DerivationGraph(rationalized(d), hessians=hessian)
    out = {}
    for name in names:
        # evaluate inside only: past an end the radicals may be complex (the branch is lost)
        part = np.array(node_array(graph, name, theta[inside]), dtype=float) if inside.any() else None
        shape = (len(theta),) + (part.shape[1:] if part is not None else
                                 np.array(node_array(graph, name, [0.0])).shape[1:])
        val = np.full(shape, np.nan)
        if part is not None:
            val[inside] = part
        out[name] = val
    return out


def bending_hessians(spec: Any = None) -> list[list[list[float]]]:
    """The four panel Hessians DD Phi_bend(0) (eq:EbendUgly) a spec stands for, as floats."""
    from origami_sym.tensors.bending import hessians

    return [[[float(x) for x in row] for row in H.tolist()] for H in hessians(_hessian(spec))]


def closed_form(d: Design, quantity: str) -> tuple[Any, list]:
    """(SymPy expression in s = tan(theta/2) and radical symbols, [(symbol, definition)])."""
    from origami_sym.errors import InexactDesignError
    from origami_sym.kinematics.tiers import exact_tier_unavailable_reason
    from origami_sym.tensors import DerivationGraph
    from origami_sym.tensors.display import closed_form as _closed_form

    check_quantity_names([quantity], allow_interval=False)
    reason = exact_tier_unavailable_reason(d)
    if reason is not None:  # a closed form of a rational stand-in would not be this design's
        raise InexactDesignError(f"no closed form: {reason}; `eval` computes its values")
    graph = DerivationGraph(d)
    try:
        return _closed_form(graph, quantity)
    except KeyError:
        raise ParseError(f"no closed form is derived for '{quantity}'; `eval` computes its values") from None


# -- verification -----------------------------------------------------------------------------------
@dataclass
class VerifyReport:
    """Results of :func:`verify`: one per identity and tier (``status`` proved/false/n/a/error)."""

    design: Design
    results: list
    printed_forms: list = field(default_factory=list)

    @property
    def passed(self) -> bool:
        return all(r.status in ("proved", "n/a") for r in self.results)

    def as_dict(self) -> dict:
        """The ``origami-sym verify --json`` object."""
        return {"design": design_summary(self.design), "results": [r.as_dict() for r in self.results],
                "printed_forms": [r.as_dict() for r in self.printed_forms]}


def verify(d: Design, tier: str = "exact", printed: bool = False, bending_hessian: Any = None,
           cache: bool = True, progress: Callable | None = None) -> VerifyReport:
    """Prove the paper's identities for ``d`` (tier ``exact``: canonical forms in a quadratic tower,
    no floating point; ``sampled``: 60-digit samples; ``all``). ``printed=True`` also evaluates
    the paper's printed forms of the errata (docs/paper-errata.md; expected false). ``cache``:
    read and write exact-tier verdicts and derived nodes in the data-only on-disk cache
    (``$ORIGAMI_SYM_CACHE``, default ``~/.cache/origami-sym``; :mod:`origami_sym.tensors.cache`).
    A design outside the exact tier gets "n/a" exact rows with the reason. ``progress(result)``
    is called as each identity's result is ready."""
    from origami_sym.identities import verify as _verify

    if tier not in ("exact", "sampled", "all"):
        raise OptionError(f"tier must be exact, sampled or all, got {tier!r}")
    hessian = _hessian(bending_hessian)
    results = _verify(d, tier=tier, hessians=hessian, cache=cache, on_result=progress)
    extra = _verify(d, tier=tier, hessians=hessian, use_printed=True, cache=cache,
                    on_result=progress) if printed else []
    return VerifyReport(d, results, extra)


# -- code generation --------------------------------------------------------------------------------
#: module names: identifiers, bounded so file names stay portable
MAX_NAME_LENGTH = 64


def check_module_name(name: str, what: str = "--name") -> str:
    """``name`` if it is a Python identifier of at most MAX_NAME_LENGTH characters."""
    if not isinstance(name, str) or not name.isidentifier() or not name.isascii() or len(name) > MAX_NAME_LENGTH:
        shown = name if isinstance(name, str) and len(name) <= 40 else f"{str(name)[:40]}... ({len(str(name))} chars)"
        raise OptionError(f"{what} {shown!r} must be an ASCII Python identifier of at most {MAX_NAME_LENGTH} "
                          "characters ([A-Za-z_][A-Za-z0-9_]*)")
    return name


def generate(d: Design | str, quantities: Sequence[str] | None = None, name: str | None = None,
             bending_hessian: str | None = None, output_dir: str | os.PathLike | None = None) -> ModuleType:
    """Generate, write and load a NumPy module of ``quantities`` for ``d`` (no SymPy at call time).

    ``d`` is a design, DESIGN text or a bundled name (miura, eggbox, generic); the module goes to
    ``output_dir`` (default: the checkout's ``generated/``) as ``<name>.py``."""
    from origami_sym.codegen.loader import load

    module = generation_plan([d], quantities, name, bending_hessian)[0]
    path = write_generated(module, output_dir)
    return load(module.spec.slug, directory=path.parent, reload=True)


def default_generated_dir() -> Path:
    """The checkout's ``generated/`` (next to pyproject.toml), else ./generated."""
    from origami_sym.codegen.loader import repo_generated_dir

    repo = repo_generated_dir()
    return repo if (repo.parent / "pyproject.toml").is_file() else Path.cwd() / "generated"


def generation_plan(designs: Sequence, quantities=None, name=None, bending_hessian=None,
                    progress: Callable | None = None) -> list:
    """Generated modules (in memory) for DESIGN texts, bundled names or Design objects;
    ``progress(module)`` is called as each one is generated."""
    from origami_sym.codegen.generator import BUNDLED, ModuleSpec, input_hash
    from origami_sym.codegen.generator import generate as _generate
    from origami_sym.codegen.quantities import DEFAULT_QUANTITIES

    quantities = tuple(quantities) if quantities else DEFAULT_QUANTITIES  # ModuleSpec checks the names
    if name is not None:
        check_module_name(name)
        if len(designs) != 1:
            raise OptionError("--name needs exactly one DESIGN")
    if bending_hessian is not None:  # recorded in the header: canonical text, never the user's
        from origami_sym.designs.hessian import hessian_text

        bending_hessian = hessian_text(_hessian(bending_hessian))
    out = []
    for item in designs or list(BUNDLED):
        if isinstance(item, str) and item in BUNDLED:
            out.append(_generate(ModuleSpec(name or item, BUNDLED[item][0], quantities, bending_hessian)))
            if progress is not None:
                progress(out[-1])
            continue
        d = design(item) if isinstance(item, str) else item
        text = _canonical_text(item, d)
        slug = name
        if slug is None:
            probe = ModuleSpec("probe", text, quantities, bending_hessian)
            slug = f"{d.label}_{input_hash(probe, d)[:10]}"
        out.append(_generate(ModuleSpec(slug, text, quantities, bending_hessian), d))
        if progress is not None:
            progress(out[-1])
    return out


def _canonical_text(item, d) -> str:
    """The DESIGN text recorded in a generated module's header: never the user's raw text.

    A DESIGN call (already parsed safely, so its only strings are "auto"/"check") is
    re-printed from its syntax tree: comments, newlines and quoting tricks cannot survive.
    A TOML file or a Design object is recorded as its exact crease vectors."""
    import ast

    if isinstance(item, str) and not item.strip().lower().endswith(".toml"):
        return ast.unparse(ast.parse(item.strip(), mode="eval"))
    return _design_text(d)


def _design_text(d) -> str:
    # a Design object has no source text: its exact vectors in DESIGN syntax (frame already applied)
    if not d.exact:
        raise OptionError("generate needs the DESIGN text (or an exact Design) to record in the header")
    rows = ", ".join(f"t{i + 1}=[{', '.join(t)}]" for i, t in enumerate(d.exact_strings()))
    return f"vectors({rows})"


def write_generated(module, output_dir: str | os.PathLike | None = None) -> Path:
    """Write one generated module atomically into ``output_dir``; returns the path."""
    from origami_sym.outputs import atomic_write_text, check_output_dir

    directory = check_output_dir(output_dir if output_dir is not None else default_generated_dir(), "--output-dir")
    return atomic_write_text(directory / module.filename, module.source)


def check_generated(directory=None, designs: Sequence = (), quantities=None, name=None,
                    bending_hessian=None, compare_sympy_version: bool = False,
                    progress: Callable | None = None) -> list:
    """Regenerate in memory and compare with ``directory``: a list of
    :class:`origami_sym.codegen.check.CheckResult` (status ok, stale, missing, no-header or
    unexpected, and the diff).

    Without ``designs`` every entry of the directory is accounted for: each module whose header
    records a design is regenerated from it, the bundled ones must be there, and any other file
    (an edited module with its header stripped, a stray file) fails. The recorded SymPy version
    is compared only with ``compare_sympy_version`` (generated code never imports SymPy)."""
    from origami_sym.codegen.check import check_directory, check_module
    from origami_sym.codegen.generator import generate as _generate

    directory = Path(directory) if directory is not None else default_generated_dir()
    if directory.exists() and not directory.is_dir():
        raise OptionError(f"--output-dir {directory}: is an existing file, not a directory")
    if designs:
        return [check_module(m, directory, compare_sympy_version)
                for m in generation_plan(designs, quantities, name, bending_hessian, progress)]
    if not directory.is_dir():
        raise OptionError(f"no generated/ directory to compare with at {directory}; run inside a checkout "
                          "or pass --output-dir DIR")
    def regenerate(spec):
        module = _generate(spec)
        if progress is not None:
            progress(module)
        return module

    return check_directory(directory, regenerate, compare_sympy_version, extra_generated(directory))


def extra_generated(directory=None) -> list:
    """The generated files that are not per-design modules (bar-and-hinge element kernels, ...)
    that belong in ``directory``: always in the checkout's generated/, elsewhere only where a copy
    already is. Each is a :class:`~origami_sym.codegen.spec.GeneratedFile`."""
    from origami_sym.barhinge import kernels_codegen
    from origami_sym.codegen import parametric
    from origami_sym.codegen.parametric_families import FAMILIES
    from origami_sym.plate import kernel_codegen as plate_kernels

    directory = Path(directory) if directory is not None else default_generated_dir()
    here = directory.resolve() == default_generated_dir().resolve()
    out = [make() for name, make in ((kernels_codegen.FILENAME, kernels_codegen.generated_file),
                                     (plate_kernels.FILENAME, plate_kernels.generated_file))
           if here or (directory / name).exists()]
    if here or any((directory / f"{parametric.PREFIX}{name}.py").exists() for name in FAMILIES):
        out += parametric.generated_files()
    return out


def relax(design: Any, scene: str = "recovery", bending_hessian: Any = None, **options: Any) -> dict:
    """Equilibria of the bar-and-hinge model (Sec. 2.2, eq:TotalBarHingeEnergy): clamp, load and
    relax ``design`` (DESIGN text, a Design or a FOLD file) in ``scene`` (``recovery``, ``bend``,
    ``twist``, ``stretch`` (``angle`` = the strain) or a TOML scene file) for l = 2^-K, K in ``levels``; the same object
    ``origami-sym relax --json`` prints. Options: see :func:`origami_sym.equilibrium.run.run_relax`."""
    from origami_sym.equilibrium.run import run_relax

    return run_relax(design, scene=scene, bending_hessian=bending_hessian, **options)


def solve_plate(design: Any, scene: str = "bend", mesh: int = 8, **options: Any):
    """The effective plate of eq:finalEnergyForm under loads (Sec. 5.4 outlook): y_eff and theta of
    ``design`` in ``scene`` (``bend``, ``twist``, ``stretch``, ``recovery`` or a TOML scene file, the
    vocabulary of :func:`relax`) on a ``mesh`` x ``mesh`` mesh; a
    :class:`origami_sym.plate.solve.PlateResult`. Options: :func:`origami_sym.plate.solve.solve_plate`."""
    from origami_sym.plate.solve import solve_plate as _solve

    return _solve(design, scene, mesh, **options)


def plate_summary(result: Any, out: str | os.PathLike | None = None) -> dict:
    """The JSON object ``origami-sym plate --json`` prints (energies, constraint residuals, Newton
    iterations, dofs, mesh); with ``out``, also writes plate.vtu (ParaView), plate.json and figures."""
    from origami_sym.plate.output import summary, write_outputs

    data = summary(result)
    if out is not None:
        data["files"] = [str(p) for p in write_outputs(result, out)]
    return data


def sweep(family: str, params: Sequence[str], **options: Any):
    """A design-space sweep of a preset family (``"miura(l=1, w=W, alpha=A, fold=F)"`` with
    ``params`` such as ``["A=1.2:2.0:64", "F=0.1:1.2:64", "W=1"]``) on the parametric generated
    kernels, serial or on Dask; writes DIR/table.parquet, atlas figures and summary.json and returns
    a :class:`origami_sym.atlas.run.SweepResult`. Options: :func:`origami_sym.atlas.run.sweep`."""
    from origami_sym.atlas import sweep as _sweep

    return _sweep(family, params, **options)


from origami_sym.api.modes import (  # noqa: E402  (the second half of the front door)
    KINDS,
    check_output_dir,
    estimate_recovery_memory,
    recovery_options,
    recovery_study,
    soft_mode,
    soft_mode_options,
    soft_mode_report,
    write_soft_mode,
)

__all__ = ["bending_hessians", "check_generated", "check_module_name", "check_output_dir", "check_quantity_names",
           "closed_form", "default_generated_dir", "design", "design_summary", "eggbox", "estimate_recovery_memory",
           "evaluate", "extra_generated", "generate", "generation_plan", "Interval", "interval", "KINDS",
           "MAX_NAME_LENGTH", "miura", "plate_summary", "quantity_help", "quantity_names", "recovery_options",
           "recovery_study", "relax", "sector_angles", "soft_mode", "soft_mode_options", "soft_mode_report",
           "solve_plate", "sweep", "theta_values", "vectors", "verify", "VerifyReport", "write_generated",
           "write_soft_mode"]
