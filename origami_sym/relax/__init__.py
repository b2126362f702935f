"""Equilibria of the bar-and-hinge model of Sec. 2.2: assembly, Newton, boundary conditions, scenes."""
