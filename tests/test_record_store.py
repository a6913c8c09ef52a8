"""The one record store of resumable commands (issue 32, Deliver 2): the planar and the mesh
audit keep checksummed records keyed by their identity, a lock a deleted lock file cannot
defeat, and a manifest of expected records, so that a damaged, swapped or missing record is
named, redone on resume and refused by a report."""

from __future__ import annotations

import json
import logging
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("trimesh")

from dualgrasp._store import RecordSchema, RecordStore, record_checksum
from dualgrasp.errors import InputError
from dualgrasp.mesh.audit import AuditSpec, load_records, results_store, run_audit

SPEC = AuditSpec(objects=("box", "cylinder"), half_angles=(20.0,), grasps=6, seed=1)


@pytest.fixture(scope="module")
def pristine(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("mesh") / "res"
    r = run_audit(SPEC, out, scheduler="sync")
    assert (r.tasks, r.skipped, r.failed) == (2, 0, 0)
    return out


@pytest.fixture
def res(pristine, tmp_path) -> Path:
    import shutil

    out = tmp_path / "res"
    shutil.copytree(pristine, out)
    return out


def _paths(res: Path) -> dict[str, Path]:
    """Record file by object."""
    index = json.loads((res / "index.json").read_text())
    return {t["object"]: res / "tasks" / f"{t['key']}.json" for t in index["tasks"]}


def test_the_mesh_audit_writes_the_one_store_layout(res):
    assert sorted(os.listdir(res)) == [".dualgrasp-output", ".lock", "index.json", "tasks"]
    recs = load_records(res)
    assert [r["object"] for r in recs] == ["box", "cylinder"]
    for r in recs:
        assert r["checksum"] == record_checksum(r) and r["status"] == "ok"
    index = json.loads((res / "index.json").read_text())
    assert index["checksum"] == record_checksum(index) and index["finished"] is True


def _flip_digit(p: Path) -> None:
    text = p.read_text()
    i = text.index('"grasps": 6')
    p.write_text(text[:i] + '"grasps": 7' + text[i + len('"grasps": 6') :])


DAMAGES = {
    "flipped digit": (_flip_digit, "checksum does not match"),
    "truncated": (lambda p: p.write_bytes(p.read_bytes()[:100]), "not whole JSON"),
    "NaN literal": (
        lambda p: p.write_text(p.read_text().replace('"seconds": ', '"seconds": NaN, "x": ', 1)),
        "not whole JSON",
    ),  # fmt: skip
    "link to /dev/zero": (lambda p: (p.unlink(), p.symlink_to("/dev/zero")), "not a regular file"),
    "a field removed, checksum recomputed": (None, "normals is neither face nor vertex"),
}


@pytest.mark.parametrize("damage", list(DAMAGES))
def test_a_damaged_mesh_record_is_named_refused_and_redone(res, caplog, damage):
    p = _paths(res)["cylinder"]
    fn, why = DAMAGES[damage]
    if fn is None:
        rec = json.loads(p.read_text())
        del rec["normals"]
        rec["checksum"] = record_checksum(rec)
        p.write_text(json.dumps(rec))
    else:
        fn(p)
    # A link to /dev/zero is refused by lstat before any read (a read would never end).
    with pytest.raises(InputError, match=f"{p.name}: damaged mesh audit record .*{why}"):
        load_records(res)
    with caplog.at_level(logging.WARNING, logger="dualgrasp.mesh.audit"):
        r = run_audit(SPEC, res, scheduler="sync")
    assert (r.skipped, r.failed) == (1, 0)  # exactly the damaged one redone
    assert any(p.name in m and "damaged record" in m for m in caplog.messages)
    assert len(load_records(res)) == 2


def test_two_swapped_mesh_records_are_named(res):
    paths = _paths(res)
    a, b = paths["box"], paths["cylinder"]
    ta, tb = a.read_text(), b.read_text()
    a.write_text(tb)
    b.write_text(ta)
    with pytest.raises(InputError, match="its key is not its file's name"):
        load_records(res)


def test_the_report_recomputes_totals_from_records_not_the_index(res, tmp_path):
    """An edited total in the manifest is caught by its checksum (an index is a cache)."""
    idx = json.loads((res / "index.json").read_text())
    idx["finished"] = "edited"
    (res / "index.json").write_text(json.dumps(idx))
    with pytest.raises(InputError, match="index.json: damaged mesh audit manifest .*checksum"):
        load_records(res)


def test_a_second_mesh_audit_is_refused_even_when_the_lock_file_is_deleted(res):
    store = results_store(res)
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time; from dualgrasp.mesh.audit import results_store\n"
         "with results_store(sys.argv[1]).lock():\n print('held', flush=True); time.sleep(60)", str(res)],
        stdout=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert holder.stdout.readline().strip() == "held"
        (res / ".lock").unlink()  # what a careless user (or a cleanup script) does
        with pytest.raises(InputError, match="another mesh audit is running on it"):
            run_audit(SPEC, res, scheduler="sync")
        with pytest.raises(InputError, match="another mesh audit"), store.lock():
            pass
    finally:
        holder.kill()
        holder.wait()
    with store.lock():  # released by the kernel with the process
        pass


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_a_deleted_planar_record_is_named_by_report_from(tmp_path):
    out = tmp_path / "res"
    argv = [sys.executable, "-m", "dualgrasp", "audit", "square", "triangle", "--angle", "30", "--samples", "8", "--methods", "dual,closed_form", "--out", str(out)]  # fmt: skip
    assert subprocess.run(argv, capture_output=True, text=True, timeout=300).returncode == 0
    victim = sorted((out / "tasks").glob("*.json"))[0]
    victim.unlink()
    p = subprocess.run([sys.executable, "-m", "dualgrasp", "report", "--from", str(out), "--out", str(tmp_path / "rep")], capture_output=True, text=True, timeout=120)  # fmt: skip
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert f"{victim.name}: the record of" in p.stderr and "is missing" in p.stderr
    assert not (tmp_path / "rep").exists()


