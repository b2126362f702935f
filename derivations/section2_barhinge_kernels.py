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
# # Section 2.2: element kernels of the bar-and-hinge energy (energy, gradient, Hessian)
#
# Companion to eq:TotalBarHingeEnergy, eq:PanelStrain, eq:getBendAngles, eq:getBendAngles2,
# eq:getBetas, eq:getGammas and eq:foldBarHinge. `origami_sym/barhinge/kernels_symbolic.py`
# derives the derivatives; `kernels_codegen.py` writes `generated/barhinge_kernels.py`. Here we
# show the three facts the derivation rests on, each proved exactly with SymPy:
#
# 1. the stable angle atan2(d.(n x m)/|d|, n.m) equals the printed arcsin(d.(n x m)) for unit
#    normals whose cross product is parallel to the unit edge d, and it is invariant under scaling n
#    and m (so the generated kernels never normalize the normals);
# 2. one hinge function covers both beta (eq:getBetas) and gamma (eq:getGammas): with the gamma
#    vertex order, both normals change sign;
# 3. the chain rule through (d, n, m) gives the same derivatives as differentiating directly
#    (exact, on a rational configuration), which is why the cheap route may be used.
#
# Then numerically: the generated kernels against mpmath finite differences, and the domain.

# %%
import mpmath
import numpy as np
import sympy as sp

from origami_sym.barhinge import kernels
from origami_sym.barhinge.kernels_symbolic import angle_jet, hinge_expressions

W, angle, grad, hess = angle_jet()
d, n, m = sp.Matrix(W[0:3]), sp.Matrix(W[3:6]), sp.Matrix(W[6:9])

# %% [markdown]
# ## 1. atan2 form = arcsin form, scale invariance
# For a rotation by psi about the unit edge d (d = e1) of a unit normal n (n = e3), m = R n:
# d.(n x m) = sin(psi), n.m = cos(psi). atan2 returns psi on (-pi, pi); arcsin only on
# [-pi/2, pi/2] (beyond it, pi - psi).

# %%
psi = sp.symbols("psi", real=True)
R = sp.Matrix([[1, 0, 0], [0, sp.cos(psi), -sp.sin(psi)], [0, sp.sin(psi), sp.cos(psi)]])
e1, e3 = sp.Matrix([1, 0, 0]), sp.Matrix([0, 0, 1])
s_expr = e1.dot(e3.cross(R * e3))
c_expr = e3.dot(R * e3)
assert sp.simplify(s_expr - sp.sin(psi)) == 0 and sp.simplify(c_expr - sp.cos(psi)) == 0
lam, mu = sp.symbols("lambda mu", positive=True)
scaled = angle.xreplace({**{W[3 + i]: lam * W[3 + i] for i in range(3)}, **{W[6 + i]: mu * W[6 + i] for i in range(3)}})
# atan2(lam mu a, lam mu b) = atan2(a, b) for lam mu > 0: the two arguments scale alike
assert sp.simplify(scaled.args[0] / angle.args[0] - lam * mu) == 0
assert sp.simplify(scaled.args[1] / angle.args[1] - lam * mu) == 0
print("atan2 form: sin/cos of the rotation angle, invariant under scaling the normals")

# %% [markdown]
# ## 2. One hinge function for beta and gamma
# Hinge vertices (o, e, p, q, s); nA = (e - o) x (p - o), nB = (s - q) x (o - q).
# beta_{i,j}: o = y_{i,j}, e = y_{i+1,j}, p = y_{i,j+1}, q = y_{i,j-1}, s = y_{i+1,j-1}; nA, nB are
# n_{i,j,1} and n_{i,j-1,1} of eq:getNormals (up to positive factors).
# gamma_{i,j}: o = y_{i,j}, e = y_{i,j+1}, p = y_{i+1,j}, q = y_{i-1,j}, s = y_{i-1,j+1}: then
# nA = -n_{i,j,1}, nB = -n_{i-1,j,1}, and the angle, bilinear in (nA, nB), is unchanged.

