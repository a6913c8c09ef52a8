"""The one interface every method implements, and the results it returns.

A method (the dual-space test, a closed form, a conic program on a backend, a user's function
behind an adapter) is an object that declares what it decides and evaluates a
:class:`~dualgrasp.geometry.pairs.PairBatch` into a :class:`MethodVerdicts`. The cross-checker,
the classifier, the report, ``verify``, the bench, the CLI and the pytest plugin read these
declarations; none of them branches on a method's name.

Examples
--------
>>> from dualgrasp.methods import get_method
>>> m = get_method("dual")
>>> m.decides, m.tier, m.sign_blind
('sign_blind', 'fast', True)
"""

from __future__ import annotations

import abc
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import MODES
from dualgrasp.geometry.pairs import PairBatch
from dualgrasp.oracle import TIERS, Capabilities, Oracle

__all__ = [
    "SIGN_BLIND",
    "FORCE_CLOSURE",
    "TIERS",
    "Method",
    "MethodVerdicts",
    "PairFacts",
    "EvalContext",
    "ProgressFn",
]

#: What a method decides: whether the pair's line lies in both double cones (the dual
#: test, blind to which way a finger pushes), or force closure in the requested mode.
SIGN_BLIND = "sign_blind"
FORCE_CLOSURE = "force_closure"

ProgressFn = Callable[[str, int, int], None]


@dataclass(frozen=True, eq=False)
class MethodVerdicts:
    """One method's answers over the M pairs.

    Attributes
    ----------
    name : str
    verdict : int8 (M,)
        :class:`~dualgrasp.config.Verdict` values: 1 force closure / graspable, 0 not,
        -1 undecided.
    value : float (M,)
        The method's own measure: angular margin (radians) for ``closed_form`` and the
        dual methods' sign-blind margin (array-like: the cross-check's margin columns,
        computed when read), the optimum t for the programs.
    status : tuple of str
        Names of the per-pair status codes used in ``status_code``.
    status_code : integer (M,)
        Index into ``status`` per pair (uint8 for the fast methods: one byte a pair).
    seconds : float
        Wall time of this method over all pairs.
    origin_unresolved : bool (M,) or None
        Pairs the method could not place because of the origin constraint (the literal
        dual construction only); the classifier's ``origin`` cause.
    paper_rule_insufficient : int
        Pairs for which the paper's translation direction had no admissible t.
    output : object, optional
        The method's raw output where a later step needs more (an external method's
        :class:`~dualgrasp.methods.external.MethodOutput`, for its diagnosis).
    """

    name: str
    verdict: NDArray[np.int8]
    value: Any
    status: tuple[str, ...]
    status_code: NDArray[np.integer[Any]]
    seconds: float
    origin_unresolved: NDArray[np.bool_] | None = None
    paper_rule_insufficient: int = 0
    output: Any = field(default=None, repr=False)

    def __repr__(self) -> str:
        return f"MethodVerdicts({self.name!r}, pairs={len(self.verdict)}, {self.counts()})"

    def counts(self) -> dict[str, int]:
        """``closure``, ``no_closure`` and ``undecided`` counts (the JSON keys of ``check``).

        ``inconclusive`` repeats ``undecided``: it is the key of version 0.1, kept so that
        scripts reading it do not break (deprecated: "inconclusive" now names only the
        cause of a pair whose solver did not report Solved).
        """
        v = self.verdict
        undecided = int(np.count_nonzero(v == -1))
        return {
            "closure": int(np.count_nonzero(v == 1)),
            "no_closure": int(np.count_nonzero(v == 0)),
            "undecided": undecided,
            "inconclusive": undecided,
        }

    def status_counts(self) -> dict[str, int]:
        """Pairs per status name (only the names that occur)."""
        c = np.bincount(self.status_code.astype(np.intp), minlength=len(self.status))
        return {name: int(n) for name, n in zip(self.status, c, strict=True) if n}


