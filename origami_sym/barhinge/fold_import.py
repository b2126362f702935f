"""FOLD import of parallelogram patterns for the bar-and-hinge model (issue 12, item 4).

A file saved by any tool is accepted if its faces are quadrilaterals, or triangles pairing up
across flat ``"F"`` edges (the panel diagonals, either one) into quadrilaterals, and these form
a grid: interior vertices 4-valent, boundary vertices 3-valent, four corners. Vertices are
labelled (i, j) as in Fig:oridom - from ``vertices_origamisym:ij`` when the file has it
(checked against the faces), otherwise from the topology: the corner whose first side points
most nearly along +e1 in the reference frame is (-1, -1), i runs along that side and j along
the next one counterclockwise. The reference pattern comes from ``file_origamisym:pattern``
when present, else from the reference frame's coordinates (crease vectors t_k of cell (0, 0),
cell size ``ell``), which must tile periodically (eq:OriRef) to ``tolerance``.

Safety: the file is read as JSON only (never evaluated or unpickled), at most ``max_bytes``
long; NaN/Infinity and duplicate keys are refused; every array is type- and range-checked
before use. Errors are one-line :class:`~origami_sym.errors.FoldError`.
"""

from __future__ import annotations

import collections
import itertools
import json
import pathlib
from dataclasses import dataclass

import numpy as np

from origami_sym.barhinge.energy import BarHingeModel, quadratic
from origami_sym.barhinge.pattern import Pattern
from origami_sym.errors import FoldError, OrigamiSymError

MAX_BYTES = 256 << 20  # about a million-vertex pattern; raise it explicitly for larger files
TOLERANCE = 1e-9  # relative periodicity check of the reference frame
OFFSETS = np.array([[0, 0], [1, 0], [1, 1], [0, 1]])  # a quad's corners (i,j), (i+1,j), (i+1,j+1), (i,j+1)
SHIFT = np.array([[0, -1], [1, 0], [0, 1], [-1, 0]])  # the neighbour across side k of a quad


@dataclass(frozen=True)
class FoldPattern:
    """A pattern read from FOLD: ``y`` (and ``clamped``) are indexed like ``pattern.shape``;
    ``vertex_index[r, c]`` is the file's vertex id of array position (r, c) = (i + 1, j + 1)."""

    pattern: Pattern
    y: np.ndarray
    vertex_index: np.ndarray
    clamped: np.ndarray | None
    model: BarHingeModel | None
    title: str


def _refuse_constant(name):
    raise FoldError(f"the FOLD file contains {name}, which is not JSON (numbers must be finite)")


def _no_duplicates(pairs):
    keys = [k for k, _ in pairs]
    if len(set(keys)) != len(keys):
        dup = next(k for k, n in collections.Counter(keys).items() if n > 1)
        raise FoldError(f"the FOLD file repeats the key {dup!r} in one object")
    return dict(pairs)


def load_fold_text(text):
    """Parse FOLD JSON text (no evaluation, no NaN/Infinity, no duplicate keys)."""
    try:
        doc = json.loads(text, parse_constant=_refuse_constant, object_pairs_hook=_no_duplicates)
    except json.JSONDecodeError as exc:
        where = f"line {exc.lineno}, column {exc.colno}"
        raise FoldError(f"the FOLD file is not valid JSON: {exc.msg} at {where}") from None
    except RecursionError:
        raise FoldError("the FOLD file nests arrays or objects too deeply") from None
    if not isinstance(doc, dict):
        raise FoldError(f"a FOLD file is a JSON object, this one is a {type(doc).__name__}")
    return doc


def _frames(doc):
    frames = [{k: v for k, v in doc.items() if not k.startswith("file_")}]
    extra = doc.get("file_frames", [])
    if not isinstance(extra, list) or not all(isinstance(f, dict) for f in extra):
        raise FoldError("file_frames must be an array of frame objects")
    for n, frame in enumerate(extra, start=1):
        parent = frame.get("frame_parent", 0)
        if frame.get("frame_inherit") is True:
            if not (isinstance(parent, int) and not isinstance(parent, bool) and 0 <= parent < n):
                raise FoldError(f"file_frames[{n - 1}].frame_parent must name an earlier frame, got {parent!r}")
            frames.append({**frames[parent], **frame})
        else:
            frames.append(dict(frame))
    return frames


def _pick(frames, index, what):
    if not isinstance(index, int) or not -len(frames) <= index < len(frames):
        raise FoldError(f"{what} {index!r} does not exist: the file has {len(frames)} frame(s)")
    return frames[index]


