"""origami-sym: symbolic-numeric derivation engine for parallelogram origami.

The specification is Xu, Tobasco & Plucinsky, "an effective plate theory for
parallelogram origami derived from bar-and-hinge elasticity"; equations are
cited by their LaTeX ``\\label`` (for example ``eq:MechConstruct1``).

The user API (``import origami_sym as osym``; :mod:`origami_sym.api`)::

    d = osym.design("miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)")   # or osym.miura(...), a TOML path
    lo, hi = osym.interval(d)                                       # Lemma A.1, eq:MVPreserve
    vals = osym.evaluate(d, ["nu", "K_u0"], theta)                  # dict of float64 arrays
    rep = osym.verify(d)                                            # rep.passed, rep.results
    mode = osym.soft_mode(d, kind="bend")                           # Appendix C
    study = osym.recovery_study(mode, levels=[3, 4, 5])             # Theorem 2.1
    mod = osym.generate(d, quantities=["K_u0"])                     # a loaded generated module

Names are resolved lazily (module ``__getattr__``), so ``import origami_sym`` and
``origami-sym --help`` stay fast. Layers, bottom to top (a module imports only from its own
layer and those below it; tests/test_layers.py enforces it, docs/architecture.md explains it)::

    version < errors < outputs < progress < algebra < designs < kinematics < tensors
    < identities < codegen < surface < barhinge < recovery < equilibrium < plate < atlas
    < testing < api < scenes < cli
"""

from origami_sym.version import __version__

_API = ("bending_hessians", "closed_form", "design", "design_summary", "eggbox", "estimate_recovery_memory",
        "evaluate", "generate", "Interval", "interval", "KINDS", "miura", "plate_summary", "quantity_names",
        "recovery_study", "relax", "sector_angles", "soft_mode", "soft_mode_report", "solve_plate", "sweep", "theta_values",
        "vectors", "verify", "VerifyReport", "write_soft_mode")


def __getattr__(name):
    if name in _API:
        from origami_sym import api

        return getattr(api, name)
    raise AttributeError(f"module 'origami_sym' has no attribute {name!r}")


def __dir__():
    return sorted([*globals(), *_API])


__all__ = ["__version__", *_API]
