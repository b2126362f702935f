"""Persistent on-disk cache of derived graph nodes, keyed by (design, quantity set, engine).

One file per (design, Hessians, engine fingerprint) holds every node derived so far;
the nodes share one quadratic tower, so they are stored together. The key includes
a hash of the package's own source files, so any code change makes old entries stale.
Each file carries a SHA-256 of its payload and the full key: a corrupt, truncated or
foreign entry is detected, deleted and rebuilt - never used. (Entries are pickles:
keep the cache directory private, as with any pickle-based cache.)
Directory: $ORIGAMI_SYM_CACHE, else ~/.cache/origami-sym.
"""

from __future__ import annotations

import hashlib
import os
import pathlib
import pickle
import tempfile
from functools import lru_cache

import origami_sym

MAGIC = b"ORIGAMI-SYM-CACHE 1\n"


def cache_dir() -> pathlib.Path:
    return pathlib.Path(os.environ.get("ORIGAMI_SYM_CACHE", pathlib.Path.home() / ".cache" / "origami-sym"))


@lru_cache(maxsize=1)
def engine_fingerprint() -> str:
    root = pathlib.Path(origami_sym.__file__).parent
    h = hashlib.sha256(origami_sym.__version__.encode())
    for path in sorted(root.rglob("*.py")):
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def design_key(design, hessians) -> str:
    parts = [design.label, repr(design.exact_strings()),
             repr(None if design.source is None else [[str(x) for x in t] for t in design.source]),
             repr(hessians), engine_fingerprint()]
    return hashlib.sha256("\x1f".join(parts).encode()).hexdigest()


def load(key: str):
    """The cached node dict for ``key``, or None (missing, corrupt or stale entries are removed)."""
    path = cache_dir() / f"{key}.pkl"
    try:
        blob = path.read_bytes()
    except OSError:
        return None
    try:
        if not blob.startswith(MAGIC):
            raise ValueError("bad magic")
        rest = blob[len(MAGIC):]
        digest, payload = rest[:64].decode(), rest[65:]
        if hashlib.sha256(payload).hexdigest() != digest:
            raise ValueError("checksum mismatch")
        stored_key, values = pickle.loads(payload)
        if stored_key != key:
            raise ValueError("key mismatch")
        return values
    except Exception:
        path.unlink(missing_ok=True)
        return None


def store(key: str, values: dict) -> None:
    directory = cache_dir()
    directory.mkdir(parents=True, exist_ok=True)
    payload = pickle.dumps((key, values), protocol=pickle.HIGHEST_PROTOCOL)
    blob = MAGIC + hashlib.sha256(payload).hexdigest().encode() + b"\n" + payload
    fd, tmp = tempfile.mkstemp(dir=directory, suffix=".tmp")
    with os.fdopen(fd, "wb") as fh:
        fh.write(blob)
    os.replace(tmp, directory / f"{key}.pkl")  # atomic: readers never see half a file
