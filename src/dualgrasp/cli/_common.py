"""Argument types and output helpers shared by the sub-commands.

Kept free of heavy imports: every command imports this module at start-up.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable
from typing import Any

from dualgrasp._files import atomic_write_text  # the one atomic writer (re-exported)
from dualgrasp.config import (
    DEFAULT_BAND,
    DEFAULT_BASE_HEIGHT,
    DEFAULT_METHODS,
    GRASP_BAND,
    MODES,
    SOLVER_CHOICES,
)

__all__ = [
    "METHODS_HELP",
    "EXIT_OK",
    "EXIT_FINDINGS",
    "EXIT_INPUT",
    "EXIT_INTERRUPTED",
    "EXIT_TERMINATED",
    "add_force_option",
    "add_exit_zero_option",
    "add_allow_option",
    "findings_status",
    "MODES",
    "SOLVER_CHOICES",
    "add_band_option",
    "add_timings_option",
    "angle_deg",
    "mu_value",
    "finite_float",
    "positive_int",
    "workers_from",
    "base_height",
    "add_base_height_option",
    "add_angle_options",
    "angles_from",
    "add_shape_options",
    "shape_from_args",
    "emit_json",
    "atomic_write_text",
    "to_jsonable",
]


def angle_deg(text: str) -> float:
    """A cone half-angle in degrees, in [0, 90)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"angle must be a number of degrees, got {text!r}"
        ) from None
    if not math.isfinite(value) or not 0.0 <= value < 90.0:
        raise argparse.ArgumentTypeError(
            f"angle is the cone half-angle in degrees and must be in [0, 90), got {text!r}"
        )
    return value


def mu_value(text: str) -> float:
    """A friction coefficient mu >= 0, returned as the half-angle in degrees."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"mu must be a number, got {text!r}") from None
    if not math.isfinite(value) or value < 0.0:
        raise argparse.ArgumentTypeError(f"mu must be a finite number >= 0, got {text!r}")
    deg = math.degrees(math.atan(value))
    if deg >= 90.0:  # atan(mu) rounds to 90 degrees from about mu = 6e15 up
        raise argparse.ArgumentTypeError(f"mu = {value:g} is too large: its half-angle atan(mu) rounds to 90 degrees (a cone must be narrower than a half-plane)")  # fmt: skip
    return deg


def finite_float(text: str) -> float:
    """Any finite real number."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def base_height(text: str) -> float:
    """y_R: a finite, non-zero number (R must never be at the origin)."""
    value = finite_float(text)
    if value == 0.0:
        raise argparse.ArgumentTypeError("must not be 0 (R must never be at the origin)")
    return value


def scheduler_address(text: str) -> str:
    """A running Dask scheduler's address (``tcp://HOST:PORT``), checked at parse time."""
    from dualgrasp._cluster import check_scheduler
    from dualgrasp.errors import InputError

    try:
        return check_scheduler(text)
    except InputError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def mesh_scheduler(text: str) -> str:
    """``processes``, ``threads``, ``sync`` or a scheduler's address (:func:`scheduler_address`)."""
    return text if text in ("processes", "threads", "sync") else scheduler_address(text)


def add_base_height_option(parser: argparse.ArgumentParser, note: str = "") -> None:
    """``--base-height Y``: where the dual construction places R on the y-axis."""
    parser.add_argument(
        "--base-height", type=base_height, default=DEFAULT_BASE_HEIGHT, metavar="Y",
        help=f"y_R, where R is placed on the y-axis (default 5, the paper's){note}",
    )  # fmt: skip


def add_timings_option(parser: argparse.ArgumentParser) -> None:
    """``--timings``: record wall seconds in a report, which then differs from run to run
    (without it every report is reproducible byte for byte, :mod:`dualgrasp.report`)."""
    parser.add_argument(
        "--timings", action="store_true",
        help="record wall times in the report (it then differs from run to run; without it "
        "the report is reproducible byte for byte)",
    )  # fmt: skip


def add_band_option(parser: argparse.ArgumentParser, *, grasps: bool = False) -> None:
    """``--band RAD``: the boundary band's half-width (default from :mod:`dualgrasp.config`).

    Not given, ``args.band`` is None: the pair check and the audit then take
    ``DEFAULT_BAND``, the n-contact check (``grasps``) its own, ``GRASP_BAND``."""
    parser.add_argument(
        "--band", type=finite_float, default=None, metavar="RAD",
        help=f"boundary band half-width in radians (default {DEFAULT_BAND:g}"
        + (f"; {GRASP_BAND:g} with --grasps)" if grasps else ")"),
    )  # fmt: skip


