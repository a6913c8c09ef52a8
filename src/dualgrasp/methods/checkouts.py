"""A user's checkout of graspnetAPI or Dex-Net, loaded without installing its dependencies.

Both projects score two-finger grasps with ``PointGraspMetrics3D.force_closure(c1, c2,
friction_coef, use_abs_value=True)`` in ``.../dexnet/grasping/quality.py``: two contact
objects with ``.point`` and an *outward* ``.normal``. Their packages need Python 2-era
dependencies (meshpy, autolab_core, pyhull, mayavi...) that the two-contact test never
calls, so the file is run here on its own: every import that this environment cannot
satisfy, and every import relative to their package, is replaced by a placeholder that
fails only if the code *uses* it. Nothing is installed and nothing of theirs is copied:
the user's file is read from the path they give, each time.

The test is then adapted to dualgrasp's convention, ``f(points (2, d), normals (2, d), mu)``
with inward normals (`dualgrasp.methods.grasp_external`), so that the n-contact diagnosis
and the score audit (`dualgrasp.diagnosis.scores`) can ask it.

Examples
--------
>>> CHECKOUTS["graspnet"]
'graspnetAPI/utils/dexnet/grasping/quality.py'
"""

from __future__ import annotations

import builtins
import contextlib
import io
import logging
import subprocess
import types
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp.errors import InputError
from dualgrasp.methods.grasp_external import GraspFunction

__all__ = [
    "CHECKOUTS",
    "QP_DEFAULTS",
    "Checkout",
    "checkout_function",
    "checkout_qp_function",
    "load_checkout",
    "run_file",
]

log = logging.getLogger(__name__)

#: Where each project keeps its grasp metrics, relative to the root of a checkout.
CHECKOUTS: dict[str, str] = {
    "graspnet": "graspnetAPI/utils/dexnet/grasping/quality.py",
    "dexnet": "src/dexnet/grasping/quality.py",
}

#: The class that holds the metrics in both projects.
METRICS_CLASS = "PointGraspMetrics3D"


class _AbsentObject:
    """An instance of a class the checkout imports from a missing package (``PointGrasp``,
    ``GraspableObject3D``...): anything may be set on it."""


class _Absent(types.ModuleType):
    """A module the checkout imports and this environment lacks: its attributes are more
    placeholders (a class for a capitalised name, so that ``isinstance`` works against it),
    and calling one says which dependency is missing."""

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        if name[:1].isupper():
            cls = type(name, (_AbsentObject,), {"__module__": self.__name__})
            object.__setattr__(self, name, cls)  # the same class on every import of it
            return cls
        return _Absent(f"{self.__name__}.{name}")

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        raise InputError(f"the checkout's code called {self.__name__}, which is not installed here")  # fmt: skip

    def __getitem__(self, key: Any) -> Any:
        return _Absent(f"{self.__name__}[{key!r}]")

    def __setitem__(self, key: Any, value: Any) -> None:
        pass  # module-level settings such as cvx.solvers.options[...] = False


class _ScipyHull:
    """pyhull's ``ConvexHull(points)``: ``.vertices`` lists each (triangulated) facet's point
    indices, empty when qhull cannot build the hull (as pyhull returns it)."""

    def __init__(self, points: Any) -> None:
        from scipy.spatial import ConvexHull, QhullError

        try:
            self.vertices = [list(map(int, f)) for f in ConvexHull(np.asarray(points, dtype=float)).simplices]  # fmt: skip
        except (QhullError, ValueError):
            self.vertices = []


def _pyhull() -> types.ModuleType:
    m = types.ModuleType("pyhull.convex_hull")
    m.ConvexHull = _ScipyHull  # type: ignore[attr-defined]
    return m


#: Modules stood in for by a maintained library doing the same job: pyhull (qhull for
#: Python 2, unmaintained since 2017; on NumPy 2 it hands qhull "np.float64(...)" strings and
#: returns no hull, so ferrari_canny_L1 would return 0 for every grasp) by scipy's qhull.
SUBSTITUTES: dict[str, Callable[[], types.ModuleType]] = {"pyhull.convex_hull": _pyhull}


