"""Meshes from files (through trimesh) and the built-in primitives, validated.

A :class:`MeshObject` is a triangle mesh with what loading it found said plainly: whether it
is watertight, how many degenerate (zero-area) faces were dropped, its volume, and its units
as the file gives them (coordinates are never rescaled). Broken files are one-line
:class:`~dualgrasp.errors.InputError` messages naming the file and the problem, never
quoting the file (trimesh's exception text can: only its type is named).

Only geometry is read: the file's bytes are handed to trimesh's loader for its suffix with
``skip_materials=True`` and a resolver that refuses every name, so no material library
(an OBJ's ``mtllib``, a PLY's ``TextureFile``) or other referenced file (a glTF buffer or
image by URI) is opened, and no texture, referenced or embedded (a GLB's images), reaches
Pillow, whose EPS decoder would run Ghostscript.

Examples
--------
>>> m = load_mesh("box")
>>> m.watertight, round(m.volume, 6), m.mesh.faces.shape
(True, 1.2, (12, 3))
>>> load_mesh("no-such.obj")
Traceback (most recent call last):
...
dualgrasp.errors.InputError: no built-in mesh or file named 'no-such.obj' (built-in meshes: box, cylinder, sphere)
"""

from __future__ import annotations

import contextlib
import io
import json
import logging
import math
import re
import struct
import threading
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from dualgrasp.config import (
    MAX_COORDINATE,
    MESH_MAX_BYTES,
    MESH_MAX_FACES,
    MESH_MAX_VERTICES,
    MESH_SUFFIXES,
)
from dualgrasp.config import MESH_DEGENERATE_FACE_RTOL as _DEGENERATE_RTOL
from dualgrasp.errors import InputError, token

__all__ = ["MeshObject", "load_mesh", "from_trimesh", "is_mesh_spec", "BUILTIN_MESHES"]

logger = logging.getLogger(__name__)

#: Built-in primitives (trimesh.creation), with the dimensions verification/mesh.md uses.
BUILTIN_MESHES: dict[str, str] = {
    "box": "box 2 x 1 x 0.6 centred at the origin (faces at x = +-1, y = +-0.5, z = +-0.3)",
    "cylinder": "cylinder radius 0.5, height 2 along z, 128 sides",
    "sphere": "icosphere radius 1, 4 subdivisions (5120 faces)",
}


@dataclass(frozen=True, eq=False)
class MeshObject:
    """A validated triangle mesh (outward face normals) and what loading it found.

    Attributes
    ----------
    name : str
    mesh : trimesh.Trimesh
        Faces wound so that face normals point outward (inverted when the volume was negative).
    watertight : bool
        Every edge shared by exactly two faces: ray hits and sections are then exact.
    degenerate_faces : int
        Zero-area faces dropped on loading.
    volume : float
        Enclosed volume (watertight) or the convex hull's (not watertight, said in notes).
    units : str or None
        The units the file states (trimesh's ``units``), None when it states none.
    notes : tuple of str
    source : dict
    """

    name: str
    mesh: Any
    watertight: bool
    degenerate_faces: int
    volume: float
    units: str | None
    notes: tuple[str, ...] = ()
    source: dict[str, Any] = field(default_factory=dict)

    @property
    def scale(self) -> float:
        """The bounding-box diagonal (the length scale of tolerances)."""
        return float(np.linalg.norm(np.ptp(self.mesh.bounds, axis=0)))

    @property
    def rho(self) -> float:
        """Torque scale: largest distance of a vertex from the centre of mass."""
        return float(np.max(np.linalg.norm(self.mesh.vertices - self.centre, axis=1)))

    @property
    def centre(self) -> np.ndarray:
        """Centre of mass (watertight) or of the vertices' bounding box."""
        if self.watertight:
            return np.asarray(self.mesh.center_mass, dtype=float)
        return np.asarray(self.mesh.bounds.mean(axis=0), dtype=float)

    def info(self) -> dict[str, Any]:
        """The summary ``dualgrasp mesh info`` prints."""
        m = self.mesh
        return {
            "name": self.name,
            "vertices": int(len(m.vertices)),
            "faces": int(len(m.faces)),
            "watertight": self.watertight,
            "degenerate_faces_dropped": self.degenerate_faces,
            "volume": self.volume,
            "area": float(m.area),
            "bounds": np.asarray(m.bounds, dtype=float).tolist(),
            "centre": self.centre.tolist(),
            "units": self.units,
            "notes": list(self.notes),
            "source": dict(self.source),
        }


def is_mesh_spec(spec: str) -> bool:
    """True when ``spec`` names a built-in mesh or has a mesh file suffix."""
    return spec in BUILTIN_MESHES or Path(spec).suffix.lower() in MESH_SUFFIXES


