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
# # Section 5.1 and Appendix C: the effective surface theory
#
# A companion to Section 5.1 (eq:omegaParamsSolveAlg - eq:curvaturesToStrains), eq:signGC and
# Appendix C of Xu, Tobasco & Plucinsky. We derive, rather than copy:
#
# 1. the fundamental forms of a soft mode, eq:bendingTwistingModes (and find a sign misprint);
# 2. the Poisson link eq:importantImplication / eq:curvaturesToStrains;
# 3. the Gauss curvature K = -(u'.u)(v'.v) kappa^2 - tau^2 (eq:signGC), and the fact that the
#    Gamma equation of eq:GenPDESurf is Gauss's equation;
# 4. eq:SurfaceTheory <=> eq:GenPDESurf, extracting Gamma, Lambda, M_u0, M_v0 and M(theta, g)
#    from the compatibility condition;
# 5. the 1D reduction eq:theODEForExamples and the Miura/Eggbox ODEs eq:tauKappaAnalytical,
#    eq:finalODE.
#
# Two tiers: *structural* (SymPy, generic symbols: true for every design) and *exact* (the
# quadratic tower of a concrete design; nonzero canonical form = disproof).
#
# **The jet method.** At a point x0, the fields enter only through their jet: theta(x0), the
# lattice derivatives g = nabla_0 theta = (d_u0 theta, d_v0 theta), the second derivatives
# h_uu, h_uv, h_vv, and kappa, tau with d_u0, d_v0 of them. These are free formal variables;
# a directional derivative is the chain rule d_u0 f(theta, ...) = f_theta g1 + sum (df/dx) d_u0 x.
# Both sides of every equation are polynomials in the jet, compared coefficient by coefficient.

# %%
import time

import sympy as sp

from origami_sym.designs import eggbox, miura, vectors
from origami_sym.identities import sec5_surface as S
from origami_sym.identities import sec5_surface_generic as SG
from origami_sym.identities import verify
from origami_sym.identities.registry import IDENTITIES
from origami_sym.tensors import DerivationGraph

R = sp.Rational
START = time.perf_counter()
J = SG.SymJet()
u, v, du, dv, A = J.u, J.v, J.du, J.dv, J.A
a, b = SG.sym_dot(du, u), SG.sym_dot(dv, v)  # u'.u, v'.v
e3 = [0, 0, 1]
print("u =", u, " v =", v, " A = e3.(u x v) =", A)

# %% [markdown]
# ## eq:omegaParamsSolveAlg solves the algebraic constraints
#
# omega_u0 = tau u + kappa (u'.u) v + (Gamma_u0 . nabla_0 theta) e3,
# omega_v0 = kappa (v'.v) u - tau v + (Gamma_v0 . nabla_0 theta) e3.
# The first algebraic constraint of eq:SurfaceTheory leaves tau (u.v)', which vanishes because
# u.v = u0.v0 is constant; the vector constraint holds identically.

# %%
wu, wv = J.omega()
res = sp.cancel(SG.sym_dot(wu, dv) - SG.sym_dot(wv, du))
print("omega_u0.v' - omega_v0.u' =", sp.factor(res))
assert sp.expand(res - J.t * J.dtheta(SG.sym_dot(u, v))) == 0
vec = [sp.cancel(x + J.g1 * y - z - J.g2 * w) for x, y, z, w in zip(SG.sym_cross(wu, v), dv, SG.sym_cross(wv, u), du)]
assert vec == [0, 0, 0]

# %% [markdown]
# ## 1. Fundamental forms (eq:theFunds, eq:bendingTwistingModes)
#
# grad y = R A_eff (eq:secondSurface). The normal is derived from the columns: d1 y x d2 y =
# R (A_eff e1 x A_eff e2) = (A/A0) R e3 with A0 = e3.(u0 x v0) > 0, so n = R e3, and by
# eq:rotDerivatives d_b n = R (omega_b x e3). Hence, for a, b in R^2,
#
#     a . II b = -(grad y a) . (d_b n) = -(A_eff a) . (omega_b x e3).
#
# We compute II = -(grad y)^T grad n in Cartesian components for a generic reference lattice and
# an exact rational rotation R, then contract with u0~, v0~.

# %%
FF = SG.sym_fundamental_forms(J, wu, wv)
II, I, p, q = FF["II"], FF["I"], FF["p"], FF["q"]
f = lambda F, x, y: sp.cancel((x.T * F * y)[0])
for i in range(3):
    assert sp.cancel(FF["n"][i] - FF["R"][i, 2]) == 0  # n = R e3
