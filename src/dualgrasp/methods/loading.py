"""Methods by name: ``module:attr``, ``path/to/file.py:attr``, or an entry point.

:func:`load_method` turns a command-line specification ``[NAME=]TARGET[,option...]`` into a
:class:`~dualgrasp.methods.external.MethodAdapter`; :func:`as_adapter` accepts a callable, an
adapter or such a string. A bare name is looked up in the entry-point group
:data:`ENTRY_POINT_GROUP`, through which packages publish methods::

    [project.entry-points."dualgrasp.methods"]
    mine = "mypkg.grasp:force_closure"

An entry point may name a :class:`~dualgrasp.methods.external.MethodAdapter` (which carries its
conventions) or a plain callable. Every failure (a bad specification, a module that cannot be
imported or fails on import, a missing attribute, an object that is not callable) is an
:class:`~dualgrasp.errors.InputError` with a one-line message.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import importlib.util
import logging
import os
import re
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from dualgrasp.errors import InputError

# The module, not its names: external.py re-exports this module's names, so the two import
# each other; MethodAdapter is looked up when a method is loaded, whichever came first.
from dualgrasp.methods import external
from dualgrasp.methods.calling import one_line

if TYPE_CHECKING:
    from dualgrasp.methods.external import MethodAdapter

__all__ = ["ENTRY_POINT_GROUP", "OPTIONS", "as_adapter", "load_method", "available_entry_points"]

# The messages are those of external methods: the logger keeps the name users filter on.
log = logging.getLogger("dualgrasp.methods.external")

#: The entry-point group through which packages publish methods.
ENTRY_POINT_GROUP = "dualgrasp.methods"
#: Options of a ``--method`` specification and the adapter field each one sets.
OPTIONS: dict[str, tuple[str, Any]] = {
    "inward": ("normals", "inward"),
    "outward": ("normals", "outward"),
    "2d": ("dims", 2),
    "3d": ("dims", 3),
    "verdict": ("kind", "verdict"),
    "metric": ("kind", "metric"),
    "vectorized": ("vectorized", True),
    "vectorised": ("vectorized", True),
    "per-pair": ("vectorized", False),
    "mu": ("friction", "mu"),
    "rad": ("friction", "rad"),
    "deg": ("friction", "deg"),
}


def available_entry_points() -> list[str]:
    """Names published in the ``dualgrasp.methods`` entry-point group, sorted."""
    return sorted({ep.name for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP)})


def _from_entry_point(name: str) -> tuple[Any, str]:
    eps = [ep for ep in importlib.metadata.entry_points(group=ENTRY_POINT_GROUP) if ep.name == name]
    if not eps:
        known = ", ".join(available_entry_points()) or "none installed"
        raise InputError(
            f"no method {name!r} in entry-point group {ENTRY_POINT_GROUP!r} ({known}); "
            "give an import path module:attr or path/to/file.py:attr"
        )
    if len(eps) > 1:
        log.warning("entry point %s is published %d times; using %s", name, len(eps), eps[0].value)
    ep = eps[0]
    try:
        obj = ep.load()
    except Exception as exc:  # a broken plug-in must not crash the CLI
        raise InputError(f"entry point {name!r} ({ep.value}) failed to load: {one_line(exc)}") from exc  # fmt: skip
    return obj, f"entry point {ENTRY_POINT_GROUP}:{name} = {ep.value}"


def _import_module(module: str, spec: str) -> Any:
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as exc:
        top = module.split(".")[0]
        cwd = os.getcwd()
        if exc.name == top and cwd not in sys.path and "" not in sys.path:
            # Like uvicorn's --app-dir: code next to the user is found too.
            sys.path.append(cwd)
            try:
                return importlib.import_module(module)
            except ModuleNotFoundError:
                pass
        raise InputError(f"method {spec!r}: cannot import module {module!r} ({exc})") from exc
    except Exception as exc:  # the user's module may fail any way
        raise InputError(f"method {spec!r}: importing {module!r} failed: {one_line(exc)}") from exc  # fmt: skip


def _import_file(path: str, spec: str) -> Any:
    file = Path(path).expanduser()
    if not file.is_file():  # a FIFO or a device would block or never end
        what = "no such file" if not file.exists() else "not a regular file"
        raise InputError(f"method {spec!r}: {what} {path!r}")
    mod_name = "_dualgrasp_method_" + re.sub(r"\W", "_", str(file.resolve()))
    if mod_name in sys.modules:
        return sys.modules[mod_name]
    loader_spec = importlib.util.spec_from_file_location(mod_name, file)
    if loader_spec is None or loader_spec.loader is None:
        raise InputError(f"method {spec!r}: {path!r} is not a Python file")
    module = importlib.util.module_from_spec(loader_spec)
    sys.modules[mod_name] = module
    try:
        loader_spec.loader.exec_module(module)
    except Exception as exc:
        del sys.modules[mod_name]
        raise InputError(f"method {spec!r}: running {path!r} failed: {one_line(exc)}") from exc
    return module


def _resolve_target(target: str, spec: str) -> tuple[Any, str, str, bool]:
    """(object, default name, source, from an entry point) for ``module:attr``,
    ``file.py:attr`` or a bare entry-point name."""
    if ":" not in target:
        obj, source = _from_entry_point(target)
        return obj, target, source, True
    where, attr = target.rsplit(":", 1)
    if not where or not attr:
        raise InputError(f"method {spec!r}: expected module:attr or path/to/file.py:attr")
    if where.endswith(".py") or "/" in where or os.sep in where:
        obj = _import_file(where, spec)
    else:
        obj = _import_module(where, spec)
    for part in attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise InputError(f"method {spec!r}: {where!r} has no attribute {attr!r}") from None
    return obj, attr.split(".")[-1], target, False


def load_method(spec: str) -> MethodAdapter:
    """A :class:`MethodAdapter` from a command-line specification.

    ``[NAME=]TARGET[,option...]`` where TARGET is ``module:attr`` (attr may be dotted),
    ``path/to/file.py:attr``, or a bare name published in the entry-point group
    ``dualgrasp.methods``. Options: ``outward``/``inward``, ``3d``/``2d``,
    ``metric``/``verdict``, ``vectorized``/``per-pair``, ``mu``/``rad``/``deg``. The target
    may be a callable or a :class:`MethodAdapter`; options override its conventions. If
    ``module`` is not importable, the current directory is searched too.

    Raises
    ------
    InputError
        With a one-line message for a bad specification, a module that cannot be
        imported, a missing attribute, or an object that is not callable.

    Examples
    --------
    >>> a = load_method("hyp=math:hypot,outward,3d,metric")
    >>> a.name, a.normals, a.dims, a.kind, a.source
    ('hyp', 'outward', 3, 'metric', 'math:hypot')
    >>> load_method("math:nothing")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: method 'math:nothing': 'math' has no attribute 'nothing'
    >>> load_method("math:pi")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: method 'math:pi': math:pi is a float, not a callable or a MethodAdapter
    """
    if not isinstance(spec, str) or not spec.strip():
        raise InputError("empty method specification")
    text = spec.strip()
    name: str | None = None
    m = re.match(r"^([A-Za-z_][\w.\-]*)=(.+)$", text)
    if m:
        name, text = m.group(1), m.group(2)
    target, *opts = [t.strip() for t in text.split(",")]
    if not target:
        raise InputError(f"method {spec!r}: no import path or entry-point name")
    changes: dict[str, Any] = {}
    for opt in opts:
        key = opt.lower()
        if key not in OPTIONS:
            raise InputError(
                f"method {spec!r}: unknown option {opt!r} (known: {', '.join(OPTIONS)})"
            )
        field_name, value = OPTIONS[key]
        if field_name in changes and changes[field_name] != value:  # rad and deg: which one?
            other = next(k for k, (f, v) in OPTIONS.items() if f == field_name and v == changes[field_name])  # fmt: skip
            raise InputError(f"method {spec!r}: options {other!r} and {opt!r} contradict each other (both set its {field_name})")  # fmt: skip
        changes[field_name] = value
    obj, default_name, source, entry_point = _resolve_target(target, spec)
    if name is None and (entry_point or not isinstance(obj, external.MethodAdapter)):
        # The name the user typed (entry point), or the attribute's; an adapter keeps its own.
        name = default_name
    return _adapter_of(obj, name, source, changes, spec)


def _adapter_of(
    obj: Any, name: str | None, source: str | None, changes: dict[str, Any], spec: str
) -> MethodAdapter:
    if isinstance(obj, external.MethodAdapter):
        updates = dict(changes)
        if name is not None:
            updates["name"] = name
        if obj.source is None and source is not None:
            updates["source"] = source
        return obj.with_options(**updates) if updates else obj
    if not callable(obj):
        raise InputError(
            f"method {spec!r}: {source or spec} is a {type(obj).__name__}, not a callable or a "
            "MethodAdapter"
        )
    return external.MethodAdapter(obj, name=name, source=source, **changes)


def as_adapter(obj: Any, name: str | None = None) -> MethodAdapter:
    """A :class:`MethodAdapter` from a callable, an adapter, or a specification string.

    Examples
    --------
    >>> as_adapter(abs, "a").name, as_adapter("math:hypot").name
    ('a', 'hypot')
    >>> as_adapter(3)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: method 3: an int is not a callable, a MethodAdapter or an import path
    """
    if isinstance(obj, str):
        adapter = load_method(obj)
        return adapter.with_options(name=name) if name is not None else adapter
    if isinstance(obj, external.MethodAdapter):
        return obj.with_options(name=name) if name is not None and name != obj.name else obj
    if callable(obj):
        return external.MethodAdapter(obj, name=name)
    article = "an" if type(obj).__name__[0] in "aeiou" else "a"
    raise InputError(
        f"method {name or obj!r}: {article} {type(obj).__name__} is not a callable, a "
        "MethodAdapter or an import path"
    )
