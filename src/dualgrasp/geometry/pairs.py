"""Pairs of contacts: the batch every method reads, and when two contacts are one.

The one coincidence rule (tolerance :data:`dualgrasp.config.COINCIDENT_RTOL`): the dual
construction, the GSI, the closed forms and the programs all call :func:`coincident`, so a
pair is degenerate for all of them or for none.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp._jit import kernel, nan_max
from dualgrasp.config import COINCIDENT_RTOL
from dualgrasp.errors import InputError
from dualgrasp.geometry.checks import finite

if TYPE_CHECKING:
    from dualgrasp.geometry.contacts import Contacts

__all__ = ["as_points", "coincident", "pair_frames", "PairBatch"]

FloatArray = NDArray[np.float64]


def as_points(name: str, value: ArrayLike, m: int | None = None) -> FloatArray:
    """``value`` as finite (M, 2) points (a single (2,) row is M = 1); ``m`` rows if given.

    Raises InputError for a shape that is not (M, 2) and ContactError for non-finite numbers.

    Examples
    --------
    >>> as_points("p1", [1.0, 2.0]).tolist()
    [[1.0, 2.0]]
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a numeric array of shape (M, 2)") from exc
    if arr.shape == (2,):
        arr = arr[None, :]
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise InputError(f"{name} must have shape (M, 2), got {arr.shape}")
    if m is not None and arr.shape[0] != m:
        raise InputError(f"{name} has {arr.shape[0]} rows, expected {m} (one per pair)")
    return finite(name, arr)


