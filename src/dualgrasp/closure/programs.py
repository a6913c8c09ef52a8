"""THE one definition of the per-pair force-closure programs (docs/method.md#oracles).

Each pair's program is written here once, in the conic form both solver paths read
(Clarabel's: minimise ``qᵀx`` subject to ``A x + s = b``, ``s ∈ K``, with ``P = 0``):

- ``"socp"``: x = (f1n, f1t, f2n, f2t, t); maximise t s.t. ``G f = 0``,
  ``(μ f_in - t, f_it) ∈ Q2`` for i = 1, 2 and ``||f||_2 <= 1``.
- ``"lp"``: the same with each cone as two half-planes ``μ f_in ± f_it >= t`` and
  ``||f||_inf <= 1``.
- ``"edge_lp"``: x = (k1+, k1-, k2+, k2-, t); maximise t s.t. ``W k = 0``, ``1ᵀk <= 1``,
  ``k >= t`` over the four unit cone-edge wrenches W (rank W = 3 is checked by the caller, see
  `dualgrasp.closure.common.is_degenerate`).
- mode ``"squeeze"`` adds ``F1 · d >= 0`` and ``"spread"`` adds ``F1 · d <= 0``, with F1
  finger 1's force in the world frame and ``d = (p2 - p1)/|p2 - p1|``.

Why ``1ᵀk <= 1`` and not the textbook's ``1ᵀk = 1`` (docs/method.md#oracles): with rank W = 3 the null space of W is one
line, so ``W k = 0, 1ᵀk = 1`` fixes k, and a mode constraint that rejects that k makes the
program infeasible (every spread pair in squeeze mode). Infeasibility is a solver status,
which must mean "undecided", not "no". With ``<=`` the point ``k = 0, t = 0`` is always
feasible and the optimum is ``max(0, that program's optimum)``: identical whenever it is positive,
so the verdict ``t* > τ`` is the same. All three programs are then feasible (x = 0) and
bounded, so any status other than Solved is a numerical failure, never a certificate.

The solver paths (`clarabel_backend`, `cvxpy_backend`) only translate a `PairProgram`; they
never add or change a constraint.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..config import EDGE_LP_HALF_ANGLES, TAU
from ..errors import InputError
from .common import check_mode
from .grasp import edge_wrenches, grasp_matrix, tangent

__all__ = [
    "KINDS",
    "STATUS_NAMES",
    "PairProgram",
    "build_program",
    "decision_threshold",
    "edge_lp_decides",
    "status_code",
]

logger = logging.getLogger(__name__)

KINDS = ("socp", "lp", "edge_lp")

#: Status codes (index into this table) shared by both solver paths. The first twelve are
#: Clarabel's own statuses; "UserLimit" and "SolverError" are the coarser names cvxpy reports
#: (it folds MaxIterations/MaxTime and NumericalError/InsufficientProgress/Unsolved); "Degenerate"
#: marks pairs never sent to a solver; "NotSolved" pairs the solver was not asked about.
STATUS_NAMES: tuple[str, ...] = (
    "Solved",
    "AlmostSolved",
    "PrimalInfeasible",
    "DualInfeasible",
    "AlmostPrimalInfeasible",
    "AlmostDualInfeasible",
    "MaxIterations",
    "MaxTime",
    "NumericalError",
    "InsufficientProgress",
    "CallbackTerminated",
    "Unsolved",
    "UserLimit",
    "SolverError",
    "Degenerate",
    "NotSolved",
)
_STATUS_INDEX = {name: i for i, name in enumerate(STATUS_NAMES)}


def status_code(name: str) -> int:
    """Code of a status name in `STATUS_NAMES` (unknown names map to "SolverError").

    Examples
    --------
    >>> status_code("Solved"), STATUS_NAMES[status_code("MaxIterations")]
    (0, 'MaxIterations')
    """
    return _STATUS_INDEX.get(name, _STATUS_INDEX["SolverError"])


SOLVED = status_code("Solved")
DEGENERATE = status_code("Degenerate")
NOT_SOLVED = status_code("NotSolved")


@dataclass(frozen=True)
class PairProgram:
    """M independent per-pair conic programs sharing one sparsity pattern.

    Pair j's program: minimise ``q @ x`` subject to ``A[j] @ x + s = b``, ``s ∈ K`` with K the
    product of ``cones`` in row order. Only the entries listed in ``rows, cols`` (the pattern)
    may be non-zero, the same for every pair, so that a solver's symbolic work can be shared
    and its data updated in place. Explicit zeros inside the pattern are kept on purpose.

    Attributes
    ----------
    kind, mode : str
    A : ndarray (M, m, n)
        Dense per-pair constraint matrices.
    b : ndarray (m,)
    q : ndarray (n,)
    cones : tuple of (str, int)
        ``("zero", k)``, ``("nonneg", k)`` or ``("soc", k)`` in row order; the zero rows come
        first, then the non-negative rows, then the second-order cones.
    rows, cols : ndarray of int
        The pattern, sorted by column then row (CSC order).
    t_index : int
        Index of t in x; the optimum is ``t = -q @ x``.
    """

    kind: str
    mode: str
    A: NDArray[np.float64]
    b: NDArray[np.float64]
    q: NDArray[np.float64]
    cones: tuple[tuple[str, int], ...]
    rows: NDArray[np.intp]
    cols: NDArray[np.intp]
    t_index: int

    @property
    def num_pairs(self) -> int:
        return int(self.A.shape[0])

    @property
    def solver_settings(self) -> dict[str, Any]:
        """Clarabel settings this program is solved with unless the caller sets them.

        A program without a second-order cone (the LPs) is solved without iterative
        refinement: on 4.1 million LP and edge-LP pairs (every built-in shape, 120 contacts,
        6 angles, modes any and squeeze) the verdicts and statuses were identical with and
        without it, t within 2.3e-9, and the direct path 1.6 times as fast (49.8k -> 79.7k
        pairs/s on one thread). The SOCP needs refinement (without, thousands of pairs end
        inconclusive) and is solved without static regularisation instead: with its friction
        rows as one non-negative block (`build_program`), 43k -> 53k pairs/s on one thread,
        and on 1,069,200 pairs (every built-in shape, 100 contacts, 6 angles, the 3 modes)
        the verdicts and statuses were identical, t within 6.8e-8 of before, and no verdict
        against the sign of the closed-form optimum (`program_optimum`), as before (issue 19).

        Examples
        --------
        >>> prog = build_program("lp", np.array([[0.0, 0.5]]), np.array([[1.0, 0.0]]),
        ...                      np.array([[1.0, 0.5]]), np.array([[-1.0, 0.0]]), 0.5,
        ...                      np.array([[0.5, 0.5]]), np.array([0.5]))
        >>> prog.solver_settings
        {'iterative_refinement_enable': False}
        """
        if any(cone == "soc" for cone, _ in self.cones):
            return {"static_regularization_enable": False}
        return {"iterative_refinement_enable": False}

    @property
    def shape(self) -> tuple[int, int]:
        """(m, n): rows and variables of one pair's program."""
        return int(self.A.shape[1]), int(self.A.shape[2])

    def values(self, index: NDArray[np.intp] | slice | None = None) -> NDArray[np.float64]:
        """Pattern values (k, nnz) in CSC order for the pairs ``index`` (default: all)."""
        A = self.A if index is None else self.A[index]
        return A[:, self.rows, self.cols]

    def cone_sections(self) -> tuple[int, int, list[int]]:
        """(zero rows, non-negative rows, list of SOC dimensions) of one pair."""
        nz = sum(d for k, d in self.cones if k == "zero")
        nn = sum(d for k, d in self.cones if k == "nonneg")
        soc = [d for k, d in self.cones if k == "soc"]
        return nz, nn, soc


