"""The runtime part of every parametric module, copied verbatim into it (no SymPy, NumPy only).

It is kept here as the text of a Python module so that it is linted and read as code; the
emitter (:mod:`origami_sym.codegen.parametric`) appends it after the kernels. It expects the
module to define ``PARAMETERS``, ``QUANTITIES``, ``_KERNELS``, ``_GROUPS``, ``_k_reference``,
``_k_events``, ``_k_structure``, ``_STRUCTURE``, ``_CHECKS`` and ``_CLOSED_INTERVAL`` (a kernel
or None).
"""

RUNTIME = r'''
BLOCK = 8192  # values per kernel call: the intermediates of one block stay in cache
_EPS = 2.0 ** -52
_TANGENT_REL = 1e-12  # |V_ijk^r| <= 1e-12 max|t_i^r|^3 counts as zero (as Design.validate for float designs)
# The certified interval solve (interval_solve): every candidate end is a closed form in the event
# structure; a candidate counts as the end only after float64 sign checks on a bracket around it
# with margins of _MARGIN times the quantity's scale (an error model of the kernels' float64
# evaluation, not interval arithmetic), bracket half-widths delta0 16^j for j < _LEVELS
_MARGIN = 64 * _EPS
_LEVELS = 7
# an event whose c = (x_event - A0)/R lies within _MERGE noise(c) of +-1 is the double zero of
# Delta at the V_341 zero (flat or fully folded state) within the data noise: the V_341 zero is
# the end there (as kinematics.interval_numeric solves the system for double roots)
_MERGE = 64
_EVENT_NAMES = ("V_123", "V_234", "V_341", "V_412", "Delta")  # the columns of _k_events
INTERVAL_REASONS = tuple(
    f"interval: a zero of {k} is a candidate end that float64 sign checks cannot decide; "
    "origami-sym interval DESIGN certifies it at 60 digits" for k in _EVENT_NAMES)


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


def _candidates(st, direction):
    """Every zero in direction*(0, pi] of V_341 and of the x-events (closed forms): arrays
    (theta, column of _k_events, delta0 = its float64 error estimate), one row per design."""
    phi = numpy.arctan2(st["s_Y"], st["s_X"])
    R, A0 = st["s_R"], st["s_A0"]
    noise_c = 16 * _EPS * st["s_noise"] * st["ref_scale"] ** 2 / R  # of c = (x - A0)/R and of phi
    floor = 4 * _EPS * numpy.pi
    thetas = [direction * numpy.mod(direction * phi, numpy.pi)]  # V_341 = |t4| R sin(theta - phi)
    columns, delta0 = [2], [noise_c + floor]
    for column, key in ((4, "123"), (3, "412"), (1, "234")):
        for tag in ("plus", "minus"):
            c = (st[f"ev_{key}_{tag}"] - A0) / R
            simple = numpy.abs(c) < 1 - _MERGE * noise_c  # else no zero, or the double zero at V_341 = 0
            rho = numpy.arccos(numpy.clip(c, -1.0, 1.0))
            for s in (1.0, -1.0):
                t = numpy.mod(direction * (phi + s * rho), 2 * numpy.pi)
                keep = simple & (t > 0) & (t <= numpy.pi)
                thetas.append(numpy.where(keep, direction * t, numpy.nan))
                columns.append(column)
                delta0.append(noise_c / numpy.sqrt(numpy.maximum(1 - c * c, noise_c)) + floor)
    return numpy.stack(thetas, axis=1), numpy.array(columns), numpy.stack(delta0, axis=1)


def _decide(theta, column, delta, direction, pars, sign, scale):
    """1 where the candidate's quantity crosses zero on the bracket theta -+ direction*delta
    (on the design's branch), 0 where it keeps its reference sign on both sides, -1 undecided."""
    at = [numpy.asarray(_blocked(_k_events, [theta + k * direction * delta, *pars], 5)) for k in (-1.0, 1.0)]
    rows = numpy.arange(theta.size)
    f_in, f_out = (sign[column, rows] * a[column, rows] for a in at)
    margin = numpy.where(column == 4, _MARGIN, _MARGIN * scale ** 3)
    status = numpy.full(theta.size, -1)
    status[(f_in > margin) & (f_out > margin) & (column != 4)] = 0  # Delta never touches: x(theta) is monotone there
    status[(f_in > margin) & (f_out < -margin)] = 1
    return status


def interval_solve(*params):
    """(theta-, theta+, error-, error+, code) by the certified solve; arrays of the broadcast shape.

    The candidate ends are closed forms: the zeros of V_341 (theta = phi + k pi) and the thetas
    where x = t1.t3d reaches the x-value of a zero of Delta, V_412 or V_234 (the ``ev_*``
    structure, derived in the generator). In order of |theta|, each is decided by sign checks of
    its quantity on the design's branch at theta -+ delta (delta = its float64 error estimate
    times 16^j, j < _LEVELS, until decided): the end is the first that crosses, ``error`` the
    delta that certified it. Where a candidate before the end stays undecided the end is NaN
    and ``code`` is 1 + its index into INTERVAL_REASONS (else 0; invalid designs: NaN, code 0).
    Events within the data noise of the extremes of x (a double zero of Delta: flat or fully
    folded states) are taken to be the V_341 zero there, so the end at a double root is as
    accurate as phi; a design whose double root is split by less than that noise is treated as
    double (as kinematics.interval_numeric does)."""
    shape, flat = _args(0.0, params)
    st = dict(zip(_STRUCTURE, _blocked(_k_structure, flat, len(_STRUCTURE))))
    ref = dict(zip(_REFERENCE, _blocked(_k_reference, flat, len(_REFERENCE))))
    sign = numpy.stack([numpy.sign(ref[f"ref_V_{ijk}"]) for ijk in ("123", "234", "341", "412")]
                       + [numpy.ones(flat[0].size)])
    pars = flat[1:]
    bad = validity(*params).reshape(-1) != 0
    out = []
    for direction in (-1.0, 1.0):
        theta, columns, delta0 = _candidates(st, direction)
        n, m = theta.shape
        order = numpy.argsort(numpy.where(numpy.isnan(theta), numpy.inf, direction * theta), axis=1, kind="stable")
        theta = numpy.take_along_axis(theta, order, axis=1)
        column = numpy.broadcast_to(columns, (n, m))[numpy.arange(n)[:, None], order]
        delta0 = numpy.take_along_axis(delta0, order, axis=1)
        status = numpy.where(numpy.isnan(theta) | bad[:, None], 0, -1)
        delta = numpy.maximum(delta0, 4 * _EPS * numpy.maximum(1.0, numpy.abs(theta)))
        for _ in range(_LEVELS):
            i, j = numpy.nonzero(status == -1)
            if i.size == 0:
                break
            status[i, j] = _decide(theta[i, j], column[i, j], delta[i, j], direction, [p[i] for p in pars],
                                   sign[:, i], ref["ref_scale"][i])
            delta[i, j] = numpy.where(status[i, j] == -1, 16 * delta[i, j], delta[i, j])
        first = numpy.argmax(status != 0, axis=1)  # V_341 always crosses: every valid row has one
        rows = numpy.arange(n)
        certified = status[rows, first] == 1
        end = numpy.where(certified & ~bad, theta[rows, first], numpy.nan)
        error = numpy.where(certified & ~bad, delta[rows, first], numpy.nan)
        code = numpy.where(certified | bad, 0, 1 + column[rows, first])
        out.append((end, error, code))
    (lo, elo, clo), (hi, ehi, chi) = out
    code = numpy.where(clo != 0, clo, chi)
    return tuple(a.reshape(shape) for a in (lo, hi, elo, ehi, code))


def interval_with_errors(*params):
    """(theta-, theta+, error-, error+, code): the closed forms where the family has them (error:
    a few ulp of their float64 evaluation, code 0), else :func:`interval_solve`."""
    if _CLOSED_INTERVAL is None:
        return interval_solve(*params)
    shape, flat = _args(0.0, params)
    lo, hi = _blocked(_CLOSED_INTERVAL, flat, 2)
    bad = validity(*params).reshape(-1) != 0
    lo, hi = numpy.where(bad, numpy.nan, lo), numpy.where(bad, numpy.nan, hi)
    elo, ehi = (8 * _EPS * numpy.maximum(1.0, numpy.abs(e)) for e in (lo, hi))
    return tuple(a.reshape(shape) for a in (lo, hi, elo, ehi, numpy.zeros(lo.size, dtype=numpy.int64)))


def interval_reasons(code):
    """The reason strings for an array of interval codes ('' where the ends are certified)."""
    return numpy.array(["", *INTERVAL_REASONS], dtype=object)[numpy.asarray(code)]


def interval(*params):
    """(theta-, theta+) arrays (NaN for invalid points and uncertified ends): closed forms where
    the family has them, else the certified solve."""
    return interval_with_errors(*params)[:2]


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
    else:  # the smallest kernel that has every name (one pass)
        group, kernel = next((g, k) for g, k in _GROUPS if set(names) <= set(g))
        values = dict(zip(group, _blocked(kernel, flat, len(group))))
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
