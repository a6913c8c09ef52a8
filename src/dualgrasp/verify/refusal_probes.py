"""The refusal probes of the planar core: each bound of docs/guide/safety.md, both sides.

Each bound of the planar core is probed through its public entry point on both sides where
it has two (just inside is accepted, just outside refused) and the refusal is held to its
class (:class:`~dualgrasp.errors.ShapeError`, ``ContactError`` or ``InputError``, never a
bare ``TypeError`` or ``ValueError`` of numpy) and to the words and the number the guide's
table gives. The numbers are written here as the guide states them (``512 MiB``, ``1e+50``,
a factor ``1000``, ...), never read from :mod:`dualgrasp.config`, so a bound moved in
``config`` without the guide is caught (docs/method.md#verify-interface). Run by
:func:`dualgrasp.verify.interface_checks.check_interface`.

Examples
--------
>>> from dualgrasp.verify.tally import _Tally
>>> t = _Tally()
>>> check_refusals(t)
>>> all(c.passed for c in t.checks), len(t.checks) > 60
(True, True)
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any, cast

import numpy as np

from dualgrasp import config
from dualgrasp.closure.closed_form import closed_form, nguyen_margins
from dualgrasp.dual.construction import dual_test
from dualgrasp.dual.gsi.curve import check_curve_samples, gsi_curve
from dualgrasp.dual.gsi.map import check_map_samples, gsi_map
from dualgrasp.dual.steps import origin_in_cone
from dualgrasp.errors import ContactError, DualGraspError, InputError, ShapeError
from dualgrasp.geometry import contacts, shapes
from dualgrasp.grasps.io import read_grasps
from dualgrasp.io.files import check_json_values, parse_json, read_shape_json, shape_from_dict

from .tally import check_refusal

__all__ = ["check_refusals"]

GROUP = "interface"

_SQUARE = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
_UNIT = np.array([[1.0, 0.0]])


def _regular(k: int, r: float, phase: float = 0.0) -> list[tuple[float, float]]:
    return [(r * math.cos(phase + 2 * math.pi * i / k), r * math.sin(phase + 2 * math.pi * i / k)) for i in range(k)]  # fmt: skip


def _scaled(f: float, at: tuple[float, float] = (0.0, 0.0)) -> list[tuple[float, float]]:
    return [(at[0] + f * x, at[1] + f * y) for x, y in _SQUARE]


def _pairs(n1: Any = _UNIT, n2: Any = -_UNIT, **kw: Any) -> dict[str, Any]:
    return {"p1": np.array([[0.0, 0.0]]), "n1": n1, "p2": np.array([[1.0, 0.0]]), "n2": n2, **kw}


def _margins(**kw: Any) -> Any:
    a = _pairs(**kw)
    return nguyen_margins(a["p1"], a["n1"], a["p2"], a["n2"], 0.3)


def _closed(center: Any = (0.5, 0.0), rho: Any = 0.5, **kw: Any) -> Any:
    a = _pairs()
    return closed_form(a["p1"], a["n1"], a["p2"], a["n2"], 0.3, center, rho, **kw)


def _dual(base_height: float) -> Any:
    a = _pairs()
    return dual_test(a["p1"], a["n1"], a["p2"], a["n2"], 0.3, base_height)


def _grasp_file(size: int = 0) -> Any:
    """Read a grasp file of one grasp, in a temporary directory removed after; ``size``
    extends it (sparse: nothing more is written) to that many bytes, which the reader must
    refuse by its size before it parses anything."""
    text = '[{"name": "g", "points": [[0, 0], [1, 0]], "normals": [[1, 0], [-1, 0]]}]'
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "grasps.json"
        path.write_text(text)
        if size > len(text):
            os.truncate(path, size)
        return read_grasps(path, mu=0.5)


def _shape_file(size: int) -> Any:
    """Read a shape file (JSON) extended, sparse, to ``size`` bytes, in a temporary directory
    removed after: at the bound it must get past the size check to the JSON's own error
    (the trailing NULs are not JSON), past it be refused by its size."""
    text = '{"vertices": [[0, 0], [1, 0], [1, 1]]}'
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "shape.json"
        path.write_text(text)
        os.truncate(path, size)
        return read_shape_json(path)


def _values(n: int) -> None:
    """Count a JSON list of ``n`` numbers (``n - 1`` commas, one bracket: n + 1 values with
    the list itself) against the shape files' bound."""
    check_json_values("[" + "0, " * (n - 1) + "0]", "values.json")


