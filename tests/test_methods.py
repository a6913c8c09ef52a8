"""External methods: adapters, calling conventions, errors per pair, loading by name."""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import dualgrasp
from dualgrasp.compare.crosscheck import CAUSES, crosscheck, split_methods
from dualgrasp.errors import InputError
from dualgrasp.io.files import ContactPairs
from dualgrasp.methods.external import (
    ENTRY_POINT_GROUP,
    MethodAdapter,
    as_adapter,
    available_entry_points,
    load_method,
)


def strict_two_sided(p1, n1, p2, n2, mu):
    """A correct per-pair test (inward normals)."""
    d = np.asarray(p2, float) - np.asarray(p1, float)

    def inside(n, f):
        return abs(f[0] * n[1] - f[1] * n[0]) < mu * (f[0] * n[0] + f[1] * n[1])

    return bool((inside(n1, d) and inside(n2, -d)) or (inside(n1, -d) and inside(n2, d)))


def vectorised_two_sided(p1, n1, p2, n2, mu):
    d = p2 - p1

    def inside(n, f):
        return np.abs(f[:, 0] * n[:, 1] - f[:, 1] * n[:, 0]) < mu * np.sum(f * n, axis=1)

    return (inside(n1, d) & inside(n2, -d)) | (inside(n1, -d) & inside(n2, d))


# Pairs on a unit square: straight across (closure), a pulling pair, a spread pair.
P1 = np.array([[0.0, 0.5], [0.0, 0.5], [0.0, 0.0]])
N1 = np.array([[1.0, 0.0], [1.0, 0.0], [-1.0, 0.0]])
P2 = np.array([[1.0, 0.5], [1.0, 0.5], [1.0, 0.0]])
N2 = np.array([[-1.0, 0.0], [1.0, 0.0], [1.0, 0.0]])
MU = 0.5
TRUTH = [1, 0, 1]


def test_per_pair_and_vectorised_functions_are_detected():
    a = MethodAdapter(strict_two_sided).evaluate(P1, N1, P2, N2, MU)
    assert a.verdict.tolist() == TRUTH and a.calls == "per-pair" and a.errors == 0
    b = MethodAdapter(vectorised_two_sided).evaluate(P1, N1, P2, N2, MU)
    assert b.verdict.tolist() == TRUTH and b.calls == "vectorized"
    c = MethodAdapter(vectorised_two_sided, vectorized=True).evaluate(P1, N1, P2, N2, MU)
    assert c.calls == "vectorized" and c.verdict.tolist() == TRUTH
    d = MethodAdapter(strict_two_sided, vectorized=False).evaluate(P1, N1, P2, N2, MU)
    assert d.calls == "per-pair" and d.verdict.tolist() == TRUTH
    assert a.name == "strict_two_sided" and a.value.tolist() == [1.0, 0.0, 1.0]


def test_a_per_pair_function_that_accepts_arrays_wrongly_is_called_per_pair():
    def sloppy(p1, n1, p2, n2, mu):
        d = p2 - p1  # on (M, 2) arrays np.linalg.norm is the whole matrix's norm
        return np.sum(d * n1, axis=-1) > 0.9 * np.linalg.norm(d)

    out = MethodAdapter(sloppy).evaluate(P1, N1, P2, N2, MU)
    assert out.calls == "per-pair"
    assert out.verdict.tolist() == [1, 1, 0]


def test_outward_normals_are_negated_and_3d_contacts_padded():
    seen = {}

    def outward_3d(p1, n1, p2, n2, mu):
        seen["shape"] = p1.shape
        assert p1[2] == 0.0 and n1[2] == 0.0
        return strict_two_sided(p1[:2], -n1[:2], p2[:2], -n2[:2], mu)

    out = MethodAdapter(outward_3d, normals="outward", dims=3).evaluate(P1, N1, P2, N2, MU)
    assert out.verdict.tolist() == TRUTH and seen["shape"] == (3,)

    # Declared outward, the function receives -n (vectorised here).
    def echo(p1, n1, p2, n2, mu):
        return np.asarray(n1)[:, 0] > 0

    assert MethodAdapter(echo, normals="outward").evaluate(P1, N1, P2, N2, MU).verdict.tolist() == [0, 0, 1]  # fmt: skip


