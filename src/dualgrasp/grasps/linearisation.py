"""The linearisation error of k-pyramids, as numbers (docs/method.md#linearisation-error).

For a batch of 3-D grasps and a list of k:

- ``changed``: the share of grasps whose inscribed k-pyramid verdict (LP) differs from the
  exact cone's (SOCP), and the same for the circumscribed pyramid;
- ``t_rel_error``: the median over the exact-closure grasps of ``|t*_k - t*| / t*``, the LP's
  optimum against the SOCP's (same normalisation, so t*_k -> t* as k grows);
- ``eps_rel_error``: the median of ``|eps_k - eps_ref| / eps_ref`` of the hull's epsilon (L1)
  against the hull with ``k_ref`` edges, over the first ``eps_sample`` exact-closure grasps (qhull in 6-D
  grows fast with the points: about 0.4 s a grasp at n = 3, k = 32, and 6 s at k = 64, so the
  reference stays at k_ref = 32 and the fit uses k <= k_ref / 2);
- ``rate``: the least-squares slope of log(error) against log(k), which the geometry says is
  -2 (an inscribed k-gon misses ``1 - cos(pi / k) ≈ pi^2 / (2 k^2)`` of the circle).

Examples
--------
>>> from dualgrasp.grasps.cases import random_grasps
>>> r = linearisation_error(random_grasps(40, seed=2, n_min=3, n_max=3), ks=(4, 8), k_ref=16, eps_sample=5)
>>> r.ks, r.rate_t < -1.5
((4, 8), True)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from .hull import hull_verdicts
from .model import GraspBatch
from .solve import program_verdicts

__all__ = ["LinearisationError", "linearisation_error"]


@dataclass(frozen=True)
class LinearisationError:
    """Per k: verdict changes and relative errors; fitted rates (see the module docstring)."""

    ks: tuple[int, ...]
    grasps: int
    exact_closure: int
    changed_inscribed: tuple[float, ...]
    changed_circumscribed: tuple[float, ...]
    t_rel_error: tuple[float, ...]
    eps_rel_error: tuple[float, ...]
    k_ref: int
    rate_t: float
    rate_eps: float

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def _slope(ks: Sequence[int], err: Sequence[float]) -> float:
    x, y = np.log(np.asarray(ks, dtype=float)), np.log(np.asarray(err, dtype=float))
    ok = np.isfinite(y)
    if ok.sum() < 2:
        return float("nan")
    return float(np.polyfit(x[ok], y[ok], 1)[0])


def linearisation_error(
    batch: GraspBatch, ks: Sequence[int] = (4, 6, 8, 12, 16), *, k_ref: int = 32,
    epsilon: bool = True, eps_sample: int = 40,
) -> LinearisationError:  # fmt: skip
    """Measure the pyramids' error on ``batch`` (3-D) for each k in ``ks``."""
    v_exact, t_exact, _ = program_verdicts("socp", batch)
    closes = v_exact == 1
    eps_ref = None
    # epsilon is only defined (> 0) on closure grasps: sample those
    sample = batch.subset(np.flatnonzero(closes)[:eps_sample])
    if epsilon:
        v_ref, eps_ref, _, _ = hull_verdicts(sample, k=k_ref)
        closes_eps = v_ref == 1
    ch_in, ch_circ, t_err, e_err = [], [], [], []
    for k in ks:
        v_in, t_in, _ = program_verdicts("lp", batch, k=k)
        v_c, _, _ = program_verdicts("lp", batch, k=k, pyramid="circumscribed")
        ch_in.append(float(np.mean(v_in != v_exact)))
        ch_circ.append(float(np.mean(v_c != v_exact)))
        t_err.append(float(np.median(np.abs(t_in[closes] - t_exact[closes]) / t_exact[closes])) if closes.any() else float("nan"))  # fmt: skip
        if eps_ref is not None:
            _, eps_k, _, _ = hull_verdicts(sample, k=k)
            sel = closes_eps
            e_err.append(float(np.median(np.abs(np.maximum(eps_k[sel], 0) - eps_ref[sel]) / eps_ref[sel])) if sel.any() else float("nan"))  # fmt: skip
        else:
            e_err.append(float("nan"))
    return LinearisationError(
        ks=tuple(int(k) for k in ks), grasps=batch.count, exact_closure=int(closes.sum()),
        changed_inscribed=tuple(ch_in), changed_circumscribed=tuple(ch_circ),
        t_rel_error=tuple(t_err), eps_rel_error=tuple(e_err), k_ref=int(k_ref),
        rate_t=_slope(ks, t_err), rate_eps=_slope(ks, e_err),
    )  # fmt: skip
