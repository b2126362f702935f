"""Equilibria of the bar-and-hinge model of Sec. 2.2: assembly, Newton, boundary conditions, scenes.

The way in is :func:`run_relax` (also ``origami-sym relax``); the pieces are
:mod:`~origami_sym.relax.assembly` (``System``), :mod:`~origami_sym.relax.newton`,
:mod:`~origami_sym.relax.boundary`, :mod:`~origami_sym.relax.scene`, :mod:`~origami_sym.relax.solve`.
"""

from origami_sym.relax.run import run_relax

__all__ = ["run_relax"]
