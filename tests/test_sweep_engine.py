"""The distributed engine (issue 14 items 3 and 4): a 2-worker LocalCluster with a worker killed
mid-chunk gives the same table as a serial run; a sweep killed with SIGKILL resumes to the same
table as an uninterrupted run. The reference is always the serial in-process run of the same
sweep (pure NumPy per chunk, so the bytes of every value must agree)."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pandas as pd

from origami_sym.atlas import sweep

FAMILY = "miura(l=1, w=W, alpha=A, fold=F)"
PARAMS = ["A=1.2:2.0:8", "F=0.1:1.2:8", "W=1"]


def _serial(tmp_path):
    return sweep(FAMILY, PARAMS, theta_fraction=[0.3], out=tmp_path / "serial", workers=0, chunk_size=8,
                 figures=False, progress=False).table


def test_two_workers_with_a_killed_worker_equal_the_serial_run(tmp_path):
    marker = tmp_path / "killed.txt"
    r = sweep(FAMILY, PARAMS, theta_fraction=[0.3], out=tmp_path / "dask", workers=2, chunk_size=8, figures=False,
              progress=False, _fault={"first_design": 16, "kill_once_marker": str(marker)})
    assert marker.exists()  # a worker really died in the middle of chunk 3
    assert r.summary["chunks"] == 8 and r.summary["failed_designs"] == 0
    pd.testing.assert_frame_equal(r.table, _serial(tmp_path))


def test_kill_and_resume_gives_the_uninterrupted_table(tmp_path):
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "origami_sym.cli", "sweep", FAMILY, *[a for p in PARAMS for a in ("--param", p)],
           "--theta-fraction", "0.3", "--workers", "0", "--chunk-size", "1", "--no-figures", "--no-progress",
           "--quantity", "norm_u", "u", "--out", str(out)]  # 'u' per design via the eval path: slow enough to kill
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 240
    while time.time() < deadline and len(list((out / "chunks").glob("*.parquet"))) < 3:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=60)
    done = len(list((out / "chunks").glob("*.parquet")))
    assert 3 <= done < 64, done  # killed part-way, some chunks on disk
    resumed = sweep(FAMILY, PARAMS, theta_fraction=[0.3], quantities=["norm_u", "u"], out=out, workers=0,
                    chunk_size=1, resume=True, figures=False, progress=False)
    assert resumed.summary["chunks_resumed"] >= done
    fresh = sweep(FAMILY, PARAMS, theta_fraction=[0.3], quantities=["norm_u", "u"], out=tmp_path / "fresh",
                  workers=0, chunk_size=1, figures=False, progress=False)
    pd.testing.assert_frame_equal(resumed.table, fresh.table)
    assert pd.read_parquet(out / "table.parquet").equals(resumed.table)


def test_an_existing_cluster_by_its_scheduler_address(tmp_path):
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        r = sweep(FAMILY, PARAMS, theta_fraction=[0.3], out=tmp_path / "remote", scheduler=cluster.scheduler_address,
                  chunk_size=16, figures=False, progress=False)
    pd.testing.assert_frame_equal(r.table, _serial(tmp_path))