def _importer(real: Callable[..., Any]) -> Callable[..., Any]:
    def imp(name: str, globals: Any = None, locals: Any = None, fromlist: Any = (), level: int = 0) -> Any:  # fmt: skip
        if level == 0 and name in SUBSTITUTES:
            sub = SUBSTITUTES[name]()
            if fromlist:
                return sub
            parent = types.ModuleType(name.split(".")[0])
            setattr(parent, name.split(".", 1)[1], sub)
            return parent
        if level == 0:
            try:
                return real(name, globals, locals, fromlist, level)
            except ImportError:
                log.info("checkout import %s: not installed, a placeholder", name)
            except Exception as exc:
                log.info("checkout import %s failed (%s): a placeholder", name, exc)
        return _Absent(("." * level) + (name or ""))

    return imp


@dataclass(frozen=True)
class Checkout:
    """A loaded ``quality.py``: where it came from and the class it defines."""

    kind: str
    file: Path
    commit: str | None
    metrics: Any
    namespace: dict[str, Any]

    def describe(self) -> str:
        at = f" @ {self.commit}" if self.commit else ""
        return f"{self.kind} {self.file}{at}"


def _git(path: Path, *args: str) -> str | None:
    try:
        out = subprocess.run(["git", "-C", str(path), *args], capture_output=True, text=True, timeout=10, check=False)  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def _commit(path: Path, file: Path) -> str | None:
    """The checkout's HEAD commit, when it is a git work tree and git is installed, marked
    when the file read differs from it (the commit alone would not say what ran)."""
    head = _git(path, "rev-parse", "HEAD")
    top = _git(path, "rev-parse", "--show-toplevel")
    if head is None or len(head) != 40 or top is None:
        return None
    try:
        rel = file.resolve().relative_to(Path(top).resolve()).as_posix()
    except ValueError:
        return None
    # the file's bytes against the commit's blob (whatever state the index is in)
    same = _git(path, "hash-object", str(file.resolve())) == _git(path, "rev-parse", f"HEAD:{rel}")
    return head + ("" if same else " with local changes to the file")


def _quality_file(path: Path, kind: str) -> Path:
    if path.is_file():
        return path
    if path.is_dir():
        f = path / CHECKOUTS[kind]
        if f.is_file():
            return f
        raise InputError(f"{path}: no {CHECKOUTS[kind]} in this directory (is it a {kind} checkout?)")  # fmt: skip
    raise InputError(f"{path}: no such file or directory")


def load_checkout(path: str | Path, kind: str = "graspnet") -> Checkout:
    """Run a checkout's ``quality.py`` (or any file defining ``PointGraspMetrics3D``).

    Parameters
    ----------
    path : str or Path
        The checkout's root (``CHECKOUTS[kind]`` is found under it) or the file itself.
    kind : {"graspnet", "dexnet"}

    Raises
    ------
    InputError
        When the file is missing, does not run, or defines no ``PointGraspMetrics3D``.
    """
    if kind not in CHECKOUTS:
        raise InputError(f"checkout kind must be one of {', '.join(CHECKOUTS)}; got {kind!r}")
    root = Path(path).expanduser()
    file = _quality_file(root, kind)
    namespace = run_file(file, kind)
    metrics = namespace.get(METRICS_CLASS)
    if metrics is None or not callable(getattr(metrics, "force_closure", None)):
        raise InputError(f"{file}: defines no {METRICS_CLASS}.force_closure")
    commit = _commit(root if root.is_dir() else file.parent, file)
    return Checkout(kind=kind, file=file, commit=commit, metrics=metrics, namespace=namespace)


def run_file(file: Path, kind: str = "checkout") -> dict[str, Any]:
    """Run one Python file of a checkout with placeholders for what it cannot import; its
    module namespace."""
    try:
        source = file.read_text(encoding="utf-8")
        code = compile(source, str(file), "exec")
    except (OSError, UnicodeDecodeError, SyntaxError, ValueError) as exc:
        raise InputError(f"{file}: cannot be read as Python ({exc})") from None
    env = dict(vars(builtins))
    env["__import__"] = _importer(builtins.__import__)
    module = types.ModuleType(f"_dualgrasp_checkout_{kind}_{file.stem}")
    module.__dict__.update({"__builtins__": env, "__file__": str(file), "__package__": ""})
    try:
        exec(code, module.__dict__)  # the user's own file, at the path they gave
    except Exception as exc:  # any failure of their module is one line
        raise InputError(f"{file}: running it failed: {type(exc).__name__}: {exc}") from None
    return module.__dict__


