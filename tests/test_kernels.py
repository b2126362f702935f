"""Generated bar-and-hinge element kernels (origami_sym.barhinge.kernels_symbolic -> generated/).

Derivatives are checked against central finite differences of the mpmath twin at 40 digits
(step 1e-12: truncation ~1e-24, round-off ~1e-28, so the difference quotient is a
high-precision reference), and the float64 kernels against the twin. These are sampled
high-precision checks, not exact ones.
"""

import mpmath
import numpy as np
import pytest

from origami_sym.barhinge import kernels
from origami_sym.barhinge.energy import BarHingeModel, energies
from origami_sym.barhinge.pattern import mechanism_deformation, pattern_for
from origami_sym.equilibrium.assembly import System
from origami_sym.errors import BarHingeError
from origami_sym.kinematics.numeric import NumericMechanism

DPS = 40
H = mpmath.mpf("1e-12")
PANEL_HS = np.array([[2.0, 0.3, 0.1, 0.0], [0.3, 1.5, 0.0, 0.2], [0.1, 0.0, 1.0, 0.4], [0.0, 0.2, 0.4, 1.2]])
PANEL_HB = np.array([[1.3, 0.4], [0.4, 0.9]])


def _mod():
    return kernels.module()


def _panel_params(Y):
    inv = np.array([1 / 1.1, 1 / 0.9, 1 / 1.4, 1 / 1.3])
    iu = np.triu_indices(4)
    return list(inv) + [0.7, 1.9] + [PANEL_HS[i, j] for i, j in zip(*iu)] + [PANEL_HB[0, 0], PANEL_HB[0, 1], PANEL_HB[1, 1]]


def _fd_check(value_grad_hess_mp, y, n):
    """mp central differences of value (-> gradient) and gradient (-> Hessian) at y (n,)."""
    with mpmath.workdps(DPS):
        v, g, h = value_grad_hess_mp(np.array([mpmath.mpf(float(t)) for t in y], dtype=object))
        fd_g, fd_h = [], []
        for k in range(n):
            yp, ym = y.astype(object).copy(), y.astype(object).copy()
            yp[k] = mpmath.mpf(float(y[k])) + H
            ym[k] = mpmath.mpf(float(y[k])) - H
            vp, gp, _ = value_grad_hess_mp(yp)
            vm, gm, _ = value_grad_hess_mp(ym)
            fd_g.append((vp - vm) / (2 * H))
            fd_h.append([(a - b) / (2 * H) for a, b in zip(gp, gm)])
        g_err = max(abs(a - b) for a, b in zip(g, fd_g)) / max(1, max(abs(a) for a in g))
        iu = np.triu_indices(n)
        Hmp = np.array(h, dtype=object)
        h_err = max(abs(Hmp[t] - fd_h[i][j]) for t, (i, j) in enumerate(zip(*iu))) / max(1, max(abs(a) for a in h))
        return float(g_err), float(h_err), (v, g, h)


def _panel_mp(Y):
    P = _panel_params(None)
    E, Es, g, h = _mod().panel_mp(Y.reshape(1, 12), P, dps=DPS)
    return E[0], list(g[0]), list(h[0])


def _hinge_mp(Y):
    a, g, h = _mod().hinge_mp(Y.reshape(1, 15), dps=DPS)
    return a[0], list(g[0]), list(h[0])


def _random_panel(rng, bend):
    base = np.array([[0, 0, 0], [1.0, 0.1, 0], [0.2, 0.9, 0], [1.2, 1.0, 0]])
    Y = base + 0.15 * rng.normal(size=(4, 3))
    if not bend:
        Y[:, 2] = 0.0  # flat: psi_1 = psi_2 = 0
    return Y.reshape(-1)


