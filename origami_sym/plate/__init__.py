"""The effective plate of eq:finalEnergyForm under loads, by finite elements (scikit-fem).

``solve_plate(design, scene, mesh=N)`` is the way in (:mod:`origami_sym.plate.solve`); the model
is stated in ``docs/plate/model.md``. scikit-fem and meshio are optional dependencies (extra
``plate``): importing this package does not import them.
"""


def __getattr__(name):
    if name in ("PlateResult", "solve_plate"):
        from origami_sym.plate import solve

        return getattr(solve, name)
    raise AttributeError(f"module 'origami_sym.plate' has no attribute {name!r}")


__all__ = ["PlateResult", "solve_plate"]
