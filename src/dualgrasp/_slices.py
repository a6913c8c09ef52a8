"""Working through many pairs in slices, on the machine's cores.

The vectorised methods are numpy code that releases the GIL, so slices of a few tens of
thousands of pairs (small enough for their temporaries to stay in cache) run on a thread
pool at close to the cores' speed, and the memory in flight stays bounded.

Examples
--------
>>> import numpy as np
>>> out = np.zeros(10)
>>> def work(a, b):
...     out[a:b] = np.arange(a, b)
>>> _ = run_sliced(work, 10, 3, workers=2)
>>> out.tolist() == list(range(10))
True
"""

from __future__ import annotations

import time
from collections.abc import Callable

from dualgrasp.config import DEFAULT_SLICE, default_workers

__all__ = ["spans", "run_sliced", "default_workers", "DEFAULT_SLICE"]


def spans(total: int, size: int) -> list[tuple[int, int]]:
    """``[(0, size), (size, 2 size), ...]`` covering ``range(total)``.

    >>> spans(5, 2)
    [(0, 2), (2, 4), (4, 5)]
    """
    return [(a, min(a + size, total)) for a in range(0, total, size)]


def run_sliced(work: Callable[[int, int], None], total: int, size: int, workers: int | None = None) -> float:  # fmt: skip
    """Call ``work(start, stop)`` on every slice (each writes its own part of the output);
    return the wall seconds."""
    workers = default_workers() if workers is None else max(1, int(workers))
    t = time.perf_counter()
    todo = spans(total, size)
    if workers == 1 or len(todo) <= 1:
        for a, b in todo:
            work(a, b)
    else:
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(max_workers=workers) as pool:
            for future in [pool.submit(work, a, b) for a, b in todo]:
                future.result()
    return time.perf_counter() - t
