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
# # Section 3.2: local bending kinematics, and the bending energy of a cell (Sec. 4.3, Steps 3-8)
#
# A companion to Section 3.2 of Xu, Tobasco & Plucinsky, from the slightly bent cell
# (eq:bentBoundaries1-3) to Proposition 3.3 and Remark 3.4, followed by the panel bending
# angles (Steps 3-5), the Taylor expansion of the bending energy (Step 8) and the stiffness
# tensors K_u0, K_v0 (eq:stiffnessTensor). Every claim is asserted: design-level claims
# exactly in the quadratic tower Q(s)[r_1..r_n] of the design (s = tan(theta/2)), generic
# claims as polynomial identities in SymPy symbols, and the bent-cell geometry once more
# numerically at 60 digits with an independent algorithm (Richardson extrapolation in l).
#
# The paper has typos here; each one found is stated where the derivation meets it and
# collected in docs/paper-errata.md.

# %%
import time

import mpmath
import sympy as sp

from origami_sym.algebra import tower_linalg as LA
from origami_sym.algebra.evaluate import TowerPoint  # noqa: E402
from origami_sym.designs import eggbox, miura, vectors
from origami_sym.identities import sec3_local_bending as LB
from origami_sym.identities import sec4_moduli as M4
from origami_sym.identities import verify
from origami_sym.kinematics.interval import mechanism_interval
from origami_sym.tensors import DerivationGraph, bending
from origami_sym.testing import cells as CELLS

START = time.time()
R = sp.Rational
DESIGNS = {
    "miura": miura(l=1, w=1, alpha=2 * sp.pi / 3, fold=sp.pi / 6),
    "eggbox": eggbox(l=1, w=1, alpha=2 * sp.pi / 3),
    "generic": vectors([1, R(-1, 2), 0], [R(1, 3), 1, R(1, 2)], [-1, R(-1, 2), 0], [0, -1, R(1, 2)]),
}


def proved(design, keys, tier="exact", printed=False):
    res = verify(design, tier=tier, keys=keys, use_printed=printed)
    for r in res:
        print(f"  {r.key:28s} {r.tier:8s} {r.status:7s} {r.seconds:6.2f}s  {r.detail[:80]}")
    return res


# %% [markdown]
# ## Lemma 3.1: length-preserving perturbations of the creases
#
# eq:compatBendFirst is a linear system of 8 equations in the 12 unknowns dt_1..dt_4:
# dt_i . t_i = 0 and (dt_i - dt_j).(t_i - t_j) = 0 for ij = 12, 23, 34, 41. The lemma says its
# solutions are exactly omega x t_i + xi t_i' (eq:compatBendSecond). Exact Gaussian elimination
# in the tower gives the rank; the four parametrized perturbations solve the system and are
# independent. (The proof in the paper argues through the dimension of the mechanism manifold;
# here the dimension count is a computation.)

# %%
g = DerivationGraph(DESIGNS["generic"])
m = g["mechanism"]
A = LB.compat_first_matrix(m)
K = LB.compat_second_vectors(m)
rows, cols = LA.pivots(A)
print("rank of eq:compatBendFirst:", len(rows), " pivots in columns", cols)
assert len(rows) == 8
assert all(x.is_zero() for row in LA.matmul(A, K) for x in row)
assert len(LA.pivots(LA.transpose(K))[0]) == 4
for name, d in DESIGNS.items():
    print(name)
    assert all(r.status == "proved" for r in proved(d, ["lemma3.1-compat"]))
assert all(r.status == "proved" for r in proved(None, ["lemma3.1-taylor"]))  # eq:compatBendThird

