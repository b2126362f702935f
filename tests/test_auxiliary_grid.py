"""The 2D auxiliary-field solver (origami_sym.recovery.auxiliary_grid) for eq:dSolve in the
local frame d = R_eff delta (Lemma LemmaCell3, eq:gGapsIdent, Appendix B sec:ExistencePDE).

Tolerances. The solution is a polynomial of degree (n1 - 1, n2 - 1); the discrete equations hold
at the nodes to ~1e-14 (dense SVD least squares). Off the grid the continuous equations hold up
to the spectral truncation error: the smaller of the coefficient fields' own Chebyshev tail and
~exp(-alpha . n) from the gauge (the minimal exp(alpha . k)-weighted-norm solution has Chebyshev
coefficients ~exp(-alpha . k); alpha ~ 0.6-0.9 here). Measured for the manufactured data:
4e-6, 3e-8, 6e-10 at n = (13, 12), (17, 16), (21, 20) (geometric), so at (21, 20) we assert 1e-8;
for the generic local_fields data 3e-7, 1.4e-9 at (13, 12), (17, 15): we assert 2e-8 at (17, 15).
Central differences of ``at`` with step 1e-4 add h^2/6 |f'''| + eps/h ~ 3e-9 (measured); we
assert 1e-7. For the soft modes the fields come from the computed 1D profile; their own Chebyshev
tails on the box fall ~30x per 4 points (1e-3 at n = 9, 1e-6 at n = 17), and so does the residual.
"""

import numpy as np
import pytest

from origami_sym.errors import OrigamiSymError
from origami_sym.recovery.auxiliary_grid import (
    AuxiliaryGrid,
    AuxiliarySolveError,
    coefficients_from_local,
    mode_box,
    mode_local_fields,
    solve,
)

U0_GENERIC = np.array([[1.3, 0.4], [0.1, 1.1]])  # non-orthogonal lattice vectors u0~, v0~ (columns)
CENTER = np.array([0.3, -0.2])
HALF = (1.5, 1.0)


class Trig:
    """Smooth vector field a + sum_m b_m sin(k_m . eta + phi_m) in lattice coordinates eta, with its
    exact eta-gradient (for manufacturing right-hand sides)."""

    def __init__(self, rng, dim, amp=0.3, mean=None, terms=2):
        self.a = np.zeros(dim) if mean is None else np.asarray(mean, dtype=float)
        self.b = amp * rng.normal(size=(terms, dim))
        self.k = rng.uniform(-1.2, 1.2, size=(terms, 2))
        self.phi = rng.uniform(0, 2 * np.pi, size=terms)

    def __call__(self, eta):
        arg = eta @ self.k.T + self.phi  # (..., terms)
        return self.a + np.sin(arg) @ self.b

    def grad(self, eta, i):
        arg = eta @ self.k.T + self.phi
        return (np.cos(arg) * self.k[:, i]) @ self.b


def eta_of(x):
    return np.linalg.solve(U0_GENERIC, (np.asarray(x) - CENTER).reshape(-1, 2).T).T.reshape(np.shape(x))


def manufactured(seed=0):
    """Coefficient fields, a known solution (delta*, omega*, xi*) and the right-hand side built
    from it: rhs_u = d_eta1 delta* + omega_u0 x delta* - omega* x u - xi* u' (likewise v)."""
    rng = np.random.default_rng(seed)
    F = {"omega_u0": Trig(rng, 3), "omega_v0": Trig(rng, 3),
         "u": Trig(rng, 3, mean=[1.2, 0.0, 0.1]), "v": Trig(rng, 3, mean=[0.2, 1.1, -0.1]),
         "du": Trig(rng, 3, mean=[0.3, 0.5, 0.2]), "dv": Trig(rng, 3, mean=[-0.4, 0.2, 0.3])}
    delta, omega, xi = Trig(rng, 3, amp=0.5), Trig(rng, 3, amp=0.5), Trig(rng, 1, amp=0.5)

    def coefficient_fields(x):
        eta = eta_of(x)
        c = {k: f(eta) for k, f in F.items()}
        d, om, x_ = delta(eta), omega(eta), xi(eta)
        for name, i, om0, a, da in (("rhs_u", 0, c["omega_u0"], c["u"], c["du"]),
                                    ("rhs_v", 1, c["omega_v0"], c["v"], c["dv"])):
            c[name] = delta.grad(eta, i) + np.cross(om0, d) - np.cross(om, a) - x_ * da
        return c

    return coefficient_fields, (delta, omega, xi)


