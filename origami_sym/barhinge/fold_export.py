"""FOLD 1.2 export of patterns: one state per file, the flat crease pattern of developable
designs, and several states as ``file_frames`` of one file.

Spec choices (docs/fold.md):

* faces are the two triangles of each panel (:mod:`~origami_sym.barhinge.fold_grid`), panel
  diagonals are flat edges ``"F"`` with ``edges_foldAngle`` 0 (FOLD 1.2); the panel bending
  across a diagonal is stored in ``edges_origamisym:bendAngle`` (degrees, FOLD sign convention,
  = -psi_1 of eq:getBendAngles; 0 on the other edges);
* panel edges are ``"V"`` (angle > 0) or ``"M"`` (< 0) by their signed dihedral angle from
  flat, ``"U"`` if exactly flat, the outline is ``"B"``;
* every frame is a manifold, orientable disk without cuts or joins and says so
  (``frame_attributes``); faces are counterclockwise seen from the side the panel normals
  n_{i,j,1} point to (+e3 for the paper's designs in their Bravais frame);
* custom data: ``vertices_origamisym:ij`` (the (i, j) labels of Fig:oridom),
  ``vertices_origamisym:clamped`` (0/1, optional), ``file_origamisym:pattern`` (l, M, N, t_r:
  enough to rebuild the reference pattern exactly) and ``file_origamisym:model`` (exponents
  and Hessians of a quadratic bar-and-hinge model, optional).

Text: orjson (compiled; doubles in their shortest round-trip form, so a file reads back to
the same bits) formats the arrays in chunks that stream into a temporary file in the target
directory, which replaces the target only when complete (os.replace). orjson writes NaN and
infinity as ``null``, so every number of the document is checked finite before the first byte
is written. :func:`fold_document` builds the same content as a dict (``orjson.dumps(doc)`` is
byte for byte the file).
"""

from __future__ import annotations

import functools
import math
import os
import pathlib
import sys
import tempfile
from dataclasses import dataclass

import numpy as np
import orjson

from origami_sym.barhinge.fold_grid import BOUNDARY, CREASE, DIAGONAL, edge_angles, grid_topology
from origami_sym.barhinge.pattern import Pattern
from origami_sym.errors import FoldError
from origami_sym.version import __version__

CHUNK = 1 << 14  # array rows per orjson.dumps call when streaming (bounds the text held in memory; 2^12-2^14 were
# ~6 % faster than 2^15 and 25 % faster than 2^17 at a million vertices: the chunk stays in the caches)
#: Origami Simulator stores vertex indices in 16-bit index arrays
ORIGAMI_SIMULATOR_VERTEX_LIMIT = 65536
ATTRIBUTES = ["manifold", "orientable", "noCuts", "noJoins"]
DEVELOPABLE_TOLERANCE = 1e-9  # |sum of sector angles - 2 pi| below which a design is developable


def _assignments(kinds, angles, crease=None, diagonal=None):
    """One-letter str array (dtype <U1), set as code points (uint32 viewed as <U1, which the text
    path reads back without conversion). ``crease``, ``diagonal``: the masks, if the caller has them."""
    crease = kinds == CREASE if crease is None else crease
    codes = np.full(len(kinds), ord("U"), dtype=np.uint32)
    codes[kinds == BOUNDARY] = ord("B")
    codes[kinds == DIAGONAL if diagonal is None else diagonal] = ord("F")
    codes[crease & (angles > 0)] = ord("V")
    codes[crease & (angles < 0)] = ord("M")
    return codes.view("<U1")


def _finite_coordinates(y, shape, what):
    y = np.asarray(y, dtype=float)
    if y.shape != tuple(shape) + (3,):
        raise FoldError(f"{what}: vertex positions have shape {y.shape}, the pattern needs {tuple(shape) + (3,)}")
    if not np.all(np.isfinite(y)):
        raise FoldError(f"{what}: vertex positions contain non-finite values")
    return y


@dataclass(frozen=True)
class _Mesh:
    """A mesh array in a document: ``faces``, ``edges`` or ``labels`` (the (i, j) of each vertex,
    i, j = r - 1, c - 1) of the (n1, n2) grid. It is the same in every file of a level, so its
    text is formatted once (:func:`_mesh_text`)."""

    shape: tuple
    name: str

    def array(self):
        if self.name == "labels":
            r, c = np.meshgrid(np.arange(self.shape[0]), np.arange(self.shape[1]), indexing="ij")
            return np.stack([r - 1, c - 1], axis=-1).reshape(-1, 2)
        return getattr(grid_topology(self.shape), self.name)