@pytest.mark.parametrize("bend", [True, False], ids=["random", "flat"])
def test_panel_derivatives_against_mp_finite_differences(bend):
    rng = np.random.default_rng(3 if bend else 4)
    for _ in range(2):
        y = _random_panel(rng, bend)
        g_err, h_err, (E, g, h) = _fd_check(_panel_mp, y, 12)
        assert g_err < 1e-20 and h_err < 1e-20
        E64, Es64, g64, h64 = _mod().panel(y.reshape(1, 12), _panel_params(None))
        assert abs(E64[0] - float(E)) <= 1e-13 * abs(float(E))
        assert np.max(np.abs(g64[0] - np.array(g, dtype=float))) <= 1e-12 * np.max(np.abs(np.array(g, dtype=float)))
        assert np.max(np.abs(h64[0] - np.array(h, dtype=float))) <= 1e-11 * np.max(np.abs(np.array(h, dtype=float)))
        if not bend:
            assert np.max(np.abs(kernels.panel_corners_check(y.reshape(1, 4, 3)))) == 0.0


def _hinge_at(angle, rng):
    """A hinge o, e, p, q, s whose angle is ``angle`` (panel A in the plane z = 0, B rotated)."""
    o, e = np.zeros(3), np.array([1.0, 0.0, 0.0])
    p = np.array([0.3, 1.0, 0.0])
    # panel B = triangle (q, s, o) on the other side of the crease: rotate (x, -y) points about e1
    c, s_ = np.cos(angle), np.sin(angle)
    R = np.array([[1, 0, 0], [0, c, -s_], [0, s_, c]])
    q, s = R @ np.array([-0.2, -1.0, 0.0]), R @ np.array([0.9, -1.1, 0.0])
    Y = np.stack([o, e, p, q, s]) + 1e-3 * rng.normal(size=(5, 3)) * (abs(angle) < 3)
    return Y.reshape(-1)


@pytest.mark.parametrize("angle", [0.4, -1.9, np.pi - 1e-3, -(np.pi - 1e-3)], ids=["random", "obtuse", "near+pi", "near-pi"])
def test_hinge_derivatives_against_mp_finite_differences(angle):
    rng = np.random.default_rng(5)
    y = _hinge_at(angle, rng)
    a64 = kernels.hinge(y.reshape(1, 5, 3))[0][0]
    assert abs(abs(a64) - abs(angle)) < 1e-2 and np.sign(a64) == np.sign(angle)
    g_err, h_err, (a, g, h) = _fd_check(_hinge_mp, y, 15)
    assert g_err < 1e-18 and h_err < 1e-18
    _, g64, h64 = _mod().hinge(y.reshape(1, 15))
    gm, hm = np.array(g, dtype=float), np.array(h, dtype=float)
    # near +-pi the angle's derivatives are O(1) but formed from sines of O(1e-3): relative 1e-9
    assert np.max(np.abs(g64[0] - gm)) <= 1e-9 * np.max(np.abs(gm))
    assert np.max(np.abs(h64[0] - hm)) <= 1e-9 * np.max(np.abs(hm))


def test_hinge_angle_is_the_fold_angle_of_eq_getBetas():
    """beta and gamma from the hinge kernel equal energy.fold_angles on a mechanism state."""
    from origami_sym.barhinge.energy import fold_angles
    from origami_sym.designs.parse import parse_design

    design = parse_design("miura()")
    pattern = pattern_for(design, 0.25, 3, 3)
    y = mechanism_deformation(pattern, NumericMechanism(design).state(0.4))
    system = System(pattern, BarHingeModel())
    angle = kernels.hinge(y.reshape(-1, 3)[system.hinge_vertices])[0]
    beta, gamma = fold_angles(y)
    np.testing.assert_allclose(angle[:system.n_beta], beta.ravel(), rtol=0, atol=1e-13)
    np.testing.assert_allclose(angle[system.n_beta:], gamma.ravel(), rtol=0, atol=1e-13)


def test_angles_at_pi_are_refused():
    y = _hinge_at(np.pi - 1e-8, np.random.default_rng(0))
    with pytest.raises(BarHingeError, match="within 1e-06 of \\+-pi"):
        kernels.hinge(y.reshape(1, 5, 3))