def _quietly(call: Callable[..., Any], *args: Any) -> Any:
    """Call the checkout's code with its prints, warnings and log lines kept off the user's
    output (their ``print('Force computation failed')`` would break a JSON on stdout)."""
    out = io.StringIO()
    level = logging.root.manager.disable
    logging.disable(logging.WARNING)  # their logging.warning("Convex hull could not be computed")
    try:
        with contextlib.redirect_stdout(out), warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            result = call(*args)
    finally:
        logging.disable(level)
    for line in out.getvalue().splitlines():
        log.debug("checkout printed: %s", line)
    for w in caught:
        log.debug("checkout warned: %s", w.message)
    return result


class _Contact:
    """The two attributes ``force_closure`` reads of Dex-Net's ``Contact3D``."""

    __slots__ = ("point", "normal")

    def __init__(self, point: np.ndarray, normal: np.ndarray) -> None:
        self.point = point
        self.normal = normal


def checkout_function(path: str | Path, kind: str = "graspnet", *, use_abs_value: bool | None = None) -> GraspFunction:  # fmt: skip
    """The checkout's two-contact ``force_closure`` as a dualgrasp grasp function.

    Called on two contacts with their points and *inward* normals, it hands the project's
    function two contacts with ``normal = -inward`` (its convention: it negates them back).
    ``use_abs_value`` is passed only when given (default: the project's own default). A grasp
    of other than two contacts is undecided (the projects send those to their QP).

    Examples
    --------
    >>> import tempfile, textwrap, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "q.py").write_text(textwrap.dedent('''
    ...     import meshpy.sdf_file            # not installed: a placeholder
    ...     class PointGraspMetrics3D:
    ...         @staticmethod
    ...         def force_closure(c1, c2, friction_coef, use_abs_value=True):
    ...             return int(friction_coef > 0.5)
    ... '''))
    >>> gf = checkout_function(d / "q.py")
    >>> gf.fn([[0, 0, 0], [1, 0, 0]], [[1, 0, 0], [-1, 0, 0]], 0.6), gf.normals
    (True, 'inward')
    """
    co = load_checkout(path, kind)
    test = co.metrics.force_closure
    extra = {} if use_abs_value is None else {"use_abs_value": bool(use_abs_value)}

    def force_closure(points: Any, normals: Any, mu: float) -> bool | None:
        P = np.asarray(points, dtype=float)
        N = np.asarray(normals, dtype=float)
        if P.shape[0] != 2:
            return None
        c1, c2 = _Contact(P[0], -N[0]), _Contact(P[1], -N[1])
        return bool(_quietly(lambda: test(c1, c2, float(mu), **extra)))

    flag = "" if use_abs_value is None else f", use_abs_value={bool(use_abs_value)}"
    return GraspFunction(
        fn=force_closure, name=f"{kind}.force_closure",
        source=f"{co.describe()}: {METRICS_CLASS}.force_closure{flag}",
    )  # fmt: skip


#: The parameters of the QP force-closure test, as Dex-Net's test configuration and
#: GraspNet's ``get_config`` give them (``finger_radius`` is ``grasp_matrix``'s default).
QP_DEFAULTS: dict[str, Any] = {
    "num_cone_faces": 8, "soft_fingers": 1, "quality_type": "quasi_static",
    "all_contacts_required": 1, "check_approach": False, "torque_scaling": 0.01,
    "wrench_norm_thresh": 0.001, "wrench_regularizer": 1e-10,
}  # fmt: skip


#: The checkout's quality methods this adapter runs: a verdict (the QP) or a metric.
QUALITY_METHODS = {"force_closure_qp": "verdict", "ferrari_canny_L1": "metric"}


