"""The fast paths of the recovery pipeline against straightforward references.

* fields1d: evaluation once per distinct s (Lines) vs per-point closed forms computed
  independently (the Van Loan block exponential for exp(tau W) and its integral), on the
  lattice-aligned pattern grid (structured path) and on points whose s are all distinct
  (np.unique path);
* energy: the blocked, componentwise energies vs a per-panel loop (bending angles as arccos of
  the normals with the sign of d.(n x m), fold angles in the atan2 form), for several block sizes;
* construct / pattern: cellwise points (per-line tangents), assembly, gaps, their fused
  block-wise form ``build`` and the reference pattern vs per-cell / per-vertex loops.
"""

import numpy as np
import pytest
from scipy.linalg import expm

from origami_sym.barhinge import energy
from origami_sym.barhinge.energy import BarHingeModel, energies, quadratic
from origami_sym.barhinge.pattern import VARIANT, mechanism_deformation, pattern_for
from origami_sym.kinematics.numeric import NumericMechanism
from origami_sym.recovery import construct
from origami_sym.recovery.construct import CellFields, assemble, build, cellwise_points, gaps, max_abs_gap
from origami_sym.surface.fields1d import LineFields, Lines


@pytest.fixture(scope="module")
def mode():
    from origami_sym.designs import miura
    from origami_sym.surface.presets import compute_mode

    return compute_mode(miura(), "bend", n=(21, 21))


@pytest.fixture(scope="module")
def lines(mode):
    return LineFields(mode)


# -- Lines -------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind, axis, period", [("rows", 0, 1), ("rows2", 0, 2), ("cols", 1, 1), ("cols2", 1, 2),
                                                ("none", None, 1), ("1d", 1, 1)])
def test_lines_structure_and_spread(kind, axis, period):
    rng = np.random.default_rng(1)
    col, row = rng.random(7), rng.random(5)
    s = {"rows": np.broadcast_to(col, (5, 7)), "rows2": np.stack([col, col + 1] * 3)[:5],
         "cols": np.broadcast_to(row[:, None], (5, 7)), "cols2": np.stack([row, row + 1] * 4, 1)[:, :7],
         "none": rng.random((5, 7)), "1d": rng.random(9)}[kind]
    s = np.ascontiguousarray(s)
    L = Lines(s)
    assert (L.axis, L.period) == (axis, period)
    assert np.array_equal(L.values, np.unique(s))
    assert np.array_equal(L.spread(L.values), s) and np.array_equal(L.spread(L.values, copy=False), s)
    assert np.array_equal(L.spread(np.stack([L.values, -L.values], -1)), np.stack([s, -s], -1))


# -- LineFields ----------------------------------------------------------------------------------
def _reference_at(lf, x):
    """R, y per point: R_b(s) exp(tau W), y_b + R_b [int_0^tau exp(sigma W)] w (Van Loan)."""
    R, y = np.empty((len(x), 3, 3)), np.empty((len(x), 3))
    for k, p in enumerate(x):
        s = float(p @ lf.s_tilde)
        tau = float((p - lf.center) @ lf.t_hat)
        Y = lf.base(np.array([s]))[0]
        q = Y[:4] / np.linalg.norm(Y[:4])
        w0, (a, b, c) = q[0], q[1:]
        Rb = np.array([[1 - 2 * (b * b + c * c), 2 * (a * b - w0 * c), 2 * (a * c + w0 * b)],
                       [2 * (a * b + w0 * c), 1 - 2 * (a * a + c * c), 2 * (b * c - w0 * a)],
                       [2 * (a * c - w0 * b), 2 * (b * c + w0 * a), 1 - 2 * (a * a + b * b)]])
        f = lf.cheb(np.array([s]))
        om = lf.lam_t[0] * f["omega_u0"][0] + lf.lam_t[1] * f["omega_v0"][0]
        w = lf.lam_t[0] * f["u"][0] + lf.lam_t[1] * f["v"][0]
        W = np.array([[0, -om[2], om[1]], [om[2], 0, -om[0]], [-om[1], om[0], 0]])
        big = expm(tau * np.block([[W, np.eye(3)], [np.zeros((3, 6))]]))
        R[k] = Rb @ big[:3, :3]
        y[k] = Y[4:] + Rb @ big[:3, 3:] @ w
    return R, y


