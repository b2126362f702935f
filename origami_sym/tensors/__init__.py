"""Tensors of the effective theory as lazily derived, cached graph nodes."""

from origami_sym.tensors.graph import DerivationGraph, NODES

__all__ = ["DerivationGraph", "NODES"]
