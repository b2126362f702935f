"""Scenes: what is clamped, moved and loaded - the built-in bend / twist scenes and TOML scene files.

A :class:`ScenePlan` turns a pattern (and its initial vertices) into a list of
:class:`~origami_sym.equilibrium.boundary.Clamp` and a force array. Built-ins (issue 12, item 6;
"left"/"right" are the sides normal to u0, i.e. minimal / maximal i):

* ``bend(phi)``: clamp the left side (a strip one cell wide) and move the right one rigidly as the
  end of a circular arc of turning angle phi (rotation by phi about the axis along v0 through the
  arc centre): the boundary data of uniform bending of the midline, without stretching it;
* ``twist(phi)``: rotate the left and right strips by -phi/2 and +phi/2 about the axis along u0
  through their centroids;
* ``stretch(strain)``: clamp the left strip and translate the right one in-plane along u0 by
  strain L1 |u0~| (L1 = M l, the pattern's extent in the lattice coordinate along u0, i.e. the
  plate's domain [0, M l] x [0, N l]; u0~ the projection of u0 = t1 - t3): the plate's
  ``stretch`` (origami_sym.plate.scene), the in-plane Poisson effect (default strain 0.02).

A scene file (TOML, parsed with tomllib, nothing evaluated)::

    kind = "stretch"            # optional: a built-in scene (bend | twist | stretch) with its own
    angle = 0.02                # clamps, angle (radians) or strain (stretch); then no [[clamp]] table
    design = "miura()"          # optional, DESIGN syntax; the command line's DESIGN wins
    levels = [3, 4]             # optional, l = 2^-K
    cells = [15, 15]            # optional, M x N cells (default 4/l - 1 each)
    load_steps = 8              # optional
    [model]                     # optional: alpha_s, alpha_f, bending_hessian = [H11, H12, H22],
    alpha_s = -3.0              #           fold_convention = "both" | "each"
    [[clamp]]                   # one or more; exactly one of side / strip / indices / centre /
    side = "left"               # corner_panel; side: left | right | bottom | top; centre = true:
                                # three corners of the central panel; corner_panel = true: the four
                                # corners of the top-right panel (both only remove the rigid motions,
                                # for force loads; corner_panel also holds the loose corner)
    cells = 1                   # width in cells (0 = outermost vertex row)
    [clamp.rotate]              # optional rigid motion of this set
    axis = [0, 1, 0]
    angle = 0.2                 # radians
    centre = "centroid"         # or [x, y, z]
    [clamp.translate]
    vector = [0, 0, 0.1]
    [[force]]                   # optional; exactly one of vector (point force on each vertex of
    side = "top"                # the set) / density (per unit reference area); set: side, indices
    vector = [0, 0, -1e-3]      # or all = true
    [[moment]]                  # optional; a pure couple spread over a vertex set (side or indices,
    side = "right"              # cells as for clamps): dead forces with zero resultant and this
    cells = 1                   # moment about the set's centroid (boundary.couple_forces; the
                                # loose top-right corner, boundary.loose_corner, takes no share);
    about = "v0"                # exactly one of vector = [Mx, My, Mz] or about = u0 | v0 | normal
    magnitude = 0.05            # (unit vectors of the lattice axes and their normal) with magnitude

Every table is checked for unknown keys, every number for finiteness; a clamp set that leaves a
rigid motion free is refused when the scene is built (:func:`check_pins_rigid_motions`).
"""

from __future__ import annotations

import math
import pathlib
import tomllib
from dataclasses import dataclass, field

import numpy as np

from origami_sym.equilibrium import boundary as bc
from origami_sym.errors import SceneError


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def lattice_axes(pattern):
    t = pattern.t_r
    u0, v0 = t[0] - t[2], t[1] - t[3]
    return _unit([u0[0], u0[1], 0.0]), _unit([v0[0], v0[1], 0.0])


