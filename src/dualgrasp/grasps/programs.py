"""THE one definition of the n-contact force-closure programs (docs/method.md#n-contact, eq. 13.3).

For a group of grasps with the same n and effective contact model, every grasp's program is
written here once in Clarabel's conic form (``A x + s = b``, ``s ∈ K``), as a
:class:`dualgrasp.closure.programs.PairProgram`, so both solver paths of the pair programs
(`dualgrasp.closure.clarabel_backend`: block-diagonal batches with one solver per batch size,
its data updated in place; `dualgrasp.closure.cvxpy_backend`: a DPP model refilled per
grasp) solve it unchanged.

x = (per contact: f_n, f_t (d - 1), [m~ soft]; then t); maximise t subject to

- ``G f = 0`` and ``sum_i f_n,i = 1`` (zero cone);
- frictionless: ``f_n,i - t >= 0``; soft: ``(gamma/rho) f_n,i ± m~_i - t >= 0`` (non-negative);
- ``"socp"``: ``(mu f_n,i - t, f_t,i) ∈ Q^d`` (hard and soft contacts);
- ``"lp"``: the pyramid's facets ``c f_n,i - psi_j . f_t,i - t >= 0`` (eq. 13.5; in the plane
  ``mu f_n ± f_t - t >= 0``, exact).

Why ``sum f_n = 1`` and not ``<= 1``: with ``<=`` the point f = 0, t = 0 is feasible and t* is
clipped at 0, so a grasp far from closure and one at its boundary both give t* ≈ 0 and the
``boundary`` cause could not tell them apart. With the equality t* is a *signed* margin.
Every internal force strictly inside the cones has ``sum f_n > 0``, so when the equality
leaves the program infeasible no such force exists: Clarabel's PrimalInfeasible status is
a certificate of *no* force closure (only that status; every other non-Solved status is
inconclusive). t* is bounded above by mu / n (hard) or 1 / n (frictionless).

Examples
--------
>>> from dualgrasp.grasps.model import GraspBatch
>>> b = GraspBatch.from_lists([[[0, 0.5], [1, 0.5]]], [[[1, 0], [-1, 0]]], mu=0.5)
>>> prog = build_grasp_program("socp", b, np.array([0]), "hard")
>>> prog.shape, prog.cones
((8, 5), (('zero', 4), ('soc', 2), ('soc', 2)))
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from dualgrasp.closure.programs import PairProgram
from dualgrasp.errors import InputError

from .cones import facet_directions, facet_distance
from .matrix import columns, grasp_matrix
from .model import GraspBatch

__all__ = ["GRASP_KINDS", "build_grasp_program"]

GRASP_KINDS = ("socp", "lp")


class _Rows:
    """Dense per-grasp A with its sparsity pattern recorded as entries are written."""

    def __init__(self, num: int, m: int, n: int) -> None:
        self.A = np.zeros((num, m, n))
        self.mask = np.zeros((m, n), dtype=bool)
        self.b = np.zeros(m)

    def put(self, row: int, col: int, value: NDArray[np.float64] | float) -> None:
        self.A[:, row, col] = value
        self.mask[row, col] = True


# Long on purpose: the rows in the order of eq. 13.3, to be read against it.
def build_grasp_program(
    kind: str,
    batch: GraspBatch,
    index: NDArray[np.intp],
    model: str,
    *,
    k: int = 8,
    pyramid: str = "inscribed",
    force_only: bool = False,
) -> PairProgram:
    """The programs of grasps ``index`` (all with n contacts and effective ``model``).

    Parameters
    ----------
    kind : {"socp", "lp"}
    batch : GraspBatch
    index : ndarray of intp
    model : {"frictionless", "hard", "soft"}
    k : int
        Pyramid edges (``"lp"`` in 3-D only).
    pyramid : {"inscribed", "circumscribed"}
    force_only : bool
        Keep only the force rows of G (the first d): "force closure of forces only", the
        reference of the ``torque-blind`` diagnosis, never a force-closure verdict.
    """
    if kind not in GRASP_KINDS:
        raise InputError(f"kind must be one of {GRASP_KINDS}; got {kind!r}")
    d, D = batch.dim, batch.wrench_dim
    n = int(batch.sizes[index[0]]) if index.size else 2
    num = index.size
    c = columns(model, d)
    nv = n * c + 1
    t = nv - 1
    G = grasp_matrix(batch, index, model) if num else np.zeros((0, D, n * c))
    if force_only:
        G, D = G[:, :d, :], d
    mu = batch.mu[index]
    g = batch.gamma[index] / batch.rho[index]
    friction = model != "frictionless"
    if kind == "lp" and friction:
        facets = facet_directions(k) if d == 3 else np.array([[1.0], [-1.0]])
        dist = facet_distance(mu, k, pyramid) if d == 3 else mu
    nn_rows = n * (1 if model == "frictionless" else 0) + n * (2 if model == "soft" else 0)
    if friction and kind == "lp":
        nn_rows += n * facets.shape[0]
    soc_rows = n * d if (friction and kind == "socp") else 0
    m = D + 1 + nn_rows + soc_rows
    R = _Rows(num, m, nv)
    for r in range(D):  # G f = 0
        for col in range(n * c):
            R.put(r, col, G[:, r, col])
    for i in range(n):  # sum f_n = 1
        R.put(D, i * c, 1.0)
    R.b[D] = 1.0
    row = D + 1
    for i in range(n):
        fn = i * c
        if model == "frictionless":  # f_n - t >= 0
            R.put(row, fn, -1.0)
            R.put(row, t, 1.0)
            row += 1
            continue
        if model == "soft":  # (gamma/rho) f_n ± m~ - t >= 0
            for pm in (1.0, -1.0):
                R.put(row, fn, -g)
                R.put(row, fn + d, -pm)
                R.put(row, t, 1.0)
                row += 1
        if kind == "lp":  # c f_n - psi . f_t - t >= 0 (eq. 13.5)
            for psi in facets:
                R.put(row, fn, -dist)
                for j in range(d - 1):
                    R.put(row, fn + 1 + j, float(psi[j]))
                R.put(row, t, 1.0)
                row += 1
    cones: list[tuple[str, int]] = [("zero", D + 1)]
    if nn_rows:
        cones.append(("nonneg", nn_rows))
    if soc_rows:
        for i in range(n):  # (mu f_n - t, f_t) ∈ Q^d
            fn = i * c
            R.put(row, fn, -mu)
            R.put(row, t, 1.0)
            for j in range(d - 1):
                R.put(row + 1 + j, fn + 1 + j, -1.0)
            row += d
            cones.append(("soc", d))
    q = np.zeros(nv)
    q[t] = -1.0
    cols, rows = np.nonzero(R.mask.T)  # CSC order
    return PairProgram(
        kind=f"grasp_{kind}", mode="any", A=R.A, b=R.b, q=q, cones=tuple(cones),
        rows=rows.astype(np.intp), cols=cols.astype(np.intp), t_index=t,
    )  # fmt: skip
