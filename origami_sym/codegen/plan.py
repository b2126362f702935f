"""Pass 3 of code generation: the constant table and one plan per kernel.

The constant table ``K`` holds the base constants, the double-double halves of every angle
(reduced to (-pi, pi] and, shifted by pi, for the cosine), then the prelude intermediates.
Each kernel gets exactly the intermediates its outputs need (the theta-dependent closure),
linearized into array operations on reusable buffers (:mod:`origami_sym.codegen.linear`).
"""

from __future__ import annotations

from dataclasses import dataclass

import mpmath
import sympy as sp

from origami_sym.codegen.constants import DPS, double_double, reduce_angle
from origami_sym.codegen.linear import Linearizer
from origami_sym.codegen.printer import angle_names
from origami_sym.kinematics.symbolic import THETA


@dataclass(frozen=True)
class ConstantTable:
    names: list  # K[i] -> name
    index: dict  # name -> i
    n_base: int  # names[:n_base] are base constants and angles, the rest prelude intermediates
    angle_info: dict  # angle Symbol -> (sign, hi, lo, sign_shifted, hi_shifted, lo_shifted)
    angle_rows: list  # (names, float values, (exact reduced, exact shifted), exact angle)


@dataclass(frozen=True)
class KernelPlan:
    name: str
    k_names: list  # constants it reads, in table order
    n_buffers: int
    slots: list  # output slot names o0, o1, ...
    code: list  # linearized body lines
    n_operations: int
    n_intermediates: int


def constant_table(lifter, cse) -> ConstantTable:
    names = [s.name for s, _, _ in lifter.consts]
    angle_info, angle_rows = {}, []
    for j, (sym, exact, value) in enumerate(lifter.angles):
        row = angle_names(j)
        cr, k = reduce_angle(value)
        with mpmath.workdps(DPS + 10):
            dr, kp = reduce_angle(value - mpmath.pi)
        (h, lo), (ph, pl) = double_double(cr), double_double(dr)
        angle_info[sym] = (1 if k % 2 == 0 else -1, row[0], row[1], 1 if kp % 2 == 0 else -1, row[2], row[3])
        exact_r = exact - 2 * sp.pi * k
        exact_pr = exact - sp.pi - 2 * sp.pi * kp
        angle_rows.append((row, (h, lo, ph, pl), (exact_r, exact_pr), exact))
        names += list(row)
    n_base = len(names)
    names += [s.name for s, _ in cse.prelude]
    return ConstantTable(names, {n: i for i, n in enumerate(names)}, n_base, angle_info, angle_rows)


def constants_read(exprs, cse, table):
    """Names of the table entries that ``exprs`` read, in table order (theta-dependent
    intermediates are kernel locals, not table entries)."""
    rep_syms = set(cse.order)
    prelude_syms = {s for s, _ in cse.prelude}
    names = set()
    for ex in exprs:
        names.update(cse.rationals[abs(q)] for q in ex.atoms(sp.Rational) if abs(q) in cse.rationals)
        for s in ex.free_symbols:
            if s is THETA or (s in rep_syms and s not in prelude_syms):
                continue
            if s in table.angle_info:
                names.update(table.angle_info[s][i] for i in (1, 2, 4, 5))
            else:
                names.add(s.name)
    return sorted(names, key=lambda n: table.index[n])


def _closure(exprs, cse):
    """The theta-dependent intermediates that ``exprs`` need, in dependency order."""
    need = set()
    stack = [s for ex in exprs for s in ex.free_symbols if s in cse.dep_theta and cse.dep_theta[s]]
    while stack:
        s = stack.pop()
        if s in need:
            continue
        need.add(s)
        stack.extend(d for d in cse.rep_deps[s] if cse.dep_theta[d])
    return sorted(need, key=cse.order.get)


def plan_kernel(name, q_indices, quantities, cse, table) -> KernelPlan:
    """The kernel computing the quantities ``q_indices`` (positions in ``quantities``)."""
    offsets, pos = [], 0
    for q in quantities:
        offsets.append(pos)
        pos += q.size
    outs = [(slot, [cse.reduced[offsets[qi] + j] for j in range(quantities[qi].size)])
            for slot, qi in enumerate(q_indices)]
    out_exprs = [e for _, es in outs for e in es]
    rep_expr = dict(cse.reps)
    body = [(s, rep_expr[s]) for s in _closure(out_exprs, cse)]
    k_names = constants_read([e for _, e in body] + out_exprs, cse, table)
    lin = Linearizer(table.angle_info, set(table.names), cse.rationals)
    for s, e in body:
        lin.assign(s, e)
    for slot, es in outs:
        for j, e in enumerate(es):
            if e != 0:
                lin.output(slot, j, e)
    code, n_buffers, n_ops = lin.lines()
    return KernelPlan(name, k_names, n_buffers, [f"o{slot}" for slot, _ in outs], code, n_ops, len(body))