# %% [markdown]
# ## eq:bentBoundaries1-3 and the fitting conditions eq:neighborBendFinal
#
# The bent cell: y0 = 0, y_i = l t_i, corners y5 = y1 + l t_{2,+}, y6 = y2 + l t_{3,+},
# y7 = y3 + l t_{4,-}, y8 = y4 + l t_{1,-} (eq:cellwise3). So t_{1,+} is the edge y2 -> y5,
# t_{3,+} the edge y2 -> y6, t_{2,+} the edge y1 -> y5 and t_{4,+} the edge y1 -> y8.
#
# Which neighbour shares which edge? The v0-neighbour (centre v0 = t2 - t4) has its vertex 4 at
# v0 + t4 = t2 = our y2, so its edges t_{1,-} and t_{3,-} (from its vertex 4) coincide with our
# t_{1,+} and t_{3,+}. The u0-neighbour (centre u0 = t1 - t3) has its vertex 3 at t1 = our y1, so
# its t_{2,-}, t_{4,-} meet our t_{2,+}, t_{4,+}. The second condition of eq:neighborBendFinal is
# printed with t_{3,-,u0} (but with the v0 arguments dtheta_v0, omega_v0): it must be the
# v0-neighbour, t_{3,-,v0}.

# %%
l = sp.Symbol("l", real=True)
t = [sp.Matrix(sp.symbols(f"t{i}_1:4", real=True)) for i in range(1, 5)]
tp = [sp.Matrix(sp.symbols(f"tp{i}_1:4", real=True)) for i in range(1, 5)]
tpp = [sp.Matrix(sp.symbols(f"tpp{i}_1:4", real=True)) for i in range(1, 5)]
kap = sp.symbols("kappa1:5", real=True)
wu, wv = (sp.Matrix(sp.symbols(f"{n}_1:4", real=True)) for n in ("wu", "wv"))
du, dv = sp.symbols("dth_u dth_v", real=True)


def neighbour(w, dth):
    """eq:bentBoundaries2-3, with t_i(theta + l dth) = t_i + l dth t_i' + (l dth)^2/2 t_i''."""
    shifted = [t[i] + l * dth * tp[i] + (l * dth) ** 2 / 2 * tpp[i] for i in range(4)]
    return {key: v + l * w.cross(v) for key, v in LB.bent_boundaries(shifted, kap, l).items()}


own = LB.bent_boundaries(t, kap, l)
nb = {"u0": neighbour(wu, du), "v0": neighbour(wv, dv)}
E = LB.comp_bend_equiv_symbolic(t, tp, kap, wu, wv, du, dv)  # eq:compBendEquiv as printed
for (which, i), target in zip((("v0", 1), ("v0", 3), ("u0", 2), ("u0", 4)), E):
    diff = (nb[which][(i, "-")] - own[(i, "+")]).applyfunc(sp.expand)
    assert all(c.coeff(l, 0) == 0 for c in diff)
    assert all(sp.expand(c.coeff(l, 1) - e) == 0 for c, e in zip(diff, target))
    print(f"t_{{{i},-,{which}}} - t_{{{i},+}} = l * (eq:compBendEquiv line) + O(l^2)")
printed_second = (nb["u0"][(3, "-")] - own[(3, "+")]).applyfunc(sp.expand)
assert any(sp.expand(c.coeff(l, 1) - e) != 0 for c, e in zip(printed_second, E[1]))
print("with the u0-neighbour (printed label) the O(l) part is",
      "[omega_u0 - kappa3 t4 - kappa2 t2] x t3 + dth_u0 t3'  -- not eq:compBendEquiv: erratum eq:neighborBendFinal")
assert all(r.status == "proved" for r in proved(None, ["prop3.3-expansion"]))
assert all(r.status == "false" for r in proved(None, ["prop3.3-expansion"], printed=True))

# %% [markdown]
# ## The panel curvatures (eq:theKappas1) and the sign convention V_314, V_421
#
# Dot eq:compBendEquiv's third line with t3, the second with t4, the fourth with t1, the first
# with t2: the rotation-and-actuation terms give the rows of B, the kappa terms give triple
# products. E.g. t1 . E4 = omega_u0.(t4 x t1) + dth_u0 t1.t4' + kappa_3 V_341, so
# kappa_3 = [omega_u0.(t4 x t1) + dth_u0 t1.t4'] / V_314 with V_314 = -V_341, exactly as printed,
# and likewise kappa_4 with V_421 = -V_412. The graph node B is checked against the same rows.