def test_line_fields_on_the_pattern_grid(mode, lines):
    """Pattern vertices: s repeats along the grid (period 2), the per-line path is taken."""
    from origami_sym.recovery.sequence import pattern_in_domain

    pattern, origin = pattern_in_domain(mode, 2.0**-4)
    x = origin + pattern.reference()[..., :2]
    L = Lines(x @ lines.s_tilde)
    assert L.axis is not None and L.values.size < x[..., 0].size / 10
    R, y = lines.at(x)
    assert R.shape == x.shape[:-1] + (3, 3) and y.shape == x.shape[:-1] + (3,)
    sample = (slice(None, None, 17), slice(None, None, 13))
    R0, y0 = _reference_at(lines, x[sample].reshape(-1, 2))
    assert np.max(np.abs(R[sample].reshape(-1, 3, 3) - R0)) < 1e-13
    assert np.max(np.abs(y[sample].reshape(-1, 3) - y0)) < 1e-13
    assert np.array_equal(lines.y_at(x), y)
    # the same points in a random order (np.unique path) and one by one
    perm = np.random.default_rng(0).permutation(x[..., 0].size)
    R1, y1 = lines.at(x.reshape(-1, 2)[perm])
    assert np.max(np.abs(R1 - R.reshape(-1, 3, 3)[perm])) < 1e-15
    assert np.max(np.abs(y1 - y.reshape(-1, 3)[perm])) < 1e-15
    R2, y2 = lines.at(x[3, 5])
    assert R2.shape == (3, 3) and np.max(np.abs(R2 - R[3, 5])) < 1e-15 and np.max(np.abs(y2 - y[3, 5])) < 1e-15


def test_line_fields_at_distinct_s(mode, lines):
    """Points whose s are all distinct (a rotated grid and random points): no line is shared."""
    rng = np.random.default_rng(2)
    c, s = np.cos(0.3), np.sin(0.3)
    g = np.stack(np.meshgrid(np.linspace(-0.4, 0.4, 23), np.linspace(-0.5, 0.5, 19), indexing="ij"), -1)
    for x in (mode.domain.center + g @ np.array([[c, s], [-s, c]]),
              mode.domain.point(0.05 + 0.9 * rng.random(200), 0.05 + 0.9 * rng.random(200))):
        L = Lines(x @ lines.s_tilde)
        assert L.axis is None or L.values.size == x[..., 0].size
        R, y = lines.at(x)
        R0, y0 = _reference_at(lines, x.reshape(-1, 2))
        assert np.max(np.abs(R.reshape(-1, 3, 3) - R0)) < 1e-13
        assert np.max(np.abs(y.reshape(-1, 3) - y0)) < 1e-13
    assert lines.at(x[:0])[0].shape == (0, 3, 3)


def test_chebyshev_channel_subset(mode):
    s = np.linspace(*mode.params["s_range"], 11)
    for derivative in (False, True):
        full = mode.cheb(s, derivative=derivative)
        part = mode.cheb(s, derivative=derivative, channels=("u", "theta"))
        assert list(part) == ["u", "theta"]
        assert np.array_equal(part["u"], full["u"]) and np.array_equal(part["theta"], full["theta"])
    raw = mode.cheb(s, raw=True, channels=("kappa", "v"))
    assert raw.shape == (11, 4) and np.array_equal(raw[:, 1:], mode.cheb(s)["v"])


# -- energies ------------------------------------------------------------------------------------
def _signed(d, n, m):
    """The angle from n to m about d, for unit n, m perpendicular to d: arccos(n.m) with the sign
    of d.(n x m)."""
    return np.sign(d @ np.cross(n, m)) * np.arccos(np.clip(n @ m, -1, 1))


def _fold(d, n, m):
    """The fold angle as defined in energy.py, atan2(d.(n x m), n.m) for unit d: the normals of
    eq:getNormals of two neighbouring panels need not be perpendicular to their common crease."""
    return np.arctan2(_unit(d) @ np.cross(n, m), n @ m)


def _unit(v):
    return v / np.linalg.norm(v)


