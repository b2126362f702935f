"""Moment-loaded scenes (issue 12, item 6): couples on vertex sets, the scene-file vocabulary
([[moment]], clamp centre = true), mirror symmetry, linear response, and the loose corner."""

import numpy as np
import pytest

from origami_sym.barhinge.energy import BarHingeModel
from origami_sym.barhinge.pattern import pattern_for
from origami_sym.designs.parse import parse_design
from origami_sym.equilibrium import boundary as bc
from origami_sym.equilibrium.assembly import System
from origami_sym.equilibrium.run import run_relax
from origami_sym.equilibrium.scene import load_scene_file
from origami_sym.errors import SceneError

GENERIC = "vectors(t1=[1,-1/2,0],t2=[1/3,1,1/2],t3=[-1,-1/2,0],t4=[0,-1,1/2])"
# the same design reflected in the plane z = 0 (t_k -> diag(1, 1, -1) t_k)
GENERIC_MIRRORED = "vectors(t1=[1,-1/2,0],t2=[1/3,1,-1/2],t3=[-1,-1/2,0],t4=[0,-1,-1/2])"


def _scene(tmp_path, body, name="scene.toml"):
    path = tmp_path / name
    path.write_text(body)
    return str(path)


def _moment_scene(magnitude_left, magnitude_right, cells=(7, 5), steps=1):
    return (f"cells = [{cells[0]}, {cells[1]}]\nload_steps = {steps}\n[[clamp]]\ncentre = true\n"
            f"[[moment]]\nside = \"left\"\ncells = 1\nabout = \"v0\"\nmagnitude = {magnitude_left!r}\n"
            f"[[moment]]\nside = \"right\"\ncells = 1\nabout = \"v0\"\nmagnitude = {magnitude_right!r}\n")


def test_couple_forces_have_zero_resultant_and_the_given_moment():
    """Independent check by direct sums over the vertices: sum f = 0, sum (y - c) x f = M."""
    pattern = pattern_for(parse_design(GENERIC), 0.25, 4, 3)
    y = pattern.reference()
    mask = bc.side(pattern, "right", 1)
    M = np.array([0.3, -0.2, 0.05])
    f = bc.couple_forces(y, mask, M)
    assert np.all(f[~mask] == 0)
    c = y[mask].mean(axis=0)
    np.testing.assert_allclose(f.reshape(-1, 3).sum(axis=0), 0, atol=1e-14)
    np.testing.assert_allclose(np.cross(y[mask] - c, f[mask]).sum(axis=0), M, rtol=1e-12, atol=1e-14)


def test_couple_on_a_collinear_set_about_its_line_is_refused():
    pattern = pattern_for(parse_design("miura()"), 0.25, 3, 3)
    y = np.zeros(pattern.shape + (3,))
    y[..., 0] = np.arange(pattern.shape[0])[:, None]  # every vertex on the x axis
    with pytest.raises(SceneError, match="collinear"):
        bc.couple_forces(y, np.ones(pattern.shape, bool), [1.0, 0.0, 0.0])
    with pytest.raises(SceneError, match="at least two vertices"):
        bc.couple_forces(y, bc.indices(pattern, [[0, 0]]), [0.0, 1.0, 0.0])


def test_loose_corner_is_the_only_zero_stiffness_direction_at_the_reference():
    """The Hessian at the stress-free reference with the three centre pins: exactly one zero
    eigenvalue (round-off size), its eigenvector on the top-right corner vertex only - the
    reason a moment puts no share on that vertex (boundary.loose_corner)."""
    pattern = pattern_for(parse_design("miura()"), 0.25, 3, 3)
    x = pattern.reference()
    system = System(pattern, BarHingeModel(), clamped=bc.centre_pins(pattern))
    _, _, H, _ = system.derivatives(x)
    w, V = np.linalg.eigh(H.toarray())
    assert abs(w[0]) < 1e-12 * w[-1] and w[1] > 1e-6 * w[-1]
    mode = np.zeros(x.size)
    mode[system.free] = V[:, 0]
    amplitude = np.linalg.norm(mode.reshape(x.shape), axis=-1)
    assert amplitude[-1, -1] > 1 - 1e-12
    assert np.all(np.abs(amplitude.reshape(-1)[:-1]) < 1e-10)


def test_corner_panel_clamp_leaves_no_zero_stiffness_direction():
    """Clamping the loose corner's panel (boundary.corner_panel) instead of the centre pins: the
    reference Hessian is positive definite (smallest eigenvalue far above round-off)."""
    pattern = pattern_for(parse_design("miura()"), 0.25, 3, 3)
    system = System(pattern, BarHingeModel(), clamped=bc.corner_panel(pattern))
    _, _, H, _ = system.derivatives(pattern.reference())
    w = np.linalg.eigvalsh(H.toarray())
    assert w[0] > 1e-8 * w[-1]
    assert bc.corner_panel(pattern).sum() == 4 and bc.corner_panel(pattern)[bc.loose_corner(pattern)].all()


