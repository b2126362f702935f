"""Element kernel and assembly rates of the bar-and-hinge solver, old vs new (issue 12, item 8).

    PYTHONPATH=. python3 benchmarks/assembly_rate.py --levels 4 5 --stages 4 --out benchmarks/results/assembly_rate.json

"old" is the code of commit 189e9e6 (monolithic generated panel kernel: the exact 12 x 12
Hessian of 4 strains and 2 angles expanded in one CSE; assembly of mirrored element matrices
through a gather + bincount), extracted with ``git archive`` into a temporary directory;
"new-numpy" is this tree with the NumPy kernels (ORIGAMI_SYM_NUMBA=0: panel kernel by the chain
rule over its six measures, hinge kernel with the fold weights, symmetric upper-triangle
assembly) and "new-numba" the same with the element loops compiled by numba (the default when
numba is installed; a warm-up call first, so compile/cache-load time is excluded and reported
separately as first_call_seconds). All run in separate subprocesses of the same run, alternating
per case, on the same pattern: ``pattern_for(design, l, 4/l, 4/l)`` (a
(8/l) x (8/l) panel grid; l = 2^-5: 65536 panels, 66049 vertices), a one-cell boundary strip
clamped, at a random state (the rigid mechanism at theta = 0.3 plus noise 1e-2 l), for the
Miura and a generic design with u0.v0 != 0.

Timed (best of --repeat): the panel and hinge kernels (second and first order, without the
input checks), and System.energy, System.gradient, System.derivatives (energies + gradient +
CSR Hessian, the checks included). Each is reported as wall seconds and CPU seconds
(process_time) and as elements/s (panels/s for the System calls); the load average is recorded
before and after every case: on a shared machine the CPU time is the steadier measure.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

from machine import describe

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OLD_COMMIT = "189e9e6"
DESIGNS = {"miura": "miura()", "generic": "vectors(t1=[1, -1/2, 0], t2=[1/3, 1, 1/2], t3=[-1, -1/2, 0], t4=[0, -1, 1/2])"}


def _system(design_text, level):
    """The benchmark problem: System and state y (construction time included in setup_seconds)."""
    import numpy as np

    from origami_sym.barhinge.energy import BarHingeModel
    from origami_sym.barhinge.pattern import mechanism_deformation, pattern_for
    from origami_sym.designs.parse import parse_design
    from origami_sym.equilibrium.assembly import System
    from origami_sym.equilibrium.boundary import strip
    from origami_sym.kinematics.numeric import NumericMechanism

    design = parse_design(design_text)
    ell = 2.0 ** -level
    cells = int(round(4 / ell))
    pattern = pattern_for(design, ell, cells, cells)
    y = mechanism_deformation(pattern, NumericMechanism(design).state(0.3))
    y = y + 1e-2 * ell * np.random.default_rng(level).normal(size=y.shape)
    return System(pattern, BarHingeModel(), clamped=strip(pattern, 1)), y


def _case(design_text, level, repeat):
    """One (design, level) case in the current tree: prints one JSON line of timings."""
    import numpy as np

    from origami_sym.barhinge import kernels

    t = time.perf_counter()
    system, y = _system(design_text, level)
    setup = time.perf_counter() - t
    Yp = y.reshape(-1, 3)[system.panel_vertices]
    Yh = y.reshape(-1, 3)[system.hinge_vertices]
    params = (system.inv_lengths, system.ws, system.wb, system.Hs, system.Hb)
    n_panels, n_hinges = len(Yp), len(Yh)
    cases = [("panel kernel", lambda: kernels.panel(Yp, *params, check=False), n_panels),
             ("panel first-order kernel", lambda: kernels.panel_grad(Yp, *params, check=False), n_panels),
             ("hinge kernel", lambda: kernels.hinge(Yh, check=False), n_hinges),
             ("hinge first-order kernel", lambda: kernels.hinge_grad(Yh, check=False), n_hinges),
             ("System.energy", lambda: system.energy(y), n_panels),
             ("System.gradient", lambda: system.gradient(y), n_panels),
             ("System.derivatives", lambda: system.derivatives(y), n_panels)]
    out = {"panels": n_panels, "hinges": n_hinges, "vertices": system.n_vertices, "free_dofs": system.n_free,
           "nnz": system.nnz, "setup_seconds": setup, "rates": {}}
    for name, fn, n in cases:
        t = time.perf_counter()
        fn()
        first = time.perf_counter() - t
        wall = cpu = np.inf
        for _ in range(repeat):
            t, c = time.perf_counter(), time.process_time()
            fn()
            wall, cpu = min(wall, time.perf_counter() - t), min(cpu, time.process_time() - c)
        out["rates"][name] = {"elements": n, "wall_seconds": wall, "cpu_seconds": cpu, "first_call_seconds": first,
                              "per_second_wall": n / wall, "per_second_cpu": n / cpu}
    print(json.dumps(out))


def _stages(design_text, level, repeat):
    """CPU time of the stages of one System.derivatives call (this tree): prints one JSON line."""
    import numpy as np

    from origami_sym.barhinge import kernels
    from origami_sym.equilibrium.assembly import scatter_add
    from origami_sym.equilibrium.blocks import scatter

    system, y = _system(design_text, level)
    Yh = y.reshape(-1, 3)[system.hinge_vertices]
    pd, hd = system._gdofs
    state = {}

    def kernel_stage():
        Yp = system._panel_args(y)
        state["p"] = kernels.panel(Yp, system.inv_lengths, system.ws, system.wb, system.Hs, system.Hb, check=False)
        state["h"] = kernels.hinge(Yh, check=False, c1=1.0, c2=0.5)

    kernel_stage()
    kinds = system._pattern()
    n = 3 * system.n_vertices

    def hessian_scatter():
        sums = np.zeros(system._n_sums)
        scatter(kinds[0], state["p"][3], sums)
        scatter(kinds[1], state["h"][2], sums)

    stages = {
        "input checks (panel_corners_check, hinge_check)": lambda: (kernels.panel_corners_check(system._panel_args(y)),
                                                                     kernels.hinge_check(Yh)),
        "gathers + generated kernels (panel, 2 hinges/panel)": kernel_stage,
        "gradient and scale scatter": lambda: (scatter_add(pd, state["p"][2], n), scatter_add(hd, state["h"][1], n),
                                               scatter_add(pd, np.abs(state["p"][2]), n),
                                               scatter_add(hd, np.abs(state["h"][1]), n)),
        "Hessian scatter (3 x 3 vertex-pair blocks)": hessian_scatter,
        "full CSR gather": lambda: np.zeros(system._n_sums)[system._full_from_upper],
        "System.derivatives (all)": lambda: system.derivatives(y),
    }
    out = {}
    for name, fn in stages.items():
        fn()
        best = np.inf
        for _ in range(repeat):
            c = time.process_time()
            fn()
            best = min(best, time.process_time() - c)
        out[name] = {"cpu_seconds": best, "microseconds_per_panel": 1e6 * best / len(system.panel_vertices)}
    print(json.dumps(out))


def _run(tree, design, level, repeat, numba, what="_case"):
    env = dict(os.environ, PYTHONPATH=tree, OPENBLAS_NUM_THREADS="1", ORIGAMI_SYM_NUMBA="1" if numba else "0")
    code = (f"import sys; sys.path.insert(0, {ROOT!r} + '/benchmarks'); import assembly_rate as a; "
            f"a.{what}({DESIGNS[design]!r}, {level}, {repeat})")
    load = os.getloadavg()
    res = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, cwd=tree)
    if res.returncode:
        raise SystemExit(f"{tree} {design} 2^-{level} failed:\n{res.stderr}")
    row = json.loads(res.stdout.strip().splitlines()[-1])
    row["load_before"], row["load_after"] = list(load), list(os.getloadavg())
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--levels", type=int, nargs="*", default=[4, 5], help="none: only --stages")
    ap.add_argument("--designs", nargs="+", default=list(DESIGNS), choices=list(DESIGNS))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--stages", type=int, metavar="LEVEL",
                    help="also break one System.derivatives of this tree (numba) into its stages at this level (Miura)")
    ap.add_argument("--out", default=os.path.join(ROOT, "benchmarks", "results", "assembly_rate.json"))
    args = ap.parse_args(argv)
    from origami_sym.outputs import atomic_write_text

    with tempfile.TemporaryDirectory() as old_tree:
        archive = subprocess.run(["git", "-C", ROOT, "archive", OLD_COMMIT, "origami_sym", "generated"],
                                 capture_output=True, check=True).stdout
        subprocess.run(["tar", "-x", "-C", old_tree], input=archive, check=True)
        results = []
        for level in args.levels:
            for design in args.designs:
                for version, tree, numba in (("old", old_tree, False), ("new-numpy", ROOT, False), ("new-numba", ROOT, True)):
                    row = _run(tree, design, level, args.repeat, numba)
                    row.update(version=version, design=design, level=level)
                    results.append(row)
                    d = row["rates"]["System.derivatives"]
                    print(f"{version} {design} 2^-{level}: derivatives {d['per_second_cpu']:.3g} panels/s CPU, "
                          f"{d['per_second_wall']:.3g} wall (load {row['load_before'][0]:.1f})", flush=True)
        if args.stages is not None:
            stages = _run(ROOT, "miura", args.stages, args.repeat, True, "_stages")
            stages.update(level=args.stages, design="miura", version="new-numba")
    doc = {"machine": describe("numpy", "scipy", "numba"),
           "old_commit": OLD_COMMIT, "command": "PYTHONPATH=. python3 benchmarks/assembly_rate.py "
           + " ".join(argv if argv is not None else sys.argv[1:]), "results": results}
    if args.stages is not None:
        doc["stages"] = stages
    atomic_write_text(args.out, json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    main()
