"""The run-time part copied verbatim into every generated module (NumPy only; mpmath lazily).

It relies on names the generator defines in the module: ``SLUG``, ``INTERVAL``,
``INTERVAL_DIGITS``, ``_ENDS64`` (double-double ends), ``_K64`` (float64 constants),
``_base_mp(mpmath)``, ``_ends_mp(mpmath)`` and ``_prelude(K, F)``. A kernel
``_k_<name>(theta, O, K, F)`` writes entry j of output i into ``O[i][..., j]``; it is
called on chunks of a float64 array (NumPy functions in F) or on one mpf at a time
(mpmath functions in F): the same expressions serve both paths.
"""

RUNTIME = r'''
# -- run time (identical in every generated module) -------------------------------------
_CHUNK = 8192  # theta values per kernel call: the temporaries stay in the L2 cache
_NAN = float("nan")

try:  # the package's error class when origami_sym is importable (it does not import SymPy)
    from origami_sym.errors import IntervalError
except ImportError:  # this file used on its own
    class IntervalError(ValueError):
        """theta lies outside the mechanism interval (theta-, theta+)."""


def _pos64(x, out):
    return _np.maximum(x, 0.0, out=out)


def _pos_mp(x, out=None):
    return x if x > 0 else 0 * x


# kernel functions (add, sub, mul, div, neg, sqr, sqrt, sin, pos): NumPy ufuncs writing into
# the buffer given last, or mpmath scalar operations that ignore it
_F64 = (_np.add, _np.subtract, _np.multiply, _np.divide, _np.negative, _np.square, _np.sqrt, _np.sin, _pos64)
_K64 = _prelude(_BASE64, (_np.sin, _np.sqrt, lambda x: max(x, 0.0)))


def _f_mp(mpmath):
    return (lambda a, b, o: a + b, lambda a, b, o: a - b, lambda a, b, o: a * b, lambda a, b, o: a / b,
            lambda a, o: -a, lambda a, o: a * a, lambda a, o: mpmath.sqrt(a), lambda a, o: mpmath.sin(a),
            _pos_mp)
_K_MP = {}  # dps -> constants at dps + 20 digits


def _policy(outside):
    if outside not in ("raise", "error", "nan"):
        raise ValueError(f"outside must be 'raise' (alias 'error') or 'nan', got {outside!r}")
    return outside


def _outside_error(value):
    err = IntervalError(
        f"theta = {value} lies outside the mechanism interval (theta-, theta+) = "
        f"({INTERVAL_DIGITS[0][:18]}, {INTERVAL_DIGITS[1][:18]}) of the generated design {SLUG!r}; "
        "pass outside='nan' to get NaN there instead")
    err.theta, err.interval = value, INTERVAL
    return err


def _theta64(theta):
    try:
        th = _np.asarray(theta, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"theta must be real numbers, got {theta!r}") from exc
    finite = _np.isfinite(th)
    if not finite.all():
        raise ValueError(f"theta must be finite, got {th[~finite].ravel()[0]} (theta = {theta!r})")
    return th


_EPS = 2.220446049250313e-16


def floor_bound(theta):
    """Documented bound of the float64 normwise relative error at theta: 64 eps + 8 eps/delta,
    delta the distance to the nearer end (docs/accuracy-codegen.md; most quantities stay at a
    few eps, the bound covers the ones that grow towards an end)."""
    th = _np.asarray(theta, dtype=float)
    d = _np.minimum(th - INTERVAL[0], INTERVAL[1] - th)
    with _np.errstate(divide="ignore", invalid="ignore"):
        return _np.where(d > 0, 64 * _EPS + 8 * _EPS / d, _np.inf)


def _refine(kernel, shapes, flat, bad, outs, rtol):
    """Recompute, with the mpmath twin, the values whose floor_bound exceeds rtol."""
    import math

    need = (~bad) & (floor_bound(flat) > rtol)
    if need.any():
        dps = max(20, int(10 - math.log10(rtol))) if rtol > 0 else 40
        exact = _run_mp(kernel, shapes, flat[need], dps, "nan")
        for o, e in zip(outs, exact):
            o[need] = _np.array(e, dtype=float).reshape(int(need.sum()), -1)


def _run64(kernel, shapes, theta, outside, rtol=None):
    """float64 path: theta of any shape -> one array theta.shape + shape per output.

    rtol: where floor_bound(theta) > rtol, the value comes from the mpmath twin instead.
    """
    _policy(outside)
    if rtol is not None and not (isinstance(rtol, (int, float)) and rtol >= 0):
        raise ValueError(f"rtol must be a non-negative number, got {rtol!r}")
    th = _theta64(theta)
    flat = th.reshape(-1)
    (h0, l0), (h1, l1) = _ENDS64
    bad = ((flat - h0) <= l0) | ((flat - h1) >= l1)  # exact near the ends (double-double)
    anybad = bool(bad.any())
    if anybad:
        if outside == "nan":
            flat = _np.where(bad, 0.0, flat)  # theta = 0 is inside; overwritten by NaN below
        else:
            raise _outside_error(float(flat[bad][0]))
    n = flat.size
    outs = [_np.zeros((n, _size(s))) for s in shapes]
    buffers = {}  # chunk length -> work buffers (per call: thread-safe)
    for i in range(0, n, _CHUNK):
        chunk = flat[i:i + _CHUNK]
        B = buffers.get(chunk.size)
        if B is None:
            B = buffers[chunk.size] = [_np.empty(chunk.size) for _ in range(kernel.nbuf)]
        kernel(chunk, [o[i:i + _CHUNK] for o in outs], _K64, _F64, B)
    if rtol is not None:
        _refine(kernel, shapes, flat, bad, outs, rtol)
    if anybad:
        for o in outs:
            o[bad] = _NAN
    return [o.reshape(th.shape + s) for o, s in zip(outs, shapes)]


def _size(shape):
    n = 1
    for k in shape:
        n *= k
    return n


def _constants_mp(dps, mpmath):
    K = _K_MP.get(dps)
    if K is None:
        with mpmath.workdps(dps + 20):
            K = _K_MP[dps] = _prelude(_base_mp(mpmath), (mpmath.sin, mpmath.sqrt, lambda x: x if x > 0 else 0 * x))
    return K


def _to_mpf(x, mpmath):
    if isinstance(x, _np.integer):
        x = int(x)
    elif isinstance(x, _np.floating):
        x = float(x)
    try:
        value = mpmath.mpf(x)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"theta must be real numbers, got {x!r}") from exc
    if not mpmath.isfinite(value):
        raise ValueError(f"theta must be finite, got {x!r}")
    return value


def _run_mp(kernel, shapes, theta, dps, outside):
    """mpmath twin: the same kernel on one mpf at a time, at ``dps`` significant digits."""
    import mpmath

    _policy(outside)
    if isinstance(dps, bool) or not isinstance(dps, (int, _np.integer)) or dps < 1:
        raise ValueError(f"dps must be a positive integer, got {dps!r}")
    dps = int(dps)
    with mpmath.workdps(dps):
        arr = _np.asarray(theta, dtype=object)
        flat = [_to_mpf(x, mpmath) for x in arr.reshape(-1)]
        lo, hi = _ends_mp(mpmath)
        bad = [not (lo < x < hi) for x in flat]
        if any(bad) and outside != "nan":
            raise _outside_error(flat[bad.index(True)])
        K = _constants_mp(dps, mpmath)
        F, B = _f_mp(mpmath), [None] * kernel.nbuf
        zero, nan = mpmath.mpf(0), mpmath.nan
        outs = [_np.full((len(flat), _size(s)), zero, dtype=object) for s in shapes]
        for i, x in enumerate(flat):
            rows = [o[i] for o in outs]
            if bad[i]:
                for r in rows:
                    r[...] = nan
                continue
            kernel(x, rows, K, F, B)
            for r in rows:
                for j in range(r.shape[0]):
                    if not isinstance(r[j], mpmath.mpf):
                        r[j] = +mpmath.mpf(r[j])
    return [o.reshape(arr.shape + s) for o, s in zip(outs, shapes)]
'''