#: Exit statuses of every command: 0 done, every disagreement of the built-in methods has a
#: known cause and every audited method is correct (or its finding allowed); 1 the run found
#: what a CI job must not pass: a checker failure (unexplained disagreements among the
#: built-in methods, errors, an unmet check) or a finding (an audited method disagrees with
#: the reference oracle outside the band, or raised; dualgrasp.diagnosis.gate); 2 any error
#: (bad input, a file that cannot be written, an internal error: one line on stderr);
#: 130 interrupted (Ctrl-C); 143 terminated (SIGTERM).
EXIT_OK, EXIT_FINDINGS, EXIT_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 130
EXIT_TERMINATED = 143


def add_force_option(parser: argparse.ArgumentParser) -> None:
    """``--force``: let ``--out`` replace a directory that is not a previous report."""
    parser.add_argument(
        "--force", action="store_true",
        help="replace --out even if it holds files the previous report did not write, or "
        "files changed since (they are deleted); never the working or home directory, /, "
        "a mount point, a symbolic link or a directory holding an input",
    )  # fmt: skip


def add_exit_zero_option(parser: argparse.ArgumentParser) -> None:
    """``--exit-zero``: report findings but exit 0 (for exploring, not for CI)."""
    parser.add_argument(
        "--exit-zero", action="store_true",
        help="exit 0 even when the run has unexplained disagreements, findings in audited "
        "methods or errors (default: exit 1 then, so a CI job fails)",
    )  # fmt: skip


def add_allow_option(parser: argparse.ArgumentParser) -> None:
    """``--allow [METHOD=]PATTERN``: accept a named pattern of an audited method (repeatable)."""
    parser.add_argument(
        "--allow", action="append", metavar="[METHOD=]PATTERN",
        help="accept a known, documented behaviour of an audited method: its finding with "
        "this pattern (e.g. squeeze-only) passes (repeatable; METHOD= for one method only; "
        "never 'unexplained')",
    )  # fmt: skip


def findings_status(command: str, problems: list[str], exit_zero: bool = False) -> int:
    """The exit status for a finished run: 1 (and one line on stderr) when it has problems."""
    if not problems:
        return EXIT_OK
    tail = "reported only (--exit-zero)" if exit_zero else "exit status 1 (--exit-zero to report only)"  # fmt: skip
    print(f"dualgrasp {command}: {'; '.join(problems)}: {tail}", file=sys.stderr)
    return EXIT_OK if exit_zero else EXIT_FINDINGS


#: The ``--methods`` help of every command (from config, so that no method is imported to
#: build the parser).
METHODS_HELP = (
    "comma-separated built-in method names (`dualgrasp methods` lists them; default: "
    + ",".join(DEFAULT_METHODS)
    + ")"
)


def number_in(lo: float, hi: float = math.inf, *, open_lo: bool = False, open_hi: bool = False) -> Callable[[str], float]:  # fmt: skip
    """An argparse type: a finite number in [lo, hi] (an end excluded when ``open_*``).

    The one range check of the options that take a number (the stated bound in the message).

    Examples
    --------
    >>> number_in(0.0, 1.0, open_lo=True, open_hi=True)("0.25")
    0.25
    >>> number_in(0.0)("-1")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected a finite number >= 0, got '-1'
    """
    if math.isinf(hi):
        want = f"a finite number {'>' if open_lo else '>='} {lo:g}"
    else:
        want = f"a number in {'(' if open_lo else '['}{lo:g}, {hi:g}{')' if open_hi else ']'}"

    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        ok = (
            math.isfinite(v)
            and (v > lo if open_lo else v >= lo)
            and (v < hi if open_hi else v <= hi)
        )
        if not ok:
            raise argparse.ArgumentTypeError(f"expected {want}, got {text!r}")
        return v

    return parse


