"""Designs: validated reference crease vectors and presets (lowest layer above algebra).

The names below are imported on first use (module ``__getattr__``), so a submodule without
SymPy (``designs.syntax``, read by ``origami-sym --help``) does not pull in the algebra.
"""

_SOURCES = {"Design": "origami_sym.designs.design", "eggbox": "origami_sym.designs.presets",
            "from_sector_angles": "origami_sym.designs.presets", "miura": "origami_sym.designs.presets",
            "vectors": "origami_sym.designs.presets"}


def __getattr__(name):
    if name in _SOURCES:
        import importlib

        return getattr(importlib.import_module(_SOURCES[name]), name)
    raise AttributeError(f"module 'origami_sym.designs' has no attribute {name!r}")


def __dir__():
    return sorted([*globals(), *_SOURCES])


__all__ = ["Design", "eggbox", "from_sector_angles", "miura", "vectors"]
