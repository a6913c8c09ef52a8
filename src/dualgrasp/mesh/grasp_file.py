"""Users' own parallel-jaw grasps from a JSON file.

Layout (``point`` on the closing axis, ``axis`` its direction, ``plane_normal`` the closing
plane's normal, perpendicular to the axis; vectors need not be unit)::

    {"grasps": [{"point": [0, 0, 0], "axis": [1, 0, 0], "plane_normal": [0, 0, 1]}, ...]}

A bare list of such objects is accepted too. Besides these keys a grasp (and the top-level
object) may carry only ``name``, ``id``, ``source`` and ``description``, which are not read:
any other key is refused by name, so a misspelt or unsupported field (a width, a friction
value) is never dropped silently. Every problem is one line naming the file and the grasp
(by its index) and quoting no more of the file than a key's first characters.

Examples
--------
>>> import json, tempfile, pathlib
>>> f = pathlib.Path(tempfile.mkdtemp()) / "g.json"
>>> _ = f.write_text(json.dumps({"grasps": [{"point": [0, 0, 0], "axis": [2, 0, 0], "plane_normal": [0, 0, 1]}]}))
>>> read_jaw_grasps(f).axis.tolist()
[[1.0, 0.0, 0.0]]
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp.config import MAX_COORDINATE, MESH_MAX_BYTES, MESH_MAX_GRASPS
from dualgrasp.errors import InputError, token
from dualgrasp.io.files import parse_json

from .jaw import JawGrasps

__all__ = ["read_jaw_grasps", "write_jaw_grasps"]

_KEYS = ("point", "axis", "plane_normal")
_NOTES = ("name", "id", "source", "description")  # carried along, never read


def _no_unknown_keys(path: Path, where: str, obj: dict[str, Any], known: tuple[str, ...]) -> None:
    unknown = [k for k in obj if k not in known]
    if unknown:  # a misspelt or unsupported field would otherwise be dropped silently
        shown = ", ".join(f'"{token(k)}"' for k in unknown[:5]) + (f" and {len(unknown) - 5} more" if len(unknown) > 5 else "")  # fmt: skip
        raise InputError(f"{path}: {where}unknown key{'s' if len(unknown) > 1 else ''} {shown} (known: {', '.join(known)})")  # fmt: skip


def _vector(path: Path, k: int, key: str, value: Any) -> list[float]:
    if not isinstance(value, list) or len(value) != 3:
        raise InputError(f"{path}: grasp {k}: {key!r} must be a list of 3 numbers")
    # JSON booleans and strings are not numbers (Python's float() would take True and "1")
    if any(isinstance(x, bool) or not isinstance(x, int | float) for x in value):
        raise InputError(f"{path}: grasp {k}: {key!r} must be a list of 3 numbers")
    out = [float(x) for x in value]
    if not all(np.isfinite(out)):
        raise InputError(f"{path}: grasp {k}: {key!r} has a non-finite number")
    if max(abs(x) for x in out) > MAX_COORDINATE:  # norms and ray origins would overflow
        raise InputError(f"{path}: grasp {k}: {key!r} has a number beyond {MAX_COORDINATE:g} in magnitude")  # fmt: skip
    return out


def read_jaw_grasps(path: str | Path) -> JawGrasps:
    """Read and validate a grasp file (see the module docs)."""
    p = Path(path)
    if not p.is_file():
        raise InputError(
            f"{p}: no such grasp file" if not p.exists() else f"{p}: not a regular file"
        )
    if p.stat().st_size > MESH_MAX_BYTES:
        raise InputError(f"{p}: file too large (the limit is {MESH_MAX_BYTES} bytes)")
    try:
        text = p.read_text(encoding="utf-8-sig")  # a BOM from an editor is fine
    except UnicodeDecodeError:
        raise InputError(f"{p}: malformed file: not UTF-8 text") from None
    data = parse_json(text, str(p), needs="a grasp file needs 3")
    if isinstance(data, dict):
        _no_unknown_keys(p, "", data, ("grasps", *_NOTES))
    items = data.get("grasps") if isinstance(data, dict) else data
    if not isinstance(items, list) or not items:
        raise InputError(f'{p}: expected a non-empty list of grasps (or {{"grasps": [...]}})')
    if len(items) > MESH_MAX_GRASPS:  # the --grasps bound holds for a file's grasps too
        raise InputError(f"{p}: {len(items):,} grasps; at most {MESH_MAX_GRASPS:,} (about 2.5 ms each; split the file)")  # fmt: skip
    rows: dict[str, list[list[float]]] = {k: [] for k in _KEYS}
    for k, g in enumerate(items):
        if not isinstance(g, dict):
            raise InputError(f"{p}: grasp {k}: expected an object with {', '.join(_KEYS)}")
        _no_unknown_keys(p, f"grasp {k}: ", g, _KEYS + _NOTES)
        for key in _KEYS:
            if key not in g:
                raise InputError(f"{p}: grasp {k}: missing {key!r}")
            rows[key].append(_vector(p, k, key, g[key]))
    try:
        return JawGrasps.build(rows["point"], rows["axis"], rows["plane_normal"])
    except InputError as exc:
        raise InputError(f"{p}: {exc}") from None


def write_jaw_grasps(path: str | Path, grasps: JawGrasps) -> None:
    """Write grasps in the layout :func:`read_jaw_grasps` reads (atomically)."""
    from dualgrasp._files import atomic_write_json

    atomic_write_json(path, grasps.to_dict())
