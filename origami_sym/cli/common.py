"""What every command module shares: the parser class, exit statuses, option helpers, printing."""

from __future__ import annotations

import argparse
import re
import sys

#: exit statuses (documented in ``origami-sym --help`` and the README)
EXIT_OK = 0
EXIT_FAILED = 1  # the command ran, and a check or proof it reports failed (or a module is stale)
EXIT_INPUT = 2  # bad input: DESIGN, an option value out of range, an unusable output location
EXIT_RESOURCES = 3  # the computation could not finish: out of memory, recursion, numeric overflow
EXIT_IO = 4  # reading or writing a file failed while the command ran
EXIT_USAGE = 64  # the command line itself is wrong (unknown option, missing argument)
EXIT_INTERNAL = 70  # a bug in origami-sym (please report it)
EXIT_INTERRUPTED = 130  # Ctrl-C
EXIT_BROKEN_PIPE = 141  # stdout closed early (``| head``): quiet

EXIT_HELP = """exit status:
  0    success
  1    the command ran and a check it reports failed (verify, soft-mode, run, generate --check,
       relax: a level that did not converge)
  2    bad input: DESIGN, an option value out of range, an unusable output location
  3    the computation could not finish (out of memory, recursion, numeric overflow)
  4    reading or writing a file failed while the command ran
  64   usage error: unknown option, missing or malformed argument
  70   internal error (a bug: please report the command line)
  130  interrupted; 141 stdout closed early (e.g. | head), quietly"""

# A value such as -pi/6 or -sqrt(2) is a value, not an option: argparse only knows -3 and -.5.
_NEGATIVE_VALUE = re.compile(r"^-(\d|\.\d|\(|pi\b|E\b|sqrt\(|sin\(|cos\(|tan\(|asin\(|acos\(|atan\(|Rational\()")


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Raw epilogs, and every option's help ends with its default (unless it says it already)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if (not action.option_strings or "default" in text or action.default in (None, False)
                or action.default is argparse.SUPPRESS):
            return text
        return text + " (default: %(default)s)"


class Parser(argparse.ArgumentParser):
    """One-line usage errors with their own exit status, and negative expression values."""

    def __init__(self, *args, epilog_factory=None, **kwargs):
        kwargs.setdefault("formatter_class", HelpFormatter)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_VALUE
        # the DESIGN syntax and quantity lists live in modules that import SymPy: build the
        # epilog only when help is printed, so parsing a command line stays cheap
        self.epilog_factory = epilog_factory

    def format_help(self):
        if self.epilog_factory is not None:
            self.epilog, self.epilog_factory = self.epilog_factory(), None
        return super().format_help()

    def error(self, message):
        self.exit(EXIT_USAGE, f"{self.prog}: usage error: {message} (see {self.prog} --help)\n")


def add_design(parser):
    parser.add_argument("design", metavar="DESIGN", help="builder call such as 'miura(l=1, fold=pi/6)' or a .toml "
                        "file (origami-sym --help lists the forms)")


def add_json(parser, what="the result"):
    parser.add_argument("--json", action="store_true", help=f"print {what} as one JSON object")


def add_hessian(parser):
    parser.add_argument("--bending-hessian", default=None, metavar="H11,H12,H22",
                        help="one symmetric positive semidefinite DD Phi_bend(0) for all four panels "
                             "(default: 1,0,1)")


def print_json(obj):
    from origami_sym.outputs import json_dumps

    print(json_dumps(obj))


def design_help() -> str:
    from origami_sym.designs.syntax import DESIGN_SYNTAX_HELP

    return DESIGN_SYNTAX_HELP


def note(text):
    """A remark on stderr (what was overwritten ...), not part of the result on stdout."""
    print(text, file=sys.stderr)
