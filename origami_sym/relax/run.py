"""``run_relax``: one call from a design and a scene to relaxed shapes, energies, tables and files.

Scenes: ``"recovery"`` (the energy limit from below, :mod:`origami_sym.relax.recovery_scene`,
with ``mode`` = bend | twist | mixed), ``"bend"`` / ``"twist"`` (:mod:`origami_sym.relax.scene`,
with ``angle`` in radians), or a path to a TOML scene file. Result (the ``--json`` object of
``origami-sym relax``): ``design``, ``scene``, ``model`` (exponents, Hessians, fold convention),
``solver``, ``levels`` - one entry per l = 2^-K with ``ell, level, vertices, free_dofs, clamped,
E_initial {str, bend, fold, total}, E_final {...}, iterations, grad_norm, converged, solver``
(plus the scene's measures) - and for ``recovery`` ``E_eff`` and fitted ``orders``.
"""

from __future__ import annotations

import json
import os
import pathlib
import tempfile

import numpy as np

from origami_sym.errors import SceneError
from origami_sym.relax.newton import SOLVERS, NewtonOptions

SCENES = ("recovery", "bend", "twist")
MODES = ("bend", "twist", "mixed")


def _model(alpha_s, alpha_f, bending_hessian):
    from origami_sym.barhinge.energy import BarHingeModel
    from origami_sym.tensors.bending import hessians

    H = np.stack([np.array(h.tolist(), dtype=float) for h in hessians(bending_hessian)])
    return BarHingeModel(alpha_s=alpha_s, alpha_f=alpha_f, bending_hessians=H)


def _design(design):
    from origami_sym.designs.parse import parse_design

    if isinstance(design, str) and design.endswith(".fold"):
        return load_fold(design)
    return parse_design(design) if isinstance(design, str) else design


def load_fold(path):
    """FOLD import (issue 12, item 4) is being written in origami_sym/barhinge/fold.py by another
    engineer; until it lands a .fold input is refused with this message."""
    raise SceneError(f"{path}: FOLD import is not available in this build yet (origami_sym.barhinge.fold "
                     "has only the writer); pass a DESIGN")


