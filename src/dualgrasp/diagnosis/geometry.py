"""The angles and margins every bug pattern is predicted from, per pair.

:class:`PairAngles` holds, for each pair the diagnosis compares (the sampled pairs followed
by the probes), the cone half-angle, the angles of the chord to both normals, the closed-form
squeeze, spread and sign-blind margins, the signed ε and ε, and which pairs count. It is a
*derived cache* over contact pairs, not a batch of them: the project's one type for a batch
of contact pairs is :class:`dualgrasp.geometry.pairs.PairBatch` (the sampled contacts and
the index pairs a cross-check works on, handed out in slices); a :class:`PairAngles` holds no contacts
at all, only what :mod:`dualgrasp.diagnosis.patterns` needs to predict a bug's verdicts, and
it mixes pairs of different friction cones (the probes come at their own μ).

:func:`signed_epsilon` is the signed Ferrari-Canny ε the ``tolerance`` pattern measures near
misses in.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp import closure
from dualgrasp.closure.closed_form import chord_angles
from dualgrasp.config import PROBE_SNAP as _SNAP

__all__ = ["PairAngles", "pair_angles", "signed_epsilon", "combine", "decide"]


FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


def signed_epsilon(
    p1: ArrayLike,
    n1: ArrayLike,
    p2: ArrayLike,
    n2: ArrayLike,
    theta: float,
    center: ArrayLike | None = None,
    rho: ArrayLike | None = None,
) -> FloatArray:
    """Signed Ferrari-Canny ε: distance of the origin to the nearest face plane of the
    edge-wrench tetrahedron, positive inside (where it equals ε), negative outside.

    Outside, its magnitude is the largest violation of a face plane, which is what a "within
    tol of containing the origin" test compares with its tolerance. The frame defaults to the
    pair frame (:func:`dualgrasp.closure.pair_frames`). NaN for degenerate pairs.

    Examples
    --------
    An antipodal pair at θ = 45° (ε = 1/√6), and a pair whose chord is 26.6° off the normals
    at θ = 22.5°:

    >>> s = signed_epsilon([[-1, 0]], [[1, 0]], [[1, 0]], [[-1, 0]], np.pi / 4)
    >>> round(float(s[0]), 6), round(1 / 6**0.5, 6)
    (0.408248, 0.408248)
    >>> bool(signed_epsilon([[0, 0]], [[1, 0]], [[2, 1]], [[-1, 0]], np.pi / 8)[0] < 0)
    True
    """
    p1a, n1a, p2a, n2a = closure.common.as_pairs(p1, n1, p2, n2)
    if center is None or rho is None:
        center, rho = closure.pair_frames(p1a, p2a)
    W = closure.edge_wrenches(closure.grasp_matrix(p1a, n1a, p2a, n2a, center, rho), theta)
    m = p1a.shape[0]
    out = np.full(m, np.inf)
    bad = np.zeros(m, dtype=bool)
    faces = ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        for j, (a, b, c) in enumerate(faces):
            A, B, C, V = W[:, :, a], W[:, :, b], W[:, :, c], W[:, :, j]
            nrm = np.cross(B - A, C - A)
            length = np.sqrt(np.einsum("ij,ij->i", nrm, nrm))
            side = np.einsum("ij,ij->i", nrm, V - A)
            origin = -np.einsum("ij,ij->i", nrm, A)
            bad |= (length == 0) | (side == 0)
            out = np.minimum(out, np.sign(side) * origin / length)
    out[bad | ~np.isfinite(out)] = np.nan
    if theta == 0.0:
        out[:] = np.nan
    return out


@dataclass(frozen=True)
class PairAngles:
    """Per pair, everything the bug patterns are predicted from (samples, then probes).

    Not a batch of contact pairs (that is :class:`dualgrasp.geometry.pairs.PairBatch`): no
    positions or normals, only angles and margins derived from them, one row per pair, and
    each row at its own cone half-angle (the probes come at their own μ).

    Attributes
    ----------
    theta : float (M,)
        Cone half-angle of the pair, radians.
    a1, a2 : float (M,)
        angle(d, n1), angle(d, n2) in [0, π], d the chord from contact 1 to contact 2.
    squeeze, spread, dual : float (M,)
        Closed-form (Nguyen) margins in radians: squeezing, spreading, and the sign-blind
        line test (docs/method.md#fact-1 and #oracles); exact zeros on the probes.
    seps, eps : float (M,)
        Signed ε (:func:`signed_epsilon`) and the closed-form ε, in the pair frame.
    width : float (M,)
        Where a prediction's margin is this close to 0 it is left open (the band on sampled
        pairs, 0 on probes).
    probe : bool (M,)
        The row is a probe, not a sampled pair.
    valid : bool (M,)
        Not degenerate and not excluded (contacts on corners).
    """

    theta: FloatArray
    a1: FloatArray
    a2: FloatArray
    squeeze: FloatArray
    spread: FloatArray
    dual: FloatArray
    seps: FloatArray
    eps: FloatArray
    width: FloatArray
    probe: BoolArray
    valid: BoolArray

    @staticmethod
    def concat(parts: Sequence[PairAngles]) -> PairAngles:
        """The rows of ``parts``, one after the other."""
        return PairAngles(
            *(np.concatenate([getattr(p, f.name) for p in parts]) for f in fields(PairAngles))
        )


def pair_angles(
    p1: FloatArray,
    n1: FloatArray,
    p2: FloatArray,
    n2: FloatArray,
    theta: float,
    *,
    width: float,
    probe: bool,
    exclude: BoolArray | None = None,
) -> PairAngles:
    """The :class:`PairAngles` of M pairs (inward normals) at half-angle ``theta``."""
    m = p1.shape[0]
    mg = closure.nguyen_margins(p1, n1, p2, n2, theta)
    a1, a2 = chord_angles(p1, n1, p2, n2)
    center, rho = closure.pair_frames(p1, p2)
    seps = signed_epsilon(p1, n1, p2, n2, theta, center, rho)
    with np.errstate(invalid="ignore"):
        eps, _ = closure.epsilon_metric(p1, n1, p2, n2, theta, center, rho)
    sq, sp, du = mg.squeeze.copy(), mg.spread.copy(), mg.dual.copy()
    if probe:
        for arr in (sq, sp, du, seps):
            arr[np.abs(arr) < _SNAP] = 0.0
    valid = ~mg.degenerate
    if exclude is not None:
        valid &= ~exclude
    return PairAngles(
        theta=np.full(m, float(theta)),
        a1=a1,
        a2=a2,
        squeeze=sq,
        spread=sp,
        dual=du,
        seps=seps,
        eps=eps,
        width=np.full(m, float(width)),
        probe=np.full(m, probe),
        valid=valid,
    )


def combine(mode: str, squeeze: FloatArray, spread: FloatArray) -> FloatArray:
    """The margin of a test in ``mode``: squeeze, spread, or the better of both (``any``)."""
    if mode == "squeeze":
        return squeeze
    if mode == "spread":
        return spread
    return np.maximum(squeeze, spread)


def decide(margin: FloatArray, width: FloatArray, *, closed: bool = False) -> NDArray[np.int8]:
    """1 where margin > 0 (>= 0 if closed), 0 below, -1 (open) within width or NaN."""
    with np.errstate(invalid="ignore"):
        p = (margin >= 0) if closed else (margin > 0)
        out = p.astype(np.int8)
        out[~np.isfinite(margin) | (np.abs(margin) < width)] = -1
    return out
