"""The method contract: every registered method (and an external one) obeys the same rules.

Parametrised over the registry, so a method added there is held to these rules without a
line of test: int8 verdicts of shape (M,), undecided on corner and degenerate pairs, M = 0
works, and on convex shapes the verdict equals the sign of the closed-form margin it
decides (force closure in the mode, or the sign-blind line test) outside the band.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dualgrasp.compare.classify import classify
from dualgrasp.compare.crosscheck import pair_facts, resolve_methods
from dualgrasp.config import DEFAULT_BAND, DEFAULT_BASE_HEIGHT, Verdict
from dualgrasp.geometry import contacts
from dualgrasp.geometry.pairs import PairBatch
from dualgrasp.io.files import ContactPairs
from dualgrasp.methods import BUILTIN, REGISTRY, EvalContext, Method, MethodAdapter
from dualgrasp.methods.external import ExternalMethod


def two_sided(p1, n1, p2, n2, mu):
    """An independent two-sided Nguyen test written here: the chord inside both cones."""
    d = p2 - p1

    def inside(n, f):
        return abs(f[0] * n[1] - f[1] * n[0]) < mu * (f @ n)

    return bool((inside(n1, d) and inside(n2, -d)) or (inside(n1, -d) and inside(n2, d)))


EXTERNAL = ExternalMethod(MethodAdapter(two_sided, name="two_sided"))
ALL: list[Method] = [*BUILTIN, EXTERNAL]


def context(batch: PairBatch, half_angle_deg: float, mode: str = "any") -> EvalContext:
    theta = math.radians(half_angle_deg)
    facts, _, _ = pair_facts(batch, theta, mode, chunk=4096, workers=1, epsilon=False)
    return EvalContext(batch, theta, mode, DEFAULT_BASE_HEIGHT, facts, 4096, 1, {}, None)


def explicit_batch(p1, n1, p2, n2, corner=None) -> PairBatch:
    batch = PairBatch.from_target(ContactPairs.from_arrays(p1, n1, p2, n2), 0)
    if corner is None:
        return batch
    c = batch.contacts
    flags = np.zeros(len(c), dtype=bool)
    flags[np.asarray(corner, dtype=np.intp)] = True
    return PairBatch(
        batch.label, contacts.Contacts(c.s, c.p, c.n, flags), batch.count, None,
        batch.i_explicit, batch.j_explicit, batch.center, batch.rho, batch.source,
    )  # fmt: skip


def ids(m: Method) -> str:
    return m.name


def test_registry_names_are_unique_and_every_method_declares_itself():
    assert len(REGISTRY) == len(BUILTIN)
    for m in ALL:
        assert m.name and m.description
        assert m.decides in ("sign_blind", "force_closure")
        assert m.tier in ("fast", "solver", "cvxpy", "external")
        assert set(m.modes) <= {"any", "squeeze", "spread"} and m.modes
        assert m.status_labels and len(set(m.status_labels)) == len(m.status_labels)
    assert [m.name for m in BUILTIN if m.default] == list(resolve_methods(None))


@pytest.mark.parametrize("method", ALL, ids=ids)
def test_empty_batch(method: Method):
    batch = explicit_batch(np.empty((0, 2)), np.empty((0, 2)), np.empty((0, 2)), np.empty((0, 2)))
    out = method.evaluate(context(batch, 30.0))
    assert out.verdict.dtype == np.int8 and out.verdict.shape == (0,)
    assert out.value.shape == (0,) and out.status_code.shape == (0,)


@pytest.mark.parametrize("method", ALL, ids=ids)
def test_corner_and_degenerate_pairs_are_undecided(method: Method):
    # pair 0: a clear antipodal squeeze across a unit square (force closure at 30 deg);
    # pair 1: the same with its first contact flagged as a corner; pair 2: coincident contacts.
    p1 = [[0.0, 0.5], [0.0, 0.5], [0.3, 0.0]]
    n1 = [[1.0, 0.0], [1.0, 0.0], [0.0, 1.0]]
    p2 = [[1.0, 0.5], [1.0, 0.5], [0.3, 0.0]]
    n2 = [[-1.0, 0.0], [-1.0, 0.0], [0.0, 1.0]]
    batch = explicit_batch(p1, n1, p2, n2, corner=[2])  # contact 2 is pair 1's first
    out = method.evaluate(context(batch, 30.0))
    assert out.verdict.dtype == np.int8 and out.verdict.shape == (3,)
    assert out.verdict.tolist() == [Verdict.CLOSURE, Verdict.UNDECIDED, Verdict.UNDECIDED]
    assert np.all((out.status_code >= 0) & (out.status_code < len(out.status)))


@pytest.mark.parametrize("method", ALL, ids=ids)
def test_frictionless_pairs_are_undecided(method: Method):
    batch = explicit_batch([[0.0, 0.5]], [[1.0, 0.0]], [[1.0, 0.5]], [[-1.0, 0.0]])
    out = method.evaluate(context(batch, 0.0))
    assert out.verdict.tolist() == [Verdict.UNDECIDED]


@pytest.mark.parametrize("shape", ["square", "ellipse", "hexagon"])
@pytest.mark.parametrize("method", ALL, ids=ids)
def test_agrees_with_the_closed_form_outside_the_band_on_convex_shapes(method: Method, shape):
    samples = 12 if method.tier in ("cvxpy", "external") else 24
    for mode in method.modes:
        batch = PairBatch.from_target(shape, samples)
        ctx = context(batch, 25.0, mode)
        out = method.evaluate(ctx)
        margin = ctx.facts.dual_margin if method.sign_blind else ctx.facts.margin
        clear = np.abs(margin) > DEFAULT_BAND
        assert clear.sum() > 0.9 * batch.count
        want = (margin > 0).astype(np.int8)
        bad = np.flatnonzero(clear & (out.verdict != want))
        assert bad.size == 0, f"{method.name} {mode}: {bad.size} pairs differ, first {bad[:5]}"


def test_classifier_reads_properties_not_names():
    """A renamed copy of a method is classified exactly as the original."""
    batch = PairBatch.from_target("comb", 30)
    ctx = context(batch, 30.0)

    class Renamed(type(REGISTRY["dual"])):  # type: ignore[misc]
        name = "renamed_dual"

    runs = [(REGISTRY[n], REGISTRY[n].evaluate(ctx)) for n in ("dual", "closed_form")]
    renamed = [(Renamed(), runs[0][1]), runs[1]]
    f = ctx.facts
    a = classify(runs, f.margin, f.dual_margin, f.degenerate, f.corner, DEFAULT_BAND)
    b = classify(renamed, f.margin, f.dual_margin, f.degenerate, f.corner, DEFAULT_BAND)
    assert np.array_equal(a, b) and np.count_nonzero(a >= 0) > 0


def test_methods_command_lists_the_registry(cli):
    r = cli("methods", "--json")
    assert r.returncode == 0
    rows = r.json()["methods"]
    assert [row["name"] for row in rows] == list(REGISTRY)
    assert {row["name"]: row["decides"] for row in rows}["dual"] == "sign_blind"
