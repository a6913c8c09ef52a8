"""Layer 3, methods: every way of deciding a pair, behind one interface and one registry.

- :mod:`~dualgrasp.methods.base`: the :class:`Method` interface, :class:`MethodVerdicts` (what
  every method returns) and the context a method is evaluated in;
- :mod:`~dualgrasp.methods.builtin`: the built-in methods (dual, dual_projective,
  closed_form, the LP / SOCP / edge-LP programs on each solver backend);
- :mod:`~dualgrasp.methods.registry`: the registry of built-ins (one line per method);
- :mod:`~dualgrasp.methods.external`: the adapter that brings a user's function (any calling
  convention) under the same interface, with :mod:`~dualgrasp.methods.calling` (calling it
  safely, per pair or vectorised) and :mod:`~dualgrasp.methods.loading` (loading it by name:
  ``module:attr``, a file, an entry point).
"""

from dualgrasp.methods.base import (
    FORCE_CLOSURE,
    SIGN_BLIND,
    EvalContext,
    Method,
    MethodVerdicts,
    PairFacts,
)
from dualgrasp.methods.external import MethodAdapter, MethodOutput, as_adapter, load_method
from dualgrasp.methods.registry import (
    BUILTIN,
    REGISTRY,
    default_method_names,
    family_member,
    get_method,
    method_names,
    methods_where,
)

__all__ = [
    "BUILTIN",
    "FORCE_CLOSURE",
    "REGISTRY",
    "SIGN_BLIND",
    "EvalContext",
    "Method",
    "MethodAdapter",
    "MethodOutput",
    "MethodVerdicts",
    "PairFacts",
    "as_adapter",
    "default_method_names",
    "family_member",
    "get_method",
    "load_method",
    "method_names",
    "methods_where",
]
