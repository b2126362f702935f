"""Persistent on-disk cache: derived graph nodes and exact-tier verdicts, data only.

Layout: ``$ORIGAMI_SYM_CACHE`` (else ``~/.cache/origami-sym``) / ``<key>`` / one JSON file
per graph node (``node-<name>.json``) and ``verify.json`` (exact-tier results). The key
is the design signature together with the Hessians and the engine fingerprint (a hash
of the package's own source files), so a code change makes old entries unreachable.

Safety (issue 11, Security 2):

* entries are JSON read back by :mod:`origami_sym.tensors.serial` (tagged lists,
  canonical-form checks, a whitelist reader for exact numbers): no pickle, no eval;
* a directory that is not owned by the current user, or is group/world-writable, is
  refused with a one-line warning and the run continues uncached: only the user can
  write entries, so the cache is as trusted as the user's own files;
* every file carries its key, its name, the tower fingerprint of the design and a
  SHA-256 of its payload; a corrupt, truncated, foreign or non-canonical entry is
  deleted and recomputed, never used. (The checksum detects damage; it is not a
  signature: a well-formed entry with wrong values written by the owner cannot be told
  apart, hence the ownership rule. ``--no-cache`` recomputes everything.)
* writes are atomic (temporary file + rename) and never fatal: a read-only or full
  cache directory costs speed, not results.
"""

from __future__ import annotations

import hashlib
import json
import os
import pathlib
import re
import stat
import sys
import tempfile
from functools import lru_cache

from origami_sym.tensors import serial

FORMAT = "origami-sym-cache/2"
_NAME = re.compile(r"[A-Za-z0-9_.-]{1,64}\Z")
_warned: set = set()


def cache_dir() -> pathlib.Path:
    return pathlib.Path(os.environ.get("ORIGAMI_SYM_CACHE") or pathlib.Path.home() / ".cache" / "origami-sym")


def warn_once(message):
    """One line on stderr per distinct problem (the cache is optional, the run goes on)."""
    if message not in _warned:
        _warned.add(message)
        print(f"warning: {message}", file=sys.stderr)


def _safe_dir(path: pathlib.Path, create: bool) -> bool:
    """True if ``path`` is a directory owned by this user and not writable by others."""
    try:
        if create:
            path.mkdir(mode=0o700, parents=True, exist_ok=True)
        st = path.stat()
    except OSError as exc:
        if create:
            warn_once(f"cache directory {path} is not usable ({exc.strerror or exc}); running uncached")
        return False
    if not stat.S_ISDIR(st.st_mode):
        warn_once(f"cache path {path} is not a directory; running uncached")
        return False
    if hasattr(os, "getuid") and st.st_uid != os.getuid():
        warn_once(f"cache directory {path} is owned by uid {st.st_uid}, not by you; refusing it, running uncached")
        return False
    if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        warn_once(f"cache directory {path} is group/world-writable (mode {stat.S_IMODE(st.st_mode):o}); "
                  "refusing it, running uncached (chmod go-w to use it)")
        return False
    return True


PACKAGE_ROOT = pathlib.Path(__file__).resolve().parents[1]  # origami_sym/ (not imported: layers point down)


@lru_cache(maxsize=1)
def engine_fingerprint() -> str:
    """SHA-256 over the package's source files (names and bytes; the version lives in __init__.py)."""
    root = PACKAGE_ROOT
    h = hashlib.sha256(FORMAT.encode())
    for path in sorted(root.rglob("*.py")):
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def design_key(design, hessians) -> str:
    from origami_sym.designs.signature import design_signature

    parts = [design_signature(design), repr(hessians), engine_fingerprint()]
    return hashlib.sha256("\x1f".join(parts).encode()).hexdigest()


def engine_key() -> str:
    """The key of entries that depend on the engine only (verdicts of structural identities)."""
    return hashlib.sha256(("structural\x1f" + engine_fingerprint()).encode()).hexdigest()


