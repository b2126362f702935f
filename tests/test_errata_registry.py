"""Every identity registered with an erratum is documented in docs/paper-errata.md, and for
the paper's Miura its printed form is false while the corrected form is proved (exact tier)."""

import pathlib

from origami_sym.identities import verify
from origami_sym.identities.runner import selected

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_every_erratum_documented():
    text = (ROOT / "docs" / "paper-errata.md").read_text()
    labels = {i.erratum for i in selected() if i.erratum}
    assert labels, "the registry records errata"
    for label in labels:
        assert label in text, label


def test_printed_false_corrected_true_for_miura(paper_miura):
    idents = [i for i in selected() if i.erratum and i.printed is not None and i.kind == "design"]
    corrected = verify(paper_miura, tier="exact", identities=idents)
    printed = verify(paper_miura, tier="exact", identities=idents, use_printed=True)
    assert corrected and all(r.status == "proved" for r in corrected), [(r.key, r.detail) for r in corrected]
    assert all(r.status == "false" for r in printed), [(r.key, r.status, r.detail) for r in printed]
