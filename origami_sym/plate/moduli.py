"""The theta-dependent coefficients of the plate energy and the change of variable theta(phi).

``PlateModuli(design)`` gives, for theta in the mechanism interval, the theta-jets (value, first,
second derivative) of

* KK(theta) (6x6, eq:finalEnergyForm; corrected bending moduli, see docs/paper-errata.md),
* G(theta) = A_eff^T A_eff in Cartesian reference coordinates (eq:firstFund),
* (c_v, c_u) = (v'.v, u'.u), the coefficients of the second A_ori constraint (eq:preFinalFormEnergy).

Values come from the generated module of the design (``generated/<slug>.py``: ``KK``, ``u``,
``v``, ``du``, ``dv``) for the bundled designs (``.source == "generated"``), and from the numeric
mechanism (KK = L^T K L with K_u0, K_v0 of origami_sym.surface.coefficients and L = omega_map of
eq:finalOmegaParam) for any other design (``"numeric"``). The theta-derivatives Newton needs are
those of a Chebyshev interpolant of degree ``DEGREE`` in phi (below) on the trust interval,
differentiated spectrally: in phi the end singularities (KK ~ 1/V^2, V ~ theta+ - theta ~ e^(-2 phi))
become exponential growth, an entire function, so the interpolant converges geometrically where
in theta it would not (poles at a distance margin w from the trust interval). We measured the
alternative, SymPy second derivatives of the graph's KK
printed by the code generator: its generation did not finish in 20 CPU minutes for the Miura,
while the interpolant reproduces KK' and KK'' to the accuracy recorded in
tests/test_plate_moduli.py (against 30-digit finite differences of the generated mpmath twin).

theta(phi) = m + h tanh(phi), m and h the midpoint and half-width of (theta-, theta+), maps R onto
the open interval, so theta never leaves it; the solver refuses states with theta outside the
trust interval [theta- + margin w, theta+ - margin w] (w = theta+ - theta-), where the moduli
blow up (KK ~ 1/V_ijk^2 -> infinity at the ends) and the plate model stops being meaningful.
"""

from __future__ import annotations

import numpy as np

from origami_sym.errors import PlateError

DEGREE = 96
DEFAULT_MARGIN = 1e-2


def _generated_values(module, U0, theta):
    """KK (n, 6, 6), G (n, 2, 2), (c_v, c_u) (n, 2) from a generated module."""
    KK = module.KK(theta)
    u, v, du, dv = module.u(theta), module.v(theta), module.du(theta), module.dv(theta)
    return KK, _metric(U0, u, v), np.stack([np.sum(v * dv, -1), np.sum(u * du, -1)], -1)


def _metric(U0, u, v):
    Uinv = np.linalg.inv(U0)
    gram = np.stack([np.stack([np.sum(u * u, -1), np.sum(u * v, -1)], -1),
                     np.stack([np.sum(u * v, -1), np.sum(v * v, -1)], -1)], -2)
    return np.einsum("ki,nkl,lj->nij", Uinv, gram, Uinv)


