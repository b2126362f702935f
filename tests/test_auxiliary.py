"""The auxiliary fields of Sec. 4.2 for 1D soft modes (origami_sym.recovery.auxiliary):
the local-frame ODE reduction of eq:dSolve / eq:theAuxPDE0, checked against the global-frame
equations by finite differences, the free gauge, the singular case, and the gap expansions
of Lemmas LemmaCell1 and LemmaCell2 (eq:gGapsIdent) on the naive ansatz."""

import numpy as np
import pytest

from origami_sym.kinematics.numeric import NumericMechanism
from origami_sym.recovery.auxiliary import Auxiliary1D, AuxiliarySolveError, algebraic
from origami_sym.recovery.construct import cellwise_points, gaps
from origami_sym.recovery.sequence import cell_fields, fitted_order, pattern_in_domain, recover
from origami_sym.surface.fields1d import LineFields
from origami_sym.surface.presets import compute_mode


@pytest.fixture(scope="module", params=["miura", "eggbox", "generic"])
def mode(request, paper_miura, paper_eggbox, generic):
    design = {"miura": paper_miura, "eggbox": paper_eggbox, "generic": generic}[request.param]
    return compute_mode(design, "bend", n=(21, 21))


def _points(mode, n=12, seed=3):
    """Random points well inside the domain."""
    rng = np.random.default_rng(seed)
    return np.array([mode.domain.point(*p) for p in rng.uniform(0.15, 0.85, (n, 2))])


@pytest.mark.parametrize("h", [2e-3])
def test_global_frame_d_solves_eq_dSolve(mode, h):
    """d(x) = R_eff(x) delta(s(x)) satisfies both equations of eq:dSolve in the global frame,
    with every derivative taken by 4th-order central differences of the assembled fields (a
    route independent of the local-frame ODE). Tolerance: the difference error ~ h^4 f^(5)."""
    aux, lines, mech = Auxiliary1D(mode), LineFields(mode), NumericMechanism(mode.design)
    s_t = np.asarray(mode.params["direction"])
    x = _points(mode)

    def d_of(x):
        R, _ = lines.at(x)
        return np.einsum("...ij,...j->...i", R, aux.delta(x @ s_t))

    def Rt_sum(x, pair):
        R, _ = lines.at(x)
        t = mech.state(mode.profile.state(x @ s_t)[0]).t
        return np.einsum("...ij,...j->...i", R, t[..., pair[0], :] + t[..., pair[1], :])

    def ddir(f, e):
        return (-f(x + 2 * h * e) + 8 * f(x + h * e) - 8 * f(x - h * e) + f(x - 2 * h * e)) / (12 * h)

    R, _ = lines.at(x)
    _, omega, xi = aux.at(x @ s_t)
    st = mech.state(mode.profile.state(x @ s_t)[0])
    U0 = mode.coeffs.U0
    for e, vec, dvec, pair in ((U0[:, 0], st.u, st.du, (0, 2)), (U0[:, 1], st.v, st.dv, (1, 3))):
        rhs = (np.einsum("...ij,...j->...i", R, np.cross(omega, vec) + xi[:, None] * dvec)
               - 0.5 * ddir(lambda y: Rt_sum(y, pair), e))
        lhs = ddir(d_of, e)
        assert np.max(np.abs(lhs - rhs)) < 1e-7 * max(1.0, np.max(np.abs(rhs)))


def test_local_frame_residuals(mode):
    aux = Auxiliary1D(mode)
    lo, hi = mode.params["s_range"]
    e_u, e_v = aux.residuals(np.linspace(lo, hi, 9)[1:-1])
    assert e_u < 1e-9 and e_v < 1e-9


def test_gauge_is_free(paper_eggbox):
    """Adding lam(s) w to omega (the kernel of the algebraic 3 x 4 system) changes omega and
    delta at O(1) but keeps the gaps O(l^3) and the strains O(l^2)."""
    mode = compute_mode(paper_eggbox, "bend", n=(21, 21))
    base, gauged = Auxiliary1D(mode), Auxiliary1D(mode, gauge=lambda s: 0.4 + 0.3 * s)
    s = np.linspace(-1, 1, 5)
    assert np.max(np.abs(base.at(s)[1] - gauged.at(s)[1])) > 1e-2
    assert np.max(np.abs(base.at(s)[0] - gauged.at(s)[0])) > 1e-3
    levels = [2.0**-k for k in (4, 5, 6)]
    rows = [recover(mode, ell, auxiliary=gauged) for ell in levels]
    assert 2.8 < fitted_order(levels, [r["max_gap"] for r in rows]) < 3.2
    assert 1.8 < fitted_order(levels, [r["max_strain"] for r in rows]) < 2.2


