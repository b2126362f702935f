import os

import pytest
import sympy as sp

from origami_sym.designs import eggbox, miura, vectors
from origami_sym.tensors import DerivationGraph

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


@pytest.fixture(scope="session", autouse=True)
def private_cache(tmp_path_factory):
    """`verify` on the command line caches verdicts by default: the suite uses its own cache
    directory (mode 0700, created by pytest), never the user's ~/.cache/origami-sym."""
    path = tmp_path_factory.mktemp("origami-sym-cache")
    old = os.environ.get("ORIGAMI_SYM_CACHE")
    os.environ["ORIGAMI_SYM_CACHE"] = str(path)
    yield path
    if old is None:
        os.environ.pop("ORIGAMI_SYM_CACHE", None)
    else:
        os.environ["ORIGAMI_SYM_CACHE"] = old


@pytest.fixture(scope="session")
def graph_for():
    """One exact DerivationGraph per design object for the whole session: the identity test files
    read the same nodes (B, K_u0, Gamma, M, ...), which are derived once."""
    graphs = {}

    def get(design):
        if id(design) not in graphs:
            graphs[id(design)] = (design, DerivationGraph(design))  # keep the design alive: ids stay unique
        return graphs[id(design)][1]

    return get