def _labels_text(shape):
    """The text of the (i, j) labels, [[-1,-1],[-1,0],...]: grid row r repeats the column labels
    with the prefix i = r - 1, so it is joined from the column texts (orjson spends ~60 ns on
    every row of a 2D array, 4x the time of its two numbers; the bytes are the same)."""
    n1, n2 = shape
    columns = [str(c - 1).encode() for c in range(n2)]
    rows = []
    for r in range(n1):
        i = str(r - 1).encode()
        rows.append(b"[" + i + b"," + (b"],[" + i + b",").join(columns) + b"]")
    return b"[" + b",".join(rows) + b"]"


class _Pieces(list):
    """Collects written text as the pieces it came in (a BytesIO would copy it twice more)."""

    write = list.append


@functools.lru_cache(maxsize=3)
def _mesh_text(mesh):
    """The JSON text of one of a grid's three mesh arrays, as a tuple of pieces, kept for the files
    that follow (about 100 MB at a million vertices; the next grid replaces it)."""
    if mesh.name == "labels":
        return (_labels_text(mesh.shape),)
    pieces = _Pieces()
    _stream(pieces, mesh.array())
    return tuple(pieces)


def _angles(topology, y, what):
    with np.errstate(all="ignore"):  # refused below, in one line
        angles = edge_angles(topology, y)
    if not np.all(np.isfinite(angles)):
        raise FoldError(f"{what}: the fold angles are not finite (an edge of zero length, or coordinates so large "
                        "or small that the face normals overflow or underflow)")
    return angles


def folded_frame(topology, y, title):
    """Frame properties of a 3D state ``y`` (n1, n2, 3) (arrays stay NumPy)."""
    angles = _angles(topology, y, title)
    crease, diagonal = topology.kinds == CREASE, topology.kinds == DIAGONAL
    fold = np.where(crease, angles, 0.0)
    bend = np.where(diagonal, angles, 0.0)
    return {"frame_title": title, "frame_classes": ["foldedForm"], "frame_attributes": ["3D"] + ATTRIBUTES,
            "vertices_coords": y.reshape(-1, 3),
            "edges_assignment": _assignments(topology.kinds, fold, crease, diagonal), "edges_foldAngle": fold,
            "edges_origamisym:bendAngle": bend}


def flat_crease_vectors(t_r):
    """The crease vectors of the flat sheet a developable design folds from, or None.

    A degree-4 vertex unfolds to the plane iff its sector angles a_k = angle(t_k, t_k+1) add up to
    2 pi; then t_k^flat = |t_k| (cos phi_k, sin phi_k, 0) with phi_k+1 = phi_k + a_k keeps every
    panel's side lengths and angle (each panel is rigid), turned so that u0^flat = t1 - t3 lies
    along +e1."""
    t = np.asarray(t_r, dtype=float)
    if not np.all(np.isfinite(t)):
        raise FoldError("the crease vectors t_r of the pattern are not finite")
    nxt = np.roll(t, -1, axis=0)
    sector = np.arctan2(np.linalg.norm(np.cross(t, nxt), axis=1), np.einsum("ij,ij->i", t, nxt))
    if abs(sector.sum() - 2 * np.pi) > DEVELOPABLE_TOLERANCE:
        return None
    phi = np.concatenate([[0.0], np.cumsum(sector[:3])])
    flat = np.linalg.norm(t, axis=1)[:, None] * np.stack([np.cos(phi), np.sin(phi), np.zeros(4)], axis=1)
    u = flat[0] - flat[2]
    c, s = u[:2] / np.hypot(u[0], u[1])
    return flat @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def crease_pattern_frame(pattern, topology, title):
    """The flat crease pattern (2D coordinates) with the reference state's fold angles as target
    angles, or None when the design is not developable."""
    flat = flat_crease_vectors(pattern.t_r)
    if flat is None:
        return None
    sheet = Pattern(pattern.ell, pattern.M, pattern.N, flat).reference()
    target = np.where(topology.kinds == CREASE, _angles(topology, pattern.reference(), title), 0.0)
    return {"frame_title": title, "frame_classes": ["creasePattern"], "frame_attributes": ["2D"] + ATTRIBUTES,
            "vertices_coords": sheet[..., :2].reshape(-1, 2),
            "edges_assignment": _assignments(topology.kinds, target), "edges_foldAngle": target}


