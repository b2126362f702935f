"""A computed soft mode (the SoftMode object): the profile ODE solution (profile_ode), the
reconstructed surface, its checks and its energy.

``SoftMode.compute(design, ...)`` solves the 1D surface theory (Appendix C), reconstructs
R_eff, y_eff on a domain (Theorem 2.1 normalisation), and ``checks()`` returns the numbers
of every check (item 3 of the issue); ``energy()`` integrates eq:Weff (eq:MainLim).

Derived relations used by the checks (derivations/fig9_soft_modes.py):

* n = R e3 and d_v0 n = R (omega_v0 x e3), so u0~.II v0~ = -d_u0 y . d_v0 n = -u.(omega_v0 x e3):
  the printed middle expressions of eq:bendingTwistingModes (+u.(omega x e3)) have the wrong
  sign; the final expressions are right: II in the lattice basis is
  [[-A p kappa, A tau], [A tau, A q kappa]] (p = u.u', q = v.v').
* Gauss curvature K = det II / det I = -(p q kappa^2 + tau^2), eq:signGC for u = lambda_u e1,
  v = lambda_v e2 (p q = lambda_u lambda_u' lambda_v lambda_v').
* kappa_u0/kappa_v0 = -(p/q)|v|^2/|u|^2 = nu (eq:curvaturesToStrains).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from origami_sym.algebra.vec3 import skew as _skew
from origami_sym.surface.coefficients import Coefficients
from origami_sym.surface.profile_ode import (
    SoftModeError,
    constants_from_initial,
    direction_vector,
    solve_profile,
    solve_profile_reduced,
)
from origami_sym.surface.reconstruct import ChebProfile, Domain, FrameIntegrator


@dataclass
class SoftMode:
    design: object
    coeffs: Coefficients
    profile: object
    cheb: ChebProfile
    frames: FrameIntegrator
    domain: Domain
    x: np.ndarray
    R_eff: np.ndarray
    y_eff: np.ndarray
    fields: dict
    quat_norm: np.ndarray
    params: dict = field(default_factory=dict)
    timings: dict = field(default_factory=dict)

    @classmethod
    def compute(cls, design, direction="v", theta0=0.0, zeta0=0.0, kappa0=0.0, tau0=0.0, domain=None,
                n=(41, 41), hessians=None, gauge=None, rtol=1e-12, atol=None, reduced=False, coeffs=None,
                margin=1e-3, pfaff_rtol=None):
        t0 = time.perf_counter()
        atol = atol if atol is not None else max(1e-2 * rtol, 1e-15)
        C = coeffs or Coefficients(design, hessians=hessians, gauge=gauge)
        domain = domain or Domain.parallelogram(C.U0)
        s_t = direction_vector(C, direction)
        corners = domain.corners() @ s_t
        pad = 0.02 * (corners.max() - corners.min()) + 1e-9
        s_range = (min(corners.min() - pad, 0.0), max(corners.max() + pad, 0.0))
        if reduced:
            if not isinstance(direction, str):
                raise SoftModeError("the reduced form needs direction 'u' or 'v'")
            which = "u" if direction.startswith("u") else "v"
            ck, ct = constants_from_initial(C, which, theta0, kappa0, tau0)
            prof = solve_profile_reduced(C, which, theta0, zeta0, ck, ct, s_range, rtol=rtol, atol=atol,
                                         margin=margin)
        else:
            prof = solve_profile(C, s_t, theta0, zeta0, kappa0, tau0, s_range, rtol=rtol, atol=atol,
                                 margin=margin)
        t1 = time.perf_counter()
        cheb = ChebProfile(prof, *s_range)
        t2 = time.perf_counter()
        frames = FrameIntegrator(cheb, s_t, C.U0, domain, rtol=pfaff_rtol or rtol,
                                 atol=max(0.1 * (pfaff_rtol or rtol), 1e-15))
        x, R, y, qn = frames.grid(*n)
        t3 = time.perf_counter()
        f = cheb(x @ s_t)
        params = {"direction": s_t.tolist(), "theta0": theta0, "zeta0": zeta0, "kappa0": kappa0, "tau0": tau0,
                  "rtol": rtol, "reduced": reduced, "n": list(n), "domain": domain.as_dict(),
                  "a": prof.a, "b": prof.b, "s_range": list(s_range)}
        if reduced:
            params.update(c_kappa=prof.params["c_kappa"], c_tau=prof.params["c_tau"])
        else:  # pieces and measured deviation of the ODE's theta-coefficient table (None: not used)
            params["coefficient_table"] = prof.params["coefficient_table"]
        return cls(design, C, prof, cheb, frames, domain, x, R, y, f, qn, params,
                   {"profile_s": t1 - t0, "chebyshev_s": t2 - t1, "pfaff_s": t3 - t2})

    # -- checks ---------------------------------------------------------------------------------
    def checks(self, n_check=5, h=None):
        C, s_t, a, b = self.coeffs, self.profile.s_tilde, self.profile.a, self.profile.b
        out = {}
        # 1. eq:SurfaceTheory on the grid (omega from eq:omegaParamsSolveAlg, derivatives spectral)
        s = (self.x @ s_t).ravel()
        f = self.cheb(s)
        df = self.cheb(s, derivative=True)
        c = C.evaluate(f["theta"])
        th_u, th_v = a * f["zeta"], b * f["zeta"]
        om_u, om_v = f["omega_u0"], f["omega_v0"]
        alg1 = np.cross(om_u, c.v) + th_u[:, None] * c.dv - np.cross(om_v, c.u) - th_v[:, None] * c.du
        alg2 = np.sum(om_u * c.dv, -1) - np.sum(om_v * c.du, -1)
        compat = b * df["omega_u0"] - a * df["omega_v0"] - np.cross(om_u, om_v)
        scale = max(1.0, float(np.max(np.abs(om_u))), float(np.max(np.abs(om_v))))
        lo, hi = C.interval
        out["surface_theory"] = {
            "theta_min": float(f["theta"].min()), "theta_max": float(f["theta"].max()),
            "theta_interval": [lo, hi], "theta_in_interval": bool(lo < f["theta"].min() and f["theta"].max() < hi),
            "alg_constraint_max": float(np.max(np.abs(alg1))),
            "local_bend_constraint_max": float(np.max(np.abs(alg2))),
            "compatibility_max": float(np.max(np.abs(compat))),
            "compatibility_rel": float(np.max(np.abs(compat)) / scale ** 2),
            "omega_scale": scale,
            "chebyshev_degree": int(self.cheb.n - 1), "chebyshev_tail": self.cheb.tail,
            "chebyshev_interp_error": self.cheb.interp_error,
        }
        # 2. rotations
        RtR = np.einsum("...ki,...kj->...ij", self.R_eff, self.R_eff) - np.eye(3)
        out["rotation"] = {"orthogonality_max": float(np.max(np.abs(RtR))),
                           "det_min": float(np.min(np.linalg.det(self.R_eff))),
                           "det_max": float(np.max(np.linalg.det(self.R_eff))),
                           "quaternion_norm_drift": float(np.max(np.abs(self.quat_norm - 1)))}
        ic = np.argmin(np.linalg.norm(self.x - self.domain.center, axis=-1))
        i, j = np.unravel_index(ic, self.x.shape[:2])
        Rc, yc = self.frames.at(self.domain.center[None, :])
        out["normalisation"] = {"R_center_minus_I": float(np.max(np.abs(Rc[0] - np.eye(3)))),
                                "y_center": float(np.max(np.abs(yc[0])))}
        # 3. finite-difference checks at interior points (4th order stencils, step h)
        L = min(np.linalg.norm(self.domain.d1), np.linalg.norm(self.domain.d2))
        h = h or 2e-3 * L
        xi = np.linspace(0.15, 0.85, n_check)
        P = self.domain.point(*[g.ravel() for g in np.meshgrid(xi, xi, indexing="ij")])  # (m, 2)
        offs = np.arange(-2, 3)
        st = P[:, None, None, :] + h * (offs[None, :, None, None] * np.array([1.0, 0])
                                        + offs[None, None, :, None] * np.array([0, 1.0]))
        Rst, yst = self.frames.at(st.reshape(-1, 2))
        m = P.shape[0]
        Y = yst.reshape(m, 5, 5, 3)
        Rs = Rst.reshape(m, 5, 5, 3, 3)
        w1 = np.array([1, -8, 0, 8, -1]) / (12 * h)
        w2 = np.array([-1, 16, -30, 16, -1]) / (12 * h * h)
        d1 = np.einsum("k,mkc->mc", w1, Y[:, :, 2])
        d2 = np.einsum("k,mkc->mc", w1, Y[:, 2, :])
        d11 = np.einsum("k,mkc->mc", w2, Y[:, :, 2])
        d22 = np.einsum("k,mkc->mc", w2, Y[:, 2, :])
        d12 = np.einsum("k,l,mklc->mc", w1, w1, Y)
        dR1 = np.einsum("k,mkab->mab", w1, Rs[:, :, 2])
        dR2 = np.einsum("k,mkab->mab", w1, Rs[:, 2, :])
        R0 = Rs[:, 2, 2]
        sp_ = P @ s_t
        fp = self.cheb(sp_)
        cp = C.evaluate(fp["theta"])
        U0inv = np.linalg.inv(C.U0)  # rows: coefficients of e_k in (u0~, v0~)? (columns = e_k coords)
        Ay = np.einsum("mab,mbk->mak", R0, cp.A_eff)  # R A_eff: columns d_1 y, d_2 y
        om_e = [U0inv[0, k] * fp["omega_u0"] + U0inv[1, k] * fp["omega_v0"] for k in range(2)]
        dy_err = max(np.max(np.abs(d1 - Ay[..., 0])), np.max(np.abs(d2 - Ay[..., 1])))
        dR_err = max(np.max(np.abs(dR1 - R0 @ _skew(om_e[0]))), np.max(np.abs(dR2 - R0 @ _skew(om_e[1]))))
        out["derivatives"] = {"step_h": h, "dy_fd_vs_R_Aeff_max": float(dy_err),
                              "dR_fd_vs_R_omega_max": float(dR_err)}
        # fundamental forms from y_eff alone
        G = np.stack([np.stack([np.sum(d1 * d1, -1), np.sum(d1 * d2, -1)], -1),
                      np.stack([np.sum(d2 * d1, -1), np.sum(d2 * d2, -1)], -1)], -2)
        nrm = np.cross(d1, d2)
        nrm /= np.linalg.norm(nrm, axis=-1, keepdims=True)
        II = np.stack([np.stack([np.sum(nrm * d11, -1), np.sum(nrm * d12, -1)], -1),
                       np.stack([np.sum(nrm * d12, -1), np.sum(nrm * d22, -1)], -1)], -2)
        G_th = np.einsum("mak,mal->mkl", cp.A_eff, cp.A_eff)
        A, p, q, kap, tau = cp.A, cp.p, cp.q, fp["kappa"], fp["tau"]
        II_lat = np.stack([np.stack([-A * p * kap, A * tau], -1), np.stack([A * tau, A * q * kap], -1)], -2)
        II_th = np.einsum("ik,mij,jl->mkl", U0inv, II_lat, U0inv)  # x-basis: U0^-T II_lat U0^-1
        II_lat_num = np.einsum("ik,mij,jl->mkl", C.U0, II, C.U0)  # lattice basis from numerics
        # the printed middle expressions of eq:bendingTwistingModes: +u.(omega x e3) etc.
        e3 = np.array([0, 0, 1.0])
        pr = np.stack([np.stack([np.sum(cp.u * np.cross(fp["omega_u0"], e3), -1),
                                 np.sum(cp.u * np.cross(fp["omega_v0"], e3), -1)], -1),
                       np.stack([np.sum(cp.v * np.cross(fp["omega_u0"], e3), -1),
                                 np.sum(cp.v * np.cross(fp["omega_v0"], e3), -1)], -1)], -2)
        II_scale = max(1e-300, float(np.max(np.abs(II_lat))))
        K_num = np.linalg.det(II) / np.linalg.det(G)
        K_th = -(p * q * kap ** 2 + tau ** 2)
        out["metric"] = {"first_fund_fd_vs_AtA_max": float(np.max(np.abs(G - G_th))),
                         "grid_RA_metric_max": float(np.max(np.abs(np.einsum(
                             "...ak,...al->...kl", np.einsum("...ab,...bk->...ak", self.R_eff,
                                                             C.evaluate(self.fields["theta"]).A_eff),
                             np.einsum("...ab,...bk->...ak", self.R_eff, C.evaluate(self.fields["theta"]).A_eff))
                             - np.einsum("...ak,...al->...kl", C.evaluate(self.fields["theta"]).A_eff,
                                         C.evaluate(self.fields["theta"]).A_eff))))}
        strong = np.abs(K_th) > 1e-6 * max(1e-300, float(np.max(np.abs(K_th))))
        out["fundamental_forms"] = {
            "II_fd_vs_derived_max": float(np.max(np.abs(II_lat_num - II_lat))),
            "II_fd_vs_derived_rel": float(np.max(np.abs(II_lat_num - II_lat)) / II_scale),
            "II_scale": II_scale,
            "printed_middle_vs_fd_max": float(np.max(np.abs(pr - II_lat_num))),
            "minus_printed_middle_vs_fd_max": float(np.max(np.abs(-pr - II_lat_num))),
            "II_x_basis_vs_derived_max": float(np.max(np.abs(II - II_th))),
        }
        lam = {"pq": p * q}
        signgc = np.sign(-(lam["pq"]) * kap ** 2 - tau ** 2)
        # K = det(II)/det(G): compared relative to the size of the determinant's terms
        # (|II11 II22| + II12^2)/det G, so a small curvature does not inflate the error
        K_terms = (np.abs(II[:, 0, 0] * II[:, 1, 1]) + II[:, 0, 1] ** 2) / np.abs(np.linalg.det(G))
        out["gauss_curvature"] = {
            "K_fd_min": float(K_num.min()), "K_fd_max": float(K_num.max()),
            "K_fd_vs_formula_max": float(np.max(np.abs(K_num - K_th))),
            "K_fd_vs_formula_rel": float(np.max(np.abs(K_num - K_th)) / max(1e-300, float(np.max(K_terms)))),
            "sign_agrees_signGC": bool(np.all(np.sign(K_num[strong]) == signgc[strong])),
            "n_points": int(m), "n_sign_checked": int(np.sum(strong)),
            "K_formula_min": float(K_th.min()), "K_formula_max": float(K_th.max()),
        }
        # Poisson link kappa_u = nu kappa_v where kappa_v0 is resolved (|kv| > 1e-3 |II|), checked
        # multiplied out: |ku - nu kv| relative to the curvature scale max|II|/|u|^2 of the mode
        # (the finite-difference error is absolute in II). The ratio ku/kv - nu, kept as
        # information, divides that error by kv, 1e-3 of |II| at worst.
        usq = np.einsum("ma,ma->m", cp.u, cp.u)
        ku = II_lat_num[:, 0, 0] / usq
        kv = II_lat_num[:, 1, 1] / np.einsum("ma,ma->m", cp.v, cp.v)
        sel = np.abs(kv) > 1e-3 * max(1e-300, float(np.max(np.abs(II_lat_num))))
        curvature_scale = max(1e-300, float(np.max(np.max(np.abs(II_lat_num), axis=(1, 2)) / usq)))
        out["poisson"] = {"n_points": int(np.sum(sel)),
                          "ratio_vs_nu_max": float(np.max(np.abs(ku[sel] / kv[sel] - cp.nu[sel])))
                          if np.any(sel) else None,
                          "link_rel": float(np.max(np.abs(ku[sel] - cp.nu[sel] * kv[sel])) / curvature_scale)
                          if np.any(sel) else None}
        return out

    # -- energy (eq:Weff, eq:MainLim) -------------------------------------------------------------
    def energy_density(self, x, hessians="mode"):
        C = self.coeffs if hessians == "mode" else Coefficients(self.design, hessians=hessians,
                                                                gauge=self.coeffs.gauge)
        f = self.cheb(np.asarray(x) @ self.profile.s_tilde)
        c = C.evaluate(f["theta"])
        vu = np.concatenate([f["omega_u0"], (self.profile.a * f["zeta"])[..., None]], -1)
        vv = np.concatenate([f["omega_v0"], (self.profile.b * f["zeta"])[..., None]], -1)
        return (np.einsum("...i,...ij,...j->...", vu, c.K_u0, vu)
                + np.einsum("...i,...ij,...j->...", vv, c.K_v0, vv))

    def energy(self, hessians="mode", n=24, domain=None):
        """(E, error estimate): Gauss-Legendre n x n and 2n x 2n on the domain (or on a
        sub-parallelogram ``domain``); E from 2n."""
        dom = domain or self.domain
        vals = []
        for k in (n, 2 * n):
            z, w = np.polynomial.legendre.leggauss(k)
            z, w = (z + 1) / 2, w / 2
            X = dom.point(*np.meshgrid(z, z, indexing="ij"))
            W = self.energy_density(X, hessians)
            vals.append(float(dom.area * np.einsum("i,j,ij->", w, w, W)))
        return vals[1], abs(vals[1] - vals[0])


__all__ = ["SoftMode"]
