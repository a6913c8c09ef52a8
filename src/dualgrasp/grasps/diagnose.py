"""Diagnosis of users' n-contact code: which known mistake its verdicts match best.

The external method's verdicts on the user's grasps plus probe grasps
(`dualgrasp.verify.grasp_cases.random_grasps`, same dimension and contact model, n = 2..5)
are compared with references, each the correct answer to a *wrong* question:

- ``exact``: force closure with the batch's contact model and exact cones (SOCP): agreeing
  with it everywhere is the verdict ``agrees``;
- ``pyramid-k``: inscribed (or circumscribed) k-pyramids, k = 3..16 (LP): the k that fits
  best is reported;
- ``torque-blind``: force closure of the forces only (the torque rows of G dropped);
- ``hard-as-soft`` (hard batch, 3-D): the soft-contact answer (torsion the contacts cannot
  transmit); ``soft-as-hard`` (soft batch): the hard-contact answer (torsion forgotten).

Agreement is the share of grasps, among those the method decided and whose reference is
not within GRASP_BAND of its boundary, with the same verdict. ``agrees`` when ``exact``
agrees on all. Otherwise the pattern is the best reference when it agrees on at least
``DIAGNOSIS_MATCH`` of them; a pyramid is named when it is the best and explains at least
``PYRAMID_EXPLAINS`` of the disagreements with ``exact``, because a user's pyramid laid out
in its own tangent frame (another phase of the edges) cannot match ours grasp by grasp,
only in how much of the cone it loses. Anything else is ``unexplained`` (the best named).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import GRASP_BAND

from .external import GraspFunction, call_grasp_function
from .model import GraspBatch
from .solve import program_verdicts

__all__ = ["DIAGNOSIS_MATCH", "GraspDiagnosis", "diagnose_grasp_function", "probe_batch"]

#: A reference "explains" a method that agrees with it on this share of the clear grasps.
DIAGNOSIS_MATCH = 0.995
#: Share of the disagreements with the exact cones a best-fitting pyramid must explain.
PYRAMID_EXPLAINS = 0.5
#: Pyramid sizes tried by the ``pyramid-k`` pattern.
PYRAMID_KS = tuple(range(3, 17))


@dataclass(frozen=True)
class GraspDiagnosis:
    """What an external n-contact method's verdicts match (see the module docstring)."""

    name: str
    pattern: str
    agreement: dict[str, float]
    best: str
    k: int | None
    pyramid: str | None
    grasps: int
    disagree_with_exact: int
    examples: list[str] = field(default_factory=list)
    errors: int = 0

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name, "pattern": self.pattern, "best": self.best, "k": self.k,
            "pyramid": self.pyramid, "grasps": self.grasps,
            "disagree_with_exact": self.disagree_with_exact, "examples": self.examples,
            "errors": self.errors, "agreement": self.agreement,
        }  # fmt: skip

    def describe(self) -> str:
        if self.pattern == "agrees":
            return f"{self.name}: agrees with the exact cones on all {self.grasps:,} grasps"
        extra = f" (k = {self.k}, {self.pyramid})" if self.pattern == "pyramid-k" else ""
        return (
            f"{self.name}: {self.pattern}{extra}: matches {self.best} on "
            f"{self.agreement[self.best]:.1%} of the grasps, the exact cones on "
            f"{self.agreement['exact']:.1%} ({self.disagree_with_exact:,} differ; e.g. {', '.join(self.examples[:3])})"
        )


def probe_batch(batch: GraspBatch, count: int = 1500, seed: int = 0) -> GraspBatch:
    """Random probe grasps of the batch's dimension and contact model (n = 2..5)."""
    from dualgrasp.verify.grasp_cases import random_grasps

    return random_grasps(count, dim=batch.dim, seed=seed, contact=batch.contact, mu_range=(0.2, 1.0))


def _concat(a: GraspBatch, b: GraspBatch) -> GraspBatch:
    pts = [a.grasp(g)[0] for g in range(a.count)] + [b.grasp(g)[0] for g in range(b.count)]
    nrm = [a.grasp(g)[1] for g in range(a.count)] + [b.grasp(g)[1] for g in range(b.count)]
    names = list(a.names) + [f"probe-{g}" for g in range(b.count)]
    gamma = np.concatenate([a.gamma, b.gamma]) if a.contact == "soft" else None
    return GraspBatch.from_lists(pts, nrm, np.concatenate([a.mu, b.mu]), contact=a.contact, gamma=gamma, names=names)  # fmt: skip


def _references(batch: GraspBatch) -> dict[str, tuple[NDArray[np.int8], NDArray[np.float64]]]:
    refs: dict[str, tuple[NDArray[np.int8], NDArray[np.float64]]] = {}
    v, t, _ = program_verdicts("socp", batch)
    refs["exact"] = (v, t)
    if batch.dim == 3 and batch.contact != "frictionless":
        for kind in ("inscribed", "circumscribed"):
            for k in PYRAMID_KS:
                v, t, _ = program_verdicts("lp", batch, k=k, pyramid=kind)
                refs[f"pyramid-{k}-{kind}"] = (v, t)
    v, t, _ = program_verdicts("socp", batch, force_only=True)
    refs["torque-blind"] = (v, t)
    if batch.dim == 3 and batch.contact == "hard":
        v, t, _ = program_verdicts("socp", batch.with_contact("soft"))
        refs["hard-as-soft"] = (v, t)
    if batch.dim == 3 and batch.contact == "soft":
        v, t, _ = program_verdicts("socp", batch.with_contact("hard"))
        refs["soft-as-hard"] = (v, t)
    return refs


def diagnose_grasp_function(gf: GraspFunction, batch: GraspBatch, *, probes: int = 1500, seed: int = 0) -> GraspDiagnosis:  # fmt: skip
    """Run ``gf`` on ``batch`` and the probes; name the pattern its verdicts follow."""
    full = _concat(batch, probe_batch(batch, probes, seed)) if probes else batch
    mine, _, errors = call_grasp_function(gf, full)
    refs = _references(full)
    decided = mine >= 0
    agreement: dict[str, float] = {}
    for name, (v, t) in refs.items():
        clear = decided & (v >= 0) & ~(np.abs(t) < GRASP_BAND)
        agreement[name] = float(np.mean(mine[clear] == v[clear])) if clear.any() else float("nan")
    order = list(refs)  # exact first: a tie goes to "agrees"
    best = max(order, key=lambda n: (agreement[n], -order.index(n)))
    ex_v = refs["exact"][0]
    differ = np.flatnonzero(decided & (ex_v >= 0) & (mine != ex_v))
    if agreement["exact"] >= 1.0:
        pattern = "agrees"
        best = "exact"
    elif best != "exact" and agreement[best] >= DIAGNOSIS_MATCH:
        pattern = "pyramid-k" if best.startswith("pyramid-") else best
    elif best.startswith("pyramid-") and (agreement[best] - agreement["exact"]) >= PYRAMID_EXPLAINS * (1.0 - agreement["exact"]):
        pattern = "pyramid-k"
    else:
        pattern = "unexplained"
    k = pyr = None
    if best.startswith("pyramid-"):
        _, ks, pyr = best.split("-")
        k = int(ks)
    return GraspDiagnosis(
        name=gf.name, pattern=pattern, agreement=agreement, best=best, k=k, pyramid=pyr,
        grasps=full.count, disagree_with_exact=int(differ.size),
        examples=[full.names[g] for g in differ[:5]], errors=errors,
    )  # fmt: skip
