"""The exact arithmetic layer: Q(s) rational functions and quadratic towers.

Expected values come from SymPy's own arithmetic on the exported expressions (an
independent implementation) or from known algebraic identities."""

import pickle

import mpmath
import pytest
import sympy as sp

from origami_sym.algebra.evaluate import TowerPoint
from origami_sym.algebra.numbers import to_tower
from origami_sym.algebra.ratfunc import RatFunc
from origami_sym.algebra.tower import S, Tower
from origami_sym.errors import InexactDesignError


def test_ratfunc_lowest_terms_and_derivative():
    import flint

    x = RatFunc(flint.fmpq_poly([-1, 0, 1]), flint.fmpq_poly([2, 2]))  # (s^2 - 1)/(2 s + 2) = (s - 1)/2
    assert x == RatFunc(flint.fmpq_poly([flint.fmpq(-1, 2), flint.fmpq(1, 2)]))
    y = RatFunc(flint.fmpq_poly([1, 3]), flint.fmpq_poly([2, 0, 5]))
    expected = sp.diff(y.to_sympy(S), S)
    assert sp.cancel(y.derivative().to_sympy(S) - expected) == 0


def test_ratfunc_pickles():
    import flint

    y = RatFunc(flint.fmpq_poly([1, flint.fmpq(3, 7)]), flint.fmpq_poly([2, 0, 5]))
    assert pickle.loads(pickle.dumps(y)) == y


def test_denesting_and_relations_between_constants():
    T = Tower()
    r2, r3 = to_tower(sp.sqrt(2), T), to_tower(sp.sqrt(3), T)
    assert (to_tower(sp.sqrt(6), T) - r2 * r3).is_zero()  # no new level for sqrt(6)
    z = to_tower(sp.sqrt(2 + sp.sqrt(3)), T)  # = (sqrt 6 + sqrt 2)/2
    assert len(T.levels) == 2
    assert (z * z - 2 - r3).is_zero()
    with mpmath.workdps(40):
        assert abs(TowerPoint(T, 0)(z)
                   - mpmath.sqrt(2 + mpmath.sqrt(3))) < mpmath.mpf(10) ** -35


def test_trig_of_rational_multiples_of_pi():
    T = Tower()
    c = to_tower(sp.cos(sp.pi / 5), T)
    assert (4 * c * c - 2 * c - 1).is_zero()  # cos(pi/5) is a root of 4x^2 - 2x - 1


def test_non_constructible_entry_refused():
    with pytest.raises(InexactDesignError, match="constructible"):
        to_tower(sp.cos(sp.pi / 7) ** 0 * sp.Integer(2) ** sp.Rational(1, 3), Tower())
    with pytest.raises(InexactDesignError, match="floating-point"):
        to_tower(sp.Float(0.5), Tower())


def test_theta_dependent_level_inverse_and_derivative():
    T = Tower()
    c, s_ = T.cos_theta(), T.sin_theta()
    D = 2 + c  # 2 + cos(theta) > 0, not a square in Q(s)
    r = T.sqrt(D, "r", "theta")
    assert len(T.levels) == 1 and (r * r - D).is_zero()
    x = (1 + r) / (3 - r * s_)
    assert (x * x.inverse() - 1).is_zero()
    theta = sp.Symbol("theta")
    expr = x.to_sympy().subs(S, sp.tan(theta / 2))
    with mpmath.workdps(40):
        for th in ("0.3", "-1.1"):
            s = mpmath.tan(mpmath.mpf(th) / 2)
            point = TowerPoint(T, s)
            numeric = sp.N(sp.diff(expr, theta).subs(theta, sp.Float(th, 40)), 40)
            assert abs(point(x.d_dtheta()) - mpmath.mpf(str(numeric))) < mpmath.mpf(10) ** -30


def test_square_theta_radicand_uses_exact_root():
    T = Tower()
    c = T.cos_theta()
    D = (1 + c) * (1 + c)
    root = T.sqrt(D, "q", "theta", sign_at=lambda cand: 1)
    assert T.levels == [] and (root * root - D).is_zero()


def test_nonzero_canonical_form_means_false():
    T = Tower()
    r = to_tower(sp.sqrt(5), T)
    assert not (r * r - 4).is_zero()
    assert not (to_tower(sp.Rational(1, 3), T) - sp.Rational(1, 3) - r * 0 + r - r + 1).is_zero()
