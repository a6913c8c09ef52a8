"""The pytest plugin registered under the ``pytest11`` entry point ``dualgrasp``.

It loads in every pytest run once dualgrasp is installed, so it imports nothing heavy: the
cross-checker (numpy, scipy, Clarabel) is imported when a fixture is first used, and cvxpy
and matplotlib never are.

Options (all under ``--dualgrasp-``)
------------------------------------
``--dualgrasp-samples N``
    Contacts sampled per shape by the fixtures (default 100).
``--dualgrasp-mode {any,squeeze,spread}``
    Finger orientations (default ``any``).
``--dualgrasp-strict``
    Make ``dualgrasp_assert_agree`` fail on every disagreement, explained or not.
``--dualgrasp-solver {direct,cvxpy,both}``
    The Clarabel path of the LP/SOCP programs (default ``direct``).
``--dualgrasp-allow [METHOD=]PATTERN``
    Accept a named pattern in your audited methods (repeatable; ``squeeze-only`` for code
    that is squeeze-only on purpose). Without it any finding fails the test.

A test can override them with the marker ``@pytest.mark.dualgrasp(samples=40, strict=True,
mode="squeeze", solver="both", methods="dual,closed_form", allow=["squeeze-only"])``.

The assertions follow the rule of ``dualgrasp check`` (:mod:`dualgrasp.diagnosis.gate`): a
function of yours among ``methods`` that disagrees with the reference oracle on any pair
(grasp) outside the band fails the test, its message naming the pattern, the share it
explains and three example pairs.

Fixtures
--------
``dualgrasp_shape``, ``dualgrasp_crosscheck``, ``dualgrasp_assert_agree``,
``dualgrasp_assert_grasps_agree``, ``dualgrasp_options`` (see their docstrings:
``pytest --fixtures``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import pytest

from dualgrasp.config import MODES, SOLVER_CHOICES

__all__ = ["DualgraspOptions"]


@dataclass(frozen=True)
class DualgraspOptions:
    """The settings the fixtures use: command-line options, then the test's marker."""

    samples: int = 100
    mode: str = "any"
    strict: bool = False
    solver: str = "direct"
    methods: Any = None
    allow: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {
            "samples": self.samples,
            "mode": self.mode,
            "strict": self.strict,
            "solver": self.solver,
            "methods": self.methods,
            "allow": list(self.allow),
        }


def _positive_int(text: str) -> int:
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if value < 2:
        raise argparse.ArgumentTypeError(f"need at least 2 samples, got {text!r}")
    return value


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("dualgrasp", "dualgrasp grasp cross-checks")
    group.addoption(
        "--dualgrasp-samples", type=_positive_int, default=None, metavar="N",
        help="contacts sampled per shape by the dualgrasp fixtures (default 100)",
    )  # fmt: skip
    group.addoption(
        "--dualgrasp-mode", choices=MODES, default=None,
        help="finger orientations for the dualgrasp fixtures (default any)",
    )  # fmt: skip
    group.addoption(
        "--dualgrasp-strict", action="store_true", default=False,
        help="dualgrasp_assert_agree fails on every disagreement, explained or not",
    )  # fmt: skip
    group.addoption(
        "--dualgrasp-solver", choices=SOLVER_CHOICES, default=None,
        help="Clarabel path of the LP/SOCP programs: direct, cvxpy or both (default direct)",
    )  # fmt: skip
    group.addoption(
        "--dualgrasp-allow", action="append", default=None, metavar="[METHOD=]PATTERN",
        help="accept this named pattern in audited methods (repeatable); any other finding fails",
    )  # fmt: skip


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers",
        "dualgrasp(samples=None, mode=None, strict=None, solver=None, methods=None, allow=None): "
        "settings of the dualgrasp fixtures for this test",
    )


def pytest_report_header(config: pytest.Config) -> list[str] | None:
    opts = _from_config(config)
    if opts == DualgraspOptions():
        return None
    return [f"dualgrasp: {opts.to_dict()}"]


def _from_config(config: pytest.Config) -> DualgraspOptions:
    o = DualgraspOptions()
    samples = config.getoption("dualgrasp_samples", None)
    mode = config.getoption("dualgrasp_mode", None)
    solver = config.getoption("dualgrasp_solver", None)
    allow = config.getoption("dualgrasp_allow", None)
    return replace(
        o,
        samples=o.samples if samples is None else int(samples),
        mode=o.mode if mode is None else mode,
        strict=bool(config.getoption("dualgrasp_strict", False)),
        solver=o.solver if solver is None else solver,
        allow=tuple(allow or ()),
    )


