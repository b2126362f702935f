"""One design signature (issue 10 item 3): the generated header, the module constant, the
cache key and the reports all carry :func:`origami_sym.designs.signature.design_signature`."""

from __future__ import annotations

import pathlib

from origami_sym.api import design_summary
from origami_sym.codegen import load
from origami_sym.codegen.header import read_header
from origami_sym.codegen.spec import BUNDLED
from origami_sym.designs.parse import parse_design
from origami_sym.designs.signature import design_signature
from origami_sym.tensors import cache

GENERATED = pathlib.Path(__file__).resolve().parent.parent / "generated"


def test_generated_headers_and_reports_carry_the_same_signature():
    for slug, (text, _) in BUNDLED.items():
        d = parse_design(text)
        sig = design_signature(d)
        assert read_header(GENERATED / f"{slug}.py")["design-signature"] == f"sha256:{sig}"
        assert load(slug, GENERATED).DESIGN_SIGNATURE == sig
        assert design_summary(d)["signature"] == sig


def test_the_signature_is_of_the_parsed_design_not_its_text():
    a = parse_design("miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)")
    b = parse_design("miura(l=2/2,   w=1, alpha=4*pi/6, fold=pi/6)")  # other text, same numbers
    c = parse_design("miura(l=1, w=1, alpha=2*pi/3, fold=pi/5)")
    assert design_signature(a) == design_signature(b) != design_signature(c)
    assert cache.design_key(a, None) == cache.design_key(b, None) != cache.design_key(c, None)
