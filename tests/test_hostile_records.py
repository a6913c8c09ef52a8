"""Hostile suite, records (issue 14, Deliver 4 and 6): a damaged or tampered audit record is
named, redone on resume and never trusted; two audits cannot share a RESULTS.

The families: every leaf of a real record changed to another JSON value (hypothesis), the
type swaps and edits of the issue (a string where a number belongs, altered numbers), the
ways a file stops being a record (truncated, empty, not UTF-8, nested 100,000 deep, a
directory, a link to /dev/zero, another record's content), and a forger who recomputes the
checksum (caught by the identity check and the field checks, except for a number edited
into another valid number: a checksum is not a signature).
"""

from __future__ import annotations

import copy
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hostile import run_hostile, snapshot
from hypothesis import given
from hypothesis import strategies as st

from dualgrasp.audit.run import ResultsStore, discover_inputs, make_tasks, run_task
from dualgrasp.audit.store import record_problem
from dualgrasp.audit.tasks import record_checksum
from dualgrasp.cli import main
from dualgrasp.errors import InputError

ARGS = ["--samples", "12", "--methods", "dual,closed_form"]


def _tasks():
    return make_tasks(discover_inputs(["square", "L-shape"]), [20.0, 40.0], samples=12, methods="dual,closed_form")  # fmt: skip


@pytest.fixture(scope="module")
def pristine(tmp_path_factory) -> Path:
    """A finished audit's results: 4 records (written as the audit writes them), no index."""
    root = tmp_path_factory.mktemp("records") / "results"
    store = ResultsStore(root)
    store.create()
    for t in _tasks():
        store.write(run_task(t.to_dict()))
    return root


@pytest.fixture()
def results(pristine, tmp_path) -> Path:
    out = tmp_path / "results"
    shutil.copytree(pristine, out)
    return out


def first_record(root: Path) -> tuple[Path, dict]:
    path = sorted((root / "tasks").glob("*.json"))[0]
    return path, json.loads(path.read_text())


