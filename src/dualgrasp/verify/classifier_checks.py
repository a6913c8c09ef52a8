"""Every rule of the n-contact and mesh classifiers on verdict rows designed by hand.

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

from typing import Any

import numpy as np

from dualgrasp.config import GRASP_BAND, GRASP_RANK_BAND
from dualgrasp.grasps.base import GraspVerdicts
from dualgrasp.grasps.classify import GRASP_CAUSES, classify_grasps
from dualgrasp.grasps.oracles import GRASP_METHODS
from dualgrasp.mesh.causes import MESH_CAUSES
from dualgrasp.mesh.causes import classify as classify_mesh

__all__ = ["GRASP_ROWS", "MESH_ROWS", "check_classifiers"]

GROUP = "classifier"
_ORACLE = {m.name: m for m in GRASP_METHODS}
#: The n-contact rows: (name, dim, sigma_rel, {method: (verdict, value)}, expected cause or None).
GRASP_ROWS: tuple[tuple[str, int, float, dict[str, tuple[int, float]], str | None], ...] = (
    ("all agree", 3, 0.3, {"socp": (1, 0.2), "lp": (1, 0.1), "lp_circumscribed": (1, 0.3)}, None),
    ("near rank-deficient", 3, 0.1 * GRASP_RANK_BAND, {"socp": (0, -0.2), "lp": (1, 0.1)}, "rank"),
    ("a solver undecided", 3, 0.3, {"socp": (-1, np.nan), "lp": (0, -0.1)}, "inconclusive"),
    ("t* at the boundary", 2, 0.3, {"socp": (1, 0.5 * GRASP_BAND), "lp": (0, -0.1)}, "boundary"),
    (
        "the inscribed pyramid loses it",
        3,
        0.3,
        {"socp": (1, 0.2), "lp": (0, -0.1), "lp_circumscribed": (1, 0.3)},
        "linearisation",
    ),  # fmt: skip
    (
        "the circumscribed gains it",
        3,
        0.3,
        {"socp": (0, -0.2), "lp": (0, -0.1), "lp_circumscribed": (1, 0.3)},
        "linearisation",
    ),  # fmt: skip
    (
        "the inscribed pyramid gains it (wrong sign)",
        3,
        0.3,
        {"socp": (0, -0.2), "lp": (1, 0.1)},
        "unexplained",
    ),  # fmt: skip
    (
        "two exact oracles differ",
        3,
        0.3,
        {"socp": (1, 0.2), "closed_form": (0, -0.2)},
        "unexplained",
    ),  # fmt: skip
    (
        "a planar pyramid differs (it is exact there)",
        2,
        0.3,
        {"socp": (1, 0.2), "lp": (0, -0.1)},
        "unexplained",
    ),  # fmt: skip
)


def _grasp_rows(tally: Any) -> None:
    for name, dim, sigma, cells, want in GRASP_ROWS:
        runs = []
        for method, (v, value) in cells.items():
            mv = GraspVerdicts(method, np.array([v], np.int8), np.array([value]), np.ones(1, bool), ("ok",), np.zeros(1, np.int16), 0.0)  # fmt: skip
            runs.append((_ORACLE[method], mv))
        got = int(classify_grasps(runs, np.array([sigma]), dim)[0])
        said = GRASP_CAUSES[got] if got >= 0 else None
        tally.check(f"classifier:grasps:{name}", GROUP, said == want, f"cause {said!r}, by the rules {want!r}")  # fmt: skip


_FLAGS = ("section", "degenerate", "torsion", "corner", "origin", "inconclusive")
#: The mesh rows: (name, planar, 3-D, (planar, projected, 3-D margins), flags, exact yes and
#: pyramid no, expected cause or None).
MESH_ROWS: tuple[
    tuple[
        str,
        tuple[int, ...],
        tuple[int, ...],
        tuple[float, float, float],
        tuple[str, ...],
        bool,
        str | None,
    ],
    ...,
] = (  # fmt: skip
    ("all agree", (1, 1), (1, 1), (0.1, 0.1, 0.1), (), False, None),
    (
        "section unusable",
        (0, 0),
        (1, 1),
        (np.nan, np.nan, 0.1),
        ("section", "corner"),
        False,
        "section",
    ),  # fmt: skip
    ("degenerate", (1, 1), (0, 0), (0.1, 0.1, -0.1), ("degenerate",), False, "degenerate"),
    ("a margin at the band", (1, 1), (0, 0), (0.1, 0.1, -5e-8), (), False, "boundary"),
    (
        "normals out of the plane",
        (1, 1),
        (0, 0),
        (0.1, 0.1, -0.1),
        ("corner",),
        False,
        "out-of-plane",
    ),  # fmt: skip
    (
        "the slice says no, 3-D yes, line outside a cone",
        (0, 0),
        (1, 1),
        (-0.1, -0.1, -0.1),
        ("torsion",),
        False,
        "torsion",
    ),  # fmt: skip
    ("a corner", (1, 1), (0, 0), (0.1, -0.1, -0.1), ("corner",), False, "corner"),
    ("origin unresolved", (0, 1), (1, 1), (0.1, 0.1, 0.1), ("origin",), False, "origin"),
    (
        "a 3-D solver undecided",
        (1, 1),
        (0, -1),
        (0.1, 0.1, 0.1),
        ("inconclusive",),
        False,
        "inconclusive",
    ),  # fmt: skip
    ("exact yes, pyramid no", (1, 1), (1, 0), (0.1, 0.1, 0.1), (), True, "linearisation"),
    (
        "the slice no, 3-D yes, nothing else",
        (0, 0),
        (1, 1),
        (-0.1, -0.1, 0.1),
        (),
        False,
        "unexplained",
    ),  # fmt: skip
    (
        "projected margin too (not out of plane)",
        (1, 1),
        (0, 0),
        (0.1, -0.1, -0.1),
        (),
        False,
        "unexplained",
    ),  # fmt: skip
)


def _mesh_rows(tally: Any) -> None:
    for name, planar, three, margins, flags, lin, want in MESH_ROWS:
        f = {k: np.array([k in flags]) for k in _FLAGS}
        got = int(classify_mesh(
            np.array([planar], np.int8), np.array([three], np.int8),
            planar_margin=np.array([margins[0]]), projected_margin=np.array([margins[1]]),
            margin3d=np.array([margins[2]]), band=1e-7, flags=f, exact_yes_pyramid_no=np.array([lin]),
        )[0])  # fmt: skip
        said = MESH_CAUSES[got] if got >= 0 else None
        tally.check(f"classifier:mesh:{name}", GROUP, said == want, f"cause {said!r}, by the rules {want!r}")  # fmt: skip


def check_classifiers(tally: Any) -> None:
    """Every designed row of both classifiers."""
    _grasp_rows(tally)
    _mesh_rows(tally)
