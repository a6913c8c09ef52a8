"""The ``dualgrasp`` command line.

Each sub-command lives in its own module of this package with two functions:
``register(subparsers)`` adds its parser (cheap: no heavy imports) and ``run(args)``
does the work (importing what it needs, so ``dualgrasp gsi`` never loads cvxpy or
matplotlib). Errors a user can cause become one line on stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys
from collections.abc import Sequence

from dualgrasp import __version__
from dualgrasp.errors import DualGraspError

__all__ = ["main", "build_parser"]

log = logging.getLogger(__name__)

# Sub-command modules, in the order `dualgrasp --help` lists them.
COMMANDS: tuple[str, ...] = (
    "shapes",
    "methods",
    "info",
    "dual",
    "gsi",
    "check",
    "report",
    "demo",
    "verify",
    "audit",
    "bench",
)


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line on stderr and exit status 2."""

    def error(self, message: str) -> None:  # noqa: D102 - argparse API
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
    logging.basicConfig(
        level=logging.WARNING - 10 * min(args.verbose, 2),
        format="%(levelname)s %(name)s: %(message)s",
    )
    if args.command is None:
        parser.print_help()
        return 0
    try:
        return int(args.run(args) or 0)
    except DualGraspError as exc:
        print(f"dualgrasp {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except MemoryError:
        print(
            f"dualgrasp {args.command}: error: out of memory (try fewer samples)", file=sys.stderr
        )
        return 2
    except KeyboardInterrupt:
        print(f"dualgrasp {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


def _available(parser: argparse.ArgumentParser) -> set[str]:
    for action in parser._actions:  # noqa: SLF001 - argparse keeps sub-parsers here
        if isinstance(action, argparse._SubParsersAction):  # noqa: SLF001
            return set(action.choices)
    return set()


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__
