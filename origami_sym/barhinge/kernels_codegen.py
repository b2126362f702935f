"""Generate ``generated/barhinge_kernels.py`` from :mod:`origami_sym.barhinge.kernels_symbolic`.

Steps (as for the design modules of :mod:`origami_sym.codegen.generator`): derive the outputs
(SymPy), ONE ``sympy.cse`` per kernel (``order="none"``, deterministic), print every line with
the package's :class:`~origami_sym.codegen.printer.KernelPrinter` (extended by ``atan2``, the one
function these kernels need beyond ``sqrt``), and wrap it with the header of generated modules
(generator version, SymPy version, input hash; no timestamps). The kernel lines use only
``+ - * /``, small integer powers, ``sqrt`` and ``atan2`` bound per call, so the same lines run
on float64 arrays (NumPy, vectorized over elements) and on mpf scalars (the mpmath twin).
``origami-sym generate --check`` regenerates the text in memory and diffs it.
"""

from __future__ import annotations

import hashlib
import pathlib

import sympy as sp

from origami_sym.codegen.generator import GENERATOR_VERSION
from origami_sym.codegen.printer import KernelPrinter

SLUG = "barhinge_kernels"
FILENAME = f"{SLUG}.py"


class _Printer(KernelPrinter):
    def __init__(self):
        super().__init__({})

    def _print_atan2(self, expr):
        return f"atan2({self._print(expr.args[0])}, {self._print(expr.args[1])})"


def input_hash() -> str:
    """sha256 of what determines the output: the derivation source, generator and SymPy versions."""
    src = pathlib.Path(__file__).with_name("kernels_symbolic.py").read_bytes()
    own = pathlib.Path(__file__).read_bytes()
    h = hashlib.sha256()
    for part in (GENERATOR_VERSION.encode(), sp.__version__.encode(), src, own):
        h.update(len(part).to_bytes(8, "little") + part)
    return h.hexdigest()


def _kernel_lines(name, inputs, params, outputs, doc):
    """Two printings of ONE CSE: ``_k_<name>`` (whole chunks: every line a NumPy array operation,
    or an mpf operation in the mpmath twin) and ``_loop_<name>`` (the same lines on the scalars of
    one element at a time, for numba to compile; plain Python otherwise)."""
    reps, reduced = sp.cse(outputs, symbols=sp.numbered_symbols("x"), order="none")
    pr = _Printer()
    body = [f"{s.name} = {pr.doprint(e)}" for s, e in reps]
    lines = [f"def _k_{name}(Y, P, F, O):", f'    """{doc} ({len(reps)} intermediates)."""', "    sqrt, atan2 = F"]
    lines.append("    " + ", ".join(s.name for s in inputs) + " = Y")
    if params:
        lines.append("    " + ", ".join(s.name for s in params) + ("," if len(params) == 1 else "") + " = P")
    lines += ["    " + b for b in body]
    lines += [f"    O[{k}] = {pr.doprint(e)}" for k, e in enumerate(reduced)]
    lines += ["", "", f"def _loop_{name}(Y, P, O):",
              f'    """_k_{name} element by element: Y (n, {len(inputs)}), P ({len(params)}, n), O (n, {len(outputs)})."""',
              "    for e in range(Y.shape[0]):"]
    lines += [f"        {s.name} = Y[e, {k}]" for k, s in enumerate(inputs)]
    lines += [f"        {s.name} = P[{k}, e]" for k, s in enumerate(params)]
    lines += ["        " + b for b in body]
    lines += [f"        O[e, {k}] = {pr.doprint(e)}" for k, e in enumerate(reduced)]
    return lines