def model_properties(model):
    """``file_origamisym:model`` for a quadratic :class:`~origami_sym.barhinge.energy.BarHingeModel`."""
    out = {"alpha_s": float(model.alpha_s), "alpha_b": float(model.alpha_b), "alpha_f": float(model.alpha_f)}
    for key, phi in (("stretching_hessian", model.phi_str), ("bending_hessians", model.phi_bend),
                     ("fold_hessian", model.phi_fold)):
        H = getattr(phi, "H", None)
        if H is None:
            name = key.split("_")[0]
            raise FoldError(f"file_origamisym:model: the model's {name} density is not quadratic; only quadratic "
                            "densities (their Hessians) can be saved")
        out[key] = np.asarray(H, dtype=float).tolist()
    return out


def _file_properties(pattern, title, model):
    out = {"file_spec": 1.2, "file_creator": f"origami-sym {__version__}", "file_title": title,
           "file_classes": ["singleModel"],
           "file_origamisym:pattern": {"ell": pattern.ell, "M": pattern.M, "N": pattern.N,
                                       "t_r": np.asarray(pattern.t_r, dtype=float).tolist()}}
    if model is not None:
        out["file_origamisym:model"] = model_properties(model)
    return out


def _clamped(pattern, clamped):
    c = np.asarray(clamped)
    if c.shape not in (pattern.shape, (pattern.shape[0] * pattern.shape[1],)) or c.dtype.kind not in "bui" \
            or not np.all((c == 0) | (c == 1)):
        raise FoldError(f"vertices_origamisym:clamped must be 0/1 (or booleans) per vertex, shape {pattern.shape}; "
                        f"got dtype {c.dtype}, shape {c.shape}")
    return c.reshape(-1).astype(np.int8)


def _assemble(pattern, title, frames, clamped, model):
    """Ordered FOLD content: file metadata, key frame ``frames[0]`` with the mesh, and the other
    frames as file_frames inheriting the mesh (and the vertex labels) from frame 0."""
    key, rest = frames[0], frames[1:]
    doc = _file_properties(pattern, title, model)
    if len(rest) > 1:
        doc["file_classes"] = ["singleModel", "animation"]
    doc.update({k: v for k, v in key.items() if k.startswith("frame_")})
    doc["vertices_coords"] = key["vertices_coords"]
    doc["vertices_origamisym:ij"] = _Mesh(pattern.shape, "labels")
    if clamped is not None:
        doc["vertices_origamisym:clamped"] = _clamped(pattern, clamped)
    doc["edges_vertices"] = _Mesh(pattern.shape, "edges")
    doc.update({k: v for k, v in key.items() if k.startswith("edges_")})
    doc["faces_vertices"] = _Mesh(pattern.shape, "faces")
    if rest:
        doc["file_frames"] = [{"frame_parent": 0, "frame_inherit": True, **f} for f in rest]
    return doc


def _document(pattern, states, title, crease_pattern, clamped, model):
    topology = grid_topology(pattern.shape)
    frames = [folded_frame(topology, _finite_coordinates(y, pattern.shape, t), t) for t, y in states]
    if crease_pattern:
        cp = crease_pattern_frame(pattern, topology, f"{title}: flat crease pattern")
        if cp is not None:
            frames.insert(0, cp)
    return _assemble(pattern, title, frames, clamped, model)


def _plain(value):
    if isinstance(value, _Mesh):
        return value.array().tolist()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_plain(v) for v in value]
    return value


def fold_document(pattern, y, title="origami-sym pattern", clamped=None, model=None):
    """A FOLD 1.2 dict for vertex positions ``y`` (shape pattern.shape + (3,))."""
    return _plain(_document(pattern, [(title, y)], title, False, clamped, model))


def fold_frames_document(pattern, states, title="origami-sym pattern", crease_pattern=True, clamped=None,
                         model=None):
    """One FOLD dict holding several states ``[(frame_title, y), ...]`` of a pattern as frames (the
    same vertex order); with ``crease_pattern`` and a developable design the flat crease pattern
    is the key frame (what Origami Simulator and Rabbit Ear fold from) and the states follow."""
    return _plain(_document(pattern, list(states), title, crease_pattern, clamped, model))


def _letters_text(codes):
    """The text '"B","F",...' of one-letter strings with these code points, as orjson writes a
    list of them, put together as a (n, 4) byte table instead of one str object per edge."""
    table = np.empty((len(codes), 4), dtype=np.uint8)
    table[:, 0] = table[:, 2] = ord('"')
    table[:, 1] = codes
    table[:, 3] = ord(",")
    return memoryview(table.tobytes())[:-1]


def _plain_letters(block):
    """The code points of a 1D array of one-character strings that JSON writes as they are
    (printable ASCII but the quote and the backslash), else None."""
    if block.ndim != 1 or block.dtype != np.dtype("<U1") or not len(block):
        return None
    codes = np.ascontiguousarray(block).view(np.uint32)
    plain = (codes >= 32) & (codes < 127) & (codes != ord('"')) & (codes != ord("\\"))
    return codes if plain.all() else None