@dataclass
class ScenePlan:
    kind: str
    angle: float = 0.0
    clamp_specs: list = field(default_factory=list)
    force_specs: list = field(default_factory=list)
    load_steps: int | None = None
    moment_specs: list = field(default_factory=list)

    def build(self, pattern, y0):
        if self.kind == "bend":
            clamps = _bend(pattern, y0, self.angle)
        elif self.kind == "twist":
            clamps = _twist(pattern, y0, self.angle)
        elif self.kind == "stretch":
            clamps = _stretch(pattern, y0, self.angle)
        else:
            clamps = [_clamp_from_spec(pattern, y0, s, k) for k, s in enumerate(self.clamp_specs)]
        forces = None
        for k, s in enumerate(self.force_specs):
            f = _force_from_spec(pattern, s, k)
            forces = f if forces is None else forces + f
        for k, s in enumerate(self.moment_specs):
            f = _moment_from_spec(pattern, y0, s, k)
            forces = f if forces is None else forces + f
        bc.check_pins_rigid_motions(y0, bc_mask(clamps, pattern))
        return clamps, forces


def bc_mask(clamps, pattern):
    m = np.zeros(pattern.shape, bool)
    for c in clamps:
        m |= c.mask
    return m


def _finite_angle(angle):
    if isinstance(angle, bool) or not (isinstance(angle, (int, float)) and math.isfinite(angle)):
        raise SceneError(f"scene angle must be a finite number (radians; the strain for stretch), got {angle!r}")
    return float(angle)


@dataclass
class ArcMotion:
    """The rigid motion of an end strip of a sheet bent into a circular arc of turning angle s phi
    (uniform curvature s phi / L, midline length L kept): the strip's centroid c goes to the arc's
    end, its orientation turns by s phi about u x n (tangent u towards the normal n)."""

    c_left: np.ndarray
    c: np.ndarray
    u: np.ndarray
    n: np.ndarray
    angle: float

    def apply(self, p, s=1.0):
        a = s * self.angle
        L = float(np.dot(self.c - self.c_left, self.u))
        # R sin(a) and R (1 - cos(a)) with R = L / a, in forms that stay accurate as a -> 0
        along = L * np.sinc(a / np.pi)
        up = L * (a / 2) * np.sinc(a / (2 * np.pi)) ** 2
        end = self.c_left + along * self.u + up * self.n + (self.c - self.c_left - L * self.u)
        turn = bc.Motion(np.cross(self.u, self.n), a, self.c)
        return turn.apply(p) - self.c + end


def _bend(pattern, y0, phi):
    u, v = lattice_axes(pattern)
    left, right = bc.side(pattern, "left", 1), bc.side(pattern, "right", 1)
    n = np.cross(u, v)
    n /= np.linalg.norm(n)
    motion = ArcMotion(y0[left].mean(axis=0), y0[right].mean(axis=0), u, n, phi)
    return [bc.Clamp(left, None, "left side"),
            bc.Clamp(right, motion, f"right side moved as the end of a circular arc of turning angle {phi:g}")]


def _twist(pattern, y0, phi):
    u, v = lattice_axes(pattern)
    left, right = bc.side(pattern, "left", 1), bc.side(pattern, "right", 1)
    return [bc.Clamp(left, bc.Motion(u, -phi / 2, y0[left].mean(axis=0)), f"left side rotated {-phi / 2:g} about u0"),
            bc.Clamp(right, bc.Motion(u, phi / 2, y0[right].mean(axis=0)), f"right side rotated {phi / 2:g} about u0")]


def stretch_translation(pattern, strain):
    """The right strip's translation of ``stretch(strain)``: strain L1 |u0~| along u0 (unit,
    in-plane), L1 = M l - the plate's ``stretch_shift`` on the plate domain of this pattern."""
    u0 = pattern.t_r[0] - pattern.t_r[2]
    L1 = pattern.M * pattern.ell * float(np.hypot(u0[0], u0[1]))
    return strain * L1 * lattice_axes(pattern)[0]