#: (name, call, refusal class or None for accepted, words the message must hold). The words
#: and numbers are the guide's (docs/guide/safety.md), the probes one step each side of them.
_PROBES: tuple[tuple[str, Callable[[], Any], type[DualGraspError] | None, tuple[str, ...]], ...] = (
    (
        "polygon: a NaN vertex",
        lambda: shapes.polygon([(0, 0), (1, np.nan), (1, 1)]),
        ShapeError,
        ("vertex 1", "non-finite"),
    ),  # fmt: skip
    (
        "polygon: a vertex of one number (ragged)",
        lambda: shapes.polygon([[0, 0], [1], [1, 1]]),
        ShapeError,
        ("list of [x, y] pairs of numbers",),
    ),  # fmt: skip
    (
        "polygon: a vertex of words",
        lambda: shapes.polygon(cast(Any, [["a", 0], [1, 0], [1, 1]])),  # words on purpose
        ShapeError,
        ("list of [x, y] pairs of numbers",),
    ),  # fmt: skip
    (
        "polygon: a coordinate past 1e50",
        lambda: shapes.polygon(_scaled(2e50)),
        ShapeError,
        ("beyond 1e+50",),
    ),  # fmt: skip
    (
        "polygon: coordinates at 0.9e50",
        lambda: shapes.polygon(_scaled(0.9e50, (-0.45e50, -0.45e50))),
        None,
        (),
    ),  # fmt: skip
    (
        "polygon: 1e-7 across",
        lambda: shapes.polygon(_scaled(1e-7)),
        ShapeError,
        ("below 1e-06",),
    ),  # fmt: skip
    ("polygon: 2e-6 across", lambda: shapes.polygon(_scaled(2e-6)), None, ()),
    (
        "polygon: side 1 at 2e6 from the origin",
        lambda: shapes.polygon(_scaled(1.0, (2e6, 0.0))),
        ShapeError,
        ("from the origin",),
    ),  # fmt: skip
    (
        "polygon: side 1 at 5e5 from the origin",
        lambda: shapes.polygon(_scaled(1.0, (5e5, 0.0))),
        None,
        (),
    ),  # fmt: skip
    (
        "polygon: collinear vertices",
        lambda: shapes.polygon([(0, 0), (1, 0), (2, 0)]),
        ShapeError,
        ("zero area",),
    ),  # fmt: skip
    (
        "polygon: a repeated vertex",
        lambda: shapes.polygon([(0, 0), (1, 0), (1, 0), (1, 1)]),
        ShapeError,
        ("repeated consecutive vertices", "vertex 1"),
    ),  # fmt: skip
    (
        "polygon: two vertices",
        lambda: shapes.polygon([(0, 0), (1, 0)]),
        ShapeError,
        ("at least 3",),
    ),  # fmt: skip
    ("polygon: not pairs", lambda: shapes.polygon([1, 2, 3]), ShapeError, ("[x, y] pairs",)),
    (
        "polygon: 200,001 vertices",
        lambda: shapes.polygon(np.zeros((200_001, 2))),
        ShapeError,
        ("200,000",),
    ),  # fmt: skip
    ("ellipse: axes 1000:1", lambda: shapes.ellipse(1000.0, 1.0), None, ()),
    ("ellipse: axes 1001:1", lambda: shapes.ellipse(1001.0, 1.0), ShapeError, ("factor 1000",)),
    ("ellipse: an axis of 2e50", lambda: shapes.ellipse(2e50, 1e50), ShapeError, ("1e+50",)),
    ("ellipse: an axis of 1e-7", lambda: shapes.ellipse(1e-7, 1e-7), ShapeError, ("1e-06",)),
    ("ellipse: a negative axis", lambda: shapes.ellipse(-1.0, 1.0), ShapeError, ("positive",)),
    (
        "ellipse: a centre 1e8 away",
        lambda: shapes.ellipse(1.0, 1.0, center=(1e8, 0.0)),
        ShapeError,
        ("1e+06 times",),
    ),  # fmt: skip
    (
        "ellipse: a centre 1e5 away",
        lambda: shapes.ellipse(1.0, 1.0, center=(1e5, 0.0)),
        None,
        (),
    ),  # fmt: skip
    (
        "ellipse: a centre past 1e50",
        lambda: shapes.ellipse(1.0, 1.0, center=(2e50, 0.0)),
        ShapeError,
        ("beyond 1e+50",),
    ),  # fmt: skip
    (
        "ellipse: a centre of words",
        lambda: shapes.ellipse(1.0, 1.0, center="ab"),
        ShapeError,
        ("pair of numbers",),
    ),  # fmt: skip
    (
        "ellipse: a centre of three numbers",
        lambda: shapes.ellipse(1.0, 1.0, center=(1.0, 2.0, 3.0)),
        ShapeError,
        ("pair of numbers",),
    ),  # fmt: skip
    (
        "superellipse: a centre of one number",
        lambda: shapes.superellipse(1.0, 1.0, 4.0, center=[1.0]),
        ShapeError,
        ("pair of numbers",),
    ),  # fmt: skip
    (
        "ellipse: a NaN centre",
        lambda: shapes.ellipse(1.0, 1.0, center=(np.nan, 0.0)),
        ShapeError,
        ("non-finite",),
    ),  # fmt: skip
    (
        "ellipse: an axis of words",
        lambda: shapes.ellipse("a", 1.0),  # type: ignore[arg-type]
        ShapeError,
        ("must be a number",),
    ),  # fmt: skip
    ("superellipse: n = 1.5", lambda: shapes.superellipse(1.0, 1.0, 1.5), ShapeError, (">= 2",)),
    ("superellipse: n = 100", lambda: shapes.superellipse(1.0, 1.0, 100.0), None, ()),
    (
        "superellipse: n = 100.5",
        lambda: shapes.superellipse(1.0, 1.0, 100.5),
        ShapeError,
        ("above 100",),
    ),  # fmt: skip
    (
        "spline: a figure eight",
        lambda: shapes.spline(
            [(0, 0), (1, 1), (2, 0), (1, -1), (0, 0.01), (-1, 1), (-2, 0), (-1, -1)]
        ),
        ShapeError,
        ("self-intersection",),
    ),  # fmt: skip
    (
        "builtin: an unknown name",
        lambda: shapes.builtin("dodecahedron"),
        ShapeError,
        ("unknown built-in shape",),
    ),  # fmt: skip
    (
        "shape: a NaN arc length",
        lambda: shapes.builtin("square").point(np.nan),
        ShapeError,
        ("finite",),
    ),  # fmt: skip
    (
        "contacts: 1 sample",
        lambda: contacts.sample(shapes.builtin("square"), 1),
        InputError,
        ("at least 2",),
    ),  # fmt: skip
    (
        "contacts: 2.5 samples",
        lambda: contacts.check_sample_count(2.5),
        InputError,
        ("positive integer",),
    ),  # fmt: skip
    ("contacts: 1,342,177 samples", lambda: contacts.check_sample_count(1_342_177), None, ()),
    (
        "contacts: 1,342,178 samples",
        lambda: contacts.check_sample_count(1_342_178),
        InputError,
        ("at most 1342177",),
    ),  # fmt: skip
    ("gsi curve: 894,784 samples", lambda: check_curve_samples(894_784), None, ()),
    (
        "gsi curve: 894,785 samples",
        lambda: check_curve_samples(894_785),
        InputError,
        ("at most 894784", "512"),
    ),  # fmt: skip
    ("gsi map: 7,723 samples", lambda: check_map_samples(7_723), None, ()),
    ("gsi map: 7,724 samples", lambda: check_map_samples(7_724), InputError, ("at most 7723",)),
    (
        "gsi map: chunk 0",
        lambda: gsi_map(shapes.builtin("square"), 30.0, samples=4, chunk=0),
        InputError,
        ("chunk must be a positive integer",),
    ),  # fmt: skip
    (
        "gsi curve: 2 samples",
        lambda: gsi_curve(shapes.builtin("square"), 30.0, samples=2),
        InputError,
        ("at least 3",),
    ),  # fmt: skip
    (
        "gsi curve: a base on a corner",
        lambda: gsi_curve(shapes.builtin("square"), 30.0, base=0.0, samples=8),
        InputError,
        ("on a corner of square (corner at 0)", "e.g. s = 1"),
    ),  # fmt: skip
    (
        "gsi curve: a NaN base",
        lambda: gsi_curve(shapes.builtin("square"), 30.0, base=np.nan, samples=8),
        InputError,
        ("finite",),
    ),  # fmt: skip
    (
        "gsi curve: no distances",
        lambda: gsi_curve(shapes.builtin("square"), 30.0, base=1.0, s=[]),
        InputError,
        ("non-empty",),
    ),  # fmt: skip
    (
        "gsi curve: distances past the perimeter",
        lambda: gsi_curve(shapes.builtin("square"), 30.0, base=1.0, s=[1.0, 9.0]),
        InputError,
        ("increase strictly",),
    ),  # fmt: skip
    (
        "gsi: both angle and mu",
        lambda: gsi_curve(shapes.builtin("square"), 30.0, mu=0.5, samples=8),
        InputError,
        ("exactly one",),
    ),  # fmt: skip
    (
        "origin in cone: a NaN half-angle",
        lambda: origin_in_cone([[0.0, 0.0]], [[1.0, 0.0]], math.nan),
        InputError,
        ("theta", "[0, pi/2)", "nan"),
    ),  # fmt: skip
    (
        "origin in cone: a NaN widening",
        lambda: origin_in_cone([[1.0, 0.0]], [[1.0, 0.0]], 0.3, math.nan),
        InputError,
        ("margin", "finite number >= 0"),
    ),  # fmt: skip
    (
        "nguyen: a NaN normal",
        lambda: _margins(n1=np.array([[np.nan, 0.0]])),
        ContactError,
        ("n1: row 0", "non-finite"),
    ),  # fmt: skip
    (
        "nguyen: a zero normal",
        lambda: _margins(n2=np.array([[0.0, 0.0]])),
        ContactError,
        ("n2: row 0", "zero normal"),
    ),  # fmt: skip
    (
        "nguyen: a normal of length 2",
        lambda: _margins(n1=np.array([[2.0, 0.0]])),
        ContactError,
        ("unit vectors", "length 2"),
    ),  # fmt: skip
    (
        "closed form: a centre of no numbers",
        lambda: _closed(center=object()),
        InputError,
        ("center must be a numeric array",),
    ),  # fmt: skip
    (
        "closed form: a centre of 3 numbers",
        lambda: _closed(center=(0.0, 0.0, 0.0)),
        InputError,
        ("shape (2,)",),
    ),  # fmt: skip
    (
        "closed form: a NaN centre",
        lambda: _closed(center=(np.nan, 0.0)),
        InputError,
        ("non-finite",),
    ),  # fmt: skip
    (
        "closed form: rho of no numbers",
        lambda: _closed(rho=object()),
        InputError,
        ("rho must be a number",),
    ),  # fmt: skip
    ("closed form: a negative rho", lambda: _closed(rho=-1.0), InputError, ("non-negative",)),
    # rho = 0 is the bound's inside: accepted, for the coincident pairs that need it
    (
        "closed form: rho 0 on coincident contacts",
        lambda: closed_form(
            np.zeros((1, 2)), _UNIT, np.zeros((1, 2)), -_UNIT, 0.3, (0.0, 0.0), 0.0
        ),
        None,
        (),
    ),  # fmt: skip
    # rho is a scalar or one per pair: shorter and longer arrays are refused alike
    (
        "closed form: rho of no values",
        lambda: _closed(rho=[]),
        InputError,
        ("have shape (1,), got (0,)",),
    ),  # fmt: skip
    (
        "closed form: rho of two values",
        lambda: _closed(rho=[0.5, 0.5]),
        InputError,
        ("have shape (1,), got (2,)",),
    ),  # fmt: skip
    (
        "closed form: an unknown mode",
        lambda: _closed(mode="sideways"),
        InputError,
        ("mode must be one of",),
    ),  # fmt: skip
    (
        "gsi curve: a distance equal to the perimeter",
        lambda: gsi_curve(shapes.builtin("square"), 30.0, base=1.0, s=[1.0, 8.0]),
        InputError,
        ("increase strictly within (0, 8)",),
    ),
    (
        "gsi curve: distances just inside the perimeter",
        lambda: gsi_curve(shapes.builtin("square"), 30.0, base=1.0, s=[1.0, 7.9]),
        None,
        (),
    ),
    ("grasp file: a small one", lambda: _grasp_file(), None, ()),
    (
        "JSON: a key given twice in one object",
        lambda: parse_json('[{"mu": 0.5}, {"x": 1, "mu": 0.2, "mu": 0.9}]', "g.json"),
        InputError,
        ('g.json: malformed JSON: the key "mu" appears twice',),
    ),
    (
        "JSON: the same key in two objects",
        lambda: parse_json('[{"mu": 1}, {"mu": 2}]', "g.json"),
        None,
        (),
    ),  # fmt: skip
    (
        "shape: a key its kind does not take",
        lambda: shape_from_dict({"kind": "ellipse", "a": 2, "b": 1, "centre": [5, 0]}),
        ShapeError,
        ('unknown key "centre"', "known: a, b, center, rotation_deg"),
    ),
    (
        "shape: the keys of its kind and the provenance",
        lambda: shape_from_dict(
            {
                "kind": "superellipse",
                "a": 2,
                "b": 1,
                "n": 3,
                "center": [0, 0],
                "rotation_deg": 5,
                "name": "s",
                "start": 0.1,
                "source": {"x": 1},
                "description": "d",
            }
        ),
        None,
        (),
    ),  # fmt: skip
    (
        "grasp file: 16 MiB, past the size check",
        lambda: _grasp_file(16 * 1024 * 1024),
        InputError,
        ("malformed JSON",),
    ),  # fmt: skip
    (
        "grasp file: past 16 MiB",
        lambda: _grasp_file(16 * 1024 * 1024 + 1),
        InputError,
        ("too large", "16,777,217 bytes", "the limit is 16,777,216"),
    ),  # fmt: skip
    (
        "shape file: 64 MiB, past the size check",
        lambda: _shape_file(64 * 1024 * 1024),
        InputError,
        ("malformed JSON",),
    ),  # fmt: skip
    (
        "shape file: past 64 MiB",
        lambda: _shape_file(64 * 1024 * 1024 + 1),
        InputError,
        ("too large", "67,108,865 bytes", "the limit is 67,108,864"),
    ),  # fmt: skip
    ("shape JSON: 800,000 values", lambda: _values(799_999), None, ()),
    (
        "shape JSON: 800,001 values",
        lambda: _values(800_000),
        InputError,
        ("800,001 values", "more than the 800,000"),
    ),  # fmt: skip
    (
        "polygon: doubling back at vertex 1",
        lambda: shapes.polygon([(0, 0), (2, 0), (1, 0), (1, 1)]),
        ShapeError,
        ("doubles back on itself at vertex 1",),
    ),  # fmt: skip
    (
        "polygon: doubling back at vertex 0",
        lambda: shapes.polygon([(2, 0), (1, 0), (1, 1), (0, 0)]),
        ShapeError,
        ("doubles back on itself at vertex 0",),
    ),  # fmt: skip
    # config.check_spacing: 10 coincidence tolerances (1e-9 |y_R|) between samples
    (
        "spacing: 70 samples on 4e-6 at y_R = 5",
        lambda: config.check_spacing(4e-6, 70, 5.0),
        None,
        (),
    ),  # fmt: skip
    (
        "spacing: 90 samples on 4e-6 at y_R = 5",
        lambda: config.check_spacing(4e-6, 90, 5.0),
        InputError,
        ("90 samples on a perimeter of 4e-06", "closer than the dual construction resolves"),
    ),  # fmt: skip
    ("dual: y_R = 1e100", lambda: _dual(1e100), None, ()),
    ("dual: y_R = 1e101", lambda: _dual(1e101), InputError, ("within [1e-100, 1e+100]",)),
    ("dual: y_R = 1e-101", lambda: _dual(1e-101), InputError, ("within [1e-100, 1e+100]",)),
    ("dual: y_R = 0", lambda: _dual(0.0), InputError, ("0 < |y_R|",)),
)


def check_refusals(tally: Any) -> None:
    """Every probe of :data:`_PROBES`: accepted, or refused in its class with its words."""
    for name, call, error, words in _PROBES:
        check_refusal(tally, f"interface:refusal:{name}", GROUP, call, error, words)
