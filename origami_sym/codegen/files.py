"""Writing a generated module to disk (atomically) and diffing it against the file there."""

from __future__ import annotations

import difflib
import os
import pathlib
import re
import tempfile


def write(module, directory) -> pathlib.Path:
    """Write ``module`` as ``directory/<slug>.py``: a temporary file renamed into place, so a
    failure never leaves a half-written module that a later import would run."""
    directory = pathlib.Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / module.filename
    fd, tmp = tempfile.mkstemp(prefix=f".{pathlib.Path(module.filename).stem}.", suffix=".tmp", dir=directory)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(module.source)
        os.chmod(tmp, 0o644)  # mkstemp makes it private; a module is as readable as the source tree
        os.replace(tmp, path)
    except BaseException:
        pathlib.Path(tmp).unlink(missing_ok=True)
        raise
    return path


# the lines that record the SymPy version; generated code never imports SymPy, so a module
# made by another SymPy release is current when everything else agrees
_SYMPY_VERSION_LINE = re.compile(r"^(# sympy-version: |SYMPY_VERSION = ).*$", re.M)


def _without_sympy_version(text):
    return _SYMPY_VERSION_LINE.sub(r"\1<any>", text)


def diff(module, directory, compare_sympy_version=True) -> str:
    """Unified diff from the file on disk to the regenerated text ('' when up to date).

    ``compare_sympy_version=False`` ignores the two lines that record the SymPy version.
    """
    path = pathlib.Path(directory) / module.filename
    try:
        old = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        old = None
    new = module.source
    if old is not None and not compare_sympy_version:
        old, new = _without_sympy_version(old), _without_sympy_version(new)
    if old == new:
        return ""
    a = [] if old is None else old.splitlines(keepends=True)
    return "".join(difflib.unified_diff(a, new.splitlines(keepends=True),
                                        fromfile=f"{path} (on disk{', missing' if old is None else ''})",
                                        tofile=f"{path} (regenerated)"))