def pair_frames(p1: ArrayLike, p2: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Torque frame for bare contact lists: the pair midpoints and half the pair distances.

    Returns ``(center, rho)`` of shapes (M, 2) and (M,). With this frame every lever arm has
    length ``rho``, so the torque row of the grasp matrix has the same scale as the forces.

    Examples
    --------
    >>> c, rho = pair_frames([[0.0, 0.0]], [[2.0, 0.0]])
    >>> c.tolist(), rho.tolist()
    ([[1.0, 0.0]], [1.0])
    """
    a = as_points("p1", p1)
    b = as_points("p2", p2, a.shape[0])
    center = 0.5 * (a + b)
    rho = 0.5 * np.hypot(b[:, 0] - a[:, 0], b[:, 1] - a[:, 1])
    return center, rho


def coincident(
    p1: NDArray[np.float64], p2: NDArray[np.float64], rho: NDArray[np.float64] | float | None = None
) -> NDArray[np.bool_]:
    """True where the two contacts of a pair coincide (degenerate, rank G < 3; docs/method.md#causes).

    The scale is the larger of ``rho`` and the coordinates' magnitude (max-norm): a pair whose
    difference is rounding noise of its coordinates is caught even when ``rho`` is itself that
    small, as `pair_frames` gives for nearly coincident contacts.

    Examples
    --------
    >>> coincident(np.array([[1.0, 1.0], [0, 0]]), np.array([[1.0, 1.0], [1, 0]])).tolist()
    [True, False]
    """
    p1, p2 = np.asarray(p1, float), np.asarray(p2, float)
    m = np.broadcast_shapes(p1.shape, p2.shape)[0]
    out = np.empty(m, dtype=bool)
    r = np.broadcast_to(np.asarray(np.nan if rho is None else rho, float), (m,))
    _coincident_kernel(p1[:, 0], p1[:, 1], p2[:, 0], p2[:, 1], r, rho is not None, COINCIDENT_RTOL, out)  # fmt: skip
    return out


@kernel
def _coincident_kernel(p1x, p1y, p2x, p2y, rho, with_rho, rtol, out):
    m = len(out)
    # Length 1 broadcasts (one point against many), as numpy would.
    a, b = len(p1x) == m, len(p2x) == m
    for k in range(m):
        ka, kb = (k if a else 0), (k if b else 0)
        out[k] = coincident1(p1x[ka], p1y[ka], p2x[kb], p2y[kb], rho[k], with_rho, rtol)


@kernel
def coincident1(x1, y1, x2, y2, rho, with_rho, rtol):
    """One pair of :func:`coincident` (a kernel: the dual test's fused kernel calls it)."""
    dx, dy = x2 - x1, y2 - y1
    dist2 = dx * dx + dy * dy
    # The scale is the max-norm of both points (and rho), NaN if any is.
    scale = nan_max(nan_max(abs(x1), abs(y1)), nan_max(abs(x2), abs(y2)))
    if with_rho:
        scale = nan_max(scale, rho)
    tol = rtol * scale
    return dist2 <= tol * tol


@dataclass(frozen=True, eq=False)
class PairBatch:
    """The contact pairs a cross-check works on, handed out in slices of bounded size.

    Either all ordered pairs ``(i, j), i != j`` of ``n_samples`` contacts sampled on a shape
    (enumerated on demand, never stored), or an explicit list (pair k is contacts
    ``(i[k], j[k])``). Every method of a cross-check reads the same batch, and the
    :class:`~dualgrasp.compare.crosscheck.CrossCheck` keeps it, so nobody samples twice.

    Attributes
    ----------
    label : str
        The shape's name, or the contact file's.
    contacts : Contacts
        The contacts (positions, inward unit normals, arc lengths, corner flags).
    count : int
        Number of pairs M.
    n_samples : int or None
        All ordered pairs of this many contacts, or None for an explicit list.
    center, rho : array
        Torque reference point ((2,) or (M, 2)) and length scale (scalar or (M,)).
    source : dict
        Where the contacts came from (the shape's source, or the contact file).

    Examples
    --------
    >>> b = PairBatch.from_target("square", 4)
    >>> b.count, b.indices(0, 3)[1].tolist()
    (12, [1, 2, 3])
    """

    label: str
    contacts: Contacts
    count: int
    n_samples: int | None
    i_explicit: NDArray[np.intp] | None
    j_explicit: NDArray[np.intp] | None
    center: Any
    rho: Any
    source: dict[str, Any]

    @classmethod
    def from_target(cls, target: Any, samples: int) -> PairBatch:
        """All ordered pairs of ``samples`` contacts on a shape (a Shape or a built-in name),
        or the pairs of a :class:`~dualgrasp.geometry.contacts.ContactPairs`.

        A shape file is read by the layer above (:func:`dualgrasp.io.files.load_shape`, as
        :func:`dualgrasp.crosscheck` does): geometry reads no file.
        """
        from dualgrasp.geometry import contacts, shapes

        if isinstance(target, contacts.ContactPairs):
            c, i, j = contacts.from_pairs(target)
            center, rho = pair_frames(c.p[i], c.p[j])
            name = Path(target.source).name if target.source else "contacts"
            src = {"type": "contacts", "path": target.source}
            return cls(name, c, len(i), None, i, j, center, rho, src)
        if isinstance(target, shapes.Shape):
            shape = target
        elif isinstance(target, str) and target in shapes.BUILTIN_DESCRIPTIONS:
            shape = shapes.builtin(target)
        else:
            raise InputError(f"PairBatch.from_target takes a Shape, a built-in shape name or ContactPairs, not {type(target).__name__} (read a file with dualgrasp.io.files.load_shape)")  # fmt: skip
        c = contacts.sample(shape, samples)
        count = contacts.pair_count(samples)
        return cls(
            shape.name, c, count, samples, None, None, shape.centroid, shape.radius,
            dict(shape.source),
        )  # fmt: skip

    @property
    def symmetric(self) -> bool:
        """True when (j, i) is in the batch for every (i, j): all ordered pairs of a sample."""
        return self.n_samples is not None

    def indices(self, start: int, stop: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
        """Contact indices ``(i, j)`` of pairs ``start:stop``."""
        if self.n_samples is not None:
            from dualgrasp.geometry.contacts import all_pairs

            return all_pairs(self.n_samples, start, stop)
        assert self.i_explicit is not None and self.j_explicit is not None
        return self.i_explicit[start:stop], self.j_explicit[start:stop]

    def arrays(self, start: int, stop: int) -> tuple[NDArray[np.float64], ...]:
        """``p1, n1, p2, n2`` of pairs ``start:stop``."""
        i, j = self.indices(start, stop)
        return self.contacts.gather(i, j)

    def frames(self, start: int, stop: int, sel: Any = slice(None)) -> tuple[Any, Any]:
        """Torque reference and length scale of pairs ``start:stop`` (then ``[sel]``)."""
        center = np.asarray(self.center, float)
        rho = np.asarray(self.rho, float)
        if center.ndim == 2:
            center = center[start:stop][sel]
        if rho.ndim == 1:
            rho = rho[start:stop][sel]
        return center, rho

    def mirror(self, i: NDArray[np.intp], j: NDArray[np.intp]) -> NDArray[np.intp]:
        """Position of the ordered pair (j, i) among all ordered pairs (row-major)."""
        n = self.n_samples
        assert n is not None
        return j * (n - 1) + i - (i > j)
