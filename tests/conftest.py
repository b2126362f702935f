import sympy as sp
import pytest

from origami_sym.designs import eggbox, miura, vectors

R = sp.Rational


def generic_design():
    """A non-orthogonal design (u0.v0 = 2/3) with rational entries, neither Miura nor Eggbox."""
    return vectors([1, R(-1, 2), 0], [R(1, 3), 1, R(1, 2)], [-1, R(-1, 2), 0], [0, -1, R(1, 2)])


@pytest.fixture(scope="session")
def paper_miura():
    return miura(l=1, w=1, alpha=2 * sp.pi / 3, fold=sp.pi / 6)


@pytest.fixture(scope="session")
def paper_eggbox():
    return eggbox(l=1, w=1, alpha=2 * sp.pi / 3)


@pytest.fixture(scope="session")
def generic():
    return generic_design()


@pytest.fixture(scope="session", params=["miura", "eggbox", "generic"])
def any_design(request, paper_miura, paper_eggbox, generic):
    return {"miura": paper_miura, "eggbox": paper_eggbox, "generic": generic}[request.param]
