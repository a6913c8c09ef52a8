"""Every rule of the pair, n-contact and mesh classifiers on verdict rows designed by hand.

Each row is built for one rule of docs/method.md#n-contact-causes or docs/method.md#meshes:
the verdicts, values and flags that make exactly that rule the first to hold, with the
cause the documentation's rule order gives (written here, not computed by the classifier).
A rule that is skipped, reordered, widened or inverted names another cause on its row.

Examples
--------
>>> from dualgrasp.verify.tally import _Tally
>>> t = _Tally(); check_classifiers(t)
>>> all(c.passed for c in t.checks)
True
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np

from dualgrasp.compare.classify import CAUSES, classify
from dualgrasp.config import DEFAULT_BAND, GRASP_BAND, GRASP_RANK_BAND
from dualgrasp.grasps.base import GraspVerdicts
from dualgrasp.grasps.classify import GRASP_CAUSES, classify_grasps
from dualgrasp.grasps.oracles import GRASP_METHODS
from dualgrasp.mesh.causes import MESH_CAUSES, planar_vs_3d
from dualgrasp.mesh.causes import classify as classify_mesh
from dualgrasp.methods import MethodVerdicts, get_method

__all__ = ["PAIR_ROWS", "GRASP_ROWS", "MESH_ROWS", "check_classifiers"]

GROUP = "classifier"
_ORACLE = {m.name: m for m in GRASP_METHODS}
#: The n-contact rows: (name, dim, sigma_rel, {method: (verdict, value[, applies])}, expected
#: cause or None).
# fmt: off
GRASP_ROWS: tuple[tuple[str, int, float, dict[str, tuple[Any, ...]], str | None], ...] = (
    ("all agree", 3, 0.3, {"socp": (1, 0.2), "lp": (1, 0.1), "lp_circumscribed": (1, 0.3)}, None),
    ("near rank-deficient", 3, 0.1 * GRASP_RANK_BAND, {"socp": (0, -0.2), "lp": (1, 0.1)}, "rank"),
    ("a solver undecided", 3, 0.3, {"socp": (-1, np.nan), "lp": (0, -0.1)}, "inconclusive"),
    ("t* at the boundary", 2, 0.3, {"socp": (1, 0.5 * GRASP_BAND), "lp": (0, -0.1)}, "boundary"),
    ("the inscribed pyramid loses it", 3, 0.3, {"socp": (1, 0.2), "lp": (0, -0.1), "lp_circumscribed": (1, 0.3)}, "linearisation"),
    # The cones' order binds only groups present and decided: no circumscribed pyramid here.
    ("the inscribed pyramid loses it, no circumscribed", 3, 0.3, {"socp": (1, 0.2), "lp": (0, -0.1)}, "linearisation"),
    ("the circumscribed gains it", 3, 0.3, {"socp": (0, -0.2), "lp": (0, -0.1), "lp_circumscribed": (1, 0.3)}, "linearisation"),
    ("the inscribed pyramid gains it (wrong sign)", 3, 0.3, {"socp": (0, -0.2), "lp": (1, 0.1)}, "unexplained"),
    # An absent group is no bound either: no inscribed pyramid here.
    ("the circumscribed gains it, no inscribed", 3, 0.3, {"socp": (0, -0.2), "lp_circumscribed": (1, 0.3)}, "linearisation"),
    ("the circumscribed loses it, no inscribed (wrong sign)", 3, 0.3, {"socp": (1, 0.2), "lp_circumscribed": (0, -0.1)}, "unexplained"),
    # A group whose members are run but do not apply is absent too, not a "no" that binds.
    ("the inscribed pyramid loses it, the circumscribed not applying", 3, 0.3, {"socp": (1, 0.2), "lp": (0, -0.1), "lp_circumscribed": (0, 0.0, False)}, "linearisation"),
    ("two exact oracles differ", 3, 0.3, {"socp": (1, 0.2), "closed_form": (0, -0.2)}, "unexplained"),
    ("a planar pyramid differs (it is exact there)", 2, 0.3, {"socp": (1, 0.2), "lp": (0, -0.1)}, "unexplained"),
    # A method that does not apply (a closed form for n > 2) has no say, nor has its value.
    ("a non-applying method's value at 0", 3, 0.3, {"socp": (1, 0.2), "lp": (1, 0.1), "closed_form": (0, 0.5 * GRASP_BAND, False), "lp_circumscribed": (0, -0.1)}, "unexplained"),
    # Agreement on "no" is agreement; every method undecided is inconclusive, not agreement.
    ("all say no", 3, 0.3, {"socp": (0, -0.2), "lp": (0, -0.1), "lp_circumscribed": (0, -0.05)}, None),
    ("every method undecided", 3, 0.3, {"socp": (-1, np.nan), "lp": (-1, np.nan)}, "inconclusive"),
    # The rank band is open: sigma exactly at it is not rank-deficient.
    ("sigma exactly at the rank band", 2, GRASP_RANK_BAND, {"socp": (1, 0.2), "lp": (0, -0.1)}, "unexplained"),
)
# fmt: on


def _grasp_rows(tally: Any) -> None:
    for name, dim, sigma, cells, want in GRASP_ROWS:
        runs = []
        for method, (v, value, *applies) in cells.items():
            a = np.array([applies[0] if applies else True])
            mv = GraspVerdicts(method, np.array([v], np.int8), np.array([value]), a, ("ok",), np.zeros(1, np.int16), 0.0)  # fmt: skip
            runs.append((_ORACLE[method], mv))
        got = int(classify_grasps(runs, np.array([sigma]), dim)[0])
        # No cause is -1 exactly (a -2 would read as "no cause" too and reach the records).
        said = GRASP_CAUSES[got] if got >= 0 else (None if got == -1 else f"code {got}")
        # The cones are compared by value: a plug-in's cone read from its configuration is
        # a string made at run time (not the interned literal), and must group alike.
        again = int(classify_grasps([(_made_cone(m), mv) for m, mv in runs], np.array([sigma]), dim)[0])  # fmt: skip
        tally.check(f"classifier:grasps:{name}", GROUP, said == want and again == got, f"cause {said!r}, by the rules {want!r}" + ("" if again == got else f"; with the cones made at run time, code {again}"))  # fmt: skip


def _made_cone(method: Any) -> Any:
    """A copy of ``method`` whose cone is an equal string built at run time."""
    twin = copy.copy(method)
    twin.cone = "".join(list(str(method.cone)))
    return twin


_FLAGS = ("section", "degenerate", "torsion", "corner", "origin", "inconclusive")
#: The mesh rows: (name, planar, 3-D, (planar, projected, 3-D margins), flags, exact yes and
#: pyramid no, expected cause or None).
# fmt: off
MESH_ROWS: tuple[tuple[str, tuple[int, ...], tuple[int, ...], tuple[float, float, float], tuple[str, ...], bool, str | None], ...] = (
    ("all agree", (1, 1), (1, 1), (0.1, 0.1, 0.1), (), False, None),
    ("section unusable", (0, 0), (1, 1), (np.nan, np.nan, 0.1), ("section", "corner"), False, "section"),
    ("degenerate", (1, 1), (0, 0), (0.1, 0.1, -0.1), ("degenerate",), False, "degenerate"),
    ("a margin at the band", (1, 1), (0, 0), (0.1, 0.1, -0.5 * DEFAULT_BAND), (), False, "boundary"),
    ("normals out of the plane", (1, 1), (0, 0), (0.1, 0.1, -0.1), ("corner",), False, "out-of-plane"),
    ("the slice says no, 3-D yes, line outside a cone", (0, 0), (1, 1), (-0.1, -0.1, -0.1), ("torsion",), False, "torsion"),
    ("a corner", (1, 1), (0, 0), (0.1, -0.1, -0.1), ("corner",), False, "corner"),
    ("origin unresolved", (0, 1), (1, 1), (0.1, 0.1, 0.1), ("origin",), False, "origin"),
    ("a 3-D solver undecided", (1, 1), (0, -1), (0.1, 0.1, 0.1), ("inconclusive",), False, "inconclusive"),
    ("exact yes, pyramid no", (1, 1), (1, 0), (0.1, 0.1, 0.1), (), True, "linearisation"),
    ("the slice no, 3-D yes, nothing else", (0, 0), (1, 1), (-0.1, -0.1, 0.1), (), False, "unexplained"),
    ("projected margin too (not out of plane)", (1, 1), (0, 0), (0.1, -0.1, -0.1), (), False, "unexplained"),
)
# fmt: on


def _mesh_rows(tally: Any) -> None:
    for name, planar, three, margins, flags, lin, want in MESH_ROWS:
        f = {k: np.array([k in flags]) for k in _FLAGS}
        got = int(classify_mesh(
            np.array([planar], np.int8), np.array([three], np.int8),
            planar_margin=np.array([margins[0]]), projected_margin=np.array([margins[1]]),
            margin3d=np.array([margins[2]]), band=DEFAULT_BAND, flags=f, exact_yes_pyramid_no=np.array([lin]),
        )[0])  # fmt: skip
        # No cause is -1 exactly (a -2 would read as "no cause" too and reach the records).
        said = MESH_CAUSES[got] if got >= 0 else (None if got == -1 else f"code {got}")
        tally.check(f"classifier:mesh:{name}", GROUP, said == want, f"cause {said!r}, by the rules {want!r}")  # fmt: skip


#: The pair rows: (name, {method: verdict}, margin, dual margin, degenerate, corner, origin
#: unresolved, expected cause or None); the default band.
# fmt: off
PAIR_ROWS: tuple[tuple[str, dict[str, int], float, float, bool, bool, bool, str | None], ...] = (
    ("all agree", {"dual": 1, "closed_form": 1, "lp": 1}, 0.2, 0.2, False, False, False, None),
    ("a corner", {"dual": 1, "closed_form": 0, "lp": 0}, -0.2, 0.3, True, True, False, "corner"),
    ("coincident contacts", {"dual": 1, "closed_form": 0, "lp": 0}, -0.2, 0.3, True, False, False, "degenerate"),
    ("the margin at the band", {"dual": 1, "closed_form": 1, "lp": 0}, 0.5 * DEFAULT_BAND, 0.3, False, False, False, "boundary"),
    # The band is open: a margin of exactly the band is outside it (as the rank band's).
    ("the margin exactly the band", {"dual": 1, "closed_form": 1, "lp": 0}, DEFAULT_BAND, 0.3, False, False, False, "unexplained"),
    ("a solver undecided", {"dual": 1, "closed_form": 1, "lp": -1}, 0.2, 0.3, False, False, False, "inconclusive"),
    ("the origin unresolved", {"dual": 0, "closed_form": 1, "lp": 1}, 0.2, 0.3, False, False, True, "origin"),
    ("sign-blindness", {"dual": 1, "closed_form": 0, "lp": 0}, -0.2, 0.3, False, False, False, "orientation"),
    # A line exactly on a cone edge with force closure far away is still sign-blindness.
    ("sign-blindness on a cone edge", {"dual": 1, "closed_form": 0, "lp": 0}, -0.2, 0.0, False, False, False, "orientation"),
    # A sign-blind yes with the line clearly outside a cone is no sign-blindness: the dual test is wrong.
    ("a sign-blind yes with the line outside a cone", {"dual": 1, "closed_form": 0, "lp": 0}, -0.2, -0.3, False, False, False, "unexplained"),
    ("the force-closure methods differ", {"dual": 1, "closed_form": 1, "lp": 0}, 0.2, 0.3, False, False, False, "unexplained"),
    ("the dual test says no to closure", {"dual": 0, "closed_form": 1, "lp": 1}, 0.2, 0.3, False, False, False, "unexplained"),
    # No method run: no cause anywhere.
    ("no methods", {}, 0.2, 0.3, False, False, False, None),
    # Only the two sign-blind methods, both undecided near the dual boundary: they do not
    # differ from each other, so the dual band does not explain it.
    ("two sign-blind methods both undecided", {"dual": -1, "dual_projective": -1}, 0.2, 0.5 * DEFAULT_BAND, False, False, False, "unexplained"),
    ("two sign-blind methods differing at the dual band", {"dual": 1, "dual_projective": 0}, 0.2, 0.5 * DEFAULT_BAND, False, False, False, "boundary"),
    ("two sign-blind methods differing exactly the dual band away", {"dual": 1, "dual_projective": 0}, 0.2, DEFAULT_BAND, False, False, False, "unexplained"),
)
# fmt: on


def _pair_rows(tally: Any) -> None:
    for name, cells, margin, dual_margin, degenerate, corner, origin, want in PAIR_ROWS:
        runs = []
        for method, v in cells.items():
            arr = np.array([v], np.int8)
            o = np.array([origin]) if get_method(method).sign_blind else None
            runs.append((get_method(method), MethodVerdicts(method, arr, arr * 1.0, ("ok",), arr * 0, 0.0, origin_unresolved=o)))  # fmt: skip
        got = int(classify(runs, np.array([margin]), np.array([dual_margin]), np.array([degenerate]), np.array([corner]), DEFAULT_BAND)[0])  # fmt: skip
        # No cause is -1 exactly (a -2 would read as "no cause" too and reach the records).
        said = CAUSES[got] if got >= 0 else (None if got == -1 else f"code {got}")
        tally.check(f"classifier:pairs:{name}", GROUP, said == want, f"cause {said!r}, by the rules {want!r}")  # fmt: skip


def _planar_vs_3d(tally: Any) -> None:
    """The headline count: grasps whose planar and exact 3-D verdicts are decided and differ."""
    # One cause per row, so that the count of each says which rows were taken.
    idx = MESH_CAUSES.index
    planar = np.array([1, 1, 0, -1, 1, 0], np.int8)
    exact = np.array([0, 1, 1, 0, -1, 0], np.int8)
    cause = np.array([idx("out-of-plane"), idx("linearisation"), idx("torsion"), idx("section"), idx("inconclusive"), -1], np.int8)  # fmt: skip
    got = planar_vs_3d(planar, exact, cause)
    want = {name: 0 for name in MESH_CAUSES}
    # Rows 0 and 2 differ and are decided; row 1 agrees (its cause is the pyramid's), rows 3
    # and 4 have an undecided side, row 5 no cause.
    want["out-of-plane"] = want["torsion"] = 1
    tally.check("classifier:mesh:planar-vs-3d", GROUP, got == want, f"counts {({k: v for k, v in got.items() if v})}, by hand {({k: v for k, v in want.items() if v})}")  # fmt: skip


def check_classifiers(tally: Any) -> None:
    """Every designed row of the three classifiers, and the mesh's headline count."""
    _pair_rows(tally)
    _grasp_rows(tally)
    _mesh_rows(tally)
    _planar_vs_3d(tally)
