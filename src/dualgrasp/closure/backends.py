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
from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InputError
from .programs import PairProgram

__all__ = ["Backend", "DirectClarabel", "CvxpyClarabel", "BACKENDS", "get_backend"]


class Backend(abc.ABC):
    """Solves a :class:`PairProgram` for every pair: ``solve(prog, ...) -> (t, status)``."""

    name: str = ""
    description: str = ""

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
