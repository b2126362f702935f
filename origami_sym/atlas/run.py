"""``sweep(...)``: the design-space atlas of a preset family in one call (issue 14).

Parses the family and the parameter axes, validates the output directory before computing,
runs the chunks (:mod:`origami_sym.atlas.engine`), assembles ``DIR/table.parquet`` (one row per
design and theta, in design order) and the atlas figures, and returns a :class:`SweepResult`.
``DIR/sweep.json`` records the configuration key: ``resume=True`` continues a sweep only with
the same configuration (anything else is refused with the reason).
"""

from __future__ import annotations

import json
import os
import pathlib
import tempfile
import time
from dataclasses import dataclass

import numpy as np

from origami_sym.atlas.engine import SweepError, _write_atomic, chunks, execute, require
from origami_sym.atlas.evaluate import EvalConfig
from origami_sym.atlas.family import parse_family
from origami_sym.atlas.samples import parse_param, points

MANIFEST = "sweep.json"


@dataclass
class SweepResult:
    table: object  # pandas.DataFrame
    directory: pathlib.Path
    summary: dict


def _check_quantities(names):
    from origami_sym.codegen.parametric_families import QUANTITY_DOC
    from origami_sym.kinematics.quantities import check_public

    check_public([n for n in names if n not in QUANTITY_DOC])
    if "interval" in names:
        raise SweepError("'interval' is always in the table (theta_minus, theta_plus); drop it from --quantity")


def _prepare_dir(out, key, resume, total):
    out = pathlib.Path(out)
    if out.exists() and not out.is_dir():
        raise SweepError(f"output {out} exists and is not a directory")
    chunk_dir = out / "chunks"
    try:
        chunk_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise SweepError(f"cannot create the output directory {out}: {exc.strerror}") from None
    if not os.access(out, os.W_OK):
        raise SweepError(f"output directory {out} is not writable")
    manifest = out / MANIFEST
    if manifest.exists():
        try:
            old = json.loads(manifest.read_text())
        except (OSError, ValueError):
            old = {}
        if not resume:
            raise SweepError(f"{out} already holds a sweep ({MANIFEST}); pass --resume to continue it or "
                             "choose an empty directory")
        if old.get("config_key") != key:
            raise SweepError(f"--resume: {out} holds a sweep with another configuration (family, thetas, "
                             "quantities or options differ); use a new directory")
    elif any(chunk_dir.iterdir()):
        raise SweepError(f"{chunk_dir} holds files but no {MANIFEST}; choose an empty directory")
    _write_text(manifest, json.dumps({"config_key": key, "designs": total}, indent=1) + "\n")
    return out, chunk_dir


def _write_text(path, text):
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    with os.fdopen(fd, "w", encoding="utf-8") as fh:
        fh.write(text)
    os.replace(tmp, path)