def test_moment_scene_is_linear_at_small_moments_and_obeys_clapeyron(tmp_path):
    """Small end moments (linear regime): the relaxed energy is half the work of the loads
    (Clapeyron's theorem for a linear response), and reversing the moments reverses the
    displacement field to first order (|u(M) + u(-M)| = O(M^2), so << |u(M)|)."""
    rows = {}
    for sign in (1, -1):
        r = run_relax("miura()", scene=_scene(tmp_path, _moment_scene(sign * 2e-3, -sign * 2e-3), f"s{sign}.toml"),
                      levels=[3], gtol=1e-9, keep=True)
        rows[sign] = r["levels"][0]
    for row in rows.values():
        assert row["converged"]
        assert row["E_final"]["total"] == pytest.approx(0.5 * row["work"], rel=1e-2)
        assert row["E_final"]["total"] > 0
    u_plus = rows[1]["arrays"]["relaxed"] - rows[1]["arrays"]["x"]
    u_minus = rows[-1]["arrays"]["relaxed"] - rows[-1]["arrays"]["x"]
    assert np.linalg.norm(u_plus + u_minus) < 0.05 * np.linalg.norm(u_plus)
    # the pinned vertices did not move; the loaded ends did
    pins = bc.centre_pins(rows[1]["arrays"]["pattern"])
    assert np.array_equal(rows[1]["arrays"]["relaxed"][pins], rows[1]["arrays"]["x"][pins])
    assert np.linalg.norm(u_plus, axis=-1).max() > 1e-3


def test_mirrored_design_and_load_give_the_mirrored_state(tmp_path):
    """Reflection R = diag(1, 1, -1): the generic design reflected in z = 0 (GENERIC_MIRRORED) has
    the reflected reference pattern; a moment is a pseudo-vector, M -> det(R) R M, so the moment
    about the in-plane axis v0 changes sign. The relaxed state must be R y (the energy is a sum of
    lengths and of even functions of the signed angles, which flip sign under R)."""
    M = 4e-3
    left = {"design": GENERIC, "load": (M, -2 * M)}  # unequal: the pins carry the difference
    right = {"design": GENERIC_MIRRORED, "load": (-M, 2 * M)}
    out = []
    for k, case in enumerate((left, right)):
        r = run_relax(case["design"], scene=_scene(tmp_path, _moment_scene(*case["load"]), f"m{k}.toml"),
                      levels=[3], gtol=1e-10, keep=True)
        assert r["levels"][0]["converged"]
        out.append(r["levels"][0]["arrays"])
    R = np.diag([1.0, 1.0, -1.0])
    np.testing.assert_allclose(out[1]["x"], out[0]["x"] @ R.T, atol=1e-14)
    u0 = out[0]["relaxed"] - out[0]["x"]
    np.testing.assert_allclose(out[1]["relaxed"] - out[1]["x"], u0 @ R.T, atol=1e-8 * np.abs(u0).max())
    assert np.abs(u0).max() > 1e-3  # not the trivial state


@pytest.mark.parametrize("body, message", [
    ("[[clamp]]\ncentre = true\n[[moment]]\nside = \"left\"\nabout = \"w0\"\nmagnitude = 1\n", "about must be one of"),
    ("[[clamp]]\ncentre = true\n[[moment]]\nside = \"left\"\nabout = \"v0\"\n", "needs a magnitude"),
    ("[[clamp]]\ncentre = true\n[[moment]]\nside = \"left\"\nvector = [0, 1, 0]\nabout = \"v0\"\nmagnitude = 1\n",
     "either vector"),
    ("[[clamp]]\ncentre = true\n[[moment]]\nside = \"left\"\nabout = \"v0\"\nmagnitude = nan\n", "finite number"),
    ("[[clamp]]\ncentre = true\n[[moment]]\nside = \"middle\"\nabout = \"v0\"\nmagnitude = 1\n", "unknown side"),
    ("[[clamp]]\ncentre = true\n[[moment]]\nside = \"left\"\nvector = [0, 1]\n", "list of 3 numbers"),
    ("[[clamp]]\ncentre = true\n[[moment]]\nside = \"left\"\nabout = \"v0\"\nmagnitude = 1\nforce = 2\n",
     "unknown key 'force'"),
    ("[[clamp]]\ncentre = true\nmoment = 3\n", "unknown key 'moment'"),
    ("[[clamp]]\ncentre = true\n[moment]\nside = \"left\"\n", "array of tables"),
    # a force load with nothing clamped: every rigid motion free
    ("[[moment]]\nside = \"left\"\nabout = \"v0\"\nmagnitude = 1\n", "at least one \\[\\[clamp\\]\\]"),
])
def test_bad_moment_input_is_refused_before_any_computation(tmp_path, body, message):
    with pytest.raises(SceneError, match=message):
        load_scene_file(_scene(tmp_path, body))


