"""Grasps per second of each n-contact oracle, direct Clarabel against cvxpy in one run.

`bench_grasps` times every oracle of the registry at n = 2, 3, 4 contacts in 2-D and 3-D on
random grasps (`dualgrasp.grasps.cases.random_grasps`), after one warm-up call per
oracle (imports, cvxpy's compilation is then *included* per group as a user would see it:
it is paid once per (n, model) group of a run). The cvxpy oracles and qhull get fewer
grasps (``slow_count``): rates, not totals, are compared. The ``ratio`` entries are
direct / cvxpy of the same program at the same (d, n). No timing is asserted anywhere.

Examples
--------
>>> rows = bench_grasps(ns=(2,), dims=(2,), count=20, slow_count=5, methods=("socp", "socp_cvxpy"))
>>> sorted(rows[0])
['contact', 'dim', 'grasps', 'grasps_per_s', 'method', 'n', 'seconds']
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

from dualgrasp.compare.grasps import evaluate_grasps
from dualgrasp.methods.registry import get_grasp_method, grasp_method_names, twin

__all__ = ["bench_grasps", "speed_ratios"]


def bench_grasps(
    *, ns: Sequence[int] = (2, 3, 4), dims: Sequence[int] = (2, 3), count: int = 2000,
    slow_count: int = 200, contact: str = "hard", methods: Sequence[str] | None = None,
    seed: int = 0,
) -> list[dict[str, Any]]:  # fmt: skip
    """One row per (method, d, n): grasps, seconds, grasps per second."""
    from dualgrasp.grasps.cases import random_grasps

    names = list(methods) if methods is not None else list(grasp_method_names())
    rows = []
    for dim in dims:
        model = contact if not (contact == "soft" and dim == 2) else "hard"
        for n in ns:
            for name in names:
                slow = get_grasp_method(name).tier == "cvxpy" or name == "hull"
                m = slow_count if slow else count
                batch = random_grasps(m, dim=dim, n_min=n, n_max=n, seed=seed, contact=model, mu_range=(0.3, 1.0))  # fmt: skip
                evaluate_grasps(
                    batch.subset(range(min(3, m))), [name]
                )  # warm-up: imports, first solver
                start = time.perf_counter()
                evaluate_grasps(batch, [name])
                secs = time.perf_counter() - start
                rows.append({"method": name, "dim": dim, "n": n, "contact": model, "grasps": m,
                             "seconds": secs, "grasps_per_s": m / secs if secs > 0 else float("inf")})  # fmt: skip
    return rows


def speed_ratios(rows: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """direct / cvxpy grasps-per-second of each program family at each (d, n)."""
    by = {(r["method"], r["dim"], r["n"]): r["grasps_per_s"] for r in rows}
    out = []
    for (name, dim, n), rate in by.items():
        m = get_grasp_method(name)
        member = twin(m, "cvxpy") if m.backend == "direct" else None
        if member is not None and (member.name, dim, n) in by:
            slow = by[(member.name, dim, n)]
            out.append({"family": name, "dim": dim, "n": n, "direct_per_s": rate,
                        "cvxpy_per_s": slow, "ratio": rate / slow})  # fmt: skip
    return out
