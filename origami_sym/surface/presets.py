"""The standard soft modes: the Fig. 9 kinds "bend", "twist" and "mixed" for any design
(Appendix C initial data chosen per kind), computed by :func:`compute_mode`."""

from __future__ import annotations

import numpy as np

from origami_sym.surface.profile_ode import SoftModeError
from origami_sym.surface.reconstruct import Domain
from origami_sym.surface.soft_mode import SoftMode

KINDS = ("bend", "twist", "mixed")


def _preset(design, kind):
    """Default parameters per design label and kind (Fig. 9 for Miura/Eggbox)."""
    label = getattr(design, "label", "vectors")
    if kind not in KINDS:
        raise SoftModeError(f"kind must be one of {', '.join(KINDS)}, got {kind!r}")
    if label == "miura":
        base = {"theta0": 1.0, "zeta0": 0.0, "domain": ("parallelogram", (-2, 2), (-2, 2))}
        amp = {"bend": (0.35, 0.0), "twist": (0.0, 0.25), "mixed": (0.3, 0.15)}[kind]
    elif label == "eggbox":
        base = {"theta0": 0.0, "zeta0": 0.0, "domain": ("parallelogram", (-2, 2), (-2, 2))}
        amp = {"bend": (0.25, 0.0), "twist": (0.0, 0.2), "mixed": (0.25, None)}[kind]
        if kind == "mixed":
            base["zeta0"] = 0.25
    else:
        base = {"theta0": 0.6, "zeta0": 0.0, "domain": ("parallelogram", (-1.2, 1.2), (-1.2, 1.2))}
        amp = {"bend": (0.2, 0.0), "twist": (0.0, 0.15), "mixed": (0.15, 0.1)}[kind]
    base["kappa0"], base["tau0"] = amp
    base["direction"] = "v"
    return base


def _balanced_tau(coeffs, theta0, kappa0):
    """tau with p q kappa^2 + tau^2 = 0 at theta0 (Gauss curvature 0 at s = 0; needs p q < 0)."""
    c = coeffs.evaluate(np.array([theta0]))
    pq = float(c.p[0] * c.q[0])
    if pq >= 0:
        return 0.6 * kappa0
    return float(np.sqrt(-pq) * abs(kappa0))


def _domain(spec, U0):
    if isinstance(spec, Domain):
        return spec
    kind, r1, r2 = spec
    if kind == "parallelogram":
        return Domain.parallelogram(U0, r1, r2)
    if kind == "rectangle":
        return Domain.rectangle(r1, r2)
    raise SoftModeError(f"domain kind must be 'parallelogram' or 'rectangle', got {kind!r}")


def compute_mode(design, kind, n=(41, 41), hessians=None, gauge=None, **overrides):
    from origami_sym.surface.coefficients import Coefficients

    p = _preset(design, kind)
    p.update({k: v for k, v in overrides.items() if v is not None})
    C = Coefficients(design, hessians=hessians, gauge=gauge)
    if p.get("tau0") is None:
        p["tau0"] = _balanced_tau(C, p["theta0"], p["kappa0"])
    dom = _domain(p.pop("domain"), C.U0)
    mode = SoftMode.compute(design, domain=dom, n=n, coeffs=C, **p)
    mode.params["kind"] = kind
    return mode