def test_degenerate_panel_is_refused():
    Y = np.array([[[0, 0, 0], [1.0, 0, 0], [2.0, 0, 0], [3.0, 0, 0]]])  # collinear corners
    with pytest.raises(BarHingeError, match="degenerate panel 0"):
        kernels.panel(Y, np.ones((1, 4)), 1.0, 1.0, np.eye(4), np.eye(2))
    Y = np.array([[[0, 0, 0], [0.0, 0, 0], [0, 1.0, 0], [1.0, 1.0, 0]]])  # coincident corners
    with pytest.raises(BarHingeError, match="degenerate panel"):
        kernels.panel(Y, np.ones((1, 4)), 1.0, 1.0, np.eye(4), np.eye(2))


@pytest.fixture(params=["miura", "eggbox", "generic"])
def setup(request, paper_miura, paper_eggbox, generic):
    design = {"miura": paper_miura, "eggbox": paper_eggbox, "generic": generic}[request.param]
    return design, pattern_for(design, ell=0.25, M=4, N=3), NumericMechanism(design)


def test_kernel_energy_equals_energy_module(setup):
    design, pattern, mech = setup
    rng = np.random.default_rng(7)
    model = BarHingeModel(alpha_s=-2.5, alpha_f=0.5, bending_hessians=np.stack([PANEL_HB, np.eye(2), 2 * np.eye(2), PANEL_HB]))
    y = mechanism_deformation(pattern, mech.state(0.15)) + 0.003 * rng.normal(size=pattern.shape + (3,))
    ref = energies(pattern, y, model, arrays=False)
    system = System(pattern, model)
    (Es, Eb, Ef), _, _, _ = system.derivatives(y)
    for a, b in ((Es, ref["E_str"]), (Eb, ref["E_bend"]), (Ef, ref["E_fold"])):
        assert abs(a - b) <= 1e-12 * abs(b)
    assert np.allclose(system.energy(y), (ref["E_str"], ref["E_bend"], ref["E_fold"]), rtol=1e-12, atol=0)


def test_rigid_motion_has_zero_energy_and_gradient(setup):
    design, pattern, mech = setup
    x = pattern.reference()
    c, s = np.cos(0.7), np.sin(0.7)
    Q = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]) @ np.array([[1, 0, 0], [0, c, s], [0, -s, c]])
    y = x @ Q.T + np.array([0.3, -0.2, 0.5])
    system = System(pattern, BarHingeModel())
    E, g, Hm, scale = system.derivatives(y)
    assert max(E) <= 1e-25 * pattern.ell ** -3
    # the gradient vanishes to its own round-off scale (sum of |element contributions|)
    assert np.linalg.norm(g) <= 1e-13 * np.linalg.norm(scale) + 1e-12


def test_mechanism_state_has_no_stretching_or_bending_energy(setup):
    design, pattern, mech = setup
    y = mechanism_deformation(pattern, mech.state(0.3))
    system = System(pattern, BarHingeModel())
    (Es, Eb, Ef), g, _, scale = system.derivatives(y)
    assert Es <= 1e-26 * pattern.ell ** -3 and Eb <= 1e-24
    assert Ef > 1e-3  # the creases did fold
    # the Hessian along the mechanism: the stretching+bending part of the gradient is round-off
    system0 = System(pattern, BarHingeModel(alpha_f=50.0))  # fold energy scaled away (l^50)
    _, g0, _, scale0 = system0.derivatives(y)
    assert np.linalg.norm(g0) <= 1e-12 * np.linalg.norm(scale0) + 1e-10


def test_each_angle_convention_adds_the_boundary_creases(setup):
    """'each' = 'both' + the fold energy of the first vertex row's beta and first column's gamma."""
    from origami_sym.barhinge.energy import fold_angles

    design, pattern, mech = setup
    y = mechanism_deformation(pattern, mech.state(0.25))
    model = BarHingeModel()
    Eb = System(pattern, model).energy(y)[2]
    Ee = System(pattern, model, fold_convention="each").energy(y)[2]
    beta, gamma = fold_angles(y)
    beta0, gamma0 = fold_angles(pattern.reference())
    A = pattern.panel_areas()
    extra = 0.5 * (np.sum(A[0, 1:] * (beta - beta0)[0] ** 2) + np.sum(A[1:, 0] * (gamma - gamma0)[:, 0] ** 2))
    assert abs(Ee - Eb - extra * pattern.ell ** model.alpha_f) <= 1e-12 * Ee


