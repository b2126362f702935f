"""Equilibrium solver: Newton, boundary conditions, loads, scenes, the recovery relaxation."""

import json

import numpy as np
import pytest

from origami_sym.barhinge.energy import BarHingeModel
from origami_sym.barhinge.pattern import pattern_for
from origami_sym.equilibrium import boundary as bc
from origami_sym.equilibrium.assembly import System
from origami_sym.equilibrium.newton import newton
from origami_sym.equilibrium.scene import load_scene_file
from origami_sym.equilibrium.solve import relax
from origami_sym.errors import SceneError


@pytest.fixture
def small(paper_miura):
    pattern = pattern_for(paper_miura, 0.25, 4, 4)
    x = pattern.reference()
    rng = np.random.default_rng(1)
    y = x + 0.01 * rng.normal(size=x.shape)
    clamped = bc.strip(pattern, 1)
    return pattern, x, y, clamped


def test_newton_converges_quadratically(small):
    pattern, x, y, clamped = small
    system = System(pattern, BarHingeModel(), clamped=clamped)
    _, rep = newton(system, y)
    assert rep.converged
    g = [h["grad_norm"] for h in rep.history]
    # convergence order log(g_k+1 / g_k) / log(g_k / g_k-1) on the steps above the round-off floor
    orders = [np.log(g[k + 1] / g[k]) / np.log(g[k] / g[k - 1]) for k in range(1, len(g) - 1)
              if g[k + 1] > 1e3 * rep.grad_floor and g[k] < 1e-2 * g[0]]
    assert orders and min(orders) > 1.8
    assert all(h.get("shift", 0) == 0 for h in rep.history)


def test_energy_decreases_and_clamped_vertices_stay(small, paper_miura):
    """From a rough start (random displacements of 0.3 l: the Hessian is indefinite there) every
    accepted step lowers the energy, and the clamped vertices keep their values bit for bit."""
    pattern, x, _, clamped = small
    rng = np.random.default_rng(2)
    y0 = x + 0.3 * pattern.ell * rng.normal(size=x.shape)
    system = System(pattern, BarHingeModel(), clamped=clamped)
    y, rep = newton(system, y0)
    pis = [h["Pi"] for h in rep.history]
    # strictly lower except for steps in the round-off regime (Pi may move by 1e3 eps |Pi| there)
    assert all(b <= a + 1e3 * np.finfo(float).eps * abs(a) for a, b in zip(pis, pis[1:]))
    assert all(b <= a for a, b, h in zip(pis, pis[1:], rep.history) if not h.get("roundoff_step"))
    assert rep.converged
    assert np.array_equal(y[clamped], y0[clamped])
    assert max(h["shift"] for h in rep.history) > 0  # the indefinite start needed the shift


def test_rigid_motion_of_a_clamped_side_is_followed_with_zero_energy(paper_miura):
    """Clamp one side and rotate it (load stepping): the free sheet follows rigidly, E -> 0."""
    pattern = pattern_for(paper_miura, 0.25, 3, 3)
    x = pattern.reference()
    left = bc.side(pattern, "left", 1)
    motion = bc.Motion(np.array([0.3, 1.0, 0.2]), 0.4, x[left].mean(axis=0), np.array([0.1, 0.0, 0.2]))
    system = System(pattern, BarHingeModel())
    y, summary = relax(system, x, [bc.Clamp(left, motion)], load_steps=4)
    assert summary["converged"] and summary["load_steps"] == 4
    z = motion.apply(x)
    # eq:PanelStrain gives panel (i, j) its bottom and left edges and both diagonals, so the top
    # and right edges of the last panel are in no strain: the corner vertex is held by one diagonal
    # and the bending angles only, a floppy corner that may turn in the panel's plane
    corner = np.zeros(pattern.shape, bool)
    corner[-1, -1] = True
    np.testing.assert_allclose(y[~corner], z[~corner], atol=1e-9)
    y00, y10, y01, y11 = y[-2, -2], y[-1, -2], y[-2, -1], y[-1, -1]
    assert abs(np.linalg.norm(y11 - y00) - np.linalg.norm(z[-1, -1] - z[-2, -2])) < 1e-9
    assert abs(np.dot(np.cross(y10 - y00, y01 - y00), y11 - y00)) < 1e-9
    assert summary["E_final"]["total"] < 1e-16


