"""Parameter points of a sweep: grids (``A=1.2:2.0:64``, ``A=1,2,3``, ``A=1``) or seeded samples.

``--param NAME=LO:HI:N`` is N equally spaced values from LO to HI inclusive; ``NAME=V1,V2,...``
a list; ``NAME=V`` one value; values are safe expressions (``2*pi/3``). A grid is the Cartesian
product in the order the parameters are given (the last one varies fastest). With
``samples=N`` every range ``NAME=LO:HI`` (or ``LO:HI:n``, n ignored) is sampled uniformly with
``numpy.random.default_rng(seed)``, in the order given, so the same seed gives the same points
(a list is sampled by choice, a single value is kept). In a grid, ``LO:HI`` without N is its two ends.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass

import numpy as np
import sympy as sp

from origami_sym.errors import ParseError

MAX_POINTS = 10_000_000
_ASSIGN = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*=(.*)$", re.S)


@dataclass(frozen=True)
class ParamAxis:
    name: str
    values: tuple  # grid values (floats); for a sampled range: (lo, hi)
    is_range: bool  # LO:HI[:N]


def _number(text, what):
    from origami_sym.designs.parse import parse_expression

    try:
        value = float(sp.N(parse_expression(text.strip()), 30))
    except ParseError as exc:
        raise ParseError(f"{what}: {exc}") from None
    if not np.isfinite(value):
        raise ParseError(f"{what}: value {text.strip()!r} is not finite")
    return value


def parse_param(text: str) -> ParamAxis:
    m = _ASSIGN.match(text or "")
    if not m:
        raise ParseError(f"--param takes NAME=LO:HI:N, NAME=V1,V2,... or NAME=V, got {text!r}")
    name, rhs = m.group(1), m.group(2).strip()
    what = f"--param {name}"
    if ":" in rhs:
        parts = rhs.split(":")
        if len(parts) not in (2, 3):
            raise ParseError(f"{what}: a range is LO:HI or LO:HI:N, got {rhs!r}")
        lo, hi = _number(parts[0], what), _number(parts[1], what)
        if len(parts) == 2:
            return ParamAxis(name, (lo, hi), True)
        try:
            n = int(parts[2])
        except ValueError:
            raise ParseError(f"{what}: N must be a positive integer, got {parts[2].strip()!r}") from None
        if not 1 <= n <= MAX_POINTS:
            raise ParseError(f"{what}: N must be between 1 and {MAX_POINTS}, got {n}")
        return ParamAxis(name, tuple(np.linspace(lo, hi, n).tolist()), True)
    values = tuple(_number(v, what) for v in rhs.split(","))
    return ParamAxis(name, values, False)


def points(axes, free, samples=None, seed=0) -> dict:
    """name -> float64 array (one entry per design) for the free parameters ``free``."""
    axes = list(axes)
    names = [a.name for a in axes]
    dup = [n for n in names if names.count(n) > 1]
    if dup:
        raise ParseError(f"--param {dup[0]} given twice")
    unknown = [n for n in names if n not in free]
    if unknown:
        raise ParseError(f"--param {unknown[0]} is not a free parameter of the family (free: {', '.join(free)})")
    missing = [n for n in free if n not in names]
    if missing:
        raise ParseError(f"free parameter {missing[0]} has no --param (e.g. --param {missing[0]}=1.2:2.0:32)")
    if samples is not None:
        if not 1 <= int(samples) <= MAX_POINTS:
            raise ParseError(f"--samples must be between 1 and {MAX_POINTS}, got {samples}")
        rng = np.random.default_rng(int(seed))
        out = {}
        for a in axes:
            if a.is_range:
                lo, hi = a.values[0], a.values[-1]
                out[a.name] = rng.uniform(lo, hi, int(samples))
            elif len(a.values) == 1:
                out[a.name] = np.full(int(samples), a.values[0])
            else:
                out[a.name] = rng.choice(np.array(a.values), int(samples))
        return out
    total = int(np.prod([len(a.values) for a in axes])) if axes else 1
    if total > MAX_POINTS:
        raise ParseError(f"the grid has {total} points, more than {MAX_POINTS}")
    grid = list(itertools.product(*(a.values for a in axes)))
    return {a.name: np.array([g[i] for g in grid], dtype=float) for i, a in enumerate(axes)}
