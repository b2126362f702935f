"""Design-space sweeps of the preset families (issue 14): ``sweep(family, params, ...)``.

Layers: :mod:`~origami_sym.atlas.family` (the family text), :mod:`~origami_sym.atlas.samples`
(grids, seeded samples), :mod:`~origami_sym.atlas.evaluate` (one chunk's rows from the parametric
generated kernels), :mod:`~origami_sym.atlas.per_design` (eval quantities, --verify,
--soft-mode), :mod:`~origami_sym.atlas.engine` (Dask, chunk files, resume),
:mod:`~origami_sym.atlas.atlas` (figures) and :mod:`~origami_sym.atlas.run` (the driver); the command
line is :mod:`origami_sym.cli.sweep` (``origami-sym sweep``).
"""

from origami_sym.atlas.run import SweepResult, sweep

__all__ = ["SweepResult", "sweep"]
