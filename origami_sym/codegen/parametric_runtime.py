"""The runtime part of every parametric module, copied verbatim into it (no SymPy, NumPy only).

It is kept here as the text of a Python module so that it is linted and read as code; the
emitter (:mod:`origami_sym.codegen.parametric`) appends it after the kernels. It expects the
module to define ``PARAMETERS``, ``QUANTITIES``, ``_KERNELS``, ``_k_all``, ``_k_reference``,
``_k_events``, ``_CHECKS`` and ``_CLOSED_INTERVAL`` (a kernel or None).
"""

RUNTIME = r'''
BLOCK = 8192  # values per kernel call: the intermediates of one block stay in cache
SCAN = 512  # root solve: theta grid per half-turn before bisection
BISECT = 64  # bisection steps (the bracket reaches one ulp long before)
# Delta has a double zero at the flat state of a Euclidean vertex (no sign change; the V_ijk end
# the interval there), so rounding may make it slightly negative: tolerated below this level
_DELTA_REL = 1e-13
_TANGENT_REL = 1e-12  # |V_ijk^r| <= 1e-12 max|t_i^r|^3 counts as zero (as Design.validate for float designs)


class IntervalError(ValueError):
    """A theta outside (theta-, theta+) or an invalid design with outside='raise'."""


def _args(theta, params):
    if len(params) != len(PARAMETERS):
        raise TypeError(f"expected {len(PARAMETERS)} parameters {PARAMETERS} after theta, got {len(params)}")
    arrays = numpy.broadcast_arrays(*(numpy.asarray(a, dtype=float) for a in (theta, *params)))
    return arrays[0].shape, [a.reshape(-1) for a in arrays]


def _blocked(kernel, flat, n_out):
    size = flat[0].size
    outs = [numpy.empty(size) for _ in range(n_out)]
    with numpy.errstate(all="ignore"):
        for start in range(0, size, BLOCK):
            sl = slice(start, start + BLOCK)
            res = kernel(*(a[sl] for a in flat))
            if n_out == 1:
                res = (res,)
            for o, r in zip(outs, res):
                o[sl] = r
    return outs


def reference(*params):
    """Theta-free values of the reference vertex: dict name -> array (broadcast shape of params)."""
    shape, flat = _args(0.0, params)
    values = _blocked(_k_reference, flat, len(_REFERENCE))
    return {name: v.reshape(shape) for name, v in zip(_REFERENCE, values)}


def validity(*params):
    """Integer code per parameter point: 0 valid, else 1 + index into REASONS (first violated)."""
    shape, flat = _args(0.0, params)
    values = _blocked(_k_reference, flat, len(_REFERENCE))
    ref = dict(zip(_REFERENCE, values))
    code = numpy.zeros(flat[0].size, dtype=numpy.int64)

    def mark(k, bad):
        bad = numpy.asarray(bad, dtype=bool) & (code == 0)
        code[bad] = k + 1

    k = 0
    for k, (_, name) in enumerate(_CHECKS):
        mark(k, ~(ref[name] > 0))  # NaN margins (undefined) fail too
    base = len(_CHECKS)
    # the presets' order: t2 exists, to_bravais_frame (u0 x v0 != 0), then Design.validate
    mark(base, ~(ref["ref_c2"] >= 0))
    # to_bravais_frame refuses float vertices only for |u0 x v0|^2 < 1e-300; near-parallel ones
    # then fail eq:tangentsConstraints in Design.validate, as here
    mark(base + 1, ~(numpy.abs(ref["ref_area_sq"]) >= 1e-300))
    tol = _TANGENT_REL * ref["ref_scale"] ** 3
    V = [ref[f"ref_V_{ijk}"] for ijk in ("123", "234", "341", "412")]
    for i in range(4):
        mark(base + 2 + i, ~(numpy.abs(V[i]) > tol))
    sg = numpy.stack([numpy.sign(V[1]), -numpy.sign(V[2]), numpy.sign(V[3]), -numpy.sign(V[0])])
    for m, ((i, j), (p, q)) in enumerate((((0, 1), (2, 3)), ((0, 3), (1, 2)))):
        mark(base + 6 + m, (sg[i] == sg[j]) & (sg[p] == sg[q]) & (sg[i] == -sg[p]) & (sg[i] != 0))
    return code.reshape(shape)


def reasons(code):
    """The reason strings for an array of validity codes ('' for valid points)."""
    code = numpy.asarray(code)
    table = numpy.array(["", *REASONS], dtype=object)
    return table[code]


def _ok(theta, flat, sign):
    V123, V234, V341, V412, delta_rel = _blocked(_k_events, [theta, *flat], 5)
    ok = (delta_rel >= -_DELTA_REL) & (sign[0] * V123 > 0) & (sign[1] * V234 > 0) & (sign[2] * V341 > 0) & (sign[3] * V412 > 0)
    return ok


def interval_root_solve(*params):
    """(theta-, theta+) by a bracketing solve: the first theta (from 0, each way) where a V_ijk
    leaves its reference sign or Delta < 0 (c^2 D/|t2|^2 < -1e-13). Scan of SCAN points per half-turn, then
    bisection of the predicate to adjacent doubles; the end returned is the last point where
    the predicate holds (so it lies inside the interval up to the float64 evaluation of the
    predicate). An event pair closer than pi/SCAN (a V_ijk touching zero and coming back) would
    be missed; mechanism_interval (exact) is the reference in the tests."""
    shape, flat = _args(0.0, params)
    ref = dict(zip(_REFERENCE, _blocked(_k_reference, flat, len(_REFERENCE))))
    sign = [numpy.sign(ref[f"ref_V_{ijk}"]) for ijk in ("123", "234", "341", "412")]
    flat = flat[1:]  # the parameters (flat[0] is the dummy theta)
    n = flat[0].size
    ends = []
    for direction in (-1.0, 1.0):
        grid = direction * numpy.pi * numpy.arange(1, SCAN + 1) / SCAN
        ok = _ok(numpy.repeat(grid, n), [numpy.tile(a, SCAN) for a in flat], [numpy.tile(s, SCAN) for s in sign])
        ok = ok.reshape(SCAN, n)
        first_bad = numpy.where(ok.all(axis=0), SCAN, numpy.argmin(ok, axis=0))
        inside = numpy.where(first_bad == 0, 0.0, direction * numpy.pi * first_bad / SCAN)
        outside = direction * numpy.pi * numpy.minimum(first_bad + 1, SCAN) / SCAN
        done = first_bad == SCAN  # no event on the half-turn: the end is +-pi (V_341 at s = infinity)
        for _ in range(BISECT):
            mid = 0.5 * (inside + outside)
            good = _ok(mid, flat, sign)
            inside = numpy.where(good, mid, inside)
            outside = numpy.where(good, outside, mid)
        ends.append(numpy.where(done, direction * numpy.pi, inside))
    bad = validity(*params).reshape(-1) != 0
    return tuple(numpy.where(bad, numpy.nan, e).reshape(shape) for e in ends)


def interval(*params):
    """(theta-, theta+) arrays (NaN for invalid points): closed forms where the family has them."""
    if _CLOSED_INTERVAL is None:
        return interval_root_solve(*params)
    shape, flat = _args(0.0, params)
    lo, hi = _blocked(_CLOSED_INTERVAL, flat, 2)
    bad = validity(*params).reshape(-1) != 0
    return numpy.where(bad, numpy.nan, lo).reshape(shape), numpy.where(bad, numpy.nan, hi).reshape(shape)


def evaluate(names, theta, *params, outside="nan"):
    """dict name -> array for the quantities ``names`` at broadcast (theta, *params).

    ``outside``: "nan" (NaN where the point is invalid or theta is not inside (theta-, theta+)),
    "raise" (IntervalError there) or "ignore" (no check: the caller guarantees validity; fastest).
    """
    names = list(names)
    unknown = [n for n in names if n not in QUANTITIES]
    if unknown:
        raise KeyError(f"unknown parametric quantity {unknown[0]!r}; known: {', '.join(QUANTITIES)}")
    if outside not in ("nan", "raise", "ignore"):
        raise ValueError(f"outside must be 'nan', 'raise' or 'ignore', got {outside!r}")
    shape, flat = _args(theta, params)
    if len(names) == 1:
        values = dict(zip(names, _blocked(_KERNELS[names[0]], flat, 1)))
    else:
        values = dict(zip(QUANTITIES, _blocked(_k_all, flat, len(QUANTITIES))))
    if outside != "ignore":
        lo, hi = interval(*(numpy.broadcast_to(p, shape) for p in params))
        th = flat[0].reshape(shape)
        bad = ~((lo < th) & (th < hi))
        if outside == "raise" and bad.any():
            raise IntervalError(f"{int(bad.sum())} of {bad.size} points are invalid designs or have theta "
                                "outside (theta-, theta+); pass outside='nan' to get NaN there")
        bad = bad.reshape(-1)
        for v in values.values():
            v[bad] = numpy.nan
    return {n: values[n].reshape(shape) for n in names}
'''
