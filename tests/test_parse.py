"""Tests for origami_sym.designs.parse: safe DESIGN strings and TOML design files."""

import ast
import inspect

import pytest
import sympy as sp

from origami_sym.designs import parse as parse_module
from origami_sym.designs import presets
from origami_sym.designs.parse import DESIGN_SYNTAX_HELP, parse_design, parse_expression
from origami_sym.errors import DesignError, ParseError

pi = sp.pi
S2 = sp.sqrt(2) / 2
EGGBOX_VECTORS = ([S2, 0, S2], [0, S2, -S2], [-S2, 0, S2], [0, -S2, -S2])


def same_vectors(a, b):
    assert len(a.t_r) == len(b.t_r) == 4
    for ta, tb in zip(a.t_r, b.t_r):
        assert ta.shape == tb.shape == (3, 1)
        for x, y in zip(ta, tb):
            assert x == y or sp.simplify(x - y) == 0, (x, y)
    return True


def same_outcome(text, build):
    """parse_design(text) and build() give the same design, or the same DesignError."""
    try:
        expected = build()
    except DesignError as exc:
        with pytest.raises(DesignError) as info:
            parse_design(text)
        assert not isinstance(info.value, ParseError)
        assert str(info.value) == str(exc)
        return
    assert same_vectors(parse_design(text), expected)


# --- the four forms ---------------------------------------------------------------


def test_miura_keywords_match_builder():
    d = parse_design("miura(l=1, w=1, alpha=2*pi/3, fold=pi/6)")
    assert same_vectors(d, presets.miura(1, 1, 2 * pi / 3, pi / 6))
    assert d.label == "miura" and d.exact


def test_miura_positional_and_nondefault_values():
    d = parse_design("miura(2, 3/2, 3*pi/5, pi/4)")
    assert same_vectors(d, presets.miura(2, sp.Rational(3, 2), 3 * pi / 5, pi / 4))
    # and it really differs from the default Miura
    assert d.t_r != presets.miura().t_r


def test_miura_defaults_are_the_builder_defaults():
    assert same_vectors(parse_design("miura()"), presets.miura())
    assert same_vectors(parse_design("miura(alpha=2*pi/3)"), presets.miura())


def test_eggbox_symmetric_and_with_fold():
    d = parse_design("eggbox(l=1, w=1, alpha=2*pi/3)")
    assert same_vectors(d, presets.eggbox(1, 1, 2 * pi / 3))
    assert [list(t) for t in d.t_r] == [list(v) for v in EGGBOX_VECTORS]
    same_outcome("eggbox(alpha=2*pi/3, fold=pi/3)", lambda: presets.eggbox(alpha=2 * pi / 3, fold=pi / 3))


def test_vectors_check_and_auto():
    text = "vectors(t1=[sqrt(2)/2, 0, sqrt(2)/2], t2=[0, sqrt(2)/2, -sqrt(2)/2], " \
           "t3=[-sqrt(2)/2, 0, sqrt(2)/2], t4=[0, -sqrt(2)/2, -sqrt(2)/2])"
    assert same_vectors(parse_design(text), presets.vectors(*EGGBOX_VECTORS))
    tilted = ([1, 1, 1], [-1, 1, -1], [-1, -1, 1], [1, -1, -1])
    d = parse_design('vectors([1, 1, 1], (-1, 1, -1), [-1, -1, 1], [1, -1, -1], "auto")')
    assert same_vectors(d, presets.vectors(*tilted, frame="auto"))
    assert d.parameters["frame"] == "auto"
    assert parse_design(text[:-1] + ', frame="check")').parameters["frame"] == "check"


def test_sector_angles_matches_generic_builder():
    d = parse_design("sector_angles(angles=[pi/2, pi/2, pi/2, 3*pi/5], lengths=[1,1,1,1], fold=pi/5, branch=1)")
    expected = presets.from_sector_angles([pi / 2, pi / 2, pi / 2, 3 * pi / 5], (1, 1, 1, 1), pi / 5, 1)
    assert same_vectors(d, expected)
    assert d.label == "generic"


