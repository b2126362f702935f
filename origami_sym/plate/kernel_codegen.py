"""``generated/plate_weak_form.py`` as a generated file of ``origami-sym generate [--check]``.

Regenerating derives the density and its derivatives with SymPy (about 4 s of CPU: the chain rule
over intermediates, :func:`origami_sym.plate.weak_form.derive`), so
:func:`up_to_date` first offers the cheap test of the recorded input hash
(:func:`origami_sym.plate.weak_form.input_hash`: kernel version, SymPy version, the derivation's
source); ``generate --check`` then regenerates and compares the text byte for byte.
"""

from __future__ import annotations

import pathlib

from origami_sym.plate.weak_form import FILENAME, generate_source, input_hash

__all__ = ["FILENAME", "generated_file", "recorded_hash", "up_to_date"]


def generated_file():
    """The kernel module as a :class:`~origami_sym.codegen.spec.GeneratedFile`."""
    from origami_sym.codegen.spec import GeneratedFile

    return GeneratedFile(FILENAME, generate_source())


def recorded_hash(path) -> str | None:
    try:
        with open(path, encoding="utf-8") as fh:
            for _ in range(8):
                line = fh.readline()
                if line.startswith("# input-hash: sha256:"):
                    return line.split(":", 2)[2].strip()
    except FileNotFoundError:
        return None
    return None


def up_to_date(directory) -> bool:
    """Does ``directory``'s kernel record the input hash of the current derivation?"""
    return recorded_hash(pathlib.Path(directory) / FILENAME) == input_hash()
