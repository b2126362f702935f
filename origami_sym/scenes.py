"""Scenes: what ``origami-sym run`` computes and prints.

A scene models only what it needs. The default scene is the paper's two
examples (Sec. 5.3): the Miura and Eggbox of eq:ExamplesBravParam, their
mechanism interval with the reason each end ends it, and the lattice lengths
and Poisson ratio along the mechanism checked against the paper's closed forms,
the six soft modes of Fig. 9, and a small Theorem 2.1 study (the recovery sequence of
Sec. 4.2 for the Miura and Eggbox bend modes at l = 2^-3 .. 2^-5).
"""

from __future__ import annotations

import numpy as np

from origami_sym import api


def paper_miura_lengths(theta):
    """eq:ExamplesBravParam, Miura (l = w = 1, alpha = 2 pi/3)."""
    lam_u = np.sqrt(3) * np.cos((theta + np.pi / 6) / 2)
    lam_v = 2 * np.sqrt(2) / np.sqrt(5 - 3 * np.cos(theta + np.pi / 6))
    return lam_u, lam_v


def paper_eggbox_lengths(theta_paper):
    """eq:ExamplesBravParam, Eggbox, in the paper's parameter theta_p in (-pi/3, pi/3)."""
    lam = lambda t: 2 * np.sin(0.5 * (t + np.arccos(1 - np.cos(t))))
    return lam(theta_paper), lam(-theta_paper)


def eggbox_paper_parameter(norm_u, norm_v):
    """theta_p = (angle(t1, t3) - angle(t2, t4))/2 for unit creases: the map from our
    theta (t4 dihedral change) to the paper's Eggbox parameter (docs/presets.md)."""
    return np.arcsin(norm_u / 2) - np.arcsin(norm_v / 2)


def _summary(design, paper_lengths, to_paper=None, say=print):
    """Print (``say``) the mechanism of a preset against eq:ExamplesBravParam; (error, data)."""
    interval = api.interval(design)
    lo, hi = interval
    theta = np.linspace(lo, hi, 9)[1:-1]
    vals = api.evaluate(design, ["norm_u", "norm_v", "nu", "u_dot_v"], theta)
    say(f"== {design.label} {design.parameters}")
    for i, t in enumerate(design.floats, start=1):
        say(f"   t{i}r = [{', '.join(f'{x: .12f}' for x in t)}]")
    say("   " + interval.text().replace("\n", "\n   "))
    param = theta if to_paper is None else to_paper(vals["norm_u"], vals["norm_v"])
    lam_u, lam_v = paper_lengths(param)
    say("   theta        |u|             |v|             nu             paper |u|       paper |v|")
    for k, t in enumerate(theta):
        say(f"   {t: .6f}  {vals['norm_u'][k]:.12f}  {vals['norm_v'][k]:.12f}  {vals['nu'][k]: .10f}  "
              f"{lam_u[k]:.12f}  {lam_v[k]:.12f}")
    err = max(np.max(np.abs(vals["norm_u"] - lam_u)), np.max(np.abs(vals["norm_v"] - lam_v)))
    sign = "negative (auxetic)" if np.all(vals["nu"] < 0) else "positive (non-auxetic)" if np.all(vals["nu"] > 0) \
        else "mixed (!)"
    say(f"   max |difference to eq:ExamplesBravParam| = {err:.2e};  nu is {sign} on the interval;  "
        f"max |u.v| = {np.max(np.abs(vals['u_dot_v'])):.1e}")
    data = {"design": api.design_summary(design), "interval": interval.as_dict(), "theta": theta,
            "norm_u": vals["norm_u"], "norm_v": vals["norm_v"], "nu": vals["nu"], "paper_norm_u": lam_u,
            "paper_norm_v": lam_v, "max_difference_to_paper": float(err), "nu_sign": sign}
    return err, data


def fig9_modes(n=41, say=print):
    """The six soft modes of Fig. 9 (Fig:MiuraEggboxExample) with their checks and energies;
    (all passed, one row per mode)."""
    say(f"\n== Fig. 9 soft modes (Appendix C 1D solutions; n = {n} x {n} grid)")
    say("   mode              theta range         Gauss curvature range     energy (eq:MainLim)   checks")
    ok, rows = True, []
    for design in (api.miura(), api.eggbox()):
        for kind in ("bend", "mixed", "twist"):
            mode = api.soft_mode(design, kind, n=(n, n))
            ch = api.soft_mode_report(mode)
            K = ch["gauss_curvature"]
            theta = mode.fields["theta"]
            say(f"   {design.label + ' ' + kind:<17} [{theta.min(): .3f}, {theta.max(): .3f}]   "
                f"[{K['K_fd_min']: .3e}, {K['K_fd_max']: .3e}]   {ch['energy']['E']:.6f} "
                f"+- {ch['energy']['quadrature_error_estimate']:.0e}"
                f"   {'all pass' if ch['all_passed'] else 'FAILED'}")
            ok &= ch["all_passed"]
            rows.append({"design": design.label, "kind": kind, "theta_range": [theta.min(), theta.max()],
                         "gauss_curvature_range": [K["K_fd_min"], K["K_fd_max"]], "energy": ch["energy"]["E"],
                         "energy_error_estimate": ch["energy"]["quadrature_error_estimate"],
                         "all_passed": ch["all_passed"]})
    return ok, rows


