"""GSI maps: every ordered pair of N sampled contacts scored at once, in slices.

Part of :mod:`dualgrasp.dual.gsi` (its docstring gives the pipeline).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp._slices import run_sliced
from dualgrasp.config import (
    DEFAULT_BASE_HEIGHT,
    DEFAULT_SLICE,
    GSI_MAP_SAMPLES,
    MAX_WORK_BYTES,
    format_bytes,
)
from dualgrasp.errors import InputError
from dualgrasp.geometry import contacts
from dualgrasp.geometry.shapes import Shape

from .pairs import _check_base_height, gsi_pairs, half_angle_from

log = logging.getLogger("dualgrasp.dual.gsi")

Array = NDArray[np.float64]

#: Contacts of an all-pairs map by default (:data:`dualgrasp.config.GSI_MAP_SAMPLES`).
DEFAULT_MAP_SAMPLES = GSI_MAP_SAMPLES
#: Pairs scored at once by :func:`gsi_map` (one slice per thread): bounds the temporaries
#: (~40 arrays of this many float64) whatever N is, and keeps them in cache.
MAP_CHUNK = DEFAULT_SLICE
#: The N x N map (float64 GSI + bool) takes 9 N^2 bytes; N is capped so that it fits in
#: config.MAX_WORK_BYTES (7,723 samples: 512 MB).
MAP_BYTES_PER_PAIR = 9.0
MAP_MAX_SAMPLES = int(math.isqrt(int(MAX_WORK_BYTES / MAP_BYTES_PER_PAIR)))


# --------------------------------------------------------------------------------------
# All pairs: the GSI map
# --------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class GsiMap:
    """The GSI of every ordered pair of N sampled contacts.

    Attributes
    ----------
    shape : str
    perimeter : float
    half_angle_deg : float
    s : ndarray (N,)
        Arc lengths of the contacts from the shape's ``s = 0``.
    gsi : ndarray (N, N) float64
        ``gsi[i, j]``: R = contact i, P = contact j; 0 on the diagonal.
    graspable : bool ndarray (N, N)
        Fact 1; False on the diagonal.
    best_i, best_j : int
        The globally best pair (-1 when no pair has GSI > 0).
    best_other : ndarray of int (N,)
        For each base point i, the index of its best homologous point (-1 if none).
    best_other_gsi : ndarray (N,)
    """

    shape: str
    perimeter: float
    half_angle_deg: float
    s: Array
    gsi: Array
    graspable: NDArray[np.bool_]
    best_i: int
    best_j: int
    best_other: NDArray[np.intp]
    best_other_gsi: Array

    def __repr__(self) -> str:
        from dualgrasp.notebook import map_repr

        return map_repr(self)

    def _repr_html_(self) -> str:
        """Jupyter: a summary table and the GSI matrix (:mod:`dualgrasp.notebook`)."""
        from dualgrasp.notebook import map_html

        return map_html(self)

    @property
    def best_pair(self) -> dict[str, float | None]:
        """``{"s1", "s2", "gsi"}``: base and homologous arc lengths and their GSI."""
        if self.best_i < 0:
            return {"s1": None, "s2": None, "gsi": 0.0}
        return {
            "s1": float(self.s[self.best_i]),
            "s2": float(self.s[self.best_j]),
            "gsi": float(self.gsi[self.best_i, self.best_j]),
        }

    @property
    def best_other_s(self) -> Array:
        """Arc length of each base point's best homologous point (NaN if none)."""
        return np.where(self.best_other >= 0, self.s[np.maximum(self.best_other, 0)], np.nan)

    def to_dict(self, matrix: bool = False) -> dict[str, Any]:
        """JSON-ready summary; ``matrix=True`` adds the N x N GSI matrix."""
        out: dict[str, Any] = {
            "shape": self.shape,
            "perimeter": float(self.perimeter),
            "half_angle_deg": float(self.half_angle_deg),
            "samples": int(len(self.s)),
            "best_pair": self.best_pair,
            "s": self.s.tolist(),
            "best_other_s": self.best_other_s.tolist(),
            "best_other_gsi": self.best_other_gsi.tolist(),
        }
        if matrix:
            out["gsi"] = self.gsi.tolist()
        return out

    def plot(self, ax: Any = None) -> Any:
        """The GSI matrix as an image (base s across, homologous s up); returns the Axes."""
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots()
        ext = (0.0, self.perimeter, 0.0, self.perimeter)
        ax.imshow(self.gsi.T, origin="lower", extent=ext, aspect="equal", cmap="viridis")
        if self.best_i >= 0:
            ax.plot([self.s[self.best_i]], [self.s[self.best_j]], "r+", ms=8)
        ax.set_xlabel("base point s")
        ax.set_ylabel("homologous point s")
        return ax


