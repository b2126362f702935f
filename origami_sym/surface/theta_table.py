"""Piecewise Chebyshev interpolants of vector functions of theta (the ODE coefficients).

The profile ODE (Appendix C) depends on theta only through a handful of coefficient
functions (c(theta), Lambda(theta), M(theta, g), ...). Evaluating them through the mechanism
costs a millisecond per scalar theta (most of it fixed per-call overhead), and the ODE solver
asks for them one theta at a time, several hundred times. :class:`ThetaTable` evaluates the
functions once, vectorized, at Chebyshev points of pieces of [lo, hi], halving every piece
whose coefficient tail is not below ``tol`` relative to the channel's size on [lo, hi] (so
the pieces shrink where a channel varies fast, e.g. near an end of the mechanism interval,
down to 2^-MAX_HALVINGS of the range, where the tail is the direct evaluation's own rounding
noise), and then answers scalar queries in microseconds. Its deviation from the direct
evaluation at the midpoints between the nodes, relative to each channel's size, is measured
and kept (``error``; it includes the direct evaluation's noise); a table that meets a
non-finite value or has more than ``max_pieces`` pieces is refused (``None`` from :func:`build`).
"""

from __future__ import annotations

import bisect
import math

import numpy as np

DEGREE = 24  # per piece; 25 first-kind Chebyshev points
TOL = 1e-14  # relative coefficient tail accepted per piece and channel
MAX_HALVINGS = 20  # a piece is never shorter than 2^-20 of the range (rounding noise from there)
# a channel below this fraction of the largest one is rounding noise (an off-diagonal zero
# computed as 1e-17): measured against the largest channel, so it cannot stall the halving
_NOISE = 1e-13


def _nodes(n):
    return np.cos(np.pi * (np.arange(n) + 0.5) / n)


class ThetaTable:
    """``fun(theta (m,)) -> (m, C)`` on [lo, hi] as piecewise Chebyshev series (see module)."""

    def __init__(self, breaks, coefs, error):
        self.breaks = breaks  # piece k is [breaks[k], breaks[k + 1]]
        self.coefs = coefs  # (pieces, DEGREE + 1, C)
        self.lo, self.hi = breaks[0], breaks[-1]
        self.error = error
        self._k = np.arange(coefs.shape[1])

    @property
    def pieces(self):
        return len(self.breaks) - 1

    def __contains__(self, theta):
        return self.lo <= theta <= self.hi

    def __call__(self, theta):
        """The C channels at one theta in [lo, hi] (a float array of shape (C,))."""
        k = min(max(bisect.bisect_right(self.breaks, theta) - 1, 0), self.pieces - 1)
        a, b = self.breaks[k], self.breaks[k + 1]
        x = min(max((2.0 * theta - a - b) / (b - a), -1.0), 1.0)
        return np.cos(self._k * math.acos(x)) @ self.coefs[k]

    def many(self, theta):
        """The channels at an array of thetas in [lo, hi], shape theta.shape + (C,)."""
        th = np.asarray(theta, dtype=float)
        flat = th.reshape(-1)
        k = np.clip(np.searchsorted(self.breaks, flat, side="right") - 1, 0, self.pieces - 1)
        br = np.asarray(self.breaks)
        x = np.clip((2.0 * flat - br[k] - br[k + 1]) / (br[k + 1] - br[k]), -1.0, 1.0)
        T = np.cos(np.arccos(x)[:, None] * self._k)  # (m, DEGREE + 1)
        return np.einsum("mj,mjc->mc", T, self.coefs[k]).reshape(th.shape + (self.coefs.shape[2],))


def _fit(values, n):
    """Chebyshev coefficients (n, C) from values (n, C) at the n first-kind points."""
    k = np.arange(n)
    T = np.cos(np.outer(k, np.pi * (k + 0.5) / n))
    coef = (2.0 / n) * T @ values
    coef[0] /= 2
    return coef


def build(fun, lo, hi, degree=DEGREE, tol=TOL, max_pieces=256):
    """A :class:`ThetaTable` of ``fun`` on [lo, hi], or None (no convergence, non-finite values).

    Each round evaluates ``fun`` once at the nodes of every piece still open."""
    if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
        return None
    n = degree + 1
    x = _nodes(n)
    open_, done, size = [(float(lo), float(hi))], [], None
    min_width = (hi - lo) * 2.0 ** -MAX_HALVINGS
    while open_:
        if len(done) + len(open_) > max_pieces:
            return None
        mids = np.array([0.5 * (a + b) for a, b in open_])
        halves = np.array([0.5 * (b - a) for a, b in open_])
        vals = np.asarray(fun((mids[:, None] + halves[:, None] * x).reshape(-1)), dtype=float)
        vals = vals.reshape(len(open_), n, -1)
        if not np.all(np.isfinite(vals)):
            return None
        if size is None:  # channel sizes on the whole range: the scales of the tails
            size = np.max(np.abs(vals), axis=(0, 1))
            size = np.maximum(size, _NOISE * np.max(size) + np.finfo(float).tiny)
        nxt = []
        for (a, b), v in zip(open_, vals):
            coef = _fit(v, n)
            # converged, or so short that the tail is the evaluation's own rounding noise (the
            # theta-derivatives of the coefficients lose digits near the interval ends)
            if np.max(np.abs(coef[-3:]) / size) < tol or b - a <= min_width:
                done.append((a, b, coef))
            else:
                m = 0.5 * (a + b)
                nxt += [(a, m), (m, b)]
        open_ = nxt
    done.sort(key=lambda p: p[0])
    breaks = [p[0] for p in done] + [done[-1][1]]
    table = ThetaTable(breaks, np.stack([p[2] for p in done]), error=float("nan"))
    # accuracy off the nodes: the midpoints between consecutive nodes of every piece
    xm = np.cos(np.pi * np.arange(1, n) / n)
    br = np.asarray(breaks)
    test = ((br[:-1] + br[1:])[:, None] / 2 + (br[1:] - br[:-1])[:, None] / 2 * xm).reshape(-1)
    direct = np.asarray(fun(test), dtype=float)
    table.error = float(np.max(np.abs(table.many(test) - direct) / size))
    return table


__all__ = ["DEGREE", "TOL", "ThetaTable", "build"]
