"""One cause for every disagreement between the planar and the 3-D analyses of a jaw grasp.

The planar methods (the dual-space test and the planar closed form, on the closing plane's
section) and the 3-D soft-contact oracles decide the same two contacts. Where they differ,
the first cause that applies names why (docs/method.md#meshes):

``section``
    the section is unusable (no contour, a contact off it, the contacts on different
    components, an invalid contour): the slice pipeline cannot decide, and says no;
``degenerate``
    coincident contacts, theta = 0, or a normal perpendicular to the closing plane (no
    in-plane normal);
``boundary``
    a planar or 3-D margin within the band of 0 (rounding decides);
``out-of-plane``
    the slice says yes, 3-D says no, and the reason is the normals' out-of-plane component:
    the contact line is inside the cones of the normals projected into the plane
    (margin > band) but outside the 3-D cones (margin < -band). The projection can only
    shrink the angle to an in-plane line, so this is the one-sided cause the theory allows;
``torsion``
    the exact 3-D soft-contact program closes with the contact line outside a cone
    (margin < -band): the torsions balance the moment of a force tilted off the line (see
    :mod:`dualgrasp.grasps.closed_form`), which no planar model has;
``corner``
    a contact on a corner of the section (its in-plane normal undefined or from another face);
``origin``
    the dual test could not place the pair (origin unresolved);
``inconclusive``
    a 3-D solver did not report Solved;
``linearisation``
    among the 3-D oracles, the exact cone says yes and the inscribed pyramid no;
``unexplained``
    none of the above: a bug somewhere.

Examples
--------
>>> import numpy as np
>>> f = {k: np.zeros(2, bool) for k in ("section", "degenerate", "torsion", "corner", "origin", "inconclusive")}
>>> cause = classify(np.array([[1, 0], [1, 1]], np.int8), np.array([[0, 0], [1, 1]], np.int8),
...                  planar_margin=np.array([0.1, 0.1]), projected_margin=np.array([0.1, 0.1]),
...                  margin3d=np.array([-0.2, 0.1]), band=1e-7, flags=f)
>>> [MESH_CAUSES[c] if c >= 0 else None for c in cause]
['out-of-plane', None]
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from dualgrasp.causes import causes_of, colours_of

__all__ = ["MESH_CAUSES", "MESH_CAUSE_COLOURS", "classify", "disagree", "planar_vs_3d"]

#: Causes in the order they are tried, and their colours: from the one catalogue,
#: :mod:`dualgrasp.causes` (which also holds their texts).
MESH_CAUSES: tuple[str, ...] = causes_of("mesh")
MESH_CAUSE_COLOURS: dict[str, str] = colours_of("mesh")


def disagree(planar: NDArray[np.int8], three_d: NDArray[np.int8]) -> NDArray[np.bool_]:
    """Grasps (rows) where any two decided verdicts, planar (M, P) or 3-D (M, T), differ."""
    v = np.concatenate([planar, three_d], axis=1).astype(np.int16)
    dec = v >= 0
    hi = np.where(dec, v, -1).max(axis=1)
    lo = np.where(dec, v, 2).min(axis=1)
    return dec.any(axis=1) & (hi != lo)


def classify(
    planar: NDArray[np.int8],
    three_d: NDArray[np.int8],
    *,
    planar_margin: NDArray[np.float64],
    projected_margin: NDArray[np.float64],
    margin3d: NDArray[np.float64],
    band: float,
    flags: Mapping[str, NDArray[np.bool_]],
    exact_yes_pyramid_no: NDArray[np.bool_] | None = None,
) -> NDArray[np.int8]:
    """The cause index (into :data:`MESH_CAUSES`) of each disagreeing grasp, -1 elsewhere.

    Parameters
    ----------
    planar, three_d : int8 (M, P), (M, T)
        Verdicts (1, 0, -1 undecided) of the planar and the 3-D methods.
    planar_margin, projected_margin, margin3d : (M,)
        The squeeze margins (radians) on the section's normals, on the 3-D normals projected
        into the plane, and on the 3-D normals (NaN where undefined).
    band : float
    flags : mapping of bool (M,)
        ``section``, ``degenerate``, ``torsion``, ``corner``, ``origin``, ``inconclusive``.
    exact_yes_pyramid_no : bool (M,), optional
        The exact-cone oracle says closure and the inscribed pyramid does not.
    """
    m = len(planar)
    cause = np.full(m, -1, dtype=np.int8)
    todo = disagree(planar, three_d)
    with np.errstate(invalid="ignore"):
        near = np.zeros(m, dtype=bool)
        for mg in (planar_margin, projected_margin, margin3d):
            near |= np.abs(mg) <= band
        p_yes = (planar == 1).any(axis=1)
        t_no = (three_d == 0).any(axis=1)
        oop = p_yes & t_no & (projected_margin > band) & (margin3d < -band)
    lin = np.zeros(m, dtype=bool) if exact_yes_pyramid_no is None else exact_yes_pyramid_no
    rules: list[tuple[str, NDArray[np.bool_]]] = [
        ("section", flags["section"]),
        ("degenerate", flags["degenerate"]),
        ("boundary", near),
        ("out-of-plane", oop),
        ("torsion", flags["torsion"]),
        ("corner", flags["corner"]),
        ("origin", flags["origin"]),
        ("inconclusive", flags["inconclusive"]),
        ("linearisation", lin),
    ]
    for name, hit in rules:
        take = todo & (cause < 0) & hit
        cause[take] = MESH_CAUSES.index(name)
    cause[todo & (cause < 0)] = MESH_CAUSES.index("unexplained")
    return cause


def planar_vs_3d(planar: NDArray[np.int8], exact: NDArray[np.int8], cause: NDArray[np.int8]) -> dict[str, int]:  # fmt: skip
    """Grasps where the planar verdict (the dual test) and the exact 3-D one (the soft SOCP)
    are both decided and differ, by cause: the headline count (the 3-D oracles' own
    disagreements, ``linearisation``, are left out unless the planar one also differs)."""
    mask = (planar >= 0) & (exact >= 0) & (planar != exact) & (cause >= 0)
    counts = np.bincount(cause[mask].astype(np.intp), minlength=len(MESH_CAUSES))
    return {name: int(n) for name, n in zip(MESH_CAUSES, counts, strict=True)}
