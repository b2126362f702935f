"""3-vectors: the one dot, cross and skew of the package.

``dot`` and ``cross`` take the components as ``a[0], a[1], a[2]``: lists of exact ring elements
(tower elements, SymPy expressions, mpmath numbers) and NumPy arrays with the components on the
first axis alike. ``dot_last`` / ``cross_last`` / ``skew`` are for NumPy arrays of vectors with the
components on the *last* axis (..., 3). (The bar-and-hinge energy keeps its own fused cross
product on an extended 5-row layout: a speed kernel, not another definition.)
"""

from __future__ import annotations

import numpy as np


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot_last(a, b):
    """a . b over the last axis (works for object arrays of mpf too)."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


def cross_last(a, b):
    """a x b over the last axis (works for object arrays of mpf too)."""
    return np.stack([a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
                     a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
                     a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]], axis=-1)


def skew(w):
    """The matrices [w]_x with [w]_x v = w x v, for w of shape (..., 3): shape (..., 3, 3)."""
    z = np.zeros_like(w[..., 0])
    return np.stack([np.stack([z, -w[..., 2], w[..., 1]], -1), np.stack([w[..., 2], z, -w[..., 0]], -1),
                     np.stack([-w[..., 1], w[..., 0], z], -1)], -2)
