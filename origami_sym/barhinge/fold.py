"""FOLD 1.2 input and output of parallelogram patterns (docs/fold.md), for Origami Simulator,
Rabbit Ear and the other tools of the field.

* :func:`write_fold` / :func:`fold_document`: one state of a pattern;
* :func:`write_fold_frames` / :func:`fold_frames_document`: several states (and, for
  developable designs, the flat crease pattern) as frames of one file;
* :func:`write_crease_pattern`: the flat crease pattern with target fold angles;
* :func:`read_fold`: a parallelogram pattern saved by any tool, indexed as in Fig:oridom;
* :func:`check_fold`: the FOLD rules the files rely on (an independent checker).

The writer lives in :mod:`.fold_export` (grid topology and angles in :mod:`.fold_grid`), the
reader in :mod:`.fold_import`, the checker in :mod:`.fold_spec`.
"""

from origami_sym.barhinge.fold_export import (
    ORIGAMI_SIMULATOR_VERTEX_LIMIT,
    flat_crease_vectors,
    fold_document,
    fold_frames_document,
    write_crease_pattern,
    write_fold,
    write_fold_frames,
)
from origami_sym.barhinge.fold_import import FoldPattern, pattern_from_fold, read_fold
from origami_sym.barhinge.fold_spec import assert_valid_fold, check_fold

__all__ = ["ORIGAMI_SIMULATOR_VERTEX_LIMIT", "FoldPattern", "assert_valid_fold", "check_fold", "flat_crease_vectors",
           "fold_document", "fold_frames_document", "pattern_from_fold", "read_fold", "write_crease_pattern",
           "write_fold", "write_fold_frames"]
