"""The pointwise plate energy density, its gradient and Hessian in the local jet: SymPy, then code.

This is the derivation of the weak form and of its linearization (the Newton tangent) of the
relaxed plate energy (``docs/plate/model.md``). At a point of the reference domain the density
depends on the jet

    J = (F, H, phi, grad phi),  F = grad y_eff (3x2, F[i, a] = d_a y_i),
                                H[i] = (d_11 y_i, d_12 y_i, d_22 y_i),

18 numbers, with theta = theta(phi) the change of variable that keeps theta inside the mechanism
interval (:mod:`origami_sym.plate.moduli`). With n = (F e1 x F e2)/|F e1 x F e2| the second
fundamental form is II_ab = n . d_ab y (eq:theFunds: -d_a y . d_b n = n . d_ab y because
n . d_b y = 0), and

    W_plate    = z . KK(theta) z,  z = (II11, II12, II21, II22, theta' phi_1, theta' phi_2)
                                                                        (eq:finalEnergyForm)
    W_metric   = (1/delta_m) |F^T F - G(theta)|^2_F,   G = A_eff^T A_eff  (eq:firstFund)
    W_coupling = (1/delta_c) [c_v (u0~.II u0~) + c_u (v0~.II v0~)]^2,
                 (c_v, c_u) = (v'.v, u'.u)                           (eq:preFinalFormEnergy)

``regularization="simple"`` replaces W_plate by eta (|d^2 y|^2 + |grad theta|^2) (the simplified
regularization of the anchor, Xu, Marazzato & Plucinsky 2025, in the form we state in
``docs/plate/model.md``).

The theta-dependence enters only through coefficient functions of phi - the 21 entries of the
symmetric KK, G11, G12, G22, c_v, c_u and theta'(phi) - whose value, first and second phi-derivatives
are inputs of the kernel (chain rule through theta(phi): :func:`origami_sym.plate.moduli.phi_jets`).
So the kernel is design independent: one generated module, ``generated/plate_weak_form.py``.
"""

from __future__ import annotations

import hashlib

import sympy as sp

KERNEL_VERSION = "1.1"
FILENAME = "plate_weak_form.py"
N_JET = 18
# coefficient functions of phi, in the kernel's input order
KK_PAIRS = [(i, j) for i in range(6) for j in range(i, 6)]
COEFFICIENTS = [f"KK{i}{j}" for i, j in KK_PAIRS] + ["G11", "G12", "G22", "c_v", "c_u", "dtheta_dphi"]
JET_NAMES = ([f"F{i}{a}" for i in range(3) for a in (1, 2)] + [f"H{i}_{ab}" for i in range(3) for ab in ("11", "12", "22")]
             + ["phi", "phi_1", "phi_2"])
REGULARIZATIONS = ("plate", "simple")


def _symbols():
    J = sp.symbols(JET_NAMES, real=True)
    phi = J[15]
    funcs = {name: sp.Function(name)(phi) for name in COEFFICIENTS}
    lattice = sp.symbols("u0_1 u0_2 v0_1 v0_2", real=True)
    wm, wc, eta = sp.symbols("w_metric w_coupling eta", positive=True)
    return J, funcs, lattice, (wm, wc, eta)


def _parts(regularization, F, H, II, grad_theta, coeff, lattice, weights):
    """[W_plate, W_metric, W_coupling] (module docstring) from F, the H_i, II, grad theta and the
    coefficients ``coeff[name]`` - functions of phi or their symbols, whichever the caller derives with."""
    a1, a2, b1, b2 = lattice
    wm, wc, eta = weights
    if regularization == "plate":
        z = [II[0, 0], II[0, 1], II[1, 0], II[1, 1], *grad_theta]
        W_plate = sum(z[i] * coeff[f"KK{min(i, j)}{max(i, j)}"] * z[j] for i in range(6) for j in range(6))
    else:
        W_plate = eta * (sum(H[i][a, b] ** 2 for i in range(3) for a in range(2) for b in range(2))
                         + grad_theta[0] ** 2 + grad_theta[1] ** 2)
    G = sp.Matrix([[coeff["G11"], coeff["G12"]], [coeff["G12"], coeff["G22"]]])
    E = F.T * F - G
    W_metric = wm * sum(E[a, b] ** 2 for a in range(2) for b in range(2))
    u0, v0 = sp.Matrix([a1, a2]), sp.Matrix([b1, b2])
    coupling = coeff["c_v"] * (u0.T * II * u0)[0] + coeff["c_u"] * (v0.T * II * v0)[0]
    return [W_plate, W_metric, wc * coupling ** 2]


