"""Identity objects and the global registry.

An identity is a named claim with its paper label and a *residual builder*: a
function returning quantities that must all vanish. Two kinds:

* ``kind="design"``: the residuals are elements of the design's quadratic tower
  (:class:`~origami_sym.algebra.tower.Elem`). Exact tier: each canonical form is
  zero. Because every tower level is a genuine quadratic field extension, a
  nonzero canonical form is a *disproof* (the residual vanishes at finitely many
  theta at most). Sampled tier: evaluated at random theta in the interval at 50
  digits and confirmed at 100 digits.
* ``kind="structural"``: the residuals are SymPy expressions in generic symbols
  (true for every design under the stated hypotheses). Exact tier: ``expand`` /
  ``cancel`` reduce them to 0. Sampled tier: random rational substitution of the
  free symbols at 50 and 100 digits.

Linear identities in free parameters (omega, kappa, tau, ...) are checked on a
basis of the parameter space; quadratic ones on all basis pairs (polarization),
so no free symbol ever has to enter the tower.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field


@dataclass
class Residuals:
    """What an identity's builder returns: named quantities that must vanish."""

    items: list  # list of (name, value): tower Elem (design) or SymPy expr (structural)
    symbols: tuple = ()  # free SymPy symbols of structural residuals, for the sampled tier
    sample_domain: Callable | None = None  # optional: symbol -> (lo, hi) for sampling


@dataclass(frozen=True)
class Identity:
    key: str  # short unique id, e.g. "lemma3.2-u"
    label: str  # paper label(s), e.g. "SignsLemma"
    statement: str  # what is proved, in words/formula
    kind: str  # "design" or "structural"
    build: Callable  # design identities: (graph) -> Residuals; structural: () -> Residuals
    method: str  # how the exact tier proves it
    erratum: str | None = None  # key in docs/paper-errata.md when the printed form is wrong
    printed: Callable | None = None  # residual builder of the printed (wrong) form, if any
    tags: tuple = field(default_factory=tuple)


IDENTITIES: dict = {}


class NotApplicable(ValueError):
    """Raised by a builder whose hypotheses the design does not meet (e.g. u.v = 0 only)."""


def identity(key, label, statement, kind, method, erratum=None, printed=None, tags=()):
    """Decorator registering a residual builder as an :class:`Identity`."""

    def register(build):
        if key in IDENTITIES:
            raise ValueError(f"identity {key} registered twice")
        IDENTITIES[key] = Identity(key, label, statement, kind, build, method, erratum, printed, tuple(tags))
        return build

    return register
