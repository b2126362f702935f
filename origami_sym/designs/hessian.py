"""The bending Hessian DD Phi_bend(0) of a panel (eq:EbendUgly): one parser, one validation.

Every command that takes a Hessian (``eval``, ``generate``, ``soft-mode``, ``recovery`` and
their API functions) reads it here. The same ``H11,H12,H22`` is used for all four panels. The
bending energy Phi_bend is a quadratic form in the two panel bending angles, so its Hessian
must be symmetric (by construction: one H12) and positive semidefinite; an indefinite one
makes the energy unbounded below and the moduli b_i of eq:bendingModuli meaningless.
"""

from __future__ import annotations

import sympy as sp

from origami_sym.errors import ParseError

_DIGITS = 50  # sign test precision for entries whose sign SymPy cannot decide symbolically


def _nonnegative(expr) -> bool:
    decided = sp.sympify(expr).is_nonnegative
    if decided is not None:
        return bool(decided)
    return bool(sp.N(expr, _DIGITS) >= 0)


def parse_hessian(spec, what="--bending-hessian"):
    """``(H11, H12, H22)`` as exact SymPy numbers, or None for the default (1, 0, 1).

    ``spec`` is None, a string ``"H11,H12,H22"`` of safe expressions (``"2,1/2,1"``) or a
    sequence of three numbers or expression strings. Raises :class:`ParseError` naming
    ``what`` when it is not three finite reals forming a positive semidefinite matrix.
    """
    from origami_sym.designs.parse import parse_expression

    if spec is None:
        return None
    if isinstance(spec, str):
        parts = spec.split(",")
    else:
        try:
            parts = list(spec)
        except TypeError:
            raise ParseError(f"{what} takes H11,H12,H22 (three numbers), got {spec!r}") from None
    if len(parts) != 3:
        raise ParseError(f"{what} takes H11,H12,H22 (three comma-separated numbers), got '{spec}'")
    values = []
    for part in parts:
        try:
            values.append(parse_expression(part) if isinstance(part, str) else _number(part))
        except ParseError as exc:
            raise ParseError(f"{what} entry '{part}': {exc}") from None
    h11, h12, h22 = values
    # PSD 2x2: both diagonal entries and the determinant nonnegative (H11 >= 0 and det >= 0 alone
    # admit H11 = 0 > H22)
    if not (_nonnegative(h11) and _nonnegative(h22) and _nonnegative(h11 * h22 - h12**2)):
        text = spec if isinstance(spec, str) else ",".join(map(str, parts))
        raise ParseError(f"{what} {text} is not a symmetric positive semidefinite 2x2 matrix "
                         "(need H11 >= 0, H22 >= 0 and H11*H22 - H12^2 >= 0)")
    return tuple(values)


def _number(value):
    from origami_sym.designs.parse import parse_expression

    if isinstance(value, bool) or not isinstance(value, (int, float, sp.Expr)):
        raise ParseError(f"expected a number, got {type(value).__name__}")
    if isinstance(value, float):
        return parse_expression(repr(value))
    expr = sp.sympify(value)
    if not expr.is_number or expr.is_real is False or not expr.is_finite:
        raise ParseError(f"{value} is not a finite real number")
    return expr


def hessian_text(values) -> str | None:
    """The canonical ``H11,H12,H22`` text of parsed values (None for the default)."""
    return None if values is None else ",".join(sp.sstr(v) for v in values)


__all__ = ["hessian_text", "parse_hessian"]
