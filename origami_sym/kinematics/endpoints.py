"""The result types of the mechanism interval: its two ends and why each end ends it.

Shared by the exact interval (:mod:`origami_sym.kinematics.interval`) and the numeric one
(:mod:`origami_sym.kinematics.interval_numeric`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mpmath
import sympy as sp

from origami_sym.designs.design import TRIPLES
from origami_sym.errors import IntervalError

REASONS = {
    (1, 2, 3): "V_123 = t1.(t2 x t3) -> 0: creases t1, t2, t3 become coplanar",
    (2, 3, 4): "V_234 = t2.(t3 x t4) -> 0: creases t2, t3, t4 become coplanar",
    (3, 4, 1): "V_341 = t3.(t4 x t1) -> 0: creases t3, t4, t1 become coplanar",
    (4, 1, 2): "V_412 = t4.(t1 x t2) -> 0: creases t4, t1, t2 become coplanar",
    "Delta": "the gamma equation b cos(gamma) + c sin(gamma) = d loses its real root (Delta = b^2 + c^2 - d^2 -> 0;"
             " the two roots merge, so V_123 = |t1r| d f_comp/d gamma -> 0 as well)",
}


@dataclass
class Endpoint:
    theta: mpmath.mpf  # 50+ significant digits
    exact: sp.Expr | None  # closed form, when the minimal polynomial has degree <= 2
    s_minimal_polynomial: str  # minimal polynomial of s = tan(theta/2) over Q
    vanishing: list = field(default_factory=list)  # keys of REASONS
    # numeric ends (designs outside the exact tier): |theta - true end| <= error_bound;
    # None for the exact tier's ends (certified root isolation at 60+ digits)
    error_bound: mpmath.mpf | None = None

    def significant_digits(self, limit=30) -> int:
        """How many significant digits of ``theta`` are certified (at most ``limit``)."""
        if self.error_bound is None:
            return limit
        if self.error_bound == 0 or self.theta == 0:
            return limit
        digits = int(mpmath.floor(mpmath.log10(abs(self.theta) / self.error_bound)))
        return max(1, min(limit, digits))

    def theta_text(self, limit=30) -> str:
        """theta with only the certified digits, and its bound when it is numeric."""
        text = mpmath.nstr(self.theta, self.significant_digits(limit))
        if self.error_bound is not None:
            text += f" (+- {mpmath.nstr(self.error_bound, 2)})"
        return text

    @property
    def reasons(self):
        if all(ijk in self.vanishing for ijk in TRIPLES):
            return ["all creases become coplanar (flat or fully folded state): V_123 = V_234 = V_341 = V_412 = 0"
                    + (", and Delta = 0 (the two gamma roots merge)" if "Delta" in self.vanishing else "")]
        return [REASONS[k] for k in self.vanishing]

    def as_dict(self):
        out = {
            "theta": mpmath.nstr(self.theta, self.significant_digits(40)),
            "exact": None if self.exact is None else str(self.exact),
            "tan_half_minimal_polynomial": self.s_minimal_polynomial,
            "vanishing": ["Delta" if k == "Delta" else "V_" + "".join(map(str, k)) for k in self.vanishing],
            "reasons": self.reasons,
        }
        if self.error_bound is not None:
            out["error_bound"] = mpmath.nstr(self.error_bound, 3)
        return out


@dataclass
class MechanismInterval:
    minus: Endpoint
    plus: Endpoint

    @property
    def theta_minus(self):
        return self.minus.theta

    @property
    def theta_plus(self):
        return self.plus.theta

    def contains(self, theta) -> bool:
        return self.theta_minus < theta < self.theta_plus

    def check(self, theta, name="theta"):
        if not self.contains(theta):
            raise IntervalError(
                f"{name} = {theta} is outside the mechanism interval ({mpmath.nstr(self.theta_minus, 12)}, "
                f"{mpmath.nstr(self.theta_plus, 12)}) where the mountain-valley assignment is preserved "
                "(eq:MVPreserve)"
            )

    def as_dict(self):
        return {"theta_minus": self.minus.as_dict(), "theta_plus": self.plus.as_dict()}
