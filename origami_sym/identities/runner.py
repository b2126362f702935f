"""Running the identity registry for a design, tier by tier, with timings."""

from __future__ import annotations

import random
import time
from dataclasses import dataclass, replace

import mpmath
import sympy as sp

from origami_sym.algebra.evaluate import TowerPoint
from origami_sym.identities.registry import IDENTITIES, Identity, NotApplicable, Residuals

SAMPLE_POINTS = 4
SAMPLE_DPS = (50, 100)


@dataclass
class Result:
    key: str
    label: str
    statement: str
    kind: str
    tier: str  # "exact" or "sampled"
    status: str  # "proved" | "false" | "error" | "n/a" (hypotheses not met by the design)
    method: str
    seconds: float
    detail: str = ""
    erratum: str | None = None
    cached: bool = False  # read from the disk cache (not part of the report: the verdict is the same)

    def as_dict(self):
        return {k: v for k, v in self.__dict__.items() if k != "cached"}


# the identity modules in registry order (the order of `verify` output): importing one
# registers its identities
MODULES = ("kinematics", "sec3_local_bending", "sec4_moduli", "sec5_surface", "appendix_c",
           "sec5_surface_generic", "energy")


def _load_all():
    import importlib

    for name in MODULES:
        importlib.import_module(f"origami_sym.identities.{name}")


def selected(keys=None):
    _load_all()
    if keys is None:
        return list(IDENTITIES.values())
    missing = [k for k in keys if k not in IDENTITIES]
    if missing:
        raise KeyError(f"unknown identities {missing}; known: {', '.join(IDENTITIES)}")
    return [IDENTITIES[k] for k in keys]


_PERTURBATION = sp.Rational(8, 7)


def perturbed(ident: Identity, factor=_PERTURBATION) -> Identity:
    """The same identity with its first right-hand side scaled by ``factor`` (must fail)."""

    def build(*args):
        res = ident.build(*args)
        (name, lhs, rhs), *rest = res.items
        return Residuals([(name + " (perturbed)", lhs, _scale(rhs, factor)), *rest], res.symbols,
                         res.sample_domain)

    return replace(ident, key=ident.key + "~perturbed", build=build)


def _scale(x, factor):
    if isinstance(x, sp.Basic) or isinstance(x, (int, float)):
        return sp.sympify(x) * factor
    return x * factor + (factor - 1) * (x.tower.one() if x.is_zero() else x.tower.zero())


def verify(design=None, tier="exact", keys=None, hessians=None, identities=None, use_printed=False, cache=False,
           on_result=None):
    """Results for every (selected) identity and tier. ``tier`` is exact, sampled or all.

    Designs without an exact tier (float or non-constructible entries, see
    :func:`origami_sym.kinematics.tiers.exact_tier_unavailable_reason`) get "n/a" exact results
    with the reason and, also when only the exact tier was asked for, the sampled tier on their
    exact rational stand-in
    (:func:`~origami_sym.kinematics.tiers.rationalized`). ``cache=True`` reads and writes exact-tier
    verdicts and graph nodes in the on-disk cache (:mod:`origami_sym.tensors.cache`).
    ``on_result(result)`` is called as each result is ready (progress reports)."""
    from origami_sym.kinematics.tiers import exact_tier_unavailable_reason, rationalized
    from origami_sym.tensors import DerivationGraph

    tiers = ("exact", "sampled") if tier == "all" else (tier,)
    if tier not in ("exact", "sampled", "all"):
        raise ValueError(f"tier must be exact, sampled or all, got {tier!r}")
    no_exact = exact_tier_unavailable_reason(design) if design is not None else None
    if no_exact and tier == "exact":  # no tower: say so per identity, and run the tier that applies
        tiers = ("exact", "sampled")
    graph = None
    if design is not None:
        surrogate = rationalized(design)  # the design itself when the exact tier applies
        graph = DerivationGraph(surrogate, hessians=hessians, cache=cache and not no_exact)
    use_cache = cache and identities is None
    suffix = "-printed" if use_printed else ""
    verdicts = {"design": _Verdicts.for_design(graph, "verify" + suffix) if use_cache and graph is not None
                and not no_exact else None,
                "structural": _Verdicts.structural("verify-structural" + suffix) if use_cache else None}
    results = []
    for ident in identities if identities is not None else selected(keys):
        if ident.kind == "design" and graph is None:
            continue
        builder = ident.printed if use_printed else ident.build
        if builder is None:
            continue
        store = verdicts[ident.kind] if ident.kind in verdicts else None
        for t in tiers:
            if t == "exact" and no_exact and ident.kind == "design":
                result = _not_applicable(ident, f"n/a: {no_exact}; the sampled tier checks the identities "
                                                "on the design's exact rational stand-in")
            else:
                hit = store.get(ident) if store is not None and t == "exact" else None
                result = hit or _run_one(ident, builder, t, graph)
                if store is not None and t == "exact" and hit is None:
                    store.put(result)
            results.append(result)
            if on_result is not None:
                on_result(result)
    for store in verdicts.values():
        if store is not None:
            store.save()
    return results


def _not_applicable(ident, reason):
    return Result(ident.key, ident.label, ident.statement, ident.kind, "exact", "n/a", ident.method, 0.0, reason,
                  ident.erratum)


