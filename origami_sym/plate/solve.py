"""``solve_plate``: the relaxed effective plate under a load case, by Newton's method with line search.

One call: design, scene (bend | twist | stretch | recovery | a TOML file | a Scene), mesh
resolution, penalties. The boundary motion is applied in ``load_steps`` equal increments; at each
step Newton's method (scikit-fem assembly, SuperLU on the free dofs, an Armijo backtracking line
search on the total energy, a diagonal shift when the tangent is not positive on the direction)
runs to ||r_free|| <= tol (1 + ||r_free at the step's start||), or until a full step is at the
round-off level of U (|d|_inf <= 1e-12 max(1, |U|_inf)). See docs/plate/model.md.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse.linalg as spla

from origami_sym.errors import PlateError
from origami_sym.plate import boundary as bnd
from origami_sym.plate import mesh as meshes
from origami_sym.plate import scene as scenes
from origami_sym.plate.moduli import DEFAULT_MARGIN, PlateModuli


@dataclass
class PlateModel:
    moduli: PlateModuli
    lattice: np.ndarray
    w_metric: float
    w_coupling: float
    regularization: str = "plate"
    eta: float = 0.0
    body_force: np.ndarray | None = None
    jet_load: np.ndarray | None = None  # (18, elements, points): work - int g* . J (manufactured solutions)
    fold_scale: float = 0.0  # S of S int W_fold(theta) dA (docs/plate/model.md); 0: no folding energy
    fold: object = None  # origami_sym.plate.fold_energy.FoldEnergy fitted to the moduli (when fold_scale > 0)


@dataclass
class PlateResult:
    design: object
    scene: object
    pmesh: object
    disc: object
    model: PlateModel
    U: np.ndarray
    energy: dict
    converged: bool
    newton_iterations: int
    residual_history: list
    fields: dict = field(default_factory=dict)
    E_eff: float | None = None
    timings: dict = field(default_factory=dict)
    mode: object = None

    @property
    def dofs(self):
        return int(self.disc.N)

    def summary(self):
        from origami_sym.plate.output import summary

        return summary(self)


def _positive(x, name):
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not np.isfinite(x) or x <= 0:
        raise PlateError(f"{name} must be a positive finite number, got {x!r}")
    return float(x)


def _nonnegative(x, name):
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not np.isfinite(x) or x < 0:
        raise PlateError(f"{name} must be a finite number >= 0, got {x!r}")
    return float(x)


def _lattice_axes(U0):
    u = np.array([U0[0, 0], U0[1, 0], 0.0])
    v = np.array([U0[0, 1], U0[1, 1], 0.0])
    return u / np.linalg.norm(u), v / np.linalg.norm(v)


def _design(design):
    if isinstance(design, str):
        from origami_sym.designs.parse import parse_design

        return parse_design(design)
    return design


def solve_plate(design, scene="bend", mesh=8, *, angle=None, mode="bend", delta=1e-4, delta_coupling=None,
                regularization="plate", eta=None, mesh_kind="parallelogram", size=None, load_steps=None,
                tol=1e-9, max_iter=40, margin=DEFAULT_MARGIN, moduli_source=None, initial=None,
                fold_energy_scale=None, fold_hessian=None, max_phi_step=None):
    """Solve the relaxed plate of ``design`` under ``scene`` on a mesh of ``mesh`` x ``mesh`` cells.

    ``delta`` (1/delta weights the metric penalty) and ``delta_coupling`` (the second A_ori
    constraint; default ``delta``); ``regularization="simple"`` uses eta (|D^2 y|^2 + |grad theta|^2)
    instead of the KK energy (eta default: the largest eigenvalue of KK(0)). ``fold_energy_scale`` S
    adds S int W_fold(theta) dA (origami_sym.plate.fold_energy; fold Hessian ``fold_hessian``, default
    the identity): S = 1 is the alpha_f = 0 limit, S = l^alpha_f mirrors a bar-and-hinge sheet of cell
    size l; default: the scene file's ``[model] fold_energy_scale``, else 0 (no folding energy).
    ``max_phi_step``: no phi dof moves by more than this in one Newton iteration (the direction is
    scaled; default None: unlimited, the solver as before the option); an experiment against the
    overshoot into the saturated region of tanh (docs/plate/validation.md), not a cure.
    Returns a PlateResult.

    >>> r = solve_plate("miura()", "bend", mesh=2, angle=0.05)   # doctest: +SKIP
    >>> r.converged, r.energy["plate"] > 0                       # doctest: +SKIP
    (True, True)
    """
    t_start = time.perf_counter()
    design = _design(design)
    sc = scenes.resolve(scene, angle, mode)
    delta = _positive(delta, "delta")
    delta_c = _positive(delta_coupling, "delta_coupling") if delta_coupling is not None else delta
    tol = _positive(tol, "tol")
    if isinstance(max_iter, bool) or not isinstance(max_iter, int) or max_iter < 1:
        raise PlateError(f"max_iter must be a whole number >= 1, got {max_iter!r}")
    if regularization not in ("plate", "simple"):
        raise PlateError(f"regularization must be 'plate' or 'simple', got {regularization!r}")
    if fold_energy_scale is None:
        fold_energy_scale = sc.settings.get("fold_energy_scale", 0.0)
    fold_scale = _nonnegative(fold_energy_scale, "fold_energy_scale")
    if fold_hessian is not None and fold_scale == 0:
        raise PlateError("fold_hessian is given but fold_energy_scale is 0: the folding energy is off")
    moduli = PlateModuli(design, margin=margin, source=moduli_source)
    lo, hi = moduli.interval
    if not lo < 0.0 < hi:
        raise PlateError(f"the reference state theta = 0 is not inside the mechanism interval ({lo:g}, {hi:g})")
    U0 = moduli.U0
    lattice = np.array([U0[0, 0], U0[1, 0], U0[0, 1], U0[1, 1]])
    axes = _lattice_axes(U0)

    soft = None
    if sc.kind == "recovery":
        from origami_sym.plate.recovery import mode_and_mesh

        soft, pm = mode_and_mesh(design, sc.mode_kind, mesh)
    else:
        lengths = tuple(size) if size is not None else _scene_lengths(sc)
        pm = meshes.build(mesh_kind, mesh, U0, lengths)
    from origami_sym.plate.discrete import Discretization

    disc = Discretization(pm)
    if eta is None:
        KK0 = moduli.theta_values(np.array(0.0))[0]
        eta = float(np.max(np.linalg.eigvalsh(KK0))) if regularization == "simple" else 0.0
    model = PlateModel(moduli, lattice, 1.0 / delta, 1.0 / delta_c, regularization, float(eta),
                       None if sc.body_force is None else np.asarray(sc.body_force, dtype=float).reshape(3, 1, 1))
    if fold_scale > 0:
        from origami_sym.plate.fold_energy import FoldEnergy

        model.fold_scale = fold_scale
        model.fold = FoldEnergy(design, fold_hessian, mechanism=moduli.coeffs.mechanism).fit(moduli)
    phi0 = float(moduli.phi_of_theta(0.0))

    # initial state: the flat reference sheet at theta = 0 (or the imposed soft mode)
    if initial is not None:
        U = np.array(initial, dtype=float)
        if U.shape != (disc.N,):
            raise PlateError(f"initial state must have {disc.N} entries, got {U.shape}")
    elif soft is not None:
        from origami_sym.plate.recovery import project_mode

        U = project_mode(disc, soft, moduli)
    else:
        U = np.zeros(disc.N)
        for i in range(2):
            U[disc.y_block(i)] = disc.by.project(lambda x, i=i: x[i])
        U[disc.p_block] = phi0

    if max_phi_step is not None:
        max_phi_step = _positive(max_phi_step, "max_phi_step")
    steps = load_steps if load_steps is not None else (1 if sc.kind == "recovery" else max(1, int(np.ceil(abs(sc.angle) / 0.1))))
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
        raise PlateError(f"load_steps must be a whole number >= 1, got {load_steps!r}")
    total_it, history, converged = 0, [], True
    energy = None
    for k in range(1, steps + 1):
        s = k / steps
        D = bnd.Dirichlet(disc)
        if soft is not None:
            from origami_sym.plate.recovery import impose_mode

            impose_mode(D, disc, soft, moduli)
        else:
            _impose_clamps(D, disc, sc, pm, s, axes, phi0)
        dofs, vals = D.arrays()
        U[dofs] = vals
        free = np.setdiff1d(np.arange(disc.N), dofs)
        U, energy, it, hist, ok = _newton(disc, model, U, free, tol, max_iter, max_phi_step)
        total_it += it
        history = hist
        converged = converged and ok
        if not ok:
            break
    J = disc.jet(U)[0]
    moduli.check_theta(moduli.theta_of_phi(J[15])[0])
    moduli.check_theta(moduli.theta_of_phi(U[disc.p_block])[0])
    res = PlateResult(design, sc, pm, disc, model, U, energy, converged, total_it, history,
                      timings={"total_s": time.perf_counter() - t_start}, mode=soft)
    if soft is not None:
        res.E_eff = float(soft.energy()[0])
    from origami_sym.plate.output import vertex_fields

    res.fields = vertex_fields(res)
    return res


def _scene_lengths(sc):
    cells, levels = sc.settings.get("cells"), sc.settings.get("levels")
    if cells is not None and levels is not None:
        ell = 2.0 ** (-int(levels[0]))
        return (cells[0] * ell, cells[1] * ell)
    return (4.0, 4.0)


def _impose_clamps(D, disc, sc, pm, s, axes, phi0):
    if not sc.clamps:
        raise PlateError("the scene clamps nothing: the plate needs at least one clamped side")
    for c in sc.clamps:
        if not c.clamped:
            raise PlateError(f"side {c.side!r} with cells = 0 (pinned, y only) is not supported by the plate "
                             "solver; use cells >= 1 (clamped)")
        if sc.kind == "stretch" and np.any(c.shift):
            c = scenes.Clamp(c.side, True, shift=bnd.stretch_shift(c, pm, axes))
        motion, facets = bnd.clamp_motion(c, pm, s, axes)
        D.y_from_jet(facets, bnd.rigid_jet(motion))
        D.phi_from(facets, lambda x: np.full(x.shape[1], phi0))


def _newton(disc, model, U, free, tol, max_iter, max_phi_step=None):
    energy, r, K, _ = disc.evaluate(U, model)
    phi_free = np.nonzero(free >= 3 * disc.ny)[0]  # positions of the phi dofs in the free vector
    r0 = float(np.linalg.norm(r[free]))
    hist = [r0]
    goal = tol * (1.0 + r0)
    it = 0
    while hist[-1] > goal:
        if it >= max_iter:
            return U, energy, it, hist, False
        it += 1
        Kff = K[free][:, free].tocsc()
        rf = r[free]
        d = None
        shift = 0.0
        diag = np.abs(Kff.diagonal()) + 1e-300
        for _ in range(12):
            try:
                A = Kff if shift == 0 else (Kff + shift * _diag(diag)).tocsc()
                cand = spla.splu(A).solve(-rf)
            except RuntimeError:
                cand = None
            if cand is not None and np.all(np.isfinite(cand)) and cand @ rf < 0:
                d = cand
                break
            shift = 1e-8 if shift == 0 else shift * 10
        if d is None:
            return U, energy, it, hist, False
        if max_phi_step is not None:  # damping: no phi dof moves by more than max_phi_step per iteration
            step = float(np.max(np.abs(d[phi_free]), initial=0.0))
            if step > max_phi_step:
                d = d * (max_phi_step / step)
        slope = float(d @ rf)
        alpha = 1.0
        for _ in range(40):
            trial = U.copy()
            trial[free] += alpha * d
            e_trial = disc.evaluate(trial, model, need=0)[0]
            if np.isfinite(e_trial["total"]) and e_trial["total"] <= energy["total"] + 1e-4 * alpha * slope:
                break
            # near the optimum the energy decrease drowns in round-off: accept a full step that reduces r
            if alpha == 1.0 and abs(slope) < 1e-13 * max(1.0, abs(energy["total"])):
                break
            alpha *= 0.5
        else:
            return U, energy, it, hist, False
        U = trial
        energy, r, K, _ = disc.evaluate(U, model)
        hist.append(float(np.linalg.norm(r[free])))
        # the residual floor (round-off of the 1/delta-weighted assembly) grows with refinement: a
        # full Newton step at the round-off level of U also ends the iteration
        if alpha == 1.0 and np.max(np.abs(d)) <= 1e-12 * max(1.0, float(np.max(np.abs(U)))):
            break
    return U, energy, it, hist, True


def _diag(d):
    import scipy.sparse as sps

    return sps.diags(d)
