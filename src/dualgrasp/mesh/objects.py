"""Object sets: a directory of mesh files, or a published set installed from the package index.

Published sets (``pip install 'dualgrasp[objects]'``, never committed to this repository):

- ``pybullet:random_urdfs``: the 1000 procedurally generated objects (000-999, OBJ, each a
  union of overlapping convex blobs) shipped in pybullet's ``pybullet_data`` package;
- ``pybullet:objects``: every other OBJ in ``pybullet_data`` (toys, everyday objects,
  robot parts), except the random set.

Examples
--------
>>> resolve_set("no-such-dir")
Traceback (most recent call last):
...
dualgrasp.errors.InputError: no-such-dir: no such directory, and not a known set (known sets: pybullet:random_urdfs, pybullet:objects)
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

from dualgrasp.config import MESH_SUFFIXES
from dualgrasp.errors import InputError

__all__ = ["resolve_set", "KNOWN_SETS", "object_key"]

KNOWN_SETS = ("pybullet:random_urdfs", "pybullet:objects")


def _pybullet_data() -> Path:
    spec = importlib.util.find_spec("pybullet_data")
    if spec is None or spec.origin is None:
        raise InputError(
            "pybullet's data package is not installed: pip install 'dualgrasp[objects]'"
        )
    return Path(spec.origin).parent


def _meshes_under(root: Path) -> list[Path]:
    return sorted(p for p in root.rglob("*") if p.is_file() and p.suffix.lower() in MESH_SUFFIXES)


def resolve_set(spec: str, *, limit: int | None = None) -> list[Path]:
    """The mesh files of a directory or a known set, sorted (the first ``limit``)."""
    if spec in KNOWN_SETS:
        root = _pybullet_data()
        if spec == "pybullet:random_urdfs":
            files = _meshes_under(root / "random_urdfs")
        else:
            files = [p for p in _meshes_under(root) if "random_urdfs" not in p.parts and p.suffix.lower() == ".obj"]  # fmt: skip
    else:
        path = Path(spec)
        if path.is_file():
            if path.suffix.lower() not in MESH_SUFFIXES:
                raise InputError(f"{spec}: not a mesh file (known: {', '.join(MESH_SUFFIXES)})")
            files = [path]
        elif path.is_dir():
            files = _meshes_under(path)
        else:
            raise InputError(f"{spec}: no such directory, and not a known set (known sets: {', '.join(KNOWN_SETS)})")  # fmt: skip
    if not files:
        raise InputError(f"{spec}: no mesh files ({', '.join(MESH_SUFFIXES)}) in it")
    return files[:limit] if limit else files


def object_key(path: Path) -> str:
    """A file-name-safe key of an object: its last two path parts (``123-123.obj``)."""
    parts = path.parts[-2:]
    return "-".join(parts).replace(" ", "_")