# %%
assert all(r.status == "proved" for r in proved(None, ["prop3.3-kappas"]))
alt = LB.kappa_residuals("V341")
assert any(sp.expand(a - b) != 0 for _, a, b in alt.items)
print("the cyclic denominators V_341, V_412 would be wrong; V_314, V_421 (printed) are right")
for name, d in DESIGNS.items():
    print(name)
    assert all(r.status == "proved" for r in proved(d, ["prop3.3-B-node"]))

# %% [markdown]
# ## Necessity of eq:micon1 (eq:comp4 - eq:compAlmostFinal)
#
# (E1 - E2) - (E3 - E4) = omega_v0 x u + dth_v0 u' - omega_u0 x v - dth_u0 v': the kappa terms
# cancel pairwise (t2 x t1 + t1 x t2 = 0, ...). Dotting E_i with t_i' x t_i / |t_i|^2 and using
# (t_i' x t_i).(b x t_i) = (t_i'.b)|t_i|^2 gives eq:compDiff; the combination
# -E1 + E2 + E3 - E4 leaves kappa_1 (t1.t2)' + ... + kappa_4 (t4.t1)' = 0 (constant sector angles)
# and omega_u0.v' - omega_v0.u': the second line of eq:micon1. Checked on a basis of R^12.

# %%
for name, d in DESIGNS.items():
    print(name)
    assert all(r.status == "proved" for r in proved(d, ["prop3.3-micon1-necessity"]))

# %% [markdown]
# ## Remark 3.4 and the sufficiency half of Proposition 3.3
#
# eq:micon1 is 4 linear equations in (omega_u0, dth_u0, omega_v0, dth_v0) in R^8. Its rank is 4
# and eq:genParamOmega's four columns (bend kappa, twist tau, dth_u0, dth_v0) solve it and are
# independent: they are all its solutions, injectively parametrized.
#
# eq:compBendEquiv is 12 equations in 12 unknowns (z, kappa) but each line is orthogonal to one
# t_i, so at most 8 are independent. Exact elimination: the rank is exactly 8, and the kernel is
# spanned by (G e_a, B G e_a) -- i.e. eq:compBendEquiv holds iff eq:micon1 holds and kappa = B z.
# The pivots fall on the 8 columns of z: the kappa columns are the free ones, so B restricted to
# the compatible z is invertible (no compatible bending-free mode).

# %%
Acb = LA.matrix_of(lambda z: LB.comp_bend_equiv(m, z), 12, m.tower)
rows, cols = LA.pivots(Acb)
print("rank of eq:compBendEquiv:", len(rows), "pivot columns", cols)
assert len(rows) == 8 and cols == list(range(8))
Mmi = LA.matrix_of(lambda z: LB.micon1(m, z), 8, m.tower)
assert len(LA.pivots(Mmi)[0]) == 4
for name, d in DESIGNS.items():
    print(name)
    assert all(r.status == "proved" for r in
               proved(d, ["remark3.4-genparam", "prop3.3-equivalence", "energy-definite-on-micon1"]))

# %% [markdown]
# ## Step 4 (eq:bijpm): the bending factors do not depend on theta
#
# Adjacent creases rotate together, so |(t_i +- t_j) x n_ij|^2/(|t_i +- t_j| |n_ij|^2) is an
# invariant; since t_i +- t_j is orthogonal to n_ij it equals |t_i^r +- t_j^r|. (Printed with
# the numerator (t_i +- t_i) x n_ij: the "-" ratio would vanish identically.)

# %%
for name, d in DESIGNS.items():
    print(name)
    assert all(r.status == "proved" for r in proved(d, ["step4-bijpm"]))
    assert all(r.status == "false" for r in proved(d, ["step4-bijpm"], printed=True))
assert all(r.status == "proved" for r in proved(None, ["step4-lagrange"]))