def leaves(value, path=()):
    """Every (path, leaf) of a JSON value."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield from leaves(v, (*path, k))
    elif isinstance(value, list) and value:
        for i, v in enumerate(value):
            yield from leaves(v, (*path, i))
    else:
        yield path, value


def set_at(value, path, new):
    for p in path[:-1]:
        value = value[p]
    value[path[-1]] = new


# ---- every single edit is detected --------------------------------------------------


def test_a_whole_record_is_trusted(pristine):
    store = ResultsStore(pristine)
    assert len(store.keys()) == 4
    for key in store.keys():
        rec, problem = store.check(key)
        assert problem is None and rec["checksum"] == record_checksum(rec)


JSON_VALUES = st.one_of(
    st.none(), st.booleans(), st.integers(-(10**6), 10**6), st.floats(allow_nan=False, allow_infinity=False),
    st.text(max_size=5), st.just([]), st.just({}),
)  # fmt: skip


@given(data=st.data())
def test_any_leaf_changed_to_any_other_value_is_detected(pristine, data):
    path, rec = first_record(pristine)
    spots = [(p, v) for p, v in leaves(rec) if p != ("checksum",)]
    where, old = data.draw(st.sampled_from(spots))
    new = data.draw(JSON_VALUES.filter(lambda v: v != old or type(v) is not type(old)))
    bad = copy.deepcopy(rec)
    set_at(bad, where, new)
    assert record_problem(bad, path.stem) is not None, (where, old, new)


@pytest.mark.parametrize(
    "where, new, why",
    [
        (("crosscheck", "pairs"), "132", "checksum"),  # a string where a number belongs
        (("crosscheck", "pairs"), 133, "checksum"),  # an altered number
        (("crosscheck", "unexplained"), 0.5, "checksum"),
        (("crosscheck", "causes", "orientation"), True, "checksum"),
        (("params", "half_angle_deg"), "20", "checksum"),
        (("status",), "ok!", "checksum"),
        (("key",), "0" * 32, "file's name"),
        (("format",), "dualgrasp-audit-record/1", "format"),
        (("checksum",), None, "checksum"),
    ],
)  # fmt: skip
def test_the_issue_s_edits_are_named(results, where, new, why):
    path, rec = first_record(results)
    set_at(rec, where, new)
    path.write_text(json.dumps(rec))
    store = ResultsStore(results)
    rec2, problem = store.check(path.stem)
    assert rec2 is None and why in problem
    with pytest.raises(InputError, match=f"{path.name}: damaged audit record"):
        list(store.records())


@pytest.mark.parametrize(
    "where, new, why",
    [
        (("crosscheck", "pairs"), "132", "crosscheck.pairs is not a count"),
        (("crosscheck", "causes"), [1, 2], "crosscheck.causes are not counts"),
        (("params", "samples"), 13, "key does not match its input and parameters"),
        (("input", "sha256"), "0" * 64, "key does not match its input and parameters"),
        (("error",), {"type": 1}, "error is not an error's description"),
        (("timing",), "fast", "timing is not wall times"),
    ],
)  # fmt: skip
def test_a_forger_who_recomputes_the_checksum_is_caught_by_the_fields(results, where, new, why):
    path, rec = first_record(results)
    set_at(rec, where, new)
    if where == ("error",):
        rec["status"] = "error"
    rec["checksum"] = record_checksum(rec)
    assert record_problem(rec, path.stem) == (f"its {why}" if why.startswith("key") else why)


@pytest.mark.parametrize(
    "damage, why",
    [
        (lambda p: p.write_text(p.read_text()[:-40]), "not whole JSON"),
        (lambda p: p.write_bytes(b""), "not whole JSON"),
        (lambda p: p.write_bytes(b"\xff\xfe{}"), "not whole JSON"),
        (lambda p: p.write_text("[" * 100_000 + "]" * 100_000), "not whole JSON"),
        (lambda p: p.write_text("[1, 2]"), "not a record of this format"),
        (lambda p: (p.unlink(), p.mkdir()), "not a regular file"),
        (lambda p: (p.unlink(), p.symlink_to("/dev/zero")), "not a regular file"),
        (
            lambda p: p.write_text(sorted(p.parent.glob("*.json"))[1].read_text()),
            "key is not its file's name",
        ),  # fmt: skip
    ],
    ids=[
        "truncated",
        "empty",
        "not-utf8",
        "deep",
        "a-list",
        "a-directory",
        "dev-zero",
        "another-record",
    ],  # fmt: skip
)
def test_a_file_that_is_no_longer_a_record_is_named(results, damage, why):
    path, _ = first_record(results)
    damage(path)
    assert why in ResultsStore(results).check(path.stem)[1]


# ---- report --from: refused, one line, naming the record ------------------------------


@pytest.mark.parametrize("edit", ["number", "string"])
def test_report_from_refuses_a_tampered_record_in_one_line(results, tmp_path, edit):
    path, rec = first_record(results)
    rec["crosscheck"]["pairs"] = 7 if edit == "number" else "many"
    path.write_text(json.dumps(rec))
    r = run_hostile(["report", "--from", results, "--out", tmp_path / "rep"], watch=tmp_path)
    r.assert_refused(f"{path.name}: damaged audit record", "checksum does not match", "run the audit again")  # fmt: skip
    assert not (tmp_path / "rep").exists()


def test_report_from_names_each_kind_of_damage_in_one_line(results, tmp_path, capsys):
    path, _ = first_record(results)
    for damage in ('{"format": "dualgrasp-audit-record/2"', "[" * 100_000, "null"):
        path.write_text(damage)
        assert main(["report", "--from", str(results), "--out", str(tmp_path / "rep")]) == 2
        (line,) = capsys.readouterr().err.splitlines()
        assert f"{path.name}: damaged audit record" in line
    assert list(tmp_path.iterdir()) == [results]


# ---- resume: a damaged record is named, redone, and nothing else is rewritten ---------


def test_a_resumed_audit_redoes_exactly_the_damaged_records(results, tmp_path):
    pytest.importorskip("distributed")
    paths = sorted((results / "tasks").glob("*.json"))
    originals = {p.name: json.loads(p.read_text()) for p in paths}
    tampered = {paths[0].name, paths[1].name, paths[2].name}
    rec = json.loads(paths[0].read_text())
    rec["crosscheck"]["unexplained"] = 5  # valid JSON, altered number
    paths[0].write_text(json.dumps(rec))
    rec = json.loads(paths[1].read_text())
    rec["params"]["half_angle_deg"] = "20"  # a string where a number belongs
    paths[1].write_text(json.dumps(rec))
    paths[2].write_text(paths[2].read_text()[:100])  # truncated
    stamps = {p.name: p.stat().st_mtime_ns for p in paths}
    before = snapshot(tmp_path)
    r = run_hostile(
        ["audit", "square", "L-shape", "--angle", "20", "--angle", "40", *ARGS, "--workers", "1", "--out", results, "--json"],
        watch=tmp_path, allowed=[results / "tasks", results / "index.json", results / ".lock"],
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    warnings = [line for line in r.stderr_lines if "damaged record" in line]
    assert len(warnings) == 3 and len(r.stderr_lines) == 3, r.stderr
    assert {Path(w.split(": ")[1]).name for w in warnings} == tampered  # each named
    result = json.loads(r.stdout)
    assert (result["skipped"], result["ran"]) == (1, 3)
    store = ResultsStore(results)
    for p in paths:
        again = json.loads(p.read_text())
        assert store.check(p.stem)[1] is None
        assert {k: v for k, v in again.items() if k not in ("timing", "checksum")} == {k: v for k, v in originals[p.name].items() if k not in ("timing", "checksum")}  # fmt: skip
        assert (p.stat().st_mtime_ns == stamps[p.name]) == (p.name not in tampered)
    assert not r.changed and before  # nothing outside the records and the index


def test_two_audits_cannot_both_run_and_the_lock_dies_with_its_holder(results, tmp_path):
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time; from dualgrasp.audit.store import ResultsStore\n"
         "with ResultsStore(sys.argv[1]).lock():\n print('held', flush=True); time.sleep(60)", str(results)],
        stdout=subprocess.PIPE, text=True,
    )  # fmt: skip
    try:
        assert holder.stdout.readline().strip() == "held"
        r = run_hostile(
            ["audit", "square", "--angle", "20", *ARGS, "--out", results], watch=tmp_path
        )
        r.assert_refused(f"{results}: another audit is running on it (pid {holder.pid})")
        with pytest.raises(InputError, match="another audit"):
            with ResultsStore(results).lock():
                pass
    finally:
        holder.kill()
        holder.wait()
    with ResultsStore(results).lock():  # the kernel released it with the process
        assert (results / ".lock").read_text().strip() == str(os.getpid())


@pytest.mark.parametrize(
    "index, why",
    [
        ("[" * 100_000, "not whole JSON"),
        ('{"format": "dualgrasp-audit-index/1", "tasks": [{"key": "../../../etc/passwd"}], "params": {}}', "tasks are not record keys"),
        ('{"format": "dualgrasp-audit-index/1", "tasks": ["k"], "params": {}}', "tasks are not record keys"),
        ('{"format": "dualgrasp-audit-index/1", "tasks": [], "params": "x"}', "params are not a mapping"),
        ('{"format": "other"}', "not a manifest of this format"),
    ],
    ids=["deep", "path-key", "string-row", "params", "format"],
)  # fmt: skip
def test_report_from_refuses_a_damaged_manifest_in_one_line(results, tmp_path, capsys, index, why):
    (results / "index.json").write_text(index)
    assert main(["report", "--from", str(results), "--out", str(tmp_path / "rep")]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert "index.json: damaged audit manifest" in line and why in line
    assert list(tmp_path.iterdir()) == [results]
