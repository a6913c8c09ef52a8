"""Reading grasp files: JSON, JSON Lines and long CSV, validated (docs/method.md#grasp-model).

Formats
-------
- JSON: a list of grasp objects, or ``{"contact": "soft", "grasps": [...]}``. A grasp object
  is ``{"name": "g1", "points": [[x, y, z], ...], "normals": [[nx, ny, nz], ...]}`` with
  optional ``"mu"``, ``"gamma"`` (soft torsion, a length) and ``"rho"``.
- JSON Lines (``.jsonl``): one grasp object per line.
- CSV (``.csv``): long form, one contact per row, header ``grasp,x,y,nx,ny`` (2-D) or
  ``grasp,x,y,z,nx,ny,nz`` (3-D), optional ``mu``, ``gamma`` and ``rho`` columns (one value
  per grasp).

Strict by default: a key or column the format does not know (``"contact"`` inside a grasp, a
``friction`` column) is an error naming it, since a field the reader skips is a setting the
user believes in and the check ignores; ``lenient=True`` (``--lenient``) reads on with a
note instead. A file that gives ``mu`` for some grasps beside a friction from the command
line (``mu=``, from ``--angle``/``--mu``) is an error too, unless ``mu_from`` says which
wins: ``"file"`` (the grasp's own mu; ``mu`` for the grasps without one) or ``"angle"``
(``mu`` for every grasp).

Normals are inward; non-unit normals are normalised (a note says so); a zero normal, a
non-finite number, a grasp with fewer than 2 contacts and mixed dimensions are errors whose
one-line message names the file and the grasp (the CLI exits 2). No message quotes the
file: a grasp is named by its index or its name's :func:`~dualgrasp.errors.token`, a CSV
cell by its line and column, a refused value by its JSON type.

Examples
--------
>>> b = grasps_from_objects([{"points": [[0, 0], [1, 0]], "normals": [[2, 0], [-1, 0]]}], mu=0.5)
>>> b.count, b.notes
(1, ('grasp 0: non-unit normals normalised',))
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from dualgrasp.config import (
    GRASP_CONTACTS,
    GRASP_MAX_CONTACTS,
    GRASP_MAX_FILE_BYTES,
    GRASP_MAX_GRASP_CONTACTS,
)
from dualgrasp.errors import DualGraspError, InputError, token
from dualgrasp.io.files import parse_json, read_input_bytes

from .model import GraspBatch

#: How deep a grasp file's JSON goes (a refusal of a deeper one says so).
_NEEDS = "a grasp file needs 4"

__all__ = ["read_grasps", "grasps_from_objects", "SUFFIXES", "GRASP_KEYS", "DOCUMENT_KEYS", "CSV_COLUMNS", "MU_FROM"]  # fmt: skip

#: The suffixes read_grasps reads (any other is refused rather than guessed).
SUFFIXES = (".json", ".jsonl", ".ndjson", ".csv")
#: The keys of a grasp object, of a JSON document object, and the columns of a CSV.
GRASP_KEYS = ("name", "points", "normals", "mu", "gamma", "rho")
DOCUMENT_KEYS = ("contact", "grasps")
CSV_COLUMNS = ("grasp", "x", "y", "z", "nx", "ny", "nz", "mu", "gamma", "rho")
#: Which friction wins when the file gives mu and the command line does too.
MU_FROM = ("file", "angle")
#: Unknown names listed in one message (the rest counted).
_LISTED = 5


def _unknown(names: Sequence[Any], known: Sequence[str], where: str, noun: str, lenient: bool, notes: list[str]) -> None:  # fmt: skip
    """Refuse (or, lenient, note) the names not in ``known``; names are file content: tokens."""
    bad = [n for n in dict.fromkeys(names) if n not in known]
    if not bad:
        return
    shown = ", ".join(f"'{token(str(n))}'" for n in bad[:_LISTED])
    more = f" and {len(bad) - _LISTED} more" if len(bad) > _LISTED else ""
    what = f"{where}: unknown {noun}{'s' if len(bad) > 1 else ''} {shown}{more}"
    if not lenient:
        raise InputError(f"{what} (known: {', '.join(known)}; --lenient reads on and ignores them)")  # fmt: skip
    notes.append(f"{what} ignored (--lenient)")


def _num(value: Any, what: str) -> float:
    if value is None:
        return math.nan
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(f"{what} must be a number, got {_short(value)}")
    try:
        out = float(value)
    except OverflowError:  # a JSON integer of hundreds of digits
        raise InputError(f"{what} must be a finite number, got an integer too large for a float") from None  # fmt: skip
    if not math.isfinite(out):  # JSON's 1e999 decodes to inf: never a default in disguise
        raise InputError(f"{what} must be a finite number, got {value!r}")
    return out


def _short(value: Any) -> str:
    """A refused JSON value as a message shows it: by its JSON type, never its content."""
    if isinstance(value, str):
        return "a string"
    if value is None or isinstance(value, bool):
        return "null" if value is None else str(value).lower()
    kinds: dict[type, str] = {list: "an array", dict: "an object"}
    return kinds.get(type(value), type(value).__name__)


def _name(obj: dict[str, Any], k: int) -> str:
    name = obj.get("name", k)
    if isinstance(name, bool) or not isinstance(name, str | int):
        raise InputError(f"grasp {k}: 'name' must be a string or an integer, got {_short(name)}")
    return str(name)


def _shown(name: str) -> str:
    """A grasp's name as a message shows it (a token: the name is the file's content)."""
    return token(name)


def _check_counts(objects: Sequence[Any]) -> None:
    """Refuse too many contacts (per grasp and in all) before any number is converted."""
    total = 0
    for k, obj in enumerate(objects):
        pts = obj.get("points") if isinstance(obj, dict) else None
        n = len(pts) if isinstance(pts, list) else 0
        if n > GRASP_MAX_GRASP_CONTACTS:
            raise InputError(
                f"grasp {k}: {n:,} contacts; a grasp may have at most {GRASP_MAX_GRASP_CONTACTS:,} "
                "(the hull oracle's cost grows faster than linearly in n)"
            )
        total += n
    if total > GRASP_MAX_CONTACTS:
        raise InputError(
            f"{total:,} contacts in {len(objects):,} grasps; a file may hold at most "
            f"{GRASP_MAX_CONTACTS:,} (split it)"
        )


def grasps_from_objects(
    objects: Sequence[Any],
    *,
    mu: float | None,
    contact: str | Mapping[int, str] = "hard",
    source: str = "",
    mu_from: str | None = None,
    lenient: bool = False,
    notes: Sequence[str] = (),
) -> GraspBatch:
    """A batch from grasp objects (dicts).

    ``mu`` is the friction from the command line; where a grasp gives its own, ``mu_from``
    must say which wins (``"file"`` or ``"angle"``, see the module docstring). Unknown keys
    are refused unless ``lenient`` (then a note says so); ``notes`` are added to the batch's.
    ``contact`` may map the grasps' dimension to a model (``{2: "hard", 3: "soft"}``).
    """
    mu_from = _check_mu_from(mu_from)
    notes_out = list(notes)
    if not isinstance(objects, list | tuple):
        raise InputError(f"expected a list of grasps, got {type(objects).__name__}")
    if not objects:
        raise InputError("no grasps in the input")
    _check_counts(objects)
    pts, nrm, mus, gammas, rhos, names = [], [], [], [], [], []
    seen: dict[str, int] = {}
    own = 0  # grasps that give their own mu
    for k, obj in enumerate(objects):
        if not isinstance(obj, dict):
            raise InputError(f"grasp {k}: expected an object with 'points' and 'normals'")
        name = _name(obj, k)
        _unknown(list(obj), GRASP_KEYS, f"grasp {_shown(name)}", "key", lenient, notes_out)
        if name in seen:  # results are reported by name: two grasps of one name are ambiguous
            raise InputError(f"grasps {seen[name]} and {k} are both named '{_shown(name)}' (names must be unique)")  # fmt: skip
        seen[name] = k
        label = f"grasp {_shown(name)}"
        for key in ("points", "normals"):
            if key not in obj:
                raise InputError(f"{label}: missing {key!r}")
            if not isinstance(obj[key], list) or not all(isinstance(r, list) for r in obj[key]):
                raise InputError(f"{label}: {key!r} must be a list of [x, y] or [x, y, z]")
            if len({len(r) for r in obj[key]}) > 1:
                raise InputError(f"{label}: {key!r} mixes 2-D and 3-D rows (mixed dimensions)")
            for r in obj[key]:
                for x in r:
                    _num(x, f"{label}: {key}")
        g_mu = _num(obj.get("mu"), f"{label}: mu")
        if not math.isnan(g_mu):
            own += 1
        if math.isnan(g_mu) or (mu is not None and mu_from == "angle"):
            if mu is None:
                raise InputError(f"{label}: no 'mu' and no --angle/--mu given")
            g_mu = float(mu)
        pts.append(obj["points"])
        nrm.append(obj["normals"])
        mus.append(g_mu)
        gammas.append(_num(obj.get("gamma"), f"{label}: gamma"))
        rhos.append(_num(obj.get("rho"), f"{label}: rho"))
        names.append(name)
    lists = (pts, nrm, mus)
    if not isinstance(contact, str):  # by dimension (mixed dimensions are refused above)
        contact = contact.get(len(pts[0][0]) if pts[0] else 2, "hard")
    options: dict[str, Any] = {"contact": contact, "gamma": gammas, "rho": rhos, "source": source}
    try:
        batch = GraspBatch.from_lists(*lists, names=names, **options)
    except DualGraspError:
        # from_lists names a refused grasp by its name; build again under the names' tokens so
        # the message shows no more of the file than a token (the same check fails the same way)
        GraspBatch.from_lists(*lists, names=[_shown(n) for n in names], **options)
        raise
    # After every value is checked (a bad mu is named as such first): two frictions for one
    # grasp, and nobody said which wins.
    if own and mu is not None and mu_from is None:
        raise InputError(
            f"{own:,} of {len(objects):,} grasps give their own mu, and --angle/--mu gives "
            "another: say which wins (--mu-from file: each grasp's own, --angle for the rest; "
            "--mu-from angle: --angle for every grasp)"
        )
    if own and mu is not None:
        which = "their own mu" if mu_from == "file" else "the mu of --angle/--mu, not their own"
        notes_out.append(f"{own:,} grasps give their own mu; used: {which} (--mu-from {mu_from})")
    if notes_out:
        batch = replace(batch, notes=tuple(notes_out) + tuple(batch.notes))
    return batch


def _check_mu_from(mu_from: str | None) -> str | None:
    if mu_from is not None and mu_from not in MU_FROM:
        raise InputError(f"mu_from must be one of {', '.join(MU_FROM)} (or None), got {token(str(mu_from))}")  # fmt: skip
    return mu_from


def _csv_objects(text: str, lenient: bool = False, notes: list[str] | None = None) -> list[dict[str, Any]]:  # fmt: skip
    reader = csv.reader(io.StringIO(text))
    try:
        rows = [r for r in reader if r and not r[0].lstrip().startswith("#")]
    except csv.Error as exc:  # "line contains NUL", "field larger than field limit": no content
        raise InputError(
            f"malformed CSV at line {reader.line_num}: {token(str(exc), 48)}"
        ) from None
    if not rows:
        raise InputError("empty CSV")
    if len(rows) - 1 > GRASP_MAX_CONTACTS:
        raise InputError(f"{len(rows) - 1:,} contact rows; a file may hold at most {GRASP_MAX_CONTACTS:,} (split it)")  # fmt: skip
    header = [h.strip().lower() for h in rows[0]]
    dim = 3 if "z" in header else 2
    need = ["grasp", "x", "y"] + (["z"] if dim == 3 else []) + ["nx", "ny"] + (["nz"] if dim == 3 else [])  # fmt: skip
    missing = [h for h in need if h not in header]
    # The required columns first: a first line that is no grasp header at all (a linked
    # text file) is named by what it lacks, never quoted as unknown columns.
    if missing:
        raise InputError(f"CSV header needs {','.join(need)} (missing {','.join(missing)})")
    _unknown([h for h in header if h], CSV_COLUMNS, "CSV header", "column", lenient, [] if notes is None else notes)  # fmt: skip
    per_grasp = [h for h in ("mu", "gamma", "rho") if h in header]
    col = {h: header.index(h) for h in need + per_grasp}
    grasps: dict[str, dict[str, Any]] = {}
    last = None
    for line, r in enumerate(rows[1:], start=2):
        if len(r) <= max(col[h] for h in need):
            raise InputError(f"line {line}: {len(r)} cells; expected numbers in columns {','.join(need[1:])}")  # fmt: skip
        if len(r) > len(header) and any(c.strip() for c in r[len(header) :]):
            # a number past the header's columns would be dropped unseen (empty trailing
            # cells are a spreadsheet's)
            raise InputError(f"line {line}: {len(r)} cells, the header names {len(header)}")
        vals = {}
        for h in need[1:]:  # the column that failed, by its header name, not the cell's text
            try:
                vals[h] = float(r[col[h]])
            except ValueError:
                raise InputError(f"line {line}, column {h}: not a number (expected numbers in columns {','.join(need[1:])})") from None  # fmt: skip
        gid = r[col["grasp"]].strip()
        if gid != last and gid in grasps:  # a grasp's rows are one block: no silent merging
            raise InputError(f"line {line}: the rows of grasp '{_shown(gid)}' are not consecutive (a grasp id used twice?)")  # fmt: skip
        last = gid
        g = grasps.setdefault(gid, {"name": gid, "points": [], "normals": []})
        if len(g["points"]) >= GRASP_MAX_GRASP_CONTACTS:
            raise InputError(f"line {line}: grasp {_shown(gid)}: more than {GRASP_MAX_GRASP_CONTACTS:,} contacts (the hull oracle's cost grows faster than linearly in n)")  # fmt: skip
        axes = "xyz"[:dim]
        g["points"].append([vals[a] for a in axes])
        g["normals"].append([vals["n" + a] for a in axes])
        for h in per_grasp:  # one value per grasp, on any of its rows
            cell = r[col[h]] if col[h] < len(r) else ""  # a short row: no value
            if cell.strip():
                try:
                    m = float(cell)
                except ValueError:
                    raise InputError(f"line {line}, column {h}: {h} must be a number") from None
                if not math.isfinite(m):
                    raise InputError(f"line {line}, column {h}: {h} must be a finite number, got {m!r}")  # fmt: skip
                if h in g and g[h] != m:
                    raise InputError(f"line {line}: grasp {_shown(gid)} has two values of {h}")
                g[h] = m
    return list(grasps.values())


def read_grasps(
    path: str | Path,
    *,
    mu: float | None = None,
    contact: str | None = None,
    mu_from: str | None = None,
    lenient: bool = False,
    default_contact: str | Mapping[int, str] = "hard",
) -> GraspBatch:
    """Read and validate a grasp file (.json, .jsonl or .csv); errors name the file.

    ``mu`` is the friction coefficient from the command line: of the grasps whose record
    gives none, and, where records give their own, of those ``mu_from`` says (``"file"``:
    none, ``"angle"``: all; None with both is an error). A JSON document's top-level
    ``"contact"`` is used when ``contact`` is None, else ``default_contact`` (a model, or one
    per dimension: ``{2: "hard", 3: "soft"}``). Unknown keys and columns are refused
    unless ``lenient`` (a note then lists them).

    Examples
    --------
    >>> import json, pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "g.json"
    >>> _ = p.write_text(json.dumps([{"points": [[0, 0], [1, 0]], "normals": [[1, 0], [-1, 0]],
    ...                               "mu": 0.2, "contact": "soft"}]))
    >>> read_grasps(p, mu=0.5)
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: ...: grasp 0: unknown key 'contact' (known: name, points, normals, mu, gamma, rho; --lenient reads on and ignores them)
    >>> b = read_grasps(p, mu=0.5, lenient=True, mu_from="angle")
    >>> b.mu.tolist(), b.notes[0]
    ([0.5], "grasp 0: unknown key 'contact' ignored (--lenient)")
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in SUFFIXES:
        raise InputError(f"{p}: unknown grasp file type {suffix or '(no suffix)'!r} (known: {', '.join(SUFFIXES)})")  # fmt: skip
    # a regular file of bounded size only (a link to /dev/zero, a FIFO, a directory: one line)
    data = read_input_bytes(p, GRASP_MAX_FILE_BYTES, what="grasp file")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{p}: not UTF-8 text (byte {exc.start})") from None
    notes: list[str] = []
    try:
        _check_mu_from(mu_from)
        if suffix == ".csv":
            objects: list[Any] = _csv_objects(text, lenient, notes)
        elif suffix in (".jsonl", ".ndjson"):
            objects = []
            for line, raw in enumerate(text.splitlines(), start=1):
                if raw.strip():
                    objects.append(parse_json(raw, f"line {line}", needs=_NEEDS))
        else:
            doc = parse_json(text, "", needs=_NEEDS)
            if isinstance(doc, dict):
                if "points" not in doc:  # a document of grasps (else: one grasp object)
                    _unknown(list(doc), DOCUMENT_KEYS, "document", "key", lenient, notes)
                contact = doc.get("contact", contact) if contact is None else contact
                objects = doc.get("grasps", [doc] if "points" in doc else [])
            elif isinstance(doc, list):
                objects = doc
            else:
                raise InputError("expected a list of grasps or an object with 'grasps'")
        if not isinstance(contact, str | None):
            raise InputError(f"'contact' must be one of frictionless, hard, soft; got {_short(contact)}")  # fmt: skip
        if contact and contact not in GRASP_CONTACTS:  # from_lists quotes it
            raise InputError(f"'contact' must be one of {', '.join(GRASP_CONTACTS)}; got '{token(contact)}'")  # fmt: skip
        return grasps_from_objects(
            objects, mu=mu, contact=contact or default_contact, source=str(p), mu_from=mu_from,
            lenient=lenient, notes=notes,
        )  # fmt: skip
    except DualGraspError as exc:
        raise type(exc)(f"{p}: {exc}") from None
