"""Progress of long work on stderr: a tqdm bar on a terminal, otherwise nothing.

Long commands (``verify``, ``recovery``, ``generate``, ``run``) report where they are, one
step per identity / level / module. Output that a program reads (``--json``, a pipe, a log
file) must stay clean, so progress is shown only when stderr is a terminal and the caller
did not switch it off. Without tqdm installed, one line per step is printed instead.
"""

from __future__ import annotations

import sys


def enabled(quiet=False, stream=None) -> bool:
    stream = sys.stderr if stream is None else stream
    return not quiet and bool(getattr(stream, "isatty", lambda: False)())


class Progress:
    """``with Progress(total, "verify", quiet=args.json) as p: ... p.step("lemma3.1")``."""

    def __init__(self, total, description, quiet=False, stream=None):
        self.stream = sys.stderr if stream is None else stream
        self.on = enabled(quiet, self.stream)
        self.total, self.description, self.done = total, description, 0
        self._bar = None
        if self.on:
            try:
                from tqdm import tqdm
            except ImportError:
                tqdm = None
            if tqdm is not None:
                self._bar = tqdm(total=total, desc=description, file=self.stream, leave=False,
                                 dynamic_ncols=True)

    def step(self, what=""):
        self.done += 1
        if not self.on:
            return
        if self._bar is not None:
            self._bar.set_postfix_str(str(what)[:40], refresh=False)
            self._bar.update(1)
        else:
            count = f"{self.done}/{self.total}" if self.total else f"{self.done}"
            print(f"{self.description}: {count} {what}", file=self.stream, flush=True)

    def close(self):
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