class _Builder:
    """Writes entries into the dense per-pair A and records the pattern at the same time."""

    def __init__(self, num_pairs: int, m: int, n: int) -> None:
        self.A = np.zeros((num_pairs, m, n))
        self.mask = np.zeros((m, n), dtype=bool)
        self.b = np.zeros(m)

    def put(self, row: int, col: int, value: NDArray[np.float64] | float) -> None:
        self.A[:, row, col] = value
        self.mask[row, col] = True


def _mode_sign(mode: str) -> float:
    # s = sign * (F1 · d) >= 0 in a non-negative cone; the A row is its negative.
    return {"squeeze": 1.0, "spread": -1.0}[mode]


def decision_threshold(kind: str, theta: float, tau: float = TAU) -> float:
    """The threshold on t* of ``kind``'s program at half-angle ``theta``: closure is
    ``t* > decision_threshold(kind, theta, tau)`` (docs/method.md#tau).

    The SOCP's and the LP's t is a force (|f| <= 1): the threshold is ``tau``. The edge
    LP's t is a coefficient of unit edge wrenches, and a cone's two edges are ``2 sin θ``
    apart: below 30 degrees both its optimum near the boundary and the solver's noise in it
    grow as ``1 / (2 sin θ)`` (measured: the smallest t* of a closure 1e-7 rad inside the
    cones 4.8e-7 at 3 degrees, 2.9e-5 at 0.05; the largest of a pair 1e-7 rad outside
    1.0e-9 and 1.5e-6), and so does its threshold:

        tau_edge = tau * max(1, 1 / (2 sin θ))

    Near 90 degrees the noise grows and the optimum does not; there the edge LP is not run
    (:func:`edge_lp_decides`).

    Examples
    --------
    >>> decision_threshold("socp", 0.01), decision_threshold("edge_lp", np.pi / 4)
    (1e-08, 1e-08)
    >>> f"{decision_threshold('edge_lp', np.radians(1.0)):.3g}"
    '2.86e-07'
    """
    if kind != "edge_lp" or not theta > 0.0:
        return float(tau)
    return float(tau) * max(1.0, 1.0 / (2.0 * math.sin(theta)))


