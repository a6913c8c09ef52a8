"""Where a report came from: date, command line, versions, backend and its settings.

Every report (the analysis report, the demo's, an audit's) carries the same provenance block,
in its page and in ``summary.json``. The date follows the reproducible-builds convention:
``SOURCE_DATE_EPOCH`` when it is set, else the current UTC time, unless the caller asks for a
reproducible report (``dualgrasp demo``), which records no date so that the committed
``reports/paper/`` is byte-for-byte what ``dualgrasp demo`` writes on a clean checkout.

Examples
--------
>>> p = provenance(command="dualgrasp demo", reproducible=True, backend="direct",
...                band=1e-7, samples=300)
>>> p["date"] is None, p["command"], p["backend"], sorted(p["versions"])
(True, 'dualgrasp demo', 'direct', ['clarabel', 'dualgrasp', 'matplotlib', 'numpy'])

Each input is recorded with a SHA-256 digest (:func:`input_record`): of the file's bytes, or
of the definition of a built-in or generated input (so a changed built-in changes it too):

>>> r = input_record("square", kind="built-in shape", definition={"kind": "polygon", "params": {"side": 1}})
>>> r["name"], r["kind"], len(r["sha256"])
('square', 'built-in shape', 64)
"""

from __future__ import annotations

import datetime as _dt
import os
import shlex
import sys
from collections.abc import Mapping, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

from dualgrasp import __version__
from dualgrasp._files import definition_digest, file_digest

__all__ = [
    "provenance",
    "command_line",
    "report_date",
    "versions",
    "backend_settings",
    "input_record",
    "file_sha256",
    "shape_input",
    "mesh_input",
    "CONTRACT_KEYS",
]

#: The keys every report's provenance block has (the report contract; see
#: :mod:`dualgrasp.report.document`): what made it, from what, and with which packages.
CONTRACT_KEYS = ("date", "command", "versions", "inputs")

#: The packages whose versions decide a report's numbers or its figures' bytes.
_PACKAGES = ("numpy", "clarabel", "matplotlib")


def versions(packages: Sequence[str] = ()) -> dict[str, str]:
    """dualgrasp's version and those of the packages that decide the numbers and figures
    (plus ``packages``, those a report also depends on, such as trimesh for a mesh)."""
    out = {"dualgrasp": __version__}
    for name in (*_PACKAGES, *(p for p in packages if p not in _PACKAGES)):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:  # an optional one (trimesh) may be missing
            out[name] = "not installed"
    return out


def input_record(
    name: str,
    *,
    kind: str,
    path: str | os.PathLike[str] | None = None,
    definition: Any = None,
    sha256: str | None = None,
) -> dict[str, Any]:
    """One input of a report: its name as given, its kind, and a SHA-256 digest.

    The digest is ``sha256`` when given (one already recorded, e.g. by an audit), else the
    file's bytes when ``path`` is a readable file, else the canonical JSON of ``definition``
    (a built-in or generated input has no file: its definition is what decides the result).
    """
    if sha256 is None and path is not None and Path(path).is_file():
        sha256 = file_digest(path)
    if sha256 is None:
        sha256 = definition_digest(definition)
    return {"name": str(name), "kind": kind, "sha256": sha256}


def shape_input(shape: Any) -> dict[str, Any]:
    """The input record of a planar shape: its file's digest, or its definition's."""
    source = dict(getattr(shape, "source", {}) or {})
    path = source.get("path")
    if path is not None and Path(path).is_file():
        kind = source.get(
            "type", "file"
        )  # a shape file says its format ("json file"), not "file file"
        return input_record(str(path), kind=f"{source.get('format', kind) if kind == 'file' else kind} file", path=path)  # fmt: skip
    kind = "built-in shape" if source.get("type") == "builtin" else "generated shape"
    return input_record(shape.name, kind=kind, definition=shape.definition())


def method_inputs(specs: Sequence[str]) -> list[dict[str, Any]]:
    """The input records of the users' methods a report audited (``--method SPEC``): a
    method file (``path.py:attr``) by its bytes, an import path or entry point by its name.

    Examples
    --------
    >>> method_inputs(["mypkg.grasping:fc"])[0]["kind"]
    'method (import path)'
    """
    out = []
    for spec in specs:
        target = str(spec).split(",", 1)[0]  # options after the first comma
        path = target.rsplit(":", 1)[0] if ":" in target else target
        if path.endswith(".py") and Path(path).is_file():
            out.append(input_record(target, kind="method file", path=path))
        else:
            out.append(input_record(target, kind="method (import path)", definition={"method": target}))  # fmt: skip
    return out


def mesh_input(mesh: Any) -> dict[str, Any]:
    """The input record of a mesh: its file's digest, or (a built-in primitive) the digest
    of its vertices and faces."""
    source = dict(getattr(mesh, "source", {}) or {})
    path = source.get("path")
    if path is not None and Path(path).is_file():
        return input_record(str(path), kind="mesh file", path=path)
    tm = mesh.mesh
    definition = {"vertices": [[float(x) for x in v] for v in tm.vertices], "faces": [[int(i) for i in f] for f in tm.faces]}  # fmt: skip
    return input_record(mesh.name, kind="built-in mesh", definition=definition)


