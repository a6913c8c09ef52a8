"""Layer 3, methods: every way of deciding a pair, behind one interface and one registry.

- :mod:`~dualgrasp.methods.external`: the adapter that brings a user's function (any calling
  convention) under that interface.
"""

from dualgrasp.methods.external import MethodAdapter, MethodOutput, as_adapter, load_method

__all__ = ["MethodAdapter", "MethodOutput", "as_adapter", "load_method"]
