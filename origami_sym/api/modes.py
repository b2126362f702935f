"""The front door, second half: 1D soft modes (Appendix C) and the Theorem 2.1 recovery study.

Re-exported by :mod:`origami_sym.api` and ``origami_sym``. Every option is validated before
any computation (finite, in range, output locations writable), and outputs are staged in a
temporary sibling directory and moved into place at the end (:mod:`origami_sym.outputs`).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from origami_sym.errors import OptionError
from origami_sym.outputs import check_output_dir

if TYPE_CHECKING:
    from origami_sym.designs.design import Design
    from origami_sym.surface.soft_mode import SoftMode

KINDS = ("bend", "twist", "mixed")
#: grid points of a soft mode: each field is a few (n1, n2, 3, 3) float arrays
MAX_GRID_POINTS = 1_000_000
#: |theta0|, |zeta0|, |kappa0|, |tau0| above this overflow the squares in the ODE (1e154^2 = inf)
MAX_MODE_PARAMETER = 1e100
MODE_FILES = ("mode.npz", "checks.json", "mode.png", "mode.svg")
RECOVERY_FILES = ("table.md", "table.json", "orders.png")


def _finite(value, what, lo=None, hi=None, bound=None):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise OptionError(f"{what} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise OptionError(f"{what} must be a finite number, got {value}")
    if bound is not None and abs(x) > bound:
        raise OptionError(f"{what} = {value} is too large (|value| <= {bound:g})")
    if (lo is not None and x < lo) or (hi is not None and x > hi):
        raise OptionError(f"{what} = {value} must lie in [{lo:g}, {hi:g}]")
    return x


def _number(value, what):
    """None, or a finite float from a number or a safe expression string ("pi/6")."""
    if value is None:
        return None
    if isinstance(value, str):
        import sympy as sp

        from origami_sym.designs.parse import parse_expression
        from origami_sym.errors import ParseError

        try:
            value = float(sp.N(parse_expression(value), 20))
        except ParseError as exc:
            raise OptionError(f"{what} '{value}': {exc}") from None
    return _finite(value, what, bound=MAX_MODE_PARAMETER)


def _grid(n, what="--n"):
    try:
        n1, n2 = (int(k) for k in n)
    except (TypeError, ValueError):
        raise OptionError(f"{what} takes two integers N1 N2, got {n!r}") from None
    if min(n1, n2) < 3:
        raise OptionError(f"{what} {n1} {n2}: need at least 3 grid points per direction (finite-difference checks)")
    if n1 * n2 > MAX_GRID_POINTS:
        raise OptionError(f"{what} {n1} {n2}: {n1 * n2:,} grid points; at most {MAX_GRID_POINTS:,}")
    return n1, n2


def _direction(direction):
    if isinstance(direction, str) and direction in ("u", "v"):
        return direction
    if isinstance(direction, str):
        direction = direction.split(",")
    try:
        values = [_number(x, "--direction") for x in direction]
    except TypeError:
        raise OptionError(f"--direction must be 'u', 'v' or two numbers S1,S2, got {direction!r}") from None
    if len(values) != 2 or values[0] == values[1] == 0:
        raise OptionError(f"--direction must be 'u', 'v' or two numbers S1,S2 not both 0, got {direction!r}")
    return values


def _domain(domain):
    if domain is None:
        return None
    if isinstance(domain, str):
        kind, _, rest = domain.partition(":")
        values = rest.split(",")
        domain = (kind, values[:2], values[2:])
    try:
        kind, r1, r2 = domain
        bounds = [_number(x, "--domain") for x in (*r1, *r2)]
    except (TypeError, ValueError):
        raise OptionError("--domain takes KIND:A,B,C,D (parallelogram or rectangle)") from None
    if kind not in ("parallelogram", "rectangle") or len(bounds) != 4:
        raise OptionError(f"--domain takes parallelogram:A,B,C,D or rectangle:A,B,C,D, got {domain!r}")
    if not (bounds[0] < bounds[1] and bounds[2] < bounds[3]):
        raise OptionError(f"--domain bounds must increase (A < B, C < D), got {bounds}")
    return kind, bounds[:2], bounds[2:]


def soft_mode_options(kind: str = "bend", *, n: Sequence[int] = (41, 41), bending_hessian: Any = None,
                      direction: Any = "v", theta0: Any = None, zeta0: Any = None, kappa0: Any = None,
                      tau0: Any = None, domain: Any = None, rtol: float = 1e-12, reduced: bool = False) -> dict:
    """The options of :func:`soft_mode`, validated and normalised (cheap: call it before parsing a
    design, so a bad option is reported at once)."""
    from origami_sym.designs.hessian import parse_hessian

    if kind not in KINDS:
        raise OptionError(f"kind must be one of {', '.join(KINDS)}, got {kind!r}")
    out = {"kind": kind, "n": _grid(n), "hessians": parse_hessian(bending_hessian),
           "direction": _direction(direction), "domain": _domain(domain),
           "rtol": _finite(rtol, "--rtol", lo=1e-14, hi=1e-2), "reduced": bool(reduced)}
    out.update({k: _number(v, f"--{k}") for k, v in
                (("theta0", theta0), ("zeta0", zeta0), ("kappa0", kappa0), ("tau0", tau0))})
    return out


def soft_mode(d: Design, kind: str = "bend", **options: Any) -> SoftMode:
    """A 1D soft mode of the surface theory (Appendix C; Fig. 9 for the presets).

    Options (:func:`soft_mode_options`): ``n`` grid points, ``bending_hessian``, ``direction``
    of s~ ('v' = v0~^r as in the paper, 'u', or two numbers), initial data ``theta0, zeta0,
    kappa0, tau0`` at s = 0 (default: the preset of ``kind``), ``domain``, ``rtol``,
    ``reduced``. The result has ``x``, ``y_eff``, ``R_eff``, ``fields["theta"]``, and
    ``checks()`` / ``energy()`` (eq:MainLim)."""
    from origami_sym.surface.presets import compute_mode

    opts = soft_mode_options(kind, **options)
    return compute_mode(d, opts.pop("kind"), n=opts.pop("n"), hessians=opts.pop("hessians"), **opts)


def soft_mode_report(mode: SoftMode) -> dict:
    """The checks of a soft mode with their tolerances and verdicts, its energy, parameters and
    timings (the ``checks.json`` of ``origami-sym soft-mode``)."""
    from origami_sym.surface.checks import run_checks

    checks = run_checks(mode)
    checks["params"] = mode.params
    checks["timings"] = mode.timings
    checks["design"] = {"label": getattr(mode.design, "label", "vectors"),
                        "t_r": [list(map(float, t)) for t in mode.design.floats]}
    return checks


def write_soft_mode(mode: SoftMode, out: str | os.PathLike, figure: bool = True, report: dict | None = None):
    """Write mode.npz, checks.json (and mode.png/svg) into ``out``, staged and moved into place;
    returns (report, note) where note says what an existing directory had replaced."""
    from origami_sym.outputs import StagedDirectory
    from origami_sym.surface.files import write_mode_files

    report = report if report is not None else soft_mode_report(mode)
    with StagedDirectory(out, owned=MODE_FILES.__contains__) as stage:
        write_mode_files(mode, report, stage.path, figure=figure)
        stage.publish()
    return report, stage.summary()


# -- recovery ---------------------------------------------------------------------------------------
#: measured peak memory of one level (eggbox bend, both ansatzes): ~180 MB + ~75 B/vertex at
#: l = 2^-8; the estimate doubles the per-vertex cost for headroom (other designs, the grid solver)
BASE_BYTES = 250 * 2**20
BYTES_PER_VERTEX = 160
#: FOLD documents are JSON built from Python lists: about 2 kB per vertex while writing
FOLD_BYTES_PER_VERTEX = 2048


def available_memory() -> int:
    """Bytes this process may still allocate (MemAvailable, else physical memory)."""
    from origami_sym.equilibrium.linear import available_memory as mem_available  # lazy: SciPy not at start-up

    available = mem_available()
    if available is not None:
        return available
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_AVPHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return 2**34


def _vertices(extent, level):
    # exact integer arithmetic: 2^-1075 underflows a float, but floor(L 2^k) does not
    from fractions import Fraction

    L1, L2 = extent
    if level >= 0:
        M, N = (int(Fraction(L) * 2**level) - 1 for L in (L1, L2))
    else:
        M, N = (int(Fraction(L) / 2**-level) - 1 for L in (L1, L2))
    return max(2 * M + 1, 0) * max(2 * N + 1, 0)


def estimate_recovery_memory(mode: SoftMode, level: int, fold: bool = False) -> int:
    """Estimated peak bytes of one recovery level l = 2^-level (from the vertex count)."""
    from origami_sym.recovery.sequence import lattice_extent

    per = BYTES_PER_VERTEX + (FOLD_BYTES_PER_VERTEX if fold else 0)
    return BASE_BYTES + per * _vertices(lattice_extent(mode), level)


def recovery_options(levels: Sequence[int] = (3, 4, 5, 6), *, ansatz: str = "both", auxiliary: str = "1d",
                     grid_n: int = 17, alpha_s: float = -3.0, alpha_f: float = 1.0, bending_hessian: Any = None,
                     out: Any = None, fold_dir: Any = None) -> dict:
    """The options of :func:`recovery` that need no soft mode, validated (output locations
    included) and normalised, with the bar-and-hinge ``model`` (eq:alphaAssumptions checked);
    the memory check of the levels needs the mode and comes later."""
    import numpy as np

    from origami_sym.barhinge.energy import BarHingeModel
    from origami_sym.designs.hessian import parse_hessian
    from origami_sym.tensors.bending import hessians

    try:
        levels = [int(k) for k in levels]
    except (TypeError, ValueError):
        raise OptionError(f"--levels takes integers K (l = 2^-K), got {levels!r}") from None
    if not levels:
        raise OptionError("--levels needs at least one level K")
    if len(set(levels)) != len(levels):
        raise OptionError(f"--levels {' '.join(map(str, levels))}: repeated level; an order is fitted from "
                          ">= 2 distinct levels")
    if ansatz not in ("both", "corrected", "naive"):
        raise OptionError(f"ansatz must be both, corrected or naive, got {ansatz!r}")
    if auxiliary not in ("1d", "grid"):
        raise OptionError(f"auxiliary must be '1d' or 'grid', got {auxiliary!r}")
    grid_n = int(grid_n)
    if auxiliary == "grid" and not 3 <= grid_n <= 257:
        raise OptionError(f"--grid-n {grid_n}: the grid solver needs 3 <= N <= 257 Chebyshev points per direction")
    alpha_s, alpha_f = _finite(alpha_s, "--alpha-s"), _finite(alpha_f, "--alpha-f")
    if not -4 < alpha_s < -2:
        raise OptionError(f"--alpha-s: alpha_s must lie in (-4, -2) (eq:alphaAssumptions), got {alpha_s:g}")
    if alpha_f <= 0:
        raise OptionError(f"--alpha-f: alpha_f must be > 0 (eq:alphaAssumptions), got {alpha_f:g}")
    hess = parse_hessian(bending_hessian)
    model = BarHingeModel(alpha_s=alpha_s, alpha_f=alpha_f,
                          bending_hessians=np.stack([np.array(H.tolist(), dtype=float) for H in hessians(hess)]))
    return {"levels": levels, "grid_n": grid_n, "model": model,
            "out": check_output_dir(out, "--out") if out is not None else None,
            "fold_dir": check_output_dir(fold_dir, "--fold-dir") if fold_dir is not None else None}


def _check_levels(levels, mode, fold, memory):
    memory = available_memory() if memory is None else memory
    for k in levels:
        need = estimate_recovery_memory(mode, k, fold)
        if need > memory:
            fits = [j for j in range(0, min(k, 64)) if estimate_recovery_memory(mode, j, fold) <= memory]
            largest = f"the largest level that fits is {fits[-1]}" if fits else "no level fits"
            raise OptionError(f"--levels {k}: needs {_size(need)} of memory, {_size(memory)} available; "
                              f"{largest}")
    return levels


def _size(nbytes: int) -> str:
    if nbytes >= 2**60:  # an exact int beyond any float for level 1075: its order of magnitude
        return f"about 10^{len(str(nbytes)) - 1} bytes"
    for unit in ("B", "KB", "MB", "GB", "TB", "PB"):
        if nbytes < 1024 or unit == "PB":
            return f"about {nbytes:.3g} {unit}"
        nbytes /= 1024
    return f"{nbytes:.3g} PB"


def recovery_study(source: Design | SoftMode, levels: Sequence[int] = (3, 4, 5, 6), *, kind: str = "bend",
             ansatz: str = "both", auxiliary: str = "1d", grid_n: int = 17, alpha_s: float = -3.0,
             alpha_f: float = 1.0, bending_hessian: Any = None, out: str | os.PathLike | None = None,
             fold_dir: str | os.PathLike | None = None, memory: int | None = None,
             progress: Callable[[dict], None] | None = None) -> dict:
    """Theorem 2.1 numerically: origami deformations of Sec. 4.2 for l = 2^-K, K in ``levels``.

    ``source`` is a soft mode (:func:`soft_mode`) or a design (then its ``kind`` mode on a 21 x 21
    grid). ``ansatz``: corrected (auxiliary fields of eq:theAuxPDE0 by the ``auxiliary`` solver,
    '1d' ODE or 'grid' Chebyshev with ``grid_n`` points), naive, or both. Returns the object
    ``origami-sym recovery --json`` prints: per-level strains, gaps, energies (eq:MainEsts) and
    fitted orders against the predicted ones. ``out`` receives table.md / table.json after each
    level and orders.png at the end (staged; a failed run keeps the completed levels in the
    staging directory, named in the error); ``fold_dir`` FOLD files per level. Levels whose
    estimated memory exceeds ``memory`` (default: what the machine has available) are refused
    before any work. ``progress(row)`` is called after each level with its table row.
    """
    opts = recovery_options(levels, ansatz=ansatz, auxiliary=auxiliary, grid_n=grid_n, alpha_s=alpha_s,
                            alpha_f=alpha_f, bending_hessian=bending_hessian, out=out, fold_dir=fold_dir)
    model, out_dir, fold_path, grid_n = opts["model"], opts["out"], opts["fold_dir"], opts["grid_n"]
    mode = source if hasattr(source, "y_eff") else soft_mode(source, kind, n=(21, 21), bending_hessian=bending_hessian)
    levels = _check_levels(opts["levels"], mode, fold_path is not None, memory)
    ansatzes = ("corrected", "naive") if ansatz == "both" else (ansatz,)
    solver = None
    if auxiliary == "grid" and "corrected" in ansatzes:
        from origami_sym.recovery.auxiliary_grid import AuxiliaryGrid

        solver = AuxiliaryGrid.from_mode(mode, n=(grid_n, grid_n))
    return _run_study(mode, levels, model, ansatzes, solver, out_dir, fold_path, progress)


def _run_study(mode, levels, model, ansatzes, solver, out_dir, fold_path, progress):
    from origami_sym.outputs import StagedDirectory
    from origami_sym.recovery.study import convergence_study, write_plot, write_tables

    def on_level(partial):
        if progress is not None:
            progress(partial["levels"][-1])
        if out_dir is not None:
            write_tables(stage.path, partial)

    if out_dir is None:
        return convergence_study(mode, levels, model, ansatzes=ansatzes, fold_dir=fold_path, auxiliary=solver,
                                 on_level=on_level)
    stage = StagedDirectory(out_dir, owned=RECOVERY_FILES.__contains__, keep_on_error=True)
    try:
        with stage:
            result = convergence_study(mode, levels, model, ansatzes=ansatzes, fold_dir=fold_path,
                                       auxiliary=solver, on_level=on_level)  # tables after each level
            write_plot(stage.path, result)
            stage.publish()
    except BaseException as exc:
        if stage.path.exists():
            exc.add_note(f"the completed levels are in {stage.path}")
        raise
    result["output"] = {"directory": str(out_dir), "replaced": stage.replaced, "removed": stage.removed}
    return result


__all__ = ["KINDS", "MAX_GRID_POINTS", "available_memory", "check_output_dir", "estimate_recovery_memory",
           "recovery_options", "recovery_study", "soft_mode", "soft_mode_options", "soft_mode_report", "write_soft_mode"]