def test_a_planar_audit_lock_survives_a_deleted_lock_file(tmp_path):
    from dualgrasp.audit.store import ResultsStore

    store = ResultsStore(tmp_path / "res")
    store.create()
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time; from dualgrasp.audit.store import ResultsStore\n"
         "with ResultsStore(sys.argv[1]).lock():\n print('held', flush=True); time.sleep(60)", str(store.root)],
        stdout=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert holder.stdout.readline().strip() == "held"
        (store.root / ".lock").unlink()
        p = subprocess.run([sys.executable, "-m", "dualgrasp", "audit", "square", "--angle", "30", "--samples", "8", "--out", str(store.root)], capture_output=True, text=True, timeout=120)  # fmt: skip
        assert p.returncode == 2 and f"another audit is running on it (pid {holder.pid})" in p.stderr, p.stderr  # fmt: skip
    finally:
        holder.kill()
        holder.wait()


def test_a_schema_checks_identity_and_fields():
    """The store's rules, on a schema of its own (what a third resumable command gets)."""
    import tempfile

    schema = RecordSchema(kind="audit", record_format="t/1", index_format="ti/1", fields=lambda r: None if isinstance(r.get("n"), int) else "n is not a count")  # fmt: skip
    store = RecordStore(tempfile.mkdtemp(), schema)
    store.create()
    rec = {**schema.new_record({"kind": "builtin", "name": "x", "sha256": ""}, {"a": 1}, "0"), "n": 3}  # fmt: skip
    store.write(rec)
    assert store.check(rec["key"])[0]["n"] == 3
    forged = {**rec, "params": {"a": 2}}
    forged["checksum"] = record_checksum(forged)
    store.path(rec["key"]).write_text(json.dumps(forged))
    assert store.check(rec["key"]) == (None, "its key does not match its input and parameters")
    bad = {**rec, "n": "3"}
    bad["checksum"] = record_checksum(bad)
    store.path(rec["key"]).write_text(json.dumps(bad))
    assert store.check(rec["key"]) == (None, "n is not a count")