def test_sector_angles_branch_is_passed_through():
    angles = [2 * pi / 3, 2 * pi / 3, pi / 3, pi / 3]
    same_outcome("sector_angles([2*pi/3, 2*pi/3, pi/3, pi/3], [1, 1, 1, 1], pi/6, -1)",
                 lambda: presets.from_sector_angles(angles, (1, 1, 1, 1), pi / 6, -1))
    same_outcome("sector_angles(angles=[2*pi/3, 2*pi/3, pi/3, pi/3])",
                 lambda: presets.from_sector_angles(angles))


# --- expressions ------------------------------------------------------------------


def test_division_stays_exact():
    x = parse_expression("1/3")
    assert isinstance(x, sp.Rational) and x == sp.Rational(1, 3)
    assert parse_expression("2**-3") == sp.Rational(1, 8)
    assert parse_expression("Rational(2, 6)") == sp.Rational(1, 3)


def test_expression_whitelist_values():
    assert parse_expression("-pi/2 + +E") == -pi / 2 + sp.E
    assert parse_expression("atan(1)") == pi / 4
    assert parse_expression("sqrt(8)") == 2 * sp.sqrt(2)
    assert parse_expression("cos(pi/3) + sin(pi/6) + tan(pi/4)") == 2
    assert parse_expression("asin(1) - acos(0)") == 0
    assert parse_expression("(1 + 2) * 3 - 4") == 5


def test_float_literal_makes_design_inexact():
    assert isinstance(parse_expression("0.5"), sp.Float)
    d = parse_design("miura(alpha=2.0943951023931953)")
    assert not d.exact
    assert parse_design("miura(alpha=2*pi/3)").exact


# --- rejections -------------------------------------------------------------------

REJECTED = [
    ("__import__('os')", ["unknown design", "'__import__'", "column 0"]),
    ("miura(l=__import__('os'))", ["unknown function '__import__'", "column 8", "allowed: sqrt, sin"]),
    ("os.system('x')", ["attribute access", "column 0"]),
    ("miura(l=os.sep)", ["attribute access", "column 8"]),
    ("miura(l=1)[0]", ["subscript", "column 0"]),
    ("miura(l=[1][0])", ["subscript"]),
    ("lambda: 1", ["lambda"]),
    ("miura(l=(lambda: 1)())", ["lambda"]),
    ("miura(l=[x for x in [1]])", ["comprehension"]),
    ("miura(alfa=1)", ["unknown argument 'alfa' for miura", "expected l, w, alpha, fold", "did you mean 'alpha'"]),
    ("miuraa()", ["unknown design 'miuraa'", "did you mean 'miura'?"]),
    ("miura(**{'l': 1})", ["'**'", "not allowed"]),
    ("miura(*[1, 2])", ["'*' unpacking"]),
    ("miura(l=9**9**9)", ["exponent", "1000"]),
    ("miura(l=2**1001)", ["exponent"]),
    ("miura(l=(2**1000)**1000)", ["power", "bits"]),
    ("miura(l=" + "1" * 150 + ")", ["integer literal", "100 digits"]),
    ("vectors(t1=[1,2])", ["'t1'", "2 component", "exactly 3"]),
    ("vectors(t1=[1,0,0], t2=[0,1,0], t3=[-1,0,0])", ["missing", "t4"]),
    ("vectors(t1=1, t2=[0,1,0], t3=[-1,0,0], t4=[0,-1,0])", ["'t1'", "list of 3"]),
    ("miura(l=1/0)", ["argument 'l'", "not finite"]),
    ("miura(fold=0**-1)", ["argument 'fold'", "not finite"]),
    ("miura(l=Rational(1, 0))", ["argument 'l'", "not finite"]),
    ("miura(l=sqrt(-1))", ["argument 'l'", "not a real number"]),
    ("miura(l=1e400)", ["float literal", "not finite"]),
    ("miura(l=", ["syntax error", "column"]),
    ("miura(l=1,, w=2)", ["syntax error"]),
    ("", ["empty"]),
    ("miura(l='a')", ["string", "frame"]),
    ('vectors([1,0,1], [0,1,-1], [-1,0,1], [0,-1,-1], frame="rotate")', ["'frame'", '"check" or "auto"']),
    ("miura(l=True)", ["constant True"]),
    ("miura(l=x)", ["unknown name 'x'", "allowed: pi, E"]),
    ("miura(l=sqrt)", ["must be called"]),
    ("miura(l=sqrt(2, 3))", ["'sqrt'", "1 argument"]),
    ("miura(l=sqrt(x=2))", ["keyword"]),
    ("miura(l=Rational(1.5))", ["Rational", "integers or fractions"]),
    ("miura(l=7//2)", ["not allowed", "+ - * / **"]),
    ("miura(l=~1)", ["not allowed"]),
    ("miura(l=1 if 1 else 2)", ["not allowed"]),
    ("miura(l=1 < 2)", ["not allowed"]),
    ("miura(l=[1, 2, 3])", ["list", "vector argument"]),
    ("miura(1, 2, 3, 4, 5)", ["at most 4 positional"]),
    ("miura(1, l=2)", ["'l'", "given twice"]),
    ("miura(l=1, l=2)", ["given twice"]),
    ("miura", ["needs parentheses"]),
    ("1 + 2", ["expected a design call"]),
    ("sector_angles(lengths=[1, 1, 1, 1])", ["missing", "angles"]),
    ("sector_angles(angles=[1, 1, 1])", ["'angles'", "3 component"]),
    ("sector_angles(angles=[1, 1, 1, 1], branch=1/2)", ["'branch'", "integer"]),
    ("miura(l=" + "-" * 5000 + "1)", ["nested"]),
    ("miura(l=1\x00)", ["null bytes"]),
]


