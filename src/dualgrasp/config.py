"""The project's vocabulary: every tolerance, default and choice, and the checks of user values.

One place, imported by every layer and importing nothing but the standard library (numpy
neither), so the command line reads its defaults from here without loading the numerical
stack, and a reader finds each number once, with the reason it has that value. The method
these numbers serve is written in ``docs/method.md``; each constant names its section.

Angles: ``theta`` is the friction-cone half-angle in **radians** at pair level (the
functions over arrays); ``half_angle_deg`` is the same angle in **degrees** at the user level
(the CLI, :func:`dualgrasp.crosscheck`, reports). ``mu = tan(theta)``.

Verdicts are :class:`Verdict` values stored as int8: 1 force closure (or graspable for the
sign-blind dual methods), 0 not, -1 undecided. "Undecided" is the verdict; "inconclusive" is
only the cause given to a pair whose solver did not report Solved.

Examples
--------
>>> Verdict.CLOSURE == 1, Verdict(-1).name
(True, 'UNDECIDED')
>>> check_half_angle_deg(30), check_half_angle_deg("90")
Traceback (most recent call last):
...
dualgrasp.errors.InputError: half-angle must be in [0, 90) degrees, got '90'
>>> check_band(DEFAULT_BAND)
1e-07
"""

from __future__ import annotations

import enum
import math
import os
from typing import Any

from dualgrasp.errors import InputError

__all__ = [
    "Verdict",
    "MODES",
    "SOLVER_CHOICES",
    "DEFAULT_BAND",
    "DEFAULT_SAMPLES",
    "DEFAULT_BASE_HEIGHT",
    "COINCIDENT_RTOL",
    "TAU",
    "CORNER_CLEARANCE",
    "DEFAULT_SLICE",
    "MAX_PAIRS",
    "MAX_WORKERS",
    "check_half_angle_deg",
    "check_theta",
    "check_mode",
    "check_band",
    "check_positive_int",
    "available_cores",
    "default_workers",
]


class Verdict(enum.IntEnum):
    """A method's answer on one pair (stored as int8 in arrays)."""

    CLOSURE = 1
    NO_CLOSURE = 0
    UNDECIDED = -1


#: Finger orientations a verdict may use (docs/method.md section 6): ``any`` either,
#: ``squeeze`` F1 . d >= 0 (the fingers push towards each other), ``spread`` F1 . d <= 0.
MODES: tuple[str, ...] = ("any", "squeeze", "spread")

#: How the conic programs are solved: Clarabel called directly, through cvxpy, or both
#: (the registry's backends; ``both`` runs every program on each).
SOLVER_CHOICES: tuple[str, ...] = ("direct", "cvxpy", "both")

#: Half-width of the boundary band, radians (docs/method.md section 7). Pairs whose
#: closed-form margin is within it are decided differently by exact arithmetic, a solver
#: with tolerance 1e-8 and the dual construction's floating point: none of them is a bug.
#: Measured: outside 1e-7 rad every Solved program's optimum clears TAU (the smallest, the
#: edge LP's, is about m/4 = 2.5e-8 at margin m = 1e-7), inside it some do not.
DEFAULT_BAND = 1e-7

#: Contacts sampled on a shape when the user gives no number (N; N (N - 1) ordered pairs).
DEFAULT_SAMPLES = 200

#: y_R, the height at which the base contact R is placed in the dual construction
#: (docs/method.md section 2). Any non-zero value gives the same verdicts (Fact 1).
DEFAULT_BASE_HEIGHT = 5.0

#: Contacts closer than this, relative to the pair's length scale (rho and the coordinates'
#: magnitude), are "coincident": their chord is rounding noise and rank G < 3. The one
#: coincidence tolerance of every method (docs/method.md section 7, ``degenerate``).
COINCIDENT_RTOL = 1e-9

