"""The block sparsity pattern of the assembly (origami_sym/equilibrium/blocks.py) against a plain
COO assembly: scipy.sparse.coo_matrix sums of the full element Hessians over all dofs, restricted to
the free dofs - an independent reference that shares only the element kernels' outputs."""

import numpy as np
import pytest
import scipy.sparse as sps

from origami_sym.barhinge import kernels
from origami_sym.barhinge.energy import BarHingeModel, quadratic
from origami_sym.barhinge.pattern import pattern_for
from origami_sym.equilibrium import assembly
from origami_sym.equilibrium import boundary as bc
from origami_sym.equilibrium.assembly import System


def _full(upper, k):
    """(n, k*(k+1)/2) upper triangles (row by row) -> (n, k, k) symmetric matrices."""
    i, j = np.triu_indices(k)
    H = np.zeros((len(upper), k, k))
    H[:, i, j] = upper
    H[:, j, i] = upper
    return H


def _coo(dofs_r, dofs_c, blocks, n):
    r = np.broadcast_to(dofs_r[:, :, None], blocks.shape).ravel()
    c = np.broadcast_to(dofs_c[:, None, :], blocks.shape).ravel()
    return sps.coo_matrix((blocks.ravel(), (r, c)), shape=(n, n)).tocsr()


def _reference(system, y):
    """Sum over elements of P_e^T H_e P_e (COO duplicates summed by SciPy), cross terms C + C^T."""
    n = 3 * system.n_vertices
    dofs = lambda v: (3 * v[:, :, None] + np.arange(3)).reshape(len(v), -1)  # noqa: E731
    Yv = y.reshape(-1, 3)
    _, _, _, hp = kernels.panel(Yv[system.panel_vertices], system.inv_lengths, system.ws, system.wb, system.Hs, system.Hb)
    angle = kernels.hinge_check(Yv[system.hinge_vertices])
    zb, zg, hb, hg, _ = system._fold_coefficients(angle)
    c1, c2 = np.zeros(len(angle)), np.zeros(len(angle))
    for ids, h, k in ((system.fold_beta, hb, 0), (system.fold_gamma, hg, 1)):
        m = ids >= 0
        np.add.at(c1, ids[m], system.fold_weight[m] * h[m])
        np.add.at(c2, ids[m], system.fold_weight[m] * system.Hf[k, k])
    _, _, hh = kernels.hinge(Yv[system.hinge_vertices], c1=c1, c2=c2)
    pd, hd = dofs(system.panel_vertices), dofs(system.hinge_vertices)
    H = _coo(pd, pd, _full(hp, 12), n) + _coo(hd, hd, _full(hh, 15), n)
    if len(system._cross):
        v = system._cross
        _, ga = kernels.hinge_grad(Yv[system.hinge_vertices])
        b, g = system.fold_beta[v], system.fold_gamma[v]
        C = (system.fold_weight[v] * system.Hf[0, 1])[:, None, None] * ga[b][:, :, None] * ga[g][:, None, :]
        H = H + _coo(hd[b], hd[g], C, n) + _coo(hd[g], hd[b], C.transpose(0, 2, 1), n)
    return H[system.free][:, system.free]


@pytest.mark.parametrize("numba", ["1", "0"])
@pytest.mark.parametrize("convention", ["both", "each"])
def test_block_pattern_gives_the_coo_sum_of_the_element_hessians(paper_miura, monkeypatch, numba, convention):
    """With a clamp (boundary strip plus an interior vertex) and a coupled fold Hessian (cross
    blocks), compiled (numba) and NumPy scatter: the same matrix as the COO reference to round-off,
    with sorted columns, and every structural entry of the reference present in the pattern."""
    monkeypatch.setenv("ORIGAMI_SYM_NUMBA", numba)
    import origami_sym.equilibrium.blocks as blocks

    monkeypatch.setattr(blocks, "_COMPILED", [])
    monkeypatch.setattr(assembly, "_COMPILED_SCATTER", [])
    monkeypatch.setattr(blocks, "CHUNK", 7)  # many chunks, also in the CSR structure
    monkeypatch.setattr(assembly, "CHUNK", 5)
    pattern = pattern_for(paper_miura, 0.25, 5, 4)
    x = pattern.reference()
    y = x + 0.01 * np.random.default_rng(3).normal(size=x.shape)
    model = BarHingeModel(phi_fold=quadratic(np.array([[1.0, 0.3], [0.3, 0.7]])))
    clamped = bc.strip(pattern, 1)
    clamped[2, 2] = True
    system = System(pattern, model, clamped=clamped, fold_convention=convention)
    assert len(system._cross) > 0
    _, _, H, _ = system.derivatives(y)
    ref = _reference(system, y)
    assert H.shape == ref.shape == (system.n_free, system.n_free)
    assert H.has_sorted_indices
    scale = np.max(np.abs(ref.data))
    assert np.max(np.abs((H - ref).toarray())) <= 1e-13 * scale
    # the pattern holds every entry the reference has (no coupling dropped)
    ref_pattern = set(zip(*ref.nonzero()))
    stored = set(zip(np.repeat(np.arange(H.shape[0]), np.diff(H.indptr)).tolist(), H.indices.tolist()))
    assert ref_pattern <= stored
    assert abs(H - H.T).max() == 0