def test_generated_kernels_are_up_to_date_and_deterministic():
    """generated/barhinge_kernels.py is byte-identical to a fresh generation under another hash seed."""
    import os
    import pathlib
    import subprocess
    import sys

    from origami_sym.barhinge import kernels_codegen

    root = pathlib.Path(__file__).resolve().parent.parent
    code = ("import sys, hashlib; from origami_sym.barhinge.kernels_codegen import generate_source; "
            "sys.stdout.write(hashlib.sha256(generate_source().encode()).hexdigest())")
    env = dict(os.environ, PYTHONHASHSEED="12345", PYTHONPATH=str(root))
    digest = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    import hashlib

    on_disk = (root / "generated" / kernels_codegen.FILENAME).read_bytes()
    assert digest == hashlib.sha256(on_disk).hexdigest()
    assert b"DO NOT EDIT" in on_disk.split(b"\n")[0] and b"input-hash: sha256:" in on_disk


def test_first_order_kernels_agree_with_the_second_order_ones(setup):
    """System.gradient (panel_grad / hinge_grad, their own CSE) = the gradient of System.derivatives."""
    design, pattern, mech = setup
    y = mechanism_deformation(pattern, mech.state(0.1)) + 0.002 * np.random.default_rng(9).normal(size=pattern.shape + (3,))
    system = System(pattern, BarHingeModel(alpha_f=0.5))
    E, g, _, scale = system.derivatives(y)
    E1, g1 = system.gradient(y)
    assert abs(E1 - sum(E)) <= 1e-13 * abs(E1)
    assert np.max(np.abs(g1 - g)) <= 1e-13 * np.max(scale)


def _mp_total_energy(pattern, model, y, fold_convention):
    """eq:TotalBarHingeEnergy at mpmath precision, written out from the paper's formulas (not the
    generated kernels): strains eq:PanelStrain, bending angles eq:getBendAngles /
    eq:getBendAngles2 and fold angles eq:getBetas / eq:getGammas in the stable atan2 form, the
    quadratic densities with weights A l^alpha."""
    x = pattern.reference()
    n1, n2 = pattern.shape
    ell = mpmath.mpf(pattern.ell)

    def sub(u, v):
        return [u[k] - v[k] for k in range(3)]

    def dot(u, v):
        return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]

    def cross(u, v):
        return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]

    def angle(d, n, m):
        return mpmath.atan2(dot(d, cross(n, m)) / mpmath.sqrt(dot(d, d)), dot(n, m))

    def quad(H, z):
        return sum(mpmath.mpf(float(H[i][j])) * z[i] * z[j] for i in range(len(z)) for j in range(len(z))) / 2

    def fold_angles(Y):
        beta, gamma = {}, {}
        for i in range(n1 - 1):
            for j in range(1, n2 - 1):
                o, e, p, q, s = Y[i][j], Y[i + 1][j], Y[i][j + 1], Y[i][j - 1], Y[i + 1][j - 1]
                beta[i, j] = angle(sub(e, o), cross(sub(e, o), sub(p, o)), cross(sub(s, q), sub(o, q)))
        for i in range(1, n1 - 1):
            for j in range(n2 - 1):
                o, e, p, q, s = Y[i][j], Y[i][j + 1], Y[i + 1][j], Y[i - 1][j], Y[i - 1][j + 1]
                gamma[i, j] = angle(sub(e, o), cross(sub(e, o), sub(p, o)), cross(sub(s, q), sub(o, q)))
        return beta, gamma

    X = [[[mpmath.mpf(float(v)) for v in x[i, j]] for j in range(n2)] for i in range(n1)]
    Y = [[[y[3 * (i * n2 + j) + k] for k in range(3)] for j in range(n2)] for i in range(n1)]
    areas, variants = pattern.panel_areas(), pattern.panel_variants()
    Hs, Hf = model.phi_str.H.tolist(), model.phi_fold.H.tolist()
    E = mpmath.mpf(0)
    for i in range(n1 - 1):
        for j in range(n2 - 1):
            A = mpmath.mpf(float(areas[i, j]))
            y00, y10, y01, y11 = Y[i][j], Y[i + 1][j], Y[i][j + 1], Y[i + 1][j + 1]
            x00, x10, x01, x11 = X[i][j], X[i + 1][j], X[i][j + 1], X[i + 1][j + 1]
            eps = []
            for (ya, yb), (xa, xb) in (((y00, y10), (x00, x10)), ((y00, y01), (x00, x01)),
                                       ((y00, y11), (x00, x11)), ((y10, y01), (x10, x01))):
                L = mpmath.sqrt(dot(sub(xb, xa), sub(xb, xa)))
                eps.append((mpmath.sqrt(dot(sub(yb, ya), sub(yb, ya))) - L) / L)
            a, b, c, d = sub(y10, y00), sub(y01, y00), sub(y11, y10), sub(y11, y01)
            psi = [angle(sub(y01, y10), cross(a, b), cross(d, c)), angle(sub(y11, y00), cross(a, c), cross(d, b))]
            E += A * ell ** model.alpha_s * quad(Hs, eps)
            E += A * ell ** model.alpha_b * quad(model.phi_bend.H[variants[i, j]].tolist(), psi)
    beta, gamma = fold_angles(Y)
    beta0, gamma0 = fold_angles(X)
    lo = 1 if fold_convention == "both" else 0
    for i in range(lo, n1 - 1):
        for j in range(lo, n2 - 1):
            z = [beta[i, j] - beta0[i, j] if (i, j) in beta else None, gamma[i, j] - gamma0[i, j] if (i, j) in gamma else None]
            if z == [None, None]:
                continue
            z = [mpmath.mpf(0) if v is None else v for v in z]
            E += mpmath.mpf(float(areas[i, j])) * ell ** model.alpha_f * quad(Hf, z)
    return E


