"""Load cases of the plate, in the scene vocabulary of the bar-and-hinge solver (origami_sym.equilibrium).

Built-ins ("left"/"right" are the sides eta1 = 0 / L1 normal to u0 in the lattice sense, as in
:mod:`origami_sym.equilibrium.scene`):

* ``bend(angle)``: the left side clamped, the right side moved rigidly as the end of a circular
  arc of turning angle ``angle`` (rotation about u x n through the arc end): the boundary motion
  of relax's ``bend``;
* ``twist(angle)``: left / right sides rotated by -angle/2, +angle/2 about u0 through their centroids;
* ``stretch(strain)``: left clamped, right translated by strain L1 |u0~| along u0 (in-plane; the
  Poisson effect);
* ``recovery``: a 1D soft mode of Appendix C (Fig. 9 presets) imposed on the whole boundary
  (y_eff, grad y_eff, the Hessian of y_eff at boundary vertices, theta).

A scene file is relax's TOML (the same keys; keys the plate does not use are accepted and
ignored only where relax defines them: ``levels``, ``load_steps``, ``model``): ``[[clamp]]`` with
``side`` (left | right | bottom | top), ``cells`` (0: the side pinned (y only), >= 1: clamped
(y, grad y = rigid, theta = 0)), optional ``[clamp.rotate]`` (axis, angle, centre = "centroid" or
[x, y, z]) and ``[clamp.translate]`` (vector); ``[[force]]`` with ``all = true`` and ``density``
(force per unit reference area); ``[model] fold_energy_scale = S`` (the plate's folding energy
S int W_fold(theta) dA, docs/plate/model.md; relax's own ``[model]`` keys are accepted and ignored).
``kind = "bend" | "twist" | "stretch"`` with ``angle`` (relax's default when absent) instead of
``[[clamp]]`` tables gives the built-in load case, as in relax. ``strip`` / ``indices`` sets, point
forces (``vector``) and ``[[moment]]`` tables name pattern vertices, which the plate does not have:
they are refused with a message saying so.
"""

from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass, field

import numpy as np

from origami_sym.equilibrium.scene import DEFAULT_ANGLE as FILE_DEFAULT_ANGLE
from origami_sym.equilibrium.scene import SCENE_MODEL_KEYS, check_keys, file_kind, finite_number, read_toml, vector3
from origami_sym.errors import PlateError

BUILTIN = ("bend", "twist", "stretch", "recovery")
TOP_KEYS = {"kind", "angle", "design", "levels", "cells", "load_steps", "model", "clamp", "force", "moment"}
CLAMP_KEYS = {"side", "strip", "indices", "cells", "rotate", "translate"}
ROTATE_KEYS = {"axis", "angle", "centre"}
TRANSLATE_KEYS = {"vector"}
FORCE_KEYS = {"side", "indices", "all", "cells", "vector", "density"}
DEFAULT_ANGLE = {"bend": 0.3, "twist": 0.3, "stretch": 0.02}