def _builtin(name: str) -> Any:
    import trimesh

    if name == "box":
        return trimesh.creation.box(extents=(2.0, 1.0, 0.6))
    if name == "cylinder":
        return trimesh.creation.cylinder(radius=0.5, height=2.0, sections=128)
    return trimesh.creation.icosphere(subdivisions=4, radius=1.0)


def _check_file(path: Path, text: str) -> None:
    if not path.exists():
        known = ", ".join(BUILTIN_MESHES)
        raise InputError(f"no built-in mesh or file named {text!r} (built-in meshes: {known})")
    if path.is_dir():
        raise InputError(f"{text}: is a directory, not a mesh file")
    if not path.is_file():
        raise InputError(f"{text}: not a regular file")
    suffix = path.suffix.lower()
    if suffix not in MESH_SUFFIXES:
        raise InputError(
            f"{text}: unknown mesh file type {suffix or '(none)'!r} (known: {', '.join(MESH_SUFFIXES)})"
        )
    size = path.stat().st_size
    if size == 0:
        raise InputError(f"{text}: empty file")
    if size > MESH_MAX_BYTES:
        raise InputError(f"{text}: file too large ({size} bytes; the limit is {MESH_MAX_BYTES})")


_OBJ_V = re.compile(rb"^v[ \t]", re.M)
_OBJ_F = re.compile(rb"^f[ \t][^\n]*", re.M)
_PLY_ELEMENT = re.compile(rb"^element[ \t]+(vertex|face)[ \t]+(\d+)", re.M)


def _declared_size(data: bytes, file_type: str) -> tuple[int, int] | None:
    """(vertices, faces) a mesh file declares, read from its header or counted over its
    lines without parsing a number (None when the format gives no cheap count: trimesh then
    refuses it or the counts are checked after loading). An OBJ polygon of k corners counts
    k - 2 triangles; an STL's vertices are not shared, so only its faces are counted here
    (the merged vertices are checked after loading)."""
    if file_type == "stl":
        if len(data) >= 84:
            (n,) = struct.unpack_from("<I", data, 80)
            if 84 + 50 * n == len(data):
                return 0, n  # binary STL: the count is in the header
        return 0, data.count(b"endfacet")
    if file_type == "obj":
        faces = sum(max(len(m.split()) - 3, 1) for m in _OBJ_F.findall(data))
        return len(_OBJ_V.findall(data)), faces
    if file_type == "ply":
        head = data[: data.find(b"end_header")] if b"end_header" in data else data[:65536]
        found = {k.decode(): int(v) for k, v in _PLY_ELEMENT.findall(head)}
        return found.get("vertex", 0), found.get("face", 0)
    if file_type == "off":
        words = []
        for line in data[:4096].splitlines():
            line = line.split(b"#", 1)[0].strip()
            words += line.split()
            if len(words) >= 3:
                break
        if words and words[0].upper().endswith(b"OFF"):
            words = words[1:]
        try:
            return int(words[0]), int(words[1])
        except (IndexError, ValueError):
            return None
    if file_type == "glb" and len(data) >= 20 and data[:4] == b"glTF":
        (length,) = struct.unpack_from("<I", data, 12)
        try:
            doc = json.loads(data[20 : 20 + length])
            acc = doc.get("accessors", [])
            verts = faces = 0
            for mesh in doc.get("meshes", []):
                for prim in mesh.get("primitives", []):
                    verts += int(acc[prim["attributes"]["POSITION"]]["count"])
                    faces += int(acc[prim["indices"]]["count"]) // 3 if "indices" in prim else 0
            return verts, faces
        except (ValueError, KeyError, IndexError, TypeError, AttributeError, RecursionError):
            return None  # trimesh refuses a malformed glTF
    return None


def _check_declared(data: bytes, file_type: str, text: str) -> None:
    """Refuse, before trimesh allocates, a mesh larger than the caps (config)."""
    found = _declared_size(data, file_type)
    if found is None:
        return
    verts, faces = found
    if faces > MESH_MAX_FACES:
        raise InputError(f"{text}: the mesh has {faces:,} faces, more than the {MESH_MAX_FACES:,} a mesh may have (simplify it)")  # fmt: skip
    if verts > MESH_MAX_VERTICES:
        raise InputError(f"{text}: the mesh has {verts:,} vertices, more than the {MESH_MAX_VERTICES:,} a mesh may have (simplify it)")  # fmt: skip


class _ReferencedFile(Exception):
    """A mesh file named another file (a glTF buffer by URI): refused, never opened."""


class _NoFiles:
    """A trimesh resolver that opens nothing: every referenced name is refused.

    trimesh asks its resolver for the files a mesh file names (materials, textures, glTF
    buffers); the analysis needs the geometry of the one file given, so none is read.
    """

    file_name = None  # trimesh names unnamed geometry after its resolver's file

    def get(self, name: str, *_: Any, **__: Any) -> bytes:
        raise _ReferencedFile(name)

    __getitem__ = get

    def get_base(self) -> bytes:
        raise _ReferencedFile("")

    def keys(self) -> list[str]:
        return []

    def namespaced(self, namespace: str) -> _NoFiles:
        return self


