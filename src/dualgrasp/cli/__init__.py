"""The ``dualgrasp`` command line.

Each sub-command lives in its own module of this package with two functions:
``register(subparsers)`` adds its parser (cheap: no heavy imports) and ``run(args)``
does the work (importing what it needs, so ``dualgrasp gsi`` never loads cvxpy or
matplotlib).

Every error ends as exactly one line on stderr (:func:`main`): a
:class:`~dualgrasp.errors.DualGraspError` (bad input), an OSError (a file that cannot be
written: a full disk, a vanished directory; ``<path>: <reason>``), running out of memory
or of recursion depth (input nested too deeply) all exit 2; any other exception is a bug
in dualgrasp and says so ("internal error", exit 2 as well, ``-vv`` logs the traceback).
Ctrl-C (SIGINT) exits 130 and SIGTERM 143 (128 + the signal), each with one line: both
unwind through the code as KeyboardInterrupt, so atomic writers remove their temporary
files and the audit stops its cluster.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import signal
import sys
import threading
from collections.abc import Sequence
from typing import Any, NoReturn

from dualgrasp import __version__
from dualgrasp.errors import DualGraspError

__all__ = ["main", "build_parser", "Terminated"]

log = logging.getLogger(__name__)

# Sub-command modules, in the order `dualgrasp --help` lists them.
COMMANDS: tuple[str, ...] = (
    "shapes",
    "methods",
    "info",
    "dual",
    "gsi",
    "check",
    "score",
    "report",
    "demo",
    "verify",
    "audit",
    "compare",
    "bench",
    "mesh",
)


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where the program is so that it unwinds as for Ctrl-C (exit 143)."""


def _on_sigterm(signum: int, frame: Any) -> None:
    raise Terminated


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit status 2."""

    def error(self, message: str) -> NoReturn:  # argparse API
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the top-level parser with every available sub-command."""
    parser = _Parser(
        prog="dualgrasp",
        description="Planar two-finger grasp analysis: the dual-space test, the Grasp "
        "Stability Index, and force-closure cross-checks with Clarabel.",
    )
    parser.add_argument("--version", action="version", version=f"dualgrasp {__version__}")
    parser.add_argument("-v", "--verbose", action="count", default=0, help="log more (repeatable)")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"dualgrasp.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"dualgrasp.cli.{name}":
                raise
            continue
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status.

    With no arguments it runs ``demo`` (the paper's reproduction) when that command exists.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    if not argv and "demo" in _available(parser):
        argv = ["demo"]
    args = parser.parse_args(argv)
    from dualgrasp.cli._terminal import SafeFormatter

    logging.basicConfig(
        level=logging.WARNING - 10 * min(args.verbose, 2),
        format="%(levelname)s %(name)s: %(message)s",
    )
    for handler in logging.getLogger().handlers:  # names from inputs reach log lines too
        handler.setFormatter(SafeFormatter(handler.formatter._fmt if handler.formatter else None))
    if args.command is None:
        parser.print_help()
        return 0
    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        return _run(args)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def _run(args: argparse.Namespace) -> int:
    """``args.run(args)``, every exception turned into one line on stderr and its status."""
    from dualgrasp.cli._common import EXIT_INPUT, EXIT_INTERRUPTED, EXIT_TERMINATED
    from dualgrasp.cli._terminal import SafeStream, safe_text

    def fail(message: str) -> int:
        print(safe_text(f"dualgrasp {args.command}: {message}"), file=sys.stderr)
        return EXIT_INPUT

    stdout = sys.stdout
    try:
        # every name from an input reaches the terminal escaped (dualgrasp.cli._terminal)
        sys.stdout = SafeStream(stdout)
        try:
            status = int(args.run(args) or 0)
        finally:
            sys.stdout = stdout
        sys.stdout.flush()  # a full or closed stdout fails here, not at exit
        return status
    except DualGraspError as exc:
        return fail(f"error: {_one_line(exc)}")
    except MemoryError:
        return fail("error: out of memory (try fewer samples)")
    except RecursionError:
        return fail("error: input nested too deeply (Python's recursion limit was reached)")
    except BrokenPipeError:
        return 0
    except OSError as exc:
        from dualgrasp._files import describe_os_error

        _drop_unwritable_stdout()
        return fail(f"error: {_one_line_text(describe_os_error(exc))}")
    except Terminated:
        print(f"dualgrasp {args.command}: terminated (SIGTERM)", file=sys.stderr)
        return EXIT_TERMINATED
    except KeyboardInterrupt:
        print(f"dualgrasp {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as exc:  # a bug: still one line, the traceback only when asked for
        log.debug("internal error", exc_info=True)
        return fail(
            f"internal error: {type(exc).__name__}: {_one_line(exc)} "
            "(a bug in dualgrasp: please report it; -vv shows the traceback)"
        )


def _drop_unwritable_stdout() -> None:
    """If stdout cannot take what is buffered (a full disk, /dev/full), point it at
    /dev/null: Python would otherwise report the failed flush again at exit."""
    try:
        sys.stdout.flush()
    except (OSError, ValueError):
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):
            pass


def _available(parser: argparse.ArgumentParser) -> set[str]:
    for action in parser._actions:  # argparse keeps sub-parsers here
        if isinstance(action, argparse._SubParsersAction):
            return set(action.choices)
    return set()


def _one_line(exc: BaseException) -> str:
    return _one_line_text(str(exc)) or type(exc).__name__


def _one_line_text(text: str) -> str:
    return " ".join(text.split())
