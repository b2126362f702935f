"""Generate one dependency-light NumPy module per design from the construction DAG.

``generate`` is a thin driver over four passes, each a module with its own tests:

0. derive: ``DerivationGraph(design, backend="symbolic")`` derives the requested quantities and
   only their dependencies (the graph is lazy); values are SymPy expressions in theta of the
   stable construction (:mod:`origami_sym.kinematics.symbolic`), never canonical tower forms
   (spurious poles, cancellation: see :mod:`origami_sym.tensors.evaluate`);
1. :mod:`~origami_sym.codegen.constants`: theta-free subexpressions become named constants;
2. :mod:`~origami_sym.codegen.cse`: ONE common-subexpression elimination over all outputs;
3. :mod:`~origami_sym.codegen.plan`: the constant table and one kernel plan per quantity plus
   one for ``evaluate`` (all outputs, shared intermediates); kernels run on chunks of float64
   arrays (NumPy) and, unchanged, on single mpf values (the mpmath twin ``<name>_mp``);
4. :mod:`~origami_sym.codegen.emit`: the module text from a template.

The output is a pure function of (design, quantity list, hessians, generator version,
SymPy version): no timestamps, no dict/set iteration over hashed keys.
"""

from __future__ import annotations

import time

import sympy as sp

from origami_sym.codegen.constants import lift_constants
from origami_sym.codegen.cse import common_subexpressions
from origami_sym.codegen.emit import emit_module
from origami_sym.codegen.files import diff, write
from origami_sym.codegen.header import (
    HEADER_KEYS,
    header_lines,
    read_header,
    spec_from_header,
)
from origami_sym.codegen.plan import constant_table, plan_kernel
from origami_sym.codegen.quantities import DEFAULT_QUANTITIES, build, catalogue
from origami_sym.codegen.spec import (
    BUNDLED,
    GENERATOR_VERSION,
    GeneratedModule,
    ModuleSpec,
    bundled_specs,
    input_hash,
)
from origami_sym.designs.hessian import parse_hessian
from origami_sym.designs.signature import design_signature

__all__ = ["BUNDLED", "DEFAULT_QUANTITIES", "GENERATOR_VERSION", "GeneratedModule", "HEADER_KEYS", "ModuleSpec",
           "bundled_specs", "diff", "generate", "input_hash", "parse_hessian", "read_header", "spec_from_header",
           "write"]


def generate(spec: ModuleSpec, design=None) -> GeneratedModule:
    """The module text for ``spec`` (``design``: the parsed design, to skip parsing)."""
    from origami_sym.designs.parse import parse_design
    from origami_sym.tensors.graph import DerivationGraph

    t_start = time.perf_counter()
    if design is None:
        design = parse_design(spec.design)
    from origami_sym.kinematics.tiers import rationalized

    # designs outside the exact tier (floats, non-constructible numbers) are generated from
    # their exact rational stand-in: the code generator's constants must be exact
    graph = DerivationGraph(rationalized(design), hessians=parse_hessian(spec.hessian), backend="symbolic")
    cat = catalogue()
    qs = [cat[n] for n in spec.quantities]
    exprs = [build(graph, q) for q in qs]
    mech = graph["mechanism"]
    t_derived = time.perf_counter()

    lifter, lifted = lift_constants(exprs, getattr(mech, "rewrites", None))
    cse = common_subexpressions(lifted, lifter)
    t_cse = time.perf_counter()

    table = constant_table(lifter, cse)
    per_quantity = [plan_kernel(f"_k_{q.name}", [qi], qs, cse, table) for qi, q in enumerate(qs)]
    all_plan = plan_kernel("_k_all", list(range(len(qs))), qs, cse, table)
    ihash = input_hash(spec, design)
    signature = design_signature(design)
    source = emit_module(
        header=header_lines(spec, spec.design, ihash, sp.__version__, signature), slug=spec.slug,
        design=spec.design, signature=signature,
        quantities=qs, interval=mech.interval, lifter=lifter, cse=cse, table=table,
        kernels=(per_quantity, all_plan), input_hash=ihash, generator_version=GENERATOR_VERSION,
        sympy_version=sp.__version__)
    t_end = time.perf_counter()
    stats = {
        "constants": len(lifter.consts), "angles": len(lifter.angles), "intermediates": len(cse.reps),
        "prelude": len(cse.prelude), "operations": {q.name: p.n_operations for q, p in zip(qs, per_quantity)},
        "operations_all": all_plan.n_operations, "bytes": len(source.encode()),
        "seconds": {"derive": t_derived - t_start, "cse": t_cse - t_derived, "print": t_end - t_cse,
                    "total": t_end - t_start},
    }
    return GeneratedModule(spec, source, list(graph.derived), stats)
