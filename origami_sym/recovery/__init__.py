"""The recovery sequence of Sec. 4.2 and the Theorem 2.1 study.

``construct`` builds the cellwise deformation (eq:cellwise1-3, eq:TheOriConstruct) and its gaps,
``auxiliary`` / ``auxiliary_grid`` solve for the fields omega, xi, d (eq:theAuxPDE0, eq:dSolve),
``sequence`` assembles the naive and corrected ansatz and their energies, ``study`` runs the
convergence study over cell sizes, ``plots`` draws it. The discrete model itself (pattern,
energies, FOLD) is :mod:`origami_sym.barhinge`.
"""