def test_friction_argument_units():
    got = []

    def record(p1, n1, p2, n2, angle):
        got.append(angle)
        return True

    for unit, expected in (("mu", 1.0), ("rad", math.pi / 4), ("deg", 45.0)):
        got.clear()
        MethodAdapter(record, friction=unit, vectorized=False).evaluate(P1[:1], N1[:1], P2[:1], N2[:1], 1.0)  # fmt: skip
        assert got == [pytest.approx(expected)]


def test_metric_values_none_and_nan_are_undecided():
    def metric(p1, n1, p2, n2, mu):
        return np.array([0.25, -0.5, np.nan])

    out = MethodAdapter(metric, kind="metric", vectorized=True).evaluate(P1, N1, P2, N2, MU)
    assert out.verdict.tolist() == [1, 0, -1] and out.value[0] == 0.25 and out.errors == 0
    per_pair = MethodAdapter(lambda p1, *a: float(p1[1]) - 0.25, kind="metric")
    assert per_pair.evaluate(P1, N1, P2, N2, MU).verdict.tolist() == [1, 1, 0]
    none = MethodAdapter(lambda *a: None).evaluate(P1, N1, P2, N2, MU)
    assert none.verdict.tolist() == [-1, -1, -1] and none.errors == 0


def test_a_float_from_a_verdict_method_is_an_error_with_a_hint():
    out = MethodAdapter(lambda *a: 0.3).evaluate(P1, N1, P2, N2, MU)
    assert out.errors == 3 and (out.verdict == -1).all()
    assert "kind='metric'" in out.first_error


def test_exceptions_are_counted_per_pair_with_the_first_traceback():
    def fragile(p1, n1, p2, n2, mu):
        if p1[1] > 0.25:
            raise ZeroDivisionError("no pair above y = 0.25")
        return strict_two_sided(p1, n1, p2, n2, mu)

    out = MethodAdapter(fragile).evaluate(P1, N1, P2, N2, MU)
    assert out.errors == 2 and out.raised.tolist() == [True, True, False]
    assert out.verdict.tolist() == [-1, -1, 1]
    assert out.first_error_pair == 0
    assert out.first_error == "ZeroDivisionError: no pair above y = 0.25"
    assert "in fragile" in out.first_traceback and "_call_pair" not in out.first_traceback
    assert out.to_dict()["errors"] == 2


@pytest.mark.parametrize("declared", [True, None])
def test_a_vectorised_call_that_raises_falls_back_so_good_pairs_get_verdicts(declared):
    def picky(p1, n1, p2, n2, mu):
        if (p1[:, 1] > 0.25).any():
            raise ValueError("batch contains a pair above y = 0.25")
        return vectorised_two_sided(p1, n1, p2, n2, mu)

    rng = np.random.default_rng(3)
    k = rng.integers(0, 3, 200)
    out = MethodAdapter(picky, vectorized=declared).evaluate(P1[k], N1[k], P2[k], N2[k], MU)
    bad = k < 2
    assert out.errors == bad.sum() and np.array_equal(out.raised, bad)
    assert (out.verdict[~bad] == 1).all() and (out.verdict[bad] == -1).all()
    assert out.calls == "vectorized, then per-pair"
    assert "ValueError" in out.first_error


def test_adapter_validation():
    with pytest.raises(InputError, match="normals"):
        MethodAdapter(abs, normals="up")
    with pytest.raises(InputError, match="kind"):
        MethodAdapter(abs, kind="score")
    with pytest.raises(InputError, match="not callable"):
        MethodAdapter(3)
    with pytest.raises(InputError, match="name"):
        MethodAdapter(abs, name="has space")


