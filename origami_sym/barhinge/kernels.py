"""Validated access to the generated element kernels (``generated/barhinge_kernels.py``).

The kernels are exact derivatives of the stable angle forms; they hold where every panel
normal is nonzero and every angle lies in the open interval (-pi, pi) (see
:mod:`origami_sym.barhinge.kernels_symbolic`). These wrappers refuse the rest with a
:class:`~origami_sym.errors.BarHingeError` naming the element:

* a degenerate panel or hinge: a normal |n| <= DEGENERATE |edge 1| |edge 2| (collinear or
  coincident corners) - the angle and its derivatives are undefined there;
* an angle within ANGLE_MARGIN of +-pi: atan2 jumps by 2 pi there (a crease or panel folded
  flat onto itself), so the energy is discontinuous and its derivatives meaningless.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from origami_sym.errors import BarHingeError

DEGENERATE = 1e-12
ANGLE_MARGIN = 1e-6


def module():
    from origami_sym.codegen.loader import load

    return load("barhinge_kernels")


def _cross(a, b):
    return np.cross(a, b)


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


def panel_corners_check(Y):
    """Y (n, 4, 3) corners y00, y10, y01, y11: refuse degenerate panels and psi near +-pi;
    returns psi_1, psi_2 (n, 2) (eq:getBendAngles, eq:getBendAngles2)."""
    y00, y10, y01, y11 = (Y[:, k] for k in range(4))
    a, b, c, d, p, q = y10 - y00, y01 - y00, y11 - y10, y11 - y01, y11 - y00, y01 - y10
    normals = [_cross(a, b), _cross(d, c), _cross(a, c), _cross(d, b)]
    _check_normals(normals, [(a, b), (d, c), (a, c), (d, b)], "panel")
    psi = np.stack([_angles(q, normals[0], normals[1]), _angles(p, normals[2], normals[3])], axis=-1)
    _check_angles(psi, "panel")
    return psi


_IU12 = np.triu_indices(12)
_IU12_FLAT = _IU12[0] * 12 + _IU12[1]


@lru_cache(maxsize=1)
def _bar_targets():
    """Per bar (tail, head) of the generated module's BARS: where the upper 6 of its bar-vector Hessian B land in the
    corner Hessian's upper 78 (d2 eps = [[B, -B], [-B, B]] on the corner pair), and the sign."""
    slot = {ij: k for k, ij in enumerate(zip(*(x.tolist() for x in _IU12)))}
    iu3 = {ij: k for k, ij in enumerate(zip(*(x.tolist() for x in np.triu_indices(3))))}
    out = []
    for tail, head in module().BARS:
        dst, src, sign = [], [], []
        for P, R, sg in ((tail, tail, 1.0), (head, head, 1.0), (tail, head, -1.0)):
            for x in range(3):
                for y in range(3):
                    i, j = 3 * P + x, 3 * R + y
                    if i > j or (P == R and x > y):
                        continue
                    dst.append(slot[(i, j)])
                    src.append(iu3[(min(x, y), max(x, y))])
                    sign.append(sg)
        out.append((np.array(dst), np.array(src), np.array(sign)))
    return out



def _weighted(m, ws, wb, Hs, Hb):
    """W m (n, 6) = (ws Hs eps, wb Hb psi), the panel energy and its stretching part."""
    n = len(m)
    ws, wb = np.broadcast_to(ws, (n,)), np.broadcast_to(wb, (n,))
    s = ws[:, None] * (m[:, :4] @ Hs)
    t = wb[:, None] * (np.einsum("nij,nj->ni", Hb, m[:, 4:]) if Hb.ndim == 3 else m[:, 4:] @ Hb)
    Es = 0.5 * np.einsum("ni,ni->n", m[:, :4], s)
    return np.concatenate([s, t], 1), Es + 0.5 * np.einsum("ni,ni->n", m[:, 4:], t), Es


def _measures(Y, inv_lengths, hessians):
    """Generated measures and derivatives of n panels, as C-contiguous (n, ...) arrays (the
    kernels compute component by component; one transposing copy here keeps the batched
    products below on contiguous rows)."""
    mod = module()
    n = len(Y)
    iL = tuple(inv_lengths[:, k] for k in range(4))
    out = mod.panel(Y.reshape(n, 12), iL) if hessians else mod.panel_grad(Y.reshape(n, 12), iL)
    out = [np.ascontiguousarray(a) for a in out]
    return [out[0], out[1].reshape(n, 6, 12)] + out[2:]


