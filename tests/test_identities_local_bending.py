"""Local bending kinematics (Sec. 3.2), bending angles and moduli (Sec. 4.3 Steps 3-8), energy identities.

Every registered identity of origami_sym.identities.sec3_local_bending / .sec4_moduli / .energy is proved in both tiers
(design identities for the paper's Miura, Eggbox and the generic design; structural ones once, they
do not depend on the design), every perturbed identity is reported false by every tier, and every
erratum's printed form is false while the corrected form is proved. The numeric tests build a bent
cell exactly as eq:cellwise1-3 prescribes (rotation R_eff, infinitesimal rotation omega, mechanism
increment xi) at 60 digits and extract the first-order angles and the l^2 energy coefficient by
Richardson extrapolation: an algorithm independent of the symbolic expansions. The derivation notebook
derivations/section3_local_bending.py is executed by tests/test_derivations.py.
"""

from dataclasses import replace
from pathlib import Path

import mpmath
import pytest
import sympy as sp

from origami_sym.algebra.evaluate import TowerPoint
from origami_sym.identities import energy as EN
from origami_sym.identities import sec3_local_bending as LB
from origami_sym.identities import sec4_moduli as M4
from origami_sym.identities import verify
from origami_sym.identities.registry import Identity
from origami_sym.identities.runner import perturbed, selected
from origami_sym.kinematics.interval import mechanism_interval
from origami_sym.tensors import DerivationGraph, bending
from origami_sym.testing import cells as CELLS

ROOT = Path(__file__).resolve().parents[1]
MINE = [i for i in selected() if i.build.__module__ in (LB.__name__, M4.__name__, EN.__name__)]
DESIGN = [i for i in MINE if i.kind == "design"]
STRUCTURAL = [i for i in MINE if i.kind == "structural"]

EXPECTED_KEYS = {
    "lemma3.1-compat", "lemma3.1-taylor", "prop3.3-expansion", "prop3.3-kappas", "prop3.3-B-node",
    "prop3.3-micon1-necessity", "prop3.3-equivalence", "remark3.4-genparam", "step4-bijpm", "step4-lagrange",
    "step3-cofactor", "step8-bending-moduli", "step8-moduli-node", "energy-kappa-quadratic", "stiffness-kernel",
    "energy-definite-on-micon1",
} | {f"step5-psi-P{k}" for k in range(1, 5)} | {f"step3-ugly-P{k}" for k in range(1, 5)}


def _printed(ident):
    return replace(ident, key=ident.key + "~printed", build=ident.printed)


def _run(design, idents):
    with_printed = [_printed(i) for i in idents if i.printed is not None]
    results = verify(design, tier="all", identities=idents + [perturbed(i) for i in idents] + with_printed)
    out = {}
    for r in results:
        out.setdefault(r.key, {})[r.tier] = r
    return out


@pytest.fixture(scope="module")
def structural_results():
    return _run(None, STRUCTURAL)


@pytest.fixture(scope="module")
def design_results(any_design):
    return _run(any_design, DESIGN)


def test_registered_keys():
    assert {i.key for i in MINE} == EXPECTED_KEYS
    for i in MINE:
        assert i.label and i.statement and i.method


def _check(results, idents):
    for ident in idents:
        for tier in ("exact", "sampled"):
            r = results[ident.key][tier]
            assert r.status == "proved", (ident.key, tier, r.detail)
            p = results[ident.key + "~perturbed"][tier]
            assert p.status == "false", (ident.key + "~perturbed", tier, p.detail)
            if ident.printed is not None:
                q = results[ident.key + "~printed"][tier]
                assert q.status == "false", (ident.key + " printed form", tier, q.detail)


def test_structural_identities(structural_results):
    _check(structural_results, STRUCTURAL)


@pytest.mark.slow
def test_design_identities(design_results):
    _check(design_results, DESIGN)


def test_errata_are_recorded():
    text = (ROOT / "docs" / "paper-errata.md").read_text()
    labels = {i.erratum for i in MINE if i.erratum}
    assert labels == {"eq:neighborBendFinal", "eq:bijpm", "eq:psiResult1", "eq:ugly", "eq:bendingModuli"}
    for label in labels:
        assert f"`{label}`" in text, label
    assert "test_identities_local_bending" in text


