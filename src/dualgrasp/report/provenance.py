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

__all__ = ["provenance", "command_line", "report_date", "versions", "backend_settings"]

#: The packages whose versions decide a report's numbers or its figures' bytes.
_PACKAGES = ("numpy", "clarabel", "matplotlib")


def versions() -> dict[str, str]:
    """dualgrasp's version and those of the packages that decide the numbers and figures."""
    out = {"dualgrasp": __version__}
    for name in _PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:  # pragma: no cover - all are dependencies
            out[name] = "not installed"
    return out


def report_date(*, reproducible: bool = False) -> str | None:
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
    >>> command_line(["ipykernel_launcher.py", "-f", "x.json"]) is None
    True
    """
    argv = list(sys.argv if argv is None else argv)
    if not argv:
        return None
    prog = Path(argv[0])
    if prog.name == "dualgrasp" or (prog.name == "__main__.py" and prog.parent.name == "dualgrasp"):
        return shlex.join(["dualgrasp", *argv[1:]])
    return None


def backend_settings(backend: str) -> dict[str, Any]:
    """The solver settings every program of ``backend`` ran with (where they differ from
    Clarabel's defaults; the methods that call no solver have none)."""
    from dualgrasp.closure.clarabel_backend import settings_overrides

    return {"solver": "Clarabel", "via": backend, "settings": dict(settings_overrides())}


def provenance(
    *,
    command: str | None = None,
    reproducible: bool = False,
    backend: str | None = None,
    band: float | None = None,
    samples: int | None = None,
    mode: str | None = None,
    extra: Mapping[str, Any] | None = None,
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
    """
    out: dict[str, Any] = {
        "date": report_date(reproducible=reproducible),
        "command": command if command is not None else command_line(),
        "versions": versions(),
        "backend": backend,
        "backend_settings": backend_settings(backend) if backend else None,
        "band_rad": band,
        "samples": samples,
        "mode": mode,
    }
    out.update(extra or {})
    return out