def gsi_map(
    shape: Shape,
    half_angle_deg: float | None = None,
    *,
    mu: float | None = None,
    samples: int = DEFAULT_MAP_SAMPLES,
    base_height: float = DEFAULT_BASE_HEIGHT,
    chunk: int = MAP_CHUNK,
    workers: int | None = None,
) -> GsiMap:
    """The GSI of all ordered pairs of ``samples`` contacts, the best pair and best partners.

    Pairs are scored in slices of ``chunk`` (:func:`contacts.all_pairs`) on ``workers``
    threads (default: up to 2), so the temporaries stay bounded; the result holds the
    N x N float64 matrix (72 MB at N = 3000).

    Examples
    --------
    >>> from dualgrasp.geometry.shapes import builtin
    >>> m = gsi_map(builtin("square"), 20.0, samples=8)
    >>> {k: round(v, 4) for k, v in m.best_pair.items()}
    {'s1': 0.5, 's2': 5.5, 'gsi': 0.364}
    """
    deg = half_angle_from(half_angle_deg, mu)
    theta = math.radians(deg)
    y_r = float(_check_base_height(base_height))
    if not isinstance(samples, int | np.integer) or samples < 2:
        raise InputError(f"an all-pairs map needs at least 2 samples, got {samples!r}")
    check_map_samples(int(samples))
    if not isinstance(chunk, int | np.integer) or chunk < 1:
        raise InputError(f"chunk must be a positive integer, got {chunk!r}")
    n = int(samples)
    c = contacts.sample(shape, n)
    g = np.zeros((n, n))
    ok = np.zeros((n, n), dtype=bool)

    def work(a: int, b: int) -> None:
        i, j = contacts.all_pairs(n, a, b)
        r = gsi_pairs(*c.gather(i, j), theta, y_r)
        g[i, j] = r.gsi
        ok[i, j] = r.graspable

    run_sliced(work, contacts.pair_count(n), int(chunk), workers)
    flat = int(np.argmax(g))
    bi, bj = divmod(flat, n)
    if g[bi, bj] <= 0.0:
        bi = bj = -1
    best_other = np.argmax(g, axis=1)
    best_gsi = g[np.arange(n), best_other]
    best_other = np.where(best_gsi > 0.0, best_other, -1)
    return GsiMap(
        shape=shape.name,
        perimeter=shape.perimeter,
        half_angle_deg=deg,
        s=c.s,
        gsi=g,
        graspable=ok,
        best_i=bi,
        best_j=bj,
        best_other=best_other,
        best_other_gsi=best_gsi,
    )


def check_map_samples(samples: int) -> None:
    """Refuse an all-pairs map of ``samples`` contacts whose N x N matrix passes the cap.

    Examples
    --------
    >>> check_map_samples(10**5)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: --samples 100000: an all-pairs map of 100000 samples (an N x N matrix) would need about 83.82 GB of memory (cap 512 MB: at most 7723 samples)
    """
    if samples > MAP_MAX_SAMPLES:
        need = MAP_BYTES_PER_PAIR * samples * samples
        raise InputError(
            f"--samples {samples}: an all-pairs map of {samples} samples (an N x N matrix) "
            f"would need about {format_bytes(need)} of memory "
            f"(cap {format_bytes(MAX_WORK_BYTES)}: at most {MAP_MAX_SAMPLES} samples)"
        )
