"""The ``origami-sym`` command: run, eval, interval, show, verify, generate, soft-mode, recovery, relax, plate, sweep.

One module per command (argument parsing and printing only, over :mod:`origami_sym.api`).
:func:`main` is the console script and ``python -m origami_sym``; it is the one place that
turns every failure into one line on stderr and an exit status (``common.EXIT_HELP``):
errors the package raises on purpose (bad design, option out of range, unusable output
location) exit 2; no input ever produces a traceback.
"""

from __future__ import annotations

import os
import sys

from origami_sym.cli import common, generate, interval, plate, recovery, relax, run, show, soft_mode, sweep, verify
from origami_sym.cli import eval as eval_command

COMMANDS = (run, eval_command, interval, verify, soft_mode, generate, recovery, relax, plate, sweep, show)
_MAX_MESSAGE = 600  # a message is one readable line, not an expression dump


def build_parser() -> common.Parser:
    from origami_sym.version import __version__

    parser = common.Parser(
        prog="origami-sym",
        description="Symbolic-numeric derivation engine for parallelogram origami "
        "(Xu, Tobasco, Plucinsky plate theory).",
        epilog_factory=lambda: "DESIGN syntax:\n" + common.design_help() + "\n\n" + common.EXIT_HELP,
    )
    parser.add_argument("--version", action="version", version=f"origami-sym {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.add_parser(sub)
    return parser


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    notes = "; ".join(" ".join(n.split()) for n in getattr(exc, "__notes__", ()))
    if len(text) > _MAX_MESSAGE:
        text = text[:_MAX_MESSAGE] + f" ... ({len(text)} characters)"
    return text + (f"; {notes}" if notes else "")


def _fail(status: int, text: str) -> int:
    print(text, file=sys.stderr)
    return status


def main(argv=None) -> int:
    """Run the command line ``argv`` (default ``sys.argv[1:]``); returns the exit status."""
    from origami_sym.errors import OrigamiSymError

    try:
        parser = build_parser()
        try:
            args = parser.parse_args(argv)
        except SystemExit as exc:  # --help, --version, usage errors (already printed)
            return exc.code if isinstance(exc.code, int) else common.EXIT_USAGE
        return args.run(args)
    except OrigamiSymError as exc:
        return _fail(common.EXIT_INPUT, f"error: {_one_line(exc)}")
    except BrokenPipeError:
        # stdout closed early (| head): say nothing, and keep Python from complaining at exit
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return common.EXIT_BROKEN_PIPE
    except KeyboardInterrupt as exc:
        notes = getattr(exc, "__notes__", None)
        return _fail(common.EXIT_INTERRUPTED, "interrupted" + (f"; {'; '.join(notes)}" if notes else ""))
    except MemoryError as exc:
        return _fail(common.EXIT_RESOURCES, "error: out of memory; try smaller levels or grids"
                     + (f" ({_one_line(exc)})" if str(exc) else ""))
    except RecursionError:
        return _fail(common.EXIT_RESOURCES, "error: the input is nested too deeply (recursion limit)")
    except ArithmeticError as exc:  # OverflowError, ZeroDivisionError, FloatingPointError
        return _fail(common.EXIT_RESOURCES, f"error: numeric {type(exc).__name__}: {_one_line(exc)}")
    except OSError as exc:
        where = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
        return _fail(common.EXIT_IO, f"error: {where}{exc.strerror or _one_line(exc)}")
    except Exception as exc:  # noqa: BLE001 - the last line of defence: a bug, reported as one line
        return _fail(common.EXIT_INTERNAL, f"internal error: {type(exc).__name__}: {_one_line(exc)} "
                     "(a bug in origami-sym; please report the command line)")


__all__ = ["COMMANDS", "build_parser", "main"]
