"""Validated access to the generated element kernels (``generated/barhinge_kernels.py``).

The kernels are exact derivatives of the stable angle forms; they hold where every panel
normal is nonzero and every angle lies in the open interval (-pi, pi) (see
:mod:`origami_sym.barhinge.kernels_symbolic`). These wrappers refuse the rest with a
:class:`~origami_sym.errors.BarHingeError` naming the element:

* a degenerate panel or hinge: a normal |n| <= DEGENERATE |edge 1| |edge 2| (collinear or
  coincident corners) - the angle and its derivatives are undefined there;
* an angle within ANGLE_MARGIN of +-pi: atan2 jumps by 2 pi there (a crease or panel folded
  flat onto itself), so the energy is discontinuous and its derivatives meaningless.

Backends: with numba installed (``pip install 'origami-sym[fast]'``) the generated element loops
and the checks here run compiled (cached on disk after the first compile); without it, or with
ORIGAMI_SYM_NUMBA=0, the same generated lines run as NumPy array operations.
"""

from __future__ import annotations

import os
import sys

import numpy as np

from origami_sym.errors import BarHingeError

DEGENERATE = 1e-12
ANGLE_MARGIN = 1e-6


def module():
    from origami_sym.codegen.loader import load

    mod = load("barhinge_kernels")
    # numba's on-disk cache of the compiled element loops re-imports their module by name
    sys.modules.setdefault(mod.__name__, mod)
    return mod


def jit(fn):
    """``numba.njit(cache=True)(fn)``, or None when numba is not installed or ORIGAMI_SYM_NUMBA=0
    (the switch of the generated kernels' compiled element loops)."""
    if os.environ.get("ORIGAMI_SYM_NUMBA", "1") == "0":
        return None
    try:
        import numba
    except ImportError:
        return None
    return numba.njit(cache=True, error_model="numpy")(fn)


def _cross(a, b):
    return np.cross(a, b)


# (tail, head) corner pairs of the five vectors (d, n1, n2, m1, m2) of each checked angle
_PANEL_ANGLE_VECTORS = np.array([[(1, 2), (0, 1), (0, 2), (2, 3), (1, 3)],    # psi_1: q, a x b, d x c
                                 [(0, 3), (0, 1), (1, 3), (2, 3), (0, 2)]])  # psi_2: p, a x c, d x b
_HINGE_ANGLE_VECTORS = np.array([(0, 1), (0, 1), (0, 2), (3, 4), (3, 0)])  # o, e, p, q, s


def _check_normals(normals, edges, what, index_offset=0):
    for (n, (e1, e2)) in zip(normals, edges):
        size = np.linalg.norm(n, axis=-1)
        scale = np.linalg.norm(e1, axis=-1) * np.linalg.norm(e2, axis=-1)
        bad = ~(size > DEGENERATE * scale)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise BarHingeError(f"degenerate {what} {k + index_offset}: collinear or coincident corners "
                                f"(|normal| = {size[k]:.3g}, edge lengths product {scale[k]:.3g})")


def _angles(d, n, m):
    return np.arctan2(np.einsum("...i,...i", d, np.cross(n, m)) / np.linalg.norm(d, axis=-1),
                      np.einsum("...i,...i", n, m))


def _check_angles(angle, what):
    bad = ~(np.pi - np.abs(angle) >= ANGLE_MARGIN)
    if bad.any():
        k = np.unravel_index(int(np.flatnonzero(bad)[0]), angle.shape)
        raise BarHingeError(f"{what} {k[0]} has angle {float(angle[k]):.9g}, within {ANGLE_MARGIN:g} of +-pi: "
                            "the element is folded flat onto itself, outside the domain (-pi, pi) of the kernels")


def _angle_loop(V, ok, out):
    """Per element e and angle k: V[e, k] = (d, n1, n2, m1, m2) five 3-vectors, the angle
    atan2(d.(n x m)/|d|, n.m) of n = n1 x n2, m = m1 x m2 into out[e, k]; ok[e] = 0 where a normal
    is degenerate or an angle within ANGLE_MARGIN of +-pi (the checks below, element by element)."""
    nrm = np.empty((2, 3))
    for e in range(V.shape[0]):
        good = 1
        for k in range(V.shape[1]):
            w = V[e, k]
            for j in range(2):
                a, b = w[1 + 2 * j], w[2 + 2 * j]
                nrm[j, 0] = a[1] * b[2] - a[2] * b[1]
                nrm[j, 1] = a[2] * b[0] - a[0] * b[2]
                nrm[j, 2] = a[0] * b[1] - a[1] * b[0]
                size = np.sqrt(nrm[j, 0] ** 2 + nrm[j, 1] ** 2 + nrm[j, 2] ** 2)
                scale = np.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2) * np.sqrt(b[0] ** 2 + b[1] ** 2 + b[2] ** 2)
                if not size > DEGENERATE * scale:
                    good = 0
            n, m, d = nrm[0], nrm[1], w[0]
            s = (d[0] * (n[1] * m[2] - n[2] * m[1]) + d[1] * (n[2] * m[0] - n[0] * m[2])
                 + d[2] * (n[0] * m[1] - n[1] * m[0])) / np.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
            angle = np.arctan2(s, n[0] * m[0] + n[1] * m[1] + n[2] * m[2])
            if not np.pi - abs(angle) >= ANGLE_MARGIN:
                good = 0
            out[e, k] = angle
        ok[e] = good