def test_forces_do_work_and_balance(paper_miura):
    """A point load on the free side of a clamped sheet: at equilibrium the internal gradient
    equals the force on the free dofs, and the work is positive."""
    pattern = pattern_for(paper_miura, 0.25, 3, 3)
    x = pattern.reference()
    left = bc.side(pattern, "left", 1)
    right = bc.side(pattern, "right")
    right[-1, -1] = False  # not on the floppy corner (see the test above)
    f = bc.point_force(pattern, right, [0.0, 0.0, 1e-3])
    system = System(pattern, BarHingeModel())
    y, summary = relax(system, x, [bc.Clamp(left)], forces=f, load_steps=2)
    assert summary["converged"] and summary["work"] > 0
    _, g, _, _ = system.derivatives(y)
    free = system.free
    np.testing.assert_allclose(g[free], f.reshape(-1)[free], atol=1e-9 * np.abs(f).max() + summary["grad_norm"])
    total = bc.distributed_force(pattern, [0, 0, 2.0]).sum(axis=(0, 1))
    assert abs(total[2] - 2.0 * pattern.panel_areas().sum()) < 1e-12


@pytest.mark.parametrize("make, message", [
    (lambda p: bc.side(p, "front"), "unknown side 'front'"),
    (lambda p: bc.indices(p, [[99, 0]]), "not in the pattern"),
    (lambda p: bc.Motion([0, 0, 1], float("nan")), "must be a finite number|non-finite"),
    (lambda p: bc.Motion([0, 0, 0], 0.1), "nonzero vector"),
    (lambda p: bc.point_force(p, bc.side(p, "top"), [0, np.inf, 0]), "non-finite"),
])
def test_bad_boundary_input_is_named(paper_miura, make, message):
    pattern = pattern_for(paper_miura, 0.25, 3, 3)
    with pytest.raises(SceneError, match=message):
        make(pattern)


def test_clamp_leaving_a_rigid_motion_free_is_refused(paper_miura):
    pattern = pattern_for(paper_miura, 0.25, 3, 3)
    x = pattern.reference()
    system = System(pattern, BarHingeModel())
    with pytest.raises(SceneError, match="no vertex is clamped"):
        relax(system, x, [])
    two = bc.indices(pattern, [[0, 0], [2, 0]])
    with pytest.raises(SceneError, match="collinear"):
        relax(system, x, [bc.Clamp(two)])


def _scene(tmp_path, text):
    p = tmp_path / "scene.toml"
    p.write_text(text)
    return p


def test_scene_file_round_trip(tmp_path, paper_miura):
    path = _scene(tmp_path, """
levels = [2]
cells = [3, 3]
[model]
alpha_s = -2.5
[[clamp]]
side = "left"
cells = 1
[[clamp]]
side = "right"
cells = 1
[clamp.rotate]
axis = [0, 1, 0]
angle = 0.05
[[force]]
all = true
density = [0, 0, -1e-4]
""")
    plan, settings = load_scene_file(path)
    assert settings == {"levels": [2], "cells": [3, 3], "alpha_s": -2.5}
    pattern = pattern_for(paper_miura, 0.25, 3, 3)
    clamps, forces = plan.build(pattern, pattern.reference())
    assert len(clamps) == 2 and clamps[1].motion.angle == 0.05 and forces.shape == pattern.shape + (3,)


@pytest.mark.parametrize("text, message", [
    ("[[clamp]]\nside = 'left'\ncolour = 1\n", "unknown key 'colour' in clamp\\[0\\]"),
    ("[[clamp]]\nside = 'middle'\n", "unknown side 'middle'"),
    ("speed = 3\n[[clamp]]\nside = 'left'\n", "unknown key 'speed'"),
    ("[[clamp]]\nside = 'left'\n[clamp.rotate]\naxis = [0, 1, 0]\nangle = inf\n", "finite number"),
    ("levels = [3]\n", "at least one \\[\\[clamp\\]\\]"),
    ("[[clamp]]\nside = 'left'\n[[force]]\nside = 'top'\nvector = [0, 0, nan]\n", "finite number"),
    ("[[clamp\n", "not valid TOML"),
])
def test_bad_scene_files_give_one_line_errors(tmp_path, text, message):
    with pytest.raises(SceneError, match=message) as info:
        load_scene_file(_scene(tmp_path, text))
    assert "\n" not in str(info.value)