@pytest.mark.parametrize("which", ["miura", "generic"])
def test_assembly_equals_mp_finite_differences_of_the_paper_energy(which, paper_miura, generic):
    """System.derivatives (chain-rule kernels, symmetric slot assembly, clamped dofs, the 'each'
    fold convention with a coupling Hf_12 != 0) against central differences at 40 digits of the
    total energy written out in mpmath from the paper's formulas, at a random state of a 3 x 3
    vertex pattern (generic: u0.v0 != 0). Reference steps: 1e-12 (gradient), 1e-10 (Hessian)."""
    from origami_sym.barhinge.energy import quadratic

    design = {"miura": paper_miura, "generic": generic}[which]
    pattern = pattern_for(design, ell=0.5, M=1, N=1)
    model = BarHingeModel(alpha_s=-2.5, alpha_f=0.5, phi_str=quadratic(PANEL_HS),
                          bending_hessians=np.stack([PANEL_HB, np.eye(2), 2 * np.eye(2), PANEL_HB]),
                          phi_fold=quadratic(np.array([[1.0, 0.35], [0.35, 1.7]])))
    rng = np.random.default_rng(11 if which == "miura" else 12)
    y = mechanism_deformation(pattern, NumericMechanism(design).state(0.2)) + 0.02 * rng.normal(size=pattern.shape + (3,))
    clamped = np.zeros(pattern.shape, bool)
    clamped[0, 0] = True
    system = System(pattern, model, clamped=clamped, fold_convention="each")
    (Es, Eb, Ef), g, Hm, _ = system.derivatives(y)
    with mpmath.workdps(DPS):
        y0 = [mpmath.mpf(float(v)) for v in y.reshape(-1)]

        def E(*steps):
            yy = list(y0)
            for k, h in steps:
                yy[k] += h
            return _mp_total_energy(pattern, model, yy, "each")

        E0 = E()
        assert abs(Es + Eb + Ef - float(E0)) <= 1e-13 * abs(float(E0))
        hg, hh = mpmath.mpf("1e-12"), mpmath.mpf("1e-10")
        fd_g = np.array([float((E((k, hg)) - E((k, -hg))) / (2 * hg)) for k in range(len(y0))])
        free = system.free
        fd_H = np.empty((len(free), len(free)))
        for a, i in enumerate(free):
            for b in range(a, len(free)):
                j = free[b]
                if i == j:
                    v = (E((i, 2 * hh)) - 2 * E0 + E((i, -2 * hh))) / (4 * hh**2)
                else:
                    v = (E((i, hh), (j, hh)) - E((i, hh), (j, -hh)) - E((i, -hh), (j, hh)) + E((i, -hh), (j, -hh))) / (4 * hh**2)
                fd_H[a, b] = fd_H[b, a] = float(v)
    assert np.max(np.abs(g - fd_g)) <= 1e-11 * np.max(np.abs(fd_g))
    H = Hm.toarray()
    assert np.array_equal(H, H.T)
    assert np.max(np.abs(H - fd_H)) <= 1e-10 * np.max(np.abs(fd_H))


