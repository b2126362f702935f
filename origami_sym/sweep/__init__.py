"""Design-space sweeps of the preset families (issue 14): ``sweep(family, params, ...)``.

Layers: :mod:`~origami_sym.sweep.family` (the family text), :mod:`~origami_sym.sweep.samples`
(grids, seeded samples), :mod:`~origami_sym.sweep.evaluate` (one chunk's rows from the parametric
generated kernels), :mod:`~origami_sym.sweep.per_design` (eval quantities, --verify,
--soft-mode), :mod:`~origami_sym.sweep.engine` (Dask, chunk files, resume),
:mod:`~origami_sym.sweep.atlas` (figures), :mod:`~origami_sym.sweep.run` (the driver) and
:mod:`~origami_sym.sweep.command` (``origami-sym sweep``).
"""

from origami_sym.sweep.run import SweepResult, sweep

__all__ = ["SweepResult", "sweep"]
