"""Every Examples block in the package is part of the test suite."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import dualgrasp

# Modules are imported by name: some share a name with a function their package exports
# (dualgrasp.compare.crosscheck, dualgrasp.closure.closed_form), so attribute access would not do.
MODULES = sorted(
    m.name
    for m in pkgutil.walk_packages(dualgrasp.__path__, prefix="dualgrasp.")
    if not m.name.endswith("__main__")
)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} doctest(s) failed in {name}"
