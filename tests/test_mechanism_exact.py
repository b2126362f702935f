"""The exact mechanism of Appendix A: identities proved in the quadratic tower (no floats),
the paper's closed forms (eq:ExamplesBravParam), the branch of Lemma A.1 and the interval.

Exact method throughout: canonical forms in Q(s)[r_1..r_n] with s = tan(theta/2), every
level a proved quadratic field extension, so `is_zero()` decides equality exactly.
"""

import mpmath
import pytest
import sympy as sp

from origami_sym.algebra.evaluate import TowerPoint
from origami_sym.algebra.numbers import to_tower
from origami_sym.identities import verify
from origami_sym.kinematics.exact import ExactMechanism, dot
from origami_sym.kinematics.interval import mechanism_interval


@pytest.fixture(autouse=True)
def fifty_digits():
    with mpmath.workdps(50):
        yield


ISSUE2_IDENTITIES = ["crease-lengths", "sector-angles", "lattice-angle", "planarity", "planar-derivatives",
                     "tangent-orthogonality", "gamma-prime", "signs-lemma-u", "signs-lemma-v", "shape-tensor"]


def value(mech, elem, theta, dps=50):
    with mpmath.workdps(dps):
        s = mpmath.tan(mpmath.mpf(theta) / 2)
        return TowerPoint(mech.tower, s)(elem)


def shifted_cos(mech, phi):
    """cos(theta + phi) as a tower element."""
    T = mech.tower
    return T.cos_theta() * to_tower(sp.cos(phi), T) - T.sin_theta() * to_tower(sp.sin(phi), T)


def test_issue2_identities_exact(any_design):
    results = verify(any_design, tier="exact", keys=ISSUE2_IDENTITIES)
    assert [r.key for r in results] == ISSUE2_IDENTITIES
    for r in results:
        assert r.status == "proved", (r.key, r.detail)
        assert "quadratic tower" in r.method


def test_right_handed_on_interval(any_design):
    # e3.(u x v) = A is the *positive* root (exact identity above); here: A^2 > 0 inside
    m = ExactMechanism(any_design)
    I = mechanism_interval(any_design)
    for k in range(1, 20):
        theta = I.theta_minus + (I.theta_plus - I.theta_minus) * k / 20
        assert value(m, m.A, theta) > 0


def test_miura_lattice_lengths_exact(paper_miura):
    """eq:ExamplesBravParam: |u|^2 = 3 cos^2((theta + pi/6)/2), |v|^2 = 8/(5 - 3 cos(theta + pi/6))."""
    m = ExactMechanism(paper_miura)
    c = shifted_cos(m, sp.pi / 6)
    assert (m.u_sq - (3 * (1 + c) / 2)).is_zero()
    assert (m.v_sq - 8 / (5 - 3 * c)).is_zero()
    # and |u| itself is the positive root: compare values
    assert abs(value(m, m.norm_u, mpmath.mpf("0.3")) - mpmath.sqrt(3) * mpmath.cos((mpmath.mpf("0.3") + mpmath.pi / 6) / 2)) \
        < mpmath.mpf(10) ** -45


def test_miura_orthogonal_lattice(paper_miura):
    m = ExactMechanism(paper_miura)
    assert dot(m.u, m.v).is_zero() and m.u[1].is_zero() and m.v[0].is_zero()


def test_miura_interval_exact(paper_miura):
    I = mechanism_interval(paper_miura)
    assert I.minus.exact == -sp.pi / 6 and I.plus.exact == 5 * sp.pi / 6
    assert abs(I.theta_minus + mpmath.pi / 6) < mpmath.mpf(10) ** -45
    assert abs(I.theta_plus - 5 * mpmath.pi / 6) < mpmath.mpf(10) ** -45
    # flat state and fully folded state: every V_ijk vanishes there
    assert len(I.minus.vanishing) == 5 and len(I.plus.vanishing) == 5


def test_eggbox_reference_and_curve(paper_eggbox):
    """|u| = |v| = sqrt(2) at the reference; the mechanism traces (4 - |u|^2)(4 - |v|^2) = 4,
    the curve of eq:ExamplesBravParam (lambda_u = 2 sin((theta_p + beta)/2), lambda_v =
    2 sin((beta - theta_p)/2), cos(beta) = 1 - cos(theta_p) <=> cos(a13/2) cos(a24/2) = 1/2)."""
    m = ExactMechanism(paper_eggbox)
    assert ((4 - m.u_sq) * (4 - m.v_sq) - 4).is_zero()
    assert abs(value(m, m.u_sq, 0) - 2) < mpmath.mpf(10) ** -45
    assert abs(value(m, m.v_sq, 0) - 2) < mpmath.mpf(10) ** -45


def test_eggbox_curve_matches_paper_parametrization(paper_eggbox):
    # an independent check of the curve against the printed formulas, at 50 digits
    m = ExactMechanism(paper_eggbox)
    I = mechanism_interval(paper_eggbox)
    with mpmath.workdps(50):
        lam = lambda t: 2 * mpmath.sin((t + mpmath.acos(1 - mpmath.cos(t))) / 2)
        for k in range(1, 10):
            theta = I.theta_minus + (I.theta_plus - I.theta_minus) * k / 10
            nu_, nv = mpmath.sqrt(value(m, m.u_sq, theta)), mpmath.sqrt(value(m, m.v_sq, theta))
            theta_p = mpmath.asin(nu_ / 2) - mpmath.asin(nv / 2)  # docs/presets.md
            assert abs(lam(theta_p) - nu_) < mpmath.mpf(10) ** -40
            assert abs(lam(-theta_p) - nv) < mpmath.mpf(10) ** -40


