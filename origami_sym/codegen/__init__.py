"""Code generation: fast NumPy modules (and mpmath twins) of the derived quantities.

``origami-sym generate [DESIGN ...] [--quantity NAME ...] [--check]`` (or
``python -m origami_sym generate``) writes ``generated/<slug>.py``; ``load(slug)`` imports
one without importing SymPy. The generator itself (:mod:`origami_sym.codegen.generator`)
needs SymPy and is imported lazily: ``from origami_sym.codegen import generate`` works,
but ``import origami_sym.codegen`` alone (as used by ``load``) stays light.
"""

from origami_sym.codegen.loader import available, find, load, search_path

_LAZY = {
    "generate": "generator", "write": "generator", "diff": "generator", "ModuleSpec": "generator",
    "GeneratedModule": "generator", "BUNDLED": "generator", "bundled_specs": "generator",
    "GENERATOR_VERSION": "generator", "read_header": "generator", "spec_from_header": "generator",
    "catalogue": "quantities", "DEFAULT_QUANTITIES": "quantities",
}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f"origami_sym.codegen.{_LAZY[name]}"), name)
    raise AttributeError(f"module 'origami_sym.codegen' has no attribute {name!r}")


__all__ = ["available", "find", "load", "search_path", *_LAZY]