def int_in(lo: int, hi: int | None = None, what: str = "") -> Callable[[str], int]:
    """An argparse type: an integer in [lo, hi] (``what`` names the unit of the bound).

    Examples
    --------
    >>> int_in(1, 10, "draws")("11")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: at most 10 draws, got '11'
    """

    unit = f" {what}" if what else ""

    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer >= {lo}, got {text!r}") from None
        if v < lo:
            raise argparse.ArgumentTypeError(f"expected an integer >= {lo}, got {text!r}")
        if hi is not None and v > hi:
            raise argparse.ArgumentTypeError(f"at most {hi:,}{unit}, got {text!r}")
        return v

    return parse


def workers_from(args: argparse.Namespace, command: str) -> int | None:
    """``args.workers`` capped by the machine (:func:`dualgrasp.config.cap_workers`), with a
    note on stderr when it was, before anything starts."""
    from dualgrasp.config import available_cores, cap_workers

    requested = getattr(args, "workers", None)
    if requested is None:
        return None
    n = cap_workers(requested)
    if n < requested:
        print(f"dualgrasp {command}: note: --workers {requested:,} is more than the {available_cores()} cores this process may run on; using {n}", file=sys.stderr)  # fmt: skip
    return n


def positive_int(text: str) -> int:
    """An integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return value


def add_angle_options(
    parser: argparse.ArgumentParser, *, multiple: bool, required: bool = True
) -> None:
    """``--angle DEG`` (cone half-angle) or ``--mu MU``; repeatable when ``multiple``."""
    group = parser.add_mutually_exclusive_group(required=required)
    action = "append" if multiple else "store"
    more = " (repeatable)" if multiple else ""
    group.add_argument(
        "--angle", type=angle_deg, action=action, metavar="DEG",
        help=f"friction-cone half-angle in degrees, in [0, 90); 0 is frictionless{more}",
    )  # fmt: skip
    group.add_argument(
        "--mu", type=mu_value, action=action, metavar="MU",
        help=f"friction coefficient instead of --angle (half-angle = atan(mu)){more}",
    )  # fmt: skip


def angles_from(args: argparse.Namespace) -> Any:
    """The half-angle(s) in degrees given by --angle or --mu."""
    return args.angle if args.angle is not None else args.mu


def add_shape_options(parser: argparse.ArgumentParser, *, nargs: str | None = None) -> None:
    """The SHAPE argument plus the options of file formats that need them."""
    parser.add_argument(
        "shape", metavar="SHAPE", nargs=nargs,
        help="a built-in shape name (see `dualgrasp shapes`) or a shape file (.json, .csv, .svg, .png, .npy)",
    )  # fmt: skip
    fmt = parser.add_argument_group("shape file options (SVG and mask files)")
    fmt.add_argument("--svg-id", metavar="ID", help="SVG: the id of the path to use")
    fmt.add_argument(
        "--tolerance",
        type=finite_float,
        metavar="T",
        help="SVG/mask: flattening or simplification tolerance (length units)",
    )
    fmt.add_argument(
        "--threshold",
        type=finite_float,
        metavar="V",
        help="mask: pixel value above which a pixel is inside",
    )
    fmt.add_argument(
        "--pixel-size", type=finite_float, metavar="L", help="mask: side of a pixel in length units"
    )
    fmt.add_argument(
        "--component", type=int, metavar="K", help="mask: which connected component (0 = largest)"
    )
    fmt.add_argument(
        "--outline", choices=("auto", "polygon", "spline"),
        help="mask: outline kind (auto: a spline unless the contour has corners)",
    )  # fmt: skip


_FORMAT_OPTIONS = ("svg_id", "tolerance", "threshold", "pixel_size", "component", "outline")


def shape_from_args(args: argparse.Namespace, spec: str | None = None) -> Any:
    """Load the shape named on the command line (raises DualGraspError on any problem)."""
    from dualgrasp.io.files import load_shape

    options = {k: getattr(args, k) for k in _FORMAT_OPTIONS if getattr(args, k, None) is not None}
    return load_shape(args.shape if spec is None else spec, **options)


def to_jsonable(obj: Any) -> Any:
    """Plain values for json.dumps (:func:`dualgrasp._plain.plain`, imported on use so that
    parsing the command line needs no numpy)."""
    from dualgrasp._plain import plain

    return plain(obj)


def emit_json(data: Any, stream: Any = None) -> None:
    """Print ``data`` as JSON (non-finite numbers become null)."""
    stream = sys.stdout if stream is None else stream
    json.dump(to_jsonable(data), stream, indent=2, allow_nan=False)
    stream.write("\n")