def test_eggbox_interval_maps_to_paper_interval(paper_eggbox):
    I = mechanism_interval(paper_eggbox)
    assert I.plus.exact == sp.acos(sp.Rational(1, 3))
    assert I.minus.exact == -(sp.pi - sp.acos(sp.Rational(1, 3)))
    m = ExactMechanism(paper_eggbox)
    # at the ends the paper parameter reaches -pi/3 (|u| = 0, |v| = sqrt 3) and +pi/3
    with mpmath.workdps(50):
        for end, expected in ((I.theta_minus, -mpmath.pi / 3), (I.theta_plus, mpmath.pi / 3)):
            nu_, nv = (mpmath.sqrt(max(value(m, x, end), 0)) for x in (m.u_sq, m.v_sq))
            assert abs(mpmath.asin(nu_ / 2) - mpmath.asin(nv / 2) - expected) < mpmath.mpf(10) ** -20


def test_generic_design_is_not_orthogonal(generic):
    m = ExactMechanism(generic)
    assert not dot(m.u, m.v).is_zero()
    assert abs(value(m, dot(m.u, m.v), 0.1) - mpmath.mpf(2) / 3) < mpmath.mpf(10) ** -45


def test_branch_gamma_zero_at_reference(any_design):
    """The branch w = sign(c(0)) sqrt(Delta) gives gamma(0) = 0; the other root does not."""
    m = ExactMechanism(any_design)
    assert abs(value(m, m.sin_gamma, 0)) < mpmath.mpf(10) ** -45
    assert abs(value(m, m.cos_gamma, 0) - 1) < mpmath.mpf(10) ** -45
    b, c, d = m.gamma_coefficients
    with mpmath.workdps(50):
        bb, cc, dd = (value(m, x, 0) for x in (b, c, d))
        other = (bb * dd - cc * abs(cc)) / (bb**2 + cc**2) if cc > 0 else (bb * dd + cc * abs(cc)) / (bb**2 + cc**2)
        assert abs(other - 1) > mpmath.mpf("1e-6")  # the other branch has cos(gamma(0)) != 1


def test_branch_continuous_on_interval(any_design):
    """Delta > 0 strictly inside (theta-, theta+), so w = sign(c(0)) sqrt(Delta) is continuous:
    no real root of the norm of Delta lies strictly inside the interval."""
    from origami_sym.kinematics.interval import _real_roots

    m = ExactMechanism(any_design)
    I = mechanism_interval(any_design)
    with mpmath.workdps(60):
        s_lo, s_hi = mpmath.tan(I.theta_minus / 2), mpmath.tan(I.theta_plus / 2)
        inside = [r for r, _f in _real_roots(m.Delta.full_norm().num)
                  if s_lo + mpmath.mpf(10) ** -30 < r < s_hi - mpmath.mpf(10) ** -30]
        # roots of the norm inside belong to conjugate branches only: Delta itself is nonzero there
        assert all(abs(value(m, m.Delta, 2 * mpmath.atan(r))) > mpmath.mpf(10) ** -20 for r in inside)


def test_signs_preserved_on_interval(any_design):
    """Lemma 3.2 and eq:MVPreserve: u'.u, v'.v and the four V_ijk keep their signs on a dense
    grid reaching 1e-12 from both ends (50-digit evaluation of the exact forms)."""
    m = ExactMechanism(any_design)
    I = mechanism_interval(any_design)
    lo, hi = I.theta_minus, I.theta_plus
    grid = [lo + mpmath.mpf(10) ** -k for k in range(3, 13)] + [hi - mpmath.mpf(10) ** -k for k in range(3, 13)]
    grid += [lo + (hi - lo) * k / 50 for k in range(1, 50)]
    quantities = [m.u_dot_du, m.v_dot_dv] + [m.V(ijk) for ijk in ((1, 2, 3), (2, 3, 4), (3, 4, 1), (4, 1, 2))]
    for q in quantities:
        ref = mpmath.sign(value(m, q, 0))
        assert ref != 0
        assert all(mpmath.sign(value(m, q, th)) == ref for th in grid)


def test_interval_is_maximal(any_design):
    """Just outside each end some V_ijk has changed sign or the branch no longer exists."""
    m = ExactMechanism(any_design)
    I = mechanism_interval(any_design)
    refs = {ijk: mpmath.sign(value(m, m.V(ijk), 0)) for ijk in ((1, 2, 3), (2, 3, 4), (3, 4, 1), (4, 1, 2))}
    for outside in (I.theta_minus - mpmath.mpf("1e-8"), I.theta_plus + mpmath.mpf("1e-8")):
        with mpmath.workdps(50):
            if value(m, m.Delta, outside) < 0:
                continue  # gamma has no real solution: the mechanism ends
            assert any(mpmath.sign(value(m, m.V(ijk), outside)) != ref for ijk, ref in refs.items())
