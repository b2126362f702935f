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
# # Section 5 and Appendix C: 1D soft modes, fundamental forms, Fig. 9
#
# Companion to Sec. 5.1 (eq:omegaParamsSolveAlg, eq:GenPDESurf, eq:bendingTwistingModes,
# eq:curvaturesToStrains), Sec. 5.3 (eq:signGC, Fig. Fig:MiuraEggboxExample) and Appendix C
# (eq:theODEForExamples, eq:tauKappaAnalytical, eq:finalODE). Every formula the solver in
# `origami_sym/surface/` uses is derived here from eq:SurfaceTheory, not copied, and asserted.
#
# Generic in-plane lattice vectors u(theta), v(theta) (e3-components 0) are represented by
# symbols for their components and their first and second theta-derivatives; a 1D field
# depends on s = x . s~, so d/ds acts by the chain rule with theta' = zeta.

# %%
import os
import time

import sympy as sp

T0 = time.time()
u1, u2, v1, v2 = sp.symbols("u1 u2 v1 v2", real=True)
du1, du2, dv1, dv2 = sp.symbols("du1 du2 dv1 dv2", real=True)  # d/dtheta
ddu1, ddu2, ddv1, ddv2 = sp.symbols("ddu1 ddu2 ddv1 ddv2", real=True)
kap, tau, zeta, a, b = sp.symbols("kappa tau zeta a b", real=True)
dkap, dtau, dzeta = sp.symbols("dkappa dtau dzeta", real=True)  # d/ds
u, v = sp.Matrix([u1, u2, 0]), sp.Matrix([v1, v2, 0])
du, dv = sp.Matrix([du1, du2, 0]), sp.Matrix([dv1, dv2, 0])
e3 = sp.Matrix([0, 0, 1])
CHAIN = {u1: du1, u2: du2, v1: dv1, v2: dv2, du1: ddu1, du2: ddu2, dv1: ddv1, dv2: ddv2}


def Ds(expr):
    """d/ds of an expression in (u, v, u', v', kappa, tau, zeta): theta' = zeta."""
    out = sum(sp.diff(expr, x) * dx * zeta for x, dx in CHAIN.items())
    return out + sp.diff(expr, kap) * dkap + sp.diff(expr, tau) * dtau + sp.diff(expr, zeta) * dzeta


A = e3.dot(u.cross(v))
p, q = u.dot(du), v.dot(dv)
Gamma = sp.Matrix([[u.dot(dv), -u.dot(du)], [v.dot(dv), -v.dot(du)]]) / A
gvec = sp.Matrix([a, b])  # grad_0 theta = zeta (u0~.s~, v0~.s~) = zeta (a, b)
g_u, g_v = zeta * (Gamma[0, :] * gvec)[0], zeta * (Gamma[1, :] * gvec)[0]
om_u = tau * u + kap * p * v + g_u * e3  # eq:omegaParamsSolveAlg
om_v = kap * q * u - tau * v + g_v * e3
# constraint u.v = const (Sec. 2.1) and its theta-derivative
UV1 = du.dot(v) + u.dot(dv)

# %% [markdown]
# ## eq:omegaParamsSolveAlg solves the algebraic constraints eq:algConstraints

# %%
alg1 = om_u.cross(v) + zeta * a * dv - om_v.cross(u) - zeta * b * du
alg2 = om_u.dot(dv) - om_v.dot(du)
assert all(sp.expand(sp.cancel(x)) == 0 for x in alg1)
assert sp.expand(alg2 - tau * UV1) == 0  # vanishes because (u.v)' = 0
print("eq:omegaParamsSolveAlg satisfies eq:algConstraints (alg2 = tau (u.v)' = 0)")

# %% [markdown]
# ## The 1D system from the compatibility condition
#
# In 1D, d_u0 = a d/ds, d_v0 = b d/ds, so d_v0 omega_u0 - d_u0 omega_v0 = omega_u0 x omega_v0 is
# `b omega_u0' - a omega_v0' - omega_u0 x omega_v0 = 0`. Its e3 component is the theta equation,
# its in-plane components the (kappa, tau) equations. We compare with eq:theODEForExamples
# using the printed Lambda, M_u0, M_v0 and the printed component list of M(theta, g).

