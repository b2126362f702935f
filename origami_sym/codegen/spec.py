"""What a generated module is made from: :class:`ModuleSpec`, the bundled designs, the input hash.

The spec is the whole input of the generator (design, quantity list, Hessians); together with
:data:`GENERATOR_VERSION` and the SymPy version it determines the output byte for byte.
"""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass, field

from origami_sym.codegen.quantities import DEFAULT_QUANTITIES, check_names

GENERATOR_VERSION = "1.0"

# slug -> (DESIGN text, description)
BUNDLED = {
    "miura": ("miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)", "the paper's Miura vertex (eq:ExamplesBravParam)"),
    "eggbox": ("eggbox(l=1, w=1, alpha=2*pi/3)", "the paper's Eggbox vertex (symmetric reference state)"),
    "generic": ("vectors(t1=[1, -1/2, 0], t2=[1/3, 1, 1/2], t3=[-1, -1/2, 0], t4=[0, -1, 1/2])",
                "a generic non-orthogonal design (u0.v0 = 2/3), rational entries"),
}

SLUG = re.compile(r"[A-Za-z_][A-Za-z0-9_]{0,63}")  # a module name: a bounded Python identifier


@dataclass(frozen=True)
class ModuleSpec:
    """What one generated module contains: the design (DESIGN syntax), quantities, Hessians."""

    slug: str
    design: str
    quantities: tuple = DEFAULT_QUANTITIES
    hessian: str | None = None  # "H11,H12,H22" for all four panels, None = default

    def __post_init__(self):
        if not SLUG.fullmatch(self.slug):
            raise ValueError(f"module name {self.slug[:80]!r} must be a Python identifier "
                             "([A-Za-z_][A-Za-z0-9_]*, at most 64 characters)")
        check_names(list(self.quantities))


@dataclass
class GeneratedModule:
    spec: ModuleSpec
    source: str
    derived: list  # graph nodes derived for it, in order
    stats: dict = field(default_factory=dict)

    @property
    def filename(self):
        return f"{self.spec.slug}.py"


@dataclass(frozen=True)
class GeneratedFile:
    """A generated file that is not a per-design module (element kernels, parametric kernels):
    written and checked beside the modules, by its own generator."""

    filename: str
    source: str


def bundled_specs(quantities=None):
    return [ModuleSpec(slug, text, tuple(quantities or DEFAULT_QUANTITIES)) for slug, (text, _) in BUNDLED.items()]


def input_hash(spec: ModuleSpec, design) -> str:
    """sha256 of the design signature (:func:`origami_sym.designs.signature.design_signature`:
    the parsed design, not the text it was typed as), quantity list, Hessians, generator version."""
    from origami_sym.designs.signature import design_signature

    payload = {
        "generator": GENERATOR_VERSION,
        "design": design_signature(design),
        "quantities": list(spec.quantities),
        "hessian": spec.hessian,
    }
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()