#: Decision threshold on a program's optimum t (force closure iff t* > TAU; docs/method.md
#: section 6). Measured with Clarabel's default tolerances (1e-8) on pairs placed 1e-7 to
#: 1e-4 rad from the boundary: Solved non-closure pairs returned t up to 4.5e-9, closure
#: pairs at least 3.7e-8.
TAU = 1e-8

#: Sampled contacts within this fraction of the perimeter of a corner are moved that far off
#: it (counter-clockwise), so that no sampled contact has an undefined normal.
CORNER_CLEARANCE = 1e-7

#: Pairs per slice of the vectorised methods: measured best here for the dual test
#: (2^13 and 2^17 were 30% slower); bounds the memory in flight whatever the pair count.
DEFAULT_SLICE = 1 << 15

#: A cross-check keeps about 100 bytes per pair; past this many pairs it is refused up front.
MAX_PAIRS = 150_000_000

#: Threads the vectorised numpy work may use by default. numpy releases the GIL in its
#: kernels, but past two threads the slices contend for memory bandwidth (measured on 2 and
#: 4 cores: no gain past 2); the solver paths use up to MAX_SOLVER_WORKERS.
MAX_WORKERS = 2
#: Clarabel threads (it releases the GIL while it solves; 4 measured no worse than 2).
MAX_SOLVER_WORKERS = 4


def check_half_angle_deg(value: Any, name: str = "half-angle") -> float:
    """The friction-cone half-angle in degrees, as a float in [0, 90); 0 is frictionless."""
    try:
        deg = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be in [0, 90) degrees, got {value!r}") from None
    if not (math.isfinite(deg) and 0.0 <= deg < 90.0):
        raise InputError(f"{name} must be in [0, 90) degrees, got {value!r}")
    return deg


def check_theta(theta: Any) -> float:
    """The friction half-angle theta in radians, as a float in [0, pi/2).

    theta = 0 is accepted: its pairs are reported degenerate, not rejected.

    Examples
    --------
    >>> check_theta(0.5)
    0.5
    >>> check_theta(2.0)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: theta is the friction half-angle in radians and must lie in [0, pi/2), got 2.0
    """
    shape = getattr(theta, "shape", None)
    if isinstance(theta, list | tuple):
        shape = (len(theta),)
    if shape:  # () is a scalar array
        raise InputError(f"theta must be a scalar half-angle in radians, got shape {tuple(shape)}")
    try:
        value = float(theta)
    except (TypeError, ValueError):
        raise InputError("theta must be a number (half-angle in radians)") from None
    if not (math.isfinite(value) and 0.0 <= value < math.pi / 2):
        raise InputError(
            f"theta is the friction half-angle in radians and must lie in [0, pi/2), got {value!r}"
        )
    return value


def check_mode(mode: Any) -> str:
    """``mode`` if it is one of :data:`MODES`.

    Examples
    --------
    >>> check_mode("pinch")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: mode must be one of 'any', 'squeeze', 'spread'; got 'pinch'
    """
    if not isinstance(mode, str) or mode not in MODES:
        raise InputError(f"mode must be one of 'any', 'squeeze', 'spread'; got {mode!r}")
    return mode


def check_band(band: Any) -> float:
    """The boundary band half-width, radians: a finite number >= 0."""
    try:
        value = float(band)
    except (TypeError, ValueError):
        raise InputError(f"band must be a finite number >= 0, got {band!r}") from None
    if not (math.isfinite(value) and value >= 0):
        raise InputError(f"band must be a finite number >= 0, got {band!r}")
    return value


def check_positive_int(value: Any, name: str) -> int:
    """``value`` as an int >= 1 (bools refused)."""
    if isinstance(value, bool) or not hasattr(value, "__index__") or int(value) < 1:
        raise InputError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


def available_cores() -> int:
    """The cores this process may run on (its affinity mask, not the machine's count)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def default_workers(cap: int = MAX_WORKERS) -> int:
    """Threads or processes for parallel work: the cores available, at most ``cap``."""
    return max(1, min(cap, available_cores()))
