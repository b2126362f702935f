"""Output locations that are checked before any work and written so nothing is lost or mixed.

Stdlib only (bottom layer, beside :mod:`origami_sym.errors`). Three tools:

* :func:`check_output_dir` / :func:`check_output_file`: refuse, before computing, an empty
  path, an existing file where a directory is wanted (or the reverse), a location whose nearest
  existing ancestor is not a writable directory, and pseudo file systems (``/proc``); the test
  is a real probe (a temporary directory created and removed), not ``os.access``, which
  answers yes to root even where nothing can be created.
* :class:`StagedDirectory`: a command writes its files into a temporary sibling directory
  and :meth:`StagedDirectory.publish` moves them into place at the end. Only the files the
  command owns are replaced (never other files of the directory, so ``--out .`` is safe), owned
  files it did not produce this time are removed (no stale ``mode.png`` beside a new
  ``mode.npz``), and a failed run leaves nothing behind.
* :func:`atomic_write_text` / :func:`atomic_write_bytes`: a single file through a temporary
  sibling and ``os.replace``.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
from pathlib import Path

from origami_sym.errors import OutputError

#: file systems whose entries are not files (writing there is never what the user means)
_PSEUDO = ("/proc", "/sys", "/dev")


def _path(path, what) -> Path:
    if path is None or not str(path).strip():
        raise OutputError(f"{what}: empty path; name a directory, e.g. {what} results/")
    if "\x00" in str(path):
        raise OutputError(f"{what}: the path contains a NUL character")
    p = Path(path).expanduser()
    absolute = Path(os.path.abspath(p))
    for root in _PSEUDO:
        if absolute == Path(root) or Path(root) in absolute.parents:
            raise OutputError(f"{what} {path}: {root} is a pseudo file system, not a place for output files")
    return p


def _nearest_existing(p: Path) -> Path:
    q = Path(os.path.abspath(p))
    while not q.exists():
        q = q.parent
    return q


def _probe(directory: Path, what, path):
    """Create and remove a temporary directory in ``directory``: the only sure writability test."""
    if not directory.is_dir():
        raise OutputError(f"{what} {path}: {directory} is an existing file, not a directory")
    try:
        os.rmdir(tempfile.mkdtemp(prefix=".origami-sym-probe-", dir=directory))
    except OSError as exc:
        raise OutputError(f"{what} {path}: cannot create files in {directory} ({exc.strerror or exc})") from None


def check_output_dir(path, what="--out") -> Path:
    """The output directory ``path``, after proving it can be created or written (see module doc)."""
    p = _path(path, what)
    if p.exists() and not p.is_dir():
        raise OutputError(f"{what} {path}: is an existing file, not a directory")
    _probe(_nearest_existing(p), what, path)
    return p


def check_output_file(path, what="--output") -> Path:
    """The output file ``path``: not a directory, in a directory that can be created or written."""
    p = _path(path, what)
    if p.is_dir():
        raise OutputError(f"{what} {path}: is an existing directory, not a file")
    _probe(_nearest_existing(p.parent), what, path)
    return p


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_write_with(path, write) -> Path:
    """``write(tmp)`` fills a temporary sibling of ``path`` (any writer that takes a file name:
    parquet, VTU, a figure), which then replaces ``path``; a failure leaves nothing behind."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes the file private; outputs get the usual mode
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return path


def atomic_write_bytes(path, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary sibling and ``os.replace``."""
    return atomic_write_with(path, lambda tmp: Path(tmp).write_bytes(data))


def atomic_write_text(path, text: str) -> Path:
    """UTF-8 text with ``\\n`` line ends, atomically (see :func:`atomic_write_bytes`)."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def _finite_or_none(obj):
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite_or_none(v) for v in obj]
    if hasattr(obj, "tolist") and not isinstance(obj, (str, bytes)):  # NumPy scalars and arrays
        return _finite_or_none(obj.tolist())
    return obj


def json_dumps(obj, indent=1) -> str:
    """JSON text with every non-finite float as ``null`` (never a bare NaN/Infinity, which is not
    JSON); ``allow_nan=False`` guards the conversion."""
    return json.dumps(_finite_or_none(obj), indent=indent, allow_nan=False)


class StagedDirectory:
    """Files written into a temporary sibling of ``target`` and moved into place by :meth:`publish`.

    ``owned`` is a predicate on file names: the names this command writes. Use as a context
    manager: leaving it with an exception removes the staging directory unless ``keep_on_error``
    (then it stays, and :attr:`path` says where).
    """

    def __init__(self, target, owned, what="--out", keep_on_error=False):
        self.target = check_output_dir(target, what)
        self.owned = owned
        self.keep_on_error = keep_on_error
        parent = Path(os.path.abspath(self.target)).parent
        # the ancestors this command creates, removed again if it fails (a failed run leaves nothing)
        self._created = [p for p in (parent, *parent.parents) if not p.exists()]
        parent.mkdir(parents=True, exist_ok=True)
        self.path = Path(tempfile.mkdtemp(prefix=f"{self.target.name or 'out'}.partial-", dir=parent))
        self.replaced: list[str] = []
        self.removed: list[str] = []

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None and self.path.exists():
            if self.keep_on_error and any(self.path.iterdir()):
                return False
            shutil.rmtree(self.path, ignore_errors=True)
            for directory in self._created:  # innermost first
                try:
                    directory.rmdir()
                except OSError:
                    break
        return False

    def publish(self) -> Path:
        """Move the staged files into ``target``; records :attr:`replaced` and :attr:`removed`."""
        target = self.target
        if not target.exists():
            os.replace(self.path, target)  # one atomic rename: the whole directory appears at once
            return target
        new = {p.name for p in self.path.iterdir()}
        for old in sorted(target.iterdir()):
            if old.is_file() and self.owned(old.name) and old.name not in new:
                old.unlink()
                self.removed.append(old.name)
        for name in sorted(new):
            dest = target / name
            if dest.exists():
                self.replaced.append(name)
            os.replace(self.path / name, dest)
        self.path.rmdir()
        return target

    def summary(self) -> str:
        """'' or a sentence saying which files of an existing directory were replaced or removed."""
        parts = []
        if self.replaced:
            parts.append("replaced " + ", ".join(self.replaced))
        if self.removed:
            parts.append("removed stale " + ", ".join(self.removed))
        return f"{'; '.join(parts)} in {self.target}" if parts else ""


__all__ = ["StagedDirectory", "atomic_write_bytes", "atomic_write_text", "check_output_dir", "check_output_file",
           "json_dumps"]