def edge_lp_decides(theta: float) -> bool:
    """Whether the edge LP decides at half-angle ``theta`` (radians):
    :data:`dualgrasp.config.EDGE_LP_HALF_ANGLES`, where its verdicts were measured right.

    Examples
    --------
    >>> edge_lp_decides(np.radians(30.0)), edge_lp_decides(np.radians(89.9))
    (True, False)
    """
    lo, hi = EDGE_LP_HALF_ANGLES
    return bool(math.radians(lo) <= theta <= math.radians(hi))


def _force_rows(B: _Builder, G: NDArray[np.float64], mu: float, mode_row: tuple[NDArray[np.float64], NDArray[np.float64]] | None, t_index: int) -> int:  # fmt: skip
    """The rows the SOCP and the LP share, in the order of docs/method.md#oracles; returns
    the next free row.

    ``G f = 0`` (3 rows); the mode's row ``sign * (f1n n1·d + f1t t1·d) >= 0`` when
    ``mode_row`` gives its two coefficients; then ``|f_it| <= μ f_in - t``, the cone Q2 of
    ``(μ f_in - t, f_it)``, which in the plane is exactly its two half-planes
    ``μ f_in ∓ f_it - t >= 0``. Given to Clarabel as such: one non-negative block instead
    of two 2-D second-order cones per pair, about a fifth faster (issue 19), the same
    feasible set.
    """
    for r in range(3):
        for c in range(4):
            B.put(r, c, G[:, r, c])
    row = 3
    if mode_row is not None:
        B.put(row, 0, mode_row[0])
        B.put(row, 1, mode_row[1])
        row += 1
    for i in range(2):
        for pm in (1.0, -1.0):
            B.put(row, 2 * i, -mu)
            B.put(row, 2 * i + 1, -pm)
            B.put(row, t_index, 1.0)
            row += 1
    return row