def _numbers(value, name, width=None, kind=float):
    """A rectangular array of numbers (bools, strings, null refused), or a FoldError naming
    ``name``. Types are checked with C-level ``map(type, ...)`` sets: ~30 ns per entry."""
    allowed = {int} if kind is int else {int, float}
    if not isinstance(value, list):
        raise FoldError(f"{name} must be an array, got {type(value).__name__}")
    if width is None:
        ok = set(map(type, value)) <= allowed
    else:
        ok = set(map(type, value)) <= {list} and set(map(len, value)) <= set(width) \
            and set(map(type, itertools.chain.from_iterable(value))) <= allowed
    if not ok:
        shape = "numbers" if width is None else f"arrays of {' or '.join(map(str, width))} " + \
            ("integers" if kind is int else "numbers")
        raise FoldError(f"{name} must be an array of {shape}")
    if width is not None and len(set(map(len, value))) > 1:
        raise FoldError(f"{name} mixes rows of different lengths")
    try:
        out = np.array(value, dtype=np.int64 if kind is int else float)
    except (ValueError, OverflowError):
        raise FoldError(f"{name} has integers too large") from None
    if kind is float and not np.all(np.isfinite(out)):
        raise FoldError(f"{name} has numbers too large for a double")
    return out


def _coordinates(frame, name):
    if "vertices_coords" not in frame:
        raise FoldError(f"{name} has no vertices_coords")
    coords = _numbers(frame["vertices_coords"], f"{name}.vertices_coords", width=(2, 3))
    if coords.ndim != 2 or len(coords) == 0:
        raise FoldError(f"{name}.vertices_coords is empty or mixes 2D and 3D vertices")
    if coords.shape[1] == 2:
        coords = np.concatenate([coords, np.zeros((len(coords), 1))], axis=1)
    return coords


def _quads(frame, nv):
    if "faces_vertices" not in frame:
        raise FoldError("the FOLD frame has no faces_vertices (a pattern needs its faces)")
    raw = frame["faces_vertices"]
    if not isinstance(raw, list) or not all(isinstance(f, list) for f in raw) or not raw:
        raise FoldError("faces_vertices must be a nonempty array of arrays of vertex indices")
    lengths = sorted({len(f) for f in raw})
    if lengths not in ([3], [4]):
        raise FoldError(f"faces_vertices: a parallelogram pattern has quadrilateral faces (or all faces triangles "
                        f"pairing up into quadrilaterals), found faces with {lengths} vertices")
    faces = _numbers(raw, "faces_vertices", width=tuple(lengths), kind=int)
    if faces.size and (faces.min() < 0 or faces.max() >= nv):
        bad = int(np.argmax((faces < 0).any(axis=1) | (faces >= nv).any(axis=1)))
        raise FoldError(f"faces_vertices[{bad}] = {faces[bad].tolist()} has a vertex index outside 0..{nv - 1}")
    return faces if faces.shape[1] == 4 else _merge_triangles(faces, frame, nv)


def _merge_triangles(tri, frame, nv):
    """Pair triangles across their one flat ("F") side into counterclockwise quadrilaterals."""
    if "edges_vertices" not in frame or "edges_assignment" not in frame:
        raise FoldError("triangulated faces need edges_vertices and edges_assignment to find the panel diagonals "
                        "(the 'F' edges)")
    edges = _numbers(frame["edges_vertices"], "edges_vertices", width=(2,), kind=int)
    assignment = frame["edges_assignment"]
    if not isinstance(assignment, list) or len(assignment) != len(edges):
        raise FoldError(f"edges_assignment must have one entry per edge ({len(edges)})")
    flat = edges[np.array([a == "F" for a in assignment], dtype=bool)] if len(edges) else edges
    flat_keys = np.sort(np.minimum(flat[:, 0], flat[:, 1]) * nv + np.maximum(flat[:, 0], flat[:, 1]))
    start, end = tri, np.roll(tri, -1, axis=1)  # side k runs tri[k] -> tri[k + 1]
    is_flat = np.isin(np.minimum(start, end) * nv + np.maximum(start, end), flat_keys)
    count = is_flat.sum(axis=1)
    if np.any(count != 1):
        bad = int(np.argmax(count != 1))
        raise FoldError(f"faces_vertices[{bad}] is a triangle with {int(count[bad])} flat ('F') sides; a triangulated "
                        "parallelogram pattern has exactly one per triangle (its panel diagonal)")
    k = np.argmax(is_flat, axis=1)
    rows = np.arange(len(tri))
    x, p, q = tri[rows, (k + 2) % 3], tri[rows, k], tri[rows, (k + 1) % 3]  # the F side is p -> q
    key = p * nv + q
    order = np.argsort(key)
    pos = np.searchsorted(key[order], q * nv + p)
    pos = np.minimum(pos, len(key) - 1)
    partner = order[pos]
    if np.any(key[partner] != q * nv + p) or np.any(partner[partner] != rows):
        bad = int(np.argmax((key[partner] != q * nv + p) | (partner[partner] != rows)))
        raise FoldError(f"faces_vertices[{bad}]: its flat side ({p[bad]}, {q[bad]}) is not shared, in the opposite "
                        "direction, with exactly one other triangle (not a consistently oriented triangulated quad)")
    keep = rows < partner
    return np.stack([x[keep], p[keep], x[partner[keep]], q[keep]], axis=1)


