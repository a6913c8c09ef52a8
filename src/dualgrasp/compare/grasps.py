"""The cross-checker on n-contact grasps: every oracle on every grasp, a cause per disagreement.

The JSON layout follows the pair check's (``methods``, ``causes``, ``unexplained``,
``results`` per grasp). Examples
--------
>>> from dualgrasp.grasps.model import GraspBatch
>>> b = GraspBatch.from_lists([[[0, 0, 0], [1, 0, 0]]], [[[1, 0, 0], [-1, 0, 0]]], mu=0.3,
...                           contact="soft")
>>> cc = crosscheck_grasps(b)
>>> cc.unexplained, cc.results()[0]["verdicts"]["socp"]
(0, True)
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.closure.backends import check_solver_options
from dualgrasp.config import GRASP_BAND, GRASP_PROBES, GRASP_PYRAMID_EDGES, check_band
from dualgrasp.diagnosis import gate
from dualgrasp.diagnosis.grasps import diagnose_grasp_function
from dualgrasp.errors import InputError
from dualgrasp.friction import Friction
from dualgrasp.grasps.base import GraspContext, GraspVerdicts
from dualgrasp.grasps.classify import GRASP_CAUSES, classify_grasps
from dualgrasp.grasps.cones import parse_cone
from dualgrasp.grasps.io import read_grasps
from dualgrasp.grasps.matrix import sigma_of_batch
from dualgrasp.grasps.model import RHO_RULE, GraspBatch
from dualgrasp.grasps.solve import GRASP_SOLVER_OPTIONS
from dualgrasp.methods.grasp_external import as_grasp_function
from dualgrasp.methods.registry import get_grasp_method, resolve_grasp_methods

__all__ = ["GraspCrossCheck", "crosscheck_grasps", "evaluate_grasps"]


@dataclass(frozen=True, eq=False)
class GraspCrossCheck:
    """Verdicts of every oracle on every grasp, compared (see `crosscheck_grasps`)."""

    batch: GraspBatch
    methods: dict[str, GraspVerdicts]
    cause: NDArray[np.int8]
    sigma_rel: NDArray[np.float64]
    k: int
    cone: str
    band: float
    seconds_total: float = 0.0
    notes: tuple[str, ...] = field(default=())
    diagnosis: dict[str, Any] = field(default_factory=dict)
    #: Patterns the user accepts in audited methods (:class:`dualgrasp.diagnosis.gate.Allow`).
    allow: Any = None

    @property
    def grasps(self) -> int:
        return self.batch.count

    @property
    def unexplained(self) -> int:
        return int(np.count_nonzero(self.cause == GRASP_CAUSES.index("unexplained")))

    def causes(self) -> dict[str, int]:
        c = np.bincount(self.cause[self.cause >= 0].astype(np.intp), minlength=len(GRASP_CAUSES))
        return {name: int(n) for name, n in zip(GRASP_CAUSES, c, strict=True)}

    def method_counts(self) -> dict[str, dict[str, int]]:
        return {name: mv.counts() for name, mv in self.methods.items()}

    def findings(self) -> list[Any]:
        """The verdict on each audited method (:class:`dualgrasp.diagnosis.gate.Finding`),
        judged with ``allow``."""
        return gate.judge([d.finding() for d in self.diagnosis.values()], self.allow)

    def problems(self) -> list[str]:
        """What a CI job must not pass (the rule of :mod:`dualgrasp.diagnosis.gate`, the same
        as the pair check's): unexplained disagreements of the built-in oracles, and audited
        methods with a finding that is not allowed, or that raised."""
        out = [f"{self.unexplained:,} unexplained disagreements"] if self.unexplained else []
        return out + gate.problems(self.findings())

    def _grasp(self, g: int) -> dict[str, Any]:
        def num(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        b = self.batch
        verdicts: dict[str, bool | None] = {}
        values: dict[str, float | None] = {}
        for name, mv in self.methods.items():
            v = int(mv.verdict[g])
            verdicts[name] = None if (v < 0 or not mv.applies[g]) else bool(v)
            values[name] = num(float(mv.value[g]))
        cause = int(self.cause[g])
        audited = {name: d.verdict_of(g) for name, d in self.diagnosis.items()}
        out: dict[str, Any] = {
            "grasp": b.names[g] if b.names else str(g),
            "index": g,
            "n": int(b.sizes[g]),
            "mu": float(b.mu[g]),
            "half_angle_deg": math.degrees(math.atan(float(b.mu[g]))),
            "rho": float(b.rho[g]),
            "rho_source": "given" if bool(b.rho_given[g]) else RHO_RULE,
            "sigma_rel": float(self.sigma_rel[g]),
            "verdicts": verdicts,
            "values": values,
            "cause": None if cause < 0 else GRASP_CAUSES[cause],
        }
        if audited:
            out["audited"] = audited
        if b.contact == "soft":
            out["gamma"] = float(b.gamma[g])
        for mv in self.methods.values():
            for key, arr in mv.extra.items():
                out[key] = num(float(arr[g]))
        return out

    def results(self) -> list[dict[str, Any]]:
        """One object per grasp: verdicts, values, rho and its source, cause."""
        return [self._grasp(g) for g in range(self.grasps)]

    def disagreements(self, limit: int | None = None) -> list[dict[str, Any]]:
        idx = np.flatnonzero(self.cause >= 0)
        return [self._grasp(int(g)) for g in idx[:limit]]

    def to_dict(self, *, per_grasp: bool = True, limit: int | None = None) -> dict[str, Any]:
        """The JSON document of ``dualgrasp check --grasps``."""
        b = self.batch
        d: dict[str, Any] = {
            "grasps": self.grasps,
            "source": b.source,
            "dimension": b.dim,
            "contact": b.contact,
            "cone": self.cone,
            "pyramid_edges": self.k if b.dim == 3 else None,
            "contacts_per_grasp": {str(n): int(idx.size) for n, idx in b.groups().items()},
            "rho": RHO_RULE + " unless given per grasp",
            "band": self.band,
            "methods": self.method_counts(),
            "method_info": {name: get_grasp_method(name).info() for name in self.methods},
            "status": {name: mv.status_counts() for name, mv in self.methods.items()},
            "causes": self.causes(),
            "unexplained": self.unexplained,
            "disagreements": self.disagreements(limit),
            "seconds": {name: mv.seconds for name, mv in self.methods.items()},
            "notes": list(b.notes) + list(self.notes),
            "diagnosis": {name: d.to_dict() for name, d in self.diagnosis.items()},
            "findings": [f.to_dict() for f in self.findings()],
            "allow": self.allow.to_list() if self.allow else [],
        }
        if per_grasp:
            d["results"] = self.results()
        return d


def _check_options(options: Mapping[str, Any] | None, names: Sequence[str]) -> None:
    # The n-contact programs' options: those of the pair programs but the pairs' tau.
    backends = [str(m.backend) for m in map(get_grasp_method, names) if m.uses_solver]
    check_solver_options(options, backends, known=GRASP_SOLVER_OPTIONS)


def evaluate_grasps(
    batch: GraspBatch,
    methods: Sequence[str] | str | None = None,
    *,
    k: int = GRASP_PYRAMID_EDGES,
    solver_options: Mapping[str, Any] | None = None,
    linf: bool = False,
) -> dict[str, GraspVerdicts]:
    """Run the named oracles (default: the registry's defaults) on ``batch``, by name.

    The per-method API for other layers (meshes, benchmarks): no classification.

    Examples
    --------
    >>> from dualgrasp.grasps.model import GraspBatch
    >>> b = GraspBatch.from_lists([[[0, 0, 0], [1, 0, 0]]], [[[1, 0, 0], [-1, 0, 0]]], mu=0.3)
    >>> evaluate_grasps(b, "socp,hull")["hull"].verdict.tolist()
    [0]
    """
    names = resolve_grasp_methods(methods)
    _check_options(solver_options, names)
    ctx = GraspContext(batch=batch, k=int(k), solver_options=dict(solver_options or {}), linf=linf)
    return {name: get_grasp_method(name).evaluate(ctx) for name in names}


def crosscheck_grasps(
    grasps: GraspBatch | str | Path,
    half_angle_deg: float | Friction | None = None,
    *,
    contact: str | None = None,
    cone: str = "all",
    methods: Sequence[str] | str | None = None,
    backend: str = "direct",
    k: int | None = None,
    gamma: float | None = None,
    linf: bool = False,
    band: float = GRASP_BAND,
    solver_options: Mapping[str, Any] | None = None,
    external: Sequence[Any] | Mapping[str, Any] | None = None,
    probes: int = GRASP_PROBES,
    allow: Any = None,
    mu_from: str | None = None,
    lenient: bool = False,
    solver: str | None = None,
) -> GraspCrossCheck:
    """Every oracle on every grasp, and a cause for every disagreement.

    Parameters
    ----------
    grasps : GraspBatch or path
        A batch, or a grasp file (`dualgrasp.grasps.io.read_grasps`).
    half_angle_deg : float or Friction, optional
        Friction half-angle in degrees, or a :class:`~dualgrasp.friction.Friction` (its mu
        is used as given: ``Friction.from_mu(0.5)`` is mu = 0.5 exactly): for a batch it replaces every grasp's mu; for a file it is
        the mu of the grasps that give none, and where grasps give their own, ``mu_from``
        must say which wins (`dualgrasp.grasps.io.read_grasps`).
    contact : {"frictionless", "hard", "soft"}, optional
        Replaces the batch's contact model.
    cone : {"all", "exact"} or "pyramid:K"
        ``exact``: only exact-cone oracles; ``pyramid:K``: every oracle, pyramids of K edges;
        ``all``: every oracle, k = ``k`` or GRASP_PYRAMID_EDGES.
    methods : names, optional
    backend : {"direct", "cvxpy", "both"}
        Which solver path runs the programs (the CLI's ``--solver``), as in
        :func:`dualgrasp.crosscheck`.
    gamma : float, optional
        Torsional coefficient (a length) of soft contacts, for every grasp.
    linf : bool
        Also the hull's L-infinity epsilon (n <= 4).
    external : list or dict, optional
        Users' n-contact functions (callables or ``--method`` specifications; a dict names
        them), run on the grasps and ``probes`` probe grasps and diagnosed
        (`dualgrasp.diagnosis.grasps`); they take no part in the causes.
    allow : str or list of str, optional
        Patterns accepted in the audited methods (``PATTERN`` or ``METHOD=PATTERN``,
        `dualgrasp.diagnosis.gate.Allow`): their findings then pass :meth:`GraspCrossCheck.problems`.
    mu_from : {"file", "angle"}, optional
        For a file: which friction wins where a grasp gives its own mu beside
        ``half_angle_deg``.
    lenient : bool
        For a file: unknown keys and columns are a note, not an error.
    solver : str, optional
        Deprecated name of ``backend`` (version 0.1).
    """
    if solver is not None:  # the 0.1 name of `backend`, as crosscheck's
        warnings.warn("crosscheck_grasps(solver=...) is deprecated: use backend=...", DeprecationWarning, stacklevel=2)  # fmt: skip
        backend = solver
    rules = gate.Allow.parse(allow)  # refused before any work
    band = check_band(band)  # the pairs' rule: finite and >= 0
    _check_options(solver_options, resolve_grasp_methods(methods, backend=backend))
    start = time.perf_counter()
    # a Friction's mu as given, not tan(radians(its degrees))
    mu = None if half_angle_deg is None else Friction.of(half_angle_deg).mu
    if isinstance(grasps, GraspBatch):
        batch = grasps if mu is None else grasps.with_mu(mu)
    elif isinstance(grasps, str | Path):
        batch = read_grasps(grasps, mu=mu, contact=contact, mu_from=mu_from, lenient=lenient)
    else:
        raise InputError(f"grasps must be a GraspBatch or a file path, got {type(grasps).__name__}")
    if contact is not None and (contact != batch.contact or gamma is not None):
        batch = batch.with_contact(contact, gamma)
    elif gamma is not None:
        batch = batch.with_contact(batch.contact, gamma)
    if cone == "all":
        kind, kk = "all", None
    else:
        kind, kk = parse_cone(cone)
    edges = int(kk if kk is not None else (k if k is not None else GRASP_PYRAMID_EDGES))
    names = resolve_grasp_methods(
        methods, backend=backend, cone="exact" if kind == "exact" else "all"
    )
    runs = evaluate_grasps(batch, names, k=edges, solver_options=solver_options, linf=linf)
    sigma = sigma_of_batch(batch)
    pairs = [(get_grasp_method(n), mv) for n, mv in runs.items()]
    cause = classify_grasps(pairs, sigma, batch.dim, band)
    notes = ("in the plane a friction cone is exactly its two edges: pyramids are exact",) if batch.dim == 2 else ()  # fmt: skip
    diagnosis = {}
    if external:
        items = list(external.items()) if isinstance(external, Mapping) else [(None, x) for x in external]  # fmt: skip
        for name, item in items:
            gf = as_grasp_function(item, name)
            if name is not None and gf.name != name:
                gf = replace(gf, name=str(name))
            if gf.name in diagnosis:
                raise InputError(f"two audited methods are named {gf.name!r}; use NAME=module:attr")  # fmt: skip
            diagnosis[gf.name] = diagnose_grasp_function(gf, batch, probes=probes)
    return GraspCrossCheck(
        batch=batch, methods=runs, cause=cause, sigma_rel=sigma, k=edges,
        cone=cone if kind != "all" else f"exact and pyramid:{edges}", band=band,
        seconds_total=time.perf_counter() - start, notes=notes, diagnosis=diagnosis, allow=rules,
    )  # fmt: skip