@pytest.fixture
def dualgrasp_options(request: pytest.FixtureRequest) -> DualgraspOptions:
    """The dualgrasp settings of this test: ``--dualgrasp-*`` options, overridden by the
    test's ``@pytest.mark.dualgrasp(...)`` marker (samples, mode, strict, solver, methods,
    allow: the marker's patterns are added to ``--dualgrasp-allow``'s)."""
    opts = _from_config(request.config)
    marker = request.node.get_closest_marker("dualgrasp")
    if marker is not None:
        known = {"samples", "mode", "strict", "solver", "methods", "allow"}
        bad = set(marker.kwargs) - known
        if bad:
            raise pytest.UsageError(f"unknown dualgrasp marker argument(s): {', '.join(sorted(bad))}")  # fmt: skip
        kw = {k: v for k, v in marker.kwargs.items() if v is not None}
        if "allow" in kw:
            more = [kw["allow"]] if isinstance(kw["allow"], str) else list(kw["allow"])
            kw["allow"] = (*opts.allow, *more)
        opts = replace(opts, **kw)
    return opts


@pytest.fixture
def dualgrasp_shape() -> Callable[..., Any]:
    """Factory: ``dualgrasp_shape(spec)`` returns a :class:`dualgrasp.geometry.shapes.Shape`.

    ``spec`` is a built-in name (``"comb"``), a shape file path (``.json``, ``.csv``, ...),
    a JSON shape as a dict (``{"kind": "polygon", "vertices": [...]}``) or a Shape.
    A bad spec raises :class:`dualgrasp.errors.InputError` with a one-line reason.
    """

    def make(spec: Any) -> Any:
        from dualgrasp.io.files import load_shape, shape_from_dict

        if isinstance(spec, dict):
            return shape_from_dict(spec, source={"type": "pytest"})
        return load_shape(spec)

    return make


@pytest.fixture
def dualgrasp_crosscheck(dualgrasp_options: DualgraspOptions) -> Callable[..., Any]:
    """Function: ``dualgrasp_crosscheck(shape, angle, **overrides)`` runs
    :func:`dualgrasp.compare.crosscheck.crosscheck` with this test's settings (samples, mode,
    solver, methods, allow) and returns the :class:`~dualgrasp.compare.crosscheck.CrossCheck`.

    ``shape`` is a Shape, a built-in name, a file path or ContactPairs; ``angle`` is the
    cone half-angle in degrees. ``solver=`` here is the plugin's name of the Clarabel path
    (``crosscheck``'s ``backend``).
    """

    def run(shape: Any, angle: float, **overrides: Any) -> Any:
        from dualgrasp.compare.crosscheck import crosscheck

        o = dualgrasp_options
        kw: dict[str, Any] = {
            "samples": o.samples, "mode": o.mode, "backend": o.solver, "methods": o.methods,
            "allow": o.allow,
        }  # fmt: skip
        if "solver" in overrides:  # the plugin's word for it: never crosscheck's deprecated one
            overrides = {**overrides, "backend": overrides.pop("solver")}
        kw.update(overrides)
        return crosscheck(shape, angle, **kw)

    return run


@pytest.fixture
def dualgrasp_assert_agree(dualgrasp_options: DualgraspOptions) -> Callable[..., Any]:
    """Function: ``dualgrasp_assert_agree(shape, angle, **overrides)`` is
    :func:`dualgrasp.testing.assert_methods_agree` with this test's settings (so
    ``--dualgrasp-strict`` makes every disagreement fail, and a function of yours among
    ``methods`` fails the test on any finding not allowed). Returns the CrossCheck."""

    def check(shape: Any, angle: float, **overrides: Any) -> Any:
        from dualgrasp.testing import assert_methods_agree

        o = dualgrasp_options
        kw: dict[str, Any] = {
            "samples": o.samples, "mode": o.mode, "strict": o.strict, "solver": o.solver,
            "methods": o.methods, "allow": o.allow,
        }  # fmt: skip
        kw.update(overrides)
        return assert_methods_agree(shape, angle, **kw)

    return check


@pytest.fixture
def dualgrasp_assert_grasps_agree(dualgrasp_options: DualgraspOptions) -> Callable[..., Any]:
    """Function: ``dualgrasp_assert_grasps_agree(grasps, angle=None, **overrides)`` is
    :func:`dualgrasp.testing.assert_grasps_agree` (n-contact grasps: a file or a batch) with
    this test's ``allow`` (the marker's ``methods`` name pair methods and are not used
    here): your ``f(points, normals, mu)`` given as ``methods={"mine": f}`` fails the test on
    any finding not allowed. Returns the GraspCrossCheck."""

    def check(grasps: Any, angle: float | None = None, **overrides: Any) -> Any:
        from dualgrasp.testing import assert_grasps_agree

        kw: dict[str, Any] = {"allow": dualgrasp_options.allow}
        kw.update(overrides)
        return assert_grasps_agree(grasps, angle, **kw)

    return check