def test_recovery_relaxation_lowers_the_constructed_energy(paper_miura):
    """Item 5: E_relaxed <= E_constructed (here at l = 2^-3 for the Miura bend mode)."""
    from origami_sym.equilibrium.recovery_scene import recovery_level
    from origami_sym.surface.presets import compute_mode

    mode = compute_mode(paper_miura, "bend", n=(21, 21))
    r = recovery_level(mode, 3, BarHingeModel())
    assert r["converged"]
    assert r["E_final"]["total"] <= r["E_initial"]["total"]
    assert 0 < r["E_relaxed_over_E_constructed"] < 1
    assert r["clamped"] > 0 and r["free_dofs"] == 3 * (r["vertices"] - r["clamped"])


def test_run_relax_schema_and_outputs(tmp_path):
    from origami_sym.equilibrium.run import run_relax

    path = _scene(tmp_path, "design = \"miura()\"\nlevels = [2]\ncells = [3, 3]\n[[clamp]]\nside = \"left\"\ncells = 1\n"
                            "[[clamp]]\nside = \"right\"\ncells = 1\n[clamp.rotate]\naxis = [0, 1, 0]\nangle = 0.04\n")
    out = tmp_path / "out"
    result = run_relax(None, scene=path, out=out)
    row = result["levels"][0]
    for key in ("ell", "level", "vertices", "free_dofs", "clamped", "E_initial", "E_final", "iterations",
                "grad_norm", "converged", "solver", "fold_convention"):
        assert key in row
    assert set(row["E_final"]) == {"str", "bend", "fold", "total"}
    assert row["converged"] and row["fold_convention"] == "both"
    for name in ("reference_2.fold", "initial_2.fold", "relaxed_2.fold", "table.md", "table.json", "relaxed_2.png"):
        assert (out / name).is_file()
    doc = json.loads((out / "relaxed_2.fold").read_text())
    n = len(doc["vertices_coords"])
    assert len(doc["vertices_origamisym:clamped"]) == n and sum(doc["vertices_origamisym:clamped"]) == row["clamped"]
    assert doc["vertices_origamisym:ij"][0] == [-1, -1] and doc["file_origamisym:model"]["alpha_s"] == -3.0
    assert json.loads((out / "table.json").read_text())["levels"][0]["vertices"] == n


