"""Every Examples block in the package is part of the test suite."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import dualgrasp

# Modules are imported by name: some share a name with a function their package exports
# (dualgrasp.compare.crosscheck, dualgrasp.closure.closed_form), so attribute access would not do.
#: The old names of moved modules (a DeprecationWarning and the new module's names): their
#: examples run under the new names.
MOVED = {"dualgrasp.verify.grasp_cases", "dualgrasp.report.notebook", "dualgrasp.report.escape"}
MODULES = sorted(
    m.name
    for m in pkgutil.walk_packages(dualgrasp.__path__, prefix="dualgrasp.")
    if not m.name.endswith("__main__") and m.name not in MOVED
)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} doctest(s) failed in {name}"
