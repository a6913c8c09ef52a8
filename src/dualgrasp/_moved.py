"""Names that moved to another module: still found at the old place, with a warning.

Examples
--------
>>> import warnings
>>> getattr_ = moved("dualgrasp.old", {"dumps": "json"})
>>> with warnings.catch_warnings(record=True) as w:
...     warnings.simplefilter("always")
...     getattr_("dumps")([1]), str(w[0].message)
('[1]', 'dualgrasp.old.dumps moved to json.dumps (this name goes in 0.3)')
"""

from __future__ import annotations

import importlib
import warnings
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["moved"]


def moved(module: str, names: Mapping[str, str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` (PEP 562) for ``names``: name -> the module it lives in now.

    A moved name is imported from its new module on first use, with a DeprecationWarning;
    any other name is an AttributeError, as without the hook. The new module is imported
    only then, so the old one need not import it (it may even be imported by it).
    """

    def __getattr__(name: str) -> Any:
        if name not in names:
            raise AttributeError(f"module {module!r} has no attribute {name!r}")
        warnings.warn(
            f"{module}.{name} moved to {names[name]}.{name} (this name goes in 0.3)",
            DeprecationWarning,
            stacklevel=2,
        )
        return getattr(importlib.import_module(names[name]), name)

    return __getattr__
