"""The bench's pair sections: the vectorised paths and the plain baseline on the same pairs,
the conic programs on both solver paths, and the bytes a cross-check keeps per pair."""

from __future__ import annotations

import logging
import math
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp import closure
from dualgrasp.compare.crosscheck import crosscheck
from dualgrasp.dual import construction as dual
from dualgrasp.dual import gsi
from dualgrasp.geometry import contacts
from dualgrasp.io.files import ContactPairs

from .timing import best_of as _best

log = logging.getLogger("dualgrasp.bench")


#: One set of contact pairs as four arrays ``(p1, n1, p2, n2)``, each ``(M, 2)``.
_Pairs = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def _head(sp: _Pairs, k: int) -> _Pairs:
    """The first ``k`` pairs of ``sp``."""
    p1, n1, p2, n2 = sp
    return p1[:k], n1[:k], p2[:k], n2[:k]


def _solver_pairs(shape: Any, pairs: int) -> _Pairs:
    """``(p1, n1, p2, n2)`` of the first ``pairs`` unordered pairs of enough contacts."""

    ns = int(math.ceil((1 + math.sqrt(1 + 8 * pairs)) / 2))
    cs = contacts.sample(shape, ns)
    a, b = np.triu_indices(ns, 1)
    a, b = a[:pairs], b[:pairs]
    return cs.gather(a, b)


def _solver_rates(sp: _Pairs, theta: float, center: Any, rho: float, reps: int, rate: dict[str, float], extra: dict[str, float]) -> None:  # fmt: skip
    """Pairs/s of the LP and SOCP with Clarabel called directly, on one and two threads."""

    k = len(sp[0])
    closure.solve_pairs("lp", *_head(sp, 200), theta, center, rho, workers=1)  # warm-up
    for kind in ("lp", "socp"):
        rate[kind] = k / _best(reps, partial(closure.solve_pairs, kind, *sp, theta, center, rho, workers=1))  # fmt: skip
        extra[f"{kind}_2threads"] = k / _best(1, partial(closure.solve_pairs, kind, *sp, theta, center, rho, workers=2))  # fmt: skip


def _cvxpy_rates(sp: _Pairs, kc: int, theta: float, center: Any, rho: float, rate: dict[str, float]) -> None:  # fmt: skip
    """Pairs/s of the LP and SOCP through cvxpy on the first ``kc`` pairs, after compiling."""

    spc = _head(sp, kc)
    for kind in ("lp", "socp"):
        closure.solve_pairs(kind, *_head(sp, 10), theta, center, rho, backend="cvxpy")  # compile  # fmt: skip
        rate[f"{kind}_cvxpy"] = kc / _best(1, partial(closure.solve_pairs, kind, *spc, theta, center, rho, backend="cvxpy"))  # fmt: skip