_COMPILED_CHECK = []


def _compiled_angles(V):
    """Angles (n, k) of the checked elements by the numba loop, or None (numba absent, or a bad
    element: the NumPy checks then raise their error naming it)."""
    if not _COMPILED_CHECK:
        _COMPILED_CHECK.append(jit(_angle_loop))
    if _COMPILED_CHECK[0] is None:
        return None
    out, ok = np.empty(V.shape[:2]), np.empty(len(V), dtype=np.int8)
    _COMPILED_CHECK[0](V, ok, out)
    return out if ok.all() else None


def panel_corners_check(Y):
    """Y (n, 4, 3) corners y00, y10, y01, y11: refuse degenerate panels and psi near +-pi;
    returns psi_1, psi_2 (n, 2) (eq:getBendAngles, eq:getBendAngles2)."""
    Y = np.asarray(Y, dtype=float)
    # (d, normal factors) of psi_1: q, (a, b), (d, c); psi_2: p, (a, c), (d, b)
    psi = _compiled_angles(Y[:, _PANEL_ANGLE_VECTORS[:, :, 1]] - Y[:, _PANEL_ANGLE_VECTORS[:, :, 0]])
    if psi is not None:
        return psi
    y00, y10, y01, y11 = (Y[:, k] for k in range(4))
    a, b, c, d, p, q = y10 - y00, y01 - y00, y11 - y10, y11 - y01, y11 - y00, y01 - y10
    normals = [_cross(a, b), _cross(d, c), _cross(a, c), _cross(d, b)]
    _check_normals(normals, [(a, b), (d, c), (a, c), (d, b)], "panel")
    psi = np.stack([_angles(q, normals[0], normals[1]), _angles(p, normals[2], normals[3])], axis=-1)
    _check_angles(psi, "panel")
    return psi


def panel(Y, inv_lengths, ws, wb, Hs, Hb, check=True):
    """Energy (n,), stretching part (n,), gradient (n, 12), Hessian upper triangle (n, 78) of n panels.

    Y (n, 4, 3) corners y00, y10, y01, y11; inv_lengths (n, 4) 1 / reference lengths of the bars
    a, b (edges) and p, q (diagonals) of eq:PanelStrain; ws, wb scalars or (n,) (area times
    l^alpha_s, l^alpha_b); Hs (4, 4) symmetric; Hb (2, 2) or (n, 2, 2) symmetric."""
    Y = np.asarray(Y, dtype=float)
    if check:
        panel_corners_check(Y)
    return module().panel(Y.reshape(len(Y), 12), _params(inv_lengths, ws, wb, Hs, Hb))


def _params(inv_lengths, ws, wb, Hs, Hb):
    Hs, Hb = np.asarray(Hs, dtype=float), np.asarray(Hb, dtype=float)
    iu4 = np.triu_indices(4)
    params = [inv_lengths[:, k] for k in range(4)] + [ws, wb] + [Hs[i, j] for i, j in zip(*iu4)]
    return params + [Hb[..., 0, 0], Hb[..., 0, 1], Hb[..., 1, 1]]


def panel_grad(Y, inv_lengths, ws, wb, Hs, Hb, check=True):
    """Energy, stretching part and gradient of n panels (arguments as :func:`panel`)."""
    Y = np.asarray(Y, dtype=float)
    if check:
        panel_corners_check(Y)
    return module().panel_grad(Y.reshape(len(Y), 12), _params(inv_lengths, ws, wb, Hs, Hb))


def hinge_check(Y):
    """Y (n, 5, 3) = o, e, p, q, s: refuse degenerate hinges and angles near +-pi; returns the angles."""
    Y = np.asarray(Y, dtype=float)
    # d = e - o, nA = (e - o) x (p - o), nB = (s - q) x (o - q)
    angle = _compiled_angles((Y[:, _HINGE_ANGLE_VECTORS[:, 1]] - Y[:, _HINGE_ANGLE_VECTORS[:, 0]])[:, None])
    if angle is not None:
        return angle[:, 0]
    o, e, p, q, s = (Y[:, k] for k in range(5))
    nA, nB = _cross(e - o, p - o), _cross(s - q, o - q)
    _check_normals([nA, nB], [(e - o, p - o), (s - q, o - q)], "hinge")
    angle = _angles(e - o, nA, nB)
    _check_angles(angle, "hinge")
    return angle


def hinge(Y, check=True, c1=1.0, c2=0.0):
    """Angle (n,), c1 gradient (n, 15), upper triangle (n, 120) of c1 Hessian + c2 gradient
    gradient^T of n hinges Y (n, 5, 3); c1, c2 scalars or (n,) (default: the angle's own jet)."""
    Y = np.asarray(Y, dtype=float)
    if check:
        hinge_check(Y)
    return module().hinge(Y.reshape(len(Y), 15), c1, c2)


def hinge_grad(Y, check=True):
    """Angle (n,) and gradient (n, 15) of n hinges Y (n, 5, 3)."""
    Y = np.asarray(Y, dtype=float)
    if check:
        hinge_check(Y)
    return module().hinge_grad(Y.reshape(len(Y), 15))


__all__ = ["ANGLE_MARGIN", "DEGENERATE", "hinge", "hinge_check", "hinge_grad", "jit", "module", "panel", "panel_corners_check",
           "panel_grad"]
