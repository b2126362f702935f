"""Generate one dependency-light NumPy module per design from the construction DAG.

Pipeline (``generate``):

1. ``DerivationGraph(design, backend="symbolic")`` derives the requested quantities and
   only their dependencies (the graph is lazy); values are SymPy expressions in theta of
   the stable construction (:mod:`origami_sym.kinematics.symbolic`), never canonical
   tower forms (spurious poles, cancellation: see :mod:`origami_sym.tensors.evaluate`).
2. Every maximal theta-free subexpression becomes one named constant ``k<i>`` (exact SymPy
   value kept; float64 value = the 60-digit value rounded once; the mpmath twin recomputes
   it from the exact form at dps + 20 digits). Angles inside ``HalfSin``/``HalfCos`` become
   ``a<i>`` with a double-double split. Integer and dyadic literals stay (exact in binary).
3. ONE ``sympy.cse`` over all outputs of the module (``order="none"``: canonical ordering
   walks the shared DAG as a tree, which is exponential here; the argument order of SymPy
   expressions is itself canonical, so the result is deterministic - tested across
   PYTHONHASHSEED values). theta-free intermediates go to ``_prelude`` (evaluated once).
4. Per quantity one kernel with exactly the intermediates it needs, plus one kernel for
   ``evaluate`` (all outputs, shared intermediates); the kernels run on chunks of float64
   arrays (NumPy) and, unchanged, on single mpf values (mpmath twin ``<name>_mp``).

The output is a pure function of (design, quantity list, hessians, generator version,
SymPy version): no timestamps, no dict/set iteration over hashed keys.
"""

from __future__ import annotations

import difflib
import hashlib
import json
import pathlib
import re
import time
from dataclasses import dataclass, field

import mpmath
import sympy as sp
from sympy.printing.pycode import MpmathPrinter

from origami_sym.codegen.linear import FUNCTIONS, Linearizer
from origami_sym.codegen.printer import KernelPrinter, angle_names, is_dyadic
from origami_sym.codegen.quantities import DEFAULT_QUANTITIES, build, catalogue, check_names
from origami_sym.codegen.runtime import RUNTIME
from origami_sym.kinematics.symbolic import THETA, HalfCos, HalfSin, Named, SqrtPos, _is_zero, named_value

GENERATOR_VERSION = "1.0"
_DPS = 60

# slug -> (DESIGN text, description)
BUNDLED = {
    "miura": ("miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)", "the paper's Miura vertex (eq:ExamplesBravParam)"),
    "eggbox": ("eggbox(l=1, w=1, alpha=2*pi/3)", "the paper's Eggbox vertex (symmetric reference state)"),
    "generic": ("vectors(t1=[1, -1/2, 0], t2=[1/3, 1, 1/2], t3=[-1, -1/2, 0], t4=[0, -1, 1/2])",
                "a generic non-orthogonal design (u0.v0 = 2/3), rational entries"),
}

_SLUG = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


@dataclass(frozen=True)
class ModuleSpec:
    """What one generated module contains: the design (DESIGN syntax), quantities, Hessians."""

    slug: str
    design: str
    quantities: tuple = DEFAULT_QUANTITIES
    hessian: str | None = None  # "H11,H12,H22" for all four panels, None = default

    def __post_init__(self):
        if not _SLUG.fullmatch(self.slug):
            raise ValueError(f"module name {self.slug!r} must be a Python identifier ([A-Za-z_][A-Za-z0-9_]*)")
        check_names(list(self.quantities))


@dataclass
class GeneratedModule:
    spec: ModuleSpec
    source: str
    derived: list  # graph nodes derived for it, in order
    stats: dict = field(default_factory=dict)

    @property
    def filename(self):
        return f"{self.spec.slug}.py"


def bundled_specs(quantities=None):
    return [ModuleSpec(slug, text, tuple(quantities or DEFAULT_QUANTITIES)) for slug, (text, _) in BUNDLED.items()]


def parse_hessian(text):
    if text is None:
        return None
    from origami_sym.designs.parse import parse_expression

    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) != 3:
        raise ValueError(f"bending Hessian takes H11,H12,H22 (three comma-separated numbers), got {text!r}")
    return tuple(parse_expression(p) for p in parts)


