"""FOLD writing speed against the cost of building what is written, old writer against new.

For each design (default: the Eggbox of the README's study, and the Miura, which also gets its
flat crease pattern) and level k (l = 2^-k, the study's domain and bend mode), in one process:

* "recovery": ``recover(mode, 2^-k, keep=True)``, the construction of Sec. 4.2 with its energies
  and error measures - what ``recovery --fold-dir`` writes the files of;
* "rigid": ``mechanism_deformation`` of the same pattern (one rigid mechanism state, theta = 0.3):
  the cheapest way to build that many vertices;
* "file": ``write_fold`` of the deformed state (one file, one state);
* "level set": the files ``recovery --fold-dir`` writes for the level (``recovery.study._write_fold``:
  reference, deformed, both as frames and, for developable designs, the crease pattern);
* new writer (this tree: orjson text) and old writer (commit 189e9e6: CPython %r / %d text, the
  edge angles with components last, no topology cache), the old one swapped into
  ``fold_export`` for the measurement; the old and new files are checked to hold the same values
  (coordinates and indices exactly, angles to 1e-12 degrees: the two angle codes round differently).

Best of --repeat runs (the old writer: 1 run), wall and CPU seconds (user + system of this
process: the cost, which other jobs on a shared machine change far less than the wall time);
the mode's one-time setup (base line, auxiliary ODE) is done before the first level, as in
benchmarks/RECOVERY.md. Each timed write starts without the kept grid topology and mesh text
and without the previous run's file (removed untimed: replacing a file frees the old one's
pages, 0.2 s of system time at level 7, a cost of the earlier run). Load average (1, 5, 15 min)
before and after each row.

    python3 benchmarks/fold_write.py [--levels 3 4 5 6 7] [--old-max 6] [--json out.json]
    python3 benchmarks/fold_write.py --designs eggbox --levels 6 7 --old-max 0 --repeat 5   # < 1 min
    python3 benchmarks/fold_write.py ... --tree /tmp/base    # the package of another checkout
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import pathlib
import shutil
import sys
import tempfile
import time

import numpy as np
import orjson
from machine import describe

ROOT = pathlib.Path(__file__).resolve().parents[1]
if "--tree" in sys.argv[:-1]:  # before the imports below: time another checkout's package (a baseline)
    ROOT = pathlib.Path(sys.argv[sys.argv.index("--tree") + 1]).resolve()
sys.path.insert(0, str(ROOT))

from origami_sym import api  # noqa: E402
from origami_sym.barhinge import fold_export, fold_grid  # noqa: E402
from origami_sym.barhinge.fold import write_fold  # noqa: E402
from origami_sym.barhinge.pattern import mechanism_deformation  # noqa: E402
from origami_sym.errors import FoldError  # noqa: E402
from origami_sym.kinematics.numeric import NumericMechanism  # noqa: E402
from origami_sym.recovery.sequence import recover  # noqa: E402
from origami_sym.recovery.study import _write_fold  # noqa: E402


# ---- the baseline: the writer of origami-sym 189e9e6 (text by CPython's %r / %d) ----
def _old_signed_angle(d, n, m):
    sine = np.einsum("...k,...k->...", d, np.cross(n, m)) / np.linalg.norm(d, axis=-1)
    return -np.arctan2(sine, np.einsum("...k,...k->...", n, m))


def old_edge_angles(topology, y):
    y = np.asarray(y, dtype=float)
    x00, x10, x01, x11 = y[:-1, :-1], y[1:, :-1], y[:-1, 1:], y[1:, 1:]
    n_tri1 = np.cross(x10 - x00, x01 - x00)
    n_tri2 = np.cross(x11 - x10, x01 - x10)
    n1, n2 = topology.shape
    slots = np.zeros((n1, n2, 3))
    slots[1:-1, :-1, 0] = _old_signed_angle(y[1:-1, :-1] - y[1:-1, 1:], n_tri1[1:], n_tri2[:-1])
    slots[:-1, 1:, 1] = _old_signed_angle(x01 - x10, n_tri1, n_tri2)
    slots[:-1, 1:-1, 2] = _old_signed_angle(y[1:, 1:-1] - y[:-1, 1:-1], n_tri1[:, 1:], n_tri2[:, :-1])
    return np.degrees(slots[topology.mask])


def _old_array_text(block):
    if block.dtype.kind in "US":
        return json.dumps(block.tolist(), separators=(",", ":"))[1:-1]
    if block.dtype.kind == "f" and not np.all(np.isfinite(block)):
        raise FoldError("FOLD arrays must hold finite numbers (JSON has no NaN or Infinity)")
    item = "%d" if block.dtype.kind in "biu" else "%r"
    row = item if block.ndim == 1 else "[" + ",".join([item] * block.shape[1]) + "]"
    return ",".join([row] * len(block)) % tuple(block.ravel().tolist())


def _old_stream(fh, value):
    if isinstance(value, fold_export._Mesh):  # today's document names its mesh arrays; 189e9e6 held them
        value = value.array()
    if isinstance(value, np.ndarray):
        fh.write("[")
        for k in range(0, len(value), fold_export.CHUNK):
            fh.write(("," if k else "") + _old_array_text(value[k:k + fold_export.CHUNK]))
        fh.write("]")
    elif isinstance(value, dict):
        fh.write("{")
        for n, (key, item) in enumerate(value.items()):
            fh.write(("," if n else "") + json.dumps(key) + ":")
            _old_stream(fh, item)
        fh.write("}")
    elif isinstance(value, list) and value and isinstance(value[0], dict):
        fh.write("[")
        for n, item in enumerate(value):
            fh.write("," if n else "")
            _old_stream(fh, item)
        fh.write("]")
    else:
        fh.write(json.dumps(value, separators=(",", ":"), allow_nan=False))


def _old_write(path, doc, warn):
    path = fold_export._check_target(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as fh:
            _old_stream(fh, doc)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
    return path


@contextlib.contextmanager
def old_writer():
    saved = fold_export._write, fold_export.edge_angles, fold_export.grid_topology
    fold_export._write, fold_export.edge_angles = _old_write, old_edge_angles
    fold_export.grid_topology = fold_grid.grid_topology.__wrapped__
    try:
        yield
    finally:
        fold_export._write, fold_export.edge_angles, fold_export.grid_topology = saved


# ---- measurement ----
def _best(fn, repeat, setup=None):
    """(best wall seconds, best CPU seconds of this process: user + system, which other jobs on
    a shared machine barely change), the last result; ``setup`` runs untimed before each run."""
    wall, cpu = [], []
    for _ in range(repeat):
        if setup is not None:
            setup()
        t0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return (min(wall), min(cpu)), out


def _cold():
    """Forget the kept grid topology and mesh text: each timed write pays for them, as the first
    file of a level does."""
    fold_grid.grid_topology.cache_clear()
    fold_export._mesh_text.cache_clear()


def _fresh(*paths):
    """Remove the previous run's output (untimed): replacing an existing file makes the kernel
    free the old one's pages inside os.replace (0.2 s of system time for a 250 MB level-7 file),
    a cost of the earlier run, not of writing; a study writes into a new directory."""
    for path in paths:
        if path.is_dir():
            shutil.rmtree(path)
        else:
            path.unlink(missing_ok=True)


def _writes(directory, k, arrays, label, repeat):
    """Seconds for one file (the deformed state) and for the level's set of files, each from cold
    (no kept grid topology or mesh text) and into a directory without the previous run's files."""
    target = directory / "deformed.fold"
    one = _best(lambda: write_fold(target, arrays["pattern"], arrays["y"], warn=False), repeat,
                setup=lambda: (_cold(), _fresh(target)))[0]
    files = _best(lambda: _write_fold(directory / "set", k, arrays, label), repeat,
                  setup=lambda: (_cold(), _fresh(directory / "set")))[0]
    size = sum(p.stat().st_size for p in (directory / "set").iterdir())
    return one, files, size