_QUIET_LOCK = threading.Lock()
_quiet = {"depth": 0, "level": logging.NOTSET}


@contextlib.contextmanager
def _quiet_trimesh() -> Iterator[None]:
    """Mute trimesh's log while it parses (its warnings can quote the file, e.g. a PLY key).

    Left on when debug logging is (``-vv``): the user asked to see everything. Counted under
    a lock, so loads on several threads (an audit's workers) restore the level only once.
    """
    trimesh_log = logging.getLogger("trimesh")  # its modules' loggers inherit its level
    if trimesh_log.isEnabledFor(logging.DEBUG):
        yield
        return
    with _QUIET_LOCK:
        if _quiet["depth"] == 0:
            _quiet["level"] = trimesh_log.level
            trimesh_log.setLevel(logging.CRITICAL + 1)
        _quiet["depth"] += 1
    try:
        yield
    finally:
        with _QUIET_LOCK:
            _quiet["depth"] -= 1
            if _quiet["depth"] == 0:
                trimesh_log.setLevel(_quiet["level"])


def _parse(path: Path, text: str) -> Any:
    import trimesh

    from dualgrasp.io.files import read_input_bytes

    # the bytes, read once and bounded (a regular file only); trimesh gets a stream without
    # a name, so it cannot find the file's directory to look for the files it names
    data = read_input_bytes(path, MESH_MAX_BYTES, what="mesh file")
    if data.startswith(b"\xef\xbb\xbf"):  # an editor's UTF-8 byte-order mark before a text mesh
        data = data[3:]
    file_type = path.suffix.lower().lstrip(".")
    _check_declared(data, file_type, text)
    try:
        # trimesh's processing of hostile coordinates (1e308, NaN) warns from NumPy: no warning
        # may reach the user; from_trimesh then refuses such vertices with the reason
        with warnings.catch_warnings(), np.errstate(all="ignore"), _quiet_trimesh():
            warnings.simplefilter("ignore")
            # geometry only: skip_materials (OBJ mtllib, PLY TextureFile, glTF materials and
            # images are never parsed), and a resolver that refuses every referenced file
            loaded = trimesh.load_mesh(
                io.BytesIO(data), file_type=file_type, resolver=_NoFiles(),
                skip_materials=True, process=False,
            )  # fmt: skip
            # processing merges and drops vertices: a NaN one would vanish and the mesh read
            # as "flat"; check the coordinates as the file gives them, then process
            if isinstance(loaded, trimesh.Trimesh) and len(loaded.vertices):
                _check_coordinates(loaded.vertices, text)
                # geometry only: texture coordinates split vertices along UV seams, and
                # processing would keep them split (the mesh read as open); drop them first
                loaded.visual = trimesh.visual.ColorVisuals()
                _process_at_unit_scale(loaded)
    except InputError:
        raise
    except _ReferencedFile:
        raise InputError(
            f"{text}: the mesh file refers to another file (a buffer by URI); only "
            "self-contained mesh files are read"
        ) from None
    except Exception as exc:  # trimesh raises many types for a malformed file
        # the type, never the text: trimesh's messages can quote the file (a bad line)
        # (an IndexError is, in every format trimesh reads, a face's index past the vertices)
        why = "a face refers to a vertex the file does not have" if isinstance(exc, IndexError) else "trimesh could not parse it"  # fmt: skip
        raise InputError(f"{text}: malformed mesh file ({why}: {type(exc).__name__})") from None
    if not isinstance(loaded, trimesh.Trimesh):
        raise InputError(f"{text}: malformed mesh file: no triangle mesh in it")
    if len(loaded.faces) > MESH_MAX_FACES or len(loaded.vertices) > MESH_MAX_VERTICES:
        # a format whose header understated its size: still refused, now that it is known
        raise InputError(f"{text}: the mesh has {len(loaded.faces):,} triangles and {len(loaded.vertices):,} vertices, more than the {MESH_MAX_FACES:,} and {MESH_MAX_VERTICES:,} a mesh may have (simplify it)")  # fmt: skip
    return loaded


