"""A FOLD write that fails mid-way leaves nothing behind (origami_sym/outputs.py's rule).

The writer streams chunks into a temporary sibling of the target and only an os.replace at the
end makes it the target, so a failure after part of the text reached the disk (a formatting
error, or the file system refusing a write: disk full) must leave no target, or the old one
untouched, and no temporary file. The two failure tests check that part of the text had
really been written when the failure struck (bytes in the temporary file; 39 writes done before
the refused 40th), else they would not test "mid-way".
"""

from __future__ import annotations

import errno
import os

import orjson
import pytest

from origami_sym.barhinge import fold_export
from origami_sym.barhinge.fold import fold_document, write_fold, write_fold_frames
from origami_sym.barhinge.pattern import mechanism_deformation, pattern_for
from origami_sym.kinematics.numeric import NumericMechanism


@pytest.fixture
def miura_state(paper_miura):
    pattern = pattern_for(paper_miura, ell=0.25, M=4, N=3)
    return pattern, mechanism_deformation(pattern, NumericMechanism(paper_miura).state(0.3))


def _temporary_bytes(directory):
    """Total size of the writer's temporary files in ``directory`` (names .<target>.*.tmp)."""
    return sum(p.stat().st_size for p in directory.iterdir() if p.name.endswith(".tmp"))


class _Boom(RuntimeError):
    pass


def _failing_after(monkeypatch, directory, calls, exc):
    """Make fold_export._array_text raise ``exc`` on its ``calls``-th call, recording how many
    bytes the temporary file then held (flushed first: what a crash would leave on disk)."""
    seen = {"calls": 0, "written": None}
    original = fold_export._array_text

    def array_text(block):
        seen["calls"] += 1
        if seen["calls"] == calls:
            seen["written"] = _temporary_bytes(directory)
            raise exc
        return original(block)

    monkeypatch.setattr(fold_export, "CHUNK", 4)  # many chunks: the failure comes after several writes
    monkeypatch.setattr(fold_export, "_array_text", array_text)
    fold_export._mesh_text.cache_clear()  # the mesh text is formatted again with the small chunks
    return seen


@pytest.mark.parametrize("existing", [False, True])
def test_failure_while_formatting_leaves_no_file(tmp_path, monkeypatch, miura_state, existing):
    pattern, y = miura_state
    target = tmp_path / "state.fold"
    if existing:
        target.write_bytes(b"old")
    # a small buffer so the first chunks reach the temporary file before the failure
    real_fdopen = os.fdopen
    monkeypatch.setattr(fold_export.os, "fdopen", lambda fd, mode: real_fdopen(fd, mode, buffering=0))
    seen = _failing_after(monkeypatch, tmp_path, 30, _Boom("formatting failed"))
    with pytest.raises(_Boom, match="formatting failed"):
        write_fold(target, pattern, y, warn=False)
    assert seen["written"] and seen["written"] > 100  # the failure came mid-way, after bytes were on disk
    assert sorted(p.name for p in tmp_path.iterdir()) == (["state.fold"] if existing else [])
    if existing:
        assert target.read_bytes() == b"old"
    fold_export._mesh_text.cache_clear()


class _FullDisk:
    """A binary file whose ``limit``-th write fails as a full disk would (ENOSPC)."""

    def __init__(self, fh, limit):
        self.fh, self.limit, self.writes = fh, limit, 0

    def write(self, data):
        self.writes += 1
        if self.writes == self.limit:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return self.fh.write(data)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.fh.close()
        return False


@pytest.mark.parametrize("existing", [False, True])
def test_failed_file_write_leaves_no_file(tmp_path, monkeypatch, miura_state, existing):
    pattern, y = miura_state
    target = tmp_path / "frames.fold"
    if existing:
        target.write_bytes(b"old")
    real_fdopen = os.fdopen
    opened = []

    def fdopen(fd, mode):
        opened.append(_FullDisk(real_fdopen(fd, mode, buffering=0), limit=40))
        return opened[-1]

    monkeypatch.setattr(fold_export.os, "fdopen", fdopen)
    with pytest.raises(OSError, match=os.strerror(errno.ENOSPC)):
        write_fold_frames(target, pattern, [("a", y), ("b", y + 0.01)], warn=False)
    assert opened and opened[0].writes == 40 and opened[0].fh.closed
    assert sorted(p.name for p in tmp_path.iterdir()) == (["frames.fold"] if existing else [])
    if existing:
        assert target.read_bytes() == b"old"


def test_a_later_write_after_a_failure_is_whole(tmp_path, monkeypatch, miura_state):
    """The failed write left no state behind in the writer: the next file is the full document."""
    pattern, y = miura_state
    _failing_after(monkeypatch, tmp_path, 5, _Boom("x"))
    with pytest.raises(_Boom):
        write_fold(tmp_path / "a.fold", pattern, y, warn=False)
    monkeypatch.undo()
    fold_export._mesh_text.cache_clear()
    text = write_fold(tmp_path / "a.fold", pattern, y, warn=False).read_bytes()
    assert text == orjson.dumps(fold_document(pattern, y))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.fold"]