# Long on purpose: the rows of one program written in the order of its equations
# (docs/method.md#oracles), so it can be read against them; split, the formula scatters.
def build_program(
    kind: str,
    p1: NDArray[np.float64],
    n1: NDArray[np.float64],
    p2: NDArray[np.float64],
    n2: NDArray[np.float64],
    theta: float,
    center: NDArray[np.float64],
    rho: NDArray[np.float64],
    *,
    mode: str = "any",
) -> PairProgram:
    """Build the per-pair programs of ``kind`` for validated, non-degenerate pairs.

    Parameters are the validated arrays of `dualgrasp.closure.solve_pairs` (unit normals,
    θ in (0, π/2), p1 != p2).

    Examples
    --------
    >>> prog = build_program("socp", np.array([[0.0, 0.5]]), np.array([[1.0, 0.0]]),
    ...                      np.array([[1.0, 0.5]]), np.array([[-1.0, 0.0]]), 0.5,
    ...                      np.array([0.5, 0.5]), np.array([0.5]))
    >>> prog.shape, prog.cones
    ((12, 5), (('zero', 3), ('nonneg', 4), ('soc', 5)))
    >>> build_program("lp", *[np.zeros((0, 2))] * 4, 0.5, np.zeros(2), np.zeros(0)).shape
    (15, 5)
    """
    if kind not in KINDS:
        raise InputError(f"kind must be one of 'socp', 'lp', 'edge_lp'; got {kind!r}")
    mode = check_mode(mode)
    num = p1.shape[0]
    mu = np.tan(theta)
    G = grasp_matrix(p1, n1, p2, n2, center, rho)  # (M, 3, 4), docs/method.md#oracles
    has_mode = mode != "any"
    if has_mode:
        dx = p2 - p1
        d = dx / np.hypot(dx[:, 0], dx[:, 1])[:, None]
        t1 = tangent(n1)
        d_n1 = (d * n1).sum(axis=1)
        d_t1 = (d * t1).sum(axis=1)
        sign = _mode_sign(mode)
    n_var, t_index = 5, 4

    if kind == "socp":
        m = 3 + int(has_mode) + 4 + 5
        B = _Builder(num, m, n_var)
        row = _force_rows(B, G, mu, (-sign * d_n1, -sign * d_t1) if has_mode else None, t_index)
        B.b[row] = 1.0  # (1, f) ∈ Q5: ||f||_2 <= 1
        for c in range(4):
            B.put(row + 1 + c, c, -1.0)
        cones: list[tuple[str, int]] = [("zero", 3), ("nonneg", int(has_mode) + 4), ("soc", 5)]
    elif kind == "lp":
        m = 3 + int(has_mode) + 4 + 8
        B = _Builder(num, m, n_var)
        row = _force_rows(B, G, mu, (-sign * d_n1, -sign * d_t1) if has_mode else None, t_index)
        for c in range(4):  # -1 <= f_c <= 1: ||f||_inf <= 1
            B.put(row, c, 1.0)
            B.b[row] = 1.0
            B.put(row + 1, c, -1.0)
            B.b[row + 1] = 1.0
            row += 2
        cones = [("zero", 3), ("nonneg", m - 3)]
    else:  # edge_lp
        m = 3 + 1 + 4 + int(has_mode)
        B = _Builder(num, m, n_var)
        W = edge_wrenches(G, theta)  # (M, 3, 4) unit edge wrenches
        for r in range(3):  # W k = 0
            for c in range(4):
                B.put(r, c, W[:, r, c])
        for c in range(4):  # 1ᵀk <= 1 (see the module docstring for why not "= 1")
            B.put(3, c, 1.0)
        B.b[3] = 1.0
        for c in range(4):  # k_c - t >= 0
            B.put(4 + c, c, -1.0)
            B.put(4 + c, t_index, 1.0)
        if has_mode:  # F1 = k1+ e1+ + k1- e1-,  e1± · d = cos θ n1·d ± sin θ t1·d
            ct, st = np.cos(theta), np.sin(theta)
            B.put(8, 0, -sign * (ct * d_n1 + st * d_t1))
            B.put(8, 1, -sign * (ct * d_n1 - st * d_t1))
        cones = [("zero", 3), ("nonneg", m - 3)]

    q = np.zeros(n_var)
    q[t_index] = -1.0  # maximise t
    cols, rows = np.nonzero(B.mask.T)  # walking the transpose row-major = CSC order
    return PairProgram(
        kind=kind,
        mode=mode,
        A=B.A,
        b=B.b,
        q=q,
        cones=tuple(cones),
        rows=rows.astype(np.intp),
        cols=cols.astype(np.intp),
        t_index=t_index,
    )
