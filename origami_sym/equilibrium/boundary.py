"""Boundary conditions and loads on a pattern: clamped vertex sets, their rigid motions, forces.

Vertex sets are boolean masks over the pattern's vertex array (shape ``pattern.shape``, array
index r = i + 1, c = j + 1 for the labels (i, j) of Fig:oridom; i runs along u0, j along v0).

* ``strip(pattern, k)``: the vertices of the boundary cells of a k-cell wide strip (cell m has
  vertex rows 2m .. 2m + 2, so the strip is the rows/columns within 2k of the border);
* ``side(pattern, name, k)``: one side - ``"left"`` (i minimal), ``"right"`` (i maximal),
  ``"bottom"`` (j minimal), ``"top"`` (j maximal); k = 0 is the outermost vertex row only;
* ``indices(pattern, ij)``: explicit (i, j) labels;
* ``centre_pins(pattern)``: three corners of the central panel - the smallest non-collinear
  clamp set, for force-loaded scenes (e.g. end moments) whose only constraint is to remove the
  six rigid motions (the three pinned vertices also keep the three lengths of their triangle,
  which the stiff panel nearly keeps anyway);
* ``corner_panel(pattern)``: the four corners of the top-right panel - the panel of the loose
  corner (:func:`loose_corner`), so that clamping it removes the rigid motions and that vertex's
  zero-stiffness direction at once (it also keeps that one panel flat).

Loads: ``point_force`` and ``distributed_force`` (dead loads), and ``couple_forces`` - a pure
couple (zero resultant force, moment M about the set's centroid) spread over a vertex set.

A :class:`Motion` moves a clamped set rigidly: p -> R(axis, angle) (p - centre) + centre +
translation, scaled by the load factor s in [0, 1] (angle s phi, translation s t), so load
stepping follows the rigid motion continuously. A clamp set must fix every rigid motion of
the sheet: it needs three non-collinear vertices (else the energy has a flat direction and the
Hessian is singular) - :func:`check_pins_rigid_motions`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from origami_sym.errors import SceneError

SIDES = ("left", "right", "bottom", "top")


def _finite(name, value, shape=None):
    arr = np.asarray(value, dtype=float)
    if shape is not None and arr.shape != shape:
        raise SceneError(f"{name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise SceneError(f"{name} has non-finite values: {value!r}")
    return arr


def strip(pattern, k=1):
    if not (isinstance(k, (int, np.integer)) and k >= 0):
        raise SceneError(f"strip width must be a whole number of cells >= 0, got {k!r}")
    n1, n2 = pattern.shape
    r, c = np.meshgrid(np.arange(n1), np.arange(n2), indexing="ij")
    w = 2 * k
    return (r <= w) | (r >= n1 - 1 - w) | (c <= w) | (c >= n2 - 1 - w)


def side(pattern, name, k=0):
    if name not in SIDES:
        raise SceneError(f"unknown side {name!r}; sides are {', '.join(SIDES)}")
    if not (isinstance(k, (int, np.integer)) and k >= 0):
        raise SceneError(f"side width must be a whole number of cells >= 0, got {k!r}")
    n1, n2 = pattern.shape
    r, c = np.meshgrid(np.arange(n1), np.arange(n2), indexing="ij")
    w = 2 * k
    return {"left": r <= w, "right": r >= n1 - 1 - w, "bottom": c <= w, "top": c >= n2 - 1 - w}[name]


def indices(pattern, ij):
    ij = np.asarray(ij)
    if ij.ndim != 2 or ij.shape[1] != 2 or not np.issubdtype(ij.dtype, np.integer):
        raise SceneError(f"vertex indices must be a list of integer [i, j] pairs, got {ij.tolist()!r}")
    mask = np.zeros(pattern.shape, bool)
    r, c = ij[:, 0] + 1, ij[:, 1] + 1
    n1, n2 = pattern.shape
    bad = (r < 0) | (r >= n1) | (c < 0) | (c >= n2)
    if bad.any():
        raise SceneError(f"vertex (i, j) = {tuple(ij[bad][0])} is not in the pattern "
                         f"(i in -1..{n1 - 2}, j in -1..{n2 - 2})")
    mask[r, c] = True
    return mask


def centre_pins(pattern):
    """Vertices (i, j), (i+1, j), (i, j+1) of the panel whose lower-left corner is the middle
    vertex of the pattern (array index (M, N))."""
    mask = np.zeros(pattern.shape, bool)
    r, c = pattern.M, pattern.N
    mask[r, c] = mask[r + 1, c] = mask[r, c + 1] = True
    return mask


def corner_panel(pattern):
    """The four vertices of the top-right panel, (2M - 2 .. 2M - 1, 2N - 2 .. 2N - 1) in (i, j)."""
    mask = np.zeros(pattern.shape, bool)
    mask[-2:, -2:] = True
    return mask


def loose_corner(pattern):
    """The vertex (i, j) = (2M - 1, 2N - 1): the top-right corner belongs to one panel only, as its
    corner (i + 1, j + 1), which enters eq:PanelStrain through the diagonal strain eps_3 alone (the
    two sides ending there are edges of panels outside the pattern). At a flat panel its in-plane
    motion normal to that diagonal has zero stiffness to first order (an exact zero eigenvalue of
    the Hessian at the reference state), so a force on it has no linear response - Newton then
    meets a singular direction with a nonzero right-hand side. Returned as a mask."""
    mask = np.zeros(pattern.shape, bool)
    mask[-1, -1] = True
    return mask


def _rotation(axis, angle):
    k = axis / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * (K @ K)


@dataclass
class Motion:
    """Rigid motion p -> R(axis, s angle)(p - centre) + centre + s translation at load factor s."""

    axis: np.ndarray = None
    angle: float = 0.0
    centre: np.ndarray = None
    translation: np.ndarray = None

    def __post_init__(self):
        self.angle = float(_finite("rotation angle", self.angle))
        if self.angle != 0.0:
            self.axis = _finite("rotation axis", self.axis, (3,))
            if not np.linalg.norm(self.axis) > 0:
                raise SceneError("rotation axis must be a nonzero vector")
        self.centre = np.zeros(3) if self.centre is None else _finite("rotation centre", self.centre, (3,))
        self.translation = np.zeros(3) if self.translation is None else _finite("translation", self.translation, (3,))

    def apply(self, p, s=1.0):
        out = p - self.centre
        if self.angle != 0.0:
            out = out @ _rotation(self.axis, s * self.angle).T
        return out + self.centre + s * self.translation


@dataclass
class Clamp:
    mask: np.ndarray  # pattern.shape booleans
    motion: Motion | None = None
    label: str = "clamp"


def check_pins_rigid_motions(x, clamped):
    """Refuse a clamp set that leaves a rigid motion free (fewer than 3 non-collinear vertices)."""
    pts = np.asarray(x).reshape(-1, 3)[np.asarray(clamped).reshape(-1)]
    if len(pts) == 0:
        raise SceneError("no vertex is clamped: every rigid motion of the sheet is free "
                         "(clamp a side, a boundary strip or at least three non-collinear vertices)")
    sv = np.linalg.svd(pts - pts.mean(axis=0), compute_uv=False) if len(pts) > 1 else np.zeros(1)
    scale = max(float(np.max(np.abs(pts - pts.mean(axis=0)))), 1e-300)
    if len(pts) < 3 or sv[1] <= 1e-9 * scale * np.sqrt(len(pts)):
        raise SceneError(f"the clamped set ({len(pts)} vertices) is collinear: the rotation about its line "
                         "is a free rigid motion (clamp at least three non-collinear vertices)")


def vertex_areas(pattern):
    """Reference area attributed to each vertex (a quarter of each adjacent panel), pattern.shape."""
    A = pattern.panel_areas()
    out = np.zeros(pattern.shape)
    for dr in (0, 1):
        for dc in (0, 1):
            out[dr:dr + A.shape[0], dc:dc + A.shape[1]] += 0.25 * A
    return out


def point_force(pattern, mask, vector):
    """Force ``vector`` (3,) on each vertex of ``mask``; returns the (n1, n2, 3) force array."""
    v = _finite("force vector", vector, (3,))
    return np.asarray(mask, dtype=float)[..., None] * v


def distributed_force(pattern, density, mask=None):
    """Force per unit reference area ``density`` (3,), lumped to the vertices (of ``mask``, or all)."""
    q = _finite("force density", density, (3,))
    A = vertex_areas(pattern)
    if mask is not None:
        A = A * np.asarray(mask, dtype=float)
    return A[..., None] * q


def couple_forces(y, mask, moment):
    """Dead forces on the vertices of ``mask`` (positions ``y``, pattern.shape + (3,)) with zero
    resultant and moment ``moment`` (3,) about their centroid: f_k = w x r_k, r_k = y_k - centroid,
    with J w = moment, J = sum_k (|r_k|^2 I - r_k r_k^T) - the least-squares forces (smallest
    sum |f_k|^2) with that resultant and moment, i.e. the force field of a rigid rotation rate.
    Refuses a set that cannot carry the moment (fewer than two vertices, or collinear vertices
    and a moment with a component along their line); returns the (n1, n2, 3) force array."""
    M = _finite("moment", moment, (3,))
    mask = np.asarray(mask, dtype=bool)
    pts = np.asarray(y, dtype=float)[mask]
    out = np.zeros(mask.shape + (3,))
    if len(pts) < 2:
        raise SceneError(f"a couple needs at least two vertices to act on, the set has {len(pts)}")
    r = pts - pts.mean(axis=0)
    J = np.sum(r * r) * np.eye(3) - r.T @ r
    evals, evecs = np.linalg.eigh(J)
    scale = evals[-1]
    weak = evals <= 1e-12 * scale
    if np.any(weak) and np.any(np.abs(evecs[:, weak].T @ M) > 1e-12 * max(np.linalg.norm(M), 1e-300)):
        raise SceneError("the vertex set of a couple is collinear: it cannot carry a moment about its own line")
    inv = np.where(weak, 0.0, 1.0 / np.where(weak, 1.0, evals))
    w = evecs @ (inv * (evecs.T @ M))
    out[mask] = np.cross(w, r)
    return out


__all__ = ["Clamp", "Motion", "SIDES", "centre_pins", "check_pins_rigid_motions", "corner_panel", "couple_forces",
           "distributed_force", "indices", "loose_corner", "point_force", "side", "strip", "vertex_areas"]
