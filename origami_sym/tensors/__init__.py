"""Tensors of the effective theory as lazily derived, cached graph nodes."""

from origami_sym.tensors.graph import NODES, DerivationGraph

__all__ = ["DerivationGraph", "NODES"]
