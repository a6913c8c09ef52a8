"""Solver backends of the force-closure programs: one interface, one registry.

A backend takes the programs of many pairs (:class:`~dualgrasp.closure.programs.PairProgram`)
and returns each pair's optimum t and status code. ``direct`` calls Clarabel's Python API on
block-diagonal batches (fast); ``cvxpy`` builds one parametrised cvxpy model and solves it
pair by pair with Clarabel (slow, independent of our matrix assembly). Adding a backend is one
class and one line of :data:`BACKENDS`.

Examples
--------
>>> sorted(BACKENDS)
['cvxpy', 'direct']
>>> get_backend("direct").description
'Clarabel called directly on block-diagonal batches of pairs'
"""

from __future__ import annotations

import abc
import math
from collections.abc import Callable, Iterable, Mapping
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InputError
from .programs import PairProgram

__all__ = [
    "SOLVER_OPTIONS",
    "HINTS",
    "Backend",
    "DirectClarabel",
    "CvxpyClarabel",
    "BACKENDS",
    "get_backend",
    "check_solver_options",
]

#: Every option of the programs' solve (a cross-check's ``solver_options``), and what it does.
SOLVER_OPTIONS: Mapping[str, str] = MappingProxyType({
    "settings": "Clarabel settings overrides, a mapping (e.g. {'tol_gap_abs': 1e-10})",
    "max_iter": "Clarabel's iteration limit, a positive integer",
    "batch_size": "programs per block-diagonal solve and per progress step, a positive integer",
    "strategy": "'batched' block-diagonal solves or 'per_pair' with one reused solver",
    "workers": "solver threads, a positive integer",
    "tau": "the decision threshold on t* of the pair programs (default config.TAU)",
})  # fmt: skip
#: Options a backend may leave unused without changing an answer: a thread count.
HINTS: frozenset[str] = frozenset({"workers"})


class Backend(abc.ABC):
    """Solves a :class:`PairProgram` for every pair: ``solve(prog, ...) -> (t, status)``."""

    name: str = ""
    description: str = ""
    #: The options of :data:`SOLVER_OPTIONS` whose value it uses.
    honours: frozenset[str] = frozenset()

    @abc.abstractmethod
    def solve(
        self,
        prog: PairProgram,
        *,
        settings: Mapping[str, Any] | None,
        max_iter: int | None,
        batch_size: int,
        strategy: str,
        workers: int,
        progress: Callable[[int], None] | None,
    ) -> tuple[NDArray[np.float64], NDArray[np.int8]]:
        """Optimum t per pair (NaN where no point) and status codes into ``STATUS_NAMES``."""


class DirectClarabel(Backend):
    name = "direct"
    description = "Clarabel called directly on block-diagonal batches of pairs"
    honours = frozenset(SOLVER_OPTIONS)

    def solve(
        self,
        prog: PairProgram,
        *,
        settings: Mapping[str, Any] | None,
        max_iter: int | None,
        batch_size: int,
        strategy: str,
        workers: int,
        progress: Callable[[int], None] | None,
    ) -> tuple[NDArray[np.float64], NDArray[np.int8]]:
        from . import clarabel_backend

        return clarabel_backend.solve_program(
            prog,
            settings=clarabel_backend.make_settings(settings, max_iter),
            strategy=strategy,
            batch_size=batch_size,
            workers=workers,
            progress=progress,
        )


class CvxpyClarabel(Backend):
    name = "cvxpy"
    description = "a parametrised cvxpy model solved pair by pair with Clarabel"
    # one model, solved program after program: no strategy, one thread
    honours = frozenset({"settings", "max_iter", "batch_size", "tau"})

    def solve(
        self,
        prog: PairProgram,
        *,
        settings: Mapping[str, Any] | None,
        max_iter: int | None,
        batch_size: int,
        strategy: str,
        workers: int,
        progress: Callable[[int], None] | None,
    ) -> tuple[NDArray[np.float64], NDArray[np.int8]]:
        from . import cvxpy_backend  # cvxpy takes ~1 s to import: only when asked for

        # one model, solved pair after pair: strategy and workers do not apply
        return cvxpy_backend.solve_program(
            prog, settings=settings, max_iter=max_iter, batch_size=batch_size, progress=progress
        )


#: Name -> backend, read-only.
BACKENDS: Mapping[str, Backend] = MappingProxyType(
    {b.name: b for b in (DirectClarabel(), CvxpyClarabel())}
)


def get_backend(name: str) -> Backend:
    """The backend called ``name``; InputError naming the known ones otherwise."""
    try:
        return BACKENDS[name]
    except (KeyError, TypeError):
        raise InputError(
            f"backend must be one of {', '.join(map(repr, BACKENDS))}; got {name!r}"
        ) from None


def check_solver_options(
    options: Mapping[str, Any] | None,
    backends: Iterable[str],
    *,
    known: Iterable[str] = tuple(SOLVER_OPTIONS),
) -> None:
    """Refuse, before any work, an option that is unknown, of the wrong type, or that one of
    ``backends`` would ignore (InputError naming it); a hint (:data:`HINTS`) may go unused.

    ``known`` narrows the options to those of the caller (the n-contact programs have no
    ``tau``).

    Examples
    --------
    >>> check_solver_options({"max_iter": 50}, ["direct", "cvxpy"])
    >>> check_solver_options({"strategy": "per_pair"}, ["cvxpy"])
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: solver option 'strategy' does nothing on the cvxpy backend (a parametrised cvxpy model solved pair by pair with Clarabel); only the direct backend uses it
    """
    if not options:
        return
    if not isinstance(options, Mapping):
        raise InputError(f"solver_options must be a mapping of option to value, got {type(options).__name__}")  # fmt: skip
    allowed = tuple(known)
    for key, value in options.items():
        if key not in allowed:
            raise InputError(f"unknown solver option {key!r} (known: {', '.join(allowed)})")
        if key == "settings":
            ok = value is None or isinstance(value, Mapping)
        elif key == "strategy":
            ok = value in ("batched", "per_pair")
        elif key == "tau":
            ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)  # fmt: skip
        elif key == "max_iter" and value is None:  # Clarabel's own limit
            ok = True
        else:  # max_iter, batch_size, workers
            ok = (
                isinstance(value, int | np.integer)
                and not isinstance(value, bool)
                and bool(value >= 1)
            )
        if not ok:
            raise InputError(f"solver option {key!r}: {SOLVER_OPTIONS[key]}; got {value!r}")
    for name in dict.fromkeys(backends):
        b = get_backend(name)
        ignored = [k for k in options if k not in b.honours and k not in HINTS]
        if ignored:
            raise InputError(
                f"solver option {ignored[0]!r} does nothing on the {b.name} backend "
                f"({b.description}); only the direct backend uses it"
            )