@pytest.mark.parametrize("name", ["miura", "generic"])
def test_moduli_node_with_coupled_hessians(name, paper_miura, generic):
    """step8-moduli-node with non-diagonal Hessians (H12 != 0 adjoins sqrt(b_a^2 b_b^2)): corrected proved,
    printed false, both tiers."""
    design = {"miura": paper_miura, "generic": generic}[name]
    hess = [(2, sp.Rational(1, 2), 1), (1, sp.Rational(-1, 3), 3), (sp.Rational(3, 2), sp.Rational(1, 4), 1),
            (1, sp.Rational(2, 3), 2)]
    ok = verify(design, tier="all", keys=["step8-moduli-node"], hessians=hess)
    assert [r.status for r in ok] == ["proved", "proved"], [r.detail for r in ok]
    bad = verify(design, tier="all", keys=["step8-moduli-node"], hessians=hess, use_printed=True)
    assert [r.status for r in bad] == ["false", "false"]


def test_kappa_denominators_printed_convention():
    """eq:theKappas1 as printed (V_314, V_421) is right; the 'natural' cyclic V_341, V_412 is not."""
    alt = Identity("kappas-V341", "eq:theKappas1", "", "structural", lambda: LB.kappa_residuals("V341"), "")
    res = {r.tier: r.status for r in verify(None, tier="all", identities=[alt])}
    assert res == {"exact": "false", "sampled": "false"}


# ----------------------------------------------------------------------------------------------
# numeric tier: the full cell of eq:cellwise1-3
# ----------------------------------------------------------------------------------------------
KAPPA = ("0.7", "-0.4", "1.3", "0.9")
OMEGA = ("0.4", "1.1", "-0.6")
XI = "0.8"
HESS = [(2, sp.Rational(1, 2), 1), (1, sp.Rational(-1, 3), 3), (sp.Rational(3, 2), sp.Rational(1, 4), 1),
        (1, sp.Rational(2, 3), 2)]
CUBIC = [(3, -2), (1, 5), (-4, 1), (2, 2)]


@pytest.fixture(autouse=True)
def _sixty_digits(request):
    if request.function.__name__.endswith("_numeric"):
        with mpmath.workdps(60):
            yield
    else:
        yield


def _mpl(xs):
    return [mpmath.mpf(x) for x in xs]


def _cayley(a, b, c):
    W = mpmath.matrix([[0, -c, b], [c, 0, -a], [-b, a, 0]])
    R = (mpmath.eye(3) - W) ** -1 * (mpmath.eye(3) + W)
    return [[R[i, j] for j in range(3)] for i in range(3)]


def _r_eff():
    return _cayley(mpmath.mpf("0.3"), mpmath.mpf("-0.2"), mpmath.mpf("0.5"))


def _theta(design, frac=0.7):
    iv = mechanism_interval(design)
    return mpmath.mpf(iv.theta_minus) * (1 - frac) + mpmath.mpf(iv.theta_plus) * frac


def _angles_fn(mech, theta, kappa):
    cache = {}
    R_eff = _r_eff()

    def angles(l):
        if l not in cache:
            cache[l] = CELLS.numeric_angles(CELLS.numeric_cell(mech, theta, l, kappa, R_eff, _mpl(OMEGA), mpmath.mpf(XI)))
        return cache[l]

    return angles


def _num(x):
    return mpmath.mpf(sp.N(x, 70))


def test_step5_first_order_angles_numeric(any_design, graph_for):
    """psi_{k,a}/l -> s_k b kappa_k (b = |t_i^r -+ t_j^r| in closed form) for R^(l) = R_eff (I + l omega x),
    t^(l) = t(theta + l xi): the first-order angles do not see R_eff, omega, xi; eq:psiResult's sign is wrong
    for P1 and P3."""
    g = graph_for(any_design)
    kappa = _mpl(KAPPA)
    angles = _angles_fn(g["mechanism"], _theta(any_design), kappa)
    t = any_design.intrinsic_vectors
    for k, (i, j) in enumerate(M4.PANELS, start=1):
        for a in (1, 2):
            c = CELLS.extrapolate_zero(lambda l: angles(l)[(k, a)] / l, mpmath.mpf("1e-8"), 4)
            minus = M4.FIRST_ANGLE_MINUS[k] == (a == 1)
            d = t[i - 1] - t[j - 1] if minus else t[i - 1] + t[j - 1]
            b = _num(sp.sqrt(d.dot(d)))
            assert abs(c - M4.SIGMA[k] * b * kappa[k - 1]) < mpmath.mpf(10) ** -25, (k, a)
            if M4.SIGMA[k] < 0:  # the printed eq:psiResult1-2 (+ l b kappa) is off by the sign
                assert abs(c - b * kappa[k - 1]) > mpmath.mpf("0.1")


