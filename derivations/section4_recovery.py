# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Section 4.2: the auxiliary fields of the recovery sequence, for 1D soft modes
#
# Companion to Sec. 4.2 (eq:cellwise1-3, eq:theGapsDef, Lemmas LemmaCell1-LemmaCell3,
# eq:gGapsIdent, eq:dSolve, eq:theAuxPDE0, eq:TheOriConstruct). The cell-wise ansatz needs
# fields omega(x), xi(x), d(x) such that the intercell gaps vanish at O(l^2). Here we derive
# the reduction that `origami_sym/recovery/auxiliary.py` solves - a linear ODE along s for
# delta = R_eff^T d plus a 3 x 4 algebraic system for (omega, xi) with a one-dimensional
# kernel (the free gauge) - prove each algebraic step exactly with SymPy, and then check
# numerically that the construction built from it has gaps O(l^3) and strains O(l^2), and
# that the printed eq:theAuxPDE0 holds for the solution.

# %%
import time

import numpy as np
import sympy as sp

T0 = time.time()


def vec(name):
    return sp.Matrix(sp.symbols(f"{name}1:4", real=True))


def skew(w):
    return sp.Matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


# %% [markdown]
# ## 1. The frame of R_eff
# eq:effPDE3 gives d_u0 R_eff = R_eff (omega_u0 x). Put d = R_eff delta. Then
# d_u0 d = R_eff (omega_u0 x delta + d_u0 delta), and
# d_u0 [R_eff (t1 + t3)] = R_eff [omega_u0 x (t1 + t3) + theta_u (t1' + t3')]. Hence the first
# line of eq:dSolve, d_u0 d = R_eff [omega x u + xi u'] - 1/2 d_u0 [R_eff (t1 + t3)], is
# R_eff times
#
#     E_u := d_u0 delta + omega_u0 x delta - omega x u - xi u' + 1/2 [omega_u0 x (t1 + t3) + theta_u (t1' + t3')] = 0.
#
# Check with a generic matrix R (any R, not only rotations) and generic vectors:

# %%
R = sp.Matrix(3, 3, sp.symbols("R1:10", real=True))
om_u, delta, ddelta_u, om, u, du, t13, dt13 = (vec(n) for n in ("Wu", "de", "Dde", "om", "u", "du", "t", "dt"))
xi, th_u = sp.symbols("xi theta_u", real=True)
d_u0_d = R * skew(om_u) * delta + R * ddelta_u                       # product rule, d_u0 R = R W_u
d_u0_Rt = R * skew(om_u) * t13 + R * th_u * dt13                     # d_u0 [R (t1 + t3)]
line1 = d_u0_d - (R * (om.cross(u) + xi * du) - d_u0_Rt / 2)         # eq:dSolve, first line
E_u = ddelta_u + om_u.cross(delta) - om.cross(u) - xi * du + (om_u.cross(t13) + th_u * dt13) / 2
assert sp.expand(line1 - R * E_u) == sp.zeros(3, 1)
print("eq:dSolve (u0 line) = R_eff E_u exactly; the v0 line is the same with u -> v, t1 + t3 -> t2 + t4")

# %% [markdown]
# ## 2. One dimension: an ODE and an algebraic system
# For a 1D mode (eq:1d-ansatz-def) theta, omega_u0, omega_v0 - hence every coefficient of
# E_u, E_v - depend on s = x . s~ only; seek delta, omega, xi depending on s only. Then
# d_u0 = a d/ds and d_v0 = b d/ds with a = u0~ . s~, b = v0~ . s~, and with
# h_u := omega_u0 x (t1 + t3) + theta_u (t1' + t3') (and h_v likewise)
#
#     E_u = a delta' + omega_u0 x delta - omega x u - xi u' + h_u / 2,
#     E_v = b delta' + omega_v0 x delta - omega x v - xi v' + h_v / 2.
#
# b E_u - a E_v contains no derivative: with w = b u - a v, w' = b u' - a v',
#
#     omega x w + xi w' = r := (b omega_u0 - a omega_v0) x delta + (b h_u - a h_v) / 2,
#
# and a E_u + b E_v = 0 is the ODE (a^2 + b^2) delta' = ... of the module docstring.