def test_load_method_import_paths_and_options(tmp_path):
    a = load_method("math:hypot")
    assert (a.name, a.source, a.normals, a.dims, a.kind) == ("hypot", "math:hypot", "inward", 2, "verdict")  # fmt: skip
    b = load_method("h=os.path:join,outward,3d,metric,per-pair,deg")
    assert (b.name, b.normals, b.dims, b.kind, b.vectorized, b.friction) == ("h", "outward", 3, "metric", False, "deg")  # fmt: skip
    f = tmp_path / "my_grasp.py"
    f.write_text("def fc(p1, n1, p2, n2, mu):\n    return True\n")
    c = load_method(f"{f}:fc")
    assert c.name == "fc" and c.fn(None, None, None, None, 1.0) is True
    assert (
        load_method("dualgrasp.methods.external:MethodAdapter.with_options").name == "with_options"
    )


@pytest.mark.parametrize(
    "spec, message",
    [
        ("no_such_module_xyz:f", "cannot import module 'no_such_module_xyz'"),
        ("math:nothing", "has no attribute 'nothing'"),
        ("math:pi", "not a callable"),
        ("math:hypot,sideways", "unknown option 'sideways'"),
        # found by a hostile-input audit: both were taken, the last winning
        ("math:hypot,rad,deg", "options 'rad' and 'deg' contradict each other"),
        ("math:hypot,inward,outward", "options 'inward' and 'outward' contradict each other"),
        ("not_an_entry_point_xyz", "no method 'not_an_entry_point_xyz' in entry-point group"),
        ("/no/such/file.py:f", "no such file"),
        ("", "empty"),
    ],
)
def test_bad_specifications_are_one_line_input_errors(spec, message):
    with pytest.raises(InputError, match=message) as info:
        load_method(spec)
    assert "\n" not in str(info.value)


def test_split_methods_dict_and_list_semantics():
    names, ext = split_methods({"mine": strict_two_sided})
    assert names is None and list(ext) == ["mine"]
    names, ext = split_methods({"closed_form": None, "dual": True, "mine": strict_two_sided})
    assert names == ["closed_form", "dual"] and ext["mine"].fn is strict_two_sided
    names, ext = split_methods(["closed_form", strict_two_sided, "math:hypot"])
    assert names == ["closed_form"] and set(ext) == {"strict_two_sided", "hypot"}
    with pytest.raises(InputError, match="built-in"):
        split_methods({"dual": strict_two_sided})
    with pytest.raises(InputError, match="unknown built-in"):
        split_methods({"magic": None})
    with pytest.raises(InputError, match="two external methods"):
        split_methods([strict_two_sided, MethodAdapter(vectorised_two_sided, name="strict_two_sided")])  # fmt: skip
    assert as_adapter(MethodAdapter(abs, kind="metric"), "x").kind == "metric"