def _stretch(pattern, y0, strain):
    left, right = bc.side(pattern, "left", 1), bc.side(pattern, "right", 1)
    shift = stretch_translation(pattern, strain)
    return [bc.Clamp(left, None, "left side"),
            bc.Clamp(right, bc.Motion(translation=shift),
                     f"right side translated by strain {strain:g} x L1 |u0~| along u0")]


def bend(angle):
    return ScenePlan("bend", _finite_angle(angle))


def twist(angle):
    return ScenePlan("twist", _finite_angle(angle))


def stretch(strain):
    return ScenePlan("stretch", _finite_angle(strain))


BUILTIN = {"bend": bend, "twist": twist, "stretch": stretch}
DEFAULT_ANGLE = {"bend": 0.2, "twist": 0.2, "stretch": 0.02}  # radians; stretch: the strain


# -- scene files --------------------------------------------------------------------------------
TOP_KEYS = {"kind", "angle", "design", "levels", "cells", "load_steps", "model", "clamp", "force", "moment"}
MODEL_KEYS = {"alpha_s", "alpha_f", "bending_hessian", "fold_convention"}
# one scene file drives both models: the plate's own [model] key (origami_sym.plate) is accepted, and ignored here
SCENE_MODEL_KEYS = MODEL_KEYS | {"fold_energy_scale"}
CLAMP_KEYS = {"side", "strip", "indices", "centre", "corner_panel", "cells", "rotate", "translate"}
ROTATE_KEYS = {"axis", "angle", "centre"}
TRANSLATE_KEYS = {"vector"}
FORCE_KEYS = {"side", "indices", "all", "cells", "vector", "density"}
MOMENT_KEYS = {"side", "indices", "cells", "vector", "about", "magnitude"}
MOMENT_AXES = ("u0", "v0", "normal")