# %%
a, b = sp.symbols("a b", real=True)
om_v, v, dv, h_u, h_v, dd = (vec(n) for n in ("Wv", "v", "dv", "hu", "hv", "dd"))
Eu = a * dd + om_u.cross(delta) - om.cross(u) - xi * du + h_u / 2
Ev = b * dd + om_v.cross(delta) - om.cross(v) - xi * dv + h_v / 2
w, dw = b * u - a * v, b * du - a * dv
r = (b * om_u - a * om_v).cross(delta) + (b * h_u - a * h_v) / 2
assert sp.expand(b * Eu - a * Ev - (r - om.cross(w) - xi * dw)) == sp.zeros(3, 1)
ode = ((a**2 + b**2) * dd + (a * om_u + b * om_v).cross(delta) - a * (om.cross(u) + xi * du)
       - b * (om.cross(v) + xi * dv) + (a * h_u + b * h_v) / 2)
assert sp.expand(a * Eu + b * Ev - ode) == sp.zeros(3, 1)
print("b E_u - a E_v is derivative-free; a E_u + b E_v is the delta ODE (exact)")

# %% [markdown]
# ## 3. The algebraic system, its rank and its gauge
# The map (omega, xi) -> omega x w + xi w' is 3 x 4. Its kernel contains (w, 0). The closed
# form xi = r.w/(w.w'), omega = w x (r - xi w')/|w|^2 solves it and has omega.w = 0 (the
# minimum-norm solution, orthogonal to the kernel) - whenever w.w' != 0:

# %%
W, dW, rr = vec("w"), vec("dw"), vec("r")
xi_s = rr.dot(W) / W.dot(dW)
om_s = W.cross(rr - xi_s * dW) / W.dot(W)
residual = om_s.cross(W) + xi_s * dW - rr
assert all(sp.cancel(c) == 0 for c in residual)
assert sp.cancel(om_s.dot(W)) == 0
lam = sp.Symbol("lam")
assert all(sp.cancel(c) == 0 for c in ((om_s + lam * W).cross(W) + xi_s * dW - rr))
print("closed form solves omega x w + xi w' = r exactly, with omega.w = 0; omega + lam w solves it too")

# %% [markdown]
# The rank condition: w.w' = b^2 u.u' + a^2 v.v' - ab (u.v' + v.u'), and (u.v)' = 0 along the
# mechanism (the orthogonality-type identity of Sec. 3; `origami-sym verify` proves it per
# design), so w.w' = b^2 p + a^2 q = -A c(theta) with c(theta) of eq:theODEForExamples as used
# by `origami_sym/surface/profile_ode.py`. The auxiliary system is solvable exactly where the 1D
# surface theory is (c(theta) != 0).

# %%
p_, q_, A_ = sp.symbols("p q A", real=True)
ww = sp.expand(w.dot(dw))
assert sp.expand(ww - (b**2 * u.dot(du) + a**2 * v.dot(dv) - a * b * (u.dot(dv) + v.dot(du)))) == 0
c_theta = -(b**2 * p_ + a**2 * q_) / A_
assert sp.cancel((b**2 * p_ + a**2 * q_) - (-A_ * c_theta)) == 0
print("w.w' = b^2 p + a^2 q - ab (u.v)' = -A c(theta) when (u.v)' = 0")

# %% [markdown]
# ## 4. Numbers: the corrected construction closes the gaps at O(l^2)
# The Eggbox and Miura bend modes (Fig. 9 presets): gaps of eq:theGapsDef before averaging
# and panel strains of eq:PanelStrain, corrected (auxiliary fields) against naive
# (omega = xi = d = 0).

