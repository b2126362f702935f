"""The preset families as parametric straight-line programs (design parameters are inputs).

Each family maps its parameters to the reference creases t1r..t4r exactly as the presets of
:mod:`origami_sym.designs.presets` do, in the *source* frame (before ``to_bravais_frame``):
every quantity emitted is invariant under that rotation (lengths, dot and triple products,
eigenvalues), or is taken in the gauge frame, which the rotation does not change.

The mechanism (Appendix A, eq:getDefCreases) is the direct construction: t3 turns about t4 by
theta, t3d = c3 + cos(theta) a3 + sin(theta) b3; t2d = a t1 + b t3d + c (t1 x t3d) has the
invariants t2d.t1 = g12, t2d.t3d = g23, |t2d| = |t2r|, so with x = t1.t3d, D = |t1 x t3d|^2 =
g11 g33 - x^2: a = (g12 g33 - g23 x)/D, b = (g23 g11 - g12 x)/D, c^2 = (g22 - a g12 - b g23)/D
(the branch: c < 0 where V_123 = -c D > 0, so V_123 keeps its reference sign, eq:MVPreserve).
Delta >= 0 of the gamma equation is c^2 >= 0 (t1, t2d, t3d coplanar when it is 0).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import sympy as sp

from origami_sym.codegen.parametric_program import Program, add, cross, dot, scale, sub

THETA = sp.Symbol("theta", real=True)
PI = sp.pi


@dataclass(frozen=True)
class Family:
    """A preset family: parameter order, reference creases, input checks, interval ends."""

    name: str
    parameters: tuple  # argument order after theta
    description: str
    vectors: Callable  # (program, params dict) -> (t1r..t4r), reference c^2, angle sum, noise of the data in eps
    checks: Callable  # params dict -> [(message, margin expr)]: violated where margin <= 0
    interval: Callable | None  # params dict -> (theta_minus, theta_plus) closed forms, None: the certified solve
    preset_call: str  # how the family's DESIGN text spells a point (for the docs and tests)


def _rot_x(angle, v):
    c, s = sp.cos(angle), sp.sin(angle)
    return (v[0], c * v[1] - s * v[2], s * v[1] + c * v[2])


def _sector_vectors(prog, angles, lengths, fold, branch):
    """from_sector_angles: t4 on +e1, t1 at a41 ccw, t3 at a34 cw then turned about t4 by fold."""
    a12, a23, a34, a41 = angles
    l1, l2, l3, l4 = lengths
    t4 = (l4, sp.Integer(0), sp.Integer(0))
    t1 = prog.vec("t1r", (l1 * sp.cos(a41), l1 * sp.sin(a41), 0))
    t3 = prog.vec("t3r", _rot_x(fold, (l3 * sp.cos(a34), -l3 * sp.sin(a34), 0)))
    g11, g13, g33 = prog.let("r_g11", dot(t1, t1)), prog.let("r_g13", dot(t1, t3)), prog.let("r_g33", dot(t3, t3))
    rhs1, rhs3 = prog.let("r_rhs1", l1 * l2 * sp.cos(a12)), prog.let("r_rhs3", l2 * l3 * sp.cos(a23))
    det = prog.let("r_det", g11 * g33 - g13 ** 2)
    a = prog.let("r_a", (rhs1 * g33 - rhs3 * g13) / det)
    b = prog.let("r_b", (rhs3 * g11 - rhs1 * g13) / det)
    c2 = prog.let("r_c2", (l2 ** 2 - a * rhs1 - b * rhs3) / det)  # |in-plane part|^2 = a rhs1 + b rhs3
    c = prog.let("r_c", -branch * sp.sqrt(c2))
    n = cross(t1, t3)
    t2 = prog.vec("t2r", add(add(scale(a, t1), scale(b, t3)), scale(c, n)))
    # relative float64 noise of t2 in eps (the noise model of the certified interval solve): the
    # rounding of a, b and c^2, amplified by the condition g11 g33/det of det = |t1 x t3|^2 and,
    # for c, by 1/(2 h), h = |c| sqrt(det) the height of t2 over the plane of t1, t3
    cond = g11 * g33 / det
    in_plane = sp.Abs(a) * l1 + sp.Abs(b) * l3
    c2_terms = l2 ** 2 + sp.Abs(a * rhs1) + sp.Abs(b * rhs3)
    noise = prog.let("r_noise", 1 + cond * (in_plane + c2_terms / (2 * sp.sqrt(c2 * det))) / l2)
    return (t1, t2, t3, t4), c2, noise


def _miura_vectors(prog, p):
    alpha = p["alpha"]
    ts, c2, noise = _sector_vectors(prog, (alpha, alpha, PI - alpha, PI - alpha), (p["w"], p["l"], p["w"], p["l"]),
                                    p["fold"], 1)
    return ts, c2, 2 * PI, noise


def _eggbox_vectors(prog, p):
    alpha = p["alpha"]
    ts, c2, noise = _sector_vectors(prog, (alpha,) * 4, (p["w"], p["l"], p["w"], p["l"]), p["fold"], -1)
    return ts, c2, 4 * alpha, noise


def _eggbox_symmetric_vectors(prog, p):
    alpha, l, w = p["alpha"], p["l"], p["w"]
    cp, sp_ = prog.let("r_cos_psi", sp.sqrt(-sp.cos(alpha))), prog.let("r_sin_psi", sp.sqrt(1 + sp.cos(alpha)))
    z = sp.Integer(0)
    ts = ((w * sp_, z, w * cp), (z, l * sp_, -l * cp), (-w * sp_, z, w * cp), (z, -l * sp_, -l * cp))
    ts = tuple(prog.vec(f"t{i + 1}r", t) for i, t in enumerate(ts))
    return ts, sp.Integer(1), 4 * alpha, sp.Integer(1)


def _sector_family_vectors(prog, p):
    angles = tuple(p[k] for k in ("a12", "a23", "a34", "a41"))
    lengths = tuple(p[k] for k in ("l1", "l2", "l3", "l4"))
    ts, c2, noise = _sector_vectors(prog, angles, lengths, p["fold"], p["branch"])
    return ts, c2, sum(angles), noise


def _in_open(x, lo, hi, what):
    message = f"input: {what} must lie in ({lo}, {hi})"
    return [(message, x - sp.sympify(lo)), (message, sp.sympify(hi) - x)]


def _positive(name, x, what="crease length"):
    return [(f"input: {what} {name} must be positive", x)]


def _miura_checks(p):  # in the order miura() and from_sector_angles() check them
    return (_in_open(p["fold"], 0, "pi", "miura fold") + _in_open(p["alpha"], 0, "pi", "sector angle alpha")
            + _positive("w", p["w"]) + _positive("l", p["l"]))


def _eggbox_checks(p):
    return _in_open(p["alpha"], 0, "pi", "sector angle alpha") + _positive("w", p["w"]) + _positive("l", p["l"])


def _eggbox_symmetric_checks(p):
    return (_in_open(p["alpha"], "pi/2", "pi", "the symmetric Eggbox reference needs alpha")
            + _positive("w", p["w"]) + _positive("l", p["l"]))


def _sector_checks(p):
    out = []
    for k in ("a12", "a23", "a34", "a41"):
        out += _in_open(p[k], 0, "pi", f"sector angle {k}")
    for k in ("l1", "l2", "l3", "l4"):
        out += _positive(k, p[k], "crease length")
    out.append(("input: branch must be +1 or -1", 1 - sp.Abs(sp.Abs(p["branch"]) - 1)))
    return out


def _fold_interval(p):
    # t3 sweeps the half-turn about t4 between its two positions in the t4-t1 plane:
    # V_341 = t3d.(t4 x t1) = 0 at theta = -fold and at pi - fold (derived in docs/atlas/README.md,
    # checked exactly against mechanism_interval in tests/test_parametric.py)
    return -p["fold"], PI - p["fold"]


def _eggbox_symmetric_interval(p):
    # fold of the t4 crease in the symmetric state: cos = cot^2(alpha/2) = (1 + c)/(1 - c)
    # (docs/atlas/README.md), as 2 asin(sqrt((1 - cos)/2)) = 2 asin(sqrt(-c/(1 - c))): acos of an
    # argument near 1 (alpha -> pi/2, the edge of validity) would lose half the digits
    c = sp.cos(p["alpha"])
    plus = 2 * sp.asin(sp.sqrt(-c / (1 - c)))
    return plus - PI, plus


FAMILIES = {
    "miura": Family("miura", ("l", "w", "alpha", "fold"),
                    "Miura vertices: sector angles (alpha, alpha, pi - alpha, pi - alpha), lengths (w, l, w, l)",
                    _miura_vectors, _miura_checks, _fold_interval, "miura(l={l}, w={w}, alpha={alpha}, fold={fold})"),
    "eggbox": Family("eggbox", ("l", "w", "alpha", "fold"),
                     "Eggbox vertices folded by fold at t4: all sector angles alpha, lengths (w, l, w, l)",
                     _eggbox_vectors, _eggbox_checks, _fold_interval,
                     "eggbox(l={l}, w={w}, alpha={alpha}, fold={fold})"),
    "eggbox_symmetric": Family("eggbox_symmetric", ("l", "w", "alpha"),
                               "Eggbox vertices in the symmetric reference state (fold omitted)",
                               _eggbox_symmetric_vectors, _eggbox_symmetric_checks, _eggbox_symmetric_interval,
                               "eggbox(l={l}, w={w}, alpha={alpha})"),
    "sector_angles": Family("sector_angles", ("a12", "a23", "a34", "a41", "l1", "l2", "l3", "l4", "fold", "branch"),
                            "vertices from sector angles, crease lengths, the fold of t4 and the branch of t2",
                            _sector_family_vectors, _sector_checks, None,
                            "sector_angles(angles=[{a12}, {a23}, {a34}, {a41}], lengths=[{l1}, {l2}, {l3}, {l4}], "
                            "fold={fold}, branch={branch})"),
}

# name -> (description, paper label); every kernel of a parametric module, in emission order
QUANTITY_DOC = {
    "nu": ("Poisson ratio -(|v|^2/|u|^2)(u.u')/(v.v')", "eq:PoissonsRatioDesign"),
    "norm_u": ("|u(theta)|", "eq:ExamplesBravParam"),
    "norm_v": ("|v(theta)|", "eq:ExamplesBravParam"),
    "u_sq": ("|u(theta)|^2", "Sec. 2.1"),
    "v_sq": ("|v(theta)|^2", "Sec. 2.1"),
    "u_dot_v": ("u.v (= u0.v0)", "Sec. 2.1"),
    "A": ("A(theta) = e3.(u x v) = |u x v|", "eq:GenPDESurf"),
    "V_123": ("V_123(theta)", "eq:MVPreserve"),
    "V_234": ("V_234(theta)", "eq:MVPreserve"),
    "V_341": ("V_341(theta)", "eq:MVPreserve"),
    "V_412": ("V_412(theta)", "eq:MVPreserve"),
    "u_dot_du": ("u'.u = V_341/|t4r|", "SignsLemma"),
    "v_dot_dv": ("v'.v = -V_234 V_412/(|t4r| V_123)", "SignsLemma"),
    "gauss_sign_bend": ("sign of the Gauss curvature of pure bend, sign(-(u'.u)(v'.v))", "eq:signGC"),
    "gauss_sign_twist": ("sign of the Gauss curvature of pure twist (always -1)", "eq:signGC"),
    "b_1": ("bending modulus b_1 (default Hessian, corrected form)", "eq:bendingModuli"),
    "b_2": ("bending modulus b_2", "eq:bendingModuli"),
    "b_3": ("bending modulus b_3", "eq:bendingModuli"),
    "b_4": ("bending modulus b_4", "eq:bendingModuli"),
    "K_u0_eig_min": ("smaller nonzero eigenvalue of K_u0 (K_u0 = b1 P1 + b3 P3 has rank 2)", "eq:stiffnessTensor"),
    "K_u0_eig_max": ("larger eigenvalue of K_u0", "eq:stiffnessTensor"),
    "K_v0_eig_min": ("smaller nonzero eigenvalue of K_v0 (rank 2)", "eq:stiffnessTensor"),
    "K_v0_eig_max": ("larger eigenvalue of K_v0", "eq:stiffnessTensor"),
    "delta": ("c^2 of the t2 construction, >= 0 exactly where the branch exists (sign of Delta)", "eq:gammaPrime"),
}
# theta-free outputs of the reference vertex (validity and moduli)
REFERENCE_DOC = ("ref_V_123", "ref_V_234", "ref_V_341", "ref_V_412", "ref_c2", "ref_scale", "ref_area_sq",
                 "angle_sum")


def _eig2(prog, name, b_i, V_i, b_j, V_j, gram):
    """Nonzero eigenvalues of b_i a_i a_i^T/V_i^2 + b_j a_j a_j^T/V_j^2 from the Gram entries
    (a_i.a_i, a_j.a_j, a_i.a_j): those of its 2x2 Gram matrix."""
    aa_i, aa_j, aa_ij = gram
    G11 = prog.let(f"{name}_G11", b_i * aa_i / V_i ** 2)
    G22 = prog.let(f"{name}_G22", b_j * aa_j / V_j ** 2)
    G12 = prog.let(f"{name}_G12", sp.sqrt(b_i * b_j) * aa_ij / (V_i * V_j))
    mean = prog.let(f"{name}_mean", (G11 + G22) / 2)
    rad = prog.let(f"{name}_rad", sp.sqrt(((G11 - G22) / 2) ** 2 + G12 ** 2))
    return prog.let(f"{name}_eig_min", mean - rad), prog.let(f"{name}_eig_max", mean + rad)


def _cross_sq(a, b):
    n = cross(a, b)
    return dot(n, n)  # |a x b|^2 without the cancellation of |a|^2 |b|^2 - (a.b)^2


def _event_structure(prog, T, g, frame, out):
    """Theta-free closed forms of every candidate interval end (Appendix A; docs/atlas/README.md,
    Interval ends). x = t1.t3d = s_A0 + s_X cos(theta) + s_Y sin(theta) = s_A0 + s_R cos(theta - phi),
    V_341 = |t4| s_R sin(theta - phi). Each other event is a value of x: V_123 = 0 (Delta = 0) at
    x = (g12 g23 +- |t1 x t2||t2 x t3|)/g22; V_412 = 0 where t1 = p t4 + q t2d, so y = t2d.t4 is a
    root of the Gram determinant of (t1, t2d, t4) and x = p g34 + q g23; V_234 = 0 where
    t3d = p t4 + q t2d, y a root of the Gram determinant of (t2d, t3d, t4) and x = p g14 + q g12
    (t2d.t1 = g12, t2d.t3d = g23, t3d.t4 = g34 and the lengths are invariants of the motion)."""
    t1, t2, t3, t4 = T
    a3, b3, c3 = frame
    out["s_X"] = prog.let("s_X", dot(t1, a3))
    out["s_Y"] = prog.let("s_Y", dot(t1, b3))
    out["s_A0"] = prog.let("s_A0", dot(t1, c3))
    out["s_R"] = prog.let("s_R", sp.sqrt(out["s_X"] ** 2 + out["s_Y"] ** 2))
    n12, n23 = prog.let("s_n12", sp.sqrt(_cross_sq(t1, t2))), prog.let("s_n23", sp.sqrt(_cross_sq(t2, t3)))
    n14, n34 = prog.let("s_n14", sp.sqrt(_cross_sq(t1, t4))), prog.let("s_n34", sp.sqrt(_cross_sq(t3, t4)))
    for sign, tag in ((1, "plus"), (-1, "minus")):
        out[f"ev_123_{tag}"] = prog.let(f"ev_123_{tag}", (g[1, 2] * g[2, 3] + sign * n12 * n23) / g[2, 2])
        y = prog.let(f"s_y412_{tag}", (g[1, 2] * g[1, 4] + sign * n12 * n14) / g[1, 1])
        det = prog.let(f"s_det412_{tag}", g[2, 2] * g[4, 4] - y ** 2)
        p, q = (g[1, 4] * g[2, 2] - y * g[1, 2]) / det, (g[1, 2] * g[4, 4] - y * g[1, 4]) / det
        out[f"ev_412_{tag}"] = prog.let(f"ev_412_{tag}", p * g[3, 4] + q * g[2, 3])
        y = prog.let(f"s_y234_{tag}", (g[2, 3] * g[3, 4] + sign * n23 * n34) / g[3, 3])
        det = prog.let(f"s_det234_{tag}", g[2, 2] * g[4, 4] - y ** 2)
        p, q = (g[3, 4] * g[2, 2] - y * g[2, 3]) / det, (g[2, 3] * g[4, 4] - y * g[3, 4]) / det
        out[f"ev_234_{tag}"] = prog.let(f"ev_234_{tag}", p * g[1, 4] + q * g[1, 2])


# the outputs of the stiffness kernel (one pass for K_u0 and K_v0)
STIFFNESS = ("K_u0_eig_min", "K_u0_eig_max", "K_v0_eig_min", "K_v0_eig_max")
# theta-free outputs of the event structure (the certified interval solve of the runtime)
STRUCTURE = ("s_X", "s_Y", "s_A0", "s_R", "ref_scale", "s_noise", "ev_123_plus", "ev_123_minus", "ev_412_plus",
             "ev_412_minus", "ev_234_plus", "ev_234_minus")


def build(family: Family):
    """(program, outputs: name -> symbol) for ``family``."""
    params = {name: sp.Symbol(name, real=True) for name in family.parameters}
    prog = Program(THETA, params.values())
    (t1, t2, t3, t4), ref_c2, angle_sum, noise = family.vectors(prog, params)
    out = {}
    g = {}
    T = (t1, t2, t3, t4)
    for i in range(4):
        for j in range(i, 4):
            g[i + 1, j + 1] = prog.let(f"g{i + 1}{j + 1}", dot(T[i], T[j]))
    refV = {
        "ref_V_123": prog.let("ref_V_123", dot(t1, cross(t2, t3))),
        "ref_V_234": prog.let("ref_V_234", dot(t2, cross(t3, t4))),
        "ref_V_341": prog.let("ref_V_341", dot(t3, cross(t4, t1))),
        "ref_V_412": prog.let("ref_V_412", dot(t4, cross(t1, t2))),
    }
    out.update(refV)
    out["ref_c2"] = prog.let("ref_c2", ref_c2)
    out["ref_scale"] = prog.let("ref_scale", sp.sqrt(sp.Max(g[1, 1], g[2, 2], g[3, 3], g[4, 4])))
    u0, v0 = sub(t1, t3), sub(t2, t4)
    n0 = cross(u0, v0)
    out["ref_area_sq"] = prog.let("ref_area_sq", dot(n0, n0))
    out["angle_sum"] = prog.let("angle_sum", angle_sum)
    area0 = prog.let("area0", sp.sqrt(out["ref_area_sq"]))
    for k, (i, j) in enumerate(((1, 2), (2, 3), (3, 4), (4, 1)), start=1):
        nij = cross(T[i - 1], T[j - 1])
        out[f"b_{k}"] = prog.let(f"b_{k}", sp.sqrt(dot(nij, nij)) * (g[i, i] + g[j, j]) / area0)
    # the mechanism
    n4 = prog.let("n4", sp.sqrt(g[4, 4]))
    a4 = scale(1 / n4, t4)
    c3 = prog.vec("c3", scale(g[3, 4] / g[4, 4], t4))
    a3 = prog.vec("a3", sub(t3, c3))
    b3 = prog.vec("b3", cross(a4, t3))
    cth, sth = prog.let("cos_theta", sp.cos(THETA)), prog.let("sin_theta", sp.sin(THETA))
    t3d = prog.vec("t3d", add(c3, add(scale(cth, a3), scale(sth, b3))))
    x = prog.let("x13", dot(t1, t3d))
    D = prog.let("D", g[1, 1] * g[3, 3] - x ** 2)
    ca = prog.let("ca", (g[1, 2] * g[3, 3] - g[2, 3] * x) / D)
    cb = prog.let("cb", (g[2, 3] * g[1, 1] - g[1, 2] * x) / D)
    c2 = prog.let("c2", (g[2, 2] - ca * g[1, 2] - cb * g[2, 3]) / D)
    out["delta"] = c2
    out["delta_rel"] = prog.let("delta_rel", c2 * D / g[2, 2])  # dimensionless, for the sign checks of the solve
    branch = prog.let("branch_sign", sp.sign(refV["ref_V_123"]))
    cc = prog.let("cc", -branch * sp.sqrt(c2))
    t2d = prog.vec("t2d", add(add(scale(ca, t1), scale(cb, t3d)), scale(cc, cross(t1, t3d))))
    u, v = prog.vec("u", sub(t1, t3d)), prog.vec("v", sub(t2d, t4))
    V123 = out["V_123"] = prog.let("V_123", -cc * D)
    V234 = out["V_234"] = prog.let("V_234", dot(t2d, cross(t3d, t4)))
    V341 = out["V_341"] = prog.let("V_341", dot(t3d, cross(t4, t1)))
    V412 = out["V_412"] = prog.let("V_412", dot(t4, cross(t1, t2d)))
    u_sq, v_sq = out["u_sq"], out["v_sq"] = prog.let("u_sq", dot(u, u)), prog.let("v_sq", dot(v, v))
    out["u_dot_v"] = prog.let("u_dot_v", dot(u, v))
    nuv = prog.vec("nuv", cross(u, v))
    A = out["A"] = prog.let("A", sp.sqrt(dot(nuv, nuv)))
    norm_u = out["norm_u"] = prog.let("norm_u", sp.sqrt(u_sq))
    out["norm_v"] = prog.let("norm_v", sp.sqrt(v_sq))
    out["nu"] = prog.let("nu", (v_sq / u_sq) * (V341 * V123) / (V234 * V412))
    udu = out["u_dot_du"] = prog.let("u_dot_du", V341 / n4)
    vdv = out["v_dot_dv"] = prog.let("v_dot_dv", -V234 * V412 / (n4 * V123))
    out["gauss_sign_bend"] = prog.let("gauss_sign_bend", sp.sign(-udu * vdv))
    out["gauss_sign_twist"] = prog.let("gauss_sign_twist", -1 + 0 * THETA)
    # K_u0 = b1 P1 + b3 P3, K_v0 = b2 P2 + b4 P4 (eq:stiffnessTensor), P_k = a_k a_k^T/V_k^2 with the
    # 4-vectors a_k = (t_i x t_j, s.d(t)) in gauge-frame components (u along e1, u x v along e3).
    # Their nonzero eigenvalues depend only on the Gram matrix of a_i, a_j, which is rotation
    # invariant: the 3-vector parts from invariants of the motion (|t_i x t_j|^2 of adjacent
    # creases, (t2 x t3).(t1 x t4) = g12 g34 - x y, (t3 x t4).(t2 x t1) = g23 g14 - x y with
    # x = t1.t3d, y = t2d.t4), the 4th parts as s.t' + omega.(s x t) (the derivative of gauge
    # components, omega the frame's angular velocity: omega.e1 = -e2.n'/|n|, omega.e2 = -e3.u'/|u|,
    # omega.e3 = e2.u'/|u|, n = u x v), with t1' = t4' = 0: no derivative of the frame itself
    e1 = prog.vec("e1", scale(1 / norm_u, u))
    e3 = prog.vec("e3", scale(1 / A, nuv))
    e2 = prog.vec("e2", cross(e3, e1))
    dt2 = tuple(prog.d(c) for c in t2d)
    dt3 = tuple(prog.d(c) for c in t3d)
    du = scale(-1, dt3)
    dn = add(cross(du, v), cross(u, dt2))
    w1, w2, w3 = (prog.let("omega_1", -dot(e2, dn) / A), prog.let("omega_2", -dot(e3, du) / norm_u),
                  prog.let("omega_3", dot(e2, du) / norm_u))
    omega = prog.vec("omega", add(add(scale(w1, e1), scale(w2, e2)), scale(w3, e3)))
    fourth = {
        1: prog.let("a1_3", dot(t3d, dt2) + dot(omega, cross(t3d, t2d))),
        3: prog.let("a3_3", -dot(omega, cross(t1, t4))),
        2: prog.let("a2_3", dot(omega, cross(t4, t3d))),
        4: prog.let("a4_3", -dot(omega, cross(t2d, t1))),
    }
    y = prog.let("y24", dot(t2d, t4))
    cross_sq = {k: prog.let(f"s_n{i}{j}_sq", _cross_sq(T[i - 1], T[j - 1]))
                for k, (i, j) in {1: (2, 3), 2: (3, 4), 3: (1, 4), 4: (1, 2)}.items()}
    Vk = {1: V123, 2: V234, 3: V341, 4: V412}
    for name, (i, j), mixed in (("K_u0", (1, 3), g[1, 2] * g[3, 4] - x * y), ("K_v0", (2, 4), g[2, 3] * g[1, 4] - x * y)):
        gram = (cross_sq[i] + fourth[i] ** 2, cross_sq[j] + fourth[j] ** 2, mixed + fourth[i] * fourth[j])
        lo, hi = _eig2(prog, name, out[f"b_{i}"], Vk[i], out[f"b_{j}"], Vk[j], gram)
        out[f"{name}_eig_min"], out[f"{name}_eig_max"] = lo, hi
    out["s_noise"] = noise
    _event_structure(prog, T, g, (a3, b3, c3), out)
    if family.interval is not None:
        lo, hi = family.interval(params)
        out["theta_minus"] = prog.let("theta_minus", lo)
        out["theta_plus"] = prog.let("theta_plus", hi)
    return prog, params, out
