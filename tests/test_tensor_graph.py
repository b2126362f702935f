"""The derivation graph: laziness, the persistent cache, and basic tensor properties."""

import os
import subprocess
import sys

import numpy as np
import pytest

from origami_sym.tensors import DerivationGraph
from origami_sym.tensors import cache as disk
from origami_sym.tensors.evaluate import node_array, node_value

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


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("ORIGAMI_SYM_CACHE", str(tmp_path))
    return tmp_path


def test_second_process_reads_cache(paper_eggbox, cache_dir):
    g = DerivationGraph(paper_eggbox, cache=True)
    g.get("K_v0")
    assert "K_v0" in g.derived
    code = ("from origami_sym.designs import eggbox\nfrom origami_sym.tensors import DerivationGraph\n"
            "g = DerivationGraph(eggbox(), cache=True)\ng.get('K_v0')\nprint(sorted(g.loaded), g.derived)")
    env = dict(os.environ, ORIGAMI_SYM_CACHE=str(cache_dir))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True).stdout
    assert "'K_v0'" in out.split("]")[0] and out.strip().endswith("[]")  # loaded, nothing re-derived


def test_corrupt_cache_is_rebuilt(paper_eggbox, cache_dir):
    g = DerivationGraph(paper_eggbox, cache=True)
    g.get("Gamma")
    key = disk.design_key(paper_eggbox, None)
    path = cache_dir / f"{key}.pkl"
    blob = bytearray(path.read_bytes())
    blob[-10] ^= 0xFF  # flip bits in the payload
    path.write_bytes(bytes(blob))
    assert disk.load(key) is None and not path.exists()
    g2 = DerivationGraph(paper_eggbox, cache=True)
    assert g2.loaded == []
    ref = node_value(DerivationGraph(paper_eggbox), "Gamma", [0.2])
    assert np.allclose(node_value(g2, "Gamma", [0.2]), ref, rtol=0, atol=0)
    assert "Gamma" in g2.derived


def test_stale_engine_key_not_used(paper_eggbox, cache_dir):
    g = DerivationGraph(paper_eggbox, cache=True)
    g.get("A")
    key = disk.design_key(paper_eggbox, None)
    # an entry written under another key (e.g. older engine) is refused
    disk.store("0" * 64, disk.load(key))
    (cache_dir / ("0" * 64 + ".pkl")).rename(cache_dir / f"{key}.pkl")
    assert disk.load(key) is None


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