def tower_fingerprint(tower) -> str:
    """A hash of the tower's levels (name, kind, sign, radicand): stored elements refer to
    levels by number, so they are only meaningful in an identical tower."""
    levels = [[lv.name, lv.kind, lv.sign, serial.encode(lv.D)] for lv in tower.levels]
    return hashlib.sha256(json.dumps(levels, separators=(",", ":")).encode()).hexdigest()


class Entry:
    """The cache files of one key; every method fails soft (None / no write)."""

    def __init__(self, key: str):
        self.key = key
        root = cache_dir()
        self.dir = root / key if _safe_dir(root, create=True) else None
        self._checked = False

    @classmethod
    def for_design(cls, design, hessians=None):
        entry = cls(design_key(design, hessians))
        return entry if entry.dir is not None else None

    def _path(self, name):
        if not _NAME.match(name):
            raise ValueError(f"bad cache file name {name!r}")
        return self.dir / f"{name}.json"

    def read(self, name, tower_fp):
        """The payload stored under ``name`` for this key and tower, or None (bad entries removed)."""
        if self.dir is None or not self.dir.is_dir() or not _safe_dir(self.dir, create=False):
            return None
        path = self._path(name)
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError):
            return None
        try:
            doc = json.loads(text)
            if not isinstance(doc, dict) or doc.get("format") != FORMAT:
                raise serial.SerialError("bad format")
            if doc.get("key") != self.key or doc.get("name") != name or doc.get("tower") != tower_fp:
                raise serial.SerialError("key, name or tower mismatch")
            payload = doc.get("payload")
            if hashlib.sha256(_canonical(payload)).hexdigest() != doc.get("sha256"):
                raise serial.SerialError("checksum mismatch")
            return payload
        except (ValueError, RecursionError):
            self.discard(name)
            return None

    def write(self, name, tower_fp, payload):
        if self.dir is None:
            return
        doc = {"format": FORMAT, "key": self.key, "name": name, "tower": tower_fp,
               "sha256": hashlib.sha256(_canonical(payload)).hexdigest(), "payload": payload}
        try:
            if not self._checked:
                self.dir.mkdir(mode=0o700, exist_ok=True)
                if not _safe_dir(self.dir, create=False):
                    self.dir = None
                    return
                self._checked = True
            fd, tmp = tempfile.mkstemp(dir=self.dir, suffix=".tmp")
            try:
                with os.fdopen(fd, "w", encoding="utf-8") as fh:
                    fh.write(json.dumps(doc, separators=(",", ":")))
                os.replace(tmp, self._path(name))  # atomic: readers never see half a file
            except BaseException:
                pathlib.Path(tmp).unlink(missing_ok=True)
                raise
        except (OSError, ValueError, TypeError, MemoryError) as exc:
            warn_once(f"cannot write the cache in {self.dir} ({getattr(exc, 'strerror', None) or exc}); "
                      "continuing without it")

    def discard(self, name):
        try:
            self._path(name).unlink(missing_ok=True)
        except OSError:
            pass


def _canonical(payload) -> bytes:
    return json.dumps(payload, sort_keys=True, separators=(",", ":")).encode()


# graph nodes ------------------------------------------------------------------------
def load_node(entry: Entry, name: str, tower, stiffness=None):
    """A cached node value decoded into ``tower`` (``stiffness``: the class of "K" entries), or None."""
    fp = tower_fingerprint(tower)
    payload = entry.read(f"node-{name}", fp)
    if payload is None:
        return None
    try:
        return serial.decode(payload, tower, stiffness)
    except (serial.SerialError, RecursionError, TypeError, ValueError):
        entry.discard(f"node-{name}")
        return None


def store_node(entry: Entry, name: str, tower, value) -> None:
    try:
        payload = serial.encode(value)
    except (TypeError, ValueError):  # not a data value (e.g. the mechanism object): not cached
        return
    entry.write(f"node-{name}", tower_fingerprint(tower), payload)