# the scene-file validators, shared with the plate's scenes (which raise PlateError)
def read_toml(path, error=SceneError):
    """The tables of the TOML scene file ``path`` (parsed by tomllib: data only, nothing evaluated);
    a missing file or invalid TOML is one ``error`` naming the file."""
    try:
        return tomllib.loads(pathlib.Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError as exc:
        raise error(f"scene file {path} does not exist") from exc
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise error(f"scene file {path} is not valid TOML: {exc}") from exc


def check_keys(table, allowed, where, error=SceneError):
    if not isinstance(table, dict):
        raise error(f"{where} must be a table, got {type(table).__name__}")
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise error(f"unknown key {unknown[0]!r} in {where}; allowed: {', '.join(sorted(allowed))}")


def finite_number(value, where, error=SceneError):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise error(f"{where} must be a finite number, got {value!r}")
    return float(value)


def vector3(value, where, error=SceneError):
    if not (isinstance(value, list) and len(value) == 3):
        raise error(f"{where} must be a list of 3 numbers, got {value!r}")
    return np.array([finite_number(v, where, error) for v in value])



def _count(value, where, low=0):
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise SceneError(f"{where} must be a whole number >= {low}, got {value!r}")
    return value


def _vertex_set(pattern, spec, where, choices):
    given = [k for k in choices if k in spec]
    if len(given) != 1:
        raise SceneError(f"{where} needs exactly one of {', '.join(choices)}, got {given or 'none'}")
    k = given[0]
    width = _count(spec.get("cells", 1 if k == "strip" else 0), f"{where}.cells")
    if k == "side":
        return bc.side(pattern, spec["side"], width)
    if k == "strip":
        return bc.strip(pattern, _count(spec["strip"], f"{where}.strip", 1))
    if k in ("all", "centre", "corner_panel"):
        if spec[k] is not True:
            raise SceneError(f"{where}.{k} must be true when given")
        return {"all": lambda p: np.ones(p.shape, bool), "centre": bc.centre_pins,
                "corner_panel": bc.corner_panel}[k](pattern)
    return bc.indices(pattern, spec["indices"])


def _clamp_from_spec(pattern, y0, spec, k):
    where = f"clamp[{k}]"
    mask = _vertex_set(pattern, spec, where, ("side", "strip", "indices", "centre", "corner_panel"))
    motion = None
    if "rotate" in spec or "translate" in spec:
        rot, tr = spec.get("rotate", {}), spec.get("translate", {})
        check_keys(rot, ROTATE_KEYS, f"{where}.rotate")
        check_keys(tr, TRANSLATE_KEYS, f"{where}.translate")
        centre = rot.get("centre", "centroid")
        centre = y0[mask].mean(axis=0) if centre == "centroid" else vector3(centre, f"{where}.rotate.centre")
        angle = finite_number(rot.get("angle", 0.0), f"{where}.rotate.angle")
        axis = vector3(rot["axis"], f"{where}.rotate.axis") if "axis" in rot else None
        if angle != 0.0 and axis is None:
            raise SceneError(f"{where}.rotate needs an axis")
        motion = bc.Motion(axis, angle, centre, vector3(tr["vector"], f"{where}.translate.vector") if "vector" in tr else None)
    return bc.Clamp(mask, motion, where)


def _force_from_spec(pattern, spec, k):
    where = f"force[{k}]"
    mask = _vertex_set(pattern, spec, where, ("side", "indices", "all"))
    if ("vector" in spec) == ("density" in spec):
        raise SceneError(f"{where} needs exactly one of vector (point force per vertex) or density (per unit area)")
    if "vector" in spec:
        return bc.point_force(pattern, mask, vector3(spec["vector"], f"{where}.vector"))
    return bc.distributed_force(pattern, vector3(spec["density"], f"{where}.density"), mask)


def _check_moment(spec, where):
    """A [[moment]] table's numbers: ``vector`` (global frame), or ``magnitude`` about a lattice axis."""
    check_keys(spec, MOMENT_KEYS, where)
    if "side" in spec and spec["side"] not in bc.SIDES:
        raise SceneError(f"unknown side {spec['side']!r} in {where}; sides are {', '.join(bc.SIDES)}")
    if ("vector" in spec) == ("about" in spec or "magnitude" in spec):
        raise SceneError(f"{where} needs either vector = [Mx, My, Mz] or about = u0 | v0 | normal with magnitude")
    if "vector" in spec:
        return vector3(spec["vector"], f"{where}.vector")
    if spec.get("about") not in MOMENT_AXES:
        raise SceneError(f"{where}.about must be one of {', '.join(MOMENT_AXES)}, got {spec.get('about')!r}")
    if "magnitude" not in spec:
        raise SceneError(f"{where} needs a magnitude with about = {spec['about']}")
    return finite_number(spec["magnitude"], f"{where}.magnitude")


def _moment_vector(pattern, spec, where):
    """The moment vector; about = u0, v0: unit vectors of the projected lattice vectors, normal: their
    unit normal."""
    m = _check_moment(spec, where)
    if "vector" in spec:
        return m
    u, v = lattice_axes(pattern)
    n = _unit(np.cross(u, v))
    return m * {"u0": u, "v0": v, "normal": n}[spec["about"]]


def _moment_from_spec(pattern, y0, spec, k):
    where = f"moment[{k}]"
    # the loose corner (boundary.loose_corner) takes no share: a force on it has no linear response
    mask = _vertex_set(pattern, spec, where, ("side", "indices")) & ~bc.loose_corner(pattern)
    return bc.couple_forces(y0, mask, _moment_vector(pattern, spec, where))


def load_scene_file(path):
    """Parse and check a TOML scene file; returns (ScenePlan, settings dict: design, levels, cells,
    model) - the vertex sets are checked against the pattern when the scene is built."""
    path = pathlib.Path(path)
    data = read_toml(path)
    check_keys(data, TOP_KEYS, f"scene file {path.name}")
    settings = {}
    if "design" in data:
        if not isinstance(data["design"], str):
            raise SceneError("design must be a DESIGN string, e.g. \"miura()\"")
        settings["design"] = data["design"]
    if "levels" in data:
        lv = data["levels"]
        if not (isinstance(lv, list) and lv):
            raise SceneError(f"levels must be a non-empty list of whole numbers, got {lv!r}")
        settings["levels"] = [_count(v, "levels", 1) for v in lv]
    if "cells" in data:
        c = data["cells"]
        if not (isinstance(c, list) and len(c) == 2):
            raise SceneError(f"cells must be [M, N], got {c!r}")
        settings["cells"] = [_count(v, "cells", 3) for v in c]
    model = data.get("model", {})
    check_keys(model, SCENE_MODEL_KEYS, "[model]")
    for key in ("alpha_s", "alpha_f"):
        if key in model:
            settings[key] = finite_number(model[key], f"model.{key}")
    if "bending_hessian" in model:
        h = model["bending_hessian"]
        if not (isinstance(h, list) and len(h) == 3):
            raise SceneError(f"model.bending_hessian must be [H11, H12, H22], got {h!r}")
        settings["bending_hessian"] = [finite_number(v, "model.bending_hessian") for v in h]
    if "fold_convention" in model:
        settings["fold_convention"] = model["fold_convention"]
    clamps = data.get("clamp", [])
    forces = data.get("force", [])
    kind = file_kind(data)
    if kind is None and (not isinstance(clamps, list) or not clamps):
        raise SceneError("a scene file needs at least one [[clamp]] table (otherwise every rigid motion is free)")
    for k, c in enumerate(clamps):
        check_keys(c, CLAMP_KEYS, f"clamp[{k}]")
        if "side" in c and c["side"] not in bc.SIDES:
            raise SceneError(f"unknown side {c['side']!r} in clamp[{k}]; sides are {', '.join(bc.SIDES)}")
    if not isinstance(forces, list):
        raise SceneError("force must be an array of tables ([[force]])")
    moments = data.get("moment", [])
    if not isinstance(moments, list):
        raise SceneError("moment must be an array of tables ([[moment]])")
    for k, m in enumerate(moments):
        _check_moment(m, f"moment[{k}]")
    steps = data.get("load_steps")
    if steps is not None:
        steps = _count(steps, "load_steps", 1)
    # the numbers of rotations/translations/forces are checked here too (before any computation)
    for k, c in enumerate(clamps):
        for sub, keys in (("rotate", ROTATE_KEYS), ("translate", TRANSLATE_KEYS)):
            t = c.get(sub, {})
            check_keys(t, keys, f"clamp[{k}].{sub}")
            for name, val in t.items():
                if name == "centre" and val == "centroid":
                    continue
                (vector3 if isinstance(val, list) else finite_number)(val, f"clamp[{k}].{sub}.{name}")
    for k, f in enumerate(forces):
        for name in ("vector", "density"):
            if name in f:
                vector3(f[name], f"force[{k}].{name}")
    if kind is not None:
        angle = finite_number(data.get("angle", DEFAULT_ANGLE[kind]), "angle")
        return ScenePlan(kind, angle, [], forces, steps, moments), settings
    return ScenePlan("file", 0.0, clamps, forces, steps, moments), settings


def file_kind(data, error=SceneError):
    """``kind = bend | twist | stretch`` of a scene file (None: the file's own [[clamp]] tables);
    the plate reads it alike (``error``: its error class)."""
    kind = data.get("kind")
    if kind is None:
        if "angle" in data:
            raise error("angle needs kind = bend | twist | stretch (the file's [[clamp]] tables carry their own motions)")
        return None
    if not isinstance(kind, str) or kind not in BUILTIN:
        raise error(f"kind must be one of {', '.join(BUILTIN)}, got {kind!r}")
    if "clamp" in data:
        raise error(f"kind = {kind!r} clamps its own sides: drop the [[clamp]] tables (or drop kind)")
    return kind


__all__ = ["BUILTIN", "DEFAULT_ANGLE", "ScenePlan", "bend", "file_kind", "lattice_axes", "load_scene_file", "stretch",
           "stretch_translation", "twist"]