def _grid_check(quads, nv):
    """Edges and valences of the quad mesh: an orientable disk with a grid's valences."""
    start, end = quads.reshape(-1), np.roll(quads, -1, axis=1).reshape(-1)
    directed = start * nv + end
    if len(np.unique(directed)) != len(directed):
        raise FoldError("two faces run along the same side in the same direction: the faces are not consistently "
                        "oriented (or the mesh is not a manifold)")
    undirected, counts = np.unique(np.minimum(start, end) * nv + np.maximum(start, end), return_counts=True)
    a, b = undirected // nv, undirected % nv
    degree = np.bincount(np.concatenate([a, b]), minlength=nv)
    boundary = counts == 1
    on_boundary = np.zeros(nv, dtype=bool)
    on_boundary[a[boundary]] = on_boundary[b[boundary]] = True
    if np.any(degree == 0):
        raise FoldError(f"vertex {int(np.argmax(degree == 0))} belongs to no face")
    inner = ~on_boundary & (degree != 4)
    if np.any(inner):
        v = int(np.argmax(inner))
        raise FoldError(f"interior vertex {v} has {int(degree[v])} panel edges; a parallelogram pattern is 4-valent")
    outer = on_boundary & ~np.isin(degree, (2, 3))
    if np.any(outer) or np.count_nonzero(degree == 2) != 4:
        v = int(np.argmax(outer)) if np.any(outer) else None
        detail = f"boundary vertex {v} has {int(degree[v])} panel edges" if v is not None else \
            f"{np.count_nonzero(degree == 2)} corners"
        raise FoldError(f"the faces do not form a grid of parallelograms: {detail} (a grid has boundary vertices "
                        "with 3 edges and 4 corners with 2)")
    return undirected


def _bfs_labels(quads, coords, nv):
    """(i, j) + 1 labels from the topology: breadth-first over the quads from the chosen corner."""
    count = np.bincount(quads.reshape(-1), minlength=nv)
    corners = np.flatnonzero(count == 1)
    choices = []
    for v in corners:
        q = int(np.argmax((quads == v).any(axis=1)))
        s = int(np.argmax(quads[q] == v))
        side = coords[quads[q, (s + 1) % 4]] - coords[v]
        norm = np.linalg.norm(side)
        choices.append((-(side[0] / norm if norm > 0 else -1.0), int(v), q, s))
    _, _, q0, s0 = min(choices)
    half = {}
    for q, quad in enumerate(quads.tolist()):
        for k in range(4):
            half[(quad[k], quad[(k + 1) % 4])] = (q, k)
    base = np.full((len(quads), 2), np.iinfo(np.int64).min)
    rot = np.zeros(len(quads), dtype=np.int64)
    base[q0], rot[q0] = (0, 0), s0
    queue = collections.deque([q0])
    seen = np.zeros(len(quads), dtype=bool)
    seen[q0] = True
    quad_list = quads.tolist()
    while queue:
        q = queue.popleft()
        quad, s, b = quad_list[q], rot[q], base[q]
        for k in range(4):
            a_v, b_v = quad[(s + k) % 4], quad[(s + k + 1) % 4]
            hit = half.get((b_v, a_v))
            if hit is None or seen[hit[0]]:
                continue
            q2, pos = hit  # side pos of q2 runs b_v -> a_v and is its side (k + 2) % 4
            seen[q2] = True
            rot[q2] = (pos - (k + 2)) % 4
            base[q2] = b + SHIFT[k]
            queue.append(q2)
    if not seen.all():
        raise FoldError(f"the faces are not connected: {int(np.count_nonzero(~seen))} of {len(quads)} panels "
                        "cannot be reached from the corner")
    labels = np.full((nv, 2), np.iinfo(np.int64).min)
    for k in range(4):
        labels[quads[np.arange(len(quads)), (rot + k) % 4]] = base + OFFSETS[k]
    return labels - labels.min(axis=0)