def checkout_qp_function(path: str | Path, kind: str = "dexnet", *, quality_method: str = "force_closure_qp", approach: str = "jaw", **params: Any) -> GraspFunction:  # fmt: skip
    """The checkout's ``grasp_quality`` with ``quality_method`` (``force_closure_qp``, a
    verdict; ``ferrari_canny_L1``, a metric: closure when > 0), as a dualgrasp grasp function
    of any number of contacts.

    Each call builds the checkout's own ``Contact3D`` objects (from its ``contacts.py``)
    without their SDF: the point, the *outward* normal, and the approach direction
    (``approach="jaw"``: the contacts' line, as two closing jaws, towards the centroid for n
    contacts, so that their friction cone first checks that the jaw would not slip;
    ``"none"``: no approach, unit normal force, no slip check), on an
    object whose moment arms are taken from the contacts' centroid (Dex-Net takes the
    mesh's centre of mass, which the grasp alone does not give), handed over by the grasp's
    ``close_fingers``. Then the checkout's own ``grasp_quality`` computes the cones, the torques, the grasp matrix and the QP (cvxopt,
    which must be installed). ``params`` override `QP_DEFAULTS`.
    """
    co = load_checkout(path, kind)
    ns = co.namespace
    contacts = run_file(co.file.with_name("contacts.py"), kind)
    contact_cls = contacts.get("Contact3D")
    if contact_cls is None:
        raise InputError(f"{co.file.with_name('contacts.py')}: defines no Contact3D")
    if quality_method not in QUALITY_METHODS:
        raise InputError(f"quality method must be one of {', '.join(QUALITY_METHODS)}; got {quality_method!r}")  # fmt: skip
    if approach not in ("jaw", "none"):
        raise InputError(f"approach must be jaw or none; got {approach!r}")
    config = {**QP_DEFAULTS, **params, "quality_method": quality_method}
    base: Any = ns.get("GraspQualityConfig")
    grasp_cls: Any = ns.get("PointGrasp")
    object_cls: Any = ns.get("GraspableObject3D")
    if not all(isinstance(c, type) for c in (base, grasp_cls, object_cls)):
        raise InputError(f"{co.file}: its GraspQualityConfig, PointGrasp and GraspableObject3D are not classes here (placeholders expected)")  # fmt: skip

    class Params(base):  # the checkout's own (placeholder) config class: isinstance holds
        def __init__(self, values: dict[str, Any]) -> None:
            self.__dict__.update(values)

        def keys(self) -> Any:
            return self.__dict__.keys()

    class _Surface:
        def transform_pt_obj_to_grid(self, p: Any, direction: bool = False) -> Any:
            return p

        def on_surface(self, p: Any) -> tuple[bool, float]:
            return True, 0.0

    def quality(points: Any, normals: Any, mu: float) -> float:
        P = np.asarray(points, dtype=float)
        N = np.asarray(normals, dtype=float)
        obj = object_cls()
        obj.sdf = _Surface()
        centre = P.mean(axis=0)
        obj.moment_arm = lambda x: x - centre
        cs = []
        for i in range(len(P)):
            c = contact_cls.__new__(contact_cls)  # without __init__: it reads the SDF
            toward = (P[1 - i] if len(P) == 2 else centre) - P[i]
            c.__dict__.update(
                graspable_=obj, point_=P[i],
                in_direction_=toward / np.linalg.norm(toward) if approach == "jaw" else None,
                friction_cone_=None, normal_=-N[i], surface_info_=None,
            )  # fmt: skip
            cs.append(c)
        grasp = grasp_cls()
        grasp.close_fingers = lambda *a, **k: (True, cs)  # the jaws touch where we say
        q = _quietly(co.metrics.grasp_quality, grasp, obj, Params({**config, "friction_coef": float(mu)}))  # fmt: skip
        return float(q)

    shown = ", ".join(f"{k}={v}" for k, v in sorted(config.items()) if k != "quality_type")
    return GraspFunction(
        fn=quality, name=f"{kind}.{quality_method}", kind=QUALITY_METHODS[quality_method],
        source=f"{co.describe()}: {METRICS_CLASS}.grasp_quality ({shown}, approach {approach})",
    )  # fmt: skip


#: ``KIND=PATH`` of a checkout's test: its two-contact ``force_closure`` (graspnet, dexnet),
#: its QP (``-qp``) or its Ferrari-Canny metric (``-fc``) through ``grasp_quality``.
CHECKOUT_KINDS = ("graspnet", "dexnet", "graspnet-qp", "dexnet-qp", "graspnet-fc", "dexnet-fc")


def checkout_scorer(spec: str, *, soft_fingers: int = 1, approach: str = "jaw") -> GraspFunction:
    """``KIND=PATH`` (:data:`CHECKOUT_KINDS`) as a grasp function.

    Examples
    --------
    >>> checkout_scorer("other=x")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: checkout 'other=x': expected KIND=PATH with KIND one of graspnet, dexnet, graspnet-qp, dexnet-qp, graspnet-fc, dexnet-fc
    """
    kind, _, target = spec.partition("=")
    if kind not in CHECKOUT_KINDS or not target:
        raise InputError(f"checkout {spec!r}: expected KIND=PATH with KIND one of {', '.join(CHECKOUT_KINDS)}")  # fmt: skip
    project, _, method = kind.partition("-")
    if not method:
        return checkout_function(target, project)
    quality = "force_closure_qp" if method == "qp" else "ferrari_canny_L1"
    return checkout_qp_function(target, project, quality_method=quality, approach=approach, soft_fingers=soft_fingers)  # fmt: skip
