"""The DESIGN syntax as users read it (``origami-sym --help``): text only, no SymPy, so the
command line can print its help without importing the algebra (tests/test_startup_imports.py)."""

DESIGN_SYNTAX_HELP = """\
DESIGN is one of
  miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)
  eggbox(l=1, w=1, alpha=2*pi/3)                     (optional fold=...)
  vectors(t1=[..], t2=[..], t3=[..], t4=[..])        (optional frame="auto" | "check")
  sector_angles(angles=[a12, a23, a34, a41], lengths=[1, 1, 1, 1], fold=pi/6, branch=1)
  path/to/design.toml   (preset = "miura" + [parameters], or a [vectors] table)
Numbers: integers, fractions (1/3 stays exact), pi, E, + - * / **,
sqrt sin cos tan asin acos atan Rational. A float literal (0.5) makes the design inexact."""


__all__ = ["DESIGN_SYNTAX_HELP"]
