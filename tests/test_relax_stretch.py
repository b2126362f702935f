"""The in-plane stretch scene of relax (issue 13 item 4, issue 12 item 6: the Poisson effect) and the
secant load-step predictor (origami_sym.equilibrium.solve)."""

import numpy as np
import pytest

from origami_sym.barhinge.energy import BarHingeModel
from origami_sym.barhinge.pattern import pattern_for
from origami_sym.designs.parse import parse_design
from origami_sym.equilibrium import boundary as bc
from origami_sym.equilibrium import solve
from origami_sym.equilibrium.assembly import System
from origami_sym.equilibrium.newton import NewtonOptions
from origami_sym.equilibrium.run import run_relax
from origami_sym.equilibrium.scene import bend, load_scene_file, stretch, stretch_translation
from origami_sym.errors import SceneError


def _u0_tilde(design):
    t = np.array(parse_design(design).floats, dtype=float)
    return (t[0] - t[2])[:2]  # u0 = t1 - t3 (Sec. 2.1), projected to the plane


@pytest.fixture(scope="module")
def stretched():
    """Eggbox and Miura at l = 2^-2 (15 x 15 cells), strain 0.02, with the vertex arrays."""
    return {d: run_relax(d, scene="stretch", levels=[2], keep=True)["levels"][0] for d in ("eggbox()", "miura()")}


@pytest.mark.parametrize("design", ["eggbox()", "miura()"])
def test_stretch_relaxes_with_the_left_strip_fixed_and_the_right_strip_translated(stretched, design):
    r = stretched[design]
    a = r["arrays"]
    pattern, x, y = a["pattern"], a["x"], a["relaxed"]
    assert r["converged"] and r["E_final"]["str"] > 0
    left, right = bc.side(pattern, "left", 1), bc.side(pattern, "right", 1)
    np.testing.assert_array_equal(y[left], x[left])  # clamped: not moved at all
    # the prescribed vector, rebuilt from the design's own crease vectors: in-plane, along u0~,
    # of length strain M l |u0~| (the plate's domain [0, M l] along u0)
    u = _u0_tilde(design)
    t = np.array([*(0.02 * pattern.M * pattern.ell * u), 0.0])
    np.testing.assert_allclose(y[right] - x[right], np.broadcast_to(t, x[right].shape), rtol=0, atol=1e-14)
    np.testing.assert_allclose(r["stretch"]["translation"], t, rtol=1e-14, atol=1e-16)
    assert not np.allclose(y[~(left | right)], x[~(left | right)])  # the interior did move


def test_stretch_translation_is_the_plates_stretch_shift():
    """The same boundary motion as origami_sym.plate's stretch on the plate domain [0, M l] x [0, N l]."""
    from origami_sym.plate import boundary as plate_boundary
    from origami_sym.plate import mesh as plate_mesh
    from origami_sym.plate import scene as plate_scene

    for design in ("miura()", "eggbox()", "vectors(t1=[1,-1/2,0],t2=[1/3,1,1/2],t3=[-1,-1/2,0],t4=[0,-1,1/2])"):
        d = parse_design(design)
        pattern = pattern_for(d, 0.125, 31, 29)
        t = np.array(d.floats, dtype=float)
        U0 = np.column_stack([(t[0] - t[2])[:2], (t[1] - t[3])[:2]])
        pm = plate_mesh.parallelogram(U0, 2, lengths=(31 * 0.125, 29 * 0.125))
        axes = tuple(np.array([*c, 0.0]) / np.linalg.norm(c) for c in U0.T)
        right = plate_scene.builtin("stretch", 0.03).clamps[1]
        np.testing.assert_allclose(stretch_translation(pattern, 0.03),
                                   plate_boundary.stretch_shift(right, pm, axes), rtol=1e-13, atol=1e-16)


def test_stretch_poisson_ratio_has_the_sign_of_nu(stretched):
    """-eps_v/eps_u of the cell-averaged surface in the interior (two cells from the border) at
    l = 2^-2. A free mechanism stretched along u0 has -eps_v/eps_u = 1/nu(0) (eq:PoissonsRatioDesign:
    nu = -eps_u/eps_v): Eggbox 1, Miura -2.33. The clamped strips hold the lateral motion at the ends,
    so the measured ratio is smaller in size (Eggbox 0.50, Miura -0.19 here). Band asserted: the sign
    of nu(0), and 0.05 < ratio / (1/nu(0)) < 1."""
    for design, sign in (("eggbox()", 1), ("miura()", -1)):
        r = stretched[design]
        nu = r["nu_reference"]
        assert np.sign(nu) == sign
        ratio = r["effective_surface"]["stretch_ratio_median"]
        assert np.sign(ratio) == sign
        assert 0.05 < ratio * nu < 1.0
        np.testing.assert_allclose(r["stretch"]["nu_reference_inverse"], 1 / nu, rtol=1e-14)
        # the prescribed strain is what the interior sees, to within the clamps' end effects
        assert 0.5 * 0.02 < r["effective_surface"]["eps_u_median"] < 2 * 0.02