# %% [markdown]
# ## Steps 3 and 5: the first-order bending angles
#
# Lattice labels (Fig:oridom): x_{i+1,j} - x_{i,j} runs along t1, x_{i,j+1} - x_{i,j} along t2,
# so the panel corners ((i,j), (i+1,j), (i,j+1), (i+1,j+1)) are P1: (y0, y1, y2, y5),
# P2: (y3, y0, y6, y2), P3: (y7, y4, y3, y0), P4: (y4, y8, y0, y1). With the bent cell written
# y = l Y1 + l^2 Y2, the three vectors of each angle start at l, l^2, l^2 and
# d.(n x m) = s l^6 kappa b^2 |n_ij|^2 + O(l^7): sin psi = s l kappa b + O(l^2).
#
# The signs s, from the definitions eq:getBendAngles(2), are -1 for P1 and P3 and +1 for P2, P4
# (eq:psiResult1-2 print + everywhere); the eight expressions of eq:ugly as printed come out with
# signs (+,-), (-,+), (+,-), (-,+) (their first-line directions are reversed with respect to
# eq:getBendAngles, and the second line of eq:AnnoyingBendCalc2 has the wrong sign). Since both
# angles of a panel carry the same sign, the energy does not care.

# %%
print(" panel  s  (eq:getBendAngles)   eq:ugly signs")
for k in range(1, 5):
    print(f"  P{k}   {M4.SIGMA[k]:+d}                      {M4.UGLY_SIGNS[(k, 1)]:+d} {M4.UGLY_SIGNS[(k, 2)]:+d}")
keys = [f"step5-psi-P{k}" for k in range(1, 5)] + [f"step3-ugly-P{k}" for k in range(1, 5)] + ["step3-cofactor"]
assert all(r.status == "proved" for r in proved(None, keys))
assert all(r.status == "false" for r in proved(None, ["step5-psi-P1", "step5-psi-P3"] +
                                               [f"step3-ugly-P{k}" for k in range(1, 5)], printed=True))

# %% [markdown]
# The structural identity uses R = I and crease vectors independent of l; `step3-cofactor`
# ((Ra) x (Rb) = cof(R)(a x b), cof cof R = det(R) R) is why R^(l) = R + O(l), R in SO(3), changes
# nothing at first order, and since the expansion holds uniformly in the crease vectors, replacing
# them by t^(l) = t(theta + l xi) = t + O(l) does not either.
# Independent check: the full cell of eq:cellwise1-3 with a rotation R_eff, an infinitesimal
# rotation omega and a mechanism increment xi, t^(l) = t(theta + l xi) on the exact mechanism,
# 60 digits, psi/l extrapolated to l = 0.

# %%
mpmath.mp.dps = 60


def cayley(a, b, c):
    W = mpmath.matrix([[0, -c, b], [c, 0, -a], [-b, a, 0]])
    Rm = (mpmath.eye(3) - W) ** -1 * (mpmath.eye(3) + W)
    return [[Rm[i, j] for j in range(3)] for i in range(3)]


R_eff = cayley(mpmath.mpf("0.3"), mpmath.mpf("-0.2"), mpmath.mpf("0.5"))
omega, xi = [mpmath.mpf("0.4"), mpmath.mpf("1.1"), mpmath.mpf("-0.6")], mpmath.mpf("0.8")
kappa = [mpmath.mpf(x) for x in ("0.7", "-0.4", "1.3", "0.9")]
design = DESIGNS["generic"]
iv = mechanism_interval(design)
theta = mpmath.mpf(iv.theta_minus) * mpmath.mpf("0.3") + mpmath.mpf(iv.theta_plus) * mpmath.mpf("0.7")
cells = {}


def angles(lv):
    if lv not in cells:
        cells[lv] = CELLS.numeric_angles(CELLS.numeric_cell(m, theta, lv, kappa, R_eff, omega, xi))
    return cells[lv]


tr = design.intrinsic_vectors
for k, (i, j) in enumerate(M4.PANELS, start=1):
    for a in (1, 2):
        c = CELLS.extrapolate_zero(lambda lv: angles(lv)[(k, a)] / lv, mpmath.mpf("1e-8"), 4)
        dvec = tr[i - 1] - tr[j - 1] if M4.FIRST_ANGLE_MINUS[k] == (a == 1) else tr[i - 1] + tr[j - 1]
        expected = M4.SIGMA[k] * mpmath.mpf(sp.N(sp.sqrt(dvec.dot(dvec)), 70)) * kappa[k - 1]
        print(f"  P{k} psi_{a}/l -> {mpmath.nstr(c, 20):>24s}   s b kappa = {mpmath.nstr(expected, 20)}")
        assert abs(c - expected) < mpmath.mpf(10) ** -25

