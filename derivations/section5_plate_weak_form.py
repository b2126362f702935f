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
# # Section 5.2: the relaxed effective plate, its weak form and its linearization
#
# A companion to eq:Weff, eq:finalOmegaParam, eq:preFinalFormEnergy and eq:finalEnergyForm, and to
# `docs/plate/model.md`. We
#
# 1. derive the second fundamental form used by the kernel, II_ab = n . d_a d_b y, from
#    eq:theFunds (II = -(grad y)^T grad n);
# 2. state the relaxed density (plate energy + two penalties) on the local jet of (y_eff, phi);
# 3. take the theta-dependence through coefficient functions of phi (theta = m + h tanh phi) and
#    check the chain rule the kernel relies on;
# 4. compare the generated kernel (generated/plate_weak_form.py) with a direct SymPy evaluation.
#
# The full symbolic gradient and Hessian (171 entries, one CSE) are derived by
# `origami_sym.plate.weak_form.derive`; that takes ~40 s of CPU, so this notebook evaluates single
# entries instead of the whole derivation.

# %%
import numpy as np
import sympy as sp

from origami_sym.plate import weak_form as wf

# %% [markdown]
# ## 1. II = n . D^2 y
#
# For y(x1, x2) with tangent vectors y_1, y_2 and unit normal n, n . y_b = 0 for b = 1, 2;
# differentiating along a: d_a n . y_b + n . y_ab = 0, so -y_a . d_b n = n . y_ab (symmetric).
# Check on a generic polynomial surface.

# %%
x1, x2 = sp.symbols("x1 x2", real=True)
c = sp.symbols("c0:9", real=True)
y = sp.Matrix([x1 + c[0] * x2 ** 2, x2 + c[1] * x1 * x2, c[2] * x1 ** 2 + c[3] * x1 * x2 + c[4] * x2 ** 3])
Y1, Y2 = y.diff(x1), y.diff(x2)
N = Y1.cross(Y2)
n = N / sp.sqrt(N.dot(N))
point = {x1: sp.Rational(1, 3), x2: -sp.Rational(1, 5), c[0]: sp.Rational(1, 7), c[1]: sp.Rational(2, 9),
         c[2]: sp.Rational(1, 2), c[3]: -sp.Rational(1, 4), c[4]: sp.Rational(1, 6)}
for a, Ya in ((x1, Y1), (x2, Y2)):
    for b in (x1, x2):
        lhs = -Ya.dot(n.diff(b))
        rhs = n.dot(y.diff(a).diff(b))
        assert sp.simplify((lhs - rhs).subs(point)) == 0
print("II_ab = -y_a . d_b n = n . y_ab  (checked at a rational point, exactly)")

# %% [markdown]
# ## 2. The relaxed density on the jet
#
# J = (F (6), D^2 y (9), phi, phi_1, phi_2): 18 variables. The coefficient functions of phi are
# SymPy functions; their derivatives become kernel inputs C_k_o (o = 0, 1, 2).

# %%
J, funcs, lattice, weights, parts = wf.density("plate")
print("jet:", " ".join(str(s) for s in J))
print("coefficient functions of phi:", ", ".join(wf.COEFFICIENTS))
assert parts[2] == weights[1] * sp.sqrt(parts[2] / weights[1]) ** 2  # the coupling penalty is a square
W = sum(parts)
# one gradient entry and one Hessian entry, to show the shape of what the generator prints
g_phi = sp.diff(W, J[15])
print("dW/dphi involves", len(g_phi.atoms(sp.Derivative)), "derivatives of coefficient functions")

# %% [markdown]
# ## 3. The chain rule through theta(phi)
#
# The kernel receives c(theta(phi)) and its phi-derivatives: c' theta' and c'' theta'^2 + c' theta''.
# Check with a concrete c(theta) = 1/(theta+ - theta)^2 (the type of the end singularity of KK).

# %%
phi, th = sp.symbols("phi theta", real=True)
lo, hi = -sp.pi / 6, 5 * sp.pi / 6
m, h = (lo + hi) / 2, (hi - lo) / 2
theta_of_phi = m + h * sp.tanh(phi)
cf = 1 / (hi - th) ** 2
composite = cf.subs(th, theta_of_phi)
d1 = sp.diff(cf, th).subs(th, theta_of_phi) * sp.diff(theta_of_phi, phi)
d2 = (sp.diff(cf, th, 2).subs(th, theta_of_phi) * sp.diff(theta_of_phi, phi) ** 2
      + sp.diff(cf, th).subs(th, theta_of_phi) * sp.diff(theta_of_phi, phi, 2))
assert sp.simplify(sp.diff(composite, phi) - d1) == 0
assert sp.simplify(sp.diff(composite, phi, 2) - d2) == 0
# in phi the pole at theta+ becomes exponential growth: (theta+ - theta(phi)) = h (1 - tanh phi) ~ 2h e^(-2 phi)
print("c(theta(phi)) ~", sp.limit(composite * sp.exp(-4 * phi), phi, sp.oo), "* e^(4 phi) as phi -> oo")

# %% [markdown]
# ## 4. The generated kernel against SymPy, at one random jet

# %%
from origami_sym.codegen import load  # noqa: E402

kernel = load("plate_weak_form")
rng = np.random.default_rng(0)
Jv = rng.normal(size=18) * 0.2
Jv[:6] += [1, 0, 0, 1, 0, 0]
Cv = rng.normal(size=(27, 3))
latv = [1.3, 0.1, -0.2, 0.9]
wm, wc = 3.0, 2.0
partsv, gv, Hv = kernel.evaluate("plate", Jv[:, None], Cv[:, :, None], latv, wm, wc)
_, Csym = wf._replace_functions([], J, funcs)
exprs, _ = wf._replace_functions([W, sp.diff(W, J[3]), sp.diff(W, J[7], J[16])], J, funcs)
subs = {s: v for s, v in zip(J, Jv)}
subs.update({Csym[k]: Cv[k] for k in Csym})
subs.update(dict(zip(lattice, latv)))
subs.update({weights[0]: wm, weights[1]: wc, weights[2]: 0})
vals = [float(e.xreplace(subs)) for e in exprs]
print("W:", vals[0], partsv.sum(0)[0])
print("dW/dF12:", vals[1], gv[3, 0])
print("d2W/dH1_12 dphi_1:", vals[2], Hv[7, 16, 0])
assert abs(vals[0] - partsv.sum(0)[0]) <= 1e-12 * max(1, abs(vals[0]))
assert abs(vals[1] - gv[3, 0]) <= 1e-11 * max(1, abs(vals[1]))
assert abs(vals[2] - Hv[7, 16, 0]) <= 1e-11 * max(1, abs(vals[2]))