@pytest.mark.parametrize("text, words", REJECTED)
def test_rejections_are_parse_errors_with_clear_messages(text, words):
    with pytest.raises(ParseError) as info:
        parse_design(text)
    for word in words:
        assert word in str(info.value), (word, str(info.value))


def test_overlong_input_rejected():
    text = "miura(l=" + "+".join(["1"] * 10_000) + ")"  # ~20k characters
    assert len(text) > 20_000 - 100
    with pytest.raises(ParseError, match="limit is 10000"):
        parse_design(text)
    with pytest.raises(ParseError, match="limit is 10000"):
        parse_expression("1" + "+1" * 10_000)


def test_parse_expression_rejections():
    for text, word in [("1/0", "not finite"), ("os.system('x')", "attribute access"),
                       ("[1, 2]", "list"), ("'pi'", "string"), ("10**1001", "exponent")]:
        with pytest.raises(ParseError, match=word):
            parse_expression(text)
    with pytest.raises(ParseError):
        parse_expression(3)


def test_no_eval_exec_or_sympify_in_parser():
    tree = ast.parse(inspect.getsource(parse_module))
    called = {n.func.id if isinstance(n.func, ast.Name) else getattr(n.func, "attr", None)
              for n in ast.walk(tree) if isinstance(n, ast.Call)}
    assert not called & {"eval", "exec", "sympify", "parse_expr", "compile", "S"}


# --- builder errors propagate unchanged ---------------------------------------------


def test_invalid_geometry_is_design_error_not_parse_error():
    with pytest.raises(DesignError) as info:
        parse_design("vectors(t1=[1,0,0], t2=[0,1,0], t3=[-1,0,0], t4=[0,-1,0])")
    assert not isinstance(info.value, ParseError)
    assert info.value.condition == "eq:tangentsConstraints"


def test_builder_range_errors_propagate():
    with pytest.raises(DesignError) as info:
        parse_design("miura(fold=0)")
    assert not isinstance(info.value, ParseError)
    with pytest.raises(DesignError, match="branch"):
        parse_design("sector_angles(angles=[pi/2, pi/2, pi/2, pi/2], branch=2)")


# --- TOML files ---------------------------------------------------------------------