def recovery_study(levels=(3, 4, 5), say=print):
    """Theorem 2.1 on the bend modes: fitted orders of the corrected and naive constructions
    against the predicted ones, and E_bend -> E_eff (Richardson extrapolation of the last two);
    (within the bands, one row per design and ansatz)."""
    say(f"\n== Theorem 2.1 (recovery sequence of Sec. 4.2), bend modes, l = 2^-{levels[0]} .. 2^-{levels[-1]}")
    say("   mode          ansatz     strain  gap    psi    dist   E_str  (predicted: strain, gap, E_str)   "
        "E_bend extrapolated / E_eff")
    ok, table = True, []
    for design in (api.miura(), api.eggbox()):
        res = api.recovery_study(design, list(levels), kind="bend")
        rows = res["levels"]
        ratio = (2 * rows[-1]["E_bend"] - rows[-2]["E_bend"]) / res["E_eff"]
        for ansatz in res["ansatzes"]:
            o = res["orders"] if ansatz == "corrected" else res["orders"][ansatz]
            e = res["expected_orders"][ansatz]
            say(f"   {design.label + ' bend':<13} {ansatz:<10} {o['max_strain']:.2f}    {o['max_gap']:.2f}   "
                f"{o['max_psi']:.2f}   {o['max_dist']:.2f}   {o['E_str']:+.2f}  ({e['max_strain']}, {e['max_gap']}, "
                f"{e['E_str']:+g})" + (f"                  {ratio:.5f}" if ansatz == "corrected" else ""))
            ok &= abs(o["max_strain"] - e["max_strain"]) < ORDER_BAND and abs(o["max_gap"] - e["max_gap"]) < ORDER_BAND
            table.append({"design": design.label, "ansatz": ansatz, "orders": {k: v for k, v in o.items()
                                                                               if not isinstance(v, dict)},
                          "expected_orders": e, "E_bend_extrapolated_over_E_eff": ratio})
        ok &= abs(ratio - 1) < ENERGY_BAND
    return ok, table


#: how a fitted order is judged against the predicted one, and the extrapolated energy ratio
ORDER_BAND = 0.3
ENERGY_BAND = 5e-3


def default_scene(as_json=False) -> int:
    """The paper's examples; with ``as_json`` one JSON object instead of the text."""
    say = (lambda *args: None) if as_json else print
    say("origami-sym default scene: the paper's Miura and Eggbox (Sec. 5.3, eq:ExamplesBravParam)\n")
    summaries = [
        _summary(api.miura(), paper_miura_lengths, say=say),
        _summary(api.eggbox(), paper_eggbox_lengths, to_paper=eggbox_paper_parameter, say=say),
    ]
    ok = max(err for err, _ in summaries) < 1e-10
    modes_ok, modes = fig9_modes(say=say)
    theorem_ok, theorem = recovery_study(say=say)
    if as_json:
        from origami_sym.outputs import json_dumps

        print(json_dumps({"scene": "default", "mechanisms": [data for _, data in summaries], "agrees_with_paper": ok,
                          "fig9_modes": modes, "fig9_all_passed": modes_ok, "theorem_2_1": theorem,
                          "order_band": ORDER_BAND, "energy_band": ENERGY_BAND, "theorem_within_bands": theorem_ok}))
        return 0 if ok and modes_ok and theorem_ok else 1
    print("\nresult:", "agrees with the paper" if ok else "DISAGREES with the paper",
          "| Fig. 9 modes:", "all checks pass" if modes_ok else "SOME CHECKS FAIL",
          "| Theorem 2.1:", "strain and gap orders within 0.3 of the predicted, extrapolated E_bend within 0.5 % of "
          "E_eff (l = 2^-3 .. 2^-5 is pre-asymptotic for the Miura)" if theorem_ok else "ORDERS OFF the 0.3 band")
    return 0 if ok and modes_ok and theorem_ok else 1


SCENES = {"default": default_scene}


def run_scene(name: str, as_json: bool = False) -> int:
    """Run the scene ``name``; its exit status (1 when a check disagrees with the paper)."""
    import mpmath

    from origami_sym.errors import OptionError

    if name not in SCENES:
        raise OptionError(f"unknown scene '{name}'; available: {', '.join(SCENES)}")
    with mpmath.workdps(30):
        return SCENES[name](as_json=as_json)
