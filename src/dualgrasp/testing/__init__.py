"""Helpers for users' test suites: an assertion, pytest fixtures and hypothesis strategies.

- :func:`assert_methods_agree` cross-checks a shape (every method on every sampled pair)
  and fails with a readable message listing the disagreeing pairs and their causes, and
  fails when an audited method of yours (``methods={"mine": f}``) disagrees with the
  reference at all: a *finding*, named with its pattern, the share it explains and three
  example pairs (``allow=["squeeze-only"]`` accepts a known, documented behaviour);
- :func:`assert_grasps_agree` is the same for n-contact grasps (a grasp file or a
  :class:`~dualgrasp.grasps.model.GraspBatch`, your ``f(points, normals, mu)``);
- the pytest plugin (:mod:`dualgrasp.testing.plugin`, loaded automatically once dualgrasp
  is installed) adds the fixtures ``dualgrasp_shape``, ``dualgrasp_crosscheck`` and
  ``dualgrasp_assert_agree``, ``dualgrasp_assert_grasps_agree`` and the options
  ``--dualgrasp-samples``, ``--dualgrasp-mode``, ``--dualgrasp-strict``,
  ``--dualgrasp-solver``, ``--dualgrasp-allow``;
- hypothesis strategies (:mod:`dualgrasp.testing.strategies`, importable from here too):
  ``convex_polygons``, ``star_polygons``, ``regular_polygons``, ``ellipses``,
  ``superellipses``, ``splines``, ``combs``, ``grasp_shapes``, ``half_angles`` and
  ``contact_pairs``.

This package imports nothing heavy until it is used (the plugin loads in every pytest run):
the cross-checker is imported by the assertion, hypothesis by the strategies.

Examples
--------
>>> from dualgrasp.testing import assert_methods_agree
>>> cc = assert_methods_agree("square", 30, samples=24)
>>> cc.pairs, cc.unexplained
(552, 0)
>>> try:
...     assert_methods_agree("comb", 30, samples=24, strict=True)
... except AssertionError as exc:
...     print(str(exc).splitlines()[0])
methods disagree on comb at 30 deg (mode any, 24 samples): 68 of 552 pairs (strict: every disagreement fails); causes: orientation 68
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from dualgrasp.config import GRASP_PROBES

if TYPE_CHECKING:  # pragma: no cover - typing only
    from collections.abc import Sequence

    from dualgrasp.compare.crosscheck import CrossCheck
    from dualgrasp.geometry.shapes import Shape
    from dualgrasp.io.files import ContactPairs

__all__ = [
    "MethodsDisagree",
    "GraspsDisagree",
    "assert_methods_agree",
    "assert_grasps_agree",
    "ScoresDiffer",
    "assert_scores_exact",
    "format_disagreements",
    "format_findings",
    "convex_polygons",
    "star_polygons",
    "regular_polygons",
    "ellipses",
    "superellipses",
    "splines",
    "combs",
    "grasp_shapes",
    "half_angles",
    "contact_pairs",
]

_STRATEGIES = frozenset(__all__[__all__.index("convex_polygons") :])


class MethodsDisagree(AssertionError):
    """Raised by :func:`assert_methods_agree`; ``crosscheck`` holds the full result and
    ``findings`` the verdicts on the audited methods that fail."""

    def __init__(self, message: str, crosscheck: CrossCheck, findings: Sequence[Any] = ()) -> None:  # fmt: skip
        super().__init__(message)
        self.crosscheck = crosscheck
        self.findings = list(findings)


class GraspsDisagree(AssertionError):
    """Raised by :func:`assert_grasps_agree`; ``crosscheck`` holds the full result and
    ``findings`` the verdicts on the audited methods that fail."""

    def __init__(self, message: str, crosscheck: Any, findings: Sequence[Any] = ()) -> None:
        super().__init__(message)
        self.crosscheck = crosscheck
        self.findings = list(findings)


def format_findings(findings: Sequence[Any], where: str, examples: int = 3) -> str:
    """The failure message for audited methods with a finding: per method its headline (the
    pattern with its parameter and the share it explains, or "unexplained" with the closest
    pattern) and ``examples`` example pairs or grasps.

    Examples
    --------
    >>> from dualgrasp.diagnosis.gate import Finding
    >>> f = Finding("mine", "pairs", "sign-blind", explained=1.0, disagreements=348,
    ...             compared=9900, examples=("pair (3, 7) at s = (1.2, 4.5): method yes, not force closure",))
    >>> print(format_findings([f], "comb at 30 deg"))
    audited method disagrees with the reference on comb at 30 deg:
      mine: sign-blind: explains 100.0% of its 348 disagreements with the reference
        e.g. pair (3, 7) at s = (1.2, 4.5): method yes, not force closure
    """
    n = len(findings)
    lines = [f"audited method{'s' if n > 1 else ''} disagree{'' if n > 1 else 's'} with the reference on {where}:"]  # fmt: skip
    for f in findings:
        lines += [f"  {x}" for x in f.lines(examples)]
        if f.errors and f.verdict == "correct":
            lines.append("    (it raised on those pairs: they are undecided)")
    return "\n".join(lines)


def _verdict_letters(verdicts: dict[str, bool | None]) -> str:
    return " ".join(f"{k}={'-' if v is None else 'Y' if v else 'n'}" for k, v in verdicts.items())


def format_disagreements(cc: CrossCheck, *, strict: bool = False, limit: int = 10) -> str:
    """The failure message of :func:`assert_methods_agree` for a cross-check.

    Lists the pairs that fail (every disagreement when ``strict``, the unexplained ones
    otherwise), each with its contacts, every method's verdict (Y, n, - undecided), the
    force-closure margin and its cause.
    """
    causes = {k: v for k, v in cc.causes().items() if v}
    failing = [
        d for d in cc.disagreements() if strict or d["cause"] == "unexplained"
    ]  # fmt: skip
    where = f"{cc.shape} at {cc.half_angle_deg:g} deg (mode {cc.mode}"
    where += f", {cc.samples} samples)" if cc.samples else ", explicit pairs)"
    rule = "strict: every disagreement fails" if strict else "only unexplained ones fail"
    lines = [
        f"methods disagree on {where}: {len(failing):,} of {cc.pairs:,} pairs ({rule}); causes: "
        + (", ".join(f"{k} {v:,}" for k, v in causes.items()) or "none")
    ]
    for d in failing[:limit]:
        s = "" if d["s1"] is None else f" s = ({d['s1']:.4f}, {d['s2']:.4f})"
        m = d["margin_rad"]
        margin = "n/a" if m is None else f"{math.degrees(m):.4g} deg"
        lines.append(
            f"  pair ({d['i']}, {d['j']}){s}: {d['cause']}; {_verdict_letters(d['verdicts'])}; "
            f"force-closure margin {margin}"
        )
    if len(failing) > limit:
        lines.append(f"  ... and {len(failing) - limit:,} more")
    if strict and causes and set(causes) <= {"boundary", "orientation", "origin", "corner", "degenerate", "inconclusive"}:  # fmt: skip
        lines.append(
            "  (every cause here is explained: strict=False would pass; 'orientation' is the "
            "dual test's sign-blindness on non-convex shapes, docs/method.md#fact-1)"
        )
    return "\n".join(lines)


def assert_methods_agree(
    shape: Shape | ContactPairs | str | Path,
    angle: float,
    *,
    samples: int = 100,
    mode: str = "any",
    strict: bool = False,
    methods: Sequence[str] | str | None = None,
    solver: str = "direct",
    band: float | None = None,
    limit: int = 10,
    allow: str | Sequence[str] | None = None,
) -> CrossCheck:
    """Cross-check every method on every sampled pair; fail if they disagree.

    The rule is the command line's (:mod:`dualgrasp.diagnosis.gate`): built-in methods that
    disagree without a known cause fail (with ``strict``, any disagreement among them), and
    so does an audited method of yours that disagrees with the reference on any pair outside
    the band, or raised, unless ``allow`` accepts its pattern.

    Parameters
    ----------
    shape : Shape, str or Path
        A shape, a built-in name (``"comb"``) or a shape file (``.json``, ``.csv``, ...);
        explicit :class:`~dualgrasp.io.files.ContactPairs` are accepted too.
    angle : float
        Friction-cone half-angle in degrees, in [0, 90).
    samples : int
        Contacts sampled on the shape (all ``samples * (samples - 1)`` ordered pairs).
    mode : {"any", "squeeze", "spread"}
    strict : bool
        False: only *unexplained* disagreements fail (explained causes such as
        ``orientation`` on non-convex shapes or ``boundary`` pairs pass). True: any
        disagreement fails.
    methods, solver, band
        As for :func:`dualgrasp.compare.crosscheck.crosscheck` (default methods: dual,
        dual_projective, closed_form, lp, socp); ``methods={"closed_form": None, "mine": f}``
        audits your ``f(p1, n1, p2, n2, mu)`` against the closed form.
    limit : int
        Pairs listed in the failure message.
    allow : str or list of str, optional
        Patterns of your method accepted as known behaviour, ``PATTERN`` or
        ``METHOD=PATTERN`` (``"squeeze-only"`` for code that is squeeze-only on purpose).

    Returns
    -------
    CrossCheck
        The result, for further assertions.

    Raises
    ------
    MethodsDisagree
        An ``AssertionError`` whose message names each audited method's finding (pattern,
        share explained, three example pairs) and lists the disagreeing pairs and causes.
    dualgrasp.errors.InputError
        A bad shape, angle or option.

    Examples
    --------
    >>> cc = assert_methods_agree("L-shape", 45, samples=30)  # orientation pairs are explained
    >>> cc.causes()["orientation"] > 0
    True
    >>> def squeeze(p1, n1, p2, n2, mu):  # a squeeze-only test, squeeze-only on purpose
    ...     d = p2 - p1
    ...     ok = lambda n, f: abs(f[0] * n[1] - f[1] * n[0]) < mu * (f @ n)  # noqa: E731
    ...     return bool(ok(n1, d) and ok(n2, -d))
    >>> try:
    ...     assert_methods_agree("comb", 30, samples=24, methods={"closed_form": None, "mine": squeeze})
    ... except AssertionError as exc:
    ...     print(str(exc).splitlines()[1])
      mine: squeeze-only: explains 100.0% of its 28 disagreements with the reference
    >>> cc = assert_methods_agree("comb", 30, samples=24, methods={"closed_form": None, "mine": squeeze},
    ...                           allow="squeeze-only")
    """
    from dualgrasp.compare.crosscheck import DEFAULT_BAND, crosscheck

    cc = crosscheck(
        shape if not isinstance(shape, Path) else str(shape),
        angle,
        samples=samples,
        mode=mode,
        methods=methods,
        backend=solver,
        band=DEFAULT_BAND if band is None else band,
        allow=allow,
    )
    # The rule of `dualgrasp check`'s exit status (dualgrasp.diagnosis.gate): unexplained
    # disagreements of the built-in methods, and audited methods with a finding or that
    # raised, fail; strict also fails on every explained disagreement of the built-ins.
    failing_findings = [f for f in cc.findings() if f.fails]
    builtin = bool(cc.flagged.any()) if strict else bool(cc.unexplained)
    if builtin or failing_findings:
        where = f"{cc.shape} at {cc.half_angle_deg:g} deg (mode {cc.mode})"
        parts = [format_findings(failing_findings, where)] if failing_findings else []
        if builtin:
            parts.append(format_disagreements(cc, strict=strict, limit=limit))
        raise MethodsDisagree("\n".join(parts), cc, failing_findings)
    return cc


def assert_grasps_agree(
    grasps: Any,
    angle: float | None = None,
    *,
    methods: Any = None,
    contact: str | None = None,
    cone: str = "all",
    probes: int = GRASP_PROBES,
    allow: str | Sequence[str] | None = None,
    mu_from: str | None = None,
    lenient: bool = False,
    limit: int = 10,
) -> Any:
    """The n-contact twin of :func:`assert_methods_agree`: every oracle on every grasp, and
    your n-contact functions audited; fail by the same rule.

    Parameters
    ----------
    grasps : GraspBatch, str or Path
        A batch or a grasp file (`dualgrasp.grasps.io.read_grasps`: JSON, JSON Lines, CSV).
    angle : float, optional
        Friction half-angle in degrees (see :func:`dualgrasp.compare.grasps.crosscheck_grasps`).
    methods : str, list or dict, optional
        Built-in oracle names, and your functions ``f(points (n, d), normals (n, d), mu)``
        as ``{"mine": f}`` (built-in names in the dict, value None, select the oracles).
    contact, cone, probes, mu_from, lenient
        As for :func:`dualgrasp.compare.grasps.crosscheck_grasps` (``probes``: random probe grasps
        your functions also answer, 0 for none).
    allow : str or list of str, optional
        Patterns of your functions accepted as known behaviour (``PATTERN`` or
        ``METHOD=PATTERN``).
    limit : int
        Grasps listed in the failure message.

    Returns
    -------
    GraspCrossCheck

    Raises
    ------
    GraspsDisagree
        An ``AssertionError`` naming each audited function's finding (``pyramid-k (k = 4,
        inscribed)``, the share explained, three example grasps), or the built-in oracles'
        unexplained disagreements.

    Examples
    --------
    >>> from dualgrasp.grasps.model import GraspBatch
    >>> b = GraspBatch.from_lists([[[0, 0], [1, 0]]], [[[1, 0], [-1, 0]]], mu=0.3)
    >>> assert_grasps_agree(b, methods={"mine": lambda p, n, mu: True}, probes=0).grasps
    1
    >>> try:
    ...     assert_grasps_agree(b, methods={"mine": lambda p, n, mu: False}, probes=0)
    ... except AssertionError as exc:
    ...     print(str(exc).splitlines()[1].split(";")[0])
      mine: unexplained disagreements: 1 with the reference that no known pattern explains
    """
    from dualgrasp.compare.grasps import crosscheck_grasps
    from dualgrasp.methods.registry import grasp_method_names

    builtin: Any = methods
    external: dict[str, Any] = {}
    if isinstance(methods, dict):
        known = set(grasp_method_names())
        builtin = [k for k, v in methods.items() if k in known and v is None] or None
        external = {k: v for k, v in methods.items() if not (k in known and v is None)}
    cc = crosscheck_grasps(
        grasps if not isinstance(grasps, Path) else str(grasps), angle, contact=contact,
        cone=cone, methods=builtin, external=external or None, probes=probes, allow=allow,
        mu_from=mu_from, lenient=lenient,
    )  # fmt: skip
    failing_findings = [f for f in cc.findings() if f.fails]
    if cc.unexplained or failing_findings:
        count = f"{cc.grasps:,} grasp{'' if cc.grasps == 1 else 's'}"
        where = f"{cc.batch.source or 'the grasps'} ({count}, {cc.batch.contact} contacts)"
        parts = [format_findings(failing_findings, where)] if failing_findings else []
        if cc.unexplained:
            rows = [d for d in cc.disagreements() if d["cause"] == "unexplained"]
            parts.append(
                f"the built-in oracles disagree without a known cause on {len(rows):,} grasps:"
            )
            for d in rows[:limit]:
                parts.append(
                    f"  grasp {d['grasp']} (n = {d['n']}): {_verdict_letters(d['verdicts'])}"
                )
        raise GraspsDisagree("\n".join(parts), cc, failing_findings)
    return cc


class ScoresDiffer(AssertionError):
    """Raised by :func:`assert_scores_exact`; ``audit`` holds the full
    :class:`~dualgrasp.diagnosis.scores.ScoreAudit`."""

    def __init__(self, message: str, audit: Any) -> None:
        super().__init__(message)
        self.audit = audit


def assert_scores_exact(
    scorer: Any,
    grasps: Any,
    *,
    friction: Sequence[float] | None = None,
    contact: str | None = None,
    probes: bool = True,
    allow: str | Sequence[str] | None = None,
) -> Any:
    """Your benchmark scorer's friction-list scores equal the exact scores on every grasp
    (and on the designed probes), or the failure names the slip.

    Parameters
    ----------
    scorer : callable or specification
        ``f(points (n, d), normals (n, d), mu) -> bool``, as for ``dualgrasp score --method``.
    grasps : GraspBatch, str or Path
        A batch or a grasp file.
    friction : sequence of float, optional
        The list (default GraspNet's).
    contact : str, optional
        The exact scores' contact model (default: the batch's; a file's, else soft in 3-D).
    probes : bool
        Also the designed probes (cone edges, spread and mixed grasps).
    allow : str or list of str, optional
        Slips accepted as known behaviour.

    Returns
    -------
    ScoreAudit

    Raises
    ------
    ScoresDiffer
        An ``AssertionError`` naming the slips, the share they explain and example grasps.

    Examples
    --------
    >>> from dualgrasp.grasps.model import GraspBatch
    >>> b = GraspBatch.from_lists([[[0, 0], [1, 0]]], [[[1, 0], [-1, 0]]], mu=1.0)
    >>> _ = assert_scores_exact(lambda p, n, mu: True, b, probes=False)  # mu* = 0: always yes
    >>> try:
    ...     assert_scores_exact(lambda p, n, mu: True, b)
    ... except AssertionError as exc:
    ...     print(str(exc).splitlines()[1].split(":")[1].strip())
    unexplained disagreements
    """
    from dualgrasp.config import GRASPNET_FRICTION, SCORE_CONTACT
    from dualgrasp.diagnosis.gate import judge
    from dualgrasp.diagnosis.scores import audit_scores
    from dualgrasp.grasps.io import read_grasps
    from dualgrasp.grasps.model import GraspBatch

    if isinstance(grasps, GraspBatch):
        batch = grasps if contact is None else grasps.with_contact(contact)
    else:
        batch = read_grasps(str(grasps), mu=1.0, contact=contact, mu_from="file", default_contact=SCORE_CONTACT)  # fmt: skip
    audit = audit_scores(scorer, batch, friction=friction or GRASPNET_FRICTION, probes=probes)
    finding = judge([audit.finding()], allow)[0]
    if finding.fails:
        where = f"{batch.source or 'the grasps'} ({batch.count:,} grasps, {batch.contact} contacts)"
        raise ScoresDiffer(format_findings([finding], where), audit)
    return audit


def __getattr__(name: str) -> Any:
    # The strategies import hypothesis: only when one is asked for.
    if name in _STRATEGIES:
        from dualgrasp.testing import strategies

        return getattr(strategies, name)
    raise AttributeError(f"module 'dualgrasp.testing' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(__all__) | _STRATEGIES)
