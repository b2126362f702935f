"""A tiny printer for kernel lines that run on float64 arrays AND on mpmath numbers.

Printed code uses only ``+ - * / **`` (small integer powers), ``sin``, ``sqrt`` and
``pos`` (bound per call from NumPy or mpmath), named constants and integer or dyadic
literals (exact in binary, hence exact for mpmath too). The opaque functions of
:mod:`origami_sym.kinematics.symbolic` print as

* ``HalfSin(theta, a)`` -> ``sin(((theta - a_h) - a_l)*0.5)`` with a = a_h + a_l + 2 pi k
  (double-double split, sign (-1)^k), so theta - a is exact near a;
* ``HalfCos(theta, a)`` -> the same with the angle a - pi (accurate where it vanishes);
* ``SqrtPos(x)`` -> ``sqrt(pos(x))``.

Anything else (a Float, a non-dyadic Rational, another function) is refused: the generator
lifts those into named constants beforehand.
"""

from __future__ import annotations

from sympy.printing.precedence import PRECEDENCE
from sympy.printing.str import StrPrinter


def is_dyadic(q) -> bool:
    return q.is_Rational and (q.q & (q.q - 1)) == 0 and q.q <= 2 ** 30 and abs(q.p) < 2 ** 53


class KernelPrinter(StrPrinter):
    """Prints the prelude (theta-free) lines; HalfSin/HalfCos/SqrtPos via _print_<class name>.

    ``angles``: angle Symbol -> (sign_c, name_h, name_l, sign_cpi, name_pi_h, name_pi_l)."""

    printmethod = "_kernelcode"

    def __init__(self, angles, rationals=None):
        super().__init__({"order": None})
        self.angles = angles
        self.rationals = rationals or {}  # non-dyadic Rational -> constant name

    def _print_Float(self, expr):
        raise TypeError(f"a Float reached the kernel printer: {expr}")

    def _print_Rational(self, expr):
        if abs(expr) in self.rationals:
            name = self.rationals[abs(expr)]
            return name if expr > 0 else f"(-{name})"
        if not is_dyadic(expr):
            raise TypeError(f"a non-dyadic Rational reached the kernel printer: {expr}")
        return super()._print_Rational(expr)

    def _ipow(self, s, n):
        if n < 0:
            return f"(1/{self._ipow(s, -n)})" if n != -1 else f"(1/{s})"
        if n == 1:
            return s
        if n == 2:
            return f"{s}**2"
        if n == 3:
            return f"({s}**2*{s})"
        if n == 4:
            return f"({s}**2)**2"
        return f"{s}**{n}"

    def _print_Pow(self, expr, rational=False):
        b, e = expr.args
        if not (e.is_Rational and e.q in (1, 2)):
            raise TypeError(f"unsupported power in kernel code: {expr}")
        if e.q == 2:
            return self._ipow(f"sqrt({self._print(b)})", int(e.p))
        return self._ipow(self.parenthesize(b, PRECEDENCE["Pow"], strict=True), int(e.p))

    def _shift(self, th, sign, h, lo):
        core = f"sin((({self._print(th)} - {h}) - {lo})*0.5)"
        return core if sign > 0 else f"(-{core})"

    def _print_HalfSin(self, expr):
        th, a = expr.args
        s, h, lo, _, _, _ = self.angles[a]
        return self._shift(th, s, h, lo)

    def _print_HalfCos(self, expr):
        th, a = expr.args
        _, _, _, s, h, lo = self.angles[a]
        return self._shift(th, s, h, lo)

    def _print_SqrtPos(self, expr):
        return f"sqrt(pos({self._print(expr.args[0])}))"

    def _print_Function(self, expr):
        raise TypeError(f"unsupported function in kernel code: {expr.func}")

    def emptyPrinter(self, expr):
        raise TypeError(f"cannot print {expr!r} as kernel code")


def angle_names(index):
    """Names of the four double-double constants of angle number ``index``."""
    return f"a{index}h", f"a{index}l", f"a{index}ph", f"a{index}pl"


__all__ = ["KernelPrinter", "angle_names", "is_dyadic"]
