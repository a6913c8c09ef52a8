"""The plain numpy baseline of ``dualgrasp bench``: the two-sided Nguyen margin in one expression.

What a user would write without dualgrasp: for pairs already gathered as (M, 2) arrays, the
two-sided Nguyen force-closure margin (docs/method.md#oracles, mode ``any``) as one array
expression, with numpy's temporaries, no scratch, no slices, no threads, no compiled code:
one ``arccos`` per pair (of the better orientation's worst cosine), faster than two
``arctan2`` per pair (one per normal, as the library's closed form computes them: 1.1 to 2
times, by machine and layout), so the ratios are not flattered by a slow yardstick. The benchmark hands it the pairs
in column-major arrays (gathered untimed), so each coordinate column is contiguous.
The hot paths of the library are measured against it in the same run (``dualgrasp bench``
prints each as a ratio to it), so the ratios hold whatever the machine and its load.

It is a yardstick, not a second implementation of the library's formula: nothing in
``src/`` calls it, except the benchmark, which also counts the pairs on which its sign and
the closed form's verdict differ (the angle comes from a cosine here and from arctan2 in the
library, so a pair within a few ulps of the cone's edge may differ; none did on the bench's
pairs).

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

__all__ = ["nguyen_margin_baseline", "nguyen_margin_arctan2"]


def nguyen_margin_baseline(p1, n1, p2, n2, theta):  # a plain script
    """``θ - arccos(max(min(c1, c2), min(-c1, -c2)))``, ``c1 = cos angle(d, n1)``, ``c2 = cos angle(-d, n2)``.

    ``d = p2 - p1``; one ``hypot``, two divisions and one ``arccos`` per pair: the smaller of
    the two orientations' worst angle, as the plainest numpy would write it.
    """
    dx = p2[:, 0] - p1[:, 0]
    dy = p2[:, 1] - p1[:, 1]
    length = np.hypot(dx, dy)
    c1 = (dx * n1[:, 0] + dy * n1[:, 1]) / length  # cos of the angle at contact 1
    c2 = -(dx * n2[:, 0] + dy * n2[:, 1]) / length  # cos of the angle at contact 2
    best = np.maximum(np.minimum(c1, c2), np.minimum(-c1, -c2))  # squeeze or spread
    return theta - np.arccos(np.clip(best, -1.0, 1.0))


def nguyen_margin_arctan2(p1, n1, p2, n2, theta):  # a plain script
    """The same margin with two ``arctan2`` per pair, ``a_k = angle(p2 - p1, n_k)``: the
    baseline before 2026-12-24 (then on row-major pairs), against which issues 19 and 25 set
    their ratios. Slower than :func:`nguyen_margin_baseline`; the bench times it beside it so
    the ratios of those issues can be read in one run (``*/baseline_arctan2``)."""
    d = p2 - p1
    a1 = np.arctan2(np.abs(d[:, 0] * n1[:, 1] - d[:, 1] * n1[:, 0]), d[:, 0] * n1[:, 0] + d[:, 1] * n1[:, 1])  # fmt: skip
    a2 = np.arctan2(np.abs(d[:, 0] * n2[:, 1] - d[:, 1] * n2[:, 0]), d[:, 0] * n2[:, 0] + d[:, 1] * n2[:, 1])  # fmt: skip
    return theta - np.minimum(np.maximum(a1, np.pi - a2), np.maximum(np.pi - a1, a2))


def main() -> int:
    rng = np.random.default_rng(0)
    m = 1_000_000
    p1, p2 = (np.asfortranarray(rng.uniform(-1, 1, (m, 2))) for _ in range(2))
    a, b = rng.uniform(0, 2 * np.pi, m), rng.uniform(0, 2 * np.pi, m)
    n1, n2 = (np.asfortranarray(np.stack([np.cos(x), np.sin(x)], 1)) for x in (a, b))
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        nguyen_margin_baseline(p1, n1, p2, n2, 0.5)
        best = min(best, time.perf_counter() - t0)
    print(f"baseline: {m / best:,.0f} pairs/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