uu, vv, uv_, vu_ = f(II, p, p), f(II, q, q), f(II, p, q), f(II, q, p)
print("u0~.II u0~ =", sp.factor(uu), "   v0~.II v0~ =", sp.factor(vv))
print("u0~.II v0~ =", sp.factor(uv_), "   v0~.II u0~ =", sp.factor(vu_))
assert sp.cancel(uu + A * a * J.k) == 0 and sp.cancel(vv - A * b * J.k) == 0
assert sp.cancel(uv_ - A * J.t) == 0 and sp.cancel(vu_ - A * J.t) == 0

# %% [markdown]
# The right-hand sides of eq:bendingTwistingModes (-A u'.u kappa, A v'.v kappa, A tau, A tau) are
# right. The printed *middle* expressions, e.g. u0~.II u0~ = u.(omega_u0 x e3), have the wrong sign:

# %%
mid = {"u.(omega_u0 x e3)": (uu, SG.sym_dot(u, SG.sym_cross(wu, e3))),
       "v.(omega_v0 x e3)": (vv, SG.sym_dot(v, SG.sym_cross(wv, e3))),
       "u.(omega_v0 x e3)": (uv_, SG.sym_dot(u, SG.sym_cross(wv, e3))),
       "v.(omega_u0 x e3)": (vu_, SG.sym_dot(v, SG.sym_cross(wu, e3)))}
for name, (form, printed) in mid.items():
    assert sp.cancel(form + printed) == 0 and sp.cancel(form - printed) != 0
    print(f"II entry = -{name}   (printed: +{name})")

# %% [markdown]
# **Erratum eq:bendingTwistingModes**: read u0~.II u0~ = -u.(omega_u0 x e3) = u.(e3 x omega_u0)
# etc.; with n = R e3 and II = -(grad y)^T grad n the sign is forced (flipping n would flip the
# right-hand sides too, which are correct as printed).

# %% [markdown]
# ## 2. Poisson link (eq:importantImplication, eq:curvaturesToStrains)

# %%
assert sp.cancel(b * uu + a * vv) == 0  # (v'.v) u0~.II u0~ = -(u'.u) v0~.II v0~
nu = -(SG.sym_dot(v, v) / SG.sym_dot(u, u)) * a / b  # eq:PoissonsRatioDesign
k_u0, k_v0 = uu / f(I, p, p), vv / f(I, q, q)
assert sp.cancel(k_u0 - nu * k_v0) == 0
print("kappa_u0 / kappa_v0 = nu  (wherever kappa_v0 != 0)")

# %% [markdown]
# ## 3. Gauss curvature (eq:signGC) and the Gamma equation as Gauss's equation
#
# K = det II / det I. For every design (not only u.v = 0):

# %%
K = sp.cancel(sp.cancel(II.det()) / sp.cancel(I.det()))
print("K =", sp.factor(K))
assert sp.expand(K - (-a * b * J.k**2 - J.t**2)) == 0
Lam = sp.Matrix([[-A * a * b, 0], [0, -A]])
kt = sp.Matrix([J.k, J.t])
assert sp.cancel(K - (kt.T * Lam * kt)[0] / A) == 0
print("=> (kappa, tau).Lambda (kappa, tau) = A K")

# %% [markdown]
# With u = lambda_u e1, v = lambda_v e2: u'.u = lambda_u lambda_u', v'.v = lambda_v lambda_v', so
# K = -lambda_u' lambda_v' lambda_u lambda_v kappa^2 - tau^2 *exactly*; eq:signGC (a statement
# about the sign) is correct, and in fact an equality.
#
# Gauss's theorema egregium: K is also computable from I alone. In lattice coordinates
# (x = eta1 u0~ + eta2 v0~) I has E = |u|^2, F = u.v (constant), G = |v|^2, all functions of theta(x).
# The Brioschi formula in the jet of theta gives A K = nabla_0^perp.[Gamma nabla_0 theta]: the Gamma
# equation of eq:GenPDESurf *is* Gauss's equation.

# %%
res = IDENTITIES["gamma-equation-gauss-generic"].build()
(_, lhs, rhs), = res.items
assert sp.cancel(lhs - rhs) == 0
print("A K_Brioschi(E, F, G) = nabla_0^perp.[Gamma nabla_0 theta]: proved for generic u(theta), v(theta)")

# %% [markdown]
# ## 4. eq:SurfaceTheory => eq:GenPDESurf: deriving Gamma, Lambda, M_u0, M_v0, M
#
# Compatibility (third line of eq:SurfaceTheory): C := d_v0 omega_u0 - d_u0 omega_v0 - omega_u0 x omega_v0 = 0.
# Its e3 component contains no derivative of kappa, tau; its in-plane components are linear in
# them. We *read off* the coefficients.