# %%
# y_{i,j}, y_{i+1,j}, y_{i,j+1}, y_{i-1,j}, y_{i-1,j+1}
Ys = {k: sp.Matrix(sp.symbols(f"{k}_0:3")) for k in ("y00", "y10", "y01", "ym10", "ym11")}
o, e, p, q, s = Ys["y00"], Ys["y01"], Ys["y10"], Ys["ym10"], Ys["ym11"]
nA, nB = (e - o).cross(p - o), (s - q).cross(o - q)
n_ij = (Ys["y10"] - Ys["y00"]).cross(Ys["y01"] - Ys["y00"])  # n_{i,j,1} (unnormalized)
n_im1j = (Ys["y00"] - Ys["ym10"]).cross(Ys["ym11"] - Ys["ym10"])  # n_{i-1,j,1}
assert sp.expand(nA + n_ij) == sp.zeros(3, 1) and sp.expand(nB + n_im1j) == sp.zeros(3, 1)
print("gamma hinge: both normals flip sign -> same angle as eq:getGammas")

# %% [markdown]
# ## 3. Chain rule through (d, n, m) = direct differentiation (exact check)
# At a rational hinge configuration, the chain-rule gradient and Hessian of the generated
# derivation equal SymPy's direct derivatives of the composed angle, exactly.

# %%
Yh, _, outh = hinge_expressions()
point = dict(zip(Yh, [0, 0, 0, 1, 0, 0, sp.Rational(3, 10), 1, 0, sp.Rational(-1, 5), -1, sp.Rational(1, 3),
                      sp.Rational(9, 10), sp.Rational(-11, 10), sp.Rational(1, 4)]))
O, E_, P_, Q_, S_ = (sp.Matrix(Yh[3 * k:3 * k + 3]) for k in range(5))
direct = sp.atan2((E_ - O).dot(((E_ - O).cross(P_ - O)).cross((S_ - Q_).cross(O - Q_))) / sp.sqrt((E_ - O).dot(E_ - O)),
                  ((E_ - O).cross(P_ - O)).dot((S_ - Q_).cross(O - Q_)))
for k in (0, 4, 9, 14):
    g_direct = sp.diff(direct, Yh[k]).subs(point)
    assert sp.nsimplify(sp.simplify(outh[1 + k].subs(point) - g_direct)) == 0
iu = np.triu_indices(15)
for t in (0, 17, 60, 119):
    i, j = int(iu[0][t]), int(iu[1][t])
    h_direct = sp.diff(direct, Yh[i], Yh[j]).subs(point)
    assert sp.simplify(outh[16 + t].subs(point) - h_direct) == 0
print("chain-rule gradient and Hessian entries equal the direct derivatives exactly at a rational point")

# %% [markdown]
# ## 4. Generated kernels vs mpmath finite differences; the domain
# Central differences of the mpmath twin at 40 digits with step 1e-12 (truncation ~1e-24).

# %%
mod = kernels.module()
Y = np.array([0, 0, 0, 1, 0.1, 0.05, 0.3, 1, -0.1, -0.2, -1, 0.33, 0.9, -1.1, 0.25])
with mpmath.workdps(40):
    a, g, h = mod.hinge_mp(Y.reshape(1, 15), dps=40)
    step = mpmath.mpf("1e-12")
    worst = 0
    for k in range(15):
        Yp, Ym = Y.astype(object).copy(), Y.astype(object).copy()
        Yp[k] = mpmath.mpf(float(Y[k])) + step
        Ym[k] = mpmath.mpf(float(Y[k])) - step
        fd = (mod.hinge_mp(Yp.reshape(1, 15), dps=40)[0][0] - mod.hinge_mp(Ym.reshape(1, 15), dps=40)[0][0]) / (2 * step)
        worst = max(worst, abs(fd - g[0][k]))
print(f"hinge gradient vs mp finite differences: max error {float(worst):.1e}")
assert worst < 1e-20

for ang in (np.pi - 1e-3, np.pi - 1e-8):
    c, s_ = np.cos(ang), np.sin(ang)
    Rm = np.array([[1, 0, 0], [0, c, -s_], [0, s_, c]])
    H = np.stack([np.zeros(3), [1, 0, 0], [0.3, 1, 0], Rm @ [-0.2, -1, 0], Rm @ [0.9, -1.1, 0]])
    try:
        print(f"angle pi - {np.pi - ang:.0e}: kernel angle {kernels.hinge(H[None])[0][0]:.12f}")
    except Exception as exc:  # the refusal within ANGLE_MARGIN of +-pi
        print(f"angle pi - {np.pi - ang:.0e}: refused: {exc}")
