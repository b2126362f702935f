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
# # Appendix A: the mechanism of a parallelogram origami cell
#
# A companion to Appendix A of Xu, Tobasco & Plucinsky. We construct t_i(theta) exactly
# (eq:fixVectors - eq:MechConstruct2), fix the branch gamma(0) = 0 (Lemma A.1), compute
# the interval (theta-, theta+) (eq:MVPreserve) and reproduce eq:ExamplesBravParam.
#
# Every "==" below is decided exactly: quantities live in the tower Q(s)[r_1..r_n],
# s = tan(theta/2), where each level is a proved quadratic field extension.

# %%
import mpmath
import sympy as sp

from origami_sym.algebra.evaluate import TowerPoint  # noqa: E402
from origami_sym.algebra.numbers import to_tower
from origami_sym.algebra.tower import S
from origami_sym.designs import eggbox, miura, vectors
from origami_sym.kinematics.exact import ExactMechanism, dot
from origami_sym.kinematics.interval import mechanism_interval

design = miura(l=1, w=1, alpha=2 * sp.pi / 3, fold=sp.pi / 6)
m = ExactMechanism(design)
print("tower levels:", [(lv.name, lv.kind) for lv in m.tower.levels])

# %% [markdown]
# ## The constraint is linear in cos(gamma), sin(gamma)
#
# With t1d = t1r, t4d = t4r and t3d(theta) = R_{t4r}(theta) t3r, eq:fcompCompat
# reads b cos(gamma) + c sin(gamma) = d with b, c, d linear in cos(theta), sin(theta):

# %%
b, c, d = m.gamma_coefficients
theta = sp.Symbol("theta")
for name, x in (("b", b), ("c", c), ("d", d)):
    print(name, "=", sp.factor(x.to_sympy()).subs(S, sp.tan(theta / 2)))
print("Delta = b^2 + c^2 - d^2 =", sp.factor(m.Delta.to_sympy()))

# %% [markdown]
# For the Miura, Delta is a perfect square in Q(sqrt 3)(s): the tower does not adjoin w,
# gamma(theta) is rational in s. The branch with gamma(0) = 0 is w = sign(c(0)) sqrt(Delta):
# at theta = 0, d = b and Delta = c^2.

# %%
at0 = TowerPoint(m.tower, 0)  # the one exact-evaluation helper (origami_sym.algebra.evaluate)
print("cos(gamma(0)) =", at0(m.cos_gamma), " sin(gamma(0)) =", at0(m.sin_gamma))

# %% [markdown]
# ## eq:ExamplesBravParam, exactly

# %%
T = m.tower
cos_shift = T.cos_theta() * to_tower(sp.cos(sp.pi / 6), T) - T.sin_theta() * to_tower(sp.sin(sp.pi / 6), T)
assert (m.u_sq - 3 * (1 + cos_shift) / 2).is_zero()      # |u|^2 = 3 cos^2((theta + pi/6)/2)
assert (m.v_sq - 8 / (5 - 3 * cos_shift)).is_zero()      # |v|^2 = 8/(5 - 3 cos(theta + pi/6))
assert dot(m.u, m.v).is_zero()
print("Miura lattice lengths agree with eq:ExamplesBravParam exactly")

# %% [markdown]
# ## Lemma 3.2: the sign identities

# %%
assert (m.u_dot_du + m.norm_t4.inverse() * (m.V((1, 4, 3)))).is_zero()   # u'.u = -|t4|^-1 t1.(t4 x t3)
assert (m.v_dot_dv + m.gamma_prime * m.norm_t1.inverse() * m.V((4, 1, 2))).is_zero()
print("u'.u and v'.v identities proved")

# %% [markdown]
# ## The interval and why it ends

# %%
I = mechanism_interval(design)
for name, end in (("theta-", I.minus), ("theta+", I.plus)):
    print(name, "=", end.exact, "=", mpmath.nstr(end.theta, 30))
    for r in end.reasons:
        print("   ", r)
assert I.minus.exact == -sp.pi / 6 and I.plus.exact == 5 * sp.pi / 6

# %% [markdown]
# ## Eggbox: the same (|u|, |v|) curve as the paper

# %%
e = ExactMechanism(eggbox())
assert ((4 - e.u_sq) * (4 - e.v_sq) - 4).is_zero()
Ie = mechanism_interval(eggbox())
print("Eggbox interval:", Ie.minus.exact, Ie.plus.exact)

# %% [markdown]
# ## A design of our own: u.v != 0

# %%
R = sp.Rational
g = vectors([1, R(-1, 2), 0], [R(1, 3), 1, R(1, 2)], [-1, R(-1, 2), 0], [0, -1, R(1, 2)])
mg = ExactMechanism(g)
assert (dot(mg.u, mg.v) - R(2, 3)).is_zero()
Ig = mechanism_interval(g)
for name, end in (("theta-", Ig.minus), ("theta+", Ig.plus)):
    print(name, "=", mpmath.nstr(end.theta, 30), "closed form:", end.exact, "| ends because", end.reasons[0])