def test_scene_file_kind_stretch_is_the_builtin(tmp_path, stretched):
    path = tmp_path / "stretch.toml"
    path.write_text('kind = "stretch"\nangle = 0.02\nlevels = [2]\n')
    plan, settings = load_scene_file(path)
    assert (plan.kind, plan.angle, settings["levels"]) == ("stretch", 0.02, [2])
    r = run_relax("eggbox()", scene=str(path))
    assert r["levels"][0]["E_final"] == stretched["eggbox()"]["E_final"]  # same computation, same numbers
    assert r["angle"] == 0.02


@pytest.mark.parametrize("body, message", [
    ('kind = "stretch"\n[[clamp]]\nside = "left"\n', "clamps its own sides"),
    ('kind = "shear"\n', "kind must be one of bend, twist, stretch"),
    ('kind = ["stretch"]\n', "kind must be one of"),
    ('angle = 0.1\n[[clamp]]\nside = "left"\n', "angle needs kind"),
    ('kind = "stretch"\nangle = "big"\n', "angle must be a finite number"),
])
def test_bad_kind_scene_files_are_refused(tmp_path, body, message):
    path = tmp_path / "bad.toml"
    path.write_text(body)
    with pytest.raises(SceneError, match=message):
        load_scene_file(path)


def test_non_finite_strain_is_refused_before_any_computation():
    with pytest.raises(SceneError, match="finite number"):
        stretch(float("nan"))
    with pytest.raises(SceneError, match="finite number"):
        run_relax("miura()", scene="stretch", angle=float("inf"))
    with pytest.raises(SceneError, match="unknown predictor"):
        run_relax("miura()", scene="stretch", predictor="tangent")
    with pytest.raises(SceneError, match="max_iter"):
        run_relax("miura()", scene="stretch", max_iter=0)


def _small_bend_system():
    pattern = pattern_for(parse_design("miura()"), 0.25, 9, 7)
    x = pattern.reference()
    clamps, _ = bend(0.5).build(pattern, x)
    return System(pattern, BarHingeModel(alpha_s=-3.0, alpha_f=1.0)), x, clamps


def test_secant_predictor_gives_the_same_equilibria_with_fewer_iterations():
    """Clamped-end bend (0.5, 5 load steps) on 9 x 7 cells: the same final energies as without
    the predictor to the solver tolerance (both stop at the same absolute gradient target), the
    clamped vertices exactly at their motion, and fewer Newton iterations."""
    options = NewtonOptions(gtol=1e-10)
    out = {}
    for predictor in ("none", "secant"):
        system, x, clamps = _small_bend_system()
        out[predictor] = solve.relax(system, x, clamps, load_steps=5, options=options, predictor=predictor)
    (y0, r0), (y1, r1) = out["none"], out["secant"]
    assert r0["converged"] and r1["converged"] and r1["predicted_steps"] == 4 and r0["predicted_steps"] == 0
    np.testing.assert_allclose(r1["E_final"]["total"], r0["E_final"]["total"], rtol=1e-10)
    np.testing.assert_allclose(y1, y0, atol=1e-8)
    for c in clamps:
        np.testing.assert_array_equal(y1[c.mask], c.motion.apply(x[c.mask], 1.0) if c.motion else x[c.mask])
    assert r1["iterations"] < r0["iterations"]


def test_secant_predictor_falls_back_when_the_extrapolation_is_worse():
    """A predictor whose potential is above the plain start's is not used (plain start, options unchanged)."""
    system, x, clamps = _small_bend_system()
    mask = solve.clamped_mask(clamps, x.shape[:2])
    system.set_clamped(mask)
    plain = x.copy()
    for c in clamps:
        if c.motion is not None:
            plain[c.mask] = c.motion.apply(x[c.mask], 0.2)
    wild = x + 0.05 * np.random.default_rng(0).standard_normal(x.shape)  # not an equilibrium
    options = NewtonOptions()
    start, opts, used = solve._secant_start(system, plain, x, wild, mask, None, options)
    assert not used and start is plain and opts is options
    # a zero increment: the predictor is the plain start itself, taken, with the same tolerance
    start, opts, used = solve._secant_start(system, plain, x, x, mask, None, options)
    assert used and np.array_equal(start, plain) and opts.gtol == pytest.approx(options.gtol, rel=1e-12)


def test_cli_stretch_json_and_table(tmp_path, capsys):
    """``origami-sym relax DESIGN --scene stretch --angle S --json`` prints the stretch record; the
    default strain is 0.02 (the plate's) when --angle is not given."""
    import json

    from origami_sym.cli import main

    assert main(["relax", "eggbox()", "--scene", "stretch", "--angle", "0.01", "--levels", "2", "--cells", "5", "5",
                 "--json", "--out", str(tmp_path / "out")]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["scene"] == "stretch" and doc["angle"] == 0.01 and doc["predictor"] == "secant"
    assert doc["levels"][0]["stretch"]["strain"] == 0.01
    assert "-eps_v/eps_u" in (tmp_path / "out" / "table.md").read_text()
    assert main(["relax", "eggbox()", "--scene", "stretch", "--levels", "2", "--cells", "5", "5", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["angle"] == 0.02
    assert main(["relax", "eggbox()", "--scene", "stretch", "--angle", "nan"]) == 2
    assert "finite number" in capsys.readouterr().err