# %%
wxw = SG.sym_cross(wu, wv)
C = [sp.expand(J.D(wu[i], "v") - J.D(wv[i], "u") - wxw[i]) for i in range(3)]
x, dux, dvx = (J.k, J.t), (J.ku, J.tu), (J.kv, J.tv)
Mu_derived = sp.Matrix(2, 2, lambda i, j: sp.cancel(-C[i].coeff(dux[j])))
Mv_derived = sp.Matrix(2, 2, lambda i, j: sp.cancel(C[i].coeff(dvx[j])))
M_derived = [sp.Matrix(2, 2, lambda i, j: sp.cancel(-C[i].coeff(gk).coeff(x[j]))) for gk in (J.g1, J.g2)]
print("M_u0 =", Mu_derived.applyfunc(sp.factor))
print("M_v0 =", Mv_derived.applyfunc(sp.factor))
gamma_eq, msys, printed = SG.printed_gen_pde(J)
assert (Mu_derived - sp.Matrix(printed["M_u0"])).applyfunc(sp.cancel) == sp.zeros(2, 2)
assert (Mv_derived - sp.Matrix(printed["M_v0"])).applyfunc(sp.cancel) == sp.zeros(2, 2)
M_printed = sp.Matrix(printed["M"])
for k, gk in enumerate((J.g1, J.g2)):
    diff = (M_derived[k] - M_printed.applyfunc(lambda e: sp.expand(e).coeff(gk))).applyfunc(sp.cancel)
    assert diff == sp.zeros(2, 2), diff
print("M(theta, g) derived from the compatibility condition = M as printed (entry by entry)")

# %% [markdown]
# So with c_u = Gamma_u0.g, c_v = Gamma_v0.g (= e1.Gamma g, e2.Gamma g), a = u'.u, b = v'.v:
#
#     M(theta, g)(kappa, tau) = kappa [g1 (b u)' - g2 (a v)' + c_v a (v x e3) + c_u b (e3 x u)]
#                             + tau   [-g1 v' - g2 u' + c_v (u x e3) - c_u (e3 x v)],
#
# which is the printed M11, M21 (first column) and M12, M22 (second column); M_u0' and M_v0'
# supply the g-terms. The printed formula is right; only M12 carries a stray comma before its
# second line. The whole system, e3 and in-plane:

# %%
assert sp.cancel(C[2] - gamma_eq) == 0
assert sp.cancel(C[0] + msys[0]) == 0 and sp.cancel(C[1] + msys[1]) == 0
print("e3: C_3 = Gamma equation;  in-plane: (C_1, C_2) = -(M system)")

# %% [markdown]
# Conversely (<=), since the algebraic constraints hold identically for eq:omegaParamsSolveAlg and
# C is a linear invertible recombination of the PDE residuals (factors +1, -1), every solution
# (theta, kappa, tau) of eq:GenPDESurf yields a solution of eq:SurfaceTheory and vice versa
# (given EquivRemark, every omega solving the algebraic constraints has this form).

# %% [markdown]
# ### The same, exactly, in the tower of concrete designs (against graph.py's nodes)

# %%
designs = {"miura": miura(), "eggbox": eggbox(),
           "generic": vectors([1, R(-1, 2), 0], [R(1, 3), 1, R(1, 2)], [-1, R(-1, 2), 0], [0, -1, R(1, 2)])}
keys = ["bending-twisting-modes", "curvatures-to-strains", "final-omega-param", "gauss-curvature",
        "surface-theory-algebraic", "surface-theory-pde", "gamma-equation-gauss", "ode-1d-reduction"]
for name, d in designs.items():
    ks = keys + (["sign-gauss-curvature", "ode-orthogonal"] if name != "generic" else [])
    results = verify(d, tier="exact", keys=ks)
    assert all(r.status == "proved" for r in results), [(r.key, r.detail) for r in results if r.status != "proved"]
    printed_btm = verify(d, tier="exact", keys=["bending-twisting-modes"], use_printed=True)
    assert printed_btm[0].status == "false"
    g = DerivationGraph(d)
    Md, Mg = S.derived_M(g["mechanism"]), g["M"]
    assert all((Md[k][i][j] - Mg[k][i][j]).is_zero() for k in range(2) for i in range(2) for j in range(2))
    print(f"{name:8s}: {len(results)} identities proved exactly; printed eq:bendingTwistingModes false; "
          f"derived M == graph M; {sum(r.seconds for r in results):.2f} s")

# %% [markdown]
# ## 5. Appendix C
#
# ### The 1D ansatz (eq:1d-ansatz-def, eq:theODEForExamples)
#
# theta(x) = theta(x.s~) with x in Omega in R^2, so **s~ must be in R^2** (printed: R^3). With
# sigma = (u0~.s~, v0~.s~): d_u0 = sigma_1 d/ds, d_v0 = sigma_2 d/ds, i.e. g = theta' sigma,
# h = theta'' sigma sigma^T, (d_u0, d_v0) kappa = kappa' sigma. Substituting into the generic PDE:

# %%
s1, s2, th1, th2, k1, t1 = sp.symbols("sigma1 sigma2 thp thpp kp tp", real=True)
ansatz = {J.g1: th1 * s1, J.g2: th1 * s2, J.huu: th2 * s1 ** 2, J.huv: th2 * s1 * s2, J.hvv: th2 * s2 ** 2,
          J.ku: k1 * s1, J.kv: k1 * s2, J.tu: t1 * s1, J.tv: t1 * s2}
Gam = sp.Matrix(printed["Gamma"])
sig = sp.Matrix([s1, s2])
phi = (sp.Matrix([s2, -s1]).T * Gam * sig)[0]
ode_gamma = th2 * phi + th1 ** 2 * J.dtheta(phi) - (kt.T * Lam * kt)[0]  # d/ds{theta' phi} - (k,t)Lambda(k,t)
assert sp.cancel(gamma_eq.subs(ansatz) - ode_gamma) == 0
Mu, Mv = sp.Matrix(printed["M_u0"]), sp.Matrix(printed["M_v0"])
M_sig = M_printed.subs({J.g1: s1, J.g2: s2})
ode_m = (s2 * Mv - s1 * Mu) * sp.Matrix([k1, t1]) - th1 * M_sig * kt
for i in range(2):
    assert sp.cancel(msys[i].subs(ansatz) + ode_m[i]) == 0
print("eq:theODEForExamples follows from eq:GenPDESurf (Gamma eq: +1, M system: -1)")

# %% [markdown]
# ### Orthogonal designs, s~ = v0~^r (eq:orthogonalForSolving - eq:finalODE)
#
# u = lambda_u e1, v = lambda_v e2, v0~ = lambda_v(0) e2~, s~ = v0~/|v0~|^2: sigma = (0, 1).

# %%
lu, lv = J.F["u1"][0], J.F["v2"][0]
dlu, dlv = J.F["u1"][1], J.F["v2"][1]
ddlu = J.F["u1"][2]
ortho = {J.F["u2"][n]: 0 for n in range(4)} | {J.F["v1"][n]: 0 for n in range(4)}
og = ode_gamma.subs({s1: 0, s2: 1}).subs(ortho)
om = [e.subs({s1: 0, s2: 1}).subs(ortho) for e in ode_m]
first_printed = th2 * dlu / lv + th1 ** 2 * J.dtheta(dlu / lv) - lu * lv * (J.t ** 2 + J.k ** 2 * lu * lv * dlu * dlv)
assert sp.cancel(og + first_printed.subs(ortho)) == 0
c_kappa = -2 * dlv / lv - J.dtheta(lu * dlu) / (lu * dlu)
c_tau = -2 * dlu / lu
sol = sp.solve(om, [k1, t1], dict=True)[0]
assert sp.cancel(sol[k1] - th1 * c_kappa * J.k) == 0 and sp.cancel(sol[t1] - th1 * c_tau * J.t) == 0
print("kappa' =", sp.factor(sol[k1]), "\ntau'   =", sp.factor(sol[t1]))

# %% [markdown]
# eq:tauKappaAnalytical: kappa = c_k/(lambda_u lambda_v^2 lambda_u'), tau = c_t/lambda_u^2 solve
# kappa' = theta' c_kappa kappa, tau' = theta' c_tau tau (d/ds = theta' d/dtheta), and substituting
# them into the first ODE gives eq:finalODE:

# %%
ck, ct = sp.symbols("c_kappa c_tau")
kap, tau = ck / (lu * lv ** 2 * dlu), ct / lu ** 2
assert sp.cancel(J.dtheta(kap) - c_kappa * kap) == 0 and sp.cancel(J.dtheta(tau) - c_tau * tau) == 0
rhs_first = lu * lv * (tau ** 2 + kap ** 2 * lu * lv * dlu * dlv)
assert sp.cancel(rhs_first - (ct ** 2 * lv / lu ** 3 + ck ** 2 * dlv / (lv ** 2 * dlu))) == 0
print("eq:tauKappaAnalytical and eq:finalODE verified (generic lambda_u, lambda_v)")

# %% [markdown]
# ## Summary
#
# * eq:bendingTwistingModes: the middle expressions need a minus sign (erratum); outer sides right.
# * eq:importantImplication, eq:curvaturesToStrains, eq:signGC: correct; in fact
#   K = -(u'.u)(v'.v) kappa^2 - tau^2 for every design and the Gamma equation is Gauss's equation.
# * eq:GenPDESurf: Gamma, Lambda, M_u0, M_v0 and M(theta, g) are correct as printed (M12 has a stray
#   comma); e3-compatibility = Gamma equation, in-plane compatibility = -(M system).
# * Appendix C: s~ must be in R^2; eq:theODEForExamples, the reduced ODEs, eq:tauKappaAnalytical and
#   eq:finalODE are correct.

# %%
print(f"notebook ran in {time.perf_counter() - START:.1f} s")
