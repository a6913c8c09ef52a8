"""The cross-checker: agreement on convex shapes, `orientation` on non-convex ones, and a
cause for every disagreement (docs/method.md#causes)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from dualgrasp import closure
from dualgrasp.compare.crosscheck import CAUSES, crosscheck, resolve_methods
from dualgrasp.geometry import shapes
from dualgrasp.io.files import ContactPairs


def random_convex_polygon(seed: int, k: int = 9):
    rng = np.random.default_rng(seed)
    ang = np.sort(rng.uniform(0, 2 * np.pi, k))
    pts = np.stack([3 * np.cos(ang), 2 * np.sin(ang)], 1) * rng.uniform(0.8, 1.2, (k, 1))
    from scipy.spatial import ConvexHull

    hull = ConvexHull(pts)
    return shapes.polygon(pts[hull.vertices], name=f"convex-{seed}")


CONVEX = [shapes.builtin("paper-quadrangle"), shapes.builtin("ellipse"), random_convex_polygon(7)]


#: Each shape at each angle; the default tier runs the diagonal (every shape once, every
#: angle once), the slow tier the rest.
CONVEX_CASES = [
    pytest.param(deg, shape, id=f"{deg}-{shape.name}", marks=() if a == b else pytest.mark.slow)
    for a, deg in enumerate([20.0, 30.0, 60.0])
    for b, shape in enumerate(CONVEX)
]


@pytest.mark.parametrize("deg, shape", CONVEX_CASES)
def test_convex_shapes_every_method_agrees_outside_the_band(shape, deg):
    cc = crosscheck(shape, deg, samples=200)
    assert cc.pairs == 200 * 199
    assert cc.unexplained == 0
    outside = np.abs(cc.margin_rad) >= cc.band
    ref = cc.methods["closed_form"].verdict
    for name, mv in cc.methods.items():
        assert np.array_equal(mv.verdict[outside], ref[outside]), name
    # Nothing but boundary pairs may be flagged on a convex shape.
    assert set(c for c in cc.cause_names() if c) <= {"boundary"}
    assert 0 < (ref == 1).sum() < cc.pairs


@pytest.mark.parametrize("name", ["L-shape", "comb", "star"])
@pytest.mark.parametrize("deg", [20.0, 45.0, 60.0])
def test_non_convex_dual_differences_are_orientation(name, deg):
    cc = crosscheck(name, deg, samples=120)
    assert cc.unexplained == 0
    outside = np.abs(cc.margin_rad) >= cc.band
    ref = cc.methods["closed_form"].verdict
    for prog in ("lp", "socp"):
        assert np.array_equal(cc.methods[prog].verdict[outside], ref[outside]), prog
    d = cc.methods["dual"].verdict
    differ = (d != ref) & outside
    causes = np.array(cc.cause_names(), dtype=object)
    assert set(causes[differ]) <= {"orientation"}
    if name != "star" or deg > 40:
        assert differ.any()  # these shapes do have mixed pairs at these angles
    # Each orientation pair: the line is inside both double cones, the fingers would pull.
    o = causes == "orientation"
    assert (cc.dual_margin_rad[o] > -cc.band).all() and (cc.margin_rad[o] < -cc.band).all()


def test_non_convex_cvxpy_path_equals_closed_form():
    cc = crosscheck("comb", 30.0, samples=40, backend="both")
    with pytest.warns(DeprecationWarning, match="backend"):
        old = crosscheck("comb", 30.0, samples=10, methods="lp", solver="cvxpy")
    assert list(old.methods) == ["lp_cvxpy"]
    assert set(cc.methods) == {
        "dual",
        "dual_projective",
        "closed_form",
        "lp",
        "socp",
        "lp_cvxpy",
        "socp_cvxpy",
    }
    outside = np.abs(cc.margin_rad) >= cc.band
    ref = cc.methods["closed_form"].verdict
    for name in ("lp", "socp", "lp_cvxpy", "socp_cvxpy"):
        assert np.array_equal(cc.methods[name].verdict[outside], ref[outside]), name
    assert cc.unexplained == 0


def test_squeeze_mode_turns_spread_pairs_into_orientation():
    any_ = crosscheck("comb", 30.0, samples=120)
    sq = crosscheck("comb", 30.0, samples=120, mode="squeeze")
    spread_pairs = (np.minimum(any_.margin_rad, 1) > any_.band) & (sq.margin_rad < -sq.band)
    assert spread_pairs.any()
    causes = np.array(sq.cause_names(), dtype=object)
    assert set(causes[spread_pairs]) == {"orientation"}
    assert sq.causes()["orientation"] > any_.causes()["orientation"]
    assert sq.unexplained == 0


def test_max_iter_one_makes_verdicts_inconclusive_never_yes_or_no():
    cc = crosscheck(
        "paper-quadrangle",
        30.0,
        samples=30,
        methods=["closed_form", "lp", "socp"],
        solver_options={"max_iter": 1},
    )
    for name in ("lp", "socp"):
        v = cc.methods[name].verdict
        assert (v == closure.UNDECIDED).all(), name
    assert cc.causes()["inconclusive"] == cc.pairs
    assert cc.unexplained == 0


def test_frictionless_is_degenerate_not_an_error():
    cc = crosscheck("square", 0.0, samples=20)
    assert cc.causes()["degenerate"] == cc.pairs
    for mv in cc.methods.values():
        assert (mv.verdict == closure.UNDECIDED).all(), mv.name


def test_coincident_contacts_are_degenerate():
    p = ContactPairs.from_arrays(
        [[0, 0], [0, 0]], [[1, 0], [1, 0]], [[0, 0], [2, 0]], [[-1, 0], [-1, 0]]
    )
    cc = crosscheck(p, 30.0)
    assert cc.cause_names() == ["degenerate", None]
    assert cc.methods["socp"].verdict.tolist()[1] == 1


def test_reference_pairs_all_methods_match_the_independent_margins(reference_dir):
    import csv

    rows = list(csv.DictReader(open(reference_dir / "l-shape-pairs.csv")))
    a = np.array([[float(r[k]) for k in ("x1", "y1", "nx1", "ny1", "x2", "y2", "nx2", "ny2", "half_angle_deg", "squeeze_margin_rad", "spread_margin_rad", "dual_margin_rad")] for r in rows])  # fmt: skip
    for deg in (20.0, 45.0):
        k = a[:, 8] == deg
        pairs = ContactPairs.from_arrays(a[k, 0:2], a[k, 2:4], a[k, 4:6], a[k, 6:8])
        cc = crosscheck(pairs, deg)
        fc = np.maximum(a[k, 9], a[k, 10])
        assert cc.margin_rad == pytest.approx(fc, abs=1e-9)
        for name in ("closed_form", "lp", "socp"):
            assert np.array_equal(cc.methods[name].verdict == 1, fc > 0), name
        assert np.array_equal(cc.methods["dual"].verdict == 1, a[k, 11] > 0)
        causes = np.array(cc.cause_names(), dtype=object)
        mixed = (a[k, 11] > 0) & (fc < 0)
        assert set(causes[mixed]) <= {"orientation"} and cc.unexplained == 0


def test_resolve_methods_names():
    assert resolve_methods("dual,socp", "both") == ["dual", "socp", "socp_cvxpy"]
    with pytest.raises(Exception, match="unknown method"):
        resolve_methods("dual,magic")


def test_json_document_has_the_documented_keys():
    d = crosscheck("L-shape", 45.0, samples=30).to_dict(per_pair=True)
    for key in (
        "half_angle_deg",
        "mode",
        "pairs",
        "methods",
        "agreement",
        "causes",
        "unexplained",
        "disagreements",
        "seconds",
        "results",
    ):
        assert key in d
    assert set(d["causes"]) == set(CAUSES)
    dis = d["disagreements"][0]
    for key in ("i", "j", "s1", "s2", "verdicts", "margin_rad", "cause"):
        assert key in dis
    assert len(d["results"]) == d["pairs"] == 870
    assert d["agreement"]["dual"]["dual"] == 1.0
    assert math.isclose(sum(d["methods"]["lp"].values()), 870)


def test_plot_and_frame_show_the_same_verdicts():
    import matplotlib

    matplotlib.use("Agg")
    cc = crosscheck("L-shape", 45.0, samples=30, methods=["dual", "closed_form"])
    ax = cc.plot("dual", perimeter=8.0)
    img = ax.get_images()[0].get_array()
    # The map's cell (s1 index, s2 index) is the verdict + 1 (transposed for the image).
    k = 5
    assert img[cc.j[k], cc.i[k]] == cc.methods["dual"].verdict[k] + 1
    with pytest.raises(Exception, match="no method"):
        cc.plot("socp")
    pd = pytest.importorskip("pandas")
    frame = cc.to_frame()
    assert len(frame) == cc.pairs and list(frame["dual"]) == list(cc.methods["dual"].verdict == 1)
    assert (frame["cause"] == "orientation").sum() == cc.causes()["orientation"]
    assert isinstance(frame, pd.DataFrame)


def test_sizes_that_cannot_fit_are_refused_up_front(cli):
    r = cli("check", "square", "--angle", "30", "--samples", "100000")
    assert r.returncode == 2 and "use at most 12,247 samples" in r.stderr
    # The memory the run would need: 9,999,900,000 pairs x 34 bytes (the five default
    # methods, no epsilon: 3 + 3 x 3 + 2 x 11) = 317 GiB.
    assert re.search(
        r"9,999,900,000 ordered pairs, about 31[67][.\d]* GB of per-pair results", r.stderr
    )
    assert len(r.stderr.strip().splitlines()) == 1
    r2 = cli("gsi", "square", "--angle", "30", "--all-pairs", "--samples", "50000")
    assert r2.returncode == 2 and "at most" in r2.stderr and "samples" in r2.stderr


def test_all_pairs_results_keep_a_few_bytes_a_pair_and_compute_the_rest():
    # Issue 19: two methods keep at most 16 bytes a pair; the indices, arc lengths and
    # margins are computed when read, equal to an independent gather and closed_form.
    from dualgrasp.geometry import contacts

    cc = crosscheck("L-shape", 30.0, samples=120, methods="dual,closed_form")
    assert cc.nbytes() / cc.pairs <= 16
    assert crosscheck("L-shape", 30.0, samples=120, methods="dual,closed_form", epsilon=False).nbytes() / cc.pairs <= 8  # fmt: skip
    i, j = contacts.all_pairs(120)
    assert np.array_equal(np.asarray(cc.i), i) and np.array_equal(np.asarray(cc.j), j)
    k = np.array([0, 7, 14279, 9000])
    assert cc.i[k].tolist() == i[k].tolist() and int(cc.j[7]) == int(j[7])
    shape = cc.batch.contacts
    assert np.array_equal(np.asarray(cc.s2), shape.s[j])
    ref = closure.closed_form(
        *shape.gather(i, j), math.radians(30.0), cc.batch.center, cc.batch.rho
    )
    assert np.array_equal(np.asarray(cc.margin_rad), ref.margin, equal_nan=True)
    assert np.array_equal(cc.dual_margin_rad[k], ref.dual_margin[k], equal_nan=True)
    assert np.array_equal(cc.methods["closed_form"].verdict, ref.verdict)
    import pickle

    again = pickle.loads(pickle.dumps(cc))  # the computed columns travel (to Dask, joblib)
    assert np.array_equal(np.asarray(again.margin_rad), ref.margin, equal_nan=True)
    assert again.i[k].tolist() == i[k].tolist()


def test_closed_form_statuses_put_degenerate_before_corner():
    # One byte a pair (issue 19), the codes as before: degenerate (1) wins over corner (2).
    from dualgrasp.compare.crosscheck import pair_facts
    from dualgrasp.geometry.contacts import Contacts
    from dualgrasp.geometry.pairs import PairBatch
    from dualgrasp.methods import get_method
    from dualgrasp.methods.base import EvalContext

    p = np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [0.0, 0.5], [1.0, 0.5]])
    n = np.array([[1.0, 0.0], [1.0, 0.0], [-1.0, 0.0], [1.0, 0.0], [-1.0, 0.0]])
    c = Contacts(np.full(5, np.nan), p, n, np.array([True, False, False, False, False]))
    i, j = (
        np.array([0, 0, 1, 3]),
        np.array([1, 2, 1, 4]),
    )  # corner+coincident, corner, coincident, ok
    batch = PairBatch("t", c, 4, None, i, j, np.zeros((4, 2)), np.ones(4), {})
    facts, _, _ = pair_facts(batch, 0.3, "any", chunk=2, workers=1, epsilon=False)
    mv = get_method("closed_form").evaluate(EvalContext(batch, 0.3, "any", 5.0, facts, 2, 1))
    assert mv.status_code.tolist() == [1, 2, 1, 0] and mv.status_code.dtype == np.uint8
    assert mv.verdict.tolist() == [-1, -1, -1, 1]


def test_the_reference_of_the_maps_is_the_closed_form_else_a_force_closure_oracle():
    from dualgrasp import crosscheck as run

    assert (
        run("square", 30, samples=8, methods="dual,lp,closed_form").reference_method()
        == "closed_form"
    )
    # no closed form: the first built-in force-closure method (dual is sign-blind)
    assert run("square", 30, samples=8, methods="dual,socp,lp").reference_method() == "socp"
    assert run("square", 30, samples=8, methods="dual,dual_projective").reference_method() == "dual"