RUNTIME = r'''
_CHUNK = 2048  # elements per kernel call: the temporaries of a chunk stay in the caches
_F64 = (_np.sqrt, _np.arctan2)
_LOOPS = {_k_panel: _loop_panel, _k_hinge: _loop_hinge, _k_panel_grad: _loop_panel_grad, _k_hinge_grad: _loop_hinge_grad}
_COMPILED = {}


def compiled(kernel):
    """The numba-compiled element loop of ``kernel``, or None: numba not installed, or disabled by
    ORIGAMI_SYM_NUMBA=0. Compiled once per process on first use, cached on disk by numba."""
    if kernel not in _COMPILED:
        loop = None
        if _os.environ.get("ORIGAMI_SYM_NUMBA", "1") != "0":
            try:
                import numba
            except ImportError:
                numba = None
            if numba is not None:
                loop = numba.njit(cache=True, error_model="numpy")(_LOOPS[kernel])
        _COMPILED[kernel] = loop
    return _COMPILED[kernel]


def _run64(kernel, nout, Y, P, backend=None):
    """float64 path: Y (n, k) coordinates, P a tuple of scalars or (n,) arrays -> (n, nout).

    backend "numba": the compiled element loop; "numpy": the kernel lines work component by
    component on a chunk (rows of a (nout, chunk) buffer), each chunk transposed into the
    element-by-element output while it is still in cache; None: numba when available."""
    Y = _np.asarray(Y, dtype=float)
    n = Y.shape[0]
    out = _np.empty((n, nout))
    loop = compiled(kernel) if backend in (None, "numba") else None
    if backend == "numba" and loop is None:
        raise RuntimeError("the numba backend needs numba (pip install numba) and ORIGAMI_SYM_NUMBA != 0")
    if loop is not None:
        Pm = _np.empty((len(P), n))
        for k, p in enumerate(P):
            Pm[k] = p
        loop(_np.ascontiguousarray(Y), Pm, out)
        return out
    buf = _np.empty((nout, min(n, _CHUNK)))
    P = tuple(_np.broadcast_to(_np.asarray(p, dtype=float), (n,)) for p in P)
    cols = _np.ascontiguousarray(Y.T)
    for i in range(0, n, _CHUNK):
        sl = slice(i, min(n, i + _CHUNK))
        b = buf[:, :sl.stop - sl.start]
        kernel(tuple(cols[:, sl]), tuple(p[sl] for p in P), _F64, b)
        out[sl] = b.T
    return out


def _run_mp(kernel, nout, Y, P, dps):
    """mpmath twin: the same lines on mpf scalars, one element at a time, at dps digits."""
    import mpmath

    with mpmath.workdps(dps):
        F = (mpmath.sqrt, mpmath.atan2)
        Y = _np.asarray(Y, dtype=object)
        rows = []
        for r in range(Y.shape[0]):
            O = [None] * nout
            Pr = tuple(mpmath.mpf(p if _np.ndim(p) == 0 else p[r]) for p in P)
            kernel(tuple(mpmath.mpf(v) for v in Y[r]), Pr, F, O)
            rows.append([+mpmath.mpf(v) for v in O])
    return _np.array(rows, dtype=object)


def panel(Y, params, backend=None):
    """Panel energy (n,), its stretching part (n,), gradient (n, 12), Hessian upper triangle (n, 78) for corners Y (n, 12) =
    y00, y10, y01, y11 and PANEL_PARAMS (scalars or (n,) arrays); backend as in _run64."""
    out = _run64(_k_panel, 92, Y, tuple(params), backend)
    return out[:, 0], out[:, 1], out[:, 2:14], out[:, 14:]


def panel_mp(Y, params, dps=50):
    """mpmath twin of panel (object arrays of mpf)."""
    out = _run_mp(_k_panel, 92, Y, tuple(params), dps)
    return out[:, 0], out[:, 1], out[:, 2:14], out[:, 14:]


def panel_grad(Y, params, backend=None):
    """Panel energy (n,), its stretching part (n,), gradient (n, 12) (no Hessian)."""
    out = _run64(_k_panel_grad, 14, Y, tuple(params), backend)
    return out[:, 0], out[:, 1], out[:, 2:14]


def hinge_grad(Y, backend=None):
    """Hinge angle (n,), gradient (n, 15) (no Hessian)."""
    out = _run64(_k_hinge_grad, 16, Y, (), backend)
    return out[:, 0], out[:, 1:16]


def hinge(Y, c1=1.0, c2=0.0, backend=None):
    """Hinge angle (n,), c1 gradient (n, 15), c1 Hessian + c2 gradient gradient^T upper triangle
    (n, 120) for Y (n, 15) = o, e, p, q, s (c1, c2 scalars or (n,) arrays; 1, 0: the angle's jet)."""
    out = _run64(_k_hinge, 136, Y, (c1, c2), backend)
    return out[:, 0], out[:, 1:16], out[:, 16:]


def hinge_mp(Y, c1=1, c2=0, dps=50):
    """mpmath twin of hinge (object arrays of mpf)."""
    out = _run_mp(_k_hinge, 136, Y, (c1, c2), dps)
    return out[:, 0], out[:, 1:16], out[:, 16:]
'''


