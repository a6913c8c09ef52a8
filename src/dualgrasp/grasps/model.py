"""The grasp model: a batch of grasps, each n contacts in 2-D or 3-D (docs/method.md#n-contact).

Grasps of different n share one batch: contacts are stored flat (``points``, ``normals`` of
shape (N, d)) with ``offsets`` (B + 1,) so that grasp g owns rows ``offsets[g]:offsets[g+1]``.
Per grasp: the friction coefficient ``mu``, the torsional coefficient ``gamma`` (soft
contacts, a length: |m| <= gamma f_n), the torque reference ``center`` (the contacts'
centroid) and the torque scale ``rho`` (default: the contacts' largest distance from their
centroid; ``rho_given`` says where the user gave it). The contact model is one per batch.

Examples
--------
>>> b = GraspBatch.from_lists([[[0, 0.5], [1, 0.5]]], [[[1, 0], [-1, 0]]], mu=0.5)
>>> b.dim, b.count, b.sizes.tolist(), b.rho.tolist(), b.contact
(2, 1, [2], [0.5], 'hard')
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from dualgrasp.config import GRASP_CONTACTS, GRASP_MAX_MU, GRASP_SOFT_GAMMA_REL, MAX_COORDINATE
from dualgrasp.errors import ContactError, InputError
from dualgrasp.geometry.checks import finite, normalised, normalised_rows

__all__ = ["GraspBatch", "RHO_RULE"]

FloatArray = NDArray[np.float64]

#: How rho is chosen when the input gives none (stated in every result).
RHO_RULE = "largest contact distance from the contacts' centroid"


def _check_contact(contact: Any) -> str:
    if contact not in GRASP_CONTACTS:
        raise InputError(
            f"contact model must be one of {', '.join(GRASP_CONTACTS)}; got {contact!r}"
        )
    return str(contact)


@dataclass(frozen=True, eq=False)
class GraspBatch:
    """B grasps with n_g >= 2 contacts each, all of one dimension d (2 or 3).

    Attributes
    ----------
    points, normals : ndarray (N, d)
        Contact positions and inward unit normals of all grasps, grasp after grasp.
    offsets : ndarray of intp (B + 1,)
    mu, gamma, rho : ndarray (B,)
        Friction coefficient, torsional coefficient (length; 0 unless soft), torque scale.
    center : ndarray (B, d)
        Torque reference: the centroid of the grasp's contacts.
    rho_given : ndarray of bool (B,)
        True where rho came from the input, False where it is `RHO_RULE`.
    contact : {"frictionless", "hard", "soft"}
    names : tuple of str
    notes : tuple of str
        What validation changed (normals normalised...), one line each.
    """

    points: FloatArray
    normals: FloatArray
    offsets: NDArray[np.intp]
    mu: FloatArray
    gamma: FloatArray
    rho: FloatArray
    center: FloatArray
    rho_given: NDArray[np.bool_]
    contact: str = "hard"
    names: tuple[str, ...] = ()
    notes: tuple[str, ...] = field(default=())
    source: str = ""

    # ---- construction ----------------------------------------------------------------
    @classmethod
    def from_lists(
        cls,
        points: Sequence[ArrayLike],
        normals: Sequence[ArrayLike],
        mu: ArrayLike,
        *,
        contact: str = "hard",
        gamma: ArrayLike | None = None,
        rho: ArrayLike | None = None,
        names: Sequence[str] | None = None,
        source: str = "",
    ) -> GraspBatch:
        """Validate and build a batch from one (n_g, d) array of points and normals per grasp.

        ``mu`` is a scalar or one per grasp; ``gamma`` (soft contacts, a length) defaults to
        ``GRASP_SOFT_GAMMA_REL * rho``; ``rho`` to `RHO_RULE`; entries of ``rho``/``gamma``
        that are None or NaN take their default. Non-unit normals are normalised (with a
        note); zero or non-finite numbers, fewer than 2 contacts and mixed dimensions raise
        ContactError / InputError naming the grasp.

        Examples
        --------
        >>> GraspBatch.from_lists([[[0, 0]]], [[[1, 0]]], mu=0.3)
        Traceback (most recent call last):
        ...
        dualgrasp.errors.ContactError: grasp 0: 1 contact; a grasp needs at least 2
        """
        contact = _check_contact(contact)
        if len(points) != len(normals):
            raise InputError(f"{len(points)} grasps of points but {len(normals)} of normals")
        num = len(points)
        label = list(names) if names is not None else [str(g) for g in range(num)]
        pts, nrm, notes, dim = _contact_rows(points, normals, label)
        if contact == "soft" and dim == 2:
            raise InputError(
                "soft contacts need 3-D grasps (in the plane the torsion axis has no moment)"
            )
        sizes = np.array([p.shape[0] for p in pts], dtype=np.intp)
        offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.intp)
        P = np.concatenate(pts)
        N = np.concatenate(nrm)
        center, rho_arr, rho_given = _centres_and_rho(P, sizes, dim, rho, label)
        mu_arr = _mu(mu, num, label)
        gamma_arr = _soft_gamma(gamma, rho_arr) if contact == "soft" else np.zeros(num)
        if contact != "soft" and gamma is not None:
            # not read under this model, but checked as the soft model checks it: a gamma of
            # -1 in a file was accepted silently and then meant nothing
            _soft_gamma(gamma, rho_arr)
        return cls(
            points=P, normals=N, offsets=offsets, mu=mu_arr, gamma=gamma_arr, rho=rho_arr,
            center=center, rho_given=rho_given, contact=contact, names=tuple(label),
            notes=tuple(notes), source=source,
        )  # fmt: skip

    def with_contact(self, contact: str, gamma: ArrayLike | None = None) -> GraspBatch:
        """The same grasps under another contact model (soft: gamma default as in from_lists)."""
        contact = _check_contact(contact)
        if contact == "soft" and self.dim == 2:
            raise InputError(
                "soft contacts need 3-D grasps (in the plane the torsion axis has no moment)"
            )
        g = _soft_gamma(gamma, self.rho) if contact == "soft" else np.zeros(self.count)
        return replace(self, contact=contact, gamma=g)

    def with_mu(self, mu: ArrayLike) -> GraspBatch:
        """The same grasps with another friction coefficient (scalar or one per grasp)."""
        return replace(self, mu=_mu(mu, self.count, list(self.names)))

    def joined(self, other: GraspBatch) -> GraspBatch:
        """This batch's grasps, then ``other``'s (same dimension and contact model; names
        must stay unique; this batch's notes and source)."""
        if other.dim != self.dim or other.contact != self.contact:
            raise InputError(f"cannot join {other.dim}-D {other.contact} grasps to {self.dim}-D {self.contact} ones")  # fmt: skip
        clash = set(self.names) & set(other.names)
        if clash:
            raise InputError(f"grasp names appear in both batches: {sorted(clash)[:3]}")
        return replace(
            self, points=np.concatenate([self.points, other.points]),
            normals=np.concatenate([self.normals, other.normals]),
            offsets=np.concatenate([self.offsets, other.offsets[1:] + self.offsets[-1]]).astype(np.intp),
            mu=np.concatenate([self.mu, other.mu]), gamma=np.concatenate([self.gamma, other.gamma]),
            rho=np.concatenate([self.rho, other.rho]), center=np.concatenate([self.center, other.center]),
            rho_given=np.concatenate([self.rho_given, other.rho_given]), names=self.names + other.names,
        )  # fmt: skip

    def subset(self, index: ArrayLike) -> GraspBatch:
        """The grasps ``index`` (in that order) as a new batch."""
        idx = np.asarray(index, dtype=np.intp).reshape(-1)
        sizes = self.sizes[idx]
        # each grasp's contact rows, offsets[g] .. offsets[g + 1], end to end (no Python loop)
        first = np.repeat(self.offsets[idx] - (np.cumsum(sizes) - sizes), sizes)
        rows = (np.arange(int(sizes.sum()), dtype=np.intp) + first).astype(np.intp)
        return replace(
            self, points=self.points[rows], normals=self.normals[rows],
            offsets=np.concatenate([[0], np.cumsum(sizes)]).astype(np.intp),
            mu=self.mu[idx], gamma=self.gamma[idx], rho=self.rho[idx], center=self.center[idx],
            rho_given=self.rho_given[idx], names=tuple(self.names[g] for g in idx),
        )  # fmt: skip

    # ---- access ---------------------------------------------------------------------
    @property
    def dim(self) -> int:
        return int(self.points.shape[1])

    @property
    def count(self) -> int:
        return int(self.offsets.size - 1)

    @property
    def sizes(self) -> NDArray[np.intp]:
        """n_g, the number of contacts of each grasp."""
        return np.diff(self.offsets)

    @property
    def wrench_dim(self) -> int:
        """3 in the plane, 6 in space."""
        return 3 if self.dim == 2 else 6

    def groups(self) -> dict[int, NDArray[np.intp]]:
        """n -> the grasps with n contacts (solvers are shared within a group)."""
        sizes = self.sizes
        return {int(n): np.flatnonzero(sizes == n) for n in np.unique(sizes)}

    def stacked(self, index: NDArray[np.intp]) -> tuple[FloatArray, FloatArray]:
        """Points and normals (M, n, d) of grasps ``index``, which must all have n contacts."""
        if index.size == 0:
            return np.zeros((0, 0, self.dim)), np.zeros((0, 0, self.dim))
        n = int(self.sizes[index[0]])
        rows = self.offsets[index][:, None] + np.arange(n)[None, :]
        return self.points[rows], self.normals[rows]

    def grasp(self, g: int) -> tuple[FloatArray, FloatArray]:
        """Points and normals (n_g, d) of grasp ``g``."""
        a, b = int(self.offsets[g]), int(self.offsets[g + 1])
        return self.points[a:b], self.normals[a:b]

    def __len__(self) -> int:
        return self.count

    def __repr__(self) -> str:
        return f"GraspBatch({self.count} grasps, {self.dim}-D, {self.contact}, n in {sorted(self.groups())})"


def _same_shape(points: Sequence[ArrayLike], normals: Sequence[ArrayLike]) -> tuple[FloatArray, FloatArray] | None:  # fmt: skip
    """Points and normals as (B, n, d) arrays when every grasp has n >= 2 contacts of one
    dimension d in {2, 3}, finite, within MAX_COORDINATE, with finite non-zero normals;
    else None (the per-grasp checks then say what is wrong, and where). These are the
    loop's admission checks of ``from_lists``: a check added there must be added here."""
    try:
        P = np.asarray(points, dtype=float)
        N = np.asarray(normals, dtype=float)
    except (ValueError, TypeError):  # ragged: grasps of several sizes
        return None
    if P.ndim != 3 or N.shape != P.shape or P.shape[0] == 0 or P.shape[1] < 2 or P.shape[2] not in (2, 3):  # fmt: skip
        return None
    if not (np.isfinite(P).all() and np.isfinite(N).all()) or np.abs(P).max() > MAX_COORDINATE:
        return None
    if not (np.abs(N).max(axis=2) > 0).all():
        return None
    return P, N


def _contact_rows(points: Sequence[ArrayLike], normals: Sequence[ArrayLike], label: list[str]) -> tuple[list[FloatArray], list[FloatArray], list[str], int]:  # fmt: skip
    """Each grasp's checked points and unit normals, the notes on normalised normals, and
    the dimension; a ContactError or InputError names the first bad grasp."""
    pts: list[FloatArray] = []
    nrm: list[FloatArray] = []
    notes: list[str] = []
    dim: int | None = None
    same = _same_shape(points, normals)
    if same is not None:
        # Grasps of one size whose points pass every check: the checks and the
        # normalisation of the loop below on all of them at once (the same rows, so the
        # same bits); any failure goes through the loop, which names the grasp.
        P3, N3 = same
        N3, changed_rows = normalised_rows("normals", N3, row="contact")
        dim = P3.shape[2]
        pts, nrm = list(P3), list(N3)
        notes = [f"grasp {label[g]}: non-unit normals normalised" for g in np.flatnonzero(changed_rows.any(axis=1))]  # fmt: skip
    for g in range(len(points) if same is None else 0):
        p = np.asarray(points[g], dtype=float)
        n = np.asarray(normals[g], dtype=float)
        where = f"grasp {label[g]}"
        if p.ndim != 2 or p.shape[1] not in (2, 3):
            raise ContactError(f"{where}: points must be a list of [x, y] or [x, y, z]")
        if n.shape != p.shape:
            raise ContactError(f"{where}: {n.shape[0] if n.ndim else 0} normals for {p.shape[0]} points (or of another dimension)")  # fmt: skip
        if p.shape[0] < 2:
            raise ContactError(f"{where}: {p.shape[0]} contact; a grasp needs at least 2")
        if dim is None:
            dim = p.shape[1]
        elif p.shape[1] != dim:
            raise ContactError(f"{where}: {p.shape[1]}-D contacts in a batch of {dim}-D grasps (mixed dimensions)")  # fmt: skip
        finite(f"{where} points", p, row="contact")
        if np.abs(p).max() > MAX_COORDINATE:  # centroids and torques would overflow
            raise ContactError(f"{where}: a coordinate exceeds {MAX_COORDINATE:g} in magnitude (rescale the grasp)")  # fmt: skip
        n, changed = normalised(f"{where} normals", n, row="contact")
        if changed:
            notes.append(f"{where}: non-unit normals normalised")
        pts.append(p)
        nrm.append(n)
    if dim is None:
        raise InputError("no grasps given")
    return pts, nrm, notes, dim


def _centres_and_rho(P: FloatArray, sizes: NDArray[np.intp], dim: int, rho: ArrayLike | None, label: list[str]) -> tuple[FloatArray, FloatArray, NDArray[np.bool_]]:  # fmt: skip
    """Each grasp's contact centroid, its torque scale rho (given, or `RHO_RULE`: the
    largest distance of a contact from the centroid) and whether rho was given."""
    num = sizes.size
    owner = np.repeat(np.arange(num), sizes)
    center = np.zeros((num, dim))
    np.add.at(center, owner, P)
    center /= sizes[:, None]
    dist = np.sqrt(((P - center[owner]) ** 2).sum(axis=1))
    rho_rule = np.zeros(num)
    np.maximum.at(rho_rule, owner, dist)
    rho_arr, rho_given = _per_grasp(rho, num, "rho", rho_rule)
    bad = ~(rho_arr > 0)
    if bad.any():
        k = int(np.argmax(bad))
        if rho_given[k]:  # the user's number, named as such
            raise ContactError(f"grasp {label[k]}: rho = {rho_arr[k]:g} given; it must be a positive length (the torque scale)")  # fmt: skip
        raise ContactError(f"grasp {label[k]}: rho (the largest distance of a contact from the centroid) is 0: the contacts coincide")  # fmt: skip
    # contacts spanning less than 1/MAX_COORDINATE: the torque scale underflows
    bad = ~rho_given & (rho_arr < 1.0 / MAX_COORDINATE)
    if bad.any():
        raise ContactError(f"grasp {label[int(np.argmax(bad))]}: the contacts span less than {1.0 / MAX_COORDINATE:g} (coincident contacts, or rescale the grasp)")  # fmt: skip
    # torques are divided by rho: keep the quotient of coordinates <= MAX_COORDINATE finite
    bad = rho_given & ~((rho_arr >= 1.0 / MAX_COORDINATE) & (rho_arr <= MAX_COORDINATE))
    if bad.any():
        raise InputError(f"grasp {label[int(np.argmax(bad))]}: rho must be within [{1.0 / MAX_COORDINATE:g}, {MAX_COORDINATE:g}], got {rho_arr[bad][0]:g}")  # fmt: skip
    return center, rho_arr, rho_given


def _soft_gamma(gamma: ArrayLike | None, rho: FloatArray) -> FloatArray:
    """Soft contacts' torsional coefficient per grasp, given or GRASP_SOFT_GAMMA_REL * rho,
    within [0, MAX_COORDINATE]."""
    g, _ = _per_grasp(gamma, rho.size, "gamma", GRASP_SOFT_GAMMA_REL * rho)
    if not ((g >= 0) & (g <= MAX_COORDINATE)).all():
        raise InputError(f"gamma (torsional friction) must be within [0, {MAX_COORDINATE:g}]")
    return g


def _per_grasp(value: ArrayLike | None, num: int, name: str, default: FloatArray) -> tuple[FloatArray, NDArray[np.bool_]]:  # fmt: skip
    """One float per grasp; None / NaN entries take ``default``. Returns (values, given)."""
    if value is None:
        return np.asarray(default, dtype=float).copy(), np.zeros(num, dtype=bool)
    try:
        arr = np.broadcast_to(np.asarray(value, dtype=float), (num,)).copy()
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number or one number per grasp") from None
    given = np.isfinite(arr)
    arr[~given] = np.asarray(default, dtype=float)[~given]
    return arr, given


def _mu(mu: ArrayLike, num: int, label: list[str]) -> FloatArray:
    try:
        arr = np.broadcast_to(np.asarray(mu, dtype=float), (num,)).copy()
    except (TypeError, ValueError):
        raise InputError("mu must be a number or one number per grasp") from None
    bad = ~(np.isfinite(arr) & (arr >= 0) & (arr <= GRASP_MAX_MU))
    if bad.any():
        raise InputError(f"grasp {label[int(np.argmax(bad))]}: mu must be a number in [0, {GRASP_MAX_MU:g}], got {float(arr[bad][0])!r}")  # fmt: skip
    return arr


def half_angle_deg(mu: float) -> float:
    """The cone half-angle in degrees of a friction coefficient."""
    return math.degrees(math.atan(mu))