def _load_baseline() -> Any:
    """The module ``benchmarks/baseline.py`` (None outside a checkout)."""
    import importlib.util

    path = Path(__file__).resolve().parents[3] / "benchmarks" / "baseline.py"
    if not path.is_file():
        log.warning("bench: %s not found (not a source checkout): no baseline ratios", path)
        return None
    spec = importlib.util.spec_from_file_location("dualgrasp_bench_baseline", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _random_pairs(m: int) -> _Pairs:
    """``m`` seeded random pairs, normals scattered about the chord (about half closure)."""
    rng = np.random.default_rng(11)
    p1, p2 = rng.uniform(-1, 1, (m, 2)), rng.uniform(-1, 1, (m, 2))
    phi = np.arctan2(p2[:, 1] - p1[:, 1], p2[:, 0] - p1[:, 0])
    a1, a2 = phi + rng.normal(0, 0.6, m), phi + np.pi + rng.normal(0, 0.6, m)
    n1, n2 = np.stack([np.cos(a1), np.sin(a1)], 1), np.stack([np.cos(a2), np.sin(a2)], 1)
    return p1, n1, p2, n2


#: The vectorised methods timed as the cross-checker runs them.
_VECTOR_METHODS = "dual,dual_projective,closed_form"


def _vector_rates(shape: Any, n: int, theta: float, reps: int, rate: dict[str, float], extra: dict[str, float], checks: dict[str, Any]) -> None:  # fmt: skip
    """Pairs/s of the vectorised paths and of the plain baseline, on the same pairs.

    Two sets of pairs: all ordered pairs of ``n`` contacts of ``shape`` (keys without a
    suffix) and as many seeded random pairs (suffix ``_random``, an explicit contact list).
    ``dual``, ``dual_projective`` and ``closed_form`` are timed as the cross-checker runs
    them (in slices on the cores, contacts gathered per slice, the closed form without
    epsilon); the baseline (``benchmarks/baseline.py``) gets the pairs gathered, untimed,
    and runs as one expression on one thread. Each repeat runs the baseline, the
    cross-check and the GSI map one after the other, so a load that comes and goes hits
    them alike; every figure is the best of the repeats. ``checks`` gets the pairs on which
    the baseline's sign and the closed form's verdict differ (near-ties only: arccos against
    arctan2).
    """

    deg = math.degrees(theta)
    m = contacts.pair_count(n)
    module = _load_baseline()
    baseline = None if module is None else module.nguyen_margin_baseline
    arctan2 = None if module is None else module.nguyen_margin_arctan2
    c = contacts.sample(shape, n)
    i, j = contacts.all_pairs(n)
    sets = {"": (shape, c.gather(i, j)), "_random": (None, _random_pairs(m))}
    target: dict[str, Any] = {
        "": shape,
        "_random": ContactPairs.from_arrays(*sets["_random"][1], source="bench-random"),
    }
    best: dict[str, float] = {}

    def keep(key: str, sec: float) -> None:
        best[key] = min(best.get(key, math.inf), sec)

    # The baseline's pairs in column-major arrays (untimed): contiguous coordinate columns, as
    # a user who gathers for numpy would lay them out.
    plain = {k: tuple(np.asfortranarray(a) for a in arrays) for k, (_, arrays) in sets.items()}
    crosscheck(shape, deg, samples=40, methods=_VECTOR_METHODS)  # warm-up
    gsi.gsi_map(shape, deg, samples=50)  # warm-up: scipy imports
    for _ in range(reps):
        for suffix in sets:
            # As many tries for the baseline as for each path (a best of more tries would
            # favour it on a loaded machine), each just before the cross-check on its pairs.
            if baseline is not None:
                keep("baseline" + suffix, _best(1, partial(baseline, *plain[suffix], theta)))
                if not suffix:  # the yardstick of issues 19 and 25 (two arctan2 a pair)
                    assert arctan2 is not None  # from the same module as baseline
                    keep("baseline_arctan2", _best(1, lambda: arctan2(*plain[""], theta)))
            cc = crosscheck(target[suffix], deg, samples=n, methods=_VECTOR_METHODS, epsilon=False)  # fmt: skip
            for k, v in cc.seconds().items():
                keep(k + suffix, v)
        keep("gsi_map", _best(1, lambda: gsi.gsi_map(shape, deg, samples=n)))
        keep("closed_form_with_epsilon", crosscheck(shape, deg, samples=n, methods="closed_form").seconds()["closed_form"])  # fmt: skip
    rate["dual"] = m / best["dual"]
    rate["closed_form"] = m / best["closed_form"]
    if baseline is not None:
        rate["baseline"] = m / best["baseline"]
        extra["baseline_random"] = m / best["baseline_random"]
        extra["baseline_arctan2"] = m / best["baseline_arctan2"]
    for key in ("dual_projective", "gsi_map", "closed_form_with_epsilon", "dual_random", "dual_projective_random", "closed_form_random"):  # fmt: skip
        extra[key] = m / best[key]
    if baseline is not None:
        for suffix in sets:
            cc = crosscheck(target[suffix], deg, samples=n, methods="closed_form", epsilon=False)
            verdict = cc.methods["closed_form"].verdict
            with np.errstate(invalid="ignore"):
                differ = (verdict >= 0) & ((baseline(*plain[suffix], theta) > 0) != (verdict == 1))
            checks["baseline_verdict_mismatches" + suffix] = int(np.count_nonzero(differ))

    p1, n1, p2, n2 = sets[""][1]
    extra["dual_one_call"] = m / _best(reps, lambda: dual.dual_test(p1, n1, p2, n2, theta))
    extra["nguyen_margins_one_call"] = m / _best(reps, lambda: closure.nguyen_margins(p1, n1, p2, n2, theta))  # fmt: skip
    extra["gsi_pairs_one_call"] = m / _best(reps, lambda: gsi.gsi_pairs(p1, n1, p2, n2, theta))


def _memory(shape: Any, theta: float) -> dict[str, float]:
    """Bytes per pair a cross-check keeps (:meth:`CrossCheck.nbytes`), by methods run."""

    deg = math.degrees(theta)
    out = {}
    for label, methods, eps in (("dual,closed_form", "dual,closed_form", False), ("dual,closed_form+epsilon", "dual,closed_form", True), (_VECTOR_METHODS, _VECTOR_METHODS, False)):  # fmt: skip
        cc = crosscheck(shape, deg, samples=300, methods=methods, epsilon=eps)
        out[label] = cc.nbytes() / cc.pairs
    return out