def continuous_residual_fd(grid, coefficient_fields, x, step=1e-4):
    """Residual of the continuous equations with d/d eta_i by central differences of ``at``."""
    delta, omega, xi = grid.at(x)
    c = coefficient_fields(x)
    out = []
    for i, (om0, a, da, rhs) in enumerate(((c["omega_u0"], c["u"], c["du"], c["rhs_u"]),
                                           (c["omega_v0"], c["v"], c["dv"], c["rhs_v"]))):
        e = step * grid.U0[:, i]
        d_eta = (grid.at(x + e)[0] - grid.at(x - e)[0]) / (2 * step)
        out.append(d_eta + np.cross(om0, delta) - np.cross(omega, a) - xi[..., None] * da - rhs)
    return np.max(np.abs(out))


def random_points(grid, m, frac=0.95, seed=1):
    eta = frac * np.random.default_rng(seed).uniform(-1, 1, (m, 2)) * grid.h
    return grid.center + eta @ grid.U0.T


# -- 1. manufactured solutions -----------------------------------------------------------------
@pytest.fixture(scope="module")
def manufactured_grid():
    coefficient_fields, exact = manufactured()
    grid = AuxiliaryGrid.from_coefficients(coefficient_fields, U0_GENERIC, CENTER, HALF, n=(21, 20))
    return grid, coefficient_fields, exact


def test_manufactured_rhs_is_consistent(manufactured_grid):
    """Sanity check of the manufactured system itself: the known solution has zero residual."""
    grid, coefficient_fields, (delta, omega, xi) = manufactured_grid
    x = random_points(grid, 50)
    eta = eta_of(x)
    c = coefficient_fields(x)
    r = delta.grad(eta, 0) + np.cross(c["omega_u0"], delta(eta)) - np.cross(omega(eta), c["u"]) \
        - xi(eta) * c["du"] - c["rhs_u"]
    assert np.abs(r).max() < 1e-14


def test_manufactured_offgrid_residual_spectral(manufactured_grid):
    grid, coefficient_fields, _ = manufactured_grid
    assert grid.residual < 1e-12
    assert grid.residual_offgrid < 1e-8
    x = random_points(grid, 200)
    r_u, r_v = grid.continuous_residual(x)
    assert max(np.abs(r_u).max(), np.abs(r_v).max()) < 1e-8


def test_manufactured_offgrid_residual_finite_differences(manufactured_grid):
    """Derivatives by a different method: central differences of the barycentric interpolant."""
    grid, coefficient_fields, _ = manufactured_grid
    x = random_points(grid, 100, frac=0.9, seed=2)
    assert continuous_residual_fd(grid, coefficient_fields, x) < 1e-7


def test_barycentric_matches_chebyshev_series(manufactured_grid):
    grid, _, _ = manufactured_grid
    from numpy.polynomial import chebyshev as C

    x = random_points(grid, 30, seed=3)
    z = eta_of(x) / grid.h
    delta, omega, xi = grid.at(x)
    series = np.stack([C.chebval2d(z[:, 0], z[:, 1], grid.coef[..., m]) for m in range(7)], -1)
    assert np.allclose(np.concatenate([delta, omega, xi[:, None]], -1), series, atol=1e-13, rtol=0)
    assert np.allclose(grid.at(grid.nodes)[2], grid.values[..., 6], atol=1e-15, rtol=0)


def test_gauge_center_pinned_even_and_odd(manufactured_grid):
    """delta(center) = 0 (d(center) = 0), also when the centre is not a node (n2 = 20 even)."""
    grid, _, (delta, _, _) = manufactured_grid
    assert np.abs(delta(np.zeros(2))).max() > 0.05  # the manufactured delta* is not pinned: non-unique
    assert np.abs(grid.at(CENTER)[0]).max() < 1e-13
    d, om, xi = grid.at(CENTER)
    assert d.shape == (3,) and om.shape == (3,) and xi.shape == ()