def _numeric_values(coeffs, theta):
    """KK (n, 6, 6), G (n, 2, 2), (c_v, c_u) (n, 2) from origami_sym.surface.coefficients (float64)."""
    c = coeffs.evaluate(theta)
    U0 = coeffs.U0
    (a, b), (cc, d) = U0  # U0 = [[u0~_1, v0~_1], [u0~_2, v0~_2]]
    U0t = np.array([a, cc]), np.array([b, d])
    u, v, A = c.u, c.v, c.A
    n = theta.shape[0]
    L = np.zeros((n, 8, 6))

    def bil(q, p):
        return np.array([q[0] * p[0], q[0] * p[1], q[1] * p[0], q[1] * p[1], 0.0, 0.0])

    def grad(p):
        return np.array([0, 0, 0, 0, p[0], p[1]], dtype=float)

    u0, v0 = U0t
    vIIu, uIIu, vIIv, uIIv = bil(v0, u0), bil(u0, u0), bil(v0, v0), bil(u0, v0)
    du0, dv0 = grad(u0), grad(v0)
    G_ = c.Gamma
    for comp in range(3):
        L[:, comp] = ((vIIu[None] * u[:, comp, None] - uIIu[None] * v[:, comp, None]) / A[:, None]
                      + (comp == 2) * (G_[:, 0, 0, None] * du0[None] + G_[:, 0, 1, None] * dv0[None]))
        L[:, 4 + comp] = ((vIIv[None] * u[:, comp, None] - uIIv[None] * v[:, comp, None]) / A[:, None]
                          + (comp == 2) * (G_[:, 1, 0, None] * du0[None] + G_[:, 1, 1, None] * dv0[None]))
    L[:, 3] = du0
    L[:, 7] = dv0
    KK = (np.einsum("nqi,nqr,nrj->nij", L[:, :4], c.K_u0, L[:, :4])
          + np.einsum("nqi,nqr,nrj->nij", L[:, 4:], c.K_v0, L[:, 4:]))
    cpl = np.stack([c.q, c.p], -1)  # (v'.v, u'.u)
    return KK, _metric(U0, u, v), cpl



class PhiInterpolant:
    """A function of phi on ``interval`` = (a, b) by its Chebyshev interpolant of degree ``DEGREE``
    (first-kind points; ``f`` maps an array of phi to values (n,) or (n, m)), with the first and
    second phi-derivatives differentiated spectrally. Used for the moduli and the folding energy."""

    def __init__(self, interval, f):
        a, b = self.interval = interval
        k = np.arange(DEGREE + 1)
        x = np.cos(np.pi * (k + 0.5) / (DEGREE + 1))  # Chebyshev points of the first kind
        coef = np.polynomial.chebyshev.chebfit(x, f(0.5 * (a + b) + 0.5 * (b - a) * x), DEGREE)
        scale = 2.0 / (b - a)
        self.coefficients = (coef, np.polynomial.chebyshev.chebder(coef) * scale,
                             np.polynomial.chebyshev.chebder(coef, 2) * scale ** 2)
        # relative size of the last coefficients: the interpolant's resolution
        self.tail = float(np.max(np.abs(coef[-4:])) / max(np.max(np.abs(coef)), 1e-300))

    def __call__(self, phi, orders=3):
        """[value, d/dphi, d2/dphi2][:orders] at phi (any shape; clipped to the interval)."""
        a, b = self.interval
        x = np.clip((2 * np.asarray(phi, dtype=float) - (a + b)) / (b - a), -1.0, 1.0)
        return [np.polynomial.chebyshev.chebval(x, c) for c in self.coefficients[:orders]]