def test_top_level_crosscheck_is_the_function_and_import_stays_light():
    assert callable(dualgrasp.crosscheck) and dualgrasp.crosscheck is crosscheck
    code = (
        "import sys, dualgrasp, dualgrasp.compare.crosscheck; "
        "print(callable(dualgrasp.crosscheck), 'cvxpy' in sys.modules, 'matplotlib' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["True", "False", "False"]


def test_external_methods_do_not_touch_the_builtin_causes():
    plain = crosscheck("comb", 30.0, samples=60)
    cc = dualgrasp.crosscheck("comb", 30.0, samples=60, methods={"mine": strict_two_sided, "vec": vectorised_two_sided})  # fmt: skip
    assert list(cc.methods) == [*plain.methods, "mine", "vec"]
    assert cc.external == ("mine", "vec")
    assert np.array_equal(cc.cause, plain.cause) and cc.unexplained == 0
    assert cc.causes() == plain.causes() and set(cc.causes()) == set(CAUSES)
    ref = cc.methods["closed_form"].verdict
    assert np.array_equal(cc.methods["mine"].verdict, ref)
    d = cc.to_dict()
    assert d["methods"]["mine"] == plain.to_dict()["methods"]["closed_form"]
    assert d["external_methods"] == ["mine", "vec"]
    assert d["diagnosis"]["mine"]["pattern"] is None and d["diagnosis"]["mine"]["errors"] == 0
    json.dumps(d, allow_nan=False)
    assert plain.to_dict()["diagnosis"] == {}


def test_external_methods_on_explicit_contact_pairs():
    pairs = ContactPairs.from_arrays(P1, N1, P2, N2)
    cc = crosscheck(pairs, math.degrees(math.atan(MU)), methods={"mine": strict_two_sided})
    assert cc.methods["mine"].verdict.tolist() == TRUTH
    assert cc.diagnosis["mine"].pattern is None


# --------------------------------------------------------------------------------------
# Entry points: a package on the path with a .dist-info, as pip would leave it
# --------------------------------------------------------------------------------------

PLUGIN = textwrap.dedent(
    '''
    """A tiny third-party package publishing two methods."""
    from dualgrasp.methods.external import MethodAdapter


    def sign_blind(p1, n1, p2, n2, mu):
        dx, dy = p2[0] - p1[0], p2[1] - p1[1]
        return all(abs(dx * n[1] - dy * n[0]) < mu * abs(dx * n[0] + dy * n[1]) for n in (n1, n2))


    def _outward_squeeze(p1, n1, p2, n2, mu):
        d = p2 - p1
        inside = lambda n, f: abs(f[0] * n[1] - f[1] * n[0]) < mu * (f[0] * n[0] + f[1] * n[1])
        return inside(-n1, d) and inside(-n2, -d)


    squeeze_outward = MethodAdapter(_outward_squeeze, normals="outward", name="ignored")
    '''
)


@pytest.fixture
def plugin_path(tmp_path, monkeypatch):
    """A directory holding package ``dg_plugin_demo`` and its dist-info with entry points."""
    (tmp_path / "dg_plugin_demo.py").write_text(PLUGIN)
    info = tmp_path / "dg_plugin_demo-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: dg-plugin-demo\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(
        f"[{ENTRY_POINT_GROUP}]\n"
        "demo_sign_blind = dg_plugin_demo:sign_blind\n"
        "demo_squeeze = dg_plugin_demo:squeeze_outward\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    yield tmp_path
    sys.modules.pop("dg_plugin_demo", None)


def test_entry_points_load_callables_and_adapters(plugin_path):
    assert {"demo_sign_blind", "demo_squeeze"} <= set(available_entry_points())
    a = load_method("demo_sign_blind")
    assert a.name == "demo_sign_blind" and a.source.startswith("entry point")
    b = load_method("demo_squeeze")
    assert b.name == "demo_squeeze" and b.normals == "outward"  # the adapter's conventions
    c = load_method("mine=demo_squeeze,inward")
    assert c.name == "mine" and c.normals == "inward"
    cc = crosscheck("comb", 30.0, samples=40, methods={"closed_form": None, "sb": "demo_sign_blind", "sq": b})  # fmt: skip
    assert cc.diagnosis["sb"].pattern == "sign-blind"
    assert cc.diagnosis["sq"].pattern == "squeeze-only"


@pytest.mark.parametrize(
    "name",
    ["dualgrasp.methods.external", "dualgrasp.diagnosis.probes", "dualgrasp.diagnosis.diagnose"],
)
def test_docstring_examples(name):
    import doctest
    import importlib

    importlib.import_module(name)
    result = doctest.testmod(sys.modules[name], optionflags=doctest.ELLIPSIS)
    assert result.failed == 0 and result.attempted > 0, name