def test_singular_system_is_a_clear_error():
    """w.w' = 0 (c(theta) = 0): the algebraic system loses rank; the error says so."""
    w = np.array([[1.0, 0, 0]])
    k = {"w": w, "dw": np.array([[0.0, 1, 0]]), "omega_u0": np.zeros((1, 3)), "omega_v0": np.zeros((1, 3)),
         "h_u": np.zeros((1, 3)), "h_v": np.zeros((1, 3)), "lam": np.zeros(1)}
    with pytest.raises(AuxiliarySolveError, match="c\\(theta\\)"):
        algebraic(k, 0.0, 1.0, np.zeros((1, 3)))


def _naive_gaps(mode, ell):
    pattern, origin = pattern_in_domain(mode, ell)
    fields, xbar = cell_fields(mode, pattern, origin, ansatz="naive")
    pts = cellwise_points(pattern, NumericMechanism(mode.design), fields)
    return gaps(pattern, pts), xbar


def test_lemma_cell2_leading_gap_naive(paper_miura):
    """eq:gGapsIdent with omega = xi = d = 0: g31 = l^2/2 d_u0[R_eff (t1 + t3)] + O(l^3) and
    g42 = l^2/2 d_v0[R_eff (t2 + t4)] + O(l^3), the derivatives by central differences;
    the relative error of g/l^2 must fall like l (ratio ~ 1/2 per halving)."""
    mode = compute_mode(paper_miura, "bend", n=(21, 21))
    lines, mech = LineFields(mode), NumericMechanism(mode.design)
    s_t = np.asarray(mode.params["direction"])
    U0 = mode.coeffs.U0

    def Rt(x, pair):
        R, _ = lines.at(x)
        t = mech.state(mode.profile.state(x @ s_t)[0]).t
        return np.einsum("...ij,...j->...i", R, t[..., pair[0], :] + t[..., pair[1], :])

    errors = []
    for ell in (2.0**-5, 2.0**-6):
        g, xbar = _naive_gaps(mode, ell)
        h = 1e-4
        err = []
        for key, e, pair, sl in (("g31", U0[:, 0], (0, 2), np.s_[:-1, :]), ("g42", U0[:, 1], (1, 3), np.s_[:, :-1])):
            x = xbar[sl]
            lead = 0.25 / h * (Rt(x + h * e, pair) - Rt(x - h * e, pair))
            err.append(np.max(np.abs(g[key] / ell**2 - lead)) / np.max(np.abs(lead)))
        errors.append(max(err))
    assert errors[0] < 0.1 and 0.35 < errors[1] / errors[0] < 0.65


def test_lemma_cell1_gap_differences_are_third_order(paper_eggbox):
    """Lemma LemmaCell1: g65 - g31, g78 - g31, g85 - g42, g76 - g42 are O(l^3) even for the
    naive ansatz (they follow from Prop. LocalBendProp, not from the auxiliary fields)."""
    mode = compute_mode(paper_eggbox, "bend", n=(21, 21))
    levels = [2.0**-k for k in (4, 5, 6)]
    diffs = []
    for ell in levels:
        g, _ = _naive_gaps(mode, ell)
        diffs.append(max(np.max(np.abs(g[a] - g[b])) for a, b in
                         (("g65", "g31"), ("g78", "g31"), ("g85", "g42"), ("g76", "g42"))))
    assert 2.8 < fitted_order(levels, diffs) < 3.2


def test_non_finite_auxiliary_fields_are_named(paper_eggbox):
    """An auxiliary solver that returns non-finite values is stopped before the construction,
    with the field named (not a NaN energy)."""
    from origami_sym.errors import BarHingeError

    mode = compute_mode(paper_eggbox, "bend", n=(21, 21))

    class Broken:
        def fields_at(self, x):
            shape = np.asarray(x).shape[:-1]
            return np.zeros(shape + (3,)), np.full(shape + (3,), np.nan), np.zeros(shape)

    with pytest.raises(BarHingeError, match="field omega has non-finite values"):
        recover(mode, 2.0**-3, auxiliary=Broken())