# %% [markdown]
# ## Step 8 and eq:bendingModuli
#
# Panel P_k contributes A_ij l^alpha_b Phi_k(psi) with A_ij = l^2 |t_i^r x t_j^r|, alpha_b = -2
# and psi = s l (b^a, b^b) kappa_k + O(l^2), so its energy is
# l^2 |t_i^r x t_j^r| (b^a, b^b).DDPhi_k(0)(b^a, b^b) kappa_k^2 / 2 + O(l^3). Writing this as
# l^2 |u0 x v0| b_k kappa_k^2 (eq:eBendLessUgly) gives
# b_k = |t_i^r x t_j^r| (b^a, b^b).DDPhi_k(0)(b^a, b^b) / (2 |u0 x v0|),
# consistent with the printed "second equality" of Step 8 but NOT with eq:bendingModuli as
# printed, whose entries |..|^2/(|..| |t_i^r x t_j^r|) equal |t_i^r x t_j^r| b^+-: printed =
# |t_i^r x t_j^r| x corrected. This confirms the docstring of tensors/bending.py.

# %%
assert all(r.status == "proved" for r in proved(None, ["step8-bending-moduli"]))
assert all(r.status == "false" for r in proved(None, ["step8-bending-moduli"], printed=True))
for name, d in DESIGNS.items():
    print(name)
    assert all(r.status == "proved" for r in proved(d, ["step8-moduli-node"]))
    corrected = DerivationGraph(d)["b"]
    printed = bending.bending_moduli(d.intrinsic_vectors, printed=True)
    print("   b (corrected):", [mpmath.nstr(mpmath.mpf(sp.N(x, 30)), 12) for x in corrected])
    print("   b (printed):  ", [mpmath.nstr(mpmath.mpf(sp.N(x, 30)), 12) for x in printed])

# %% [markdown]
# Independent numeric check of the whole chain for one cell (generic design, non-diagonal
# Hessians, cubic terms in Phi, a compatible z = G(bend, twist, dth_u0, dth_v0), kappa = B z):
# E_cell/(l^2 |u0 x v0|) -> sum_k b_k kappa_k^2 = z_u.K_u0 z_u + z_v.K_v0 z_v.

# %%
HESS = [(2, R(1, 2), 1), (1, R(-1, 3), 3), (R(3, 2), R(1, 4), 1), (1, R(2, 3), 2)]
gH = DerivationGraph(design, hessians=HESS)
mH = gH["mechanism"]
ev = TowerPoint(mH.tower, mpmath.tan(theta / 2))  # the one exact-evaluation helper
G = LB.gen_param_basis(gH)
coeffs = [mpmath.mpf(x) for x in ("0.5", "-1.2", "0.8", "0.3")]
z = [sum(ev(G[r][c]) * coeffs[c] for c in range(4)) for r in range(8)]
kz = [sum(ev(gH["B"][k][q]) * z[q] for q in range(8)) for k in range(4)]
cellsH = {}


def anglesH(lv):
    if lv not in cellsH:
        cellsH[lv] = CELLS.numeric_angles(CELLS.numeric_cell(mH, theta, lv, kz, R_eff, omega, xi))
    return cellsH[lv]


num = lambda x: mpmath.mpf(sp.N(x, 70))
areas = [num(tr[i - 1].cross(tr[j - 1]).norm()) for i, j in M4.PANELS]
A0 = num((tr[0] - tr[2]).cross(tr[1] - tr[3]).norm())
H = [[[num(h[0]), num(h[1])], [num(h[1]), num(h[2])]] for h in HESS]
cubic = [(3, -2), (1, 5), (-4, 1), (2, 2)]
limit = CELLS.extrapolate_zero(lambda lv: CELLS.numeric_cell_energy(anglesH(lv), areas, H, cubic) / (lv ** 2 * A0),
                            mpmath.mpf("1e-8"), 4)
