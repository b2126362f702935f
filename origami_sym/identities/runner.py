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

    def as_dict(self):
        return dict(self.__dict__)


def _load_all():
    # importing the modules registers their identities
    from origami_sym.identities import kinematics  # noqa: F401

    for name in ("local_bending", "surface", "energy"):
        try:
            __import__(f"origami_sym.identities.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"origami_sym.identities.{name}":
                raise


def selected(keys=None):
    _load_all()
    if keys is None:
        return list(IDENTITIES.values())
    missing = [k for k in keys if k not in IDENTITIES]
    if missing:
        raise KeyError(f"unknown identities {missing}; known: {', '.join(IDENTITIES)}")
    return [IDENTITIES[k] for k in keys]


def perturbed(ident: Identity, factor=sp.Rational(8, 7)) -> Identity:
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


def verify(design=None, tier="exact", keys=None, hessians=None, identities=None, use_printed=False):
    """Results for every (selected) identity and tier. ``tier`` is exact, sampled or all."""
    from origami_sym.errors import InexactDesignError
    from origami_sym.kinematics.tiers import exact_tier_unavailable_reason, rationalized
    from origami_sym.tensors import DerivationGraph

    tiers = ("exact", "sampled") if tier == "all" else (tier,)
    reason = exact_tier_unavailable_reason(design) if design is not None and "exact" in tiers else None
    if reason is not None and tier == "exact":
        raise InexactDesignError(f"exact verification does not apply: {reason} (the sampled tier does)")
    # the sampled tier evaluates the exact tower of the design's rational stand-in when the
    # design itself is outside the exact tier (floats, non-constructible numbers)
    graph = DerivationGraph(rationalized(design), hessians=hessians) if design is not None else None
    results = []
    for ident in identities if identities is not None else selected(keys):
        if ident.kind == "design" and graph is None:
            continue
        builder = ident.printed if use_printed else ident.build
        if builder is None:
            continue
        for t in tiers:
            if t == "exact" and reason is not None and ident.kind == "design":
                results.append(Result(ident.key, ident.label, ident.statement, ident.kind, t, "n/a",
                                      ident.method, 0.0, reason, ident.erratum))
            else:
                results.append(_run_one(ident, builder, t, graph))
    return results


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
