"""Write the FOLD files that interop/check.mjs opens in the field's JavaScript tools.

    PYTHONPATH=. python3 interop/write_files.py interop/out

* ``miura/``, ``eggbox/``: what ``origami-sym recovery DESIGN --levels 3 --ansatz corrected
  --fold-dir`` writes (reference_3, deformed_3, frames_3 and, for the developable Miura,
  crease_pattern_3; 3,969 vertices each);
* ``generic/``: the non-orthogonal design of the README (vectors(...)) in a rigid mechanism
  state and in that state bent by a seeded perturbation, as frames of one file and alone;
* ``small/``: a 2 x 2-cell Miura (25 vertices): crease pattern, reference and frames, for the
  checks whose cost grows with the square of the edge count (planarity);
* ``big/``: an Eggbox reference of 66,049 vertices, just over Origami Simulator's 16-bit index
  limit (the writer warns on stderr).
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np

from origami_sym import api
from origami_sym.barhinge.fold import write_crease_pattern, write_fold, write_fold_frames
from origami_sym.barhinge.pattern import Pattern, mechanism_deformation, pattern_for
from origami_sym.kinematics.numeric import NumericMechanism

GENERIC = "vectors(t1=[1,-1/2,0], t2=[1/3,1,1/2], t3=[-1,-1/2,0], t4=[0,-1,1/2])"


def main(out):
    out = pathlib.Path(out)
    for name in ("miura", "eggbox"):
        (out / name).mkdir(parents=True, exist_ok=True)
        api.recovery_study(api.design(f"{name}()"), [3], ansatz="corrected", fold_dir=out / name)
    design = api.design(GENERIC)
    pattern = pattern_for(design, ell=0.25, M=4, N=4)
    folded = mechanism_deformation(pattern, NumericMechanism(design).state(0.3))
    bent = folded + 0.01 * pattern.ell * np.random.default_rng(5).normal(size=folded.shape)
    (out / "generic").mkdir(parents=True, exist_ok=True)
    write_fold(out / "generic" / "bent.fold", pattern, bent, title="generic design, bent")
    write_fold_frames(out / "generic" / "frames.fold", pattern, [("reference", pattern.reference()),
                                                                 ("rigid state", folded), ("bent", bent)])
    miura = api.design("miura()")
    small = pattern_for(miura, ell=0.5, M=2, N=2)
    (out / "small").mkdir(parents=True, exist_ok=True)
    write_crease_pattern(out / "small" / "crease_pattern.fold", small)
    write_fold(out / "small" / "reference.fold", small, small.reference(), title="reference")
    write_fold_frames(out / "small" / "frames.fold", small,
                      [("reference", small.reference()),
                       ("rigid state", mechanism_deformation(small, NumericMechanism(miura).state(0.3)))])
    eggbox = api.design("eggbox()")
    big = Pattern(2.0**-7, 128, 128, pattern_for(eggbox, ell=1, M=1, N=1).t_r)  # 257 x 257 = 66,049 vertices
    (out / "big").mkdir(parents=True, exist_ok=True)
    write_fold(out / "big" / "reference.fold", big, big.reference(), title="eggbox, 66,049 vertices")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "interop/out")
