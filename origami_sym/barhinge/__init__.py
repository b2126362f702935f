"""Discrete bar-and-hinge model (Sec. 2.2): reference pattern, energies, FOLD export."""
