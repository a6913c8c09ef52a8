"""dualgrasp.testing: the assertion, the pytest plugin and the hypothesis strategies, as a
user's test suite meets them."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings

from dualgrasp.errors import InputError
from dualgrasp.geometry import shapes
from dualgrasp.testing import MethodsDisagree, assert_methods_agree, strategies

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "test_my_grasps.py"


def _pytest(cwd: Path, *args: str, quiet: bool = True) -> subprocess.CompletedProcess[str]:
    # A user's run is no xdist worker (pytest-benchmark warns in one: an error under -W error).
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTEST_XDIST")}
    return subprocess.run(
        [sys.executable, "-m", "pytest", *(["-q"] if quiet else []), "-p", "no:cacheprovider", *args],
        capture_output=True, text=True, cwd=cwd, timeout=300, env=env,
    )  # fmt: skip


# ---- the example a user copies ----------------------------------------------------------


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_the_example_file_passes_when_copied_into_a_fresh_directory(tmp_path):
    """As a user runs it, with every warning an error (issue 26: the plugin's own fixture
    called crosscheck's deprecated ``solver=``, 1 of 9 tests failed under -W error)."""
    shutil.copy(EXAMPLE, tmp_path / EXAMPLE.name)
    r = _pytest(tmp_path, "-W", "error", EXAMPLE.name)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    assert "11 passed" in r.stdout and "failed" not in r.stdout


# ---- assert_methods_agree ------------------------------------------------------------------


def test_strict_on_the_comb_fails_and_names_orientation():
    with pytest.raises(AssertionError) as info:
        assert_methods_agree("comb", 30, strict=True)
    message = str(info.value)
    assert "orientation" in message
    assert message.startswith("methods disagree on comb at 30 deg (mode any, 100 samples)")
    assert "pair (" in message and "dual=Y" in message and "closed_form=n" in message
    assert "strict=False would pass" in message
    assert isinstance(info.value, MethodsDisagree) and info.value.crosscheck.pairs == 9900


def test_not_strict_on_the_comb_passes_explained_causes():
    cc = assert_methods_agree("comb", 30, samples=60)
    assert cc.unexplained == 0 and cc.causes()["orientation"] > 0


def test_unexplained_disagreements_fail_even_when_not_strict():
    from faulty import under

    message = under(
        "half-angle-as-full",
        """
        import json
        from dualgrasp.testing import assert_methods_agree
        try:
            assert_methods_agree("paper-quadrangle", 30, samples=40, methods="dual,closed_form")
        except AssertionError as exc:
            print(json.dumps(str(exc)))
    """,
    )
    assert "unexplained" in message and "only unexplained ones fail" in message
    lines = message.splitlines()
    assert len([x for x in lines if x.startswith("  pair (")]) == 10 and "more" in lines[-1]


def test_a_shape_file_path_and_a_shape_are_accepted(tmp_path):
    path = tmp_path / "part.json"
    path.write_text(json.dumps({"kind": "polygon", "vertices": [[0, 0], [3, 0], [3, 2], [0, 2]]}))
    a = assert_methods_agree(str(path), 25, samples=30, strict=True)
    b = assert_methods_agree(path, 25, samples=30, strict=True)
    c = assert_methods_agree(shapes.polygon([[0, 0], [3, 0], [3, 2], [0, 2]]), 25, samples=30)
    assert a.pairs == b.pairs == c.pairs == 870
    with pytest.raises(InputError, match="no built-in shape or file"):
        assert_methods_agree(str(tmp_path / "missing.json"), 25)


# ---- the plugin ----------------------------------------------------------------------------


def test_plugin_import_stays_light():
    code = (
        "import sys, dualgrasp.testing.plugin, dualgrasp.testing; "
        "print(sorted(m for m in ('cvxpy', 'matplotlib', 'hypothesis') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.stdout.strip() == "[]", out.stderr


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_plugin_options_marker_and_fixtures(tmp_path):
    (tmp_path / "test_user.py").write_text(
        textwrap.dedent(
            """
            import pytest

            def test_options(dualgrasp_options, dualgrasp_crosscheck):
                assert dualgrasp_options.samples == 30 and dualgrasp_options.strict
                cc = dualgrasp_crosscheck("square", 20, methods="dual,closed_form")
                assert cc.pairs == 30 * 29 and cc.mode == "squeeze"

            @pytest.mark.dualgrasp(samples=12, strict=False)
            def test_marker(dualgrasp_options, dualgrasp_assert_agree, dualgrasp_shape):
                assert dualgrasp_options.samples == 12
                shape = dualgrasp_shape({"kind": "ellipse", "a": 2, "b": 1})
                assert dualgrasp_assert_agree(shape, 30).pairs == 132
                assert dualgrasp_assert_agree("comb", 30).causes()["orientation"] > 0

            def test_strict_option_reaches_the_assertion(dualgrasp_assert_agree):
                with pytest.raises(AssertionError, match="orientation"):
                    dualgrasp_assert_agree("comb", 30, mode="any")
            """
        )
    )
    r = _pytest(tmp_path, "--dualgrasp-samples", "30", "--dualgrasp-strict", "--dualgrasp-mode", "squeeze", quiet=False)  # fmt: skip
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    assert "3 passed" in r.stdout
    assert "dualgrasp: {'samples': 30" in r.stdout  # the report header names the settings


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_plugin_documents_its_fixtures_and_options(tmp_path):
    r = _pytest(tmp_path, "--fixtures")
    for name in ("dualgrasp_shape", "dualgrasp_crosscheck", "dualgrasp_assert_agree", "dualgrasp_options"):  # fmt: skip
        assert name in r.stdout
    assert "Factory: ``dualgrasp_shape(spec)``" in r.stdout
    h = _pytest(tmp_path, "--help")
    for opt in ("--dualgrasp-samples", "--dualgrasp-mode", "--dualgrasp-strict", "--dualgrasp-solver"):  # fmt: skip
        assert opt in h.stdout
    bad = _pytest(tmp_path, "--dualgrasp-samples", "1")
    assert bad.returncode != 0 and "need at least 2 samples" in bad.stderr


# ---- strategies ------------------------------------------------------------------------------


@settings(max_examples=25, deadline=None, derandomize=True)
@given(shape=strategies.grasp_shapes())
def test_every_shape_strategy_yields_a_valid_ccw_shape(shape):
    assert shape.area > 0 and shape.perimeter > 0
    if shape.kind == "polygon" and shape.name in ("convex", "regular-3"):
        assert shape.convex


@settings(max_examples=15, deadline=None, derandomize=True)
@given(shape=strategies.convex_polygons(), angle=strategies.half_angles(1, 80))
def test_convex_polygons_have_only_boundary_disagreements(shape, angle):
    assert shape.convex
    cc = assert_methods_agree(shape, angle, samples=24, methods="dual,dual_projective,closed_form")
    assert {c for c in cc.cause_names() if c} <= {"boundary"}


@settings(max_examples=15, deadline=None, derandomize=True)
@given(pairs=strategies.contact_pairs(shapes.builtin("L-shape"), max_size=10))
def test_contact_pairs_on_a_shape_lie_on_it(pairs):
    shape = shapes.builtin("L-shape")
    for p in (pairs.p1, pairs.p2):
        # Every point is on the contour: within rounding of one of its edges.
        v = shape.vertices
        a, b = v, np.roll(v, -1, axis=0)
        t = np.clip(np.einsum("mkd,kd->mk", p[:, None, :] - a, b - a) / np.sum((b - a) ** 2, 1), 0, 1)  # fmt: skip
        d = np.linalg.norm(p[:, None, :] - (a + t[..., None] * (b - a)), axis=2).min(axis=1)
        assert np.all(d < 1e-9)
    assert np.allclose(np.hypot(*pairs.n1.T), 1.0)


@settings(max_examples=10, deadline=None, derandomize=True)
@given(pairs=strategies.contact_pairs(max_size=8), angle=strategies.half_angles())
def test_free_contact_pairs_cross_check_without_unexplained(pairs, angle):
    assert_methods_agree(pairs, angle)


def test_strategies_are_reachable_from_dualgrasp_testing_and_reject_bad_arguments():
    import dualgrasp.testing as t

    assert t.convex_polygons is strategies.convex_polygons
    assert "contact_pairs" in dir(t)
    with pytest.raises(ValueError, match="unknown shape kind"):
        strategies.grasp_shapes(["blob"])
    with pytest.raises(ValueError):
        strategies.half_angles(10, 95)
    with pytest.raises(AttributeError):
        t.no_such_strategy  # noqa: B018