def _file_labels(frame, nv):
    ij = _numbers(frame["vertices_origamisym:ij"], "vertices_origamisym:ij", width=(2,), kind=int)
    if ij.shape != (nv, 2):
        raise FoldError(f"vertices_origamisym:ij must have one [i, j] per vertex ({nv}), got {len(ij)}")
    if tuple(ij.min(axis=0)) != (-1, -1):
        raise FoldError(f"vertices_origamisym:ij must start at (i, j) = (-1, -1) (Fig:oridom), got {ij.min(axis=0)}")
    return ij + 1


def _grid_index(quads, labels, nv):
    """Check that every quad is the unit square (i,j), (i+1,j), (i+1,j+1), (i,j+1) of the labels
    (counterclockwise) and that the labels fill a rectangle; returns vertex_index (n1, n2)."""
    n1, n2 = (labels.max(axis=0) + 1).tolist()
    if n1 * n2 != nv or len(quads) != (n1 - 1) * (n2 - 1):
        raise FoldError(f"the vertex labels span {n1} x {n2} positions for {nv} vertices and {len(quads)} panels: "
                        "not a rectangular grid")
    index = np.full((n1, n2), -1)
    index[labels[:, 0], labels[:, 1]] = np.arange(nv)
    if np.any(index < 0):
        raise FoldError("two vertices have the same (i, j) label")
    rel = labels[quads] - labels[quads].min(axis=1, keepdims=True)
    square = np.zeros(len(quads), dtype=bool)
    for s in range(4):
        square |= np.all(rel == np.roll(OFFSETS, s, axis=0)[None], axis=(1, 2))
    if not square.all():
        bad = int(np.argmax(~square))
        raise FoldError(f"face {bad} (vertices {quads[bad].tolist()}) is not the panel (i,j), (i+1,j), (i+1,j+1), "
                        "(i,j+1) of the vertex labels, counterclockwise")
    if n1 % 2 == 0 or n2 % 2 == 0 or n1 < 3 or n2 < 3:
        raise FoldError(f"the grid has {n1} x {n2} vertices; a pattern of M x N whole cells (Fig:oridom) has "
                        "(2M + 1) x (2N + 1), M, N >= 1")
    return index


def _pattern(doc, X, shape, ell, tolerance):
    M, N = (shape[0] - 1) // 2, (shape[1] - 1) // 2
    meta = doc.get("file_origamisym:pattern")
    if meta is not None:
        if not isinstance(meta, dict) or set(meta) != {"ell", "M", "N", "t_r"}:
            raise FoldError("file_origamisym:pattern must be an object with ell, M, N and t_r")
        t_r = _numbers(meta["t_r"], "file_origamisym:pattern.t_r", width=(3,))
        ell_meta = _numbers([meta["ell"]], "file_origamisym:pattern.ell")[0]
        if t_r.shape != (4, 3) or not ell_meta > 0 or [type(meta["M"]), type(meta["N"])] != [int, int] \
                or (meta["M"], meta["N"]) != (M, N):
            raise FoldError(f"file_origamisym:pattern (ell, M, N, t_r) does not fit the {shape[0]} x {shape[1]} grid")
        return Pattern(float(ell_meta), M, N, t_r)  # exact; the frames may hold any states
    ell = 1.0 if ell is None else float(ell)
    if not ell > 0 or not np.isfinite(ell):
        raise FoldError(f"the cell size ell must be a positive number, got {ell}")
    # x_{1,0} - x_{0,0} = l t1, x_{0,1} - x_{0,0} = l t2, x_{-1,0} = l t3, x_{0,-1} = l t4 (eq:OriRef, x_{0,0} = 0)
    t_r = np.stack([X[2, 1], X[1, 2], X[0, 1], X[1, 0]]) - X[1, 1]
    pattern = Pattern(ell, M, N, t_r / ell)
    ref = pattern.reference() + X[1, 1]
    scale = max(float(np.max(np.abs(X - X[1, 1]))), np.finfo(float).tiny)
    gap = np.max(np.linalg.norm(ref - X, axis=-1)) / scale
    if not gap <= tolerance:
        r, c = np.unravel_index(np.argmax(np.linalg.norm(ref - X, axis=-1)), shape)
        raise FoldError(f"the reference frame is not a periodic parallelogram pattern (eq:OriRef): vertex (i, j) = "
                        f"({r - 1}, {c - 1}) is {gap:.2e} (relative) away from its place in the tiling of cell (0, 0)")
    return pattern


