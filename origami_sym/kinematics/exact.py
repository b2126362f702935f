"""The exact mechanism t_i(theta) of Appendix A in the quadratic tower.

Construction (eq:fixVectors - eq:MechConstruct2), with s = tan(theta/2):

* t1d = t1r, t4d = t4r (eq:fixVectors);
* t3d(theta) = R_{t4r}(theta) t3r (eq:getDefCreases), rational in s;
* t2d(gamma) = R_{t1r}(gamma) t2r = P t2r + cos(gamma) (t2r - P t2r) + sin(gamma) (t1r/|t1r| x t2r),
  so f_comp (eq:fcompCompat) reads  b cos(gamma) + c sin(gamma) = d  with
  b = (t2r - P t2r).t3d, c = (t1r/|t1r| x t2r).t3d, d = t2r.t3r - (P t2r).t3d.
  Its solutions are cos(gamma) = (b d + c w)/(b^2 + c^2), sin(gamma) = (c d - b w)/(b^2 + c^2)
  with w^2 = Delta = b^2 + c^2 - d^2. At theta = 0, d = b and Delta = c^2, so gamma(0) = 0
  exactly when w(0) = c(0): the branch is w = sign(c(0)) sqrt(Delta). Since
  dDelta/dgamma-type degeneracy Delta = 0 happens only where the two roots merge (there
  V_123 = |t1r| df_comp/dgamma = 0), this branch is continuous on the whole interval.
* R0(theta) (eq:MechConstruct1-2): with u_d = t1d - t3d, v_d = t2d - t4d, n = u_d x v_d,
  R0 maps (u_d/|u_d|, n/|n|) to (u0/|u0|, e3). Gauge: u(theta) stays parallel to u0; any
  other choice differs by a rotation about e3 (it changes Gamma, M, K, not the physics).

The tower levels are: design constants, then ``w`` (= sqrt(Delta), unless Delta is a
square), ``|u|`` and ``A = e3.(u x v) = |u_d x v_d|``.
"""

from __future__ import annotations

from functools import cached_property

from origami_sym.algebra.numbers import numeric_sign, to_tower
from origami_sym.algebra.tower import MAX_CONSTANT_LEVELS, Tower
from origami_sym.algebra.vec3 import cross, dot
from origami_sym.designs.design import TRIPLES, Design


def scale(c, a):
    return [c * x for x in a]


def add(a, b):
    return [x + y for x, y in zip(a, b)]


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


