"""Float64 coefficients of the effective surface theory as vectorized functions of theta.

The narrow numeric interface between the mechanism and the soft-mode solver. Everything
here is computed from :class:`origami_sym.kinematics.numeric.NumericMechanism` (first
derivatives u', v', t_i'), plus the only second-order information the surface theory
needs: p_theta = d(u.u')/dtheta and q_theta = d(v.v')/dtheta, in closed form from
frame-invariant scalars (derivation below). For the bundled designs (paper Miura, paper
Eggbox, the generic design) Gamma, Lambda, M_u0, M_v0, their theta-derivatives (hence M),
K and B are taken from the generated modules (``origami_sym.codegen.load``); the numeric
path above remains for every other design and is cross-checked against them in the tests.

Notation (Sec. 5.1): p = u.u', q = v.v', A = e3.(u x v).

* Gamma = (1/A) [[u.v', -u.u'], [v.v', -v.u']]  (rows Gamma_u0, Gamma_v0; eq:omegaParamsSolveAlg)
* Lambda = -A diag(p q, 1)                          (eq:GenPDESurf)
* M_u0 = [q u | -v],  M_v0 = [p v | u]  (columns, in-plane Cartesian components)
* M(theta, g): the matrix of eq:GenPDESurf. We DERIVED it from the compatibility condition
  d_v0 omega_u0 - d_u0 omega_v0 = omega_u0 x omega_v0 with eq:omegaParamsSolveAlg (see
  ``derivations/fig9_soft_modes.py``): with G_u = Gamma_u0.g, G_v = Gamma_v0.g and
  J w = w x e3,

      M(theta, g) [:, kappa] = G_v p J v - G_u q J u + g1 (q_theta u + q u') - g2 (p_theta v + p v')
      M(theta, g) [:, tau]   = G_v J u + G_u J v - g1 v' - g2 u'

  which is exactly the printed component list of eq:GenPDESurf (M11, M21, M12, M22 with
  M_u0' = [q_theta u + q u' | -v'], M_v0' = [p_theta v + p v' | u']); the printed M12 only
  carries a stray comma.

Second derivatives (frame-invariant, so computed in the frame of eq:fixVectors where t1, t4
are fixed, t3' = a4 x t3 and t2' = gamma' a1 x t2, a_i = t_i/|t_i|): with x13 = t1.t3,
x24 = t2.t4 and g_ij = t_i.t_j,

    p = -x13',  p_theta = -x13'' = x13 - g14 g34/|t4|^2,
    q = -x24' = -gamma' V412/|t1|,  q_theta = -(gamma'' V412 + gamma' V412')/|t1|,
    gamma' = (|t1|/|t4|) V234/V123,  gamma'' = (|t1|/|t4|) (V234' V123 - V234 V123')/V123^2,
    V123' = gamma' (g12 x13/|t1| - |t1| g23) + (g23 g14 - x13 x24)/|t4|,
    V234' = gamma' (x13 x24 - g14 g23)/|t1| + (|t4|^2 g23 - x24 g34)/|t4|,
    V412' = gamma' (g14 g12 - |t1|^2 x24)/|t1|.

(tested against the exact graph's M_u0', M_v0' at 40 digits, tests/test_surface_modes.py).

Gauge: ``gauge=phi`` (a callable theta -> (phi, dphi/dtheta)) rotates the whole mechanism
output by Q(phi(theta)) about e3 (u -> Q u, u' -> Q u' + phi' e3 x Q u, ...): the surface
theory is covariant under this change (kappa, tau, theta, y_eff up to a rigid motion and
the energy are invariant), which the tests use.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from origami_sym.kinematics.numeric import NumericMechanism, cross, dot
from origami_sym.tensors import bending

E3 = np.array([0.0, 0.0, 1.0])


def _J(w):
    """w x e3 for (..., 3) vectors."""
    return np.stack([w[..., 1], -w[..., 0], np.zeros_like(w[..., 0])], axis=-1)


def _rotz(phi):
    c, s = np.cos(phi), np.sin(phi)
    z, o = np.zeros_like(phi), np.ones_like(phi)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


class Coefficients:
    """Vectorized float64 coefficients for ``design`` (see module docstring).

    ``hessians``: bending Hessian spec for the moduli (``origami_sym.tensors.bending.hessians``);
    ``printed_moduli=True`` uses eq:bendingModuli as printed. ``gauge``: optional in-plane gauge.
    """

    def __init__(self, design, hessians=None, gauge=None, mechanism=None, printed_moduli=False):
        self.design = design
        self.mechanism = mechanism or NumericMechanism(design)
        self.hessians = hessians
        self.gauge = gauge
        iv = self.mechanism.interval
        self.interval = (float(iv[0]), float(iv[1])) if iv is not None else None
        self.moduli = float_moduli(design.floats, hessians, printed=printed_moduli)
        u0 = np.array([float(x) for x in design.u0][:2])
        v0 = np.array([float(x) for x in design.v0][:2])
        self.U0 = np.stack([u0, v0], axis=1)  # columns u0~, v0~
        self._cache = (None, None)
        # the generated module of a bundled design supplies Gamma, Lambda, M_u0, M_v0 (and their
        # theta-derivatives for M), K and B; it is built for the default Hessian and gauge
        self.generated = (_generated_module(design) if gauge is None and hessians is None and not printed_moduli
                          else None)

    # -- the one evaluation ---------------------------------------------------------------
    def evaluate(self, theta):
        """All coefficients at ``theta`` (any shape S) as a namespace of float64 arrays."""
        th = np.asarray(theta, dtype=float)
        key = th.tobytes() + bytes(str(th.shape), "ascii")
        if self._cache[0] == key:
            return self._cache[1]
        st = self.mechanism.state(th, outside="nan")
        t, dt = st.t, st.dt
        u, v, du, dv, A_eff = st.u, st.v, st.du, st.dv, st.A_eff
        if self.gauge is not None:
            phi, dphi = self.gauge(th)
            Q = _rotz(np.asarray(phi, dtype=float) + 0 * th)
            dphi = np.asarray(dphi, dtype=float) + 0 * th
            rot = lambda w: np.einsum("...ij,...j->...i", Q, w)  # noqa: E731
            rotm = lambda w: np.einsum("...ij,...kj->...ki", Q, w)  # rows of (...,4,3)  # noqa: E731
            u_n, v_n = rot(u), rot(v)
            du = rot(du) - dphi[..., None] * _J(u_n)  # phi' e3 x (Q u) = -phi' J(Q u)
            dv = rot(dv) - dphi[..., None] * _J(v_n)
            u, v = u_n, v_n
            t_n = rotm(t)
            dt = rotm(dt) - dphi[..., None, None] * _J(t_n)
            t = t_n
            A_eff = np.einsum("...ij,...jk->...ik", Q, A_eff)
        c = SimpleNamespace(theta=th, t=t, dt=dt, u=u, v=v, du=du, dv=dv, A_eff=A_eff, nu=st.nu)
        c.A = u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]
        c.dA = (du[..., 0] * v[..., 1] - du[..., 1] * v[..., 0] + u[..., 0] * dv[..., 1] - u[..., 1] * dv[..., 0])
        c.p, c.q = dot(u, du), dot(v, dv)
        c.uv_p, c.vu_p = dot(u, dv), dot(v, du)  # u.v', v.u'
        # second-order scalars (module docstring)
        t1, t2, t3, t4 = (t[..., i, :] for i in range(4))
        g = lambda a, b: dot(a, b)  # noqa: E731
        n1, n4 = np.sqrt(g(t1, t1)), np.sqrt(g(t4, t4))
        g12, g23, g34, g14 = g(t1, t2), g(t2, t3), g(t3, t4), g(t1, t4)
        x13, x24 = g(t1, t3), g(t2, t4)
        V123, V234, V412 = dot(t1, cross(t2, t3)), dot(t2, cross(t3, t4)), dot(t4, cross(t1, t2))
        gp = n1 / n4 * V234 / V123
        dV123 = gp * (g12 * x13 / n1 - n1 * g23) + (g23 * g14 - x13 * x24) / n4
        dV234 = gp * (x13 * x24 - g14 * g23) / n1 + (n4 ** 2 * g23 - x24 * g34) / n4
        dV412 = gp * (g14 * g12 - n1 ** 2 * x24) / n1
        gpp = n1 / n4 * (dV234 * V123 - V234 * dV123) / V123 ** 2
        c.dp = x13 - g14 * g34 / n4 ** 2
        c.dq = -(gpp * V412 + gp * dV412) / n1
        c.gamma_prime, c.gamma_second = gp, gpp
        c.V = np.stack([V123, V234, dot(t3, cross(t4, t1)), V412], axis=-1)
        # Gamma, Lambda, M_u0, M_v0 and their theta-derivatives
        A = c.A
        c.Gamma = np.stack([np.stack([c.uv_p / A, -c.p / A], -1), np.stack([c.q / A, -c.vu_p / A], -1)], -2)
        c.Gamma_u0, c.Gamma_v0 = c.Gamma[..., 0, :], c.Gamma[..., 1, :]
        z = np.zeros_like(A)
        c.Lambda = np.stack([np.stack([-A * c.p * c.q, z], -1), np.stack([z, -A], -1)], -2)
        col = lambda a, b: np.stack([a[..., :2], b[..., :2]], axis=-1)  # noqa: E731  columns -> 2x2
        c.M_u0 = col(c.q[..., None] * u, -v)
        c.M_v0 = col(c.p[..., None] * v, u)
        c.dM_u0 = col(c.dq[..., None] * u + c.q[..., None] * du, -dv)
        c.dM_v0 = col(c.dp[..., None] * v + c.p[..., None] * dv, du)
        # stiffness (eq:stiffnessTensor) with the moduli b_k
        a1 = np.concatenate([cross(t2, t3), dot(t3, dt[..., 1, :])[..., None]], -1)
        a3 = np.concatenate([cross(t1, t4), -dot(t1, dt[..., 3, :])[..., None]], -1)
        a2 = np.concatenate([cross(t3, t4), dot(dt[..., 2, :], t4)[..., None]], -1)
        a4 = np.concatenate([cross(t2, t1), -dot(dt[..., 0, :], t2)[..., None]], -1)
        V341 = c.V[..., 2]
        outer = lambda a, Vk: np.einsum("...i,...j->...ij", a, a) / (Vk ** 2)[..., None, None]  # noqa: E731
        b = self.moduli
        c.K_u0 = b[0] * outer(a1, V123) + b[2] * outer(a3, V341)
        c.K_v0 = b[1] * outer(a2, V234) + b[3] * outer(a4, V412)
        # B of eq:theKappas1 (4x8, columns omega_u0, dtheta_u0, omega_v0, dtheta_v0)
        zr = np.zeros(th.shape + (4,))
        r1 = np.concatenate([a1 / V123[..., None], zr], -1)
        r2 = np.concatenate([zr, a2 / V234[..., None]], -1)
        r3 = np.concatenate([np.concatenate([cross(t4, t1), dot(t1, dt[..., 3, :])[..., None]], -1)
                             / dot(t3, cross(t1, t4))[..., None], zr], -1)
        r4 = np.concatenate([zr, np.concatenate([cross(t1, t2), dot(dt[..., 0, :], t2)[..., None]], -1)
                             / dot(t4, cross(t2, t1))[..., None]], -1)
        c.B = np.stack([r1, r2, r3, r4], axis=-2)
        c.source = "numeric mechanism"
        if self.generated is not None:
            for name in _GENERATED:
                setattr(c, name, getattr(self.generated, name)(th, outside="nan"))
            c.Gamma_u0, c.Gamma_v0 = c.Gamma[..., 0, :], c.Gamma[..., 1, :]
            c.source = f"generated module {self.generated.__name__}"
        self._cache = (key, c)
        return c

    # -- named accessors (the interface) ----------------------------------------------------
    def __getattr__(self, name):
        if name in _FIELDS:
            return lambda theta: getattr(self.evaluate(theta), name)
        raise AttributeError(name)

    def M(self, theta, gvec):
        """M(theta, g) of eq:GenPDESurf (columns kappa, tau), g = (g1, g2) broadcastable; from the
        generated M_u0', M_v0' when a generated module is in use (the printed form, proved equal)."""
        c = self.evaluate(theta)
        return m_matrix_printed(c, gvec) if self.generated is not None else m_matrix(c, gvec)

    def interior_margin(self, theta):
        """Distance of theta to the nearer interval end (inf when the interval is unknown)."""
        if self.interval is None:
            return np.inf
        th = np.asarray(theta, dtype=float)
        return np.minimum(th - self.interval[0], self.interval[1] - th)


_GENERATED = ("Gamma", "Lambda", "M_u0", "M_v0", "dM_u0", "dM_v0", "K_u0", "K_v0", "B")


def _generated_module(design):
    """The generated module (origami_sym.codegen.load) of a bundled design, or None: the one whose
    header records this design's signature (origami_sym.designs.signature; reading the headers
    is cheaper than parsing every bundled design)."""
    from origami_sym.codegen.header import read_header
    from origami_sym.codegen.loader import find, load
    from origami_sym.codegen.spec import BUNDLED  # not via codegen.generator, which imports the whole generator
    from origami_sym.designs.signature import design_signature

    want = f"sha256:{design_signature(design)}"
    for slug in BUNDLED:
        try:
            if read_header(find(slug)).get("design-signature") == want:
                return load(slug)
        except Exception:  # a missing/unloadable module only means: use the numeric path
            return None
    return None


def float_moduli(t_r, hessian_spec=None, printed=False):
    """b_1..b_4 of :func:`origami_sym.tensors.bending.bending_moduli` in float64 from the float
    crease vectors ``t_r`` (4, 3): every term is rotation-invariant, so ``design.floats`` serves.
    b_i = |t_i x t_j| (b^a, b^b).H_i.(b^a, b^b) / (2 |u0 x v0|), b_ij^-+ = |t_i -+ t_j|; the
    printed form has (b^a, b^b) scaled by |t_i x t_j| (tensors/bending.py)."""
    t = np.asarray(t_r, dtype=float)
    area0 = np.linalg.norm(np.cross(t[0] - t[2], t[1] - t[3]))
    out = []
    for (i, j), H in zip(bending.PANELS, bending.hessians(hessian_spec)):
        ti, tj = t[i - 1], t[j - 1]
        bm, bp = np.linalg.norm(ti - tj), np.linalg.norm(ti + tj)
        vec = np.array([bm, bp] if bending.ORDER_MINUS_FIRST[(i, j)] else [bp, bm])
        panel_area = np.linalg.norm(np.cross(ti, tj))
        Hf = np.array(H.tolist(), dtype=float)
        if printed:
            vec = vec * panel_area
            out.append(vec @ Hf @ vec / (2 * area0))
        else:
            out.append(panel_area * (vec @ Hf @ vec) / (2 * area0))
    return np.array(out)


_FIELDS = ("u", "v", "du", "dv", "A", "dA", "p", "q", "dp", "dq", "Gamma", "Gamma_u0", "Gamma_v0", "Lambda",
           "M_u0", "M_v0", "dM_u0", "dM_v0", "K_u0", "K_v0", "B", "A_eff", "t", "dt", "nu")


def m_matrix(c, gvec):
    """M(theta, g) from a coefficient namespace ``c`` (module docstring; (..., 2, 2))."""
    g = np.asarray(gvec, dtype=float)
    g1, g2 = g[..., 0], g[..., 1]
    Gu = c.Gamma_u0[..., 0] * g1 + c.Gamma_u0[..., 1] * g2
    Gv = c.Gamma_v0[..., 0] * g1 + c.Gamma_v0[..., 1] * g2
    e = lambda s: np.asarray(s)[..., None]  # noqa: E731
    u, v, du, dv = c.u, c.v, c.du, c.dv
    k = (e(Gv * c.p) * _J(v) - e(Gu * c.q) * _J(u) + e(g1) * (e(c.dq) * u + e(c.q) * du)
         - e(g2) * (e(c.dp) * v + e(c.p) * dv))
    t = e(Gv) * _J(u) + e(Gu) * _J(v) - e(g1) * dv - e(g2) * du
    return np.stack([k[..., :2], t[..., :2]], axis=-1)


def m_matrix_printed(c, gvec):
    """M(theta, g) transcribed from the printed component list of eq:GenPDESurf (M12's comma dropped)."""
    g = np.asarray(gvec, dtype=float)
    g1, g2 = g[..., 0], g[..., 1]
    G1 = c.Gamma[..., 0, 0] * g1 + c.Gamma[..., 0, 1] * g2  # e1 . Gamma g
    G2 = c.Gamma[..., 1, 0] * g1 + c.Gamma[..., 1, 1] * g2
    u, v, p, q, dMu, dMv = c.u, c.v, c.p, c.q, c.dM_u0, c.dM_v0
    M11 = -G1 * q * u[..., 1] + G2 * p * v[..., 1] + g1 * dMu[..., 0, 0] - g2 * dMv[..., 0, 0]
    M21 = G1 * q * u[..., 0] - G2 * p * v[..., 0] + g1 * dMu[..., 1, 0] - g2 * dMv[..., 1, 0]
    M12 = G1 * v[..., 1] + G2 * u[..., 1] + g1 * dMu[..., 0, 1] - g2 * dMv[..., 0, 1]
    M22 = -G1 * v[..., 0] - G2 * u[..., 0] + g1 * dMu[..., 1, 1] - g2 * dMv[..., 1, 1]
    return np.stack([np.stack([M11, M12], -1), np.stack([M21, M22], -1)], -2)


__all__ = ["Coefficients", "float_moduli", "m_matrix", "m_matrix_printed"]