# %%
compat = b * om_u.applyfunc(Ds) - a * om_v.applyfunc(Ds) - om_u.cross(om_v)
Lambda = -A * sp.diag(p * q, 1)
kt = sp.Matrix([kap, tau])
c_full = (sp.Matrix([[b, -a]]) * Gamma * gvec)[0]
theta_eq = Ds(zeta * c_full) - (kt.T * Lambda * kt)[0]
assert sp.expand(sp.cancel(compat[2] - theta_eq)) == 0
M_u0 = sp.Matrix([[q * u1, -v1], [q * u2, -v2]])
M_v0 = sp.Matrix([[p * v1, u1], [p * v2, u2]])
dth = lambda e: sum(sp.diff(e, x) * dx for x, dx in CHAIN.items())  # d/dtheta  # noqa: E731
dM_u0, dM_v0 = M_u0.applyfunc(dth), M_v0.applyfunc(dth)
G1, G2 = (Gamma * gvec)[0], (Gamma * gvec)[1]
g1, g2 = a, b
M_printed = sp.Matrix([
    [-G1 * q * u2 + G2 * p * v2 + g1 * dM_u0[0, 0] - g2 * dM_v0[0, 0],
     G1 * v2 + G2 * u2 + g1 * dM_u0[0, 1] - g2 * dM_v0[0, 1]],
    [G1 * q * u1 - G2 * p * v1 + g1 * dM_u0[1, 0] - g2 * dM_v0[1, 0],
     -G1 * v1 - G2 * u1 + g1 * dM_u0[1, 1] - g2 * dM_v0[1, 1]]])
D = b * M_v0 - a * M_u0
inplane = sp.Matrix(compat[:2])
predicted = D * sp.Matrix([dkap, dtau]) - zeta * M_printed * kt
assert all(sp.expand(sp.cancel(x)) == 0 for x in inplane - predicted)
print("in-plane compatibility == [(s.v0) M_v0 - (s.u0) M_u0](kappa', tau') - theta' M(theta, (a, b))(kappa, tau):"
      " the printed M of eq:GenPDESurf is right (its M12 line only has a stray comma)")

# %% [markdown]
# Solvability (Appendix C). With (u.v)' = 0, c(theta) := (b, -a).Gamma(a, b) = -(b^2 p + a^2 q)/A,
# and det D = A^2 c: the two conditions of Appendix C coincide inside the interval (A > 0).

# %%
c_simple = -(b ** 2 * p + a ** 2 * q) / A
assert sp.expand(sp.cancel((c_full - c_simple) * A - a * b * UV1)) == 0
assert sp.expand(D.det() - A * (-(b ** 2 * p + a ** 2 * q))) == 0
print("c(theta) = -(b^2 u.u' + a^2 v.v')/A and det D = A^2 c (using (u.v)' = 0)")

# %% [markdown]
# ## Reduced form for u = lambda_u e1, v = lambda_v e2 and s~ = v0~^r (a = 0, b = 1)
# We check eq:tauKappaAnalytical and eq:finalODE against the general system.

# %%
th = sp.Symbol("theta")
lu, lv = sp.Function("lu")(th), sp.Function("lv")(th)
ck, ct = sp.symbols("c_kappa c_tau")
orth = {u1: lu, u2: 0, v1: 0, v2: lv, du1: lu.diff(th), du2: 0, dv1: 0, dv2: lv.diff(th),
        ddu1: lu.diff(th, 2), ddu2: 0, ddv1: 0, ddv2: lv.diff(th, 2), a: 0, b: 1}
kap_an = ck / (lu * lv ** 2 * lu.diff(th))  # eq:tauKappaAnalytical
tau_an = ct / lu ** 2
sol = sp.solve(list(predicted.subs(orth)), [dkap, dtau], dict=True)[0]
assert sp.simplify(sol[dkap] - zeta * kap_an.diff(th) / kap_an * kap) == 0
assert sp.simplify(sol[dtau] - zeta * tau_an.diff(th) / tau_an * tau) == 0
lhs_final = (lu.diff(th) / lv)  # eq:finalODE: d/ds[(lu'/lv) theta'] = ...
rhs_final = ct ** 2 * lv / lu ** 3 + ck ** 2 * lv.diff(th) / (lv ** 2 * lu.diff(th))
theta_eq_o = theta_eq.subs(orth)
# theta_eq = d/ds[zeta c] - Lambda-form with c = -lu'/lv: so d/ds[(lu'/lv) zeta] = -Lambda-form
lam_form = (kt.T * Lambda * kt)[0].subs(orth).subs({kap: kap_an, tau: tau_an})
assert sp.simplify(c_full.subs(orth) + lhs_final) == 0
assert sp.simplify(-lam_form - rhs_final) == 0
print("eq:tauKappaAnalytical and eq:finalODE follow from eq:theODEForExamples (s~ = v0~^r)")

# %% [markdown]
# ## Fundamental forms (eq:bendingTwistingModes), Gauss curvature (eq:signGC), Poisson link
#
# With grad y = R A_eff, the normal is n = R e3 and d_v0 n = R (omega_v0 x e3). So
# u0~.II v0~ = -d_u0 y . d_v0 n = -u.(omega_v0 x e3): the **middle** expressions of
# eq:bendingTwistingModes (+u.(omega x e3)) carry a sign error, the final ones are right.

# %%
II = sp.Matrix([[-u.dot(om_u.cross(e3)), -u.dot(om_v.cross(e3))],
                [-v.dot(om_u.cross(e3)), -v.dot(om_v.cross(e3))]])
