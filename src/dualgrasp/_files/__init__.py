"""Writing files and directories safely: atomically, and never over what is not ours.

The one implementation behind every file and directory dualgrasp writes for others to read:
the report directories of every command (``report``, ``demo``, ``compare``, ``mesh report``:
:func:`atomic_directory`), the results directories of resumable commands (``audit``, ``mesh
audit``: :class:`dualgrasp._store.RecordStore`), single output files (``mesh sample --out``:
:func:`check_output_file`), all checked before any work by :func:`check_output_dir` or
:func:`check_output_file`.

Atomic writes
    A file is written to a hidden temporary name beside it (``.<name>.<random>.tmp``, never
    taken for a result: the stores remove such leftovers), made readable (``0o644``:
    ``mkstemp`` makes it private), flushed and fsynced, then renamed over the target with
    ``os.replace``; on any exception, KeyboardInterrupt included, the temporary file is
    removed and the target left as it was. A directory is built under a hidden temporary
    name (``.<name>.<random>.tmp``) and swapped in the same way (:func:`atomic_directory`).

Markers and manifests
    Every directory dualgrasp writes holds a marker, :data:`MARKER` (``.dualgrasp-output``,
    JSON with the kind: ``report``, ``audit`` or ``mesh-audit``). A report's marker is also
    its manifest: every file the run wrote, with its SHA-256 (:func:`manifest`).

What may be replaced (:func:`check_output_dir`, the rules of ``--out``)
    An existing report ``--out`` is replaced only when it is empty, or when it holds exactly
    the files its manifest lists, unchanged (:func:`replace_problem`); a file a user added,
    a file changed since, a marker without a manifest (an earlier format, or a marker copied
    into another folder) license nothing, and the run stops in one line naming the file.
    ``--force`` replaces such a directory. Replacing deletes only what the previous run
    wrote (with ``--force``, what was there). A results directory is written into only when
    it is new, empty, or holds that kind's marker and layout and nothing else
    (:func:`results_problem`). Never, even with ``--force``: ``/``, the home directory or a
    directory above it, the working directory or one above it, a mount point, a symbolic
    link, a file, a directory holding an input (or inside an input directory). Where the
    output goes must be writable, with :data:`MIN_FREE_BYTES` free: this is probed before
    any analysis runs.

Leftovers of a killed run
    The staging directory's marker names the directory itself and its target, and is locked
    (``fcntl.flock``) while it is built; a replaced output is moved into a ``.old`` directory
    whose marker says the same. The next :func:`atomic_directory` for the same target removes
    only such directories (a staging one only when its lock is free: its writer is gone); a
    directory of the same name without that marker, or with a marker copied from elsewhere,
    is left alone. Nothing outside ``--out`` is touched.

Examples
--------
>>> import tempfile, pathlib
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> atomic_write_json(d / "sub" / "a.json", {"x": [1, 2.5]})
>>> print((d / "sub" / "a.json").read_text(), end="")
{
 "x": [
  1,
  2.5
 ]
}
>>> with atomic_directory(d / "rep") as tmp:
...     atomic_write_text(tmp / "index.html", "<p>hi</p>")
>>> sorted(p.name for p in (d / "rep").iterdir()), sorted(p.name for p in d.iterdir())
(['.dualgrasp-output', 'index.html'], ['rep', 'sub'])
>>> output_kind(d / "rep"), list(manifest(d / "rep"))
('report', ['index.html'])
"""

from __future__ import annotations

# The implementation, by what each part does: atomic.py (the writes and the constants),
# markers.py (markers, manifests, what a directory holds), rules.py (the rules of --out),
# directory.py (atomic directories and the leftovers of killed runs).
from .atomic import (
    DIR_MODE,
    FILE_MODE,
    MARKER,
    MARKER_FORMAT,
    MIN_FREE_BYTES,
    REPORT_KINDS,
    RESULTS_ENTRIES,
    atomic_write_bytes,
    atomic_write_json,
    atomic_write_text,
    describe_os_error,
    json_text,
)
from .directory import atomic_directory
from .markers import (
    definition_digest,
    file_digest,
    kind_name,
    manifest,
    output_kind,
    replace_problem,
    write_marker,
)
from .rules import check_output_dir, check_output_file, results_problem

__all__ = [
    "FILE_MODE",
    "DIR_MODE",
    "MARKER",
    "MARKER_FORMAT",
    "MIN_FREE_BYTES",
    "REPORT_KINDS",
    "RESULTS_ENTRIES",
    "json_text",
    "atomic_write_bytes",
    "atomic_write_text",
    "atomic_write_json",
    "atomic_directory",
    "definition_digest",
    "file_digest",
    "kind_name",
    "manifest",
    "output_kind",
    "write_marker",
    "replace_problem",
    "results_problem",
    "check_output_dir",
    "check_output_file",
    "describe_os_error",
]
