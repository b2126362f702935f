"""FOLD 1.2 export of a (deformed) pattern, for Origami Simulator / Rabbit Ear.

Each parallelogram panel (i, j) is split into two triangles along its diagonal
(i+1, j)-(i, j+1) (the hinge of psi_1); the diagonals are facet edges "F", the
panel edges are creases "M"/"V" by the sign of their fold angle, and the outer
edges are "B". Faces are counterclockwise seen from +e3 in the reference state.
edges_foldAngle is the signed dihedral fold angle in degrees (FOLD convention:
positive = valley, negative = mountain, 0 = flat), computed from the face normals
with a stable atan2 form. The same vertex order is used for every configuration
of a pattern, so reference and deformed files correspond vertex by vertex.
"""

from __future__ import annotations

import json

import numpy as np


def _faces(shape):
    n1, n2 = shape
    idx = np.arange(n1 * n2).reshape(n1, n2)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()  # (i,j), (i+1,j)
    c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()  # (i+1,j+1), (i,j+1)
    tri1 = np.stack([a, b, d], axis=1)  # (i,j) (i+1,j) (i,j+1)
    tri2 = np.stack([b, c, d], axis=1)  # (i+1,j) (i+1,j+1) (i,j+1)
    return np.concatenate([tri1, tri2])


def _edges(faces):
    """Unique edges with the (one or two) faces on each side, deterministic order."""
    table = {}
    for f, tri in enumerate(faces.tolist()):
        for k in range(3):
            a, b = tri[k], tri[(k + 1) % 3]
            key = (min(a, b), max(a, b))
            table.setdefault(key, []).append((f, a, b))
    keys = sorted(table)
    return keys, [table[k] for k in keys]


def fold_angles_of_edges(coords, faces, keys, sides):
    normals = np.cross(coords[faces[:, 1]] - coords[faces[:, 0]], coords[faces[:, 2]] - coords[faces[:, 0]])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    angles = np.zeros(len(keys))
    for e, side in enumerate(sides):
        if len(side) != 2:
            continue
        (f1, a, b), (f2, _, _) = side  # face f1 traverses a -> b counterclockwise
        d = coords[b] - coords[a]
        d /= np.linalg.norm(d)
        n1, n2 = normals[f1], normals[f2]
        # valley (> 0): the faces turn towards their normals (pinned by a unit test)
        angles[e] = -np.degrees(np.arctan2(np.dot(d, np.cross(n1, n2)), np.dot(n1, n2)))
    return angles


def fold_document(pattern, y, title="origami-sym pattern"):
    """A FOLD 1.2 dict for vertex positions ``y`` (shape pattern.shape + (3,))."""
    coords = np.asarray(y, dtype=float).reshape(-1, 3)
    faces = _faces(pattern.shape)
    keys, sides = _edges(faces)
    angles = fold_angles_of_edges(coords, faces, keys, sides)
    diagonal = set()
    for tri in faces[: len(faces) // 2]:
        b, d = tri[1], tri[2]
        diagonal.add((min(b, d), max(b, d)))
    assignment = []
    for key, side, angle in zip(keys, sides, angles):
        if len(side) == 1:
            assignment.append("B")
        elif key in diagonal:
            assignment.append("F")
        else:
            assignment.append("V" if angle > 0 else "M" if angle < 0 else "F")
    return {
        "file_spec": 1.2,
        "file_creator": "origami-sym",
        "file_title": title,
        "frame_classes": ["foldedForm"],
        "frame_attributes": ["3D"],
        "vertices_coords": coords.tolist(),
        "faces_vertices": faces.tolist(),
        "edges_vertices": [list(k) for k in keys],
        "edges_assignment": assignment,
        "edges_foldAngle": [float(a) if s != "B" else 0.0 for a, s in zip(angles, assignment)],
    }


def write_fold(path, pattern, y, title="origami-sym pattern"):
    with open(path, "w") as fh:
        json.dump(fold_document(pattern, y, title), fh)
