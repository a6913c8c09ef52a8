"""The one registry of oracles: every built-in way of deciding grasps, pairs and n-contact.

:data:`ORACLES` lists every built-in :class:`~dualgrasp.oracle.Oracle` in report order: the
pair methods (:mod:`dualgrasp.methods.builtin`, the fast paths of the n = 2, d = 2 grasps of a
shape's samples) and the n-contact oracles (:mod:`dualgrasp.grasps.oracles`, 2-D and 3-D; the
mesh layer runs them on its jaw contacts). Adding an oracle is one class and one line in its
module's tuple. An oracle is identified by ``(input, name)``; a family's members by
``(family, backend)`` and, for the n-contact programs, the cone (:func:`twin`), never by
parsing a name. The views by input (:data:`REGISTRY` for pairs, :data:`GRASP_REGISTRY` for
grasps) are read-only mappings built once from :data:`ORACLES` (no mutable global state).

External methods (users' functions) are not registered: they are wrapped per call
(:func:`dualgrasp.methods.external.as_method`, :mod:`dualgrasp.methods.grasp_external`);
``dualgrasp methods`` lists the ones published through the ``dualgrasp.methods`` entry points
beside the built-ins.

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
>>> grasp_method_names()
('socp', 'lp', 'lp_circumscribed', 'hull', 'closed_form', 'socp_cvxpy', 'lp_cvxpy', 'socp_triage')
>>> twin(get_grasp_method("lp"), "cvxpy").name
'lp_cvxpy'
>>> len(ORACLES), sorted({o.input for o in ORACLES})
(17, ['grasps', 'pairs'])
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType
from typing import Any, TypeVar

from dualgrasp.config import SOLVER_CHOICES
from dualgrasp.errors import InputError
from dualgrasp.grasps.base import GraspMethod
from dualgrasp.grasps.oracles import GRASP_METHODS
from dualgrasp.methods.base import Method
from dualgrasp.methods.builtin import (
    ClosedFormMethod,
    DualMethod,
    DualProjectiveMethod,
    ProgramMethod,
)
from dualgrasp.oracle import DEFAULTS, INPUTS, Oracle

__all__ = [
    "ORACLES",
    "BUILTIN",
    "REGISTRY",
    "GRASP_METHODS",
    "GRASP_REGISTRY",
    "get_oracle",
    "oracles_where",
    "twin",
    "resolve",
    "get_method",
    "method_names",
    "default_method_names",
    "methods_where",
    "family_member",
    "get_grasp_method",
    "grasp_method_names",
    "default_grasp_methods",
    "grasp_methods_where",
    "resolve_grasp_methods",
]

_O = TypeVar("_O", bound=Oracle)

#: Every built-in pair method, in report order.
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

#: Every built-in oracle, pairs first, each input in report order.
ORACLES: tuple[Oracle, ...] = (*BUILTIN, *GRASP_METHODS)

_BY_KEY: Mapping[tuple[str, str], Oracle] = MappingProxyType({o.key: o for o in ORACLES})
if len(_BY_KEY) != len(ORACLES):  # pragma: no cover - a programming error, caught on import
    raise RuntimeError("two built-in oracles share an input and a name")
if not all((i, n) in _BY_KEY for i, names in DEFAULTS.items() for n in names):  # pragma: no cover
    raise RuntimeError("config's default methods name an oracle that is not built in")

#: Pair method name -> method, read-only.
REGISTRY: Mapping[str, Method] = MappingProxyType({m.name: m for m in BUILTIN})
#: n-contact oracle name -> oracle, read-only.
GRASP_REGISTRY: Mapping[str, GraspMethod] = MappingProxyType({m.name: m for m in GRASP_METHODS})

# How an unknown name is reported, per input (the messages of version 0.1).
_WHAT = {"pairs": "method", "grasps": "grasp method"}


def get_oracle(name: str, input: str = "pairs") -> Oracle:
    """The built-in oracle ``name`` of ``input``; InputError naming the known ones otherwise.

    Examples
    --------
    >>> get_oracle("hull", "grasps").capabilities.decides
    ('force_closure', 'epsilon')
    """
    if input not in INPUTS:
        raise InputError(f"input must be one of {', '.join(INPUTS)}, got {input!r}")
    try:
        return _BY_KEY[(input, name)]
    except (KeyError, TypeError):
        known = ", ".join(o.name for o in ORACLES if o.input == input)
        raise InputError(f"unknown {_WHAT[input]} {name!r} (known: {known})") from None


def oracles_where(**properties: Any) -> list[Oracle]:
    """The built-in oracles whose declared attributes equal ``properties``.

    Examples
    --------
    >>> [o.name for o in oracles_where(family="socp", backend="cvxpy")]
    ['socp_cvxpy', 'socp_cvxpy']
    """
    return _where(ORACLES, properties)


def _where(oracles: Sequence[_O], properties: Mapping[str, Any]) -> list[_O]:
    """The oracles whose declared attributes equal ``properties`` (every ``*_where``)."""
    return [o for o in oracles if all(getattr(o, k) == v for k, v in properties.items())]


def _cones(oracle: Oracle) -> tuple[str, ...]:
    return oracle.capabilities.cones


def twin(oracle: Oracle, backend: str) -> Oracle | None:
    """The member of ``oracle``'s family on ``backend``: same input, family and cones.

    An oracle that calls no solver has no backend: it is its own member for every one.
    None when the family has no member there.
    """
    if oracle.backend is None:
        return oracle
    for o in ORACLES:
        if (o.input, o.family, o.backend, _cones(o)) == (oracle.input, oracle.family, backend, _cones(oracle)):  # fmt: skip
            return o
    return None


def _requested(methods: Sequence[str] | str | None, input: str) -> list[str]:
    if methods is None:
        return list(DEFAULTS[input])
    if isinstance(methods, str):
        return [m.strip() for m in methods.split(",") if m.strip()]
    return [str(m) for m in methods]


def resolve(
    methods: Sequence[str] | str | None,
    *,
    input: str = "pairs",
    backend: str = "direct",
    cone: str = "all",
) -> list[str]:
    """The oracle names to run, from ``--methods``, ``--solver`` and (n-contact) ``--cone``.

    A direct solver oracle is replaced by its family's member on the chosen backend
    (``--solver cvxpy``: ``lp`` runs as ``lp_cvxpy``; kept when the family has no member
    there); ``--solver both`` runs both, the cvxpy members after every direct one.
    ``cone="exact"`` keeps only the oracles of the exact cones.

    Examples
    --------
    >>> resolve(None, backend="both")
    ['dual', 'dual_projective', 'closed_form', 'lp', 'socp', 'lp_cvxpy', 'socp_cvxpy']
    >>> resolve("dual,lp", backend="cvxpy")
    ['dual', 'lp_cvxpy']
    >>> resolve(None, input="grasps", backend="both", cone="exact")
    ['socp', 'closed_form', 'socp_cvxpy']
    """
    if backend not in SOLVER_CHOICES:
        raise InputError(f"solver must be direct, cvxpy or both, got {backend!r}")
    names = _requested(methods, input)
    if not names:
        raise InputError("no methods given")
    chosen = [get_oracle(n, input) for n in names]
    backends = ("direct", "cvxpy") if backend == "both" else (backend,)
    out: list[str] = []
    later: list[str] = []  # the cvxpy members of `both` come after every direct oracle
    for oracle in chosen:
        for k, path in enumerate(backends):
            member = twin(oracle, path) if oracle.backend == "direct" else oracle
            if member is None and k == 0:
                member = oracle
            if member is not None and (k == 0 or member is not oracle):
                (later if k else out).append(member.name)
    names = list(dict.fromkeys(out + later))  # first occurrence of each, in order
    if cone == "exact":
        names = [n for n in names if _cones(get_oracle(n, input)) == ("exact",)]
    return names


# The pair methods' names (the API of version 0.1).


def get_method(name: str) -> Method:
    """The built-in pair method called ``name``; InputError naming the known ones otherwise."""
    oracle = get_oracle(name, "pairs")
    assert isinstance(oracle, Method)  # every "pairs" oracle is one (ORACLES is built so)
    return oracle


def method_names() -> tuple[str, ...]:
    """Every built-in pair method name, in report order."""
    return tuple(REGISTRY)


def default_method_names() -> tuple[str, ...]:
    """The pair methods run when the user names none."""
    return tuple(m.name for m in BUILTIN if m.default)


def methods_where(**properties: Any) -> list[Method]:
    """The built-in pair methods whose declared attributes equal ``properties``.

    Examples
    --------
    >>> [m.name for m in methods_where(decides="sign_blind")]
    ['dual', 'dual_projective']
    """
    return _where(BUILTIN, properties)


def family_member(method: Method, backend: str) -> Method | None:
    """:func:`twin` of a pair method (None if the family has no member on ``backend``)."""
    member = twin(method, backend)
    return member if isinstance(member, Method) else None


# The n-contact oracles' names (the API of version 0.1's dualgrasp.methods.registry).


def get_grasp_method(name: str) -> GraspMethod:
    """The built-in n-contact oracle called ``name``; InputError naming the known ones otherwise."""
    oracle = get_oracle(name, "grasps")
    assert isinstance(oracle, GraspMethod)  # every "grasps" oracle is one
    return oracle


def grasp_method_names() -> tuple[str, ...]:
    """Every built-in n-contact oracle name, in report order."""
    return tuple(GRASP_REGISTRY)


def default_grasp_methods() -> tuple[str, ...]:
    """The n-contact oracles run when the user names none."""
    return tuple(m.name for m in GRASP_METHODS if m.default)


def grasp_methods_where(**properties: Any) -> list[GraspMethod]:
    """The n-contact oracles whose declared attributes equal ``properties``."""
    return _where(GRASP_METHODS, properties)


def resolve_grasp_methods(
    methods: Sequence[str] | str | None, *, backend: str = "direct", cone: str = "all"
) -> list[str]:
    """:func:`resolve` for n-contact oracles (``check --grasps``' ``--methods``, ``--solver``, ``--cone``)."""
    return resolve(methods, input="grasps", backend=backend, cone=cone)
