"""Helpers for users' test suites: an assertion, pytest fixtures and hypothesis strategies.

- :func:`assert_methods_agree` cross-checks a shape (every method on every sampled pair)
  and fails with a readable message listing the disagreeing pairs and their causes;
- the pytest plugin (:mod:`dualgrasp.testing.plugin`, loaded automatically once dualgrasp
  is installed) adds the fixtures ``dualgrasp_shape``, ``dualgrasp_crosscheck`` and
  ``dualgrasp_assert_agree`` and the options ``--dualgrasp-samples``, ``--dualgrasp-mode``,
  ``--dualgrasp-strict``, ``--dualgrasp-solver``;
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

if TYPE_CHECKING:  # pragma: no cover - typing only
    from collections.abc import Sequence

    from dualgrasp.compare.crosscheck import CrossCheck
    from dualgrasp.geometry.shapes import Shape
    from dualgrasp.io.files import ContactPairs

__all__ = [
    "MethodsDisagree",
    "assert_methods_agree",
    "format_disagreements",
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

_STRATEGIES = frozenset(__all__[3:])


class MethodsDisagree(AssertionError):
    """Raised by :func:`assert_methods_agree`; ``crosscheck`` holds the full result."""

    def __init__(self, message: str, crosscheck: CrossCheck) -> None:
        super().__init__(message)
        self.crosscheck = crosscheck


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
            "dual test's sign-blindness on non-convex shapes, docs/method.md section 3)"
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
) -> CrossCheck:
    """Cross-check every method on every sampled pair; fail if they disagree.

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
        dual_projective, closed_form, lp, socp).
    limit : int
        Pairs listed in the failure message.

    Returns
    -------
    CrossCheck
        The result, for further assertions.

    Raises
    ------
    MethodsDisagree
        An ``AssertionError`` whose message lists the disagreeing pairs and causes.
    dualgrasp.errors.InputError
        A bad shape, angle or option.

    Examples
    --------
    >>> cc = assert_methods_agree("L-shape", 45, samples=30)  # orientation pairs are explained
    >>> cc.causes()["orientation"] > 0
    True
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
    )
    # The same rule as the exit status of `dualgrasp check`: unexplained disagreements and
    # methods that raised fail; strict also fails on every explained disagreement.
    failing = bool(cc.flagged.any()) if strict else bool(cc.problems())
    if failing:
        message = format_disagreements(cc, strict=strict, limit=limit)
        raised = [p for p in cc.problems() if p.startswith("method ")]
        raise MethodsDisagree("; ".join([message, *raised]) if raised else message, cc)
    return cc


def __getattr__(name: str) -> Any:
    # The strategies import hypothesis: only when one is asked for.
    if name in _STRATEGIES:
        from dualgrasp.testing import strategies

        return getattr(strategies, name)
    raise AttributeError(f"module 'dualgrasp.testing' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | _STRATEGIES)