def sweep(family, params=(), theta=None, theta_fraction=(), quantities=(), out="sweep_out", samples=None,
          seed=0, workers=None, scheduler=None, resume=False, chunk_size=256, verify=False, soft_mode=None,
          figures=True, progress=True, _fault=None) -> SweepResult:
    """Sweep a preset family over its free parameters; returns the table, directory and summary.

    ``family``: e.g. ``"miura(l=1, w=W, alpha=A, fold=F)"``; ``params``: ``["A=1.2:2.0:64",
    "F=0.1:1.2:64", "W=1"]`` (grids) or ranges with ``samples=N, seed=S``; ``theta``: absolute
    values, ``theta_fraction``: fractions of (theta-, theta+) (default: ``theta=[0]``);
    ``quantities``: extra columns by their ``eval`` names; ``workers``: 0 = in-process, None =
    one per core on a LocalCluster; ``scheduler``: address of an existing Dask cluster.

    >>> r = sweep("miura(alpha=A)", ["A=2.0,2.2"], theta=[0.1], out=_doctest_dir(), workers=0,
    ...           figures=False, progress=False)
    >>> list(r.table["valid"]), bool(r.table["nu"].lt(0).all())
    ([True, True], True)
    """
    require("pandas")
    require("pyarrow")
    t0 = time.perf_counter()
    spec = parse_family(family)
    axes = [parse_param(p) for p in params]
    pts = points(axes, spec.free, samples=samples, seed=seed)
    if theta is None and not theta_fraction:
        theta = [0.0]
    theta = tuple(float(t) for t in (theta or ()))
    fractions = tuple(float(f) for f in theta_fraction)
    if not all(np.isfinite(theta)) or not all(np.isfinite(fractions)):
        raise SweepError("theta values and fractions must be finite")
    quantities = tuple(dict.fromkeys(quantities))
    _check_quantities(quantities)
    if soft_mode is not None and soft_mode not in ("bend", "twist", "mixed"):
        raise SweepError(f"--soft-mode must be bend, twist or mixed, got {soft_mode!r}")
    if workers is not None and (int(workers) != workers or workers < 0):
        raise SweepError(f"--workers must be a non-negative integer, got {workers!r}")
    if not 1 <= int(chunk_size) <= 1_000_000:
        raise SweepError(f"--chunk-size must be between 1 and 1000000, got {chunk_size}")
    config = EvalConfig(spec, theta, fractions, quantities, bool(verify), soft_mode, dict(_fault or {}))
    n_designs = len(next(iter(pts.values()))) if pts else 1
    out, chunk_dir = _prepare_dir(out, config.key(), resume, n_designs)
    todo_all = chunks(pts, config, int(chunk_size))
    done = {p.stem for p in chunk_dir.glob("*.parquet")}
    todo = [(k, b) for k, b in todo_all if k not in done]
    execute(config, todo, chunk_dir, workers=workers, scheduler=scheduler, progress=progress)
    table = _assemble(out, chunk_dir, [k for k, _ in todo_all])
    t_table = time.perf_counter()
    figure_paths = []
    if figures:
        from origami_sym.atlas.atlas import atlas_figures

        figure_paths = atlas_figures(table, spec, out)
    summary = _summary(table, spec, out, figure_paths, len(todo_all), len(todo_all) - len(todo),
                       t_table - t0, time.perf_counter() - t0)
    _write_text(out / "summary.json", json.dumps(summary, indent=1) + "\n")
    return SweepResult(table, out, summary)


def _assemble(out, chunk_dir, keys):
    import pandas as pd

    frames = [pd.read_parquet(chunk_dir / f"{k}.parquet", engine="pyarrow") for k in keys]
    table = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    table = table.sort_values(["design_index", "theta_index"], kind="stable").reset_index(drop=True)
    _write_atomic(table, out / "table.parquet")
    return table


def _summary(table, spec, out, figures, n_chunks, n_skipped, seconds_table, seconds_total):
    first = table[table["theta_index"] == 0]
    reasons = first.loc[~first["valid"], "reason"].value_counts().to_dict()
    inside = table[table.get("inside", table["valid"])]
    failed = int((first["error"] != "").sum())
    out_summary = {
        "family": spec.text, "parametric_family": spec.family, "free_parameters": list(spec.free),
        "designs": int(len(first)), "rows": int(len(table)), "valid": int(first["valid"].sum()),
        "invalid_by_reason": {str(k): int(v) for k, v in sorted(reasons.items())},
        "uncertified_intervals": int((first["valid"] & (first["reason"] != "")).sum()),
        "failed_designs": failed, "chunks": n_chunks, "chunks_resumed": n_skipped,
        "table": str(out / "table.parquet"), "figures": [str(p) for p in figures],
        "seconds": {"table": round(seconds_table, 3), "total": round(seconds_total, 3)},
    }
    if "nu" in inside and len(inside):
        out_summary["auxetic_rows"] = int((inside["nu"] < 0).sum())
        out_summary["non_auxetic_rows"] = int((inside["nu"] > 0).sum())
    return out_summary


def _doctest_dir():
    return tempfile.mkdtemp(prefix="osym_sweep_doctest_")