def test_local_fields_interface_generic():
    """The documented local_fields interface with arbitrary smooth crease-vector fields t_i(x)
    (rhs from eq:dSolve in the local frame), checked against a direct evaluation of the local-frame
    equations from t, dt."""
    rng = np.random.default_rng(7)
    T = [Trig(rng, 3, amp=0.2, mean=m) for m in ([1, 0, 0.2], [0, 1, 0.3], [-1, 0, 0.2], [0, -1, 0.3])]
    dT = [Trig(rng, 3, amp=0.2, mean=m) for m in ([0, 0.5, 0.3], [-0.5, 0, 0.2], [0, -0.5, 0.3], [0.5, 0, 0.2])]
    om_u, om_v, th_u, th_v = Trig(rng, 3), Trig(rng, 3), Trig(rng, 1), Trig(rng, 1)

    def local_fields(x):
        eta = eta_of(x)
        return {"theta_u": th_u(eta)[..., 0], "theta_v": th_v(eta)[..., 0], "omega_u0": om_u(eta),
                "omega_v0": om_v(eta), "t": np.stack([f(eta) for f in T], -2),
                "dt": np.stack([f(eta) for f in dT], -2)}

    grid = AuxiliaryGrid(local_fields, U0_GENERIC, CENTER, HALF, n=(17, 15))
    x = random_points(grid, 100, seed=4)
    f = local_fields(x)
    delta, omega, xi = grid.at(x)
    (d1, _, _), (d2, _, _) = grid.derivatives(x)
    t, dt, x_ = f["t"], f["dt"], xi[:, None]
    r_u = d1 + np.cross(f["omega_u0"], delta) - np.cross(omega, t[:, 0] - t[:, 2]) - x_ * (dt[:, 0] - dt[:, 2]) \
        + 0.5 * (np.cross(f["omega_u0"], t[:, 0] + t[:, 2]) + f["theta_u"][:, None] * (dt[:, 0] + dt[:, 2]))
    r_v = d2 + np.cross(f["omega_v0"], delta) - np.cross(omega, t[:, 1] - t[:, 3]) - x_ * (dt[:, 1] - dt[:, 3]) \
        + 0.5 * (np.cross(f["omega_v0"], t[:, 1] + t[:, 3]) + f["theta_v"][:, None] * (dt[:, 1] + dt[:, 3]))
    assert max(np.abs(r_u).max(), np.abs(r_v).max()) < 2e-8
    assert np.abs(grid.at(CENTER)[0]).max() < 1e-13


def test_decay_alpha_reads_the_chebyshev_rate():
    """Data with Chebyshev coefficients rho1^-k1 rho2^-k2 have rates log(rho_i); alpha = half of it."""
    from numpy.polynomial import chebyshev as C

    from origami_sym.recovery.auxiliary_grid import chebyshev_points, decay_alpha

    n = 17
    k = np.arange(n)  # degree < n: no aliasing, the nodal data determine exactly these coefficients
    z = chebyshev_points(n)
    f = np.outer(C.chebval(z, 3.0 ** -k), C.chebval(z, 1.5 ** -k))  # rho = 3 (eta1), 1.5 (eta2)
    alpha = decay_alpha({"rhs_u": np.repeat(f[..., None], 3, -1)})
    assert np.allclose(alpha, 0.5 * np.log([3.0, 1.5]), rtol=1e-6)
    # constant data: resolved to the floor 1e-13 at once, rate -log(1e-13)/(n - 1), alpha half of it
    alpha = decay_alpha({"rhs_u": np.ones((n, n, 3))})
    assert np.allclose(alpha, 0.5 * 13 * np.log(10) / (n - 1))


def test_custom_weight_sobolev_alternative():
    """The documented alternative gauge (Sobolev weights (1 + |k|^2)^2) through ``weight``: a valid
    solution, but only algebraically convergent (measured off-grid 3.6e-6 at (13, 12))."""
    coefficient_fields, _ = manufactured()
    grid = AuxiliaryGrid.from_coefficients(coefficient_fields, U0_GENERIC, CENTER, HALF, n=(13, 12),
                                           weight=lambda k1, k2: (1.0 + k1 ** 2 + k2 ** 2) ** 2)
    assert grid.alpha is None and grid.residual < 1e-12 and grid.residual_offgrid < 1e-4
    assert np.abs(grid.at(CENTER)[0]).max() < 1e-13
    with pytest.raises(AuxiliarySolveError, match="positive weights"):
        AuxiliaryGrid.from_coefficients(coefficient_fields, U0_GENERIC, CENTER, HALF, n=(5, 5),
                                        weight=lambda k1, k2: 0 * k1)


# -- 2. real soft modes ------------------------------------------------------------------------
@pytest.fixture(scope="module", params=["miura", "eggbox"])
def bend_mode(request):
    from origami_sym.designs import eggbox, miura
    from origami_sym.surface.presets import compute_mode

    return compute_mode({"miura": miura, "eggbox": eggbox}[request.param](), "bend", n=(21, 21))


