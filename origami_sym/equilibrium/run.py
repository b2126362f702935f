"""``run_relax``: one call from a design and a scene to relaxed shapes, energies, tables and files.

Scenes: ``"recovery"`` (the energy limit from below, :mod:`origami_sym.equilibrium.recovery_scene`,
with ``mode`` = bend | twist | mixed), ``"bend"`` / ``"twist"`` (:mod:`origami_sym.equilibrium.scene`,
with ``angle`` in radians, default 0.2), ``"stretch"`` (``angle`` is the strain, default 0.02), or a
path to a TOML scene file. Result (the ``--json`` object of
``origami-sym relax``): ``design``, ``scene``, ``model`` (exponents, Hessians, fold convention),
``solver``, ``levels`` - one entry per l = 2^-K with ``ell, level, vertices, free_dofs, clamped,
E_initial {str, bend, fold, total}, E_final {...}, iterations, grad_norm, converged, solver``
(plus the scene's measures) - and for ``recovery`` ``E_eff`` and fitted ``orders``.
"""

from __future__ import annotations

import os
import pathlib

import numpy as np

from origami_sym.equilibrium.newton import SOLVERS, NewtonOptions
from origami_sym.errors import SceneError

SCENES = ("recovery", "bend", "twist", "stretch")
MODES = ("bend", "twist", "mixed")


def _model(alpha_s, alpha_f, bending_hessian):
    from origami_sym.barhinge.energy import BarHingeModel
    from origami_sym.tensors.bending import hessians

    H = np.stack([np.array(h.tolist(), dtype=float) for h in hessians(bending_hessian)])
    return BarHingeModel(alpha_s=alpha_s, alpha_f=alpha_f, bending_hessians=H)


def _is_fold(design):
    return isinstance(design, (str, os.PathLike)) and str(design).endswith(".fold")


def _design(design):
    from origami_sym.designs.parse import parse_design

    if _is_fold(design):
        return load_fold(design)
    return parse_design(design) if isinstance(design, str) else design


def load_fold(path):
    """A parallelogram pattern saved by any tool (quadrilateral faces, or triangulated quads with
    "F" diagonals), its grid topology checked and labelled as in Fig:oridom
    (:func:`origami_sym.barhinge.fold.read_fold`); relaxed from its reference frame."""
    from origami_sym.barhinge.fold import read_fold

    return read_fold(path)


def _nu_reference(pattern):
    """nu at theta = 0 of the pattern's own vertex, or None when its creases are not a valid
    design in the Bravais frame (a FOLD file from another tool may be placed anyhow)."""
    from origami_sym.designs.design import Design
    from origami_sym.errors import OrigamiSymError
    from origami_sym.kinematics.numeric import NumericMechanism

    try:
        d = Design.from_vectors(*[[float(x) for x in t] for t in pattern.t_r], label="fold")
        return float(NumericMechanism(d).state(0.0).nu)
    except OrigamiSymError:
        return None


def _prepare_out(out):
    if out is None:
        return None
    out = pathlib.Path(out)
    if out.exists() and not out.is_dir():
        raise SceneError(f"--out {out} exists and is not a directory")
    out.mkdir(parents=True, exist_ok=True)
    return out


def _scene_pattern(design, ell, cells):
    from origami_sym.barhinge.pattern import pattern_for

    M, N = cells if cells is not None else (int(round(4 / ell)) - 1,) * 2
    return pattern_for(design, ell, M, N)


def _loaded_level(design, plan, level, model, cells, fold_convention, options, keep, predictor):
    """One relaxation; ``design`` is a Design (pattern at l = 2^-level) or a FOLD pattern."""
    from origami_sym.barhinge.fold import FoldPattern
    from origami_sym.equilibrium.assembly import System
    from origami_sym.equilibrium.scene import stretch_translation
    from origami_sym.equilibrium.solve import relax
    from origami_sym.equilibrium.surface import effective_surface
    from origami_sym.kinematics.numeric import NumericMechanism

    if isinstance(design, FoldPattern):
        pattern = design.pattern
        ell = pattern.ell
    else:
        ell = 2.0 ** -level
        pattern = _scene_pattern(design, ell, cells)
    x = pattern.reference()
    clamps, forces = plan.build(pattern, x)
    system = System(pattern, model, fold_convention=fold_convention)
    y, summary = relax(system, x, clamps, forces=forces, load_steps=plan.load_steps, options=options,
                       predictor=predictor)
    surf = effective_surface(pattern, x, y)
    arrays = surf.pop("arrays") if surf is not None else None
    nu = _nu_reference(pattern) if isinstance(design, FoldPattern) else float(NumericMechanism(design).state(0.0).nu)
    row = {"ell": ell, "level": level, **summary, "clamps": [c.label for c in clamps], "effective_surface": surf,
           "nu_reference": nu, "signGC_bend_expected": None if nu is None else int(np.sign(nu)),
           "signGC_twist_expected": -1}
    if plan.kind == "stretch":
        # a mechanism stretched along u0 has -eps_u/eps_v = nu (eq:PoissonsRatioDesign), -eps_v/eps_u = 1/nu
        row["stretch"] = {"strain": plan.angle, "translation": stretch_translation(pattern, plan.angle).tolist(),
                          "nu_reference_inverse": None if not nu else 1.0 / nu}
    if keep:
        row["arrays"] = {"pattern": pattern, "x": x, "initial": x, "relaxed": y,
                         "clamped": system.clamped.reshape(pattern.shape), "surface": arrays}
    return row


