"""The oracle contract: every oracle of the one registry, pair or n-contact, obeys the same rules.

Parametrised over ``dualgrasp.methods.registry.ORACLES`` (and a user's pair function behind its
adapter), so an oracle added there is held to these rules without a line of test:

- its declarations are complete and within the vocabulary (``dualgrasp.oracle``), the same keys
  for every oracle in ``dualgrasp methods --json``;
- every native status it can report has a neutral reading, and on real batches the verdict
  agrees with it: 1 or 0 exactly where the neutral status is ``ok`` (and, for n-contact
  oracles, where the grasp is within its declared domain), -1 elsewhere;
- its family's members are found by ``(family, backend)`` and agree with it.

The verdicts themselves are checked against independent values elsewhere (test_registry.py
for the pair methods against an independent two-sided test, test_grasps.py for the n-contact
oracles against hand-derived cases); here the point is that one set of rules binds them all.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from dualgrasp.compare.crosscheck import pair_facts
from dualgrasp.config import DEFAULT_BASE_HEIGHT, GRASP_BAND
from dualgrasp.geometry import contacts
from dualgrasp.geometry.pairs import PairBatch
from dualgrasp.grasps.base import GraspContext
from dualgrasp.grasps.cases import random_grasps
from dualgrasp.io.files import ContactPairs
from dualgrasp.methods import EvalContext, Method, MethodAdapter
from dualgrasp.methods.external import ExternalMethod
from dualgrasp.methods.grasp_external import ExternalGraspMethod, as_grasp_function
from dualgrasp.methods.registry import ORACLES, get_oracle, oracles_where, resolve, twin
from dualgrasp.oracle import CONES, CONTACT_MODELS, DECIDES, INPUTS, NEUTRAL_STATUSES, TIERS, Oracle


def _line_test(p1, n1, p2, n2, mu):
    d = p2 - p1  # an independent sign-blind line test: the chord inside both double cones
    inside = lambda n, f: abs(f[0] * n[1] - f[1] * n[0]) < mu * abs(f @ n)  # noqa: E731
    return bool(inside(n1, d) and inside(n2, d))


def _moody(points, normals, mu):
    # a user's n-contact function with every outcome: raises (n = 4), no answer (n = 3), a
    # verdict (n = 2: the chord inside both cones, squeezing)
    if len(points) == 4:
        raise RuntimeError("not for four")
    if len(points) == 3:
        return None
    d = (points[1] - points[0]) / np.linalg.norm(points[1] - points[0])
    return bool(
        d @ normals[0] > math.cos(math.atan(mu)) and -d @ normals[1] > math.cos(math.atan(mu))
    )


EXTERNAL = ExternalMethod(MethodAdapter(_line_test, name="line_test"))
EXTERNAL_GRASP = ExternalGraspMethod(as_grasp_function(_moody, "moody"))
ALL: list[Oracle] = [*ORACLES, EXTERNAL, EXTERNAL_GRASP]


def ids(o: Oracle) -> str:
    return f"{o.input}:{o.name}"


# ---- declarations ---------------------------------------------------------------------
def test_keys_are_unique_and_inputs_known():
    keys = [o.key for o in ORACLES]
    assert len(set(keys)) == len(keys) == 17
    assert {o.input for o in ORACLES} == set(INPUTS)
    assert all(get_oracle(o.name, o.input) is o for o in ORACLES)


@pytest.mark.parametrize("oracle", ALL, ids=ids)
def test_declarations(oracle: Oracle):
    caps = oracle.capabilities
    assert oracle.name and oracle.description and oracle.family
    assert oracle.input in INPUTS and oracle.tier in TIERS
    assert oracle.backend in (None, "direct", "cvxpy")
    assert set(caps.decides) <= set(DECIDES) and set(caps.contact_models) <= set(CONTACT_MODELS)
    assert set(caps.cones) <= set(CONES) and set(caps.dims) <= {2, 3}
    assert caps.modes and set(caps.modes) <= {"any", "squeeze", "spread"}
    if oracle.input == "pairs":
        assert caps.dims == (2,) and caps.contacts == (2, 2)
    # every native status has a neutral reading, and exactly one status reads "ok" or more
    labels = oracle.status_labels
    assert labels and len(set(labels)) == len(labels)
    assert set(oracle.neutral_statuses) == set(labels)
    assert {oracle.neutral(s) for s in labels} <= set(NEUTRAL_STATUSES)
    assert "ok" in {oracle.neutral(s) for s in labels}
    assert oracle.installed()


def test_every_oracle_info_has_the_same_keys_and_is_json():
    infos = [o.oracle_info() for o in ALL]
    assert len({tuple(i) for i in infos}) == 1
    json.dumps(infos, allow_nan=False)


@pytest.mark.parametrize("oracle", ORACLES, ids=ids)
def test_twins_are_found_by_family_and_backend(oracle: Oracle):
    assert twin(oracle, oracle.backend or "direct") is oracle
    if oracle.backend is not None:
        other = twin(oracle, "cvxpy" if oracle.backend == "direct" else "direct")
        if other is None:  # a family may lack a member (lp_circumscribed has no cvxpy one)
            assert oracle.backend == "direct"
            assert resolve(oracle.name, input=oracle.input, backend="cvxpy") == [oracle.name]
            return
        assert other is not oracle
        assert (other.input, other.family, other.capabilities.cones) == (
            oracle.input, oracle.family, oracle.capabilities.cones,
        )  # fmt: skip
        assert twin(other, oracle.backend) is oracle


def test_resolution_is_one_rule_for_both_inputs():
    # --solver cvxpy swaps each direct solver oracle for its twin, on either input
    assert resolve("dual,lp,socp", backend="cvxpy") == ["dual", "lp_cvxpy", "socp_cvxpy"]
    assert resolve("hull,lp,socp", input="grasps", backend="cvxpy") == ["hull", "lp_cvxpy", "socp_cvxpy"]  # fmt: skip
    # lp_circumscribed has no cvxpy member: it stays, on its own backend
    assert resolve("lp_circumscribed", input="grasps", backend="cvxpy") == ["lp_circumscribed"]
    assert [o.name for o in oracles_where(input="grasps", cone="circumscribed")] == ["lp_circumscribed"]  # fmt: skip


# ---- verdicts read as the statuses say ------------------------------------------------
def _pair_context(batch: PairBatch, half_angle_deg: float, mode: str) -> EvalContext:
    theta = math.radians(half_angle_deg)
    facts, _, _ = pair_facts(batch, theta, mode, chunk=4096, workers=1, epsilon=False)
    return EvalContext(batch, theta, mode, DEFAULT_BASE_HEIGHT, facts, 4096, 1, {}, None)


def _pair_batches() -> list[tuple[PairBatch, float]]:
    # A square sampled with its corners (ill-posed pairs), a comb (non-convex: the literal
    # test's origin cases), explicit pairs with coincident contacts, and theta = 0.
    square = PairBatch.from_target("square", 12)
    comb = PairBatch.from_target("comb", 16)
    p = ContactPairs.from_arrays([[0.0, 0.5], [0.3, 0.0]], [[1.0, 0], [0, 1.0]], [[1.0, 0.5], [0.3, 0.0]], [[-1.0, 0], [0, 1.0]])  # fmt: skip
    explicit = PairBatch.from_target(p, 0)
    c = explicit.contacts
    flags = np.zeros(len(c), dtype=bool)
    flags[0] = True
    cornered = PairBatch(
        explicit.label, contacts.Contacts(c.s, c.p, c.n, flags), explicit.count, None,
        explicit.i_explicit, explicit.j_explicit, explicit.center, explicit.rho, explicit.source,
    )  # fmt: skip
    return [(square, 30.0), (comb, 20.0), (explicit, 25.0), (cornered, 25.0), (square, 0.0)]


def _check_neutral(oracle: Oracle, verdict, status_code, status, *, applies=None, corner=None):
    assert tuple(status) == oracle.status_labels
    assert verdict.dtype == np.int8 and set(np.unique(verdict)) <= {-1, 0, 1}
    assert np.all((status_code >= 0) & (status_code < len(status)))
    neutral = np.array(oracle.neutral_codes())[status_code.astype(np.intp)]
    ok = neutral == NEUTRAL_STATUSES.index("ok")
    if applies is not None:
        # off its domain an oracle says so: no verdict, status not_applicable
        assert np.all(neutral[~applies] == NEUTRAL_STATUSES.index("not_applicable"))
        ok &= applies
    if corner is not None:
        # The pair interface's rule (Method.evaluate): no verdict on a pair with a contact on
        # a corner, whatever the status; the programs solve those pairs (status Solved) and
        # then withhold the verdict.
        ok &= ~corner
    decided = verdict >= 0
    bad = np.flatnonzero(ok != decided)
    assert bad.size == 0, (
        f"{oracle.name}: {bad.size} verdicts disagree with their status, first: verdict "
        f"{verdict[bad[0]]}, status {status[int(status_code[bad[0]])]!r}"
    )
    return ok


@pytest.mark.parametrize("oracle", [o for o in ALL if o.input == "pairs"], ids=ids)
def test_pair_verdicts_read_as_their_statuses(oracle: Oracle):
    assert isinstance(oracle, Method)
    seen: set[str] = set()
    for batch, angle in _pair_batches():
        for mode in oracle.capabilities.modes:
            ctx = _pair_context(batch, angle, mode)
            out = oracle.evaluate(ctx)
            assert out.verdict.shape == (batch.count,)
            _check_neutral(
                oracle, out.verdict, out.status_code, out.status, corner=ctx.facts.corner
            )
            seen |= {oracle.neutral(out.status[int(k)]) for k in np.unique(out.status_code)}
    assert {"ok", "ill_posed"} <= seen  # the batches reach the decided and the ill-posed


def _grasp_batches(oracle: Oracle):
    caps = oracle.capabilities
    count = 12 if oracle.tier == "cvxpy" else 60
    for dim in caps.dims:
        for model in caps.contact_models:
            if dim == 2 and model == "soft":
                continue  # no torsion in the plane
            yield random_grasps(count, dim=dim, n_min=2, n_max=4, seed=dim, contact=model)


@pytest.mark.parametrize("oracle", [o for o in ALL if o.input == "grasps"], ids=ids)
def test_grasp_verdicts_read_as_their_statuses_and_domain(oracle: Oracle):
    lo, hi = oracle.capabilities.contacts
    seen: set[str] = set()
    for batch in _grasp_batches(oracle):
        out = oracle.evaluate(GraspContext(batch))
        assert out.verdict.shape == (batch.count,)
        caps = oracle.capabilities
        assert caps.supports(dim=batch.dim, contact_model=batch.contact)
        in_domain = np.array([caps.supports(contacts=int(n)) for n in batch.sizes])
        assert np.array_equal(
            in_domain, (batch.sizes >= lo) & (True if hi is None else batch.sizes <= hi)
        )
        # outside the declared contact counts: no verdict, by design (inside, the 3-D soft
        # line test may still not apply: it decides only where it is exact)
        assert not np.any(out.applies & ~in_domain)
        assert oracle.name == "closed_form" or out.applies.all()
        _check_neutral(oracle, out.verdict, out.status_code, out.status, applies=out.applies)
        seen |= {oracle.neutral(out.status[int(k)]) for k in np.unique(out.status_code)}
    if not oracle.builtin:
        assert seen == {"ok", "failed", "undecided"}  # the user's raises and Nones, named


@pytest.mark.parametrize(
    "oracle", [o for o in ORACLES if o.input == "grasps" and o.backend == "direct"], ids=ids
)
def test_grasp_oracles_agree_with_their_cvxpy_twin_off_the_boundary(oracle: Oracle):
    other = twin(oracle, "cvxpy")
    if other is None:
        pytest.skip(f"{oracle.name} has no cvxpy member")
    batch = random_grasps(25, dim=3, n_min=2, n_max=4, seed=7, contact="soft")
    a = oracle.evaluate(GraspContext(batch))
    b = other.evaluate(GraspContext(batch))
    clear = (np.abs(a.value) > GRASP_BAND) & (a.verdict >= 0) & (b.verdict >= 0)
    assert clear.sum() >= 15
    assert np.array_equal(a.verdict[clear], b.verdict[clear])
