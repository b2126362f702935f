"""One quantity registry (issue 10 item 3): eval, the tensor graph, code generation and the help
all read :data:`origami_sym.kinematics.quantities.QUANTITIES`."""

from __future__ import annotations

import numpy as np
import pytest

from origami_sym.codegen import load
from origami_sym.codegen.quantities import catalogue
from origami_sym.errors import ParseError
from origami_sym.kinematics.quantities import QUANTITIES, check_public, public_names, quantity_help
from origami_sym.tensors.graph import NODES


def test_every_graph_node_is_a_registry_node_and_back():
    assert set(NODES) == {n for n, q in QUANTITIES.items() if q.node}
    for name, nd in NODES.items():
        q = QUANTITIES[name]
        assert (nd.label, nd.description, nd.shape) == (q.label, q.description, q.shape)


def test_codegen_catalogue_is_the_generable_public_part():
    cat = catalogue()
    assert all(QUANTITIES[n].public for n in cat)
    assert "mechanism" not in cat and "lattice_dots" not in cat
    # every generated module's quantity shapes agree with the registry
    mod = load("miura")
    for name, shape in mod.QUANTITIES.items():
        assert tuple(shape) == QUANTITIES[name].shape


def test_structural_nodes_are_internal_everywhere_and_omega_map_public_everywhere():
    with pytest.raises(ParseError, match="unknown quantity 'lattice_dots'"):
        check_public(["lattice_dots"])
    check_public(["omega_map", "interval", "nu", "K_u0"])
    assert "omega_map" in catalogue() and "omega_map" in public_names()
    help_names = [line.split()[0] for line in quantity_help().splitlines()]
    assert help_names == ["interval", *public_names()]  # each once, in registry order


def test_numeric_getters_match_the_generated_module():
    """The numeric mechanism's getters against the generated (independent, symbolic-path) code."""
    from origami_sym.designs.parse import parse_design
    from origami_sym.kinematics.interval import mechanism_interval
    from origami_sym.kinematics.numeric import NumericMechanism

    design = parse_design("miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)")
    theta = np.array([-0.3, 0.1, 1.7])
    state = NumericMechanism(design, interval=mechanism_interval(design)).state(theta)
    mod = load("miura")
    for name in ("t", "dt", "u", "v", "du", "dv", "V", "gamma_prime", "A", "nu"):
        np.testing.assert_allclose(QUANTITIES[name].numeric(state), mod.FUNCTIONS[name](theta),
                                   rtol=1e-12, atol=1e-12, err_msg=name)