def _process_at_unit_scale(mesh: Any) -> None:
    """trimesh's processing (merging duplicate vertices, dropping unused ones) with its
    merge tolerance relative to the mesh's size.

    trimesh merges vertices closer than an absolute 1e-8: a cube 1e-8 across merged into one
    point, and one 1e12 across overflowed the rounding (int64) and merged too, both then
    refused as "zero volume". Where the largest coordinate is outside [1e-3, 1e3], the
    vertices are scaled by a power of two (exact in floating point) to a largest coordinate
    in [0.5, 1) for the processing, and back.
    """
    v = np.asarray(mesh.vertices, dtype=float)
    top = float(np.abs(v).max()) if v.size else 0.0
    if top == 0.0 or 1e-3 <= top <= 1e3:  # the meshes of every published set: as before
        mesh.process()
        return
    k = 2.0 ** -math.ceil(math.log2(top))
    mesh.vertices = v * k
    mesh.process()
    mesh.vertices = np.asarray(mesh.vertices) / k


def _check_coordinates(vertices: Any, label: str) -> None:
    v = np.asarray(vertices, dtype=float)
    if not np.all(np.isfinite(v)):
        raise InputError(f"{label}: the mesh has non-finite vertex coordinates")
    if v.size and np.abs(v).max() > MAX_COORDINATE:  # areas and volumes would overflow
        raise InputError(f"{label}: a vertex coordinate exceeds {MAX_COORDINATE:g} in magnitude (rescale the mesh)")  # fmt: skip


def from_trimesh(mesh: Any, *, name: str = "mesh", source: dict[str, Any] | None = None) -> MeshObject:  # fmt: skip
    """Validate a ``trimesh.Trimesh``: drop degenerate faces, orient outward, say what was found.

    Raises
    ------
    InputError
        No faces, non-finite coordinates, or zero volume (a flat mesh: nothing to grasp).
    """
    # trimesh computes volumes, centres and hulls with NumPy; a degenerate mesh (a needle,
    # a sliver) makes it divide by zero: no such warning may reach the user, the checks
    # below refuse the mesh with the reason (zero volume), and the results are cached on
    # the mesh, so later reads do not compute them again
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        return _validated(mesh, name=name, source=source)


def _validated(mesh: Any, *, name: str, source: dict[str, Any] | None) -> MeshObject:
    """The checks of :func:`from_trimesh`."""
    import trimesh

    label = (source or {}).get("path", name)
    if mesh is None or len(mesh.faces) == 0:
        raise InputError(f"{label}: the mesh has no faces")
    _check_coordinates(mesh.vertices, label)
    notes: list[str] = []
    diag = float(np.linalg.norm(np.ptp(mesh.vertices, axis=0)))
    if diag == 0.0:
        raise InputError(f"{label}: zero volume: every vertex is the same point")
    keep = mesh.area_faces > _DEGENERATE_RTOL * diag * diag
    dropped = int(np.count_nonzero(~keep))
    if dropped:
        mesh = mesh.copy()
        mesh.update_faces(keep)
        mesh.remove_unreferenced_vertices()
        notes.append(f"{dropped} degenerate (zero-area) faces dropped")
        if len(mesh.faces) == 0:
            raise InputError(f"{label}: zero volume: every face is degenerate")
    watertight = bool(mesh.is_watertight)
    if watertight:
        volume = float(mesh.volume)
        if volume < 0:
            mesh = mesh.copy()
            mesh.invert()
            volume = -volume
            notes.append("faces were wound inward and were inverted")
    else:
        notes.append(
            "not watertight: ray hits and sections are taken as they come; the volume is the "
            "convex hull's"
        )
        try:
            volume = float(mesh.convex_hull.volume)
        except Exception:  # qhull refuses flat point sets
            volume = 0.0
    if not math.isfinite(volume) or volume <= _DEGENERATE_RTOL * diag**3:
        raise InputError(f"{label}: zero volume: the mesh is flat")
    units = getattr(mesh, "units", None)
    notes.append(f"units: {units}" if units else "units: none stated; coordinates taken as given")
    if not isinstance(mesh, trimesh.Trimesh):  # pragma: no cover - defensive
        raise InputError(f"{label}: not a triangle mesh")
    return MeshObject(name, mesh, watertight, dropped, volume, units, tuple(notes), dict(source or {}))  # fmt: skip


def load_mesh(spec: str | Path | MeshObject) -> MeshObject:
    """A mesh from a built-in name (``box``, ``cylinder``, ``sphere``) or a mesh file.

    Parameters
    ----------
    spec : str, Path or MeshObject
        A built-in name or a path with one of :data:`dualgrasp.config.MESH_SUFFIXES`.

    Raises
    ------
    InputError
        Unknown name, missing, empty, oversized or malformed file, or an invalid mesh.
    """
    if isinstance(spec, MeshObject):
        return spec
    text = str(spec)
    if text in BUILTIN_MESHES:
        return from_trimesh(_builtin(text), name=text, source={"type": "builtin"})
    path = Path(text)
    _check_file(path, text)
    mesh = _parse(path, text)
    # the name is shown in terminals, reports and figures: its control characters escaped
    return from_trimesh(mesh, name=token(path.stem, None), source={"type": "file", "path": text})
