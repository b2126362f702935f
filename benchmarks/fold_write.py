"""FOLD writing speed: the vectorized, streamed writer against the per-edge Python writer it
replaced, and against the cost of building the state it writes and of formatting its numbers.

For the Miura (paper parameters) with n x n cells, n = --sizes (vertices (2n + 1)^2), a rigid
mechanism state y is built (``mechanism_deformation``: "build") and written by
``write_fold`` (to a temporary directory: "write", split into "document" - topology, angles,
assignments - and "text" - JSON formatting and the file write). ``floor`` is the time to turn
the same numbers into text with CPython's repr / %d (the shortest round-trip form FOLD's JSON
needs): 3 doubles per vertex, 2 per edge (foldAngle, bendAngle), 2 ints per edge, 3 per face,
2 per vertex label. The old writer (origami-sym 813cce1, ``json.dump`` of a dict built with a
Python loop over the faces' edges; copied below as the baseline) runs on the sizes up to
--old-max, in the same process, and the ratio old / new is reported.

    python3 benchmarks/fold_write.py [--sizes 16 32 64 128 256] [--old-max 32] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import platform
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from origami_sym.barhinge import fold_export  # noqa: E402
from origami_sym.barhinge.fold import write_fold  # noqa: E402
from origami_sym.barhinge.pattern import mechanism_deformation, pattern_for  # noqa: E402
from origami_sym.designs import miura  # noqa: E402
from origami_sym.kinematics.numeric import NumericMechanism  # noqa: E402


# ---- the baseline: the writer of origami-sym 813cce1 (per-edge Python loops) ----
def _old_faces(shape):
    n1, n2 = shape
    idx = np.arange(n1 * n2).reshape(n1, n2)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    return np.concatenate([np.stack([a, b, d], axis=1), np.stack([b, c, d], axis=1)])


def _old_edges(faces):
    table = {}
    for f, tri in enumerate(faces.tolist()):
        for k in range(3):
            a, b = tri[k], tri[(k + 1) % 3]
            table.setdefault((min(a, b), max(a, b)), []).append((f, a, b))
    keys = sorted(table)
    return keys, [table[k] for k in keys]


def _old_angles(coords, faces, keys, sides):
    normals = np.cross(coords[faces[:, 1]] - coords[faces[:, 0]], coords[faces[:, 2]] - coords[faces[:, 0]])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    angles = np.zeros(len(keys))
    for e, side in enumerate(sides):
        if len(side) != 2:
            continue
        (f1, a, b), (f2, _, _) = side
        d = coords[b] - coords[a]
        d /= np.linalg.norm(d)
        n1, n2 = normals[f1], normals[f2]
        angles[e] = -np.degrees(np.arctan2(np.dot(d, np.cross(n1, n2)), np.dot(n1, n2)))
    return angles


def old_write_fold(path, pattern, y):
    coords = np.asarray(y, dtype=float).reshape(-1, 3)
    faces = _old_faces(pattern.shape)
    keys, sides = _old_edges(faces)
    angles = _old_angles(coords, faces, keys, sides)
    diagonal = {(min(t[1], t[2]), max(t[1], t[2])) for t in faces[: len(faces) // 2].tolist()}
    assignment = ["B" if len(s) == 1 else "F" if k in diagonal else "V" if a > 0 else "M" if a < 0 else "F"
                  for k, s, a in zip(keys, sides, angles)]
    doc = {"file_spec": 1.2, "file_creator": "origami-sym", "file_title": "t", "frame_classes": ["foldedForm"],
           "frame_attributes": ["3D"], "vertices_coords": coords.tolist(), "faces_vertices": faces.tolist(),
           "edges_vertices": [list(k) for k in keys], "edges_assignment": assignment,
           "edges_foldAngle": [float(a) if s != "B" else 0.0 for a, s in zip(angles, assignment)]}
    with open(path, "w") as fh:
        json.dump(doc, fh)


# ---- measurement ----
def _best(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def _floor(nv, ne, nf, rng):
    """Seconds to format this file's numbers alone (repr for doubles, %d for ints)."""
    doubles = rng.normal(size=3 * nv + 2 * ne).tolist()
    ints = rng.integers(0, nv, size=2 * ne + 3 * nf + 2 * nv).tolist()
    t0 = time.perf_counter()
    ("%r," * len(doubles)) % tuple(doubles)
    ("%d," * len(ints)) % tuple(ints)
    return time.perf_counter() - t0


def run(sizes, old_max, repeat):
    design = miura()
    state = NumericMechanism(design).state(0.3)
    rng = np.random.default_rng(0)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        target = pathlib.Path(tmp) / "bench.fold"
        for n in sizes:
            pattern = pattern_for(design, 1.0 / n, n, n)
            build, y = _best(lambda: mechanism_deformation(pattern, state), repeat)
            write, _ = _best(lambda: write_fold(target, pattern, y, warn=False), repeat)
            size = target.stat().st_size
            document, doc = _best(lambda: fold_export._document(pattern, [("t", y)], "t", False, None, None), repeat)
            nv, ne, nf = len(doc["vertices_coords"]), len(doc["edges_vertices"]), len(doc["faces_vertices"])
            row = {"cells": f"{n} x {n}", "vertices": nv, "edges": ne, "faces": nf, "bytes": size,
                   "build_s": build, "write_s": write, "document_s": document, "text_s": write - document,
                   "floor_s": _floor(nv, ne, nf, rng), "vertices_per_s": nv / write}
            row["write_over_build"] = write / build
            row["write_over_floor"] = write / row["floor_s"]
            if n <= old_max:
                old, _ = _best(lambda: old_write_fold(target, pattern, y), 1)
                row["old_write_s"] = old
                row["old_over_new"] = old / write
            rows.append(row)
            print(json.dumps(row), flush=True)
    return rows


def machine():
    info = {"python": platform.python_version(), "numpy": np.__version__, "cpus": os.cpu_count(),
            "processor": platform.processor() or platform.machine()}
    try:
        with open("/proc/cpuinfo") as fh:
            info["cpu"] = next(line.split(":", 1)[1].strip() for line in fh if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return info


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[16, 32, 64, 128, 256],
                        help="cells per side n (vertices (2n + 1)^2); default: %(default)s")
    parser.add_argument("--old-max", type=int, default=32, help="largest n for the old writer; default: %(default)s")
    parser.add_argument("--repeat", type=int, default=3, help="best of this many runs; default: %(default)s")
    parser.add_argument("--json", default=None, help="also write the results to this JSON file")
    args = parser.parse_args(argv)
    result = {"machine": machine(), "rows": run(args.sizes, args.old_max, args.repeat)}
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