def _reference_energies(pattern, y, model):
    x = pattern.reference()
    P, Q = 2 * pattern.M, 2 * pattern.N
    t = pattern.t_r
    area = [pattern.ell**2 * np.linalg.norm(np.cross(t[k], t[(k + 1) % 4])) for k in range(4)]
    eps, psi = np.zeros((P, Q, 4)), np.zeros((P, Q, 2))
    normals = {}
    for p in (x, y):
        normals[id(p)] = np.array([[_unit(np.cross(p[i + 1, j] - p[i, j], p[i, j + 1] - p[i, j]))
                                    for j in range(Q)] for i in range(P)])
    E = {"E_str": 0.0, "E_bend": 0.0, "E_fold": 0.0}
    for i in range(P):
        for j in range(Q):
            v = VARIANT[(i - 1) % 2, (j - 1) % 2]
            for k, (a, b) in enumerate((((0, 0), (1, 0)), ((0, 0), (0, 1)), ((0, 0), (1, 1)), ((1, 0), (0, 1)))):
                lx = np.linalg.norm(x[i + b[0], j + b[1]] - x[i + a[0], j + a[1]])
                eps[i, j, k] = (np.linalg.norm(y[i + b[0], j + b[1]] - y[i + a[0], j + a[1]]) - lx) / lx
            y00, y10, y01, y11 = y[i, j], y[i + 1, j], y[i, j + 1], y[i + 1, j + 1]
            psi[i, j, 0] = _signed(y01 - y10, normals[id(y)][i, j], _unit(np.cross(y01 - y11, y10 - y11)))
            psi[i, j, 1] = _signed(y11 - y00, _unit(np.cross(y11 - y10, y00 - y10)),
                                   _unit(np.cross(y00 - y01, y11 - y01)))
            E["E_str"] += area[v] * model.phi_str(eps[i, j])
            E["E_bend"] += area[v] * model.phi_bend(psi[i, j], v)
    folds = {}
    for p in (x, y):
        n = normals[id(p)]
        beta = np.array([[_fold(p[i + 1, j] - p[i, j], n[i, j], n[i, j - 1]) for j in range(1, Q)] for i in range(P)])
        gamma = np.array([[_fold(p[i, j + 1] - p[i, j], n[i, j], n[i - 1, j]) for j in range(Q)] for i in range(1, P)])
        folds[id(p)] = beta, gamma
    (beta, gamma), (beta0, gamma0) = folds[id(y)], folds[id(x)]
    for i in range(P - 1):
        for j in range(Q - 1):
            z = np.array([beta[i + 1, j] - beta0[i + 1, j], gamma[i, j + 1] - gamma0[i, j + 1]])
            E["E_fold"] += area[VARIANT[i % 2, j % 2]] * model.phi_fold(z)
    E["E_str"] *= pattern.ell**model.alpha_s
    E["E_bend"] *= pattern.ell**model.alpha_b
    E["E_fold"] *= pattern.ell**model.alpha_f
    return E, {"strain": eps, "psi": psi, "beta": beta, "gamma": gamma, "beta0": beta0, "gamma0": gamma0}


def _bent_pattern(design, M, N, ell=0.2, seed=0):
    pattern = pattern_for(design, ell, M, N)
    y = mechanism_deformation(pattern, NumericMechanism(design).state(0.3))
    return pattern, y + 0.05 * ell * np.random.default_rng(seed).standard_normal(y.shape)


MODELS = {
    "default": BarHingeModel(),
    "hessians": BarHingeModel(bending_hessians=np.stack([[[1.0 + k, 0.3], [0.3, 2.0]] for k in range(4)]),
                              phi_str=quadratic(np.diag([1.0, 2, 3, 4]) + 0.1)),
    "callables": BarHingeModel(phi_str=lambda z: 0.5 * np.sum(z * z, -1) + z[..., 0] ** 3,
                               phi_bend=lambda z, v: 0.5 * np.sum(z * z, -1) * (1 + v),
                               phi_fold=lambda z: np.sum(z**4, -1)),
}


@pytest.mark.parametrize("model", list(MODELS))
@pytest.mark.parametrize("block", [1, 6, 1 << 14])
def test_energies_against_per_panel_loop(any_design, model, block, monkeypatch):
    monkeypatch.setattr(energy, "BLOCK", block)  # 1 and 6: many blocks of two rows
    pattern, y = _bent_pattern(any_design, 3, 2)
    model = MODELS[model]
    E0, fields0 = _reference_energies(pattern, y, model)
    out = energies(pattern, y, model)
    for key, ref in E0.items():
        assert abs(out[key] - ref) <= 1e-12 * abs(ref)
    for key, ref in fields0.items():
        assert out[key].shape == ref.shape and np.max(np.abs(out[key] - ref)) < 1e-12
    assert out["max_abs_strain"] == np.max(np.abs(out["strain"])) and out["max_abs_psi"] == np.max(np.abs(out["psi"]))
    lean = energies(pattern, y, model, arrays=False)
    assert set(lean) == {"E_str", "E_bend", "E_fold", "max_abs_strain", "max_abs_psi"}
    assert all(lean[k] == out[k] for k in lean)


def test_public_angle_functions_against_loop(paper_miura):
    pattern, y = _bent_pattern(paper_miura, 2, 3, seed=4)
    _, ref = _reference_energies(pattern, y, BarHingeModel())
    x = pattern.reference()
    assert np.max(np.abs(energy.panel_strains(x, y) - ref["strain"])) < 1e-13
    assert np.max(np.abs(energy.bending_angles(y) - ref["psi"])) < 1e-12
    beta, gamma = energy.fold_angles(y)
    assert np.max(np.abs(beta - ref["beta"])) < 1e-12 and np.max(np.abs(gamma - ref["gamma"])) < 1e-12
    n = energy.panel_normals(y)
    assert np.max(np.abs(n[1, 2] - _unit(np.cross(y[2, 2] - y[1, 2], y[1, 3] - y[1, 2])))) < 1e-15


