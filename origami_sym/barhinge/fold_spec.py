"""An independent checker of the FOLD 1.2 rules origami-sym's files rely on.

It shares no code with the writer (:mod:`.fold_export`, :mod:`.fold_grid`): topology is
rebuilt from ``faces_vertices`` with dictionaries, fold angles from the face normals with a
different formula (magnitude atan2(|n1 x n2|, n1.n2), sign from the side of face 1 on which
the far vertex of face 2 lies). Rules (FOLD spec 1.2, github.com/edemaine/fold doc/spec.md):

* keys: known FOLD properties, or custom ones with a colon; ``file_spec`` a number;
* every ``vertices_*`` / ``edges_*`` / ``faces_*`` array has one entry per vertex / edge /
  face; indices are integers in range; edges join two distinct vertices, no edge twice;
* ``vertices_coords`` finite numbers, 2 or 3 per vertex (``"2D"`` frames: z = 0);
* ``edges_assignment`` in B M V F U C J; ``edges_foldAngle`` a number in [-180, 180],
  > 0 for V, < 0 for M, 0 for B F U C J;
* ``frame_attributes``: no contradictory pair; ``manifold``: an edge has at most two faces,
  and (with ``noCuts``) exactly one iff it is ``"B"``; ``orientable``: the two faces of an edge
  traverse it in opposite directions (a consistent orientation); ``noCuts`` / ``noJoins``:
  no ``"C"`` / ``"J"`` edges; every edge of a face is in ``edges_vertices``;
* faces counter-clockwise: in 2D frames every face has positive signed area;
* ``vertices_vertices`` / ``vertices_faces`` / ``edges_faces``, if present, agree with the mesh;
* geometry (``foldedForm`` frames in 3D): ``edges_foldAngle`` (+ ``edges_origamisym:bendAngle``
  on flat edges, origami-sym's custom panel bending) equals the dihedral angle of the faces;
* ``file_frames``: ``frame_parent`` names an earlier frame, inherited properties resolved.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from origami_sym.errors import FoldError

KNOWN = {
    "file_spec", "file_creator", "file_author", "file_title", "file_description", "file_classes", "file_frames",
    "frame_author", "frame_title", "frame_description", "frame_classes", "frame_attributes", "frame_unit",
    "frame_parent", "frame_inherit",
    "vertices_coords", "vertices_vertices", "vertices_edges", "vertices_faces",
    "edges_vertices", "edges_faces", "edges_assignment", "edges_foldAngle", "edges_length",
    "faces_vertices", "faces_edges", "faces_faces", "faceOrders", "edgeOrders",
}
ATTRIBUTES = {"2D", "3D", "abstract", "manifold", "nonManifold", "orientable", "nonOrientable", "selfTouching",
              "nonSelfTouching", "selfIntersecting", "nonSelfIntersecting", "cuts", "noCuts", "joins", "noJoins",
              "convexFaces", "nonConvexFaces"}
OPPOSITES = [("2D", "3D"), ("manifold", "nonManifold"), ("orientable", "nonOrientable"), ("cuts", "noCuts"),
             ("joins", "noJoins"), ("selfTouching", "nonSelfTouching"), ("selfIntersecting", "nonSelfIntersecting"),
             ("convexFaces", "nonConvexFaces")]
ASSIGNMENTS = set("BMVFUCJ")
ANGLE_TOLERANCE = 1e-6  # degrees: the geometric check's floor (doubles through atan2, well above rounding)


def _is_int(x):
    return isinstance(x, numbers.Integral) and not isinstance(x, bool)


def _is_number(x):
    return isinstance(x, numbers.Real) and not isinstance(x, bool) and math.isfinite(x)


class _Problems(list):
    LIMIT = 20

    def add(self, where, text):
        if len(self) < self.LIMIT:
            self.append(f"{where}: {text}")


def _resolve_frames(doc, problems):
    frames = [{k: v for k, v in doc.items() if not k.startswith("file_")}]
    extra = doc.get("file_frames", [])
    if not isinstance(extra, list):
        problems.add("file_frames", "must be an array of frame objects")
        return frames
    for n, frame in enumerate(extra, start=1):
        if not isinstance(frame, dict):
            problems.add(f"file_frames[{n - 1}]", "must be an object")
            continue
        for key in frame:
            if key.startswith("file_"):
                problems.add(f"file_frames[{n - 1}]", f"{key} is a file property, not allowed in a frame")
        parent = frame.get("frame_parent")
        inherit = frame.get("frame_inherit", False)
        if not isinstance(inherit, bool):
            problems.add(f"file_frames[{n - 1}].frame_inherit", "must be true or false")
        if parent is not None and not (_is_int(parent) and 0 <= parent < n):
            problems.add(f"file_frames[{n - 1}].frame_parent",
                         f"must name an earlier frame (0..{n - 1}), got {parent!r}")
            parent = None
        base = dict(frames[parent]) if inherit is True and parent is not None else {}
        base.update(frame)
        frames.append(base)
    return frames


def check_fold(doc, geometry=True):
    """The list of rule violations of a FOLD document (a dict parsed from JSON); empty if valid."""
    problems = _Problems()
    if not isinstance(doc, dict):
        return [f"the FOLD file must be a JSON object, got {type(doc).__name__}"]
    if "file_spec" in doc and not _is_number(doc["file_spec"]):
        problems.add("file_spec", f"must be a number, got {doc['file_spec']!r}")
    for key in ("file_creator", "file_author", "file_title", "file_description"):
        if key in doc and not isinstance(doc[key], str):
            problems.add(key, "must be a string")
    for n, frame in enumerate(_resolve_frames(doc, problems)):
        _check_frame(frame, f"frame {n}", problems, geometry)
    return list(problems)


def assert_valid_fold(doc, geometry=True):
    """Raise :class:`FoldError` naming the first violations, if any."""
    problems = check_fold(doc, geometry)
    if problems:
        raise FoldError("FOLD check failed: " + "; ".join(problems[:3]) + (" ..." if len(problems) > 3 else ""))


def _string_list(frame, key, where, problems):
    value = frame.get(key, [])
    if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
        problems.add(f"{where}.{key}", "must be an array of strings")
        return []
    return value


def _check_frame(frame, where, problems, geometry):
    for key in frame:
        if key not in KNOWN and ":" not in key:
            problems.add(where, f"unknown property {key!r} (custom properties need a 'namespace:' prefix)")
    classes = _string_list(frame, "frame_classes", where, problems)
    attrs = set(_string_list(frame, "frame_attributes", where, problems))
    for a in attrs:
        if a not in ATTRIBUTES and ":" not in a:
            problems.add(f"{where}.frame_attributes", f"unknown attribute {a!r}")
    for a, b in OPPOSITES:
        if a in attrs and b in attrs:
            problems.add(f"{where}.frame_attributes", f"{a!r} and {b!r} contradict each other")
    coords = _vertices(frame, where, problems, attrs)
    nv = len(coords) if coords is not None else None
    edges = _index_array(frame, "edges_vertices", where, problems, nv, exact=2)
    faces = _index_array(frame, "faces_vertices", where, problems, nv, minimum=3)
    counts = {"vertices": nv, "edges": len(edges) if edges is not None else None,
              "faces": len(faces) if faces is not None else None}
    for key, value in frame.items():
        prefix = key.split("_", 1)[0]
        if prefix in counts and counts[prefix] is not None:
            if not isinstance(value, list) or len(value) != counts[prefix]:
                got = len(value) if isinstance(value, list) else type(value).__name__
                problems.add(f"{where}.{key}", f"must have one entry per {prefix[:-1]} ({counts[prefix]}), got {got}")
    assignment = _assignment(frame, where, problems, attrs)
    angles = _fold_angles(frame, where, problems, assignment)
    if edges is None:
        return
    edge_index = {}
    for e, (a, b) in enumerate(edges):
        if a == b:
            problems.add(f"{where}.edges_vertices[{e}]", f"joins vertex {a} to itself")
        key = (min(a, b), max(a, b))
        if key in edge_index:
            problems.add(f"{where}.edges_vertices[{e}]", f"repeats edge {edge_index[key]} ({a}, {b})")
        edge_index.setdefault(key, e)
    if faces is None:
        return
    sides = _edge_sides(faces, edge_index, where, problems)
    _check_manifold(sides, edges, assignment, attrs, where, problems)
    _check_adjacency(frame, edges, faces, sides, where, problems)
    if coords is not None and coords.shape[1] == 2 or coords is not None and "2D" in attrs:
        for f, face in enumerate(faces):
            p = coords[face, :2]
            area = 0.5 * float(np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]))
            if not area > 0:
                problems.add(f"{where}.faces_vertices[{f}]", f"is not counterclockwise (signed area {area:.3g})")
    if geometry and coords is not None and coords.shape[1] == 3 and "foldedForm" in classes and angles is not None:
        _check_geometry(frame, coords, faces, edges, sides, assignment, angles, where, problems)


def _vertices(frame, where, problems, attrs):
    if "vertices_coords" not in frame:
        return None
    value = frame["vertices_coords"]
    if not (isinstance(value, list) and all(isinstance(v, list) and len(v) in (2, 3) and all(_is_number(x) for x in v)
                                            for v in value)):
        problems.add(f"{where}.vertices_coords", "must be an array of [x, y] or [x, y, z] finite numbers")
        return None
    if len({len(v) for v in value}) > 1:
        problems.add(f"{where}.vertices_coords", "mixes 2D and 3D coordinates")
        return None
    coords = np.array(value, dtype=float).reshape(len(value), -1)
    if "2D" in attrs and coords.shape[1] == 3 and np.any(coords[:, 2] != 0):
        problems.add(f"{where}.vertices_coords", "the frame is declared 2D but has nonzero z coordinates")
    if "3D" in attrs and coords.shape[1] != 3:
        problems.add(f"{where}.vertices_coords", "the frame is declared 3D but has 2D coordinates")
    return coords


def _index_array(frame, key, where, problems, nv, exact=None, minimum=None):
    if key not in frame:
        return None
    value = frame[key]
    ok = isinstance(value, list) and all(
        isinstance(row, list) and (exact is None or len(row) == exact) and (minimum is None or len(row) >= minimum)
        and all(_is_int(k) for k in row) for row in value)
    if not ok:
        size = f"{exact}" if exact else f"at least {minimum}"
        problems.add(f"{where}.{key}", f"must be an array of arrays of {size} integer indices")
        return None
    for n, row in enumerate(value):
        bad = [k for k in row if nv is not None and not 0 <= k < nv]
        if bad:
            problems.add(f"{where}.{key}[{n}]", f"vertex index {bad[0]} out of range 0..{nv - 1}")
            return None
        if len(set(row)) != len(row):
            problems.add(f"{where}.{key}[{n}]", "repeats a vertex")
    return value


def _assignment(frame, where, problems, attrs):
    if "edges_assignment" not in frame:
        return None
    value = frame["edges_assignment"]
    if not isinstance(value, list):
        return None
    for e, a in enumerate(value):
        if a not in ASSIGNMENTS:
            problems.add(f"{where}.edges_assignment[{e}]", f"{a!r} is not one of B M V F U C J")
        elif a == "C" and "noCuts" in attrs or a == "J" and "noJoins" in attrs:
            problems.add(f"{where}.edges_assignment[{e}]", f"{a!r} edge in a frame declared noCuts/noJoins")
    return value


def _fold_angles(frame, where, problems, assignment):
    if "edges_foldAngle" not in frame:
        return None
    value = frame["edges_foldAngle"]
    if not (isinstance(value, list) and all(_is_number(a) for a in value)):
        problems.add(f"{where}.edges_foldAngle", "must be an array of finite numbers (degrees)")
        return None
    for e, angle in enumerate(value):
        if not -180 <= angle <= 180:
            problems.add(f"{where}.edges_foldAngle[{e}]", f"{angle} outside [-180, 180]")
        if assignment is None or e >= len(assignment):
            continue
        a = assignment[e]
        if a == "V" and not angle > 0 or a == "M" and not angle < 0 or a in "BFUCJ" and angle != 0:
            problems.add(f"{where}.edges_foldAngle[{e}]", f"{angle} does not match assignment {a!r} "
                         "(V > 0, M < 0, B F U C J = 0)")
    return value


def _edge_sides(faces, edge_index, where, problems):
    """edge -> [(face, forward)]: the faces having the edge on their boundary, and whether each
    runs along it from edges_vertices[e][0] to [1]."""
    sides = {}
    for f, face in enumerate(faces):
        for k, a in enumerate(face):
            b = face[(k + 1) % len(face)]
            e = edge_index.get((min(a, b), max(a, b)))
            if e is None:
                problems.add(f"{where}.faces_vertices[{f}]", f"side ({a}, {b}) is not in edges_vertices")
                continue
            sides.setdefault(e, []).append((f, a < b))
    return sides


def _check_manifold(sides, edges, assignment, attrs, where, problems):
    for e in range(len(edges)):
        s = sides.get(e, [])
        if "manifold" in attrs and len(s) > 2:
            problems.add(f"{where}.edges_vertices[{e}]", f"has {len(s)} faces in a frame declared manifold")
        if "orientable" in attrs and len(s) == 2 and s[0][1] == s[1][1]:
            problems.add(f"{where}.edges_vertices[{e}]", f"faces {s[0][0]} and {s[1][0]} run along it in the same "
                         "direction (not consistently oriented)")
        if assignment is not None and e < len(assignment) and "manifold" in attrs and "noCuts" in attrs:
            if (assignment[e] == "B") != (len(s) == 1):
                problems.add(f"{where}.edges_assignment[{e}]", f"{assignment[e]!r} on an edge with {len(s)} face(s): "
                             "boundary edges are exactly the edges with one face")


def _check_adjacency(frame, edges, faces, sides, where, problems):
    neighbours = {}
    for a, b in edges:
        neighbours.setdefault(a, set()).add(b)
        neighbours.setdefault(b, set()).add(a)
    vv = frame.get("vertices_vertices")
    if isinstance(vv, list):
        for v, row in enumerate(vv):
            if not isinstance(row, list) or set(row) != neighbours.get(v, set()) or len(set(row)) != len(row):
                problems.add(f"{where}.vertices_vertices[{v}]", "does not list the vertex's edge neighbours")
    vf = frame.get("vertices_faces")
    if isinstance(vf, list):
        incident = {}
        for f, face in enumerate(faces):
            for v in face:
                incident.setdefault(v, set()).add(f)
        for v, row in enumerate(vf):
            if not isinstance(row, list) or {f for f in row if f is not None} != incident.get(v, set()):
                problems.add(f"{where}.vertices_faces[{v}]", "does not list the faces around the vertex")
    ef = frame.get("edges_faces")
    if isinstance(ef, list):
        for e, row in enumerate(ef):
            if not isinstance(row, list) or {f for f in row if f is not None} != {f for f, _ in sides.get(e, [])}:
                problems.add(f"{where}.edges_faces[{e}]", "does not list the faces on the edge")


def _normal(coords, face):
    """Newell's normal of a polygon (any length: the area vector)."""
    p = coords[face]
    q = np.roll(p, -1, axis=0)
    return np.array([np.sum((p[:, 1] - q[:, 1]) * (p[:, 2] + q[:, 2])),
                     np.sum((p[:, 2] - q[:, 2]) * (p[:, 0] + q[:, 0])),
                     np.sum((p[:, 0] - q[:, 0]) * (p[:, 1] + q[:, 1]))])


def _check_geometry(frame, coords, faces, edges, sides, assignment, angles, where, problems):
    bend = frame.get("edges_origamisym:bendAngle")
    normals = [_normal(coords, face) for face in faces]
    for e, s in sides.items():
        if len(s) != 2:
            continue
        (f1, _), (f2, _) = s
        n1, n2 = normals[f1], normals[f2]
        magnitude = math.degrees(math.atan2(float(np.linalg.norm(np.cross(n1, n2))), float(np.dot(n1, n2))))
        a, b = edges[e]
        far = [v for v in faces[f2] if v not in (a, b)]
        height = float(np.dot(n1, coords[far].mean(axis=0) - coords[a]))
        geometric = magnitude if height > 0 else -magnitude
        expected = angles[e] + (bend[e] if isinstance(bend, list) and assignment and assignment[e] == "F" else 0.0)
        if abs(geometric - expected) > ANGLE_TOLERANCE * max(1.0, abs(geometric)):
            problems.add(f"{where}.edges_foldAngle[{e}]", f"{angles[e]} (+ bendAngle) but the faces meet at "
                         f"{geometric:.9g} degrees")
