"""Hand-derived n-contact grasps with known answers, and random grasps (docs/method.md#n-contact-cases).

Each case is built here from its geometry, with the verdict derived by hand (the
derivations are in docs/method.md#n-contact-cases and verification/README.md); nothing here
calls an oracle. `check_grasp_cases` runs the oracles on them and lists every mismatch.

Examples
--------
>>> [c.name for c in grasp_cases()][:3]
['cube-two-soft-face-centres', 'cube-two-hard-face-centres', 'triangle-midpoints-mu0.05']
>>> off_midpoint_threshold(0.5, 1.0)
0.5
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from dualgrasp.config import DEFAULT_GRASP_METHODS
from dualgrasp.errors import InputError
from dualgrasp.grasps.base import GraspContext
from dualgrasp.grasps.model import GraspBatch
from dualgrasp.grasps.oracles import GRASP_METHODS

__all__ = [
    "GraspCase",
    "grasp_cases",
    "check_grasp_cases",
    "triangle_grasp",
    "off_midpoint_threshold",
    "pyramid_flip_grasp",
    "random_grasps",
]


@dataclass(frozen=True)
class GraspCase:
    """One grasp with the verdict each cone must give.

    Attributes
    ----------
    name : str
    batch : GraspBatch
        A single grasp.
    expected : dict
        cone ("exact", "inscribed", "circumscribed") -> the hand verdict (True closure).
    k : int
        Pyramid edges the inscribed / circumscribed verdicts are for.
    why : str
    """

    name: str
    batch: GraspBatch
    expected: dict[str, bool]
    k: int = 8
    why: str = ""
    extra: dict[str, Any] = field(default_factory=dict)


def triangle_grasp(mu: float, shift: float = 0.0, inradius: float = 1.0) -> GraspBatch:
    """Three planar fingers on an equilateral triangle's edges, each ``shift`` from the
    midpoint along the edge in the same rotational sense (tangent t = rot90(n)), inward
    normals (towards the centre)."""
    pts, nrm = [], []
    for j in range(3):
        a = math.pi / 2 + 2 * math.pi * j / 3
        n = np.array([-math.cos(a), -math.sin(a)])  # inward
        t = np.array([-n[1], n[0]])
        pts.append(-inradius * n + shift * t)
        nrm.append(n)
    return GraspBatch.from_lists([pts], [nrm], mu=mu)


def off_midpoint_threshold(shift: float, inradius: float) -> float:
    """mu* = |shift| / inradius: the off-midpoint triangle is force closure iff mu > mu*.

    By the C3 symmetry an internal force strictly inside the cones can be averaged into a
    symmetric one, (f_n, f_t) the same at each finger; its forces sum to 0 and its torque
    is -3 (r f_t + s f_n), zero iff f_t = -(s / r) f_n: inside the cone iff mu > |s| / r.
    """
    return abs(shift) / inradius


def pyramid_flip_grasp(mu: float = 0.5, tau: float = 0.42) -> GraspBatch:
    """Two soft fingers on opposite parallel faces whose line makes tan(angle) = tau with the
    normals, its tangential direction along a facet middle of the 4-pyramid and an edge of
    the 8-pyramid (the frames of `dualgrasp.grasps.matrix.tangent_frames`).

    The internal forces are the squeeze along the line and a torsion twist (n1 ∥ n2), so
    closure iff the line is inside each cone: exact iff tau < mu, 8-pyramid (its edge is on
    the cone) iff tau < mu, 4-pyramid iff tau < mu cos 45°.
    """
    d = np.array([1.0, tau / math.sqrt(2), -tau / math.sqrt(2)])
    return GraspBatch.from_lists([[np.zeros(3), d]], [[[1.0, 0, 0], [-1.0, 0, 0]]], mu=mu, contact="soft")  # fmt: skip


def _tetrahedron() -> GraspBatch:
    verts = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], dtype=float)
    faces = [np.delete(verts, i, axis=0).mean(axis=0) for i in range(4)]
    return GraspBatch.from_lists([faces], [[-f for f in faces]], mu=0.0, contact="frictionless")


def grasp_cases() -> list[GraspCase]:
    """The hand-derived cases (verification/README.md, docs/method.md#n-contact-cases)."""
    cube_p = [[-1.0, 0, 0], [1.0, 0, 0]]
    cube_n = [[1.0, 0, 0], [-1.0, 0, 0]]
    all_yes = {"exact": True, "inscribed": True, "circumscribed": True}
    all_no = {"exact": False, "inscribed": False, "circumscribed": False}
    cases = [
        GraspCase("cube-two-soft-face-centres", GraspBatch.from_lists([cube_p], [cube_n], 0.3, contact="soft"), all_yes,
                  why="the line through the face centres is both normals: strictly inside both cones"),
        GraspCase("cube-two-hard-face-centres", GraspBatch.from_lists([cube_p], [cube_n], 0.3, contact="hard"), all_no,
                  why="two hard contacts: rank G = 5, the object turns about the line"),
    ]  # fmt: skip
    for mu in (0.05, 0.5, 2.0):
        cases.append(GraspCase(f"triangle-midpoints-mu{mu:g}", triangle_grasp(mu), all_yes,
                               why="equal normal forces sum to 0 with no torque, strictly inside any cone with mu > 0"))  # fmt: skip
    cases.append(GraspCase("triangle-midpoints-mu0", triangle_grasp(0.0), all_no,
                           why="frictionless: all normals pass through the centre, rank G = 2"))  # fmt: skip
    s, r = 0.5, 1.0
    mu_star = off_midpoint_threshold(s, r)
    for mu, ok in ((mu_star * 0.9, False), (mu_star * 1.1, True)):
        cases.append(GraspCase(f"triangle-off-midpoint-mu{mu:.3g}", triangle_grasp(mu, s, r),
                               all_yes if ok else all_no, why=f"threshold mu* = s / r = {mu_star:g}"))  # fmt: skip
    cases.append(GraspCase("tetrahedron-four-frictionless", _tetrahedron(), all_no,
                           why="4 normal wrenches cannot span the 6-D wrench space (7 needed)"))  # fmt: skip
    cases.append(GraspCase("pyramid-flip-k4", pyramid_flip_grasp(), {"exact": True, "inscribed": False, "circumscribed": True}, k=4,
                           why="tau = 0.42 > mu cos 45° = 0.354: the inscribed 4-pyramid loses closure"))  # fmt: skip
    cases.append(GraspCase("pyramid-flip-k8", pyramid_flip_grasp(), all_yes, k=8,
                           why="the 8-pyramid's edge lies on the cone in the line's direction: tau < mu"))  # fmt: skip
    cases.append(GraspCase("circumscribed-gain-k4", _circ_case(), {"exact": False, "inscribed": False, "circumscribed": True}, k=4,
                           why="tau = 0.6 > mu = 0.5 along a circumscribed 4-pyramid edge (length mu / cos 45° = 0.707)"))  # fmt: skip
    # Rank G = 3, yet no internal force has sum f_n = 1: the normal forces would have to sum
    # to 0 along x. The programs are infeasible, which is a "no" (docs/method.md#n-contact).
    same_way = GraspBatch.from_lists([[[0.0, 0.0], [1.0, 0.0]]], [[[1.0, 0.0], [1.0, 0.0]]], mu=0.5)
    cases.append(GraspCase("two-fingers-pushing-the-same-way", same_way, all_no,
                           why="f_n1 + f_n2 = 0 along x and f_n1 + f_n2 = 1: no internal force (infeasible)"))  # fmt: skip
    return cases


def _circ_case(mu: float = 0.5, tau: float = 0.6) -> GraspBatch:
    # Tangential direction along t1 of contact 1 (-z for n = x) and of contact 2 (z for
    # n = -x): an edge of the 4-pyramids, where the circumscribed one reaches mu / cos 45°.
    d = np.array([1.0, 0.0, -tau])
    return GraspBatch.from_lists([[np.zeros(3), d]], [[[1.0, 0, 0], [-1.0, 0, 0]]], mu=mu, contact="soft")  # fmt: skip


def check_grasp_cases(methods: Any = None) -> list[str]:
    """Run the oracles on every case; the mismatches, one line each (empty: all pass)."""
    # The oracles themselves, not the registry's resolution (a layer above): names as given.
    by_name = {m.name: m for m in GRASP_METHODS}
    if methods is None:
        names = list(DEFAULT_GRASP_METHODS)
    else:
        names = (
            [m.strip() for m in methods.split(",")] if isinstance(methods, str) else list(methods)
        )
    unknown = [n for n in names if n not in by_name]
    if unknown:
        raise InputError(f"unknown grasp method {unknown[0]!r} (known: {', '.join(by_name)})")
    bad = []
    for case in grasp_cases():
        ctx = GraspContext(case.batch, k=case.k)
        for name in names:
            mv = by_name[name].evaluate(ctx)
            if not mv.applies[0]:
                continue
            want = case.expected[by_name[name].cone]
            if int(mv.verdict[0]) != int(want):
                bad.append(f"{case.name}: {name} says {int(mv.verdict[0])}, expected {int(want)} ({case.why})")  # fmt: skip
    return bad


def random_grasps(
    count: int, *, dim: int = 3, n_min: int = 2, n_max: int = 5, seed: int = 0,
    contact: str = "hard", mu_range: tuple[float, float] = (0.05, 1.0), spread: float = 0.6,
) -> GraspBatch:  # fmt: skip
    """Random grasps: contacts uniform on the unit sphere (circle), normals the inward radius
    plus Gaussian noise of ``spread``, n uniform in [n_min, n_max], mu uniform in mu_range.

    Examples
    --------
    >>> b = random_grasps(5, seed=1)
    >>> b.count, b.dim, bool(((b.sizes >= 2) & (b.sizes <= 5)).all())
    (5, 3, True)
    """
    rng = np.random.default_rng(seed)
    sizes = rng.integers(n_min, n_max + 1, size=count)
    pts: list[NDArray[np.float64]] = []
    nrm: list[NDArray[np.float64]] = []
    for n in sizes:
        p = rng.normal(size=(n, dim))
        p /= np.linalg.norm(p, axis=1, keepdims=True)
        pts.append(p)
        nrm.append(-p + spread * rng.normal(size=(n, dim)))
    mu = rng.uniform(*mu_range, size=count)
    return GraspBatch.from_lists(pts, nrm, mu, contact=contact)
