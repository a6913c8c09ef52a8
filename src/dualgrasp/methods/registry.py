"""The one registry of built-in methods: adding a method is one class and one line here.

The registry is a read-only mapping built once from :data:`BUILTIN` (no mutable global
state); the order of :data:`BUILTIN` is the order of reports and of ``--methods`` defaults.
External methods (users' functions) are not registered: they are wrapped per call by
:func:`dualgrasp.methods.external.as_method`.

Examples
--------
>>> method_names()[:3]
('dual', 'dual_projective', 'closed_form')
>>> default_method_names()
('dual', 'dual_projective', 'closed_form', 'lp', 'socp')
>>> [m.name for m in methods_where(tier="cvxpy")]
['lp_cvxpy', 'socp_cvxpy', 'edge_lp_cvxpy']
>>> get_method("lp").family, get_method("lp_cvxpy").backend
('lp', 'cvxpy')
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any

from dualgrasp.config import DEFAULT_METHODS
from dualgrasp.errors import InputError
from dualgrasp.methods.base import Method
from dualgrasp.methods.builtin import (
    ClosedFormMethod,
    DualMethod,
    DualProjectiveMethod,
    ProgramMethod,
)

__all__ = [
    "BUILTIN",
    "REGISTRY",
    "get_method",
    "method_names",
    "default_method_names",
    "methods_where",
    "family_member",
]

#: Every built-in method, in report order.
BUILTIN: tuple[Method, ...] = (
    DualMethod(),
    DualProjectiveMethod(),
    ClosedFormMethod(),
    ProgramMethod("lp", "direct", "LP force-closure margin, Clarabel directly"),
    ProgramMethod("socp", "direct", "SOCP force-closure margin, Clarabel directly"),
    ProgramMethod("edge_lp", "direct", "edge-wrench LP with rank test, Clarabel directly"),
    ProgramMethod("lp", "cvxpy", "LP force-closure margin, through cvxpy"),
    ProgramMethod("socp", "cvxpy", "SOCP force-closure margin, through cvxpy"),
    ProgramMethod("edge_lp", "cvxpy", "edge-wrench LP, through cvxpy"),
)

#: Name -> method, read-only.
REGISTRY: Mapping[str, Method] = MappingProxyType({m.name: m for m in BUILTIN})
if len(REGISTRY) != len(BUILTIN):  # pragma: no cover - a programming error, caught on import
    raise RuntimeError("two built-in methods share a name")
if not set(DEFAULT_METHODS) <= set(REGISTRY):  # pragma: no cover - likewise
    raise RuntimeError("config.DEFAULT_METHODS names a method that is not built in")


def get_method(name: str) -> Method:
    """The built-in method called ``name``; InputError naming the known ones otherwise."""
    try:
        return REGISTRY[name]
    except (KeyError, TypeError):
        raise InputError(f"unknown method {name!r} (known: {', '.join(REGISTRY)})") from None


def method_names() -> tuple[str, ...]:
    """Every built-in method name, in report order."""
    return tuple(REGISTRY)


def default_method_names() -> tuple[str, ...]:
    """The methods run when the user names none."""
    return tuple(m.name for m in BUILTIN if m.default)


def methods_where(**properties: Any) -> list[Method]:
    """The built-in methods whose declared attributes equal ``properties``.

    Examples
    --------
    >>> [m.name for m in methods_where(decides="sign_blind")]
    ['dual', 'dual_projective']
    """
    return [m for m in BUILTIN if all(getattr(m, k) == v for k, v in properties.items())]


def family_member(method: Method, backend: str) -> Method | None:
    """The method of ``method``'s family on ``backend`` (None if the family has none there).

    Methods that call no solver have no backend: they are their own member for every one.
    """
    if method.backend is None:
        return method
    for m in BUILTIN:
        if m.family == method.family and m.backend == backend:
            return m
    return None