class PlateModuli:
    """theta-jets of the plate coefficients for ``design`` (see the module docstring)."""

    def __init__(self, design, margin=DEFAULT_MARGIN, source=None):
        from origami_sym.surface.coefficients import Coefficients

        self.design = design
        self.coeffs = Coefficients(design)
        if self.coeffs.interval is None:
            raise PlateError("the design has no mechanism interval; the plate model needs (theta-, theta+)")
        self.interval = self.coeffs.interval
        lo, hi = self.interval
        if not (isinstance(margin, float) and 0 < margin < 0.25):
            raise PlateError(f"theta margin must be a number in (0, 0.25), got {margin!r}")
        self.margin = margin
        w = hi - lo
        self.trust = (lo + margin * w, hi - margin * w)
        self.mid, self.half = 0.5 * (lo + hi), 0.5 * w
        self.U0 = self.coeffs.U0
        if source not in (None, "generated", "numeric"):
            raise PlateError(f"moduli source must be 'generated' or 'numeric', got {source!r}")
        self.module = self.coeffs.generated if source in (None, "generated") else None
        if source == "generated" and self.module is None:
            raise PlateError("no generated module for this design (only the bundled designs have one)")
        self.source = "generated" if self.module is not None else "numeric"
        self._fit()

    # -- the interpolant (in phi) -------------------------------------------------------------
    def _fit(self):
        a, b = (float(x) for x in self.phi_of_theta(np.array(self.trust)))
        self.phi_trust = (a, b)

        def values(phi):
            theta = self.theta_of_phi(phi)[0]
            if self.module is not None:
                KK, G, cpl = _generated_values(self.module, self.U0, theta)
            else:
                KK, G, cpl = _numeric_values(self.coeffs, theta)
            return np.concatenate([KK.reshape(len(theta), -1), G.reshape(len(theta), -1), cpl], axis=1)

        self._interpolant = PhiInterpolant(self.phi_trust, values)
        self.tail = self._interpolant.tail

    def _cheb_eval(self, phi, orders=3):
        return self._interpolant(phi, orders)  # outside the trust interval: clipped here, refused later

    def _split(self, v):
        rest = v.shape[2:]
        n = v.shape[0]
        return (v[:, :36].reshape((n, 6, 6) + rest), v[:, 36:40].reshape((n, 2, 2) + rest),
                v[:, 40:42].reshape((n, 2) + rest))

    # -- public ---------------------------------------------------------------------------------
    def check_theta(self, theta):
        theta = np.asarray(theta, dtype=float)
        lo, hi = self.trust
        if not np.all(np.isfinite(theta)):
            raise PlateError("theta is not finite (the Newton iteration diverged)")
        tmin, tmax = float(theta.min()), float(theta.max())
        if tmin < lo or tmax > hi:
            end, val = ("theta-", tmin) if tmin < lo else ("theta+", tmax)
            bound = self.interval[0] if end == "theta-" else self.interval[1]
            raise PlateError(f"the load drives theta to {val:.6g}, within {self.margin:g} of the interval width "
                             f"of {end} = {bound:.6g} (mechanism interval ({self.interval[0]:.6g}, "
                             f"{self.interval[1]:.6g})): the plate model leaves the mechanism interval; reduce the load")

    def theta_values(self, theta):
        """(KK (6, 6, ...), G (2, 2, ...), cpl (2, ...)) at theta (any shape, inside the interval)."""
        v = np.stack(self._cheb_eval(self.phi_of_theta(theta), 1))
        return tuple(x[0] for x in self._split(v))

    def theta_of_phi(self, phi):
        """theta, dtheta/dphi, d2theta/dphi2."""
        t = np.tanh(phi)
        s = 1.0 - t * t
        return self.mid + self.half * t, self.half * s, -2.0 * self.half * t * s

    def phi_of_theta(self, theta):
        theta = np.asarray(theta, dtype=float)
        r = (theta - self.mid) / self.half
        if np.any(np.abs(r) >= 1):
            raise PlateError("theta outside the mechanism interval")
        return np.arctanh(r)

    def phi_jets(self, phi):
        """C (27, 3, ...): the kernel's coefficient functions of phi (order of
        origami_sym.plate.weak_form.COEFFICIENTS) with their first and second phi-derivatives."""
        from origami_sym.plate.weak_form import KK_PAIRS

        phi = np.asarray(phi, dtype=float)
        KK, G, cpl = self._split(np.stack(self._cheb_eval(phi)))
        funcs = [KK[:, i, j] for i, j in KK_PAIRS] + [G[:, 0, 0], G[:, 0, 1], G[:, 1, 1], cpl[:, 0], cpl[:, 1]]
        out = np.empty((27, 3) + phi.shape)
        for k, f in enumerate(funcs):
            out[k] = f
        t = np.tanh(phi)
        s = 1.0 - t * t
        out[26, 0], out[26, 1], out[26, 2] = self.half * s, -2.0 * self.half * t * s, -2.0 * self.half * s * (1 - 3 * t * t)
        return out