def input_hash(spec: ModuleSpec, design) -> str:
    """sha256 of the design (text and exact vectors), quantity list, Hessians, generator version."""
    payload = {
        "generator": GENERATOR_VERSION,
        "design": spec.design,
        "label": design.label,
        "t_r": design.exact_strings(),
        "source": None if design.source is None else [[str(x) for x in t] for t in design.source],
        "quantities": list(spec.quantities),
        "hessian": spec.hessian,
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


# -- constants ------------------------------------------------------------------------------
def _mp60(x):
    with mpmath.workdps(_DPS + 10):
        return mpmath.mpf(str(sp.N(x, _DPS + 10)))


class _Lifter:
    """Replaces maximal theta-free subexpressions by named constants (see module doc)."""

    def __init__(self, rewrites=None):
        from origami_sym.algebra.tower import Tower

        self.rewrites = rewrites or {}  # exact identities applied first (mechanism.rewrites)

        self._tower = Tower()  # canonical forms of the algebraic constants (exact dedupe, zero test)
        self.consts = []  # (Symbol, exact value, mpf value)
        self._const_index = {}
        self.angles = []  # (Symbol, exact angle, mpf value)
        self._angle_index = {}
        self._dep = {}
        self._memo = {}

    def depends(self, e):
        r = self._dep.get(e)
        if r is None:
            r = self._dep[e] = e is THETA or any(self.depends(a) for a in e.args)
        return r

    def const(self, c):
        c = sp.sympify(c)
        if c.is_Integer or (c.is_Rational and is_dyadic(c)):
            return c
        if c.has(sp.Float):
            raise TypeError(f"inexact constant {c} in the construction")
        sym = self._const_index.get(c)
        if sym is not None:
            return sym
        canon = self._canonical(c)
        if canon is not None:
            if canon.is_Rational and (canon.is_Integer or is_dyadic(canon)):
                return canon
            c = canon
            sym = self._const_index.get(c)
            if sym is not None:
                return sym
        value = _mp60(c)
        if abs(value) < mpmath.mpf(10) ** (-40) and _is_zero(c):
            return sp.Integer(0)
        if value < 0:
            return -self.const(-c)
        sym = sp.Symbol(f"k{len(self.consts)}")
        self.consts.append((sym, c, value))
        self._const_index[c] = sym
        return sym

    def _canonical(self, c):
        """The canonical quadratic-tower form of an algebraic constant (None if transcendental)."""
        from origami_sym.algebra.numbers import to_tower

        try:
            return sp.sympify(to_tower(c, self._tower).to_sympy())
        except Exception:  # pi, atan2, acos, ...: not constructible, kept as given
            return None

    def angle(self, c):
        sym = self._angle_index.get(c)
        if sym is None:
            sym = sp.Symbol(f"a{len(self.angles)}")
            self.angles.append((sym, c, _mp60(c)))
            self._angle_index[c] = sym
        return sym

    def lift(self, e):
        r = self._memo.get(e)
        if r is None:
            r = self._memo[e] = self._lift(e)
        return r

    def _lift(self, e):
        if e in self.rewrites:
            return self.lift(self.rewrites[e])
        if not self.depends(e):
            return self.const(e)
        if e is THETA:
            return e
        if isinstance(e, (HalfSin, HalfCos)):
            th, c = e.args
            if th is not THETA or self.depends(c):
                raise TypeError(f"unexpected argument in {e}")
            return e.func(THETA, self.angle(c))
        if isinstance(e, Named):
            return self.lift(named_value(e))
        if isinstance(e, SqrtPos):
            return SqrtPos(self.lift(e.args[0]))
        if e.is_Pow:
            b, x = e.args
            if not (x.is_Rational and x.q in (1, 2)):
                raise TypeError(f"unsupported power {e}")
            return sp.Pow(self.lift(b), x)
        if e.is_Add or e.is_Mul:
            cs = [a for a in e.args if not self.depends(a)]
            ds = [self.lift(a) for a in e.args if self.depends(a)]
            return e.func(self.const(e.func(*cs)), *ds)
        raise TypeError(f"unsupported expression in the construction: {type(e).__name__}: {e}")


def _reduce_angle(c):
    """c = c_r + 2 pi k with c_r in (-pi, pi]: (c_r, k)."""
    with mpmath.workdps(_DPS + 10):
        k = int(mpmath.floor((c + mpmath.pi) / (2 * mpmath.pi)))
        cr = c - 2 * mpmath.pi * k
        if cr <= -mpmath.pi:
            cr, k = cr + 2 * mpmath.pi, k - 1
        return cr, k


def _dd(x):
    """Double-double split (hi, lo) of an mpf."""
    with mpmath.workdps(_DPS + 10):
        hi = float(x)
        return hi, float(x - mpmath.mpf(hi))


# -- text helpers -----------------------------------------------------------------------------
def _unpack(pairs, indent, fmt):
    """Lines ``a, b, c = K[1], K[2], K[3]`` (6 names a line) for (name, index) pairs."""
    return [indent + ", ".join(n for n, _ in pairs[i:i + 6]) + " = "
            + ", ".join(fmt.format(j) for _, j in pairs[i:i + 6]) for i in range(0, len(pairs), 6)]


def _float(x):
    return repr(float(x))


# -- generation -------------------------------------------------------------------------------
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
    interval = mech.interval
    t_derived = time.perf_counter()

    lifter = _Lifter(getattr(mech, "rewrites", None))
    lifted = [[lifter.lift(e) for e in ex] for ex in exprs]
    flat = [e for ex in lifted for e in ex]
    reps, reduced = sp.cse(flat, symbols=sp.numbered_symbols("x"), order="none")
    t_cse = time.perf_counter()

    # theta-dependence of the intermediates; prelude (theta-free) vs kernel
    rep_expr = dict(reps)
    rep_syms = set(rep_expr)
    dep_theta = {}
    rep_deps = {}
    for sym, ex in reps:
        fs = ex.free_symbols
        rep_deps[sym] = sorted((s for s in fs if s in rep_syms), key=lambda s: int(s.name[1:]))
        dep_theta[sym] = THETA in fs or any(dep_theta[s] for s in rep_deps[sym])
    prelude = [(s, e) for s, e in reps if not dep_theta[s]]
    order = {s: i for i, (s, _) in enumerate(reps)}

    # rebuilding expressions inside cse can form new rational coefficients (2*x/(3*y) ->
    # 2/3 * x/y): those that are not exact in binary become named constants as well
    rationals = {}
    for ex in [e for _, e in reps] + list(reduced):
        for q in sorted(ex.atoms(sp.Rational), key=lambda r: (r.q, r.p)):
            if not (q.is_Integer or is_dyadic(q)):
                rationals.setdefault(abs(q), lifter.const(abs(q)).name)

    # constant table: base constants, angle double-doubles, prelude intermediates
    K_names = [s.name for s, _, _ in lifter.consts]
    angle_info = {}
    angle_rows = []  # (names, float values, mp exact codes)
    for j, (sym, exact, value) in enumerate(lifter.angles):
        names = angle_names(j)
        cr, k = _reduce_angle(value)
        with mpmath.workdps(_DPS + 10):
            dr, kp = _reduce_angle(value - mpmath.pi)
        (h, lo), (ph, pl) = _dd(cr), _dd(dr)
        angle_info[sym] = (1 if k % 2 == 0 else -1, names[0], names[1], 1 if kp % 2 == 0 else -1, names[2], names[3])
        exact_r = exact - 2 * sp.pi * k
        exact_pr = exact - sp.pi - 2 * sp.pi * kp
        angle_rows.append((names, (h, lo, ph, pl), (exact_r, exact_pr), exact))
        K_names += list(names)
    n_base = len(K_names)
    K_names += [s.name for s, _ in prelude]
    K_index = {n: i for i, n in enumerate(K_names)}

    printer = KernelPrinter(angle_info, rationals)
    prelude_syms = {s for s, _ in prelude}

    def k_names_of(exprs_):
        names = set()
        for ex in exprs_:
            names.update(rationals[abs(q)] for q in ex.atoms(sp.Rational) if abs(q) in rationals)
            for s in ex.free_symbols:
                if s is THETA or (s in rep_syms and s not in prelude_syms):
                    continue
                if s in angle_info:
                    names.update(angle_info[s][i] for i in (1, 2, 4, 5))
                else:
                    names.add(s.name)
        return sorted(names, key=lambda n: K_index[n])

    def closure(exprs_):
        need = set()
        stack = [s for ex in exprs_ for s in ex.free_symbols if s in rep_syms and dep_theta[s]]
        while stack:
            s = stack.pop()
            if s in need:
                continue
            need.add(s)
            stack.extend(d for d in rep_deps[s] if dep_theta[d])
        return sorted(need, key=order.get)

    # output slots: (quantity index, entry index, reduced expr)
    offsets, pos = [], 0
    for q in qs:
        offsets.append(pos)
        pos += q.size

    scalar_names = set(K_names)

    def kernel(name, q_indices, doc):
        outs = [(slot, [reduced[offsets[qi] + j] for j in range(qs[qi].size)]) for slot, qi in enumerate(q_indices)]
        out_exprs = [e for _, es in outs for e in es]
        body_syms = closure(out_exprs)
        body = [(s, rep_expr[s]) for s in body_syms]
        knames = k_names_of([e for _, e in body] + out_exprs)
        lin = Linearizer(angle_info, scalar_names, rationals)
        for s, e in body:
            lin.assign(s, e)
        for slot, es in outs:
            for j, e in enumerate(es):
                if e != 0:
                    lin.output(slot, j, e)
        code, nbuf, n_ops = lin.lines()
        lines = [f"def {name}(theta, O, K, F, B):", f'    """{doc}"""', "    " + ", ".join(FUNCTIONS) + " = F"]
        lines += _unpack([(n, K_index[n]) for n in knames], "    ", "K[{}]")
        lines += _unpack([(f"B{i}", i) for i in range(nbuf)], "    ", "B[{}]")
        slots = [f"o{slot}" for slot, _ in outs]
        lines.append("    " + ", ".join(slots) + (" = O" if len(slots) > 1 else ", = O"))
        lines += code
        lines += ["", "", f"{name}.nbuf = {nbuf}"]
        return lines, n_ops, len(body)

    digits = [mpmath.nstr(x, 50) for x in (interval.theta_minus, interval.theta_plus)]
    exact_ends = [e.exact for e in (interval.minus, interval.plus)]
    ihash = input_hash(spec, design)
    mp_printer = MpmathPrinter({"fully_qualified_modules": True, "inline": True})

    L = []
    # -- header and docstring ---------------------------------------------------------------
    L += [
        "# Generated by origami_sym.codegen -- DO NOT EDIT. "
        f"Regenerate: origami-sym generate {spec.slug if spec.slug in BUNDLED else repr(spec.design)}",
        f"# generator-version: {GENERATOR_VERSION}",
        f"# sympy-version: {sp.__version__}",
        f"# input-hash: sha256:{ihash}",
        f"# slug: {spec.slug}",
        f"# design: {spec.design}",
        f"# quantities: {' '.join(spec.quantities)}",
        f"# bending-hessian: {spec.hessian or 'default'}",
    ]
    qtable = "\n".join(f"    {q.name:<12} (..., {', '.join(map(str, q.shape))}{',' if len(q.shape) == 1 else ''})"
                       f"  {q.description} [{q.label}]" if q.shape else
                       f"    {q.name:<12} (...)  {q.description} [{q.label}]" for q in qs)
    L += [
        '"""' + f"Generated numeric module for design {spec.slug!r}: {spec.design}",
        "",
        f"theta interval (theta-, theta+) = ({digits[0][:22]}, {digits[1][:22]})"
        + (f" = ({exact_ends[0]}, {exact_ends[1]})" if None not in exact_ends else ""),
        "",
        "Functions (float64, vectorized: theta of any shape -> theta.shape + trailing shape):",
        "",
        qtable,
        "",
        "``NAME(theta, outside='raise', rtol=None)``: with rtol, values whose documented error bound",
        "``floor_bound(theta)`` (64 eps + 8 eps/delta, delta = distance to the nearer end) exceeds rtol",
        "are recomputed by the mpmath twin. Each ``NAME`` has an mpmath twin ``NAME_mp(theta, dps=50,",
        "outside='raise')``",
        "(the same kernel run on mpf numbers; object arrays of mpf). ``evaluate(theta)`` /",
        "``evaluate_mp(theta, dps)`` return all of them at once in a dict, sharing intermediates.",
        "theta outside the open interval: IntervalError (a ValueError) with outside='raise' (alias",
        "'error'), NaN with outside='nan'. Non-finite or non-real theta: ValueError. Matrices of the",
        "tensor graph are row-major as in origami_sym.tensors.graph (K = sum_k b_k P_k combined).",
        "Imports NumPy only (mpmath inside the _mp functions). Load with",
        f"``origami_sym.codegen.load({spec.slug!r})`` or import this file by path.",
        '"""',
        "",
        "import numpy as _np",
        "",
        f"SLUG = {spec.slug!r}",
        f"DESIGN = {spec.design!r}",
        f"GENERATOR_VERSION = {GENERATOR_VERSION!r}",
        f"SYMPY_VERSION = {sp.__version__!r}",
        f"INPUT_HASH = {ihash!r}",
        f"INTERVAL = ({_float(interval.theta_minus)}, {_float(interval.theta_plus)})",
        f"INTERVAL_DIGITS = ({digits[0]!r}, {digits[1]!r})",
        f"INTERVAL_EXACT = ({None if exact_ends[0] is None else repr(str(exact_ends[0]))}, "
        f"{None if exact_ends[1] is None else repr(str(exact_ends[1]))})",
        "QUANTITIES = {" + ", ".join(f"{q.name!r}: {q.shape!r}" for q in qs) + "}",
    ]
    L += ["_ENDS64 = (" + ", ".join(f"({_float(h)}, {_float(lo)})" for h, lo in
                                      (_dd(interval.theta_minus), _dd(interval.theta_plus))) + ")", ""]

    # -- constants -------------------------------------------------------------------------------
    L += ["# -- constants: float64 values (60-digit values rounded once) ---------------------------",
          "_BASE64 = ("]
    for (sym, exact, value) in lifter.consts:
        L.append(f"    {_float(value)},  # {sym.name}")
    for names, vals, _, exact in angle_rows:
        L.append(f"    {', '.join(_float(v) for v in vals)},  # {', '.join(names)}")
    L += [")", "", "", "def _base_mp(mpmath):",
          '    """The base constants from their exact forms, at the current mpmath precision."""',
          "    return ("]
    for (sym, exact, value) in lifter.consts:
        L.append(f"        {mp_printer.doprint(exact)},  # {sym.name} = {exact}")
    for names, vals, (er, epr), exact in angle_rows:
        L.append(f"        {mp_printer.doprint(er)}, mpmath.mpf(0),  # {names[0]}, {names[1]}: ({exact}) - 2 pi k")
        L.append(f"        {mp_printer.doprint(epr)}, mpmath.mpf(0),  # {names[2]}, {names[3]}")
    L += ["    )", "", ""]
    L += ["def _ends_mp(mpmath):", '    """(theta-, theta+) at the current mpmath precision."""', "    return ("]
    for d, ex in zip(digits, exact_ends):
        L.append(f"        {mp_printer.doprint(ex) if ex is not None else f'mpmath.mpf({d!r})'},")
    L += ["    )", "", ""]
    L += ["def _prelude(B, F):", '    """Base constants B plus their theta-free common subexpressions."""']
    if prelude:
        L.append("    sin, sqrt, pos = F")
        pnames = k_names_of([e for _, e in prelude])
        pnames = [n for n in pnames if K_index[n] < n_base]
        L += _unpack([(n, K_index[n]) for n in pnames], "    ", "B[{}]")
        for s, e in prelude:
            L.append(f"    {s.name} = {printer.doprint(e)}")
        L.append("    return tuple(B) + (" + ", ".join(s.name for s, _ in prelude) + ",)")
    else:
        L.append("    return tuple(B)")
    L += ["", ""]
    L += RUNTIME.strip("\n").split("\n") + ["", ""]

    # -- kernels ---------------------------------------------------------------------------------
    L.append("# -- kernels (one per quantity, and _k_all for evaluate) --------------------------------")
    ops = {}
    n_lines = {}
    for qi, q in enumerate(qs):
        lines, n_ops, n_body = kernel(f"_k_{q.name}", [qi], "")
        ops[q.name], n_lines[q.name] = n_ops, n_body
        lines[1] = f'    """{q.name}: {q.size} entries, {n_body} intermediates, {n_ops} array operations."""'
        L += lines + ["", ""]
    lines, n_ops_all, n_body_all = kernel("_k_all", list(range(len(qs))), "")
    lines[1] = f'    """All quantities: {n_body_all} intermediates, {n_ops_all} array operations."""'
    L += lines + ["", ""]
    L.append("OPERATIONS = {" + ", ".join(f"{n!r}: {v}" for n, v in ops.items()) + f", 'evaluate': {n_ops_all}" + "}")
    L += ["", ""]

    # -- public functions ----------------------------------------------------------------------------
    L.append("# -- public functions ------------------------------------------------------------------")
    for q in qs:
        shape = repr(q.shape)
        tr = "theta.shape" + (f" + {shape}" if q.shape else "")
        L += [
            f"def {q.name}(theta, outside=\"raise\", rtol=None):",
            f'    """{q.description} [{q.label}]; float64 array of shape {tr}.',
            "",
            "    rtol: values whose floor_bound(theta) exceeds rtol are computed by the mpmath twin.",
            '    """',
            f"    return _run64(_k_{q.name}, ({shape},), theta, outside, rtol)[0]",
            "",
            "",
            f"def {q.name}_mp(theta, dps=50, outside=\"raise\"):",
            f'    """mpmath twin of {q.name}: object array of mpf (dps digits) of shape {tr}."""',
            f"    return _run_mp(_k_{q.name}, ({shape},), theta, dps, outside)[0]",
            "",
            "",
        ]
    shapes = "(" + ", ".join(repr(q.shape) for q in qs) + ("," if len(qs) == 1 else "") + ")"
    L += [
        "def evaluate(theta, outside=\"raise\", rtol=None):",
        '    """All quantities of this module at once (shared intermediates): dict name -> array."""',
        f"    return dict(zip(QUANTITIES, _run64(_k_all, {shapes}, theta, outside, rtol)))",
        "",
        "",
        "def evaluate_mp(theta, dps=50, outside=\"raise\"):",
        '    """mpmath twin of evaluate."""',
        f"    return dict(zip(QUANTITIES, _run_mp(_k_all, {shapes}, theta, dps, outside)))",
        "",
        "",
        "FUNCTIONS = {" + ", ".join(f"{q.name!r}: {q.name}" for q in qs) + "}",
        "MP_FUNCTIONS = {" + ", ".join(f"{q.name!r}: {q.name}_mp" for q in qs) + "}",
        "__all__ = [" + ", ".join(repr(n) for n in [*(q.name for q in qs), *(f"{q.name}_mp" for q in qs),
                                                      "evaluate", "evaluate_mp", "floor_bound", "IntervalError"]) + "]",
    ]
    source = "\n".join(L) + "\n"
    t_end = time.perf_counter()
    stats = {
        "constants": len(lifter.consts), "angles": len(lifter.angles), "intermediates": len(reps),
        "prelude": len(prelude), "operations": ops, "operations_all": n_ops_all, "bytes": len(source.encode()),
        "seconds": {"derive": t_derived - t_start, "cse": t_cse - t_derived, "print": t_end - t_cse,
                    "total": t_end - t_start},
    }
    return GeneratedModule(spec, source, list(graph.derived), stats)


# -- files ----------------------------------------------------------------------------------------
HEADER_KEYS = ("generator-version", "sympy-version", "input-hash", "slug", "design", "quantities", "bending-hessian")


def read_header(path) -> dict:
    """The ``# key: value`` header of a generated module ({} when it has none)."""
    out = {}
    with open(path, encoding="utf-8") as fh:
        for _ in range(12):
            line = fh.readline()
            m = re.match(r"# ([a-z-]+): (.*)$", line.rstrip("\n"))
            if m and m.group(1) in HEADER_KEYS:
                out[m.group(1)] = m.group(2)
    return out


def spec_from_header(header: dict) -> ModuleSpec:
    hess = header.get("bending-hessian", "default")
    return ModuleSpec(header["slug"], header["design"], tuple(header["quantities"].split()),
                      None if hess == "default" else hess)


def write(module: GeneratedModule, directory) -> pathlib.Path:
    directory = pathlib.Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / module.filename
    with open(path, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(module.source)
    return path


def diff(module: GeneratedModule, directory) -> str:
    """Unified diff from the file on disk to the regenerated text ('' when up to date)."""
    path = pathlib.Path(directory) / module.filename
    try:
        old = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        old = None
    if old == module.source:
        return ""
    a = [] if old is None else old.splitlines(keepends=True)
    return "".join(difflib.unified_diff(a, module.source.splitlines(keepends=True),
                                        fromfile=f"{path} (on disk{', missing' if old is None else ''})",
                                        tofile=f"{path} (regenerated)"))