#: The SHA-256 of a file's bytes (the name this module exported; :func:`dualgrasp._files.file_digest`).
file_sha256 = file_digest


def report_date(*, reproducible: bool = True) -> str | None:
    """The report's date (UTC, ISO 8601 to the second), or None for a reproducible report.

    ``SOURCE_DATE_EPOCH`` (seconds since 1970, UTC), when set, is used in either case.
    """
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch is not None and epoch.strip().lstrip("-").isdigit():
        when = _dt.datetime.fromtimestamp(int(epoch), tz=_dt.UTC)
    elif reproducible:
        return None
    else:
        when = _dt.datetime.now(tz=_dt.UTC)
    return when.replace(microsecond=0).isoformat().replace("+00:00", "Z")


def command_line(argv: Sequence[str] | None = None) -> str | None:
    """The ``dualgrasp`` command that is running, or None when called from Python.

    Examples
    --------
    >>> command_line(["/usr/bin/dualgrasp", "report", "square", "--angle", "30"])
    'dualgrasp report square --angle 30'
    >>> command_line(["dualgrasp", "report", "square", "--out", "/tmp/r", "--force"])
    'dualgrasp report square --force'
    >>> command_line(["ipykernel_launcher.py", "-f", "x.json"]) is None
    True

    ``--out`` and its value are left out: where a report goes does not change what it says,
    and a report written to two directories is the same bytes.
    """
    argv = list(sys.argv if argv is None else argv)
    if not argv:
        return None
    prog = Path(argv[0])
    if prog.name == "dualgrasp" or (prog.name == "__main__.py" and prog.parent.name == "dualgrasp"):
        return shlex.join(["dualgrasp", *_without_out(argv[1:])])
    return None


#: Keys of a run's records that hold wall time (and the checksum over them): what differs
#: between two runs of the same audit, left out of the records' digest.
TIMING_KEYS = frozenset({"timing", "seconds", "task_seconds", "checksum"})


def results_definition(records: Sequence[Mapping[str, Any]]) -> list[Any]:
    """The records of a run as their digest sees them: without :data:`TIMING_KEYS`, at any
    depth, so that two runs of the same audit have the same digest.

    Examples
    --------
    >>> results_definition([{"key": "a", "seconds": 1.5, "crosscheck": {"pairs": 3, "timing": {}}}])
    [{'key': 'a', 'crosscheck': {'pairs': 3}}]
    """

    def strip(x: Any) -> Any:
        if isinstance(x, Mapping):
            return {k: strip(v) for k, v in x.items() if k not in TIMING_KEYS}
        if isinstance(x, list | tuple):
            return [strip(v) for v in x]
        return x

    return [strip(r) for r in records]


def _without_out(args: Sequence[str]) -> list[str]:
    out, skip = [], False
    for a in args:
        if skip:
            skip = False
        elif a == "--out":
            skip = True
        elif not a.startswith("--out="):
            out.append(a)
    return out


def backend_settings(backend: str) -> dict[str, Any]:
    """The solver settings every program of ``backend`` ran with (where they differ from
    Clarabel's defaults; the methods that call no solver have none)."""
    from dualgrasp.closure.clarabel_backend import settings_overrides

    return {"solver": "Clarabel", "via": backend, "settings": dict(settings_overrides())}


def provenance(
    *,
    command: str | None = None,
    reproducible: bool = True,
    backend: str | None = None,
    band: float | None = None,
    samples: int | None = None,
    mode: str | None = None,
    extra: Mapping[str, Any] | None = None,
    inputs: Sequence[Mapping[str, Any]] = (),
    packages: Sequence[str] = (),
) -> dict[str, Any]:
    """The provenance block of a report (JSON-ready).

    Parameters
    ----------
    command : str, optional
        The command line to record (default :func:`command_line`, None from Python).
    reproducible : bool
        Record no date unless ``SOURCE_DATE_EPOCH`` is set (:func:`report_date`).
    backend, band, samples, mode
        How the cross-check ran: the solver backend (``direct``, ``cvxpy``, ``both``), the
        boundary band (radians), the contacts sampled per shape, the finger mode.
    extra : mapping, optional
        More keys to record.
    inputs : sequence of dict
        What the report was made from, each ``{"name", "kind", "sha256"}`` (:func:`input_record`).
    packages : sequence of str
        More packages whose versions to record (:func:`versions`).
    """
    out: dict[str, Any] = {
        "date": report_date(reproducible=reproducible),
        "command": command if command is not None else command_line(),
        "versions": versions(packages),
        "inputs": [dict(x) for x in inputs],
        "backend": backend,
        "backend_settings": backend_settings(backend) if backend else None,
        "band_rad": band,
        "samples": samples,
        "mode": mode,
    }
    out.update(extra or {})
    return out
