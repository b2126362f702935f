"""Equilibria of the bar-and-hinge model of Sec. 2.2: assembly, Newton, boundary conditions, scenes.

The way in is :func:`run_relax` (also ``origami-sym relax``); the pieces are
:mod:`~origami_sym.equilibrium.assembly` (``System``), :mod:`~origami_sym.equilibrium.newton`,
:mod:`~origami_sym.equilibrium.boundary`, :mod:`~origami_sym.equilibrium.scene`, :mod:`~origami_sym.equilibrium.solve`.
"""

from origami_sym.equilibrium.run import run_relax

__all__ = ["run_relax"]
