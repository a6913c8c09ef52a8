"""JSON-safe values: one conversion for every result's ``to_dict`` and the CLI's output.

Examples
--------
>>> import numpy as np
>>> plain({"a": np.array([1.5, np.nan]), "b": (np.int8(-1), float("inf")), "c": "x"})
{'a': [1.5, None], 'b': [-1, None], 'c': 'x'}
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["plain", "field_lists"]


def plain(obj: Any) -> Any:
    """Plain Python values for JSON: containers walked, arrays to lists, numpy scalars to
    Python ones, and NaN/inf to None (JSON has no NaN; here NaN always means "no value")."""
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def field_lists(obj: Any) -> dict[str, Any]:
    """A dataclass's fields by name, arrays as (nested) lists, NaN kept: for results that
    travel through Dask or JSON and are rebuilt with their ``from_dict``.

    Examples
    --------
    >>> from dataclasses import dataclass
    >>> @dataclass
    ... class R:
    ...     x: Any
    ...     n: int
    >>> field_lists(R(np.array([1.0, np.nan]), 3))
    {'x': [1.0, nan], 'n': 3}
    """
    from dataclasses import fields

    return {f.name: (v.tolist() if isinstance(v := getattr(obj, f.name), np.ndarray) else v) for f in fields(obj)}  # fmt: skip
