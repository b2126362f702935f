"""The derivation graph: laziness and basic tensor properties (the disk cache: tests/test_cache.py)."""

import numpy as np

from origami_sym.tensors import DerivationGraph
from origami_sym.tensors.evaluate import node_array

STIFFNESS = {"K_u0", "K_v0", "KK", "b"}


def test_nu_derives_no_stiffness(paper_miura):
    g = DerivationGraph(paper_miura)
    g.get("nu")
    assert g.derived == ["mechanism", "nu"]
    assert not STIFFNESS & set(g.derived)


def test_K_derives_only_dependencies(paper_miura):
    g = DerivationGraph(paper_miura)
    g.get("K_u0")
    assert set(g.derived) == {"mechanism", "b", "K_u0"}


def test_stiffness_psd_rank_two(any_design):
    """K_u0, K_v0 are symmetric PSD of rank 2 (sum of two rank-one terms with b_k > 0);
    sampled at five theta in float64 (numeric tier)."""
    from origami_sym.kinematics.interval import mechanism_interval

    I = mechanism_interval(any_design)
    theta = np.linspace(float(I.theta_minus), float(I.theta_plus), 7)[1:-1]
    g = DerivationGraph(any_design)
    for name in ("K_u0", "K_v0"):
        K = node_array(g, name, theta)
        assert np.allclose(K, np.swapaxes(K, -1, -2), atol=1e-13)
        eig = np.linalg.eigvalsh(K)
        scale = eig[:, -1:]
        assert np.all(eig[:, :2] < 1e-11 * scale) and np.all(eig[:, :2] > -1e-11 * scale)
        assert np.all(eig[:, 2:] > 1e-6 * scale)