def _prepare_out(out):
    if out is None:
        return None
    out = pathlib.Path(out)
    if out.exists() and not out.is_dir():
        raise SceneError(f"--out {out} exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    return out


def _atomic_write(path, text):
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(text)
    os.replace(tmp, path)


def export_fold(path, pattern, y, clamped, model_info, title):
    """FOLD 1.2 file of vertices y via origami_sym.barhinge.fold's writer, with the custom
    properties of issue 12 (clamped 0/1 and the (i, j) labels of Fig:oridom per vertex, the model).
    The one place that calls the FOLD code, so that it can be re-pointed to the new FOLD modules."""
    from origami_sym.barhinge.fold import fold_document

    doc = fold_document(pattern, y, title=title)
    i, j = pattern.indices()
    doc["vertices_origamisym:clamped"] = np.asarray(clamped, dtype=int).reshape(-1).tolist()
    doc["vertices_origamisym:ij"] = np.stack([i.reshape(-1), j.reshape(-1)], axis=1).tolist()
    doc["file_origamisym:model"] = model_info
    _atomic_write(pathlib.Path(path), json.dumps(doc))


def _scene_pattern(design, ell, cells):
    from origami_sym.barhinge.pattern import pattern_for

    M, N = cells if cells is not None else (int(round(4 / ell)) - 1,) * 2
    return pattern_for(design, ell, M, N)


def _loaded_level(design, plan, level, model, cells, fold_convention, options, keep):
    from origami_sym.kinematics.numeric import NumericMechanism
    from origami_sym.relax.assembly import System
    from origami_sym.relax.solve import relax
    from origami_sym.relax.surface import effective_surface

    ell = 2.0 ** -level
    pattern = _scene_pattern(design, ell, cells)
    x = pattern.reference()
    clamps, forces = plan.build(pattern, x)
    system = System(pattern, model, fold_convention=fold_convention)
    y, summary = relax(system, x, clamps, forces=forces, load_steps=plan.load_steps, options=options)
    surf = effective_surface(pattern, x, y)
    arrays = surf.pop("arrays") if surf is not None else None
    state = NumericMechanism(design).state(0.0)
    row = {"ell": ell, "level": level, **summary, "clamps": [c.label for c in clamps], "effective_surface": surf,
           "nu_reference": float(state.nu), "signGC_bend_expected": int(np.sign(state.nu)),
           "signGC_twist_expected": -1}
    if keep:
        row["arrays"] = {"pattern": pattern, "x": x, "initial": x, "relaxed": y,
                         "clamped": system.clamped.reshape(pattern.shape), "surface": arrays}
    return row


def run_relax(design, scene="recovery", mode="bend", levels=(3,), angle=0.2, alpha_s=-3.0, alpha_f=1.0,
              bending_hessian=None, fold_convention="both", cells=None, load_steps=None, gtol=1e-10,
              max_iter=60, solver="superlu", out=None, keep=False):
    """Relax ``design`` (DESIGN text or a Design) in ``scene`` for l = 2^-K, K in ``levels``.

    ``bending_hessian``: (H11, H12, H22) for all panels (default identity); ``fold_convention``:
    "both" (eq:foldBarHinge as printed) or "each" (see :mod:`origami_sym.relax.assembly`);
    ``out``: directory for reference/initial/relaxed FOLD files, table.md, table.json, plots.
    ``solver``: "superlu" (SciPy, default) or "pardiso" (optional pypardiso).
    ``keep=True`` keeps the vertex arrays under ``levels[k]["arrays"]`` (not JSON)."""
    from origami_sym.relax.assembly import CONVENTIONS
    from origami_sym.relax.scene import bend, load_scene_file, twist

    settings = {}
    if isinstance(scene, (str, os.PathLike)) and str(scene).endswith(".toml"):
        plan, settings = load_scene_file(scene)
        scene_name = str(scene)
    elif scene in SCENES:
        plan, scene_name = None, scene
    else:
        raise SceneError(f"unknown scene {scene!r}; scenes are {', '.join(SCENES)} or a .toml scene file")
    if design is None:
        design = settings.get("design")
        if design is None:
            raise SceneError("no design given (pass DESIGN, or set design = \"...\" in the scene file)")
    levels = list(settings.get("levels", levels))
    for k in levels:
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 1 <= k <= 12:
            raise SceneError(f"level K must be a whole number in 1..12 (l = 2^-K), got {k!r}")
    alpha_s, alpha_f = settings.get("alpha_s", alpha_s), settings.get("alpha_f", alpha_f)
    bending_hessian = settings.get("bending_hessian", bending_hessian)
    fold_convention = settings.get("fold_convention", fold_convention)
    if fold_convention not in CONVENTIONS:
        raise SceneError(f"fold convention must be one of {', '.join(CONVENTIONS)}, got {fold_convention!r}")
    cells = settings.get("cells", cells)
    if mode not in MODES:
        raise SceneError(f"unknown mode {mode!r}; modes are {', '.join(MODES)}")
    out = _prepare_out(out)
    d = _design(design)
    model = _model(alpha_s, alpha_f, bending_hessian)
    options = NewtonOptions(gtol=gtol, max_iter=max_iter, solver=solver)
    model_info = {"alpha_s": model.alpha_s, "alpha_b": model.alpha_b, "alpha_f": model.alpha_f,
                  "stretching_hessian": model.phi_str.H.tolist(), "bending_hessians": model.bending_hessians.tolist(),
                  "fold_hessian": model.phi_fold.H.tolist(), "fold_convention": fold_convention}
    result = {"design": d.label if hasattr(d, "label") else str(design), "scene": scene_name, "model": model_info,
              "solver": SOLVERS[solver]}
    keep_arrays = keep or out is not None
    if scene_name == "recovery":
        from origami_sym.relax.recovery_scene import recovery_study
        from origami_sym.surface.output import compute_mode

        m = compute_mode(d, mode, n=(21, 21), hessians=bending_hessian)
        study = recovery_study(m, levels, model, fold_convention, options, keep=keep_arrays)
        result.update(mode=mode, E_eff=study["E_eff"], orders=study["orders"], levels=study["levels"])
    else:
        if plan is None:
            plan = bend(angle) if scene_name == "bend" else twist(angle)
            if load_steps is not None:
                plan.load_steps = load_steps
            result["angle"] = angle
        result["levels"] = [_loaded_level(d, plan, k, model, cells, fold_convention, options, keep_arrays)
                            for k in levels]
    if out is not None:
        from origami_sym.relax.report import write_outputs

        write_outputs(out, result, model_info)
    if not keep:
        for r in result["levels"]:
            r.pop("arrays", None)
    return result


__all__ = ["MODES", "SCENES", "export_fold", "load_fold", "run_relax"]