class _Verdicts:
    """Exact-tier results in the disk cache: per design (design identities) or per engine
    (structural ones). Verdicts are deterministic functions of the design signature and the
    engine fingerprint, both in the key; errors are not stored."""

    FIELDS = ("key", "label", "statement", "kind", "tier", "status", "method", "detail", "erratum")

    def __init__(self, entry, name, tower_fp):
        self.entry, self.name, self.tower_fp = entry, name, tower_fp
        stored = entry.read(name, tower_fp) if entry is not None else None
        self.stored = stored if isinstance(stored, dict) else {}
        self.new = {}

    @classmethod
    def for_design(cls, graph, name):
        from origami_sym.tensors import cache as disk

        entry = disk.Entry.for_design(graph.design, graph.hessian_spec)
        return cls(entry, name, disk.tower_fingerprint(graph["mechanism"].tower) if entry is not None else None)

    @classmethod
    def structural(cls, name):
        """Structural identities do not depend on the design: one entry per engine, shared by all designs."""
        from origami_sym.tensors import cache as disk

        entry = disk.Entry(disk.engine_key())
        return cls(entry if entry.dir is not None else None, name, "structural")

    def get(self, ident):
        rec = self.stored.get(ident.key)
        want = {"key": ident.key, "label": ident.label, "statement": ident.statement, "kind": ident.kind,
                "tier": "exact", "method": ident.method, "erratum": ident.erratum}
        if not (isinstance(rec, dict) and set(rec) == set(self.FIELDS)
                and all(rec[k] == v for k, v in want.items())
                and rec["status"] in ("proved", "false", "n/a") and isinstance(rec["detail"], str)):
            return None
        start = time.perf_counter()
        return Result(**{k: rec[k] for k in self.FIELDS}, seconds=time.perf_counter() - start, cached=True)

    def put(self, result):
        if result.status in ("proved", "false", "n/a"):
            self.new[result.key] = {k: getattr(result, k) for k in self.FIELDS}

    def save(self):
        if self.entry is not None and self.new:
            self.entry.write(self.name, self.tower_fp, {**self.stored, **self.new})


def _run_one(ident, builder, tier, graph):
    start = time.perf_counter()
    try:
        res = builder(graph) if ident.kind == "design" else builder()
        if tier == "exact":
            ok, detail = (_exact_design if ident.kind == "design" else _exact_structural)(res)
        else:
            ok, detail = (_sampled_design if ident.kind == "design" else _sampled_structural)(res, graph)
        status = "proved" if ok else "false"
    except NotApplicable as exc:  # the design does not meet the identity's hypotheses
        status, detail = "n/a", str(exc)
    except Exception as exc:  # reported, never hidden: an identity that errors is not proved
        status, detail = "error", f"{type(exc).__name__}: {exc}"
    method = ident.method if tier == "exact" else (
        f"mpmath at {SAMPLE_DPS[0]} digits, {SAMPLE_POINTS} seeded random points, confirmed at {SAMPLE_DPS[1]}")
    return Result(ident.key, ident.label, ident.statement, ident.kind, tier, status, method,
                  time.perf_counter() - start, detail, ident.erratum)


# exact tier --------------------------------------------------------------------
def _exact_design(res):
    for name, lhs, rhs in res.items:
        if not (lhs - rhs).is_zero():
            return False, f"{name}: canonical form of lhs - rhs is nonzero"
    return True, f"{len(res.items)} residuals reduce to 0 in the quadratic tower"


def _exact_structural(res):
    for name, lhs, rhs in res.items:
        diff = sp.expand(sp.sympify(lhs) - sp.sympify(rhs))
        if diff != 0 and sp.cancel(sp.together(diff)) != 0:
            return False, f"{name}: lhs - rhs does not reduce to 0"
    return True, f"{len(res.items)} residuals expand/cancel to 0"


# sampled tier ------------------------------------------------------------------
def _sample_thetas(graph, n=SAMPLE_POINTS):
    from origami_sym.kinematics.interval import mechanism_interval

    interval = mechanism_interval(graph.design)
    lo, hi = float(interval.theta_minus), float(interval.theta_plus)
    rng = random.Random(20261213)
    margin = 0.05 * (hi - lo)
    return [sp.Rational(rng.uniform(lo + margin, hi - margin)).limit_denominator(10**6) for _ in range(n)]


def _sampled_design(res, graph):
    tower = graph["mechanism"].tower
    for theta in _sample_thetas(graph):
        for dps in SAMPLE_DPS:
            with mpmath.workdps(dps + 10):
                point = TowerPoint.at_theta(tower, mpmath.mpf(theta.p) / theta.q)
                for name, lhs, rhs in res.items:
                    a, b = point(lhs), point(rhs)
                    # relative to the size of the terms (not to 1): the verdict does not depend on
                    # the design's scale, and exact zeros evaluated as rounding noise still pass
                    scale = max(point.magnitude(lhs), point.magnitude(rhs))
                    if abs(a - b) > mpmath.mpf(10) ** (10 - dps) * scale:
                        return False, f"{name}: |lhs - rhs| = {mpmath.nstr(abs(a - b), 5)} at theta = {theta}, {dps} digits"
    return True, "all residuals below 10^-40 (50 digits) and 10^-90 (100 digits), relative to their terms"


def _sampled_structural(res, graph):
    rng = random.Random(20261213)
    for _ in range(SAMPLE_POINTS):
        subs = {}
        for sym in res.symbols:
            lo, hi = res.sample_domain(sym) if res.sample_domain else (-2, 2)
            subs[sym] = sp.Rational(rng.uniform(lo, hi)).limit_denominator(10**6)
        for dps in SAMPLE_DPS:
            for name, lhs, rhs in res.items:
                a = sp.N(sp.sympify(lhs).xreplace(subs), dps)
                b = sp.N(sp.sympify(rhs).xreplace(subs), dps)
                scale = max(abs(a), abs(b), 1)
                if abs(a - b) > sp.Float(10, dps) ** (10 - dps) * scale:
                    return False, f"{name}: |lhs - rhs| = {sp.N(abs(a - b), 5)} at a random point, {dps} digits"
    return True, "all residuals below 10^-40 (50 digits) and 10^-90 (100 digits), relative"