def run_relax(design, scene="recovery", mode="bend", levels=(3,), angle=None, alpha_s=-3.0, alpha_f=1.0,
              bending_hessian=None, fold_convention="both", cells=None, load_steps=None, gtol=1e-10,
              max_iter=60, solver="auto", out=None, keep=False, predictor="secant"):
    """Relax ``design`` (DESIGN text, a Design, or a FOLD file of a parallelogram pattern) in
    ``scene`` for l = 2^-K, K in ``levels`` (a FOLD pattern is relaxed once, at its own l).

    ``bending_hessian``: (H11, H12, H22) for all panels (default identity); ``fold_convention``:
    "both" (eq:foldBarHinge as printed) or "each" (see :mod:`origami_sym.equilibrium.assembly`);
    ``out``: directory for reference/initial/relaxed FOLD files, table.md, table.json, plots.
    ``solver``: "auto" (default: CHOLMOD when cvxopt is installed, else SuperLU with nested
    dissection), "cholmod", "cholmod-nd", "superlu-nd", "superlu" or "pardiso" (see
    :mod:`origami_sym.equilibrium.linear`).
    ``angle``: bend / twist angle in radians (default 0.2), stretch strain (default 0.02).
    ``predictor``: start of each load step's Newton solve - "secant" (default: the previous
    equilibrium plus the last converged increment, :mod:`origami_sym.equilibrium.solve`) or "none".
    ``keep=True`` keeps the vertex arrays under ``levels[k]["arrays"]`` (not JSON)."""
    from origami_sym.designs.hessian import parse_hessian
    from origami_sym.equilibrium.assembly import CONVENTIONS
    from origami_sym.equilibrium.scene import BUILTIN, DEFAULT_ANGLE, load_scene_file
    from origami_sym.equilibrium.solve import PREDICTORS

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
    bending_hessian = parse_hessian(settings.get("bending_hessian", bending_hessian), "bending_hessian")
    fold_convention = settings.get("fold_convention", fold_convention)
    if fold_convention not in CONVENTIONS:
        raise SceneError(f"fold convention must be one of {', '.join(CONVENTIONS)}, got {fold_convention!r}")
    cells = settings.get("cells", cells)
    if mode not in MODES:
        raise SceneError(f"unknown mode {mode!r}; modes are {', '.join(MODES)}")
    if isinstance(max_iter, bool) or not isinstance(max_iter, (int, np.integer)) or max_iter < 1:
        raise SceneError(f"max_iter (Newton iterations per load step) must be a whole number >= 1, got {max_iter!r}")
    if predictor not in PREDICTORS:
        raise SceneError(f"unknown predictor {predictor!r}; predictors are {', '.join(PREDICTORS)}")
    out = _prepare_out(out)
    if _is_fold(design) and scene_name == "recovery":
        raise SceneError("a FOLD pattern carries no soft mode to recover: use --scene bend, twist or a scene file")
    d = _design(design)
    if _is_fold(design):
        levels = [None]
    model = _model(alpha_s, alpha_f, bending_hessian)
    options = NewtonOptions(gtol=gtol, max_iter=max_iter, solver=solver)
    if plan is None and scene_name in BUILTIN:
        angle = DEFAULT_ANGLE[scene_name] if angle is None else angle
        plan = BUILTIN[scene_name](angle)  # checks the angle before any computation
    model_info = {"alpha_s": model.alpha_s, "alpha_b": model.alpha_b, "alpha_f": model.alpha_f,
                  "stretching_hessian": model.phi_str.H.tolist(), "bending_hessians": model.bending_hessians.tolist(),
                  "fold_hessian": model.phi_fold.H.tolist(), "fold_convention": fold_convention}
    result = {"design": d.label if hasattr(d, "label") else str(design), "scene": scene_name, "model": model_info,
              "solver": SOLVERS[options.solver], "predictor": predictor}
    keep_arrays = keep or out is not None
    if scene_name == "recovery":
        from origami_sym.equilibrium.recovery_scene import recovery_study
        from origami_sym.surface.presets import compute_mode

        m = compute_mode(d, mode, n=(21, 21), hessians=bending_hessian)
        study = recovery_study(m, levels, model, fold_convention, options, keep=keep_arrays)
        result.update(mode=mode, E_eff=study["E_eff"], orders=study["orders"], levels=study["levels"])
    else:
        if scene_name in BUILTIN:
            if load_steps is not None:
                plan.load_steps = load_steps
            result["angle"] = angle
        elif plan.kind in BUILTIN:
            result["angle"] = plan.angle  # kind = ... in the scene file
        result["levels"] = [_loaded_level(d, plan, k, model, cells, fold_convention, options, keep_arrays, predictor)
                            for k in levels]
    if out is not None:
        from origami_sym.equilibrium.report import write_outputs

        write_outputs(out, result, model_info)
    if not keep:
        for r in result["levels"]:
            r.pop("arrays", None)
    return result


__all__ = ["MODES", "SCENES", "load_fold", "run_relax"]