@dataclass(frozen=True, eq=False)
class PairFacts:
    """Per-pair facts of the closed forms, computed once by the cross-checker for all methods.

    Attributes
    ----------
    margin : float (M,), array-like
        Two-sided Nguyen force-closure margin in the mode, radians (the cross-checker's
        :class:`~dualgrasp.compare.crosscheck.PairColumn`: computed when read, not stored).
    dual_margin : float (M,), array-like
        Sign-blind margin (the dual test's closed form), radians, likewise.
    epsilon : float (M,)
        Ferrari-Canny epsilon (L1); a read-only NaN constant when not computed.
    degenerate, corner : bool (M,)
        (``corner`` is a read-only False constant when no contact sits on a corner.)
    verdict : int8 (M,)
        The closed form's force-closure verdict.
    seconds : float
        Wall time of the closed forms.
    margin_source : object, optional
        What computes ``margin`` and ``dual_margin`` by slices (the cross-checker's).
    """

    margin: Any
    dual_margin: Any
    epsilon: NDArray[np.float64]
    degenerate: NDArray[np.bool_]
    corner: NDArray[np.bool_]
    verdict: NDArray[np.int8]
    seconds: float
    margin_source: Any = field(default=None, repr=False)


@dataclass(frozen=True, eq=False)
class EvalContext:
    """Everything a method needs besides the pairs: the friction, the mode, the settings.

    Attributes
    ----------
    batch : PairBatch
    theta : float
        Friction half-angle, radians.
    mode : str
    base_height : float
        y_R of the dual construction.
    facts : PairFacts
    chunk, workers : int
        Pairs per slice and threads for vectorised work.
    solver_options : mapping
        Passed to the programs' solver (``max_iter``, ``settings``...).
    progress : callable(method, done, total) or None
    """

    batch: PairBatch
    theta: float
    mode: str
    base_height: float
    facts: PairFacts
    chunk: int
    workers: int
    solver_options: Mapping[str, Any] = field(default_factory=dict)
    progress: ProgressFn | None = None


class Method(Oracle, abc.ABC):
    """An oracle of planar contact pairs (the n = 2, d = 2 grasps): the declarations and `evaluate`.

    The declarations are those of :class:`~dualgrasp.oracle.Oracle`; ``decides`` and
    ``modes`` give its :class:`~dualgrasp.oracle.Capabilities` (two hard contacts in the
    plane, whose friction cones are exact).

    Attributes
    ----------
    name : str
        Unique name (the registry key, the JSON key, the CLI's ``--methods`` word).
    decides : {"sign_blind", "force_closure"}
    modes : tuple of str
        The modes whose verdict it gives (a sign-blind method ignores the mode).
    tier : {"fast", "solver", "cvxpy", "external"}
    status_labels : tuple of str
    description : str
        One line for reports and ``--help``.
    default : bool
        Run when the user names no method.
    family : str
        Methods of one family answer the same question by different means; ``--solver``
        picks a family's member by its ``backend`` (``lp`` on ``direct`` or ``cvxpy``).
    backend : str or None
        The solver path, for methods that call one.
    uses_solver : bool
        Its undecided pairs are solver statuses other than Solved (cause ``inconclusive``).
    builtin : bool
        Part of the classifier's causes (external methods get a diagnosis instead).
    """

    input: str = "pairs"
    decides: str = FORCE_CLOSURE
    modes: tuple[str, ...] = MODES
    uses_solver: bool = False

    @property
    def capabilities(self) -> Capabilities:
        """Two hard contacts in the plane, in the declared modes."""
        return Capabilities(decides=(self.decides,), modes=self.modes)

    @property
    def sign_blind(self) -> bool:
        """True for methods that test lines, not forces (they cannot see a finger's sign)."""
        return self.decides == SIGN_BLIND

    @abc.abstractmethod
    def evaluate(self, ctx: EvalContext) -> MethodVerdicts:
        """Decide every pair of ``ctx.batch``; undecided (-1) on corner and degenerate pairs."""

    def info(self) -> dict[str, Any]:
        """The declarations, JSON-ready."""
        return {
            "name": self.name,
            "decides": self.decides,
            "modes": list(self.modes),
            "tier": self.tier,
            "family": self.family or self.name,
            "backend": self.backend,
            "status_labels": list(self.status_labels),
            "description": self.description,
            "default": self.default,
        }

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self.name!r} ({self.decides}, {self.tier})>"