def test_cli_relax_errors_are_one_line(tmp_path, capsys):
    from origami_sym.cli import main

    assert main(["relax", "miura()", "--scene", "bend", "--levels", "0"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and "level K" in err
    assert main(["relax", "miura()", "--scene", str(_scene(tmp_path, "[[clamp]]\nside = 'nowhere'\n"))]) == 2
    assert "unknown side 'nowhere'" in capsys.readouterr().err


@pytest.mark.parametrize("convention", ["both", "each"])
def test_assembled_hessian_is_the_derivative_of_the_assembled_gradient(paper_miura, convention):
    """With a coupled fold Hessian (Hf_12 != 0: the beta-gamma cross blocks) the CSR Hessian equals
    central differences (step 1e-6, float64: agreement to ~1e-9 relative) of the gradient."""
    from origami_sym.barhinge.energy import quadratic

    pattern = pattern_for(paper_miura, 0.25, 4, 4)
    x = pattern.reference()
    y = x + 0.01 * np.random.default_rng(1).normal(size=x.shape)
    model = BarHingeModel(phi_fold=quadratic(np.array([[1.0, 0.3], [0.3, 0.7]])))
    system = System(pattern, model, fold_convention=convention)
    assert len(system._cross) > 0
    _, _, Hm, _ = system.derivatives(y)
    for c in (5, 40, 100, 200):
        k, h = system.free[c], 1e-6
        yp, ym = y.reshape(-1).copy(), y.reshape(-1).copy()
        yp[k] += h
        ym[k] -= h
        col = (system.gradient(yp.reshape(y.shape))[1] - system.gradient(ym.reshape(y.shape))[1]) / (2 * h)
        assert np.max(np.abs(Hm[:, c].toarray().ravel() - col[system.free])) <= 1e-8 * np.max(np.abs(col))


def test_pardiso_option_agrees_with_superlu_or_names_the_missing_extra(small):
    from origami_sym.equilibrium.newton import NewtonOptions
    from origami_sym.errors import BarHingeError

    pattern, x, y, clamped = small
    system = System(pattern, BarHingeModel(), clamped=clamped)
    y1, rep1 = newton(system, y, options=NewtonOptions(solver="superlu"))
    try:
        opt = NewtonOptions(solver="pardiso")
    except BarHingeError as exc:  # pypardiso not installed: the message names the extra
        assert "origami-sym[pardiso]" in str(exc)
        return
    y2, rep2 = newton(system, y, options=opt)
    assert rep2.converged and "PARDISO" in rep2.solver and "SuperLU" in rep1.solver
    np.testing.assert_allclose(y2, y1, atol=1e-10)
    with pytest.raises(BarHingeError, match="unknown linear solver"):
        NewtonOptions(solver="magic")


# -- the linear solvers of the Newton directions (origami_sym.equilibrium.linear) ------------------
def _stencil_matrix(n1, n2, clamped):
    """An SPD matrix with the Hessian's pattern on an n1 x n2 vertex grid: every pair of free
    vertices with |di| <= 2, |dj| <= 2 but not both 2 (the 21-vertex stencil) coupled by a 3 x 3
    block; diagonally dominant. Over the free dofs in the assembly's order."""
    import scipy.sparse as sps

    idx = np.arange(n1 * n2).reshape(n1, n2)
    rows, cols = [], []
    for di in range(-2, 3):
        for dj in range(-2, 3):
            if abs(di) == 2 and abs(dj) == 2:
                continue
            a = idx[max(0, -di):n1 - max(0, di), max(0, -dj):n2 - max(0, dj)]
            b = idx[max(0, di):n1 + min(0, di), max(0, dj):n2 + min(0, dj)]
            rows.append(a.ravel())
            cols.append(b.ravel())
    r, c = np.concatenate(rows), np.concatenate(cols)
    off = r != c
    V = sps.coo_matrix((-np.ones(off.sum()), (r[off], c[off])), shape=(n1 * n2,) * 2).tocsr()
    V = V + sps.diags(np.full(n1 * n2, 25.0))  # at most 20 neighbours at -1: strictly dominant
    A = sps.kron(V, np.ones((3, 3)) * 0.1 + np.eye(3)).tocsr()
    free = np.flatnonzero(np.repeat(~clamped.reshape(-1), 3))
    return A[free][:, free].tocsr()


def test_nested_dissection_is_a_permutation_and_cuts_the_fill():
    """The lattice nested dissection orders every free dof exactly once (clamped rows and columns
    left out), keeps the 3 dofs of a vertex together, and its Cholesky factor of a matrix with the
    Hessian's 21-vertex stencil has fewer entries than the natural (row by row, banded) order's
    and than SuperLU's own minimum degree (MMD_AT_PLUS_A) order's (counted by SciPy's SuperLU with
    diagonal pivots, an independent factorization; 64 x 64 vertices)."""
    import scipy.sparse.linalg as spla

    from origami_sym.equilibrium.linear import dof_permutation, nested_dissection

    n1, n2 = 64, 64
    clamped = np.zeros((n1, n2), bool)
    clamped[0], clamped[:, -1] = True, True
    perm = dof_permutation((n1, n2), clamped)
    n_free = 3 * int((~clamped).sum())
    assert np.array_equal(np.sort(perm), np.arange(n_free))
    assert np.all(perm[0::3] % 3 == 0) and np.array_equal(perm[1::3], perm[0::3] + 1)
    assert np.array_equal(np.sort(nested_dissection((n1, n2))), np.arange(n1 * n2))
    A = _stencil_matrix(n1, n2, clamped)

    def fill(p, spec="NATURAL"):
        lu = spla.splu(A[p][:, p].tocsc(), permc_spec=spec, diag_pivot_thresh=0.0, options={"SymmetricMode": True})
        return lu.L.nnz

    natural, nd, mmd = fill(np.arange(n_free)), fill(perm), fill(np.arange(n_free), "MMD_AT_PLUS_A")
    assert nd < 0.6 * natural and nd < mmd, (nd, natural, mmd)


def test_every_solver_gives_the_same_direction_as_superlu(small):
    """(H + mu I) dx = -g by CHOLMOD (AMD and nested dissection), SuperLU on the nested-dissection
    order and the default SuperLU agree with a dense LAPACK solve (numpy.linalg.solve) to 1e-9
    relative, at a shift that makes the matrix positive definite (checked by its eigenvalues)."""
    from origami_sym.equilibrium.linear import Factorization, available, dof_permutation

    pattern, x, y, clamped = small
    system = System(pattern, BarHingeModel(), clamped=clamped)
    _, g_full, H, _ = system.derivatives(y)
    g = g_full[system.free]
    D = H.toarray()
    lam = np.linalg.eigvalsh(D)
    mu = 0.0 if lam[0] > 1e-6 * lam[-1] else 1e-3 * lam[-1] - lam[0]
    reference = np.linalg.solve(D + mu * np.eye(len(D)), g)
    perm = dof_permutation(pattern.shape, system.clamped)
    solvers = ["cholmod", "cholmod-nd", "superlu-nd", "superlu"] + (["pardiso"] if available("pardiso") else [])
    for solver in solvers:
        f = Factorization(solver, perm)
        for _ in range(2):  # the second call reuses the symbolic analysis
            dx = f.solve(H, mu, g)
            assert np.linalg.norm(dx - reference) <= 1e-9 * np.linalg.norm(reference), solver


def test_cholmod_refuses_an_indefinite_matrix(small):
    """CHOLMOD's Cholesky raises ArithmeticError on H - mu I with mu above the smallest eigenvalue
    (what makes Newton's shift loop grow mu) and succeeds again on the same pattern afterwards."""
    from origami_sym.equilibrium.linear import Factorization, dof_permutation

    pattern, x, y, clamped = small
    system = System(pattern, BarHingeModel(), clamped=clamped)
    _, g_full, H, _ = system.derivatives(y)
    lam = np.linalg.eigvalsh(H.toarray())
    f = Factorization("cholmod-nd", dof_permutation(pattern.shape, system.clamped))
    with pytest.raises(ArithmeticError):
        f.solve(H, -0.5 * (lam[0] + lam[1]) if lam[0] > 0 else 0.0, g_full[system.free])
    shift = max(0.0, -lam[0]) + 1e-3 * lam[-1]
    dx = f.solve(H, shift, g_full[system.free])
    assert np.all(np.isfinite(dx))


def test_newton_with_cholmod_reaches_the_superlu_state(small):
    """The default solver ("auto" = CHOLMOD when cvxopt is installed) and SuperLU reach the same
    equilibrium, from a start rough enough to need the shift, and the report names the solver."""
    from origami_sym.equilibrium.newton import NewtonOptions

    pattern, x, _, clamped = small
    y0 = x + 0.3 * pattern.ell * np.random.default_rng(2).normal(size=x.shape)
    system = System(pattern, BarHingeModel(), clamped=clamped)
    opt = NewtonOptions()
    assert opt.solver == "cholmod"
    y1, rep1 = newton(system, y0, options=opt)
    y2, rep2 = newton(system, y0, options=NewtonOptions(solver="superlu"))
    assert rep1.converged and rep2.converged
    assert "CHOLMOD" in rep1.solver and "AMD" in rep1.solver and "MMD" in rep2.solver
    assert max(h["shift"] for h in rep1.history) > 0
    np.testing.assert_allclose(y1, y2, atol=1e-9)
    assert abs(sum(rep1.energies) - sum(rep2.energies)) <= 1e-12 * abs(sum(rep2.energies))


def test_missing_optional_solver_is_named_and_auto_falls_back(monkeypatch):
    import sys

    from origami_sym.equilibrium.linear import check_solver
    from origami_sym.equilibrium.newton import NewtonOptions
    from origami_sym.errors import BarHingeError

    monkeypatch.setitem(sys.modules, "cvxopt", None)  # import cvxopt now raises ImportError
    with pytest.raises(BarHingeError, match=r"needs the optional package cvxopt: pip install 'origami-sym\[cholmod\]'"):
        check_solver("cholmod")
    assert NewtonOptions().solver == "superlu-nd"


def test_no_hessian_is_assembled_at_the_converged_point(small):
    """After a full Newton step the cheap gradient is tested first: a solve of k iterations
    assembles k Hessians (not k + 1); the reported gradient norm and energies are those of the
    returned state."""
    pattern, x, y, clamped = small
    system = System(pattern, BarHingeModel(), clamped=clamped)
    calls = {"derivatives": 0}
    derivatives = system.derivatives

    def counted(v):
        calls["derivatives"] += 1
        return derivatives(v)

    system.derivatives = counted
    y1, rep = newton(system, y)
    assert rep.converged and rep.history[-2]["step"] == 1.0
    assert calls["derivatives"] == rep.iterations
    g = system.gradient(y1)[1][system.free]
    assert np.linalg.norm(g) == pytest.approx(rep.grad_norm, rel=1e-12)
    assert rep.energies == pytest.approx(system.energy(y1), rel=1e-14)