def rotation(axis, angle):
    axis = np.asarray(axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    K = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


@dataclass
class Motion:
    """y -> Q (y - centre) + centre + shift (a rigid motion of the reference sheet)."""

    Q: np.ndarray = field(default_factory=lambda: np.eye(3))
    centre: np.ndarray = field(default_factory=lambda: np.zeros(3))
    shift: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def apply(self, p):
        return (p - self.centre) @ self.Q.T + self.centre + self.shift


@dataclass
class Clamp:
    side: str
    clamped: bool  # True: y and grad y (rigid) and theta = 0; False: y only
    axis: np.ndarray | None = None
    angle: float = 0.0
    centre: object = "centroid"
    shift: np.ndarray = field(default_factory=lambda: np.zeros(3))
    arc: dict | None = None  # bend: the right side follows the arc end (ArcMotion of relax)


@dataclass
class Scene:
    kind: str
    angle: float = 0.0
    clamps: list = field(default_factory=list)
    body_force: np.ndarray | None = None
    settings: dict = field(default_factory=dict)
    mode_kind: str = "bend"

    def describe(self):
        return {"kind": self.kind, "angle": self.angle, "clamps": [c.side for c in self.clamps],
                "mode": self.mode_kind if self.kind == "recovery" else None}


def _finite(value, where):
    return finite_number(value, where, PlateError)


def builtin(kind, angle=None, mode="bend"):
    if kind not in BUILTIN:
        raise PlateError(f"scene must be one of {', '.join(BUILTIN)} or a .toml file, got {kind!r}")
    a = DEFAULT_ANGLE.get(kind, 0.0) if angle is None else _finite(angle, "scene angle")
    if kind == "bend":
        return Scene("bend", a, [Clamp("left", True), Clamp("right", True, arc={"angle": a})])
    if kind == "twist":
        return Scene("twist", a, [Clamp("left", True, np.array([1.0, 0, 0]), -a / 2),
                                  Clamp("right", True, np.array([1.0, 0, 0]), a / 2)])
    if kind == "stretch":
        return Scene("stretch", a, [Clamp("left", True), Clamp("right", True, shift=np.array([a, 0.0, 0.0]))])
    if mode not in ("bend", "twist", "mixed"):
        raise PlateError(f"recovery mode must be bend, twist or mixed, got {mode!r}")
    return Scene("recovery", 0.0, [], mode_kind=mode)


def _check_keys(table, allowed, where):
    return check_keys(table, allowed, where, PlateError)


def _vector(value, where):
    return vector3(value, where, PlateError)


def load_scene_file(path):
    path = pathlib.Path(path)
    data = read_toml(path, PlateError)
    _check_keys(data, TOP_KEYS, f"scene file {path.name}")
    settings = {k: data[k] for k in ("design", "levels", "cells") if k in data}
    model = data.get("model", {})
    _check_keys(model, SCENE_MODEL_KEYS, "[model]")  # relax's keys are ignored here
    if "fold_energy_scale" in model:
        scale = _finite(model["fold_energy_scale"], "model.fold_energy_scale")
        if scale < 0:
            raise PlateError(f"model.fold_energy_scale must be >= 0, got {scale!r}")
        settings["fold_energy_scale"] = scale
    if data.get("moment"):
        raise PlateError("[[moment]] tables load pattern vertices, which the plate does not have")
    kind = file_kind(data, PlateError)
    # a file's kind without an angle takes relax's default, so that one file moves both models alike
    angle = data.get("angle", FILE_DEFAULT_ANGLE.get(kind))
    clamps = builtin(kind, angle).clamps if kind is not None else []
    for k, spec in enumerate(data.get("clamp", [])):
        where = f"clamp[{k}]"
        _check_keys(spec, CLAMP_KEYS, where)
        if "strip" in spec or "indices" in spec:
            raise PlateError(f"{where}: strip / indices name pattern vertices; the plate takes side = ...")
        if "side" not in spec:
            raise PlateError(f"{where} needs side = left | right | bottom | top")
        cells = spec.get("cells", 0)
        if isinstance(cells, bool) or not isinstance(cells, int) or cells < 0:
            raise PlateError(f"{where}.cells must be a whole number >= 0, got {cells!r}")
        rot, tr = spec.get("rotate", {}), spec.get("translate", {})
        _check_keys(rot, ROTATE_KEYS, f"{where}.rotate")
        _check_keys(tr, TRANSLATE_KEYS, f"{where}.translate")
        angle = _finite(rot.get("angle", 0.0), f"{where}.rotate.angle")
        axis = _vector(rot["axis"], f"{where}.rotate.axis") if "axis" in rot else None
        if angle != 0.0 and axis is None:
            raise PlateError(f"{where}.rotate needs an axis")
        if axis is not None and np.linalg.norm(axis) == 0:
            raise PlateError(f"{where}.rotate.axis must be non-zero")
        centre = rot.get("centre", "centroid")
        if centre != "centroid":
            centre = _vector(centre, f"{where}.rotate.centre")
        shift = _vector(tr["vector"], f"{where}.translate.vector") if "vector" in tr else np.zeros(3)
        clamps.append(Clamp(spec["side"], cells >= 1, axis, angle, centre, shift))
    body = None
    for k, spec in enumerate(data.get("force", [])):
        where = f"force[{k}]"
        _check_keys(spec, FORCE_KEYS, where)
        if "vector" in spec or "indices" in spec or "side" in spec:
            raise PlateError(f"{where}: the plate takes distributed loads only (all = true, density = [fx, fy, fz] "
                             "per unit reference area); point forces per vertex depend on the cell size")
        if spec.get("all") is not True or "density" not in spec:
            raise PlateError(f"{where} needs all = true and density = [fx, fy, fz]")
        f = _vector(spec["density"], f"{where}.density")
        body = f if body is None else body + f
    if not clamps:
        raise PlateError(f"scene file {path.name} clamps nothing: give at least one [[clamp]] with a side")
    if kind is not None:
        return Scene(kind, builtin(kind, angle).angle, clamps, body, settings)
    return Scene("file", 0.0, clamps, body, settings)



def resolve(scene, angle=None, mode="bend"):
    """A Scene from a built-in name, a .toml path or a Scene."""
    if isinstance(scene, Scene):
        return scene
    if isinstance(scene, (str, pathlib.Path)) and str(scene).endswith(".toml"):
        return load_scene_file(scene)
    return builtin(str(scene), angle, mode)
