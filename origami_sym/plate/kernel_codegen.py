"""Write / check ``generated/plate_weak_form.py`` (hooked into ``origami-sym generate [--check]``).

Regenerating derives the density and its derivatives with SymPy (about 40 s of CPU), so the check
first compares the recorded input hash (:func:`origami_sym.plate.weak_form.input_hash`: kernel
version, SymPy version, the derivation's source) and only then regenerates and compares the text
byte for byte.
"""

from __future__ import annotations

import difflib
import os
import pathlib
import tempfile

from origami_sym.plate.weak_form import FILENAME, generate_source, input_hash

__all__ = ["FILENAME", "diff", "write"]


def write(directory) -> pathlib.Path:
    directory = pathlib.Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / FILENAME
    text = generate_source()
    fd, tmp = tempfile.mkstemp(prefix=f".{FILENAME}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        pathlib.Path(tmp).unlink(missing_ok=True)
        raise
    return path


def recorded_hash(path) -> str | None:
    try:
        with open(path, encoding="utf-8") as fh:
            for _ in range(8):
                line = fh.readline()
                if line.startswith("# input-hash: sha256:"):
                    return line.split(":", 2)[2].strip()
    except FileNotFoundError:
        return None
    return None


def diff(directory, full=True) -> str:
    """'' when the committed kernel is up to date; else a unified diff (or a one-line reason)."""
    path = pathlib.Path(directory) / FILENAME
    if not path.exists():
        return f"missing {path}: run `origami-sym generate`\n"
    if recorded_hash(path) != input_hash():
        return f"stale {path}: the derivation changed (input hash differs); run `origami-sym generate`\n"
    if not full:
        return ""
    old = path.read_text(encoding="utf-8")
    new = generate_source()
    if old == new:
        return ""
    return "".join(difflib.unified_diff(old.splitlines(keepends=True), new.splitlines(keepends=True),
                                        fromfile=f"{path} (on disk)", tofile=f"{path} (regenerated)"))