def test_soft_mode_residual_and_spectral_convergence(bend_mode):
    res, grids = [], {}
    for n in (9, 13, 17):
        g = AuxiliaryGrid.from_mode(bend_mode, n=(n, n))
        x = random_points(g, 200, seed=5)
        r_u, r_v = g.continuous_residual(x)
        res.append(max(np.abs(r_u).max(), np.abs(r_v).max()))
        assert g.residual < 1e-12
        assert np.abs(g.at(g.center)[0]).max() < 1e-14
        grids[n] = g
    # measured: Miura 1.7e-4, 4.7e-6, 1.4e-7; Eggbox 1.3e-5, 5.5e-7, 1.7e-8
    assert res[1] < res[0] / 10 and res[2] < res[1] / 10, res
    assert res[2] < 1e-6, res
    assert grids[17].residual_offgrid < 1e-6
    # the gauge does not depend on n (alpha from a fixed probe grid) and has a limit: the solution
    # itself converges (measured max change 9 -> 13 -> 17: Miura 3e-3, 1e-4; Eggbox 1e-3, 6e-5)
    assert grids[9].alpha == grids[13].alpha == grids[17].alpha
    x = random_points(grids[17], 100, seed=6)
    change = [max(np.abs(a - b).max() for a, b in zip(grids[m].at(x), grids[m + 4].at(x))) for m in (9, 13)]
    assert change[1] < 1e-3 and change[1] < change[0] / 5, change


def test_soft_mode_global_frame_eq_dSolve(bend_mode):
    """The local-frame reduction, checked in the global frame: d = R_eff delta satisfies eq:dSolve
    with R_eff from the mode's Pfaff system (LineFields), all derivatives by central differences."""
    from origami_sym.surface.fields1d import LineFields

    grid = AuxiliaryGrid.from_mode(bend_mode, n=(17, 17))
    lf, local = LineFields(bend_mode), mode_local_fields(bend_mode)
    x = random_points(grid, 40, frac=0.9, seed=8)
    h = 1e-4
    R = lf.at(x)[0]
    delta, omega, xi = grid.at(x)
    c = coefficients_from_local(local(x))

    def d_at(p):
        return np.einsum("...ij,...j->...i", lf.at(p)[0], grid.at(p)[0])

    def R_tsum(p, i, j):
        f = local(p)
        return np.einsum("...ij,...j->...i", lf.at(p)[0], f["t"][:, i] + f["t"][:, j])

    for k, (a, da, i, j) in enumerate(((c["u"], c["du"], 0, 2), (c["v"], c["dv"], 1, 3))):
        e = h * grid.U0[:, k]
        lhs = (d_at(x + e) - d_at(x - e)) / (2 * h)
        rhs = np.einsum("...ij,...j->...i", R, np.cross(omega, a) + xi[:, None] * da) \
            - 0.5 * (R_tsum(x + e, i, j) - R_tsum(x - e, i, j)) / (2 * h)
        assert np.abs(lhs - rhs).max() < 1e-6  # measured 1.3e-7 (Miura), 1.6e-8 (Eggbox)


# -- 3. bad input --------------------------------------------------------------------------------
def _mode_free_local(nan_at=None, bad_shape=False):
    def local_fields(x):
        s = x.shape[:-1]
        t = np.broadcast_to(np.array([[1, 0, 0.2], [0, 1, 0.3], [-1, 0, 0.2], [0, -1, 0.3]]), s + (4, 3)).copy()
        dt = np.broadcast_to(np.array([[0, 0.5, 0.3], [-0.5, 0, 0.2], [0, -0.5, 0.3], [0.5, 0, 0.2]]), s + (4, 3))
        om = np.broadcast_to(np.array([0.1, -0.2, 0.05]), s + (3,)).copy()
        if nan_at is not None:
            om[np.linalg.norm(x - nan_at, axis=-1) < 0.5] = np.nan
        if bad_shape:
            t = t[..., :3, :]
        return {"theta_u": np.full(s, 0.1), "theta_v": np.zeros(s), "omega_u0": om, "omega_v0": om,
                "t": t, "dt": dt}

    return local_fields


def test_constant_fields_ok():
    grid = AuxiliaryGrid(_mode_free_local(), U0_GENERIC, CENTER, HALF, n=(9, 9))
    assert grid.residual < 1e-13 and grid.residual_offgrid < 1e-12


