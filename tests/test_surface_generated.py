"""The soft-mode solver takes Gamma, Lambda, M_u0, M_v0, M (and K, B) from the generated modules
for the bundled designs; the independent numeric-mechanism path agrees."""

import numpy as np
import pytest

from origami_sym.surface.coefficients import Coefficients, m_matrix


@pytest.mark.parametrize("name", ["miura", "eggbox", "generic"])
def test_bundled_designs_use_generated_modules(name, paper_miura, paper_eggbox, generic):
    design = {"miura": paper_miura, "eggbox": paper_eggbox, "generic": generic}[name]
    C = Coefficients(design)
    assert C.generated is not None
    lo, hi = C.interval
    theta = np.linspace(lo, hi, 9)[1:-1]
    c = C.evaluate(theta)
    assert c.source.startswith("generated module")
    numeric = Coefficients(design, gauge=lambda t: (0 * t, 0 * t))  # the gauge path never uses codegen
    assert numeric.generated is None
    d = numeric.evaluate(theta)
    for key in ("Gamma", "Lambda", "M_u0", "M_v0", "dM_u0", "dM_v0", "K_u0", "K_v0", "B"):
        a, b = getattr(c, key), getattr(d, key)
        assert np.max(np.abs(a - b)) <= 1e-11 * max(1.0, np.max(np.abs(b))), key
    g = np.array([0.4, -0.9])
    assert np.max(np.abs(C.M(theta, g) - m_matrix(d, g))) < 1e-11