def test_bad_moment_sets_and_free_rigid_motions_are_refused(tmp_path):
    pattern = pattern_for(parse_design("miura()"), 0.25, 3, 3)
    x = pattern.reference()
    body = "[[clamp]]\ncentre = true\n[[moment]]\nside = \"left\"\nindices = [[0, 0]]\nabout = \"v0\"\nmagnitude = 1\n"
    plan, _ = load_scene_file(_scene(tmp_path, body, "a.toml"))
    with pytest.raises(SceneError, match="exactly one of side, indices"):
        plan.build(pattern, x)
    for key in ("centre", "corner_panel"):
        body = f"[[clamp]]\n{key} = false\n[[moment]]\nside = \"left\"\nabout = \"v0\"\nmagnitude = 1\n"
        plan, _ = load_scene_file(_scene(tmp_path, body, "b.toml"))
        with pytest.raises(SceneError, match=f"{key} must be true"):
            plan.build(pattern, x)
    # two pins leave the rotation about their line free: refused with a message, not a singular Newton
    body = ("[[clamp]]\nindices = [[1, 1], [2, 1]]\n[[moment]]\nside = \"left\"\ncells = 1\nabout = \"v0\"\n"
            "magnitude = 1e-3\n")
    with pytest.raises(SceneError, match="collinear"):
        run_relax("miura()", scene=_scene(tmp_path, body, "c.toml"), levels=[2])


def test_effective_surface_of_a_paraboloid_graph():
    """The reference pattern lifted by z += (a x^2 + b y^2) / 2 (Miura: u0 along e1, v0 along e2):
    the cell averages lie on the same paraboloid up to a constant shift, so the normal curvatures
    along u0, v0 are a and b and K = a b, up to the slope factors (1 + |grad f|^2)^(-3/2) <= 1 %
    here; closed form, independent of the relaxation."""
    from origami_sym.equilibrium.surface import effective_surface

    a, b = 0.02, -0.03
    pattern = pattern_for(parse_design("miura()"), 0.25, 9, 9)
    x = pattern.reference()
    c = x.reshape(-1, 3).mean(axis=0)
    y = x.copy()
    y[..., 2] += 0.5 * (a * (x[..., 0] - c[0]) ** 2 + b * (x[..., 1] - c[1]) ** 2)
    s = effective_surface(pattern, x, y)
    assert s["gauss_curvature_fraction_negative"] == 1.0
    assert s["k_u_median"] == pytest.approx(a, rel=2e-2)
    assert s["k_v_median"] == pytest.approx(b, rel=2e-2)
    assert s["gauss_curvature_median"] == pytest.approx(a * b, rel=4e-2)
    assert s["principal_curvatures_median"] == pytest.approx([b, a], rel=2e-2)
    assert s["out_of_plane_ratio_median"] == pytest.approx(-b / a, rel=2e-2)


@pytest.mark.parametrize("about", ["u0", "v0", "normal"])
def test_moment_about_a_lattice_axis_is_magnitude_times_its_unit_vector(tmp_path, about):
    """The built forces of a [[moment]] table have zero resultant and moment magnitude * e, e the
    unit lattice axis (generic design: u0 and v0 are not orthogonal, so a mix-up would show)."""
    from origami_sym.equilibrium.scene import lattice_axes

    pattern = pattern_for(parse_design(GENERIC), 0.25, 4, 3)
    x = pattern.reference()
    body = f"[[clamp]]\ncorner_panel = true\n[[moment]]\nside = \"left\"\ncells = 1\nabout = \"{about}\"\nmagnitude = 0.7\n"
    plan, _ = load_scene_file(_scene(tmp_path, body))
    _, f = plan.build(pattern, x)
    mask = bc.side(pattern, "left", 1)
    u, v = lattice_axes(pattern)
    e = {"u0": u, "v0": v, "normal": np.cross(u, v) / np.linalg.norm(np.cross(u, v))}[about]
    c = x[mask].mean(axis=0)
    np.testing.assert_allclose(f.reshape(-1, 3).sum(axis=0), 0, atol=1e-13)
    np.testing.assert_allclose(np.cross(x[mask] - c, f[mask]).sum(axis=0), 0.7 * e, atol=1e-12)


def test_cli_says_when_a_level_does_not_converge(tmp_path, capsys):
    """A point force on the loose corner with only the centre pins: the corner has no first-order
    stiffness, Newton cannot reach the tolerance, and relax says so on stderr with exit status 1
    (not just converged = false inside the table)."""
    from origami_sym.cli import main

    scene = tmp_path / "loose.toml"
    scene.write_text('cells = [3, 3]\n[[clamp]]\ncentre = true\n[[force]]\nindices = [[5, 5]]\n'
                     'vector = [0.0, 1e-3, 0.0]\n')
    status = main(["relax", "miura()", "--scene", str(scene), "--levels", "3", "--json"])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 1
    assert len(err) == 1 and "l = 2^-3 did not converge" in err[0] and "loose corner" in err[0]