def test_non_finite_fields_raise():
    with pytest.raises(AuxiliarySolveError, match="non-finite") as err:
        AuxiliaryGrid(_mode_free_local(nan_at=CENTER), U0_GENERIC, CENTER, HALF, n=(9, 9))
    assert isinstance(err.value, OrigamiSymError) and isinstance(err.value, ValueError)
    with pytest.raises(AuxiliarySolveError, match="half_extent must be two finite"):
        AuxiliaryGrid(_mode_free_local(), U0_GENERIC, CENTER, (np.inf, 1.0), n=(9, 9))


def test_wrong_shapes_raise():
    with pytest.raises(AuxiliarySolveError, match="'t' has shape"):
        AuxiliaryGrid(_mode_free_local(bad_shape=True), U0_GENERIC, CENTER, HALF, n=(9, 9))
    with pytest.raises(AuxiliarySolveError, match="U0 is singular"):
        AuxiliaryGrid(_mode_free_local(), np.array([[1.0, 2.0], [0.5, 1.0]]), CENTER, HALF, n=(9, 9))
    with pytest.raises(AuxiliarySolveError, match="lacks"):
        AuxiliaryGrid(lambda x: {"t": 0}, U0_GENERIC, CENTER, HALF, n=(9, 9))
    grid = AuxiliaryGrid(_mode_free_local(), U0_GENERIC, CENTER, HALF, n=(9, 9))
    with pytest.raises(AuxiliarySolveError, match="outside the lattice box"):
        grid.at(CENTER + 2 * U0_GENERIC[:, 0])
    with pytest.raises(AuxiliarySolveError, match=r"shape \(\.\.\., 2\)"):
        grid.at(np.zeros(3))


def test_inconsistent_system_raises():
    """Degenerate coefficients u = v = u' = v' = 0, omega_u0 = omega_v0 = 0: eq:dSolve becomes the
    gradient system d_1 delta = g_u, d_2 delta = g_v, solvable iff d_2 g_u = d_1 g_v. With
    g_u = (eta2, 0, 0), g_v = 0 it is not (d_2 g_u = 1): the least-squares residual is O(1)."""
    def coefficient_fields(x):
        eta = eta_of(x)
        z = np.zeros(eta.shape[:-1] + (3,))
        g_u = z.copy()
        g_u[..., 0] = eta[..., 1]
        return {"omega_u0": z, "omega_v0": z, "u": z, "du": z, "v": z, "dv": z, "rhs_u": g_u, "rhs_v": z}

    with pytest.raises(AuxiliarySolveError, match="no solution") as err:
        AuxiliaryGrid.from_coefficients(coefficient_fields, U0_GENERIC, CENTER, HALF, n=(9, 9))
    assert isinstance(err.value, OrigamiSymError) and isinstance(err.value, ValueError)


def test_low_level_solve_shapes():
    n = (5, 6)
    z = np.zeros(n + (3,))
    c = {k: z for k in ("omega_u0", "omega_v0", "u", "du", "v", "dv", "rhs_u", "rhs_v")}
    sol = solve(c, (1.0, 1.0), n)
    assert sol.values.shape == n + (7,) and np.all(sol.values == 0) and sol.residual == 0
    with pytest.raises(AuxiliarySolveError, match="'u' has shape"):
        solve(dict(c, u=np.zeros((5, 5, 3))), (1.0, 1.0), n)
    with pytest.raises(AuxiliarySolveError, match="missing"):
        solve({"u": z}, (1.0, 1.0), n)


def test_mode_box_parallelogram(bend_mode):
    U0, center, h = mode_box(bend_mode)
    assert np.allclose(h, (2.0, 2.0)) and np.allclose(center, bend_mode.domain.center)


@pytest.mark.parametrize("name", ["miura", "eggbox"])
def test_grid_auxiliary_fields_give_the_corrected_orders(name, paper_miura, paper_eggbox):
    """The construction of Sec. 4.2 with omega, xi, d = R_eff delta from the 2D grid solver (a
    different gauge than the 1D ODE of recovery.auxiliary): gaps O(l^3) before averaging and
    strains O(l^2), as with the 1D solution."""
    from origami_sym.recovery.sequence import fitted_order, recover
    from origami_sym.surface.presets import compute_mode

    mode = compute_mode({"miura": paper_miura, "eggbox": paper_eggbox}[name], "bend", n=(21, 21))
    grid = AuxiliaryGrid.from_mode(mode, n=(17, 17))
    levels = [2.0**-k for k in range(3, 7)]
    rows = [recover(mode, ell, auxiliary=grid) for ell in levels]
    assert 1.85 < fitted_order(levels, [r["max_strain"] for r in rows]) < 2.15
    assert 2.75 < fitted_order(levels, [r["max_gap"] for r in rows]) < 3.15
