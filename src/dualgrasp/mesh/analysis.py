"""Three analyses of each parallel-jaw grasp on a mesh, cross-checked, one cause per disagreement.

For every grasp (docs/method.md#meshes):

1. **3-D, soft contacts**: the oracles of :mod:`dualgrasp.mesh.oracles3d` (from
   :mod:`dualgrasp.grasps`: exact SOCP, pyramid LP, closed form);
2. **3-D, hard contacts**: never force closure (rank G = 5), reported as a column of 0s
   and a sentence, not hidden;
3. **planar, in the closing plane**: the section's contour as a dualgrasp shape, the contacts
   at their arc lengths with the contour's normals, and the paper's dual-space test, the
   planar closed form (squeeze: the jaws push) and the GSI there.

The geometry (contacts and sections) does not depend on friction and is computed once;
:func:`decide` then runs every method at one half-angle.

Examples
--------
The box's face-centre grasp, the axis tilted by 16.3 degrees within the closing plane, and
the same tilt out of the closing plane (the slice then sees a perfect grasp), at 10 degrees:

>>> from dualgrasp.mesh.load import load_mesh
>>> from dualgrasp.mesh.jaw import JawGrasps
>>> from dualgrasp.mesh.causes import MESH_CAUSES
>>> box = load_mesh("box")
>>> g = JawGrasps.build([[0, 0, 0]] * 3, [[1, 0, 0], [0.96, 0.28, 0], [0.96, 0, 0.28]],
...                     [[0, 0, 1], [0, 0, 1], [-0.28, 0, 0.96]])
>>> r = decide(grasp_geometry(box, g), 10.0)
>>> r.verdicts["dual"].tolist(), r.verdicts["closed_form_3d"].tolist()
([1, 0, 1], [1, 0, 0])
>>> [MESH_CAUSES[c] if c >= 0 else None for c in r.cause]
[None, None, 'out-of-plane']
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, overload

import numpy as np
from numpy.typing import NDArray

from dualgrasp.closure.closed_form import closed_form
from dualgrasp.config import DEFAULT_BAND, MESH_IN_PLANE_MIN, MESH_ORACLES, check_half_angle_deg
from dualgrasp.dual.construction import PairStatus, dual_verdicts
from dualgrasp.dual.gsi import gsi_pairs

from . import oracles3d
from .causes import MESH_CAUSES, classify, planar_vs_3d
from .jaw import JawContacts, JawGrasps, jaw_contacts
from .load import MeshObject
from .section import ClosingSection, closing_section, plane_frame
from .walk import EdgeTopology, certified_sections, edge_topology

__all__ = [
    "Sections",
    "GraspGeometry",
    "AngleDecision",
    "grasp_geometry",
    "decide",
    "PLANAR_METHODS",
    "MESH_COLUMNS",
]

Array = NDArray[np.float64]

#: The planar methods, in the order of the verdict columns.
PLANAR_METHODS = ("dual", "closed_form_2d")
#: The oracle of the one registry (``(input, name)``) behind each verdict column of an
#: analysis: the planar ones on the closing section, the 3-D ones on the two soft jaw contacts.
MESH_COLUMNS: dict[tuple[str, str], str] = {
    ("pairs", "dual"): "dual",
    ("pairs", "closed_form"): "closed_form_2d",
    **{("grasps", name): f"{name}_3d" for name in MESH_ORACLES},
}
HARD_SENTENCE = (
    "two hard contacts are never force closure in 3-D: the grasp matrix has rank 5 "
    "(no contact force resists a moment about the contact line)"
)


class Sections(Sequence[ClosingSection | None]):
    """The closing-plane sections of M grasps, each made when first read.

    None where the jaws miss. The sections :func:`grasp_geometry` certified from the walk
    (:func:`dualgrasp.mesh.walk.certified_sections`) are made only when read (a figure, a
    grasp's detail): the analysis needs only their contacts and normals.
    """

    def __init__(self, mesh: MeshObject, grasps: JawGrasps, contacts: JawContacts, topology: EdgeTopology | None) -> None:  # fmt: skip
        self._args = (mesh, grasps, contacts)
        self._topology = topology
        self._made: dict[int, ClosingSection] = {}

    def __len__(self) -> int:
        return len(self._args[1])

    @overload
    def __getitem__(self, k: int) -> ClosingSection | None: ...
    @overload
    def __getitem__(self, k: slice) -> list[ClosingSection | None]: ...
    def __getitem__(self, k: int | slice) -> ClosingSection | None | list[ClosingSection | None]:
        if isinstance(k, slice):
            return [self[i] for i in range(len(self))[k]]
        i = range(len(self))[k]  # IndexError past the end, as a list's
        mesh, grasps, contacts = self._args
        if not contacts.hit[i]:
            return None
        if i not in self._made:
            self._made[i] = closing_section(mesh, grasps, contacts, i, topology=self._topology)
        return self._made[i]


@dataclass(frozen=True, eq=False)
class GraspGeometry:
    """The friction-independent part: contacts, sections, planar contacts (M grasps)."""

    mesh: MeshObject
    grasps: JawGrasps
    contacts: JawContacts
    sections: Sequence[ClosingSection | None]
    usable: NDArray[np.bool_]
    q1: Array  # planar contacts on the section (M, 2), NaN where unusable
    m1: Array  # the section's inward normals (M, 2); the projected 3-D ones with vertex normals
    q2: Array
    m2: Array
    proj1: Array  # the 3-D normals projected into the closing plane, unit (M, 2)
    proj2: Array
    corner: NDArray[np.bool_]
    no_in_plane: NDArray[np.bool_]
    #: Grasps whose section the walk certified (one plain loop, contacts clear of its
    #: corners): taken from the walk without a polygon; the others went through
    #: closing_section.
    certified: NDArray[np.bool_]

    def __len__(self) -> int:
        return len(self.grasps)

    def section_reasons(self) -> list[str | None]:
        """Per grasp: None where the section is usable, ``"missed"`` where the jaws miss,
        else why it is unusable (:data:`dualgrasp.mesh.section.SECTION_REASONS`)."""
        out: list[str | None] = []
        for k in range(len(self)):
            if not self.contacts.hit[k]:
                out.append("missed")
            elif self.usable[k]:
                out.append(None)
            else:
                sec = self.sections[k]
                out.append(None if sec is None else sec.reason)
        return out


def _project(n: Array, frames: Array) -> tuple[Array, NDArray[np.bool_]]:
    v = np.einsum("mij,mj->mi", frames[:, :2, :], n)
    norm = np.linalg.norm(v, axis=1)
    bad = ~(norm > MESH_IN_PLANE_MIN)
    with np.errstate(invalid="ignore", divide="ignore"):
        return v / norm[:, None], bad


def grasp_geometry(mesh: MeshObject, grasps: JawGrasps, *, normals: str = "face") -> GraspGeometry:
    """Contacts and closing-plane sections of every grasp (see the module docs).

    The sections the walk certifies (one plain loop: :mod:`dualgrasp.mesh.walk`) are taken
    from it, all grasps at once; the others one by one through
    :func:`dualgrasp.mesh.section.closing_section` (several loops, a loop in doubt, an open
    mesh), which gives the certified ones the same answer.
    """
    c = jaw_contacts(mesh, grasps, normals=normals)
    m = len(grasps)
    topo = edge_topology(mesh)  # once per mesh: every grasp's section walks it
    frames = plane_frame(grasps.axis, grasps.plane_normal)
    frames[~c.hit] = np.nan
    nan = np.full((m, 2), np.nan)
    q1, m1, q2, m2 = nan.copy(), nan.copy(), nan.copy(), nan.copy()
    usable = np.zeros(m, dtype=bool)
    corner = np.zeros(m, dtype=bool)
    if topo is not None:
        usable, pm = certified_sections(mesh, topo, grasps, c, frames)
        q1[usable], m1[usable] = pm[usable, 0, :2], pm[usable, 0, 2:]
        q2[usable], m2[usable] = pm[usable, 1, :2], pm[usable, 1, 2:]
    certified = usable.copy()
    secs = Sections(mesh, grasps, c, topo)
    for k in np.flatnonzero(c.hit & ~usable):
        s = secs[int(k)]
        assert s is not None
        if s.usable:
            usable[k] = True
            q1[k], m1[k], q2[k], m2[k] = s.p1, s.n1, s.p2, s.n2
            corner[k] = s.corner1 or s.corner2
    proj1, bad1 = _project(c.n1, frames)
    proj2, bad2 = _project(c.n2, frames)
    if normals == "vertex":
        # Smoothed normals: the slice takes the same normals, projected into the plane (the
        # contour's own normals are the faces', another normal model).
        m1 = np.where(usable[:, None], proj1, np.nan)
        m2 = np.where(usable[:, None], proj2, np.nan)
        corner[:] = False
    return GraspGeometry(mesh, grasps, c, secs, usable, q1, m1, q2, m2, proj1, proj2, corner, c.hit & (bad1 | bad2), certified)  # fmt: skip


@dataclass(frozen=True, eq=False)
class AngleDecision:
    """Every method on M grasps at one half-angle, and the causes.

    Attributes
    ----------
    half_angle_deg : float
    verdicts : dict of int8 (M,)
        ``dual``, ``closed_form_2d`` (planar); the 3-D soft oracles (``socp_3d``, ``lp_3d``,
        ``closed_form_3d``); ``hard_3d`` (always 0). -1 where the jaws miss the mesh or the
        oracle has no verdict (the 3-D closed form where the line test is not exact).
    planar_margin, projected_margin, margin3d : (M,)
        Squeeze margins, radians: on the section's normals, on the projected 3-D normals,
        on the 3-D normals.
    gsi : (M,)
        The paper's GSI on the section (0 where not graspable or unusable).
    cause : int8 (M,)
        Index into :data:`MESH_CAUSES`, -1 where all methods agree (or the jaws miss).
    hit : bool (M,)
    """

    half_angle_deg: float
    verdicts: dict[str, NDArray[np.int8]]
    planar_margin: Array
    projected_margin: Array
    margin3d: Array
    gsi: Array
    cause: NDArray[np.int8]
    hit: NDArray[np.bool_]

    def cause_counts(self) -> dict[str, int]:
        """Disagreements per cause."""
        c = self.cause[self.cause >= 0]
        counts = np.bincount(c.astype(np.intp), minlength=len(MESH_CAUSES))
        return {name: int(n) for name, n in zip(MESH_CAUSES, counts, strict=True)}

    def summary(self) -> dict[str, Any]:
        """Counts: grasps, closures per method, disagreements by cause, unexplained."""
        decided = self.hit
        counts = self.cause_counts()
        return {
            "half_angle_deg": self.half_angle_deg,
            "mu": math.tan(math.radians(self.half_angle_deg)),
            "grasps": int(decided.sum()),
            "missed": int((~decided).sum()),
            "closure": {k: int((v == 1).sum()) for k, v in self.verdicts.items()},
            "disagreements": int((self.cause >= 0).sum()),
            "causes": counts,
            "planar_vs_3d": planar_vs_3d(
                self.verdicts["dual"],
                self.verdicts.get("socp_3d", self.verdicts["closed_form_3d"]),
                self.cause,
            ),  # fmt: skip
            "unexplained": counts["unexplained"],
            "hard_3d": HARD_SENTENCE,
            "oracles_3d": "dualgrasp.grasps",  # where the 3-D oracles come from (one registry)
        }


def _squeeze_margin(p1: Array, n1: Array, p2: Array, n2: Array, theta: float) -> Array:
    # docs/method.md#fact-1: theta - max(angle(d, n1), angle(-d, n2)), d = p2 - p1; in
    # 2-D or 3-D (the planar vectors get a zero third coordinate).
    pad = (lambda a: np.pad(a, ((0, 0), (0, 1)))) if p1.shape[1] == 2 else (lambda a: a)
    return oracles3d.soft_margin(pad(p1), pad(n1), pad(p2), pad(n2), theta)


def decide(geom: GraspGeometry, half_angle_deg: float, *, band: float = DEFAULT_BAND) -> AngleDecision:  # fmt: skip
    """Run the planar and 3-D methods at one half-angle and classify the disagreements."""
    deg = check_half_angle_deg(half_angle_deg)
    th = math.radians(deg)
    m = len(geom)
    c = geom.contacts
    hit, use = c.hit, geom.usable
    ok = np.flatnonzero(use)
    # ---- planar, on the section (unusable sections: the slice pipeline says no) ----------
    dual_v = np.zeros(m, dtype=np.int8)
    cf2 = np.zeros(m, dtype=np.int8)
    gsi = np.zeros(m)
    origin = np.zeros(m, dtype=bool)
    degenerate = np.zeros(m, dtype=bool)
    if ok.size:
        q1, m1, q2, m2 = geom.q1[ok], geom.m1[ok], geom.q2[ok], geom.m2[ok]
        dual_v[ok], st, _ = dual_verdicts(q1, m1, q2, m2, th)  # the fused path, as crosscheck
        origin[ok] = st == PairStatus.ORIGIN_UNRESOLVED
        degenerate[ok] = st == PairStatus.DEGENERATE
        mid = 0.5 * (q1 + q2)
        rho = max(geom.mesh.rho, 1e-300)
        cf = closed_form(q1, m1, q2, m2, th, mid, rho, mode="squeeze", epsilon=False)
        cf2[ok] = cf.verdict
        degenerate[ok] |= cf.degenerate
        gsi[ok] = gsi_pairs(q1, m1, q2, m2, th).gsi
    planar_margin = np.full(m, np.nan)
    projected = np.full(m, np.nan)
    if ok.size:
        planar_margin[ok] = _squeeze_margin(geom.q1[ok], geom.m1[ok], geom.q2[ok], geom.m2[ok], th)
        # The contacts lie on the axis, the plane's x-axis: d = (1, 0) up to length.
        projected[ok] = _squeeze_margin(geom.q1[ok], geom.proj1[ok], geom.q2[ok], geom.proj2[ok], th)  # fmt: skip
    # ---- 3-D ----------------------------------------------------------------------------
    margin3d = np.full(m, np.nan)
    verdicts: dict[str, NDArray[np.int8]] = {"dual": dual_v, "closed_form_2d": cf2}
    inconclusive = np.zeros(m, dtype=bool)
    lin = np.zeros(m, dtype=bool)
    h = np.flatnonzero(hit)
    oracles = oracles3d.run_oracles(c.p1[h], c.n1[h], c.p2[h], c.n2[h], th) if h.size else []  # fmt: skip
    by_cone: dict[str, NDArray[np.int8]] = {}  # the programs' verdicts, by the cone they decide
    for o in oracles:
        v = np.full(m, -1, dtype=np.int8)
        v[h] = o.verdict
        verdicts[f"{o.name}_3d"] = v
        if o.uses_solver:
            by_cone.setdefault(o.cone, v)
        inconclusive[h] |= ~o.solved
    for name in MESH_ORACLES:  # every column, decided or not (no grasp may hit the mesh)
        verdicts.setdefault(f"{name}_3d", np.full(m, -1, dtype=np.int8))
    if h.size:
        margin3d[h] = oracles3d.soft_margin(c.p1[h], c.n1[h], c.p2[h], c.n2[h], th)
    exact = by_cone.get("exact")
    if exact is not None and "inscribed" in by_cone:
        lin = (exact == 1) & (by_cone["inscribed"] == 0)
    with np.errstate(invalid="ignore"):
        torsion = (exact == 1) & (margin3d < -band) if exact is not None else np.zeros(m, bool)
    verdicts["hard_3d"] = np.where(hit, 0, -1).astype(np.int8)
    d = np.linalg.norm(c.p2 - c.p1, axis=1)
    degenerate |= hit & ((d <= 1e-9 * geom.mesh.scale) | (th == 0.0) | geom.no_in_plane)
    for v in verdicts.values():
        v[~hit] = -1
    planar_cols = np.stack([verdicts[k] for k in PLANAR_METHODS], axis=1)
    three_cols = np.stack([verdicts[f"{o.name}_3d"] for o in oracles], axis=1) if oracles else np.full((m, 0), -1, np.int8)  # fmt: skip
    cause = classify(
        planar_cols, three_cols, planar_margin=planar_margin, projected_margin=projected,
        margin3d=margin3d, band=band,
        flags={"section": hit & ~use, "degenerate": degenerate, "corner": geom.corner,
               "origin": origin, "inconclusive": inconclusive, "torsion": torsion},
        exact_yes_pyramid_no=lin,
    )  # fmt: skip
    cause[~hit] = -1
    return AngleDecision(deg, verdicts, planar_margin, projected, margin3d, gsi, cause, hit)