b = [num(x) for x in gH["b"]]
sum_b = sum(bk * kk ** 2 for bk, kk in zip(b, kz))
quad = 0
for Kst, off in ((gH["K_u0"], 0), (gH["K_v0"], 4)):
    for k, P in Kst.terms.items():
        quad += num(Kst.moduli[k]) * sum(z[off + p] * ev(P[p][q]) * z[off + q] for p in range(4) for q in range(4))
print("E/(l^2 |u0 x v0|) ->", mpmath.nstr(limit, 25))
print("sum b_k kappa_k^2  =", mpmath.nstr(sum_b, 25))
print("z.K z              =", mpmath.nstr(quad, 25))
assert abs(limit - sum_b) < mpmath.mpf(10) ** -20 and abs(quad - sum_b) < mpmath.mpf(10) ** -40

# %% [markdown]
# ## The stiffness tensors
#
# kappa_k = B_k z, so kappa_k^2 = z.B_k^T B_k z, and eq:stiffnessTensor's P_k is exactly
# B_k^T B_k (polarization on all basis pairs, term by term in b_k): the energy density
# sum_k b_k kappa_k^2 of Step 8 is z_u.K_u0 z_u + z_v.K_v0 z_v (eq:MainLim). K_u0 = b1 P1 + b3 P3
# is symmetric, PSD of rank 2 for b_k > 0; its kernel is where kappa_1 = kappa_3 = 0:
# span{(n23 x n41, 0), (alpha n23 + beta n41, 1)}, with n_ij = t_i x t_j and omega.n23 = -t3.t2',
# omega.n41 = -t1.t4' -- a rotation about the common direction of the planes of P2 and P4, and an
# actuation increment with its compensating rotation. K_v0 likewise (kappa_2 = kappa_4 = 0).

# %%
for name, d in DESIGNS.items():
    print(name)
    assert all(r.status == "proved" for r in proved(d, ["energy-kappa-quadratic", "stiffness-kernel"]))
g0 = DerivationGraph(DESIGNS["miura"])
m0 = g0["mechanism"]
th0 = mpmath.mpf(mechanism_interval(DESIGNS["miura"]).theta_plus) / 2
at0 = TowerPoint(m0.tower, mpmath.tan(th0 / 2))
for which in ("u0", "v0"):
    Kst = g0["K_" + which]
    Kn = mpmath.matrix(4, 4)
    for k, P in Kst.terms.items():
        for p in range(4):
            for q in range(4):
                Kn[p, q] += num(Kst.moduli[k]) * at0(P[p][q])
    eig = sorted(mpmath.eigsy(Kn)[0], key=abs)
    assert abs(eig[0]) < mpmath.mpf(10) ** -40 and abs(eig[1]) < mpmath.mpf(10) ** -40 and min(eig[2:]) > 0
    # the rank-2 kernel is proved exactly above ("stiffness-kernel"), so the two smallest are 0;
    # the eigensolver's ~1e-60 residues are round-off at mpmath's working precision, not values
    shown = ["0 (exact kernel)"] * 2 + [mpmath.nstr(e, 8) for e in eig[2:]]
    print(f"Miura K_{which} eigenvalues at theta = theta+/2:", shown)

# %% [markdown]
# ## Errata found here (details: docs/paper-errata.md)
#
# * eq:neighborBendFinal: second condition t_{3,-,u0} -> t_{3,-,v0}.
# * eq:bijpm: numerator (t_i +- t_i) x n_ij -> (t_i +- t_j) x n_ij.
# * eq:psiResult1-2: psi = -l b kappa for P1 and P3 (eq:getBendAngles); energy unaffected.
# * eq:ugly / eq:AnnoyingBendCalc2: signs of four of the eight expressions.
# * eq:bendingModuli: one factor |t_i^r x t_j^r| too many (printed = |t_i^r x t_j^r| x corrected).

# %%
print(f"done in {time.time() - START:.1f} s")