@pytest.mark.parametrize("kernel", ["panel", "panel_grad", "hinge", "hinge_grad"])
def test_numba_element_loops_equal_the_numpy_kernels(kernel):
    """The compiled element loops (_loop_*, numba) print the same CSE lines as the chunked NumPy
    kernels (_k_*): equal outputs to round-off on random elements (numba is in the test extra)."""
    mod = _mod()
    assert mod.compiled(getattr(mod, f"_k_{kernel}")) is not None, "numba missing: pip install '.[fast]'"
    rng = np.random.default_rng(21)
    n = 3000  # more than one NumPy chunk
    if kernel.startswith("panel"):
        Y = np.stack([_random_panel(rng, True) for _ in range(n)])
        args = (Y, [np.full(n, v) if k < 6 else v for k, v in enumerate(_panel_params(None))])
    else:
        Y = np.stack([_hinge_at(a, rng) for a in rng.uniform(-2.5, 2.5, n)])
        args = (Y,) if kernel == "hinge_grad" else (Y, rng.uniform(0.5, 2, n), 0.3)
    fn = getattr(mod, kernel)
    for a, b in zip(fn(*args, backend="numpy"), fn(*args, backend="numba")):
        assert a.shape == b.shape
        assert np.max(np.abs(a - b)) <= 1e-14 * np.max(np.abs(a))


def test_compiled_scatter_equals_bincount_bit_for_bit():
    """assembly.scatter_add compiled by numba adds in np.bincount's order: identical sums, also
    for strided element arrays (the kernels' output columns)."""
    from origami_sym.equilibrium import assembly

    loop = kernels.jit(assembly._scatter_loop)
    assert loop is not None, "numba missing: pip install '.[fast]'"
    rng = np.random.default_rng(5)
    slots = rng.integers(0, 500, size=(2000, 78))
    values = rng.normal(size=(2000, 92))[:, 14:]  # strided, as the panel Hessian columns
    out = np.zeros(500)
    loop(slots, values, out)
    assert np.array_equal(out, np.bincount(slots.ravel(), np.ascontiguousarray(values).ravel(), 500))


def test_compiled_domain_checks_equal_the_numpy_checks(monkeypatch):
    """panel_corners_check / hinge_check by the numba loop (default) and by NumPy return the same
    angles to round-off; a bad element under numba still gets the NumPy error naming it."""
    rng = np.random.default_rng(8)
    Yp = np.stack([_random_panel(rng, True) for _ in range(500)]).reshape(-1, 4, 3)
    Yh = np.stack([_hinge_at(a, rng) for a in rng.uniform(-3.0, 3.0, 500)]).reshape(-1, 5, 3)
    assert kernels.jit(lambda x: x) is not None, "numba missing: pip install '.[fast]'"
    fast = kernels.panel_corners_check(Yp), kernels.hinge_check(Yh)
    with monkeypatch.context() as m:
        m.setattr(kernels, "_COMPILED_CHECK", [None])
        slow = kernels.panel_corners_check(Yp), kernels.hinge_check(Yh)
    for a, b in zip(fast, slow):
        assert a.shape == b.shape and np.max(np.abs(a - b)) <= 1e-14
    Yh[7] = _hinge_at(np.pi - 1e-8, rng).reshape(5, 3)
    with pytest.raises(BarHingeError, match="hinge 7 has angle"):
        kernels.hinge_check(Yh)
