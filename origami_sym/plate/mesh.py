"""Triangle meshes of the reference domain: rectangles, parallelograms along (u0~, v0~), disks.

Sides are named as in the bar-and-hinge scenes (:mod:`origami_sym.equilibrium.scene`): for a
parallelogram x = eta1 u0~ + eta2 v0~, eta in [0, L1] x [0, L2], "left"/"right" are eta1 = 0 / L1
(the sides normal to u0 in the lattice sense, minimal / maximal i), "bottom"/"top" eta2 = 0 / L2.
A rectangle is the parallelogram of the Cartesian axes. A disk has no sides (boundary "all").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from origami_sym.errors import PlateError

SIDES = ("left", "right", "bottom", "top")
KINDS = ("parallelogram", "rectangle", "disk")


def _skfem():
    try:
        import skfem
    except ImportError as exc:  # optional dependency (extra "plate")
        raise PlateError("the plate solver needs scikit-fem: pip install 'origami-sym[plate]'") from exc
    return skfem


@dataclass
class PlateMesh:
    """A skfem MeshTri with the map to lattice coordinates and named boundary facets."""

    mesh: object
    kind: str
    U: np.ndarray  # (2, 2): columns are the edge directions d1, d2 (reference coordinates)
    lengths: tuple
    n: int
    origin: np.ndarray = field(default_factory=lambda: np.zeros(2))

    @property
    def area(self):
        if self.kind == "disk":
            return float(np.pi * self.lengths[0] ** 2)
        return float(abs(np.linalg.det(self.U)) * self.lengths[0] * self.lengths[1])

    def eta(self, x):
        """Lattice coordinates of points x (2, ...)."""
        x = np.asarray(x, dtype=float)
        x = x - self.origin.reshape((2,) + (1,) * (x.ndim - 1))
        return np.einsum("ij,j...->i...", np.linalg.inv(self.U), x)

    def side_facets(self, side):
        """Boundary facets on a named side ("all": the whole boundary)."""
        m = self.mesh
        bf = m.boundary_facets()
        if side == "all":
            return bf
        if self.kind == "disk":
            raise PlateError(f"a disk has no side {side!r}; use side = \"all\"")
        if side not in SIDES:
            raise PlateError(f"unknown side {side!r}; known: {', '.join(SIDES)} (or all)")
        mid = m.p[:, m.facets[:, bf]].mean(axis=1)
        eta = self.eta(mid)
        axis, value = {"left": (0, 0.0), "right": (0, self.lengths[0]),
                       "bottom": (1, 0.0), "top": (1, self.lengths[1])}[side]
        tol = 1e-9 * max(self.lengths)
        return bf[np.abs(eta[axis] - value) < tol]

    def describe(self):
        return {"kind": self.kind, "n": self.n, "lengths": list(self.lengths), "edges": self.U.T.tolist(),
                "vertices": int(self.mesh.p.shape[1]), "triangles": int(self.mesh.t.shape[1]),
                "h": float(self.h)}

    @property
    def h(self):
        m = self.mesh
        e = m.p[:, m.facets[0]] - m.p[:, m.facets[1]]
        return float(np.max(np.linalg.norm(e, axis=0)))


def _check_n(n):
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= 512:
        raise PlateError(f"mesh resolution must be a whole number in 1..512, got {n!r}")
    return int(n)


def _check_lengths(lengths):
    try:
        L = tuple(float(x) for x in lengths)
    except (TypeError, ValueError) as exc:
        raise PlateError(f"domain size must be two positive numbers, got {lengths!r}") from exc
    if len(L) != 2 or not all(np.isfinite(L)) or min(L) <= 0:
        raise PlateError(f"domain size must be two positive finite numbers, got {lengths!r}")
    return L


def parallelogram(U0, n, lengths=(4.0, 4.0), origin=(0.0, 0.0), kind="parallelogram"):
    """x = origin + eta1 d1 + eta2 d2 (d1, d2 the columns of U0: u0~, v0~), eta in [0, L1] x [0, L2],
    n x n cells of two triangles each."""
    skfem = _skfem()
    n, L = _check_n(n), _check_lengths(lengths)
    U = np.asarray(U0, dtype=float)
    if U.shape != (2, 2) or not np.all(np.isfinite(U)) or abs(np.linalg.det(U)) < 1e-12:
        raise PlateError(f"parallelogram edges must be two independent finite 2-vectors, got {U0!r}")
    base = skfem.MeshTri.init_tensor(np.linspace(0.0, L[0], n + 1), np.linspace(0.0, L[1], n + 1))
    p = U @ base.p + np.asarray(origin, dtype=float)[:, None]
    return PlateMesh(skfem.MeshTri(p, base.t), kind, U, L, n, np.asarray(origin, dtype=float))


def rectangle(n, lengths=(4.0, 4.0)):
    return parallelogram(np.eye(2), n, lengths, kind="rectangle")


def disk(n, radius=2.0):
    """A disk of the given radius centred at (radius, radius) (so it fits the default square);
    skfem's refined circle mesh with about n segments per radius."""
    skfem = _skfem()
    n = _check_n(n)
    radius = float(radius)
    if not (np.isfinite(radius) and radius > 0):
        raise PlateError(f"disk radius must be a positive number, got {radius!r}")
    refs = max(1, int(np.ceil(np.log2(max(n, 2)))) - 1)
    m = skfem.MeshTri.init_circle(refs)
    return PlateMesh(skfem.MeshTri(radius * m.p + radius, m.t), "disk", np.eye(2), (radius, radius), n,
                     np.array([radius, radius]))


def build(kind, n, U0, lengths=(4.0, 4.0)):
    if kind == "parallelogram":
        return parallelogram(U0, n, lengths)
    if kind == "rectangle":
        return rectangle(n, lengths)
    if kind == "disk":
        return disk(n, lengths[0] / 2)
    raise PlateError(f"mesh kind must be one of {', '.join(KINDS)}, got {kind!r}")
