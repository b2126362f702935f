"""Designs: validated reference crease vectors and presets (lowest layer above algebra)."""

from origami_sym.designs.design import Design
from origami_sym.designs.presets import eggbox, from_sector_angles, miura, vectors

__all__ = ["Design", "eggbox", "from_sector_angles", "miura", "vectors"]