class ExactMechanism:
    """Exact t_i(theta), t_i'(theta) and derived quantities for an exact design."""

    def __init__(self, design: Design):
        design.require_exact("the exact mechanism")
        self.design = design
        self.tower = T = Tower(max_constant_levels=MAX_CONSTANT_LEVELS)
        # Work from the unrotated vertex when the design was placed by to_bravais_frame:
        # the frame rotation Q is absorbed into R0 (then f_k = e_k, since Q u0 || e1).
        vectors = design.source if design.source is not None else design.t_r
        self.t_r = [[to_tower(x, T, where=f"t{i + 1}r entry") for x in t] for i, t in enumerate(vectors)]
        t1, t2, t3, t4 = self.t_r
        self.norm_t1 = T.sqrt(dot(t1, t1), "n1", "constant", numeric_sign)
        self.norm_t4 = T.sqrt(dot(t4, t4), "n4", "constant", numeric_sign)
        self.f3 = [T.zero(), T.zero(), T.one()]
        if design.source is not None:
            self.f1 = [T.one(), T.zero(), T.zero()]
        else:
            u0 = sub(t1, t3)
            self.f1 = scale(T.sqrt(dot(u0, u0), "norm_u0", "constant", numeric_sign).inverse(), u0)
        self.f2 = cross(self.f3, self.f1)
        _ = self.reference_lattice  # adjoin its constant levels before any theta level
        self._build_dynamic()
        T.max_constant_levels = None  # the cap is on the design's roots, not on derived quantities

    # Appendix A ------------------------------------------------------------------
    def _build_dynamic(self):
        T = self.tower
        t1, t2, t3, t4 = self.t_r
        cos_t, sin_t = T.cos_theta(), T.sin_theta()
        p4 = scale(dot(t3, t4) / dot(t4, t4), t4)
        side4 = scale(self.norm_t4.inverse(), cross(t4, t3))
        self.t3d = add(add(p4, scale(cos_t, sub(t3, p4))), scale(sin_t, side4))

        p1 = scale(dot(t2, t1) / dot(t1, t1), t1)
        perp1 = sub(t2, p1)
        side1 = scale(self.norm_t1.inverse(), cross(t1, t2))
        b = dot(perp1, self.t3d)
        c = dot(side1, self.t3d)
        d = dot(t2, t3) - dot(p1, self.t3d)
        self.gamma_coefficients = (b, c, d)
        self.Delta = b * b + c * c - d * d
        sign_c0 = numeric_sign(c)
        self.w = T.sqrt(self.Delta, "w", "theta", lambda cand: sign_c0 * numeric_sign(cand))
        bc = (b * b + c * c).inverse()
        self.cos_gamma = (b * d + c * self.w) * bc
        self.sin_gamma = (c * d - b * self.w) * bc
        self.t2d = add(add(p1, scale(self.cos_gamma, perp1)), scale(self.sin_gamma, side1))

        self.t_d = [t1, self.t2d, self.t3d, t4]
        u_d, v_d = sub(t1, self.t3d), sub(self.t2d, t4)
        n = cross(u_d, v_d)
        self.u_sq = dot(u_d, u_d)
        self.v_sq = dot(v_d, v_d)
        self.norm_u = T.sqrt(self.u_sq, "norm_u", "theta", numeric_sign)
        self.A = T.sqrt(dot(n, n), "A", "theta", numeric_sign)
        inv_u, inv_A = self.norm_u.inverse(), self.A.inverse()
        e1 = scale(inv_u, u_d)
        e3 = scale(inv_A, n)
        e2 = cross(e3, e1)
        # t_i(theta) = R0 t_i^d = sum_k (e_k . t_i^d) f_k  (eq:MechConstruct1)
        self.t = [
            add(add(scale(dot(e1, td), self.f1), scale(dot(e2, td), self.f2)), scale(dot(e3, td), self.f3))
            for td in self.t_d
        ]

    # derived quantities ----------------------------------------------------------
    @cached_property
    def dt(self):
        """t_i'(theta), i = 1..4."""
        return [[x.d_dtheta() for x in t] for t in self.t]

    @property
    def u(self):
        return sub(self.t[0], self.t[2])

    @property
    def v(self):
        return sub(self.t[1], self.t[3])

    @cached_property
    def du(self):
        return sub(self.dt[0], self.dt[2])

    @cached_property
    def dv(self):
        return sub(self.dt[1], self.dt[3])

    def V(self, ijk):
        """V_ijk(theta) = t_i . (t_j x t_k), computed from t^d (rotation invariant)."""
        i, j, k = ijk
        return dot(self.t_d[i - 1], cross(self.t_d[j - 1], self.t_d[k - 1]))

    @cached_property
    def gamma_prime(self):
        """eq:gammaPrime: gamma' = |t1r|/|t4r| V_234/V_123 (on t^d)."""
        return self.norm_t1 / self.norm_t4 * self.V((2, 3, 4)) / self.V((1, 2, 3))

    @cached_property
    def u_dot_du(self):
        return dot(self.du, self.u)

    @cached_property
    def v_dot_dv(self):
        return dot(self.dv, self.v)

    @cached_property
    def poisson_ratio(self):
        """eq:PoissonsRatioDesign: nu = -(|v|^2/|u|^2) (u'.u)/(v'.v)."""
        return -(self.v_sq / self.u_sq) * self.u_dot_du / self.v_dot_dv

    @cached_property
    def reference_lattice(self):
        """(u0~, v0~): the reference lattice vectors in the e1-e2 plane, exact."""
        T = self.tower
        if self.design.source is None:
            u0, v0 = self.design.u0, self.design.v0
            return [to_tower(u0[0], T), to_tower(u0[1], T)], [to_tower(v0[0], T), to_tower(v0[1], T)]
        t1, t2, t3, t4 = self.t_r
        u0, v0 = sub(t1, t3), sub(t2, t4)
        n0 = cross(u0, v0)  # reference lattice, before the frame rotation
        norm_u0 = T.sqrt(dot(u0, u0), "norm_u0", "constant", numeric_sign)
        area0 = T.sqrt(dot(n0, n0), "A0", "constant", numeric_sign)
        return [norm_u0, T.zero()], [dot(u0, v0) / norm_u0, area0 / norm_u0]

    @cached_property
    def A_eff(self):
        """eq:shapeTensor: the 3x2 matrix with A_eff u0~ = u, A_eff v0~ = v."""
        (a, c), (b, d) = self.reference_lattice  # [[a, b], [c, d]] = [u0~ v0~]
        det = a * d - b * c
        inv = [[d / det, -b / det], [-c / det, a / det]]
        cols = [self.u, self.v]
        return [[cols[0][r] * inv[0][col] + cols[1][r] * inv[1][col] for col in range(2)] for r in range(3)]

    def reference_triple_signs(self):
        """Signs of V_123, V_234, V_341, V_412 at the reference state (eq:MVPreserve)."""
        return {ijk: numeric_sign(self.V(ijk)) for ijk in TRIPLES}