def _array_text(block):
    """JSON text (bytes, or a view of them) of the rows of a 1D/2D int, float or str array,
    without the outer brackets. Numbers go through orjson's NumPy path (no Python objects per
    number); the one-letter assignments through :func:`_letters_text`, other strings a list."""
    if block.dtype.kind in "US":
        codes = _plain_letters(block)
        if codes is not None:
            return _letters_text(codes)
        return memoryview(orjson.dumps(block.tolist()))[1:-1]
    return memoryview(orjson.dumps(np.ascontiguousarray(block), option=orjson.OPT_SERIALIZE_NUMPY))[1:-1]


def _stream(fh, value):
    if isinstance(value, _Mesh):
        for piece in _mesh_text(value):
            fh.write(piece)
    elif isinstance(value, np.ndarray):
        fh.write(b"[")
        for k in range(0, len(value), CHUNK):
            if k:  # a separate write, not a concatenation: each chunk's text is copied once, into the file
                fh.write(b",")
            fh.write(_array_text(value[k:k + CHUNK]))
        fh.write(b"]")
    elif isinstance(value, dict):
        fh.write(b"{")
        for n, (key, item) in enumerate(value.items()):
            fh.write((b"," if n else b"") + orjson.dumps(key) + b":")
            _stream(fh, item)
        fh.write(b"}")
    elif isinstance(value, list) and value and isinstance(value[0], dict):
        fh.write(b"[")
        for n, item in enumerate(value):
            fh.write(b"," if n else b"")
            _stream(fh, item)
        fh.write(b"]")
    else:
        fh.write(orjson.dumps(value))


def _check_finite(value, where=""):
    """Refuse NaN and infinity anywhere in the document, naming the property: JSON has neither,
    and orjson would write them as null."""
    if isinstance(value, dict):
        for key, item in value.items():
            _check_finite(item, f"{where}.{key}" if where else key)
    elif isinstance(value, list | tuple):
        for item in value:
            _check_finite(item, where)
    elif isinstance(value, np.ndarray) and value.dtype.kind == "f" and not np.all(np.isfinite(value)) \
            or isinstance(value, float) and not math.isfinite(value):
        raise FoldError(f"FOLD property {where} holds a non-finite number (NaN or infinity; JSON has neither); "
                        "nothing was written")


def _check_target(path):
    path = pathlib.Path(path)
    if path.is_dir():
        raise FoldError(f"cannot write FOLD file {path}: it is a directory")
    if not path.parent.is_dir():
        raise FoldError(f"cannot write FOLD file {path}: directory {path.parent} does not exist")
    return path


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _write(path, doc, warn):
    path = _check_target(path)
    _check_finite(doc)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            _stream(fh, doc)
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp creates 0600; give the file the usual permissions
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
    nv = len(doc["vertices_coords"])
    if warn and nv > ORIGAMI_SIMULATOR_VERTEX_LIMIT:
        print(f"warning: {path.name} has {nv:,} vertices; Origami Simulator stores vertex indices in 16-bit "
              f"arrays and renders files over {ORIGAMI_SIMULATOR_VERTEX_LIMIT:,} vertices wrongly (docs/fold.md)",
              file=sys.stderr)
    return path


def write_fold(path, pattern, y, title="origami-sym pattern", clamped=None, model=None, warn=True, model_info=None):
    """Write one state ``y`` of ``pattern`` as FOLD 1.2 (atomically, streamed). ``model_info``, a
    dict of plain numbers, lists and strings, replaces ``file_origamisym:model`` (a caller that
    records more than the model's exponents and Hessians, e.g. relax's fold convention)."""
    doc = _document(pattern, [(title, y)], title, False, clamped, model)
    if model_info is not None:
        doc["file_origamisym:model"] = model_info
    return _write(path, doc, warn)


def write_fold_frames(path, pattern, states, title="origami-sym pattern", crease_pattern=True, clamped=None,
                      model=None, warn=True):
    """Write :func:`fold_frames_document` (atomically, streamed)."""
    return _write(path, _document(pattern, list(states), title, crease_pattern, clamped, model), warn)


def write_crease_pattern(path, pattern, title="origami-sym crease pattern", warn=True):
    """Write the flat crease pattern of a developable design (one frame); returns None, writing
    nothing, when the design does not unfold to a flat sheet."""
    topology = grid_topology(pattern.shape)
    cp = crease_pattern_frame(pattern, topology, title)
    if cp is None:
        return None
    return _write(path, _assemble(pattern, title, [cp], None, None), warn)
