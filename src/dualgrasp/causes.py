"""The one catalogue of causes: why two oracles may disagree, for pairs, grasps and meshes.

Every cause is defined once here: its name, its colour in plots, the scopes whose classifier
gives it, and its text in plain words for each scope (the reports' glossaries read it). Each
scope's classifier tries its causes in the order of :data:`ORDER` and gives every
disagreement the first that holds (docs/method.md#causes); the rules themselves live beside
the oracles they concern (:mod:`dualgrasp.compare.classify` for pairs,
:mod:`dualgrasp.grasps.classify` for n-contact grasps, :mod:`dualgrasp.mesh.causes` for jaw
grasps on meshes), and each reads the oracles' declarations, never a name.

Examples
--------
>>> causes_of("grasps")
('rank', 'inconclusive', 'boundary', 'linearisation', 'unexplained')
>>> CATALOGUE["boundary"].scopes, CATALOGUE["boundary"].colour
(('pairs', 'grasps', 'mesh'), '#1f77b4')
>>> text("origin", "pairs")[:34]
"The paper's construction maps a co"
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

__all__ = ["SCOPES", "Cause", "CATALOGUE", "ORDER", "causes_of", "colours_of", "texts_of", "text"]

#: What a classifier compares: planar contact pairs, n-contact grasps, a mesh's jaw grasps
#: (the planar analysis of the closing section against the 3-D oracles).
SCOPES: tuple[str, ...] = ("pairs", "grasps", "mesh")


@dataclass(frozen=True)
class Cause:
    """One cause of disagreement.

    Attributes
    ----------
    name : str
        The JSON key and the reports' word.
    colour : str
        Its colour in every plot (the same in every scope).
    texts : mapping of str to str
        Per scope that gives it, what it means there, in plain words.
    """

    name: str
    colour: str
    texts: Mapping[str, str]

    @property
    def scopes(self) -> tuple[str, ...]:
        """The scopes whose classifier gives this cause, in :data:`SCOPES` order."""
        return tuple(s for s in SCOPES if s in self.texts)


def _cause(name: str, colour: str, **texts: str) -> Cause:
    return Cause(name, colour, MappingProxyType(dict(texts)))


_CAUSES: tuple[Cause, ...] = (
    _cause(
        "corner", "#8c564b",
        pairs="A contact lies exactly on a corner of the contour, where the normal, and so the "
        "friction cone, is undefined.",
        mesh="A contact sits on a corner of the section, where its in-plane normal is undefined "
        "or comes from another face.",
    ),
    _cause(
        "degenerate", "#7f7f7f",
        pairs="The grasp matrix has rank below three: the contacts coincide, or the contact is "
        "frictionless (half-angle zero), and two frictionless fingers can never hold a "
        "planar object in force closure. No verdict is given.",
        mesh="Coincident contacts, a zero half-angle, or a normal perpendicular to the closing "
        "plane (no in-plane normal).",
    ),
    _cause(
        "section", "#17becf",
        mesh="The closing-plane section is unusable (no contour, a contact off it, the contacts "
        "on different components, an invalid contour): the planar methods cannot decide and "
        "say no.",
    ),
    _cause(
        "rank", "#c49c94",
        grasps="The grasp matrix is (near) rank-deficient (sigma_min / sigma_max below the rank "
        "band): the SVD's tolerance and qhull's precision may judge its rank differently.",
    ),
    _cause(
        "boundary", "#1f77b4",
        pairs="The pair sits on the edge of force closure: its angular margin is within the "
        "boundary band, where the optimum of the programs is exactly zero and solvers "
        "return tiny values of either sign. No method can decide such pairs reproducibly, "
        "so they are reported but not counted against any method.",
        grasps="Some oracle's signed value (t*, the hull's facet distance, a margin) is within "
        "the band of 0: rounding decides, no oracle is at fault.",
        mesh="A planar or 3-D margin within the band of 0: rounding decides, no method is at "
        "fault.",
    ),
    _cause(
        "out-of-plane", "#2ca02c",
        mesh="The section says yes and 3-D says no because the normals leave the closing plane: "
        "the contact line is inside the projected cones but outside the 3-D ones (the "
        "one-sided cause the theory allows).",
    ),
    _cause(
        "torsion", "#e377c2",
        mesh="The exact 3-D soft-contact program closes with the contact line outside a cone: "
        "the contacts' torsions balance the moment of a tilted force, which no planar model "
        "has.",
    ),
    _cause(
        "inconclusive", "#9467bd",
        pairs="A solver did not report Solved (for example it hit its iteration limit or met a "
        "numerical problem). Only Solved counts as a verdict, so the pair stays open.",
        grasps="Some oracle is undecided: a solver did not report Solved, or qhull failed.",
        mesh="A 3-D solver did not report Solved: no verdict.",
    ),
    _cause(
        "origin", "#ff7f0e",
        pairs="The paper's construction maps a cone to a segment only when no line of the cone "
        "passes through the origin. When translating the object along y cannot achieve "
        "that (a point on the y-axis whose cone contains the vertical), the literal dual "
        "test cannot place the pair and gives no verdict.",
        mesh="The dual test could not place the pair (the origin could not be moved off every "
        "line of the cones).",
    ),
    _cause(
        "orientation", "#d62728",
        pairs="The dual-space test works with lines, and a line does not say which way a finger "
        "pushes. On a non-convex shape it accepts mixed pairs (one finger would have to "
        "pull) and cannot tell squeezing from spreading; under the squeeze mode it also "
        "accepts spread grasps. The force-closure programs, which see the forces, say no. "
        "This is a finding about the method, not a bug.",
    ),
    _cause(
        "linearisation", "#bcbd22",
        grasps="In 3-D, the oracles of each cone agree among themselves and the verdicts are "
        "ordered inscribed <= exact <= circumscribed: a pyramid's error, of the one sign it "
        "can have.",
        mesh="Among the 3-D oracles, the exact cone (SOCP) says yes and the inscribed pyramid "
        "(LP) no.",
    ),
    _cause(
        "unexplained", "#000000",
        pairs="None of the known causes applies: one of the methods is wrong on this pair. This "
        "count must be zero; any such pair is a bug to report.",
        grasps="None of the above applies: one of the oracles is wrong on this grasp, a bug. "
        "This count must be 0.",
        mesh="None of the above applies: a bug somewhere. This count must be 0.",
    ),
)  # fmt: skip

#: Every cause, by name.
CATALOGUE: Mapping[str, Cause] = MappingProxyType({c.name: c for c in _CAUSES})

#: Per scope, its causes in the order its classifier tries them (the first that holds is
#: the cause; the JSON's cause indices are positions in these tuples).
ORDER: Mapping[str, tuple[str, ...]] = MappingProxyType({
    "pairs": ("corner", "degenerate", "boundary", "inconclusive", "origin", "orientation", "unexplained"),
    "grasps": ("rank", "inconclusive", "boundary", "linearisation", "unexplained"),
    "mesh": ("section", "degenerate", "boundary", "out-of-plane", "torsion", "corner", "origin",
             "inconclusive", "linearisation", "unexplained"),
})  # fmt: skip
for _scope, _names in ORDER.items():  # pragma: no cover - a programming error, caught on import
    if sorted(_names) != sorted(c.name for c in _CAUSES if _scope in c.texts):
        raise RuntimeError(f"ORDER[{_scope!r}] and the catalogue's {_scope} texts differ")


def causes_of(scope: str) -> tuple[str, ...]:
    """The causes of ``scope``, in the order its classifier tries them."""
    return ORDER[scope]


def colours_of(scope: str) -> dict[str, str]:
    """Cause -> plot colour, for the causes of ``scope``."""
    return {n: CATALOGUE[n].colour for n in ORDER[scope]}


def texts_of(scope: str) -> dict[str, str]:
    """Cause -> plain-words text in ``scope``, for the causes of ``scope``."""
    return {n: CATALOGUE[n].texts[scope] for n in ORDER[scope]}


def text(name: str, scope: str) -> str:
    """What cause ``name`` means in ``scope``."""
    return CATALOGUE[name].texts[scope]