II_final = sp.Matrix([[-A * p * kap, A * tau], [A * tau, A * q * kap]])
assert (II - II_final).applyfunc(sp.expand) == sp.zeros(2, 2)
printed_middle = -II
assert (printed_middle - II_final).applyfunc(sp.expand) != sp.zeros(2, 2)
I_lat = sp.Matrix([[u.dot(u), u.dot(v)], [v.dot(u), v.dot(v)]])
K = sp.cancel(II_final.det() / I_lat.det())
assert sp.expand(K + (p * q * kap ** 2 + tau ** 2)) == 0
nu = -(v.dot(v) / u.dot(u)) * (p / q)  # eq:PoissonsRatioDesign
ratio = (II_final[0, 0] / u.dot(u)) / (II_final[1, 1] / v.dot(v))
assert sp.cancel(ratio - nu) == 0
print("II (lattice basis) = [[-A p kappa, A tau], [A tau, A q kappa]];  K = -(p q kappa^2 + tau^2);"
      "  kappa_u0/kappa_v0 = nu")
print("orthogonal case: p q = lambda_u lambda_u' lambda_v lambda_v' -> eq:signGC")

# %% [markdown]
# ## Fig. 9 (Fig:MiuraEggboxExample) and the same three kinds for the generic design
#
# Each mode is solved with DOP853 (rtol 1e-12), reconstructed on a parallelogram in lattice
# coordinates (R_eff(<x>) = I, y_eff(<x>) = 0) and checked (numbers in the tests and in
# each mode's checks.json); the surfaces are coloured by the Gauss curvature.

# %%
# As a script: no display, figures only saved (Agg). In Jupyter the kernel has set MPLBACKEND to
# its inline backend already, so the figures are shown in the notebook as well as saved.
os.environ.setdefault("MPLBACKEND", "Agg")
import matplotlib  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

INLINE = "inline" in matplotlib.get_backend()

from origami_sym.designs import eggbox, miura, vectors  # noqa: E402
from origami_sym.surface.checks import run_checks  # noqa: E402
from origami_sym.surface.plotting import modes_figure, save_figure  # noqa: E402
from origami_sym.surface.presets import compute_mode  # noqa: E402

R = sp.Rational
GENERIC = vectors([1, R(-1, 2), 0], [R(1, 3), 1, R(1, 2)], [-1, R(-1, 2), 0], [0, -1, R(1, 2)])
N = int(os.environ.get("FIG9_N", "25"))
# FIG9_OUT=docs/figures FIG9_N=41 regenerates the committed figures; by default (tests) a temp dir
OUT = os.environ.get("FIG9_OUT") or __import__("tempfile").mkdtemp(prefix="fig9_")
titles = {"bend": "pure bend", "mixed": "bend + twist", "twist": "pure twist"}
results = {}
for design, stem in ((None, "fig9_soft_modes"), (GENERIC, "generic_soft_modes")):
    designs = [("Miura", miura()), ("Eggbox", eggbox())] if design is None else [("generic", design)]
    panels = []
    for label, d in designs:
        for kind in ("bend", "mixed", "twist"):
            mode = compute_mode(d, kind, n=(N, N))
            ch = run_checks(mode)
            results[(label, kind)] = ch
            assert ch["all_passed"], (label, kind, [x for x, v in ch["verdict"].items() if not v["pass"]])
            panels.append((mode, f"{label}: {titles[kind]} ($E$ = {ch['energy']['E']:.4g})"))
    fig = modes_figure(panels)  # one colour scale shared by all panels of the figure
    paths = save_figure(fig, os.path.join(OUT, stem))
    plt.show() if INLINE else plt.close(fig)  # inline: show (then closed by the backend)
    print("wrote", paths)

# %% [markdown]
# The Gauss-curvature signs of eq:signGC: Miura pure bend negative (saddle), Eggbox pure bend
# positive (cap), pure twist negative for every design, and the Eggbox mixed mode has both signs.

# %%
gc = {key: (ch["gauss_curvature"]["K_formula_min"], ch["gauss_curvature"]["K_formula_max"])
      for key, ch in results.items()}
assert gc[("Miura", "bend")][1] < 0 and gc[("Eggbox", "bend")][0] > 0
assert all(gc[(d, "twist")][1] < 0 for d in ("Miura", "Eggbox", "generic"))
assert gc[("Eggbox", "mixed")][0] < 0 < gc[("Eggbox", "mixed")][1]
assert gc[("Miura", "mixed")][1] < 0
for key, (lo, hi) in gc.items():
    print(f"{key[0]:8s} {key[1]:6s} K in [{lo: .4e}, {hi: .4e}]  E = {results[key]['energy']['E']:.8g}")
print(f"done in {time.time() - T0:.1f} s")
