"""The Examples blocks of dualgrasp.closure are part of the test suite."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = [
    "dualgrasp.closure",
    "dualgrasp.closure.common",
    "dualgrasp.closure.grasp",
    "dualgrasp.closure.closed_form",
    "dualgrasp.closure.programs",
    "dualgrasp.closure.clarabel_backend",
    "dualgrasp.closure.cvxpy_backend",
    "dualgrasp.closure.solve",
]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert result.failed == 0, f"{result.failed} doctest(s) failed in {name}"
    assert result.attempted > 0 or name == "dualgrasp.closure"