def test_changing_the_clamp_rebuilds_the_pattern(small_miura_system):
    """set_clamped after an assembly: the next Hessian has the new free dofs and matches the reference."""
    system, y = small_miura_system
    _, _, H1, _ = system.derivatives(y)
    mask = system.clamped.copy()
    mask[:] = False
    mask[:4] = True
    mask[-4:] = True
    system.set_clamped(mask)
    _, _, H2, _ = system.derivatives(y)
    assert H2.shape == (system.n_free,) * 2 != H1.shape
    ref = _reference(system, y)
    assert np.max(np.abs((H2 - ref).toarray())) <= 1e-13 * np.max(np.abs(ref.data))


@pytest.fixture
def small_miura_system(paper_miura):
    pattern = pattern_for(paper_miura, 0.25, 3, 4)
    x = pattern.reference()
    y = x + 0.01 * np.random.default_rng(5).normal(size=x.shape)
    return System(pattern, BarHingeModel(), clamped=bc.strip(pattern, 1)), y


def test_factor_size_is_the_cholesky_factor_of_the_pattern(small_miura_system):
    """factor_size on the block pattern and the nested-dissection order = the nonzeros of a dense
    Cholesky factor (NumPy) of a random positive definite matrix with the Hessian's pattern in the
    same order, and work = sum of the squared column counts."""
    from origami_sym.equilibrium.linear import dof_permutation, factor_size, nested_dissection

    system, y = small_miura_system
    _, _, H, _ = system.derivatives(y)
    rows, cols = system.block_pattern()
    rank = -np.ones(system.n_vertices, dtype=np.int64)
    rank[np.flatnonzero(~system.clamped)] = np.arange(int((~system.clamped).sum()))
    entries, work = factor_size(rows, cols, rank[nested_dissection(system.pattern.shape, system.clamped)])
    A = H.copy()
    A.data = np.random.default_rng(7).uniform(0.5, 1.0, A.nnz)
    A = (A + A.T).toarray()
    A += np.diag(np.abs(A).sum(axis=1) + 1.0)  # diagonally dominant: positive definite, same pattern
    p = dof_permutation(system.pattern.shape, system.clamped)
    L = np.linalg.cholesky(A[np.ix_(p, p)])
    counts = (np.abs(np.tril(L)) > 0).sum(axis=0)
    assert entries == counts.sum()
    assert work == float(np.sum(counts.astype(float) ** 2))


def test_a_solve_that_cannot_fit_is_refused_before_factorizing(small_miura_system, monkeypatch):
    """With 1 kB "available", check_memory and newton raise one line naming the estimate."""
    from origami_sym.equilibrium import newton as newton_module
    from origami_sym.equilibrium.linear import check_memory
    from origami_sym.errors import BarHingeError

    system, y = small_miura_system
    with pytest.raises(BarHingeError, match=r"GiB.*available"):
        check_memory(system, "cholmod-nd", available=1000)
    need, entries = check_memory(system, "cholmod-nd", available=10**12)
    assert need > 8 * entries > 0
    monkeypatch.setattr(newton_module, "available_memory", lambda: 1000)
    calls = []
    monkeypatch.setattr(newton_module.Factorization, "solve", lambda *a: calls.append(a))
    with pytest.raises(BarHingeError, match="free dofs with solver") as info:
        newton_module.newton(system, y, options=newton_module.NewtonOptions(solver="superlu-nd"))
    assert "\n" not in str(info.value) and not calls


def test_newton_dropping_factor_and_csr_reaches_the_same_state(small_miura_system, monkeypatch):
    """When the estimate exceeds a quarter of the available memory Newton drops the factor and the
    CSR arrays before each assembly and takes chord steps with the last factor while they contract
    |g| tenfold: it converges to the state Newton reaches with everything kept (both at |g| <= 1e-10
    g_ref, so the states agree to ~1e-10 relative), with fewer Hessian assemblies."""
    from origami_sym.equilibrium import newton as newton_module
    from origami_sym.equilibrium.linear import memory_estimate

    system, y = small_miura_system
    options = newton_module.NewtonOptions(solver="cholmod-nd")
    assemblies = []
    derivatives = system.derivatives
    monkeypatch.setattr(system, "derivatives", lambda y: (assemblies.append(1), derivatives(y))[1])
    y_kept, rep_kept = newton_module.newton(system, y, options=options)
    kept_assemblies = len(assemblies)
    need = memory_estimate(system, "cholmod-nd")[0]
    monkeypatch.setattr(newton_module, "available_memory", lambda: int(2 * need))
    released = []
    monkeypatch.setattr(system, "release_csr", lambda f=system.release_csr: (released.append(1), f()))
    y_rel, rep_rel = newton_module.newton(system, y, options=options)
    assert released and rep_kept.converged and rep_rel.converged
    assert any(h.get("chord") for h in rep_rel.history)
    assert len(assemblies) - kept_assemblies < kept_assemblies
    assert np.max(np.abs(y_rel - y_kept)) <= 1e-9 * np.max(np.abs(y_kept))
    assert rep_rel.energies == pytest.approx(rep_kept.energies, rel=1e-12)
