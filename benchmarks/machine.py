"""The machine a benchmark ran on: one description shared by every script in ``benchmarks/``.

Each script records it next to its numbers (results JSON, tables), so a reader can tell what a
time means: the CPU model and count, the memory, the load average when the run started (the
machine is shared: timings under load are upper bounds) and the versions of the libraries the
script measures. Read from ``/proc`` and package metadata only; no subprocess, no shell.
"""

from __future__ import annotations

import os
import platform
import sys
from importlib import metadata


def _proc_field(path, key):
    try:
        with open(path, encoding="ascii", errors="replace") as fh:
            return next((line.split(":", 1)[1].strip() for line in fh if line.startswith(key)), None)
    except OSError:
        return None


def _memory():
    total = _proc_field("/proc/meminfo", "MemTotal")  # "24683532 kB"
    try:
        return f"{int(total.split()[0]) / 2**20:.1f} GiB"
    except (AttributeError, ValueError, IndexError):
        return "unknown"


def describe(*packages):
    """A dict of plain values: ``cpu``, ``nproc``, ``memory``, ``platform``, ``python``,
    ``load_average`` (1, 5, 15 min, at the call) and the installed version of each distribution
    named in ``packages`` (``"not installed"`` when it is missing)."""
    info = {"cpu": _proc_field("/proc/cpuinfo", "model name") or platform.processor() or platform.machine(),
            "nproc": os.cpu_count(),
            "memory": _memory(),
            "platform": platform.platform(),
            "python": sys.version.split()[0],
            "load_average": [round(x, 2) for x in os.getloadavg()]}
    for name in packages:
        try:
            info[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            info[name] = "not installed"
    return info


def summary(info):
    """One line for a Markdown report."""
    versions = ", ".join(f"{k} {v}" for k, v in info.items()
                         if k not in ("cpu", "nproc", "memory", "platform", "python", "load_average"))
    load = ", ".join(f"{x:g}" for x in info["load_average"])
    return (f"{info['cpu']}, {info['nproc']} CPUs, {info['memory']} memory, {info['platform']}; "
            f"Python {info['python']}" + (f", {versions}" if versions else "") + f"; load average {load} at the start")
