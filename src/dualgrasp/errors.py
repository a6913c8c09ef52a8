"""The one exception hierarchy of dualgrasp.

Every error a user can cause (a bad file, a bad shape, an argument out of range) is a
:class:`DualGraspError`; the command line turns it into one line on stderr and exit status 2.
"""

from __future__ import annotations

__all__ = [
    "DualGraspError",
    "ShapeError",
    "InputError",
    "ContactError",
    "SolverError",
]


class DualGraspError(Exception):
    """Base class of every error dualgrasp raises on purpose."""


class InputError(DualGraspError, ValueError):
    """A file or argument that cannot be read or is out of range."""


class ShapeError(InputError):
    """A contour that is not a valid simple closed shape."""


class ContactError(InputError):
    """A contact or contact pair that cannot be used (zero normal, non-finite number)."""


class SolverError(DualGraspError):
    """A solver could not be set up (not a per-pair failure: those are `inconclusive`)."""
