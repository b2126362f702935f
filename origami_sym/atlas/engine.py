"""Running a sweep: chunks of designs on Dask (or in-process), one result file per chunk, resume.

The designs are cut into chunks of ``chunk_size`` in design order. A chunk's key is the hash of
the evaluation config and the design signatures it holds, so ``DIR/chunks/<key>.parquet`` is
written (atomically: temporary file, then rename) once per completed chunk by the client, and a
sweep started again with ``resume=True`` skips every chunk whose file is there: a killed sweep
loses at most the chunks in flight. A worker that dies mid-chunk costs that chunk only: the
scheduler reruns it on another worker (the LocalCluster's nanny restarts the dead one). A chunk
that raises (not a per-design failure, which the chunk records in its rows) becomes rows with
the error in every design's ``error`` cell.

Execution: ``workers=0`` runs in this process (serial); otherwise a ``dask.distributed``
LocalCluster with ``workers`` single-threaded worker processes (default: one per core), or the
existing cluster at ``scheduler`` (an address such as ``tcp://host:8786``). The per-chunk work
is pure NumPy on the parametric kernels, so results do not depend on where a chunk ran.
"""

from __future__ import annotations

import hashlib
import os
import pathlib
import sys

import numpy as np

from origami_sym.atlas.evaluate import EvalConfig, evaluate_chunk, parameter_signature
from origami_sym.errors import OrigamiSymError
from origami_sym.outputs import atomic_write_with


class SweepError(OrigamiSymError, ValueError):
    """Bad sweep input (output directory, workers, resume state) or a missing optional dependency."""


def require(module, extra="sweep"):
    """A one-line error naming the extra when the optional dependency ``module`` is missing (the
    caller imports it by its fixed name: no module is imported from a computed name here)."""
    import importlib.util

    if importlib.util.find_spec(module) is None:
        raise SweepError(f"origami-sym sweep needs the optional dependency '{module}': "
                         f"pip install 'origami-sym[{extra}]'")


def chunks(points: dict, config: EvalConfig, chunk_size: int) -> list:
    """[(key, block)] in design order; block: free name -> array, plus design_index."""
    names = config.family.free
    n = len(next(iter(points.values()))) if points else 1
    out = []
    for start in range(0, n, chunk_size):
        idx = np.arange(start, min(n, start + chunk_size))
        block = {name: np.asarray(points[name])[idx] for name in names}
        block["design_index"] = idx
        sigs = [parameter_signature(config.family, {v: block[v][i] for v in names}) for i in range(len(idx))]
        key = hashlib.sha256((config.key() + "\n" + "\n".join(sigs)).encode()).hexdigest()[:24]
        out.append((key, block))
    return out


def _maybe_fail(config, block):
    """Fault injection (tests): the worker process dies (os._exit, no cleanup) the first time it
    runs the chunk whose first design is ``fault["first_design"]``; the marker file records it."""
    marker = config.fault.get("kill_once_marker")
    if marker and int(block["design_index"][0]) == config.fault.get("first_design") and not os.path.exists(marker):
        pathlib.Path(marker).write_text(f"killed worker pid {os.getpid()}\n")
        os._exit(17)


def run_chunk(config, key, block):
    """The rows of one chunk as a pandas DataFrame (runs on a worker)."""
    import pandas as pd

    _maybe_fail(config, block)
    try:
        cols = evaluate_chunk(config, block)
    except Exception as exc:  # the whole chunk failed: one row per design, the error recorded
        cols = _failed_rows(config, block, f"{type(exc).__name__}: {exc}")
    return pd.DataFrame(cols)


def _failed_rows(config, block, message):
    n = len(block["design_index"])
    cols = {"design_index": np.asarray(block["design_index"], dtype=np.int64)}
    for name in config.family.free:
        cols[name] = np.asarray(block[name], dtype=float)
    cols.update({"theta_index": np.zeros(n, np.int64), "valid": np.zeros(n, bool), "reason": [""] * n,
                 "error": [message[:500]] * n})
    return cols


def _write_atomic(df, path):
    return atomic_write_with(path, lambda tmp: df.to_parquet(tmp, engine="pyarrow", index=False))


def _progress(total, enabled):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="chunk", file=sys.stderr, desc="sweep", dynamic_ncols=True)


def execute(config, todo, chunk_dir, workers=None, scheduler=None, progress=True):
    """Run the chunks ``todo`` ([(key, block)]) and write DIR/chunks/<key>.parquet for each."""
    bar = _progress(len(todo), progress)
    try:
        if not todo:
            return
        if scheduler is None and workers == 0:
            for key, block in todo:
                _write_atomic(run_chunk(config, key, block), chunk_dir / f"{key}.parquet")
                if bar is not None:
                    bar.update(1)
            return
        require("distributed")
        from distributed import Client, LocalCluster, as_completed

        cluster = None
        if scheduler is None:
            cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                   processes=True, dashboard_address=":0", silence_logs=40)
            client = Client(cluster)
        else:
            client = Client(scheduler, timeout="30s")
        try:
            futures = {client.submit(run_chunk, config, key, block, key=f"sweep-{key}",
                                     pure=False): key for key, block in todo}
            for fut in as_completed(futures):
                key = futures[fut]
                _write_atomic(fut.result(), chunk_dir / f"{key}.parquet")
                if bar is not None:
                    bar.update(1)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    finally:
        if bar is not None:
            bar.close()