def panel(Y, inv_lengths, ws, wb, Hs, Hb, check=True):
    """Energy (n,), stretching part (n,), gradient (n, 12), Hessian upper triangle (n, 78) of n panels.

    Y (n, 4, 3) corners y00, y10, y01, y11; inv_lengths (n, 4) 1 / reference lengths of the bars
    a, b (edges) and p, q (diagonals) of eq:PanelStrain; ws, wb scalars or (n,) (area times
    l^alpha_s, l^alpha_b); Hs (4, 4) symmetric; Hb (2, 2) or (n, 2, 2) symmetric.

    The energy is a quadratic form in the six generated measures m (kernels_symbolic), so
    grad = J^T W m and Hess = J^T W J + sum_k (W m)_k d2m_k with W = diag(ws Hs, wb Hb): the
    dense Gauss-Newton part is one batched matrix product, the rest sums of generated rows."""
    Y = np.asarray(Y, dtype=float)
    if check:
        panel_corners_check(Y)
    inv_lengths, ws, wb, Hs, Hb = _params(inv_lengths, ws, wb, Hs, Hb)
    m, J, h_bar, h_psi = _measures(Y, inv_lengths, True)
    n = len(m)
    Wm, E, Es = _weighted(m, ws, wb, Hs, Hb)
    grad = np.einsum("nk,nki->ni", Wm, J)
    # Gauss-Newton part J^T W J: (J^T W) by 2-D products with the constant Hessians, then one
    # batched (12 x 6) (6 x 12) product per panel
    Jt = J.transpose(0, 2, 1)
    JtW = np.empty((n, 12, 6))
    JtW[..., :4] = np.matmul(Jt[..., :4], Hs) * np.broadcast_to(ws, (n,))[:, None, None]
    JtW[..., 4:] = np.matmul(Jt[..., 4:], Hb) * np.broadcast_to(wb, (n,))[:, None, None]
    hess = np.matmul(JtW, J).reshape(n, 144)[:, _IU12_FLAT]
    hess += np.matmul(Wm[:, None, 4:], h_psi.reshape(n, 2, 78))[:, 0]
    for k, (dst, src, sign) in enumerate(_bar_targets()):
        hess[:, dst] += Wm[:, k, None] * sign * h_bar[:, 6 * k + src]
    return E, Es, grad, hess


def _params(inv_lengths, ws, wb, Hs, Hb):
    return np.asarray(inv_lengths, dtype=float), ws, wb, np.asarray(Hs, dtype=float), np.asarray(Hb, dtype=float)


def panel_grad(Y, inv_lengths, ws, wb, Hs, Hb, check=True):
    """Energy, stretching part and gradient of n panels (arguments as :func:`panel`)."""
    Y = np.asarray(Y, dtype=float)
    if check:
        panel_corners_check(Y)
    inv_lengths, ws, wb, Hs, Hb = _params(inv_lengths, ws, wb, Hs, Hb)
    m, J = _measures(Y, inv_lengths, False)
    Wm, E, Es = _weighted(m, ws, wb, Hs, Hb)
    return E, Es, np.einsum("nk,nki->ni", Wm, J)


def hinge_check(Y):
    """Y (n, 5, 3) = o, e, p, q, s: refuse degenerate hinges and angles near +-pi; returns the angles."""
    o, e, p, q, s = (Y[:, k] for k in range(5))
    nA, nB = _cross(e - o, p - o), _cross(s - q, o - q)
    _check_normals([nA, nB], [(e - o, p - o), (s - q, o - q)], "hinge")
    angle = _angles(e - o, nA, nB)
    _check_angles(angle, "hinge")
    return angle


def hinge(Y, check=True):
    """Angle (n,), gradient (n, 15), Hessian upper triangle (n, 120) of n hinges Y (n, 5, 3)."""
    Y = np.asarray(Y, dtype=float)
    if check:
        hinge_check(Y)
    return module().hinge(Y.reshape(len(Y), 15))


def hinge_grad(Y, check=True):
    """Angle (n,) and gradient (n, 15) of n hinges Y (n, 5, 3)."""
    Y = np.asarray(Y, dtype=float)
    if check:
        hinge_check(Y)
    return module().hinge_grad(Y.reshape(len(Y), 15))


__all__ = ["ANGLE_MARGIN", "DEGENERATE", "hinge", "hinge_check", "hinge_grad", "module", "panel", "panel_corners_check",
           "panel_grad"]
