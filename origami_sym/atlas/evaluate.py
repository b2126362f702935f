"""Evaluating one chunk of designs: the rows of the sweep table (one per design and theta).

Everything per (design, theta) comes from the parametric generated kernels
(``generated/parametric_<family>.py``, NumPy only): validity and the violated condition,
the interval with the error bound of each end (certified solve for sector angles), nu, the
signs of the Gauss curvature of pure bend and twist (eq:signGC), the
bending moduli and the eigenvalues of K_u0/K_v0. Quantities the kernels do not have (any
``eval`` name, e.g. ``t1`` or ``K_u0``) and the optional expensive columns (``verify``,
``soft_mode``) are computed per design through the engine's ordinary paths; a design that
fails there records its error in the ``error`` column of its rows and never stops the chunk.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field

import numpy as np

# columns every table has, after the free parameters
STANDARD = ("nu", "gauss_sign_bend", "gauss_sign_twist", "b_1", "b_2", "b_3", "b_4",
            "K_u0_eig_min", "K_u0_eig_max", "K_v0_eig_min", "K_v0_eig_max")
_EUCLIDEAN_REL = 1e-12  # |sum of sector angles - 2 pi| <= 1e-12 * 2 pi


@dataclass(frozen=True)
class EvalConfig:
    """What is computed for every design (picklable: shipped to the workers)."""

    family: object  # sweep.family.FamilySpec
    theta: tuple = ()  # absolute values
    theta_fraction: tuple = ()  # fractions of (theta-, theta+)
    quantities: tuple = ()  # extra eval names
    verify: bool = False
    soft_mode: str | None = None
    fault: dict = field(default_factory=dict, compare=False)  # tests only: see engine._maybe_fail

    def key(self) -> str:
        """Hash of everything that changes the rows (not the fault hook)."""
        payload = {"family": self.family.family, "bindings": [list(map(str, b)) for b in self.family.bindings],
                   "theta": [float(x).hex() for x in self.theta],
                   "theta_fraction": [float(x).hex() for x in self.theta_fraction],
                   "quantities": list(self.quantities), "verify": self.verify, "soft_mode": self.soft_mode,
                   "table": TABLE_VERSION}
        return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


TABLE_VERSION = "2"  # 2: theta_minus_error, theta_plus_error, certified interval ends


def parameter_signature(family, point: dict) -> str:
    """The key of one parameter point of a family: a hash of (parametric family, every module
    parameter as its exact binary float). It stands in for
    :func:`origami_sym.designs.signature.parameter_signature` on purpose: that one signs a parsed
    Design, and building a SymPy Design per point would cost more than evaluating the whole
    chunk with the parametric kernels; two equal points of one family get equal keys."""
    values = [float(point[v]).hex() if kind == "free" else float(v).hex() for _, (kind, v) in family.bindings]
    text = json.dumps([family.family, [p for p, _ in family.bindings], values])
    return hashlib.sha256(text.encode()).hexdigest()[:32]


_MODULES = {}


def parametric_module(family_name):
    if family_name not in _MODULES:
        from origami_sym.codegen.loader import load

        _MODULES[family_name] = load(f"parametric_{family_name}")
    return _MODULES[family_name]


def evaluate_chunk(config: EvalConfig, block: dict) -> dict:
    """Columns (name -> list/array) of the rows of the designs in ``block``.

    ``block``: free parameter name -> array, plus ``design_index`` (int array).
    """
    fam = config.family
    m = parametric_module(fam.family)
    n = len(block["design_index"])
    params = [np.broadcast_to(np.asarray(p, dtype=float), (n,)) for p in fam.values(block)]
    code = m.validity(*params)
    valid = code == 0
    lo, hi, err_lo, err_hi, interval_code = m.interval_with_errors(*params)
    # a valid design whose interval end cannot be certified in float64 keeps valid = True, gets
    # NaN ends (so no row is inside) and the reason in its rows
    reason = np.where(code != 0, m.reasons(code), m.interval_reasons(interval_code))
    euclid = np.abs(m.reference(*params)["angle_sum"] - 2 * math.pi) <= _EUCLIDEAN_REL * 2 * math.pi
    thetas = [(float(t), math.nan) for t in config.theta] + [(None, float(f)) for f in config.theta_fraction]
    k = len(thetas)
    rep = lambda a: np.repeat(np.asarray(a), k)  # noqa: E731  design-major, theta-minor order
    th = np.empty((n, k))
    frac = np.empty((n, k))
    for j, (t, f) in enumerate(thetas):
        th[:, j] = lo + f * (hi - lo) if t is None else t
        frac[:, j] = f
    th, frac = th.reshape(-1), frac.reshape(-1)
    with np.errstate(invalid="ignore"):
        inside = rep(valid) & (rep(lo) < th) & (th < rep(hi))
    kernel_names = [q for q in (*STANDARD, *config.quantities) if q in m.QUANTITIES]
    # rows that are masked below (invalid design, theta outside) may give NaN: never an exception
    values = m.evaluate(kernel_names, np.where(inside, th, 0.0), *[rep(p) for p in params], outside="ignore")
    cols = {"design_index": rep(block["design_index"]).astype(np.int64)}
    for name in fam.free:
        cols[name] = rep(block[name]).astype(float)
    signature = [parameter_signature(fam, {v: block[v][i] for v in fam.free}) for i in range(n)]
    texts = [fam.design_text({v: block[v][i] for v in fam.free}) for i in range(n)]
    cols.update({
        "theta_index": np.tile(np.arange(k), n).astype(np.int64), "theta": th, "theta_fraction": frac,
        "valid": rep(valid), "reason": rep(reason).astype(str), "theta_minus": rep(lo), "theta_plus": rep(hi),
        "theta_minus_error": rep(err_lo), "theta_plus_error": rep(err_hi),
        "inside": inside, "euclidean": rep(euclid) & rep(valid), "signature": rep(signature).astype(str),
        "design": rep(texts).astype(str),
    })
    for name in kernel_names:
        cols[name] = np.where(inside, values[name], np.nan)
    errors = [""] * (n * k)
    extra = [q for q in config.quantities if q not in m.QUANTITIES]
    if extra or config.verify or config.soft_mode:
        _per_design(config, texts, valid, (lo, hi), th, inside, k, extra, cols, errors)
    cols["error"] = np.array(errors, dtype=object).astype(str)
    return cols


def _per_design(config, texts, valid, interval, th, inside, k, extra, cols, errors):
    """Extra eval quantities, verification and soft modes, one design at a time."""
    from origami_sym.atlas.per_design import design_columns

    n = len(texts)
    per = [design_columns(config, texts[i], th[i * k:(i + 1) * k], inside[i * k:(i + 1) * k], extra,
                          (float(interval[0][i]), float(interval[1][i]))) if valid[i] else None for i in range(n)]
    names = list(extra) + (["verify"] if config.verify else []) + (
        ["soft_mode_energy", "soft_mode_checks"] if config.soft_mode else [])
    for name in names:
        col = []
        for i in range(n):
            for j in range(k):
                col.append(None if per[i] is None else per[i]["values"].get(name, [None] * k)[j])
        cols[name] = col
    for i in range(n):
        if per[i] is not None and per[i]["error"]:
            for j in range(k):
                errors[i * k + j] = per[i]["error"]
