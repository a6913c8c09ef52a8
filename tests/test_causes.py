"""The one cause catalogue: every classifier's causes, texts and colours come from it."""

from __future__ import annotations

import pytest

from dualgrasp import causes
from dualgrasp.compare.classify import CAUSE_COLOURS, CAUSE_TEXT, CAUSES
from dualgrasp.grasps.classify import GRASP_CAUSES
from dualgrasp.mesh.causes import MESH_CAUSE_COLOURS, MESH_CAUSES
from dualgrasp.report.mesh import MESH_CAUSE_TEXT, mesh_glossary


def test_each_classifier_tries_the_causes_in_the_documented_order():
    # the orders of precedence of docs/method.md#causes, #n-contact-causes and #meshes (the
    # JSON's cause indices are positions in them, and the verdict digests hash those)
    assert CAUSES == ("corner", "degenerate", "boundary", "inconclusive", "origin", "orientation", "unexplained")  # fmt: skip
    assert GRASP_CAUSES == ("rank", "inconclusive", "boundary", "linearisation", "unexplained")
    assert MESH_CAUSES == ("section", "degenerate", "boundary", "out-of-plane", "torsion", "corner", "origin", "inconclusive", "linearisation", "unexplained")  # fmt: skip


@pytest.mark.parametrize("scope", causes.SCOPES)
def test_every_cause_of_a_scope_has_its_text_and_colour(scope):
    for name in causes.causes_of(scope):
        c = causes.CATALOGUE[name]
        assert scope in c.scopes
        assert len(causes.text(name, scope)) > 30
        assert c.colour.startswith("#") and len(c.colour) == 7
    assert causes.ORDER[scope][-1] == "unexplained"  # a bug is what nothing else explains


def test_a_cause_is_one_colour_everywhere_and_the_reports_read_the_catalogue():
    for name, colour in {**CAUSE_COLOURS, **MESH_CAUSE_COLOURS}.items():
        assert colour == causes.CATALOGUE[name].colour
    assert set(CAUSE_TEXT) == set(CAUSES) and set(MESH_CAUSE_TEXT) == set(MESH_CAUSES)
    g = mesh_glossary(["dual"])
    assert g["causes"]["torsion"]["text"] == causes.text("torsion", "mesh")
    # the same word may mean a scope's own thing: "boundary" for pairs is the angular band
    assert "angular margin" in causes.text("boundary", "pairs")
    assert "angular margin" not in causes.text("boundary", "mesh")