def generate_source() -> str:
    from origami_sym.barhinge.kernels_symbolic import PANEL_PARAMS, hinge_expressions, hinge_fold_expressions, panel_expressions

    Yp, Pp, outp = panel_expressions()
    Yh, _, outh = hinge_expressions()
    _, Pf, outf = hinge_fold_expressions()
    L = [
        "# Generated by origami_sym.barhinge.kernels_codegen -- DO NOT EDIT. "
        "Regenerate: origami-sym generate",
        f"# generator-version: {GENERATOR_VERSION}",
        f"# sympy-version: {sp.__version__}",
        f"# input-hash: sha256:{input_hash()}",
        f"# slug: {SLUG}",
        "# kernels: panel hinge",
        '"""Bar-and-hinge element jets (Sec. 2.2), derived in origami_sym.barhinge.kernels_symbolic.',
        "",
        "panel(Y, params): energy, gradient, Hessian of one panel (eq:PanelStrain, eq:getBendAngles,",
        "eq:getBendAngles2 with quadratic densities), by the chain rule over its six measures;",
        "hinge(Y): the crease angle of eq:getBetas / eq:getGammas with its gradient and Hessian.",
        "Vectorized over elements (rows of Y); the _mp twins run the same lines on mpmath numbers.",
        "No input validation here: use origami_sym.barhinge.kernels, which refuses degenerate",
        "panels and angles at +-pi.",
        "Imports NumPy only (mpmath inside the _mp functions, numba in compiled() when installed).",
        '"""',
        "",
        "import os as _os",
        "from math import atan2, sqrt  # the scalar functions of the element loops (_loop_*)",
        "",
        "import numpy as _np",
        "",
        f"GENERATOR_VERSION = {GENERATOR_VERSION!r}",
        f"SYMPY_VERSION = {sp.__version__!r}",
        f"INPUT_HASH = {input_hash()!r}",
        f"PANEL_PARAMS = {tuple(PANEL_PARAMS)!r}",
        "",
        "",
    ]
    L += _kernel_lines("panel", Yp, Pp, outp,
                       "panel: O[0] energy, O[1] its stretching part, O[2:14] gradient, O[14:92] Hessian upper")
    L += ["", ""]
    L += _kernel_lines("hinge", Yh, Pf, outf,
                       "hinge: O[0] angle, O[1:16] c1 gradient, O[16:136] c1 Hessian + c2 gradient gradient^T, upper")
    L += ["", ""]
    # first-order kernels (own CSE): for line searches and gradient-only methods (L-BFGS)
    L += _kernel_lines("panel_grad", Yp, Pp, outp[:14], "panel: O[0] energy, O[1] its stretching part, O[2:14] gradient")
    L += ["", ""]
    L += _kernel_lines("hinge_grad", Yh, (), outh[:16], "hinge: O[0] angle, O[1:16] gradient")
    L += ["", ""]
    L += RUNTIME.strip("\n").split("\n")
    return "\n".join(L) + "\n"


def generated_file():
    """The kernels as a :class:`~origami_sym.codegen.spec.GeneratedFile`: ``origami-sym generate``
    writes it and ``generate --check`` compares it beside the per-design modules."""
    from origami_sym.codegen.spec import GeneratedFile

    return GeneratedFile(FILENAME, generate_source())