def _agree(a, b):
    """Same content, except that angles may differ in the last bits (the two edge-angle codes
    sum in different orders): coordinates and indices must match exactly."""
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_agree(a[k], b[k]) if "Angle" in k or k == "file_frames" else a[k] == b[k]
                                            for k in a)
    if isinstance(a, list) and a and isinstance(a[0], dict):
        return len(a) == len(b) and all(_agree(x, y) for x, y in zip(a, b))
    return np.allclose(a, b, rtol=0, atol=1e-12)


def _same_values(a, b):
    return _agree(orjson.loads(a.read_bytes()), json.loads(b.read_text()))


def run(designs, levels, old_max, repeat):
    rows = []
    for name in designs:
        design = api.design(f"{name}()")
        mode = api.soft_mode(design, "bend", n=(21, 21))
        state = NumericMechanism(design).state(0.3)
        recover(mode, 2.0 ** -min(levels))  # the one-time setup (base line, auxiliary ODE), as in RECOVERY.md
        for k in levels:
            load_before = list(os.getloadavg())
            recovery, r = _best(lambda: recover(mode, 2.0**-k, keep=True), repeat)
            arrays = r["arrays"]
            pattern = arrays["pattern"]
            rigid, _ = _best(lambda: mechanism_deformation(pattern, state), repeat)
            row = {"design": name, "level": k, "vertices": r["vertices"], "recovery_s": recovery, "rigid_s": rigid}
            # each *_s entry is [wall, cpu] seconds; the ratios are of CPU seconds
            with tempfile.TemporaryDirectory() as tmp:
                new_dir, old_dir = pathlib.Path(tmp) / "new", pathlib.Path(tmp) / "old"
                new_dir.mkdir()
                old_dir.mkdir()
                row["file_s"], row["set_s"], row["set_bytes"] = _writes(new_dir, k, arrays, name, repeat)
                row["set_files"] = len(list((new_dir / "set").iterdir()))
                if k <= old_max:
                    with old_writer():
                        row["old_file_s"], row["old_set_s"], _ = _writes(old_dir, k, arrays, name, 1)
                    if k == min(levels):
                        assert all(_same_values(new_dir / "set" / p.name, old_dir / "set" / p.name)
                                   for p in (new_dir / "set").iterdir()), "old and new files differ in value"
            row["file_over_recovery"] = row["file_s"][1] / recovery[1]
            row["set_over_recovery"] = row["set_s"][1] / recovery[1]
            row["file_over_rigid"] = row["file_s"][1] / rigid[1]
            if "old_file_s" in row:
                row["old_over_new_file"] = row["old_file_s"][1] / row["file_s"][1]
                row["old_over_new_set"] = row["old_set_s"][1] / row["set_s"][1]
            row["load_average"] = [load_before, list(os.getloadavg())]
            rows.append(row)
            print(json.dumps(row), flush=True)
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--designs", nargs="+", default=["eggbox", "miura"], help="default: %(default)s")
    parser.add_argument("--levels", type=int, nargs="+", default=[3, 4, 5, 6, 7], help="default: %(default)s")
    parser.add_argument("--old-max", type=int, default=6, help="largest level for the old writer; default: %(default)s")
    parser.add_argument("--repeat", type=int, default=5, help="best of this many runs; default: %(default)s")
    parser.add_argument("--tree", default=None, help="import origami_sym from this checkout (default: this one)")
    parser.add_argument("--json", default=None, help="also write the results to this JSON file")
    args = parser.parse_args(argv)
    result = {"machine": describe("numpy", "orjson"),
              "tree": str(ROOT), "rows": run(args.designs, args.levels, args.old_max, args.repeat)}
    print(f"tree {ROOT}\n| design | level | vertices | recovery wall / CPU s | file wall / CPU s | file / recovery (CPU) | "
          "set wall / CPU s | set / recovery | load (1, 5, 15 min) before -> after |\n|---|---|---|---|---|---|---|---|---|")
    for r in result["rows"]:
        print(f"| {r['design']} | {r['level']} | {r['vertices']:,} | {r['recovery_s'][0]:.3f} / {r['recovery_s'][1]:.3f} | "
              f"{r['file_s'][0]:.3f} / {r['file_s'][1]:.3f} | {r['file_over_recovery']:.2f} | {r['set_s'][0]:.3f} / "
              f"{r['set_s'][1]:.3f} | {r['set_over_recovery']:.2f} | "
              f"{' '.join(f'{x:.1f}' for x in r['load_average'][0])} -> {' '.join(f'{x:.1f}' for x in r['load_average'][1])} |")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
