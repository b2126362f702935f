"""Progress on stderr only for a terminal (issue 15): pipes and --json stay clean."""

from __future__ import annotations

import io

from origami_sym.progress import Progress, enabled


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_nothing_is_written_when_stderr_is_not_a_terminal():
    stream = io.StringIO()
    with Progress(3, "verify", stream=stream) as p:
        for name in ("a", "b", "c"):
            p.step(name)
    assert stream.getvalue() == "" and p.done == 3


def test_quiet_switches_it_off_on_a_terminal():
    assert not enabled(quiet=True, stream=_Terminal())
    assert enabled(quiet=False, stream=_Terminal())


def test_a_terminal_sees_every_step(monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_tqdm(name, *args, **kwargs):  # the fallback: one line per step
        if name == "tqdm":
            raise ImportError(name)
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_tqdm)
    stream = _Terminal()
    with Progress(2, "recovery", stream=stream) as p:
        p.step("level 3")
        p.step("level 4")
    assert stream.getvalue().splitlines() == ["recovery: 1/2 level 3", "recovery: 2/2 level 4"]
