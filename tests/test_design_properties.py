"""Property tests over random valid designs (hypothesis, derandomized: the same examples on
every run; bounded to a few seconds per property).

Designs: Miura-like (exact, float and non-constructible parameters), Eggbox-like, and
generic vertices from random rational vectors (frame="auto", u0.v0 != 0). The invariants do
not come from the code under test:

* rigid panels: |t_i(theta)| = |t_i^r|;
* u.v = u0.v0 for all theta (the lattice angle form of the gauge, eq:MechConstruct1-2);
* at each interval end some V_ijk vanishes (V_123 ~ sqrt(Delta) covers Delta = 0), computed
  here from t_i(theta) by triple products;
* K_u0, K_v0 (eq:stiffnessTensor) are symmetric positive semidefinite of rank 2, and the
  bending moduli b_i (eq:bendingModuli) are positive for a positive definite Hessian.
"""

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from origami_sym.designs import eggbox, miura, vectors
from origami_sym.errors import DesignError
from origami_sym.kinematics.interval import mechanism_interval
from origami_sym.kinematics.numeric import NumericMechanism
from origami_sym.kinematics.tiers import rationalized

R = sp.Rational
PROFILE = settings(derandomize=True, deadline=None, max_examples=6, database=None,
                   suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])

ratio = st.fractions(min_value=R(1, 3), max_value=3, max_denominator=12).map(lambda f: R(f.numerator, f.denominator))
angle_exact = st.sampled_from([sp.pi / 3, 2 * sp.pi / 5, 3 * sp.pi / 5, 2 * sp.pi / 3, 3 * sp.pi / 4, 5 * sp.pi / 6])
fold_exact = st.sampled_from([sp.pi / 6, sp.pi / 5, sp.pi / 4, sp.pi / 3, sp.pi / 2])


@st.composite
def miura_like(draw):
    kind = draw(st.sampled_from(["exact", "float", "non-constructible"]))
    l, w = draw(ratio), draw(ratio)
    if kind == "exact":
        return miura(l=l, w=w, alpha=draw(angle_exact), fold=draw(fold_exact))
    alpha = draw(st.floats(min_value=1.2, max_value=2.8).filter(lambda a: abs(a - np.pi / 2) > 0.1))
    fold = draw(st.floats(min_value=0.15, max_value=2.5))
    if kind == "float":
        return miura(l=sp.Float(float(l)), w=w, alpha=sp.Float(alpha), fold=sp.Float(fold))
    return miura(l=l, w=w, alpha=R(round(alpha * 20), 20), fold=R(round(fold * 20), 20))


@st.composite
def eggbox_like(draw):
    alpha = draw(st.sampled_from([3 * sp.pi / 5, 2 * sp.pi / 3, 3 * sp.pi / 4, R(21, 10), 2.4]))
    return eggbox(l=draw(ratio), w=draw(ratio), alpha=alpha)


@st.composite
def generic(draw):
    entry = st.fractions(min_value=-2, max_value=2, max_denominator=6).map(lambda f: R(f.numerator, f.denominator))
    ts = [[draw(entry) for _ in range(3)] for _ in range(4)]
    try:
        d = vectors(*ts, frame="auto")
    except DesignError:
        assume(False)
    u0v0 = (d.u0.T * d.v0)[0]
    assume(u0v0 != 0)
    return d


designs = st.one_of(miura_like(), eggbox_like(), generic())


def _inside(design, n=4):
    iv = mechanism_interval(design)
    lo, hi = float(iv.theta_minus), float(iv.theta_plus)
    return iv, np.linspace(lo, hi, n + 2)[1:-1]


@PROFILE
@given(designs)
def test_panels_are_rigid_and_lattice_angle_is_constant(design):
    _iv, theta = _inside(design)
    state = NumericMechanism(design).state(theta)
    lengths = np.array([[float(sp.N(x.norm() if hasattr(x, "norm") else x, 20)) for x in design.t_r]])
    assert np.allclose(np.linalg.norm(state.t, axis=-1), lengths, rtol=1e-11)
    u0v0 = float(sp.N((design.u0.T * design.v0)[0], 20))
    scale = float(np.max(np.linalg.norm(state.u, axis=-1) * np.linalg.norm(state.v, axis=-1)))
    assert np.allclose(np.einsum("ij,ij->i", state.u, state.v), u0v0, atol=1e-11 * scale)


@PROFILE
@given(designs)
def test_interval_ends_make_a_triple_product_vanish(design):
    iv, _theta = _inside(design, 1)
    mech = NumericMechanism(design, dps=40)
    for end, inward in ((iv.theta_minus, 1), (iv.theta_plus, -1)):
        smallest = []
        for k in (4, 6, 8):  # approach the end; float data may lose the branch within ~1e-8 of it
            near = end + inward * abs(end) * sp.Float(10, 40) ** -k
            t = mech.state([near], outside="nan").t[0]
            if not all(np.isfinite(float(x)) for row in t for x in row):
                continue
            t = np.array(t, dtype=object)
            V = [t[i].dot(np.cross(t[j], t[k])) for i, j, k in ((0, 1, 2), (1, 2, 3), (2, 3, 0), (3, 0, 1))]
            size = max(float(np.linalg.norm(np.array(x, dtype=float))) for x in t) ** 3
            smallest.append((k, min(abs(float(v)) for v in V) / size))
        assert len(smallest) >= 2
        (_k_far, far), (k_near, close) = smallest[0], smallest[-1]
        # V ~ delta at a simple zero, ~ sqrt(delta) where Delta = 0 (V_123 = |t1| sqrt(Delta))
        assert close < 10 * 10.0 ** (-k_near / 2) and close < far / 5


@settings(PROFILE, max_examples=3)
@given(designs)
def test_stiffness_is_symmetric_psd_rank_two_and_moduli_positive(design):
    from origami_sym.tensors import DerivationGraph
    from origami_sym.tensors.evaluate import node_array

    _iv, theta = _inside(design, 2)
    graph = DerivationGraph(rationalized(design))  # default Hessian: identity (positive definite)
    b = node_array(graph, "b", [0.0])[0]
    assert np.all(b > 0)
    for name in ("K_u0", "K_v0"):
        for K in node_array(graph, name, theta):
            assert np.allclose(K, K.T, atol=1e-12 * np.abs(K).max())
            eig = np.linalg.eigvalsh((K + K.T) / 2)
            top = eig.max()
            assert eig.min() > -1e-10 * top
            assert np.sum(eig > 1e-8 * top) == 2


@pytest.mark.parametrize("text", ["miura(l=0.5)", "miura(fold=1/2)", "eggbox(alpha=2.0)"])
def test_every_numeric_command_accepts_designs_outside_the_exact_tier(text, capsys):
    from origami_sym.cli import main

    assert main(["eval", text, "--theta", "0.1", "-q", "nu", "K_u0"]) == 0
    assert main(["interval", text]) == 0
    out = capsys.readouterr().out
    assert "+-" in out  # numeric ends print their bound
