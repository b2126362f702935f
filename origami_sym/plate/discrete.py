"""The finite element discretization: Argyris C1 elements for y_eff, P3 Lagrange for phi (scikit-fem).

Why Argyris: the plate energy needs second derivatives of y_eff (II) and is nonlinear in them;
a conforming C1 element makes the discrete energy the exact energy of a C1 field (no interior
penalty parameter, no consistency terms to linearize, the only penalties are the physical 1/delta
ones), and the element is of high order (P5), so a coarse mesh suffices. Its cost, 21 local
dofs per component, is irrelevant at the mesh sizes the plate needs. theta (through phi) only
enters with first derivatives: P3 Lagrange (H1-conforming) on the same mesh and quadrature.

Unknown vector U = [y_1 dofs, y_2 dofs, y_3 dofs, phi dofs]. The residual and the tangent are
assembled by scikit-fem's LinearForm / BilinearForm from the pointwise gradient and Hessian of
the density (generated kernel ``generated/plate_weak_form.py``, derived in
:mod:`origami_sym.plate.weak_form`).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sps

from origami_sym.errors import PlateError

INTORDER = 10  # exact for the degree-10 products of two P5 second-derivative terms on affine triangles

# local operators: y basis (Argyris) -> jet slots (F_i1, F_i2, H_i11, H_i12, H_i22); phi basis (P3) -> (phi, phi_1, phi_2)
Y_OPS = ("g0", "g1", "h00", "h01", "h11")
P_OPS = ("v", "g0", "g1")


def y_slots(i):
    return (2 * i, 2 * i + 1, 6 + 3 * i, 7 + 3 * i, 8 + 3 * i)


P_SLOTS = (15, 16, 17)


def _op(field, name):
    if name == "v":
        return np.asarray(field)  # the field is its value (skfem >= 8); .value is deprecated
    if name == "g0":
        return field.grad[0]
    if name == "g1":
        return field.grad[1]
    if name == "h00":
        return field.hess[0, 0]
    if name == "h01":
        return field.hess[0, 1]
    return field.hess[1, 1]


def load_kernel():
    from origami_sym.codegen import load

    try:
        return load("plate_weak_form")
    except FileNotFoundError as exc:
        raise PlateError("generated/plate_weak_form.py is missing: run `origami-sym generate`") from exc


class Discretization:
    """Bases, jets, energy, residual and tangent on one mesh (see the module docstring)."""

    def __init__(self, pmesh):
        import skfem

        self.pmesh = pmesh
        m = pmesh.mesh
        self.by = skfem.Basis(m, skfem.ElementTriArgyris(), intorder=INTORDER)
        self.bp = skfem.Basis(m, skfem.ElementTriP3(), quadrature=self.by.quadrature)
        self.ny, self.np_ = self.by.N, self.bp.N
        self.N = 3 * self.ny + self.np_
        self.dx = self.by.dx  # (elements, quadrature points)
        self.kernel = load_kernel()
        self._skfem = skfem

    # -- layout ---------------------------------------------------------------------------------
    def y_block(self, i):
        return slice(i * self.ny, (i + 1) * self.ny)

    @property
    def p_block(self):
        return slice(3 * self.ny, self.N)

    # -- pointwise fields -------------------------------------------------------------------------
    def fields(self, U):
        ys = [self.by.interpolate(U[self.y_block(i)]) for i in range(3)]
        ph = self.bp.interpolate(U[self.p_block])
        return ys, ph

    def jet(self, U):
        ys, ph = self.fields(U)
        J = np.empty((18,) + self.dx.shape)
        for i, f in enumerate(ys):
            for slot, name in zip(y_slots(i), Y_OPS):
                J[slot] = _op(f, name)
        for slot, name in zip(P_SLOTS, P_OPS):
            J[slot] = _op(ph, name)
        return J, ys, ph

    def quadrature_points(self):
        return self.by.mapping.F(self.by.X)  # (2, elements, points)

    # -- energy and derivatives -------------------------------------------------------------------
    def evaluate(self, U, model, need=2):
        """(energy parts dict, residual vector or None, tangent CSR or None)."""
        J, ys, ph = self.jet(U)
        C = model.moduli.phi_jets(J[15])
        parts, g, H = self.kernel.evaluate(model.regularization, J, C, model.lattice, model.w_metric,
                                           model.w_coupling, model.eta)
        ints = [float(np.sum(p * self.dx)) for p in parts]
        work = 0.0
        if model.body_force is not None:
            f = model.body_force
            work = float(sum(np.sum(f[i] * np.asarray(ys[i]) * self.dx) for i in range(3)))
        if model.jet_load is not None:  # a load on the whole jet: - int g* . J (manufactured solutions)
            work += float(np.sum(np.einsum("a...,a...->...", model.jet_load, J) * self.dx))
            g = g - model.jet_load
        energy = {"plate": ints[0], "penalty_metric": ints[1], "penalty_coupling": ints[2], "loads": -work,
                  "fold": 0.0, "total": ints[0] + ints[1] + ints[2] - work}
        if model.fold_scale > 0:  # S int W_fold(theta(phi)) dA: a density of phi alone (slot 15 of the jet)
            W, W1, W2 = model.fold.phi_jets(J[15])
            S = model.fold_scale
            energy["fold"] = S * float(np.sum(W * self.dx))
            energy["total"] += energy["fold"]
            g[15] = g[15] + S * W1
            H[15, 15] = H[15, 15] + S * W2
        if need == 0:
            return energy, None, None, J
        r = self._residual(g, model)
        K = self._tangent(H) if need >= 2 else None
        return energy, r, K, J

    def _residual(self, g, model):
        r = np.empty(self.N)
        force = model.body_force
        for i in range(3):
            coef = g[list(y_slots(i))]
            f = None if force is None else force[i] + 0 * self.dx  # work of loads: - int f . y
            r[self.y_block(i)] = _linear(Y_OPS, coef, f).assemble(self.by)
        r[self.p_block] = _linear(P_OPS, g[list(P_SLOTS)], None).assemble(self.bp)
        return r

    def _tangent(self, H):
        blocks = [[None] * 4 for _ in range(4)]
        spaces = [(self.by, Y_OPS, y_slots(i)) for i in range(3)] + [(self.bp, P_OPS, P_SLOTS)]
        for I, (bv, vops, vslots) in enumerate(spaces):
            for Jn, (bu, uops, uslots) in enumerate(spaces):
                if Jn < I:
                    blocks[I][Jn] = blocks[Jn][I].T
                    continue
                Hb = H[np.ix_(vslots, uslots)]
                blocks[I][Jn] = _bilinear(vops, uops, Hb).assemble(bu, bv)
        return sps.bmat(blocks, format="csr")


# The pointwise coefficients reach the forms by closure, as plain arrays (skfem would wrap keyword
# fields into DiscreteFields, whose arithmetic costs more than the products themselves).
def _ops(field, names):
    return np.stack([_op(field, n) for n in names])


def _linear(ops, coef, force):
    import skfem

    @skfem.LinearForm
    def lin(v, w):
        out = np.einsum("a...,a...->...", coef, _ops(v, ops))
        return out - force * np.asarray(v) if force is not None else out

    return lin


def _bilinear(vops, uops, Hb):
    import skfem

    @skfem.BilinearForm
    def bil(u, v, w):
        return np.einsum("a...,ab...,b...->...", _ops(v, vops), Hb, _ops(u, uops), optimize=False)

    return bil