def density(regularization="plate"):
    """(J, funcs, lattice, weights, [W_plate, W_metric, W_coupling]) as SymPy expressions."""
    if regularization not in REGULARIZATIONS:
        raise ValueError(f"regularization must be one of {', '.join(REGULARIZATIONS)}, got {regularization!r}")
    J, f, (a1, a2, b1, b2), (wm, wc, eta) = _symbols()
    F = sp.Matrix(3, 2, J[:6])
    H = [sp.Matrix([[J[6 + 3 * i], J[7 + 3 * i]], [J[7 + 3 * i], J[8 + 3 * i]]]) for i in range(3)]
    p1, p2 = J[16], J[17]
    N = F[:, 0].cross(F[:, 1])
    n = N / sp.sqrt(N.dot(N))
    II = sp.Matrix(2, 2, lambda a, b: sum(n[i] * H[i][a, b] for i in range(3)))
    parts = _parts(regularization, F, H, II, [f["dtheta_dphi"] * p1, f["dtheta_dphi"] * p2], f,
                   (a1, a2, b1, b2), (wm, wc, eta))
    return J, f, (a1, a2, b1, b2), (wm, wc, eta), parts


def _replace_functions(exprs, J, f):
    """c(phi), c'(phi), c''(phi) -> symbols C_<k>_<order> (derivatives replaced first, so the
    c(phi) inside a Derivative is never replaced on its own)."""
    phi = J[15]
    Csym = {(k, o): sp.Symbol(f"C_{k}_{o}", real=True) for k in range(len(COEFFICIENTS)) for o in range(3)}
    steps = [{sp.Derivative(f[name], (phi, o)): Csym[(k, o)] for k, name in enumerate(COEFFICIENTS)}
             for o in (2, 1)]
    steps.append({f[name]: Csym[(k, 0)] for k, name in enumerate(COEFFICIENTS)})
    out = []
    for e in exprs:
        for table in steps:
            e = e.xreplace(table)
        if e.has(sp.Derivative) or any(e.has(f[name]) for name in COEFFICIENTS):
            raise RuntimeError("a coefficient function survived the replacement")
        out.append(e)
    return out, Csym


def _intermediate_density(regularization):
    """The density of :func:`density` over a chain of intermediate symbols, with their partials.

    Differentiating :func:`density` directly makes SymPy expand n = N/|N| into every entry of the
    Hessian (about 40 s of CPU for both regularizations). Here the density is written in
    intermediates - N = F e1 x F e2, r = |N|^-1, II_ab = r N.H_ab and the coefficient values
    C_k_0 - each with its partial derivatives in its direct arguments (dr/dN = -r^3 N keeps r a
    symbol; d C_k_o / d phi = C_k_(o+1) is the chain rule through theta(phi)), and
    :func:`_total_derivative` applies the chain rule over that table.
    """
    J = sp.symbols(JET_NAMES, real=True)
    phi, p1, p2 = J[15], J[16], J[17]
    Csym = {(k, o): sp.Symbol(f"C_{k}_{o}", real=True) for k in range(len(COEFFICIENTS)) for o in range(3)}
    c = {name: Csym[(k, 0)] for k, name in enumerate(COEFFICIENTS)}
    lattice = sp.symbols("u0_1 u0_2 v0_1 v0_2", real=True)
    a1, a2, b1, b2 = lattice
    wm, wc, eta = sp.symbols("w_metric w_coupling eta", positive=True)
    F = sp.Matrix(3, 2, J[:6])
    H = [sp.Matrix([[J[6 + 3 * i], J[7 + 3 * i]], [J[7 + 3 * i], J[8 + 3 * i]]]) for i in range(3)]
    N_expr = F[:, 0].cross(F[:, 1])
    N = sp.symbols("N_0 N_1 N_2", real=True)
    r = sp.Symbol("r_N", positive=True)
    II_names = {(0, 0): "II_11", (0, 1): "II_12", (1, 1): "II_22"}
    II_sym = {ab: sp.Symbol(name, real=True) for ab, name in II_names.items()}
    II = sp.Matrix(2, 2, lambda a, b: II_sym[(min(a, b), max(a, b))])
    # partials of each intermediate in its direct arguments, and its defining expression
    partials, definitions = {}, []
    for m in range(3):
        partials[N[m]] = {x: sp.diff(N_expr[m], x) for x in J[:6] if sp.diff(N_expr[m], x) != 0}
        definitions.append((N[m], N_expr[m]))
    partials[r] = {N[m]: -r ** 3 * N[m] for m in range(3)}
    definitions.append((r, 1 / sp.sqrt(sum(x ** 2 for x in N))))
    for (a, b), s in II_sym.items():
        NH = sum(N[i] * H[i][a, b] for i in range(3))
        partials[s] = {r: NH, **{N[i]: r * H[i][a, b] for i in range(3)},
                       **{H[i][a, b]: r * N[i] for i in range(3)}}
        definitions.append((s, r * NH))
    for (k, o), s in Csym.items():
        if o < 2:
            partials[s] = {phi: Csym[(k, o + 1)]}
    parts = _parts(regularization, F, H, II, [c["dtheta_dphi"] * p1, c["dtheta_dphi"] * p2], c, lattice, (wm, wc, eta))
    return J, Csym, lattice, (wm, wc, eta), parts, partials, definitions


def _total_derivative(expr, x, partials, memo):
    """d expr / d x with every intermediate symbol of ``partials`` differentiated by the chain rule."""
    def total(s):
        if s == x:
            return sp.Integer(1)
        if s not in partials:
            return sp.Integer(0)
        if (s, x) not in memo:
            memo[(s, x)] = sp.Add(*[d * total(arg) for arg, d in partials[s].items()])
        return memo[(s, x)]

    terms = []
    for s in sorted(expr.free_symbols, key=sp.default_sort_key):
        ds = total(s)
        if ds != 0:
            terms.append(sp.diff(expr, s) * ds)
    return sp.Add(*terms)


