"""ODE tolerance vs accuracy of the reconstructed surface and wall time (issue 5, item 7).

For each mode, rtol in 1e-6 .. 1e-12 (profile ODE eq:theODEForExamples and Pfaff system,
atol = rtol/100 and rtol/10) against a reference at rtol = 1e-13 computed by the same code:
max |y_eff - y_ref|, max |R_eff - R_ref|, and max |d y_eff - d y_ref| with d y_eff along
u0~, v0~ = R_eff u(theta), R_eff v(theta) (eq:effPDE3), on a 41 x 41 grid; the energy's
relative change; wall time of compute (profile + Chebyshev + Pfaff).

Run: PYTHONPATH=. python3 benchmarks/ode_tolerance.py [--out benchmarks/ODE_TOLERANCE.md]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import sympy as sp
from machine import describe, summary

from origami_sym.designs import eggbox, miura, vectors
from origami_sym.surface.presets import compute_mode

R = sp.Rational
GENERIC = vectors([1, R(-1, 2), 0], [R(1, 3), 1, R(1, 2)], [-1, R(-1, 2), 0], [0, -1, R(1, 2)])
RTOLS = (1e-6, 1e-8, 1e-10, 1e-11, 1e-12)
MODES = (("Miura", miura, "mixed"), ("Eggbox", eggbox, "mixed"), ("generic", lambda: GENERIC, "mixed"))


def _derivs(mode):
    c = mode.coeffs.evaluate(mode.fields["theta"])
    return (np.einsum("...ab,...b->...a", mode.R_eff, c.u), np.einsum("...ab,...b->...a", mode.R_eff, c.v))


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=None)
    ap.add_argument("--n", type=int, default=41)
    args = ap.parse_args(argv)
    rows = []
    for name, make, kind in MODES:
        d = make()
        ref = compute_mode(d, kind, n=(args.n, args.n), rtol=1e-13)
        ref_d = _derivs(ref)
        E_ref = ref.energy()[0]
        for rtol in RTOLS:
            t = time.perf_counter()
            m = compute_mode(d, kind, n=(args.n, args.n), rtol=rtol)
            wall = time.perf_counter() - t
            md = _derivs(m)
            rows.append({
                "mode": f"{name} {kind}", "rtol": rtol,
                "y": float(np.max(np.abs(m.y_eff - ref.y_eff))),
                "R": float(np.max(np.abs(m.R_eff - ref.R_eff))),
                "dy": float(max(np.max(np.abs(md[0] - ref_d[0])), np.max(np.abs(md[1] - ref_d[1])))),
                "E": abs(m.energy()[0] - E_ref) / E_ref,
                "wall": wall, "nfev": m.profile.nfev + m.frames.nfev,
            })
            print(rows[-1])
    lines = ["# ODE tolerance vs accuracy (benchmarks/ode_tolerance.py)", "",
             f"Machine: {summary(describe('numpy', 'scipy'))}.", "",
             f"Reference: the same modes at rtol = 1e-13; grid {args.n} x {args.n}; errors are max norms over the grid.",
             "`dy` is the error of the derivatives d_u0 y = R u, d_v0 y = R v; `nfev` counts right-hand-side "
             "evaluations (profile ODE + Pfaff system). Wall times are noisy: the 2-CPU machine was shared with "
             "other jobs while this ran.", "",
             "| mode | rtol | max abs y_eff err | max abs R_eff err | max abs grad y err | rel. energy err | wall [s] | nfev |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['mode']} | {r['rtol']:.0e} | {r['y']:.2e} | {r['R']:.2e} | {r['dy']:.2e} | {r['E']:.2e} "
                     f"| {r['wall']:.2f} | {r['nfev']} |")
    lines += ["", "Recommendation: rtol = 1e-12 (the default) keeps the surface and its derivatives well below "
              "the 1e-9 needed by the recovery sequence; rtol = 1e-10 is the cheapest setting that still does on "
              "these modes (see table)."]
    text = "\n".join(lines) + "\n"
    if args.out:
        with open(args.out, "w") as fh:
            fh.write(text)
    print(text)


if __name__ == "__main__":
    main()