def _model(doc):
    meta = doc.get("file_origamisym:model")
    if meta is None:
        return None
    if not isinstance(meta, dict):
        raise FoldError("file_origamisym:model must be an object")
    shapes = {"stretching_hessian": (4, 4), "bending_hessians": (4, 2, 2), "fold_hessian": (2, 2)}
    H = {}
    for key, shape in shapes.items():
        try:
            H[key] = np.array(meta[key], dtype=float)
        except (KeyError, TypeError, ValueError):
            raise FoldError(f"file_origamisym:model.{key} is missing or not an array of numbers") from None
        if H[key].shape != shape or not np.all(np.isfinite(H[key])):
            raise FoldError(f"file_origamisym:model.{key} must be a finite {shape} array, got shape {H[key].shape}")
    alphas = {k: meta.get(k) for k in ("alpha_s", "alpha_b", "alpha_f")}
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in alphas.values()):
        raise FoldError("file_origamisym:model needs numbers alpha_s, alpha_b, alpha_f")
    try:
        return BarHingeModel(**{k: float(v) for k, v in alphas.items()}, phi_str=quadratic(H["stretching_hessian"]),
                             phi_bend=quadratic(H["bending_hessians"]), phi_fold=quadratic(H["fold_hessian"]),
                             bending_hessians=H["bending_hessians"])
    except OrigamiSymError as exc:
        raise FoldError(f"file_origamisym:model: {exc}") from None


def pattern_from_fold(doc, frame=-1, reference_frame=0, ell=None, tolerance=TOLERANCE):
    """:class:`FoldPattern` from a parsed FOLD document: the pattern of ``reference_frame``, the
    vertex positions of ``frame`` (default: the last frame), labelled as in Fig:oridom."""
    frames = _frames(doc)
    ref_frame, cur_frame = _pick(frames, reference_frame, "reference_frame"), _pick(frames, frame, "frame")
    X_file = _coordinates(ref_frame, "reference frame")
    Y_file = _coordinates(cur_frame, "frame")
    nv = len(X_file)
    if len(Y_file) != nv:
        raise FoldError(f"the frame has {len(Y_file)} vertices, the reference frame {nv}")
    quads = _quads(ref_frame, nv)
    if "faces_vertices" in cur_frame and cur_frame["faces_vertices"] != ref_frame["faces_vertices"]:
        raise FoldError("the frame and the reference frame have different faces_vertices")
    _grid_check(quads, nv)
    labels = _file_labels(ref_frame, nv) if "vertices_origamisym:ij" in ref_frame else _bfs_labels(quads, X_file, nv)
    index = _grid_index(quads, labels, nv)
    pattern = _pattern(doc, X_file[index], index.shape, ell, tolerance)
    clamped = None
    if "vertices_origamisym:clamped" in cur_frame:
        c = _numbers(cur_frame["vertices_origamisym:clamped"], "vertices_origamisym:clamped", kind=int)
        if c.shape != (nv,) or not np.all((c == 0) | (c == 1)):
            raise FoldError(f"vertices_origamisym:clamped must hold one 0 or 1 per vertex ({nv})")
        clamped = c[index].astype(bool)
    title = cur_frame.get("frame_title", doc.get("file_title", ""))
    return FoldPattern(pattern, Y_file[index], index, clamped, _model(doc), title if isinstance(title, str) else "")


def read_fold(path, frame=-1, reference_frame=0, ell=None, tolerance=TOLERANCE, max_bytes=MAX_BYTES):
    """Read a parallelogram pattern from the FOLD file ``path`` (see :func:`pattern_from_fold`)."""
    path = pathlib.Path(path)
    if not path.is_file():
        raise FoldError(f"FOLD file {path} does not exist or is not a file")
    size = path.stat().st_size
    if size > max_bytes:
        raise FoldError(f"FOLD file {path} has {size:,} bytes, more than the {max_bytes:,} accepted "
                        "(pass max_bytes to read larger files)")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise FoldError(f"FOLD file {path} is not UTF-8 text") from None
    return pattern_from_fold(load_fold_text(text), frame, reference_frame, ell, tolerance)
