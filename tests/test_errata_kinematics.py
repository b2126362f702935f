"""Pins for the errata in Sec. 2-3.1 and Appendix A (docs/paper-errata.md, kinematics part)."""

import mpmath
import sympy as sp

from origami_sym.algebra.evaluate import TowerPoint
from origami_sym.designs import eggbox, from_sector_angles, miura
from origami_sym.identities import verify
from origami_sym.kinematics.exact import ExactMechanism, cross, dot


def _value(m, elem, theta):
    with mpmath.workdps(50):
        s = mpmath.tan(mpmath.mpf(theta) / 2)
        return TowerPoint(m.tower, s)(elem)


def test_lemma_A1_partial_gamma_need_not_be_positive():
    """Printed (proof of Lemma A.1): d_gamma f_comp(0,0) = |t1r|^-1 (t1r x t2r).t3r > 0 "by the
    mountain-valley assumptions". Corrected: it is nonzero (eq:tangentsConstraints); its sign is
    the sign of V_123 and depends on the design. A valid design with V_123 < 0:"""
    d = from_sector_angles((sp.pi / 2, 2 * sp.pi / 5, 2 * sp.pi / 3, 3 * sp.pi / 5), (1, 2, 1, sp.Rational(3, 2)),
                           sp.pi / 5, branch=-1)
    assert float(sp.N(d.V_r((1, 2, 3)))) < 0
    m = ExactMechanism(d)
    # the implicit-function argument still works: gamma(0) = 0 on the branch, identities hold
    assert abs(_value(m, m.sin_gamma, 0)) < mpmath.mpf(10) ** -45
    assert all(r.status == "proved" for r in verify(d, keys=["gamma-prime", "crease-lengths", "sector-angles"]))


def test_signs_lemma_remark_is_about_v_prime_dot_v():
    """Printed remark after Lemma 3.2: 'the signs of u.u' and v'.v' need not agree' (v'.v' >= 0
    always). Corrected: u'.u and v'.v need not agree - Miura: same sign, Eggbox: opposite."""
    for design, same in ((miura(), True), (eggbox(), False)):
        m = ExactMechanism(design)
        prod = _value(m, m.u_dot_du * m.v_dot_dv, 0.1)
        assert (prod > 0) == same
        assert _value(m, dot(m.dv, m.dv), 0.1) > 0  # the printed quantity never changes sign


def test_lemma_A2_v0_neighbour_function():
    """Printed (Lemma A.2): f_v0(theta~, theta) := t3d(theta).t1r - t3d(theta).t1r (identically 0)
    and 'observe that f_v0(0,0) = 0' in the u0 case. Corrected: f_v0(theta~, theta) =
    t3d(theta~).t1r - t3d(theta).t1r, whose theta~-derivative |t4r|^-1 (t4r x t3d).t1r =
    -|t4r|^-1 V_341 never vanishes on the interval (that is what the lemma needs)."""
    for design in (miura(), eggbox()):
        m = ExactMechanism(design)
        t1, t4 = m.t_r[0], m.t_r[3]
        derivative = dot([x.d_dtheta() for x in m.t3d], t1)
        assert (derivative - m.norm_t4.inverse() * dot(cross(t4, m.t3d), t1)).is_zero()
        assert (derivative + m.norm_t4.inverse() * m.V((3, 4, 1))).is_zero()


def test_example_alpha_range():
    """Printed (Sec. 5.3): alpha in (0, pi/2), yet the examples use alpha = 2pi/3. The two
    readings agree: with our labels, miura(alpha) and miura(pi - alpha) are mirror images
    and both reproduce eq:ExamplesBravParam exactly, so only the stated range is off."""
    for alpha in (2 * sp.pi / 3, sp.pi / 3):
        m = ExactMechanism(miura(alpha=alpha))
        T = m.tower
        from origami_sym.algebra.numbers import to_tower

        c = T.cos_theta() * to_tower(sp.cos(sp.pi / 6), T) - T.sin_theta() * to_tower(sp.sin(sp.pi / 6), T)
        assert (m.u_sq - 3 * (1 + c) / 2).is_zero() and (m.v_sq - 8 / (5 - 3 * c)).is_zero()