def derive(regularization="plate"):
    """The flat list of output expressions [W_plate, W_metric, W_coupling, grad (18), Hessian upper
    triangle (171, row-major)] in the symbols of the kernel inputs and of the intermediates, whose
    definitions (in evaluation order) come with them: (J, Csym, lattice, weights, definitions, exprs).
    ``tests/test_plate.py`` checks these against the direct derivation from :func:`density`."""
    J, Csym, lattice, weights, parts, partials, definitions = _intermediate_density(regularization)
    memo = {}
    W = sum(parts)
    grad = [_total_derivative(W, x, partials, memo) for x in J]
    hess = [_total_derivative(grad[i], J[j], partials, memo) for i in range(N_JET) for j in range(i, N_JET)]
    return J, Csym, lattice, weights, definitions, parts + grad + hess


def _source(regularizations=REGULARIZATIONS):
    from sympy.printing.pycode import pycode

    body = []
    for reg in regularizations:
        J, Csym, lattice, (wm, wc, eta), definitions, exprs = derive(reg)
        reps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("t"), optimizations=None, order="canonical")
        lines = [f"def _kernel_{reg}(J, C, lattice, w_metric, w_coupling, eta):",
                 f'    """Outputs of the {reg!r} density: see the module docstring."""']
        lines += [f"    {s} = J[{k}]" for k, s in enumerate(JET_NAMES)]
        lines += [f"    {Csym[(k, o)]} = C[{k}, {o}]" for k in range(len(COEFFICIENTS)) for o in range(3)]
        lines += [f"    {s} = lattice[{k}]" for k, s in enumerate(lattice)]
        lines += [f"    {sym} = {pycode(e, fully_qualified_modules=True).replace('math.', '_np.')}" for sym, e in definitions]
        for sym, e in reps:
            lines.append(f"    {sym} = {pycode(e, fully_qualified_modules=True).replace('math.', '_np.')}")
        outs = [pycode(e, fully_qualified_modules=True).replace("math.", "_np.") for e in reduced]
        lines.append("    return [")
        lines += [f"        {o}," for o in outs]
        lines.append("    ]")
        body.append("\n".join(lines))
    return body


def input_hash(regularizations=REGULARIZATIONS) -> str:
    payload = "|".join([KERNEL_VERSION, sp.__version__, ",".join(regularizations), ",".join(JET_NAMES),
                        ",".join(COEFFICIENTS), open(__file__, encoding="utf-8").read()])
    return hashlib.sha256(payload.encode()).hexdigest()


TEMPLATE = '''\
# Generated by origami_sym.plate.weak_form -- DO NOT EDIT. Regenerate: origami-sym generate
# kernel: plate_weak_form
# kernel-version: {version}
# sympy-version: {sympy}
# input-hash: sha256:{ihash}
"""Pointwise density of the relaxed effective plate energy, its gradient and Hessian in the jet.

Derived with SymPy in origami_sym/plate/weak_form.py (docs/plate/model.md). Inputs (NumPy arrays,
trailing axes = quadrature points): J (18, ...) the jet {jet}; C (27, 3, ...) the coefficient
functions {coeffs} with their first and second phi-derivatives; lattice (u0~_1, u0~_2, v0~_1, v0~_2);
the weights 1/delta_m, 1/delta_c and eta (simple regularization). ``evaluate(reg, ...)`` returns
(parts (3, ...) = W_plate, W_metric, W_coupling; grad (18, ...); hess (18, 18, ...)).
"""

import numpy as _np

N_JET = 18
COEFFICIENTS = {coeff_list!r}
JET_NAMES = {jet_list!r}


{kernels}


_KERNELS = {{{table}}}


def evaluate(regularization, J, C, lattice, w_metric, w_coupling, eta=0.0):
    out = _KERNELS[regularization](J, C, lattice, w_metric, w_coupling, eta)
    shape = _np.shape(J[0])
    full = [_np.broadcast_to(_np.asarray(o, dtype=float), shape) for o in out]
    parts = _np.stack(full[:3])
    grad = _np.stack(full[3:3 + N_JET])
    hess = _np.empty((N_JET, N_JET) + shape)
    k = 3 + N_JET
    for i in range(N_JET):
        for j in range(i, N_JET):
            hess[i, j] = full[k]
            hess[j, i] = full[k]
            k += 1
    return parts, grad, hess
'''


def generate_source() -> str:
    kernels = _source()
    return TEMPLATE.format(version=KERNEL_VERSION, sympy=sp.__version__, ihash=input_hash(),
                           jet=" ".join(JET_NAMES), coeffs=" ".join(COEFFICIENTS), coeff_list=COEFFICIENTS,
                           jet_list=JET_NAMES, kernels="\n\n\n".join(kernels),
                           table=", ".join(f"{r!r}: _kernel_{r}" for r in REGULARIZATIONS))
