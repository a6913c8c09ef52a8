"""The plain numpy baseline of ``dualgrasp bench``: the two-sided Nguyen margin in one expression.

What a user would write without dualgrasp: for pairs already gathered as (M, 2) arrays, the
two-sided Nguyen force-closure margin (docs/method.md#oracles, mode ``any``) as one array
expression, with numpy's temporaries, no scratch, no slices, no threads, no compiled code.
The hot paths of the library are measured against it in the same run (``dualgrasp bench``
prints each as a ratio to it), so the ratios hold whatever the machine and its load.

It is a yardstick, not a second implementation of the library's formula: nothing in
``src/`` calls it, except the benchmark, which also counts the pairs on which its sign and
the closed form's verdict differ (0 expected: the arithmetic is the same).

    python benchmarks/baseline.py            # pairs/s of the baseline on 10^6 random pairs

Examples
--------
>>> import numpy as np
>>> m = nguyen_margin_baseline(np.array([[0, 0.5]]), np.array([[1.0, 0]]),
...                            np.array([[1, 0.5]]), np.array([[-1.0, 0]]), 0.3)
>>> m.round(6).tolist()
[0.3]
"""

from __future__ import annotations

import sys
import time

import numpy as np

__all__ = ["nguyen_margin_baseline"]


def nguyen_margin_baseline(p1, n1, p2, n2, theta):  # noqa: ANN001, ANN201 - a plain script
    """``θ - min(max(a1, π - a2), max(π - a1, a2))``, ``a_k = angle(p2 - p1, n_k)``, radians."""
    d = p2 - p1
    a1 = np.arctan2(np.abs(d[:, 0] * n1[:, 1] - d[:, 1] * n1[:, 0]), d[:, 0] * n1[:, 0] + d[:, 1] * n1[:, 1])  # fmt: skip
    a2 = np.arctan2(np.abs(d[:, 0] * n2[:, 1] - d[:, 1] * n2[:, 0]), d[:, 0] * n2[:, 0] + d[:, 1] * n2[:, 1])  # fmt: skip
    return theta - np.minimum(np.maximum(a1, np.pi - a2), np.maximum(np.pi - a1, a2))


def main() -> int:
    rng = np.random.default_rng(0)
    m = 1_000_000
    p1, p2 = rng.uniform(-1, 1, (m, 2)), rng.uniform(-1, 1, (m, 2))
    a, b = rng.uniform(0, 2 * np.pi, m), rng.uniform(0, 2 * np.pi, m)
    n1, n2 = np.stack([np.cos(a), np.sin(a)], 1), np.stack([np.cos(b), np.sin(b)], 1)
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        nguyen_margin_baseline(p1, n1, p2, n2, 0.5)
        best = min(best, time.perf_counter() - t0)
    print(f"baseline: {m / best:,.0f} pairs/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