def write(tmp_path, text, name="design.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_toml_preset_miura(tmp_path):
    path = write(tmp_path, 'preset = "miura"\n[parameters]\nl = 1\nw = 1\nalpha = "2*pi/3"\nfold = "pi/6"\n')
    d = parse_design(path)
    assert same_vectors(d, presets.miura(1, 1, 2 * pi / 3, pi / 6)) and d.exact
    assert same_vectors(parse_design("  " + path + "  "), d)


def test_toml_preset_eggbox_and_sector_angles(tmp_path):
    egg = write(tmp_path, 'preset = "eggbox"\n[parameters]\nalpha = "2*pi/3"\n', "egg.toml")
    assert same_vectors(parse_design(egg), presets.eggbox(alpha=2 * pi / 3))
    gen = write(tmp_path, 'preset = "sector_angles"\n[parameters]\n'
                'angles = ["2*pi/3", "2*pi/3", "pi/3", "pi/3"]\nlengths = [1, 1, 1, 1]\nfold = "pi/6"\nbranch = 1\n',
                "gen.toml")
    assert same_vectors(parse_design(gen),
                        presets.from_sector_angles([2 * pi / 3, 2 * pi / 3, pi / 3, pi / 3], fold=pi / 6))


def test_toml_vectors(tmp_path):
    path = write(tmp_path, '[vectors]\nt1 = ["sqrt(2)/2", 0, "sqrt(2)/2"]\nt2 = [0, "sqrt(2)/2", "-sqrt(2)/2"]\n'
                 't3 = ["-sqrt(2)/2", 0, "sqrt(2)/2"]\nt4 = [0, "-sqrt(2)/2", "-sqrt(2)/2"]\nframe = "check"\n')
    d = parse_design(path)
    assert same_vectors(d, presets.vectors(*EGGBOX_VECTORS))
    assert d.exact


def test_toml_float_is_inexact_and_int_exact(tmp_path):
    path = write(tmp_path, 'preset = "miura"\n[parameters]\nalpha = 2.0943951023931953\nl = 2\n')
    d = parse_design(path)
    assert not d.exact
    assert d.parameters["l"] == "2"


def test_toml_missing_file(tmp_path):
    with pytest.raises(ParseError, match="design file not found"):
        parse_design(str(tmp_path / "nope.toml"))


@pytest.mark.parametrize("text, words", [
    ("preset = \"miura\"\n[parameters\nl = 1\n", ["invalid TOML"]),
    ("preset = \"miuraa\"\n", ["'preset'", "did you mean 'miura'"]),
    ("preset = 3\n", ["'preset'"]),
    ("[parameters]\nl = 1\n", ["missing key 'preset'"]),
    ("preset = \"miura\"\n[parameters]\nalfa = \"pi/2\"\n", ["'parameters.alfa'", "unknown argument 'alfa'"]),
    ("preset = \"miura\"\n[parameters]\nalpha = \"__import__('os')\"\n", ["'parameters.alpha'", "__import__"]),
    ("preset = \"miura\"\n[parameters]\nl = \"1/0\"\n", ["'parameters.l'", "not finite"]),
    ("preset = \"miura\"\n[parameters]\nl = inf\n", ["'parameters.l'", "not finite"]),
    ("preset = \"miura\"\n[parameters]\nl = true\n", ["'parameters.l'", "boolean"]),
    ("preset = \"miura\"\nparameters = 3\n", ["'parameters' must be a table"]),
    ("preset = \"sector_angles\"\n", ["missing", "angles"]),
    ("[vectors]\nt1 = [1, 0, 1]\nt2 = [0, 1, -1]\nt3 = [-1, 0, 1]\n", ["missing", "t4"]),
    ("[vectors]\nt1 = [1, 0]\nt2 = [0, 1, -1]\nt3 = [-1, 0, 1]\nt4 = [0, -1, -1]\n", ["'vectors.t1'", "exactly 3"]),
    ("[vectors]\nt1 = [1, 0, 1]\nt2 = [0, 1, -1]\nt3 = [-1, 0, 1]\nt4 = [0, -1, -1]\nframe = \"x\"\n",
     ["'vectors.frame'"]),
    ("preset = \"miura\"\n[vectors]\nt1 = [1, 0, 1]\n", ["not both"]),
    ("presett = \"miura\"\n", ["unknown key", "presett"]),
])
def test_toml_errors_name_file_and_key(tmp_path, text, words):
    path = write(tmp_path, text)
    with pytest.raises(ParseError) as info:
        parse_design(path)
    message = str(info.value)
    assert path in message
    for word in words:
        assert word in message, (word, message)


def test_toml_invalid_geometry_is_design_error(tmp_path):
    path = write(tmp_path, "[vectors]\nt1 = [1, 0, 0]\nt2 = [0, 1, 0]\nt3 = [-1, 0, 0]\nt4 = [0, -1, 0]\n")
    with pytest.raises(DesignError) as info:
        parse_design(path)
    assert not isinstance(info.value, ParseError)


def test_help_text_mentions_every_form():
    for word in ("miura(", "eggbox(", "vectors(", "sector_angles(", ".toml", "frame", "1/3"):
        assert word in DESIGN_SYNTAX_HELP
    assert len(DESIGN_SYNTAX_HELP.splitlines()) > 3