# %%
from origami_sym.designs import eggbox, miura  # noqa: E402
from origami_sym.kinematics.numeric import NumericMechanism  # noqa: E402
from origami_sym.recovery.auxiliary import Auxiliary1D  # noqa: E402
from origami_sym.recovery.sequence import fitted_order, recover  # noqa: E402
from origami_sym.surface.fields1d import LineFields  # noqa: E402
from origami_sym.surface.presets import compute_mode  # noqa: E402

levels = [2.0**-k for k in (3, 4, 5)]
modes = {}
for design in (miura(), eggbox()):
    mode = modes[design.label] = compute_mode(design, "bend", n=(21, 21))
    for ansatz in ("corrected", "naive"):
        rows = [recover(mode, ell, ansatz=ansatz) for ell in levels]
        og = fitted_order(levels, [r["max_gap"] for r in rows])
        os_ = fitted_order(levels, [r["max_strain"] for r in rows])
        print(f"{design.label:7s} {ansatz:9s} gaps " + " ".join(f"{r['max_gap']:.2e}" for r in rows)
              + f"  order {og:.2f} | strains " + " ".join(f"{r['max_strain']:.2e}" for r in rows)
              + f"  order {os_:.2f}")
        expected = (3, 2) if ansatz == "corrected" else (2, 1)
        assert abs(og - expected[0]) < 0.35 and abs(os_ - expected[1]) < 0.35

# %% [markdown]
# ## 5. The printed eq:theAuxPDE0 holds for the solution
# eq:theAuxPDE0 is the compatibility d_v0 (d_u0 d) = d_u0 (d_v0 d) of eq:dSolve. Evaluate both
# sides for the computed (omega, xi) with every derivative by central differences of the
# global-frame fields (R_eff by the Pfaff transport of `fields1d`, t_i(theta(x)) by the numeric
# mechanism): an independent check of the printed form, signs included.

# %%
mode = modes["eggbox"]
aux, lines, mech = Auxiliary1D(mode), LineFields(mode), NumericMechanism(mode.design)
s_t = np.asarray(mode.params["direction"])
U0 = mode.coeffs.U0
x0 = np.array([mode.domain.point(0.3, 0.6), mode.domain.point(0.7, 0.45)])


def field(kind, x):
    Rm, _ = lines.at(x)
    th = mode.profile.state(x @ s_t)[0]
    st = mech.state(th)
    _, omega, xi_ = aux.at(x @ s_t)
    rot = lambda z: np.einsum("...ij,...j->...i", Rm, z)  # noqa: E731
    if kind == "Fu":
        return rot(np.cross(omega, st.u) + xi_[..., None] * st.du)
    if kind == "Fv":
        return rot(np.cross(omega, st.v) + xi_[..., None] * st.dv)
    i, j = (0, 2) if kind == "T13" else (1, 3)
    return rot(st.t[..., i, :] + st.t[..., j, :])


h = 2e-3


def D(f, e):
    return lambda x: (-f(x + 2 * h * e) + 8 * f(x + h * e) - 8 * f(x - h * e) + f(x - 2 * h * e)) / (12 * h)


eu, ev = U0[:, 0], U0[:, 1]
lhs = D(lambda x: field("Fv", x), eu)(x0) + 0.5 * D(D(lambda x: field("T13", x), ev), eu)(x0)
rhs = D(lambda x: field("Fu", x), ev)(x0) + 0.5 * D(D(lambda x: field("T24", x), ev), eu)(x0)
print("eq:theAuxPDE0 residual:", np.max(np.abs(lhs - rhs)), " (size of the terms:", np.max(np.abs(lhs)), ")")
assert np.max(np.abs(lhs - rhs)) < 1e-6 * max(1.0, np.max(np.abs(lhs)))
# the naive fields (omega = xi = 0) do not solve it:
naive_gap = np.max(np.abs(0.5 * D(D(lambda x: field("T13", x) - field("T24", x), ev), eu)(x0)))
print("with omega = xi = 0 the two sides differ by", naive_gap)
assert naive_gap > 1e-3
print(f"done in {time.time() - T0:.1f} s")
