"""Reading grasp files: JSON, JSON Lines and long CSV, validated (docs/method.md section 13.1).

Formats
-------
- JSON: a list of grasp objects, or ``{"contact": "soft", "grasps": [...]}``. A grasp object
  is ``{"name": "g1", "points": [[x, y, z], ...], "normals": [[nx, ny, nz], ...]}`` with
  optional ``"mu"``, ``"gamma"`` (soft torsion, a length) and ``"rho"``.
- JSON Lines (``.jsonl``): one grasp object per line.
- CSV (``.csv``): long form, one contact per row, header ``grasp,x,y,nx,ny`` (2-D) or
  ``grasp,x,y,z,nx,ny,nz`` (3-D), optional ``mu`` column (one value per grasp).

Normals are inward; non-unit normals are normalised (a note says so); a zero normal, a
non-finite number, a grasp with fewer than 2 contacts and mixed dimensions are errors whose
one-line message names the file and the grasp (the CLI exits 2).

Examples
--------
>>> b = grasps_from_objects([{"points": [[0, 0], [1, 0]], "normals": [[2, 0], [-1, 0]]}], mu=0.5)
>>> b.count, b.notes
(1, ('grasp 0: non-unit normals normalised',))
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from dualgrasp.errors import DualGraspError, InputError

from .model import GraspBatch

__all__ = ["read_grasps", "grasps_from_objects"]


def _num(value: Any, what: str) -> float:
    if value is None:
        return math.nan
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"{what} must be a number, got {value!r}")
    return float(value)


def grasps_from_objects(
    objects: Sequence[Any], *, mu: float | None, contact: str = "hard", source: str = ""
) -> GraspBatch:
    """A batch from grasp objects (dicts); ``mu`` is the default of grasps that give none."""
    if not objects:
        raise InputError("no grasps in the input")
    pts, nrm, mus, gammas, rhos, names = [], [], [], [], [], []
    for k, obj in enumerate(objects):
        if not isinstance(obj, dict):
            raise InputError(f"grasp {k}: expected an object with 'points' and 'normals'")
        name = str(obj.get("name", k))
        for key in ("points", "normals"):
            if key not in obj:
                raise InputError(f"grasp {name}: missing {key!r}")
            if not isinstance(obj[key], list) or not all(isinstance(r, list) for r in obj[key]):
                raise InputError(f"grasp {name}: {key!r} must be a list of [x, y] or [x, y, z]")
            if len({len(r) for r in obj[key]}) > 1:
                raise InputError(f"grasp {name}: {key!r} mixes 2-D and 3-D rows (mixed dimensions)")
            for r in obj[key]:
                for x in r:
                    _num(x, f"grasp {name}: {key}")
        g_mu = _num(obj.get("mu"), f"grasp {name}: mu")
        if math.isnan(g_mu):
            if mu is None:
                raise InputError(f"grasp {name}: no 'mu' and no --angle/--mu given")
            g_mu = float(mu)
        pts.append(obj["points"])
        nrm.append(obj["normals"])
        mus.append(g_mu)
        gammas.append(_num(obj.get("gamma"), f"grasp {name}: gamma"))
        rhos.append(_num(obj.get("rho"), f"grasp {name}: rho"))
        names.append(name)
    return GraspBatch.from_lists(
        pts, nrm, mus, contact=contact, gamma=gammas, rho=rhos, names=names, source=source
    )


def _csv_objects(text: str) -> list[dict[str, Any]]:
    rows = [r for r in csv.reader(io.StringIO(text)) if r and not r[0].lstrip().startswith("#")]
    if not rows:
        raise InputError("empty CSV")
    header = [h.strip().lower() for h in rows[0]]
    dim = 3 if "z" in header else 2
    need = ["grasp", "x", "y"] + (["z"] if dim == 3 else []) + ["nx", "ny"] + (["nz"] if dim == 3 else [])  # fmt: skip
    missing = [h for h in need if h not in header]
    if missing:
        raise InputError(f"CSV header needs {','.join(need)} (missing {','.join(missing)})")
    col = {h: header.index(h) for h in need + (["mu"] if "mu" in header else [])}
    grasps: dict[str, dict[str, Any]] = {}
    for line, r in enumerate(rows[1:], start=2):
        try:
            vals = {h: float(r[col[h]]) for h in need[1:]}
        except (IndexError, ValueError):
            raise InputError(f"line {line}: expected numbers in columns {','.join(need[1:])}") from None
        gid = r[col["grasp"]].strip()
        g = grasps.setdefault(gid, {"name": gid, "points": [], "normals": []})
        axes = "xyz"[:dim]
        g["points"].append([vals[a] for a in axes])
        g["normals"].append([vals["n" + a] for a in axes])
        if "mu" in col and r[col["mu"]].strip():
            try:
                m = float(r[col["mu"]])
            except ValueError:
                raise InputError(f"line {line}: mu must be a number") from None
            if "mu" in g and g["mu"] != m:
                raise InputError(f"line {line}: grasp {gid} has two values of mu")
            g["mu"] = m
    return list(grasps.values())


def read_grasps(path: str | Path, *, mu: float | None = None, contact: str | None = None) -> GraspBatch:
    """Read and validate a grasp file (.json, .jsonl or .csv); errors name the file.

    ``mu`` is the friction coefficient of grasps whose record gives none; a JSON document's
    top-level ``"contact"`` is used when ``contact`` is None.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{p}: cannot read ({exc.__class__.__name__}: {exc})") from None
    try:
        suffix = p.suffix.lower()
        if suffix == ".csv":
            objects: list[Any] = _csv_objects(text)
        elif suffix in (".jsonl", ".ndjson"):
            objects = []
            for line, raw in enumerate(text.splitlines(), start=1):
                if raw.strip():
                    try:
                        objects.append(json.loads(raw))
                    except json.JSONDecodeError as exc:
                        raise InputError(f"line {line}: not JSON ({exc.msg})") from None
        else:
            try:
                doc = json.loads(text)
            except json.JSONDecodeError as exc:
                raise InputError(f"not JSON ({exc.msg}, line {exc.lineno})") from None
            if isinstance(doc, dict):
                contact = doc.get("contact", contact) if contact is None else contact
                objects = doc.get("grasps", [doc] if "points" in doc else [])
            elif isinstance(doc, list):
                objects = doc
            else:
                raise InputError("expected a list of grasps or an object with 'grasps'")
        return grasps_from_objects(objects, mu=mu, contact=contact or "hard", source=str(p))
    except DualGraspError as exc:
        raise type(exc)(f"{p}: {exc}") from None