# -- construct and pattern -----------------------------------------------------------------------
def _reference_cellwise(pattern, mech, f):
    ell, M, N = pattern.ell, pattern.M, pattern.N
    pts = np.empty((M, N, 9, 3))
    for m in range(M):
        for n in range(N):
            w = f.omega[m, n] if f.omega is not None else np.zeros(3)
            W = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
            Rl = f.R[m, n] @ (np.eye(3) + ell * W)
            theta = f.theta[m, n] + (ell * f.xi[m, n] if f.xi is not None else 0)
            t1, t2, t3, t4 = mech.state(theta).t
            k = f.kappa[m, n]
            bent = [t2 + ell * k[0] * np.cross(t1, t2), t3 + ell * k[1] * np.cross(t2, t3),
                    t4 + ell * k[2] * np.cross(t3, t4), t1 + ell * k[3] * np.cross(t4, t1)]
            y0 = f.y[m, n] + (ell * f.d[m, n] if f.d is not None else 0)
            first = [y0 + ell * Rl @ ti for ti in (t1, t2, t3, t4)]
            pts[m, n] = [y0] + first + [first[i] + ell * Rl @ bent[i] for i in range(4)]
    return pts


def _fields(M, N, structured, corrected, seed=0):
    rng = np.random.default_rng(seed)
    line = lambda *shape: np.broadcast_to(rng.standard_normal((1, N) + shape), (M, N) + shape)  # noqa: E731
    cell = lambda *shape: rng.standard_normal((M, N) + shape)  # noqa: E731
    per = line if structured else cell
    q = rng.standard_normal((M, N, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    w, a, b, c = np.moveaxis(q, -1, 0)
    R = np.stack([np.stack([1 - 2 * (b * b + c * c), 2 * (a * b - w * c), 2 * (a * c + w * b)], -1),
                  np.stack([2 * (a * b + w * c), 1 - 2 * (a * a + c * c), 2 * (b * c - w * a)], -1),
                  np.stack([2 * (a * c - w * b), 2 * (b * c + w * a), 1 - 2 * (a * a + b * b)], -1)], -2)
    f = CellFields(theta=0.3 + 0.1 * per(), R=R, y=cell(3), kappa=np.array(per(4)))
    if corrected:
        f.omega, f.xi, f.d = np.array(per(3)), 0.1 * per(), cell(3)
    return f


@pytest.mark.parametrize("structured", [True, False])
@pytest.mark.parametrize("corrected", [True, False])
def test_cellwise_points_assemble_gaps_against_loops(paper_eggbox, structured, corrected, monkeypatch):
    monkeypatch.setattr(construct, "BLOCK", 7)  # several blocks of one or two cell rows
    pattern = pattern_for(paper_eggbox, 0.1, 5, 4)
    mech = NumericMechanism(paper_eggbox)
    f = _fields(5, 4, structured, corrected)
    pts = cellwise_points(pattern, mech, f)
    assert np.max(np.abs(pts - _reference_cellwise(pattern, mech, f))) < 1e-14
    # assembly: the mean of the contributions, summed in CONTRIBUTIONS order (bit for bit)
    acc, count = np.zeros(pattern.shape + (3,)), np.zeros(pattern.shape)
    for a, b, k in construct.CONTRIBUTIONS:
        sl = (slice(1 + a, 1 + a + 2 * pattern.M, 2), slice(1 + b, 1 + b + 2 * pattern.N, 2))
        acc[sl] += pts[:, :, k]
        count[sl] += 1
    assert np.array_equal(assemble(pattern, pts), acc / count[..., None])
    g = gaps(pattern, pts)
    assert np.array_equal(g["g31"], pts[1:, :, 3] - pts[:-1, :, 1])
    assert np.array_equal(g["g76"], pts[:, 1:, 7] - pts[:, :-1, 6])
    assert max_abs_gap(pattern, pts) == max(np.max(np.abs(v)) for v in g.values())
    y, worst = build(pattern, mech, f)  # the same, block by block without all the points
    assert np.array_equal(y, acc / count[..., None]) and worst == max_abs_gap(pattern, pts)


def test_reference_pattern_against_per_vertex_formula(generic):
    pattern = pattern_for(generic, 0.3, 3, 2)
    t = pattern.t_r
    u0, v0 = t[0] - t[2], t[1] - t[3]
    offsets = [np.zeros(3), t[0], t[1], t[0] + t[1]]
    x = pattern.reference()
    for r in range(pattern.shape[0]):
        for c in range(pattern.shape[1]):
            (m, a), (n, b) = divmod(r - 1, 2), divmod(c - 1, 2)
            assert np.array_equal(x[r, c], pattern.ell * (m * u0 + n * v0 + offsets[a + 2 * b]))
    for r0, r1 in ((0, 1), (1, 4), (2, 7), (3, 3)):
        assert np.array_equal(pattern.reference_rows(r0, r1), x[r0:r1])
