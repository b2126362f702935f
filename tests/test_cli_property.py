"""Property: any command line built from the DESIGN builders and the options either succeeds or
fails with exactly one line on stderr and exit status 2 - never a traceback (issue 11).

Seeded (``derandomize=True``) with a bounded number of examples so the suite stays fast and
reproducible; the designs are random and may be invalid (coplanar creases, overlapping
panels, folds out of range), the options random and may be out of range.
"""

import pytest

hypothesis = pytest.importorskip("hypothesis")  # declared in the test extra
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from origami_sym.cli import main  # noqa: E402

PROFILE = settings(derandomize=True, max_examples=25, deadline=None, database=None,
                   suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

# hypothesis favours the first entries. Float lengths are left out while a float design takes
# ~100 s to parse (issue 11, "float designs are 30x slower"); vectors still get a float shift.
LENGTHS = ["1", "1/2", "3/2", "2", "sqrt(2)", "-1", "0"]


def angle(lo=0, hi=12):
    """k pi / 12 (k = 0 or 12 is degenerate): the exact angles of the presets and beyond, the
    usual ones first (hypothesis favours early entries, and shrinks towards them)."""
    order = [8, 4, 9, 3, 10, 2, 7, 5, 11, 1, 6, 0, 12]
    return st.sampled_from([f"{k}*pi/12" for k in order if lo <= k <= hi])


GENERIC = [[1, "-1/2", 0], ["1/3", 1, "1/2"], [-1, "-1/2", 0], [0, -1, "1/2"]]  # tests/conftest.py


@st.composite
def designs(draw):
    """Mostly admissible designs near the presets and the generic one, some not (and garbage)."""
    builder = draw(st.sampled_from(["miura", "miura", "eggbox", "vectors", "vectors", "sector_angles", "nonsense"]))
    length = st.sampled_from(LENGTHS)
    if builder == "miura":
        return f"miura(l={draw(length)}, w={draw(length)}, alpha={draw(angle(1, 11))}, fold={draw(angle())})"
    if builder == "eggbox":
        fold = f", fold={draw(angle(1, 11))}" if draw(st.booleans()) else ""
        return f"eggbox(l={draw(length)}, alpha={draw(angle(5, 12))}{fold})"
    if builder == "vectors":
        shift = st.sampled_from(["", "+1/10", "-1/7", "+1/3", "+0.05"])
        vecs = [f"[{', '.join(f'{x}{draw(shift)}' for x in t)}]" for t in GENERIC]
        frame = ', frame="auto"' if draw(st.booleans()) else ""
        return f"vectors(t1={vecs[0]}, t2={vecs[1]}, t3={vecs[2]}, t4={vecs[3]}{frame})"
    if builder == "sector_angles":
        angles = ", ".join(draw(angle(2, 10)) for _ in range(4))
        return f"sector_angles(angles=[{angles}], fold={draw(angle(1, 11))}, branch={draw(st.sampled_from([1, -1]))})"
    return draw(st.sampled_from(["miura(", "miura(l=)", "__import__('os')", "miura(l=1e400)", "eggbox(alpha=pi/0)",
                                 "miura(alpha=[1, 2])", "vectors(t1=[1, 0])", "nosuch()"]))


@st.composite
def command_lines(draw, tmp):
    d = draw(designs())
    command = draw(st.sampled_from(["eval", "interval", "soft-mode", "recovery"]))
    if command == "interval":
        return ["interval", d] + (["--json"] if draw(st.booleans()) else [])
    if command == "eval":
        thetas = [draw(st.sampled_from(["0", "-pi/12", "1/5", "pi/3", "-0.3", "3", "pi/0"]))
                  for _ in range(draw(st.integers(1, 3)))]
        names = draw(st.lists(st.sampled_from(["nu", "u", "norm_v", "V_123", "A", "gamma", "interval"]),
                              min_size=1, max_size=3, unique=True))
        if draw(st.integers(0, 9)) == 9:
            names.append("nuu")
        return (["eval", d, "--theta", *thetas, "-q", *names] + (["--json"] if draw(st.booleans()) else [])
                + (["--outside", "nan"] if draw(st.booleans()) else []))
    if command == "soft-mode":
        n = [str(draw(st.sampled_from([5, 7, 9, 11, 2, -1]))) for _ in range(2)]
        argv = ["soft-mode", d, "--kind", draw(st.sampled_from(["bend", "twist", "mixed"])), "--out",
                str(tmp / "mode"), "--n", *n, "--no-figure"]
        if draw(st.booleans()):
            argv += ["--rtol", draw(st.sampled_from(["1e-10", "nan", "0", "1e-3"]))]
        if draw(st.booleans()):
            argv += ["--kappa0", draw(st.sampled_from(["0.1", "-0.2", "1/4", "nan", "1e300"]))]
        return argv
    # recovery: only the cheap refusals and tiny levels (a real level takes seconds)
    return ["recovery", d, "--levels", *draw(st.sampled_from([["3", "3"], ["60"], ["-1"], ["1"]])),
            "--alpha-f", draw(st.sampled_from(["1", "nan", "-1"]))]


@PROFILE
@given(data=st.data())
def test_random_command_lines_succeed_or_fail_in_one_line(capsys, tmp_path, data):
    argv = data.draw(command_lines(tmp_path))
    code = main(argv)
    out = capsys.readouterr()
    notes = [line for line in out.err.splitlines() if line.startswith("note: ")]  # what was replaced
    if code == 0:
        return
    if code == 1 and argv[0] == "soft-mode":  # a check failed: reported on stdout, not an error
        assert "failed:" in out.out and len(notes) == len(out.err.splitlines())
        return
    lines = out.err.strip().splitlines()
    assert code == 2, (argv, code, out.err)
    assert len(lines) == 1 and lines[0].startswith("error: ") and "Traceback" not in out.err, (argv, out.err)