def _compatible_z(g, theta, coeffs):
    """z = G (bend, twist, dth_u0, dth_v0): a solution of eq:micon1 (remark3.4-genparam), numerically."""
    m = g["mechanism"]
    ev = TowerPoint(m.tower, mpmath.tan(theta / 2))
    G = LB.gen_param_basis(g)
    z = [sum(ev(G[r][c]) * coeffs[c] for c in range(4)) for r in range(8)]
    B = [[ev(x) for x in row] for row in g["B"]]
    return z, [sum(B[k][q] * z[q] for q in range(8)) for k in range(4)], ev


def test_step8_cell_energy_numeric(any_design):
    """lim E_cell/(l^2 |u0 x v0|) = sum_k b_k kappa_k^2 = z_u.K_u0 z_u + z_v.K_v0 z_v for a compatible z, with
    non-diagonal Hessians and cubic terms in Phi; the printed eq:bendingModuli misses by the panel areas."""
    g = DerivationGraph(any_design, hessians=HESS)
    theta = _theta(any_design, 0.4)
    z, kappa, ev = _compatible_z(g, theta, [mpmath.mpf("0.5"), mpmath.mpf("-1.2"), mpmath.mpf("0.8"),
                                            mpmath.mpf("0.3")])
    angles = _angles_fn(g["mechanism"], theta, kappa)
    t = any_design.intrinsic_vectors
    areas = [_num(t[i - 1].cross(t[j - 1]).norm()) for i, j in M4.PANELS]
    A0 = _num((t[0] - t[2]).cross(t[1] - t[3]).norm())
    H = [[[_num(h[0]), _num(h[1])], [_num(h[1]), _num(h[2])]] for h in HESS]
    cubic = [_mpl(c) for c in CUBIC]
    limit = CELLS.extrapolate_zero(lambda l: CELLS.numeric_cell_energy(angles(l), areas, H, cubic) / (l ** 2 * A0),
                                mpmath.mpf("1e-8"), 4)
    b = [_num(x) for x in g["b"]]
    expected = sum(bk * kk ** 2 for bk, kk in zip(b, kappa))
    assert abs(limit - expected) < mpmath.mpf(10) ** -20 * abs(expected)
    # the same through the stiffness tensors (term by term K = sum b_k P_k)
    quad = 0
    for K, off in ((g["K_u0"], 0), (g["K_v0"], 4)):
        for k, P in K.terms.items():
            quad += _num(K.moduli[k]) * sum(z[off + p] * ev(P[p][q]) * z[off + q] for p in range(4) for q in range(4))
    assert abs(quad - expected) < mpmath.mpf(10) ** -40 * abs(expected)
    printed = [_num(x) for x in bending.bending_moduli(t, HESS, printed=True)]
    for bp, bc, area in zip(printed, b, areas):  # printed = |t_i^r x t_j^r| * corrected
        assert abs(bp - area * bc) < mpmath.mpf(10) ** -40
    wrong = sum(bk * kk ** 2 for bk, kk in zip(printed, kappa))
    assert abs(limit - wrong) > mpmath.mpf("1e-3") * abs(expected)


def test_stiffness_psd_rank_two_numeric(any_design, graph_for):
    """Numeric tier: K_u0, K_v0 symmetric with eigenvalues (+, +, 0, 0); stiffness_kernel spans the kernel."""
    g = graph_for(any_design)
    m = g["mechanism"]
    for frac in (0.2, 0.75):
        theta = _theta(any_design, frac)
        ev = TowerPoint(m.tower, mpmath.tan(theta / 2))
        for which in ("u0", "v0"):
            K = g["K_" + which]
            Kn = mpmath.matrix(4, 4)
            for k, P in K.terms.items():
                for p in range(4):
                    for q in range(4):
                        Kn[p, q] += _num(K.moduli[k]) * ev(P[p][q])
            assert mpmath.mnorm(Kn - Kn.T, 1) < mpmath.mpf(10) ** -50
            E, Q = mpmath.eigsy(Kn)
            lam = sorted(E, key=abs)
            top = abs(lam[-1])
            assert abs(lam[0]) < mpmath.mpf(10) ** -45 * top and abs(lam[1]) < mpmath.mpf(10) ** -45 * top
            assert lam[2] > mpmath.mpf(10) ** -8 * top and lam[3] > 0
            Z = EN.stiffness_kernel(g, which)
            for c in range(2):
                zc = mpmath.matrix([ev(Z[r][c]) for r in range(4)])
                assert mpmath.norm(Kn * zc) < mpmath.mpf(10) ** -45 * top * mpmath.norm(zc)
