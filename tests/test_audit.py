"""Audits: inputs, keys, the chunked cross-check, the store, the report (no cluster here).

The cluster runs (kill and resume, an external scheduler) are in test_audit_dask.py.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from dualgrasp.audit.run import (
    RECORD_FORMAT,
    ResultsStore,
    crosscheck_summary,
    discover_inputs,
    make_tasks,
    run_task,
    summarise_records,
    task_key,
)
from dualgrasp.compare.crosscheck import crosscheck
from dualgrasp.errors import InputError
from dualgrasp.report.audit import write_audit_report

SQUARE = {"name": "sq", "kind": "polygon", "vertices": [[0, 0], [1, 0], [1, 1], [0, 1]]}


def write(path: Path, data: object) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(data if isinstance(data, str) else json.dumps(data))
    return path


# ---- inputs ---------------------------------------------------------------------------


def test_inputs_are_files_directories_globs_and_builtin_names(tmp_path):
    write(tmp_path / "d" / "a.json", SQUARE)
    write(tmp_path / "d" / "b.csv", "0,0\n2,0\n2,1\n0,1\n")
    write(tmp_path / "d" / "notes.txt", "not a shape")
    write(tmp_path / "d" / ".hidden.json", SQUARE)
    write(tmp_path / "e" / "sub" / "c.json", SQUARE)
    found = discover_inputs(
        [tmp_path / "d", str(tmp_path / "e" / "**" / "*.json"), "square", tmp_path / "d" / "a.json"]
    )
    assert [(s.kind, s.name) for s in found] == [
        ("file", "a.json"),
        ("file", "b.csv"),
        ("file", "c.json"),
        ("builtin", "square"),
    ]  # the directory's shape files only, the glob across directories, a.json once


def test_the_results_directory_is_never_an_input(tmp_path):
    write(tmp_path / "a.json", SQUARE)
    write(tmp_path / "results" / "tasks" / "k.json", {"format": RECORD_FORMAT})
    found = discover_inputs([str(tmp_path / "**" / "*.json")], exclude=[tmp_path / "results"])
    assert [s.name for s in found] == ["a.json"]


@pytest.mark.parametrize("bad", ["no-such-shape", "nowhere/*.json"])
def test_an_input_that_is_nothing_is_an_input_error(bad):
    with pytest.raises(InputError):
        discover_inputs([bad])


def test_an_empty_directory_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="no shape files"):
        discover_inputs([tmp_path])


# ---- keys -----------------------------------------------------------------------------


def test_keys_follow_name_content_and_parameters_not_the_folder(tmp_path):
    a = write(tmp_path / "x" / "s.json", SQUARE)
    b = write(tmp_path / "y" / "s.json", SQUARE)  # same name, same bytes, another folder
    c = write(tmp_path / "y" / "t.json", SQUARE)  # another name
    d = write(tmp_path / "z" / "s.json", {**SQUARE, "name": "other"})  # other bytes
    keys = [make_tasks([i], [30.0])[0].key for i in discover_inputs([a, b, c, d])]
    assert keys[0] == keys[1] and len(set(keys)) == 3
    inp = discover_inputs([a])
    base = make_tasks(inp, [30.0], samples=50)[0]
    for change in ({"samples": 60}, {"mode": "squeeze"}, {"methods": "dual"}, {"limit": 3}):
        assert make_tasks(inp, [30.0], **{"samples": 50, **change})[0].key != base.key
    assert make_tasks(inp, [30.0, 30.0, 40.0], samples=50)[0].key == base.key
    assert len(make_tasks(inp, [30.0, 30.0, 40.0])) == 2
    assert task_key(inp[0], base.params) == base.key


def test_bad_parameters_are_refused_before_anything_runs():
    inp = discover_inputs(["square"])
    for kw in ({"samples": 1}, {"mode": "pinch"}, {"methods": "oracle"}, {"band": -1.0}):
        with pytest.raises(InputError):
            make_tasks(inp, [30.0], **kw)
    with pytest.raises(InputError):
        make_tasks(inp, [90.0])


# ---- the chunked cross-check ----------------------------------------------------------


@pytest.mark.parametrize(
    "shape, methods, chunk",
    [
        ("L-shape", "dual,dual_projective,closed_form,lp,socp", 300),
        ("comb", "dual,closed_form,lp", 100),
        ("ellipse", None, 10**6),
    ],
)
def test_chunked_cross_check_equals_the_whole_array_one(shape, methods, chunk):
    ours = crosscheck_summary(shape, 25.0, samples=50, methods=methods, chunk=chunk, limit=None)
    ref = crosscheck(shape, 25.0, samples=50, methods=methods).to_dict()
    core = {"pairs", "methods", "status", "agreement", "disagreement_table", "causes"}
    core |= {"unexplained", "boundary_pairs", "paper_rule_insufficient", "disagreements"}
    common = (set(ours) & set(ref)) - {"seconds"}
    assert core <= common
    for key in common:
        assert ours[key] == ref[key], key
    capped = crosscheck_summary(shape, 25.0, samples=50, methods=methods, chunk=chunk, limit=5)
    assert capped["disagreements"] == ref["disagreements"][:5]


# ---- the worker function and the store ------------------------------------------------


def test_a_task_record_holds_the_summary_and_shape_info_and_timing_apart(tmp_path):
    f = write(tmp_path / "quad.csv", "0,0\n3,0\n2,1\n0,2\n")
    (task,) = make_tasks(discover_inputs([f]), [30.0], samples=30, methods="dual,closed_form")
    rec = run_task(task.to_dict())
    assert rec["status"] == "ok" and rec["error"] is None and rec["key"] == task.key
    assert rec["shape"]["name"] == "quad" and rec["shape"]["corners"] == 4
    assert rec["crosscheck"]["pairs"] == 30 * 29 and "seconds" not in rec["crosscheck"]
    assert rec["crosscheck"]["source"]["path"] == str(f)
    assert set(rec["timing"]) >= {"total_s", "load_s", "methods_s"}
    again = run_task(task.to_dict())
    assert {k: v for k, v in again.items() if k != "timing"} == {
        k: v for k, v in rec.items() if k != "timing"
    }


def test_a_shape_that_fails_to_load_is_a_record_with_its_error(tmp_path):
    bad = write(tmp_path / "bad.json", '{"kind": "polygon", "vertices": [[0, 0], [1, 1]]')
    (task,) = make_tasks(discover_inputs([bad]), [30.0])
    rec = run_task(task.to_dict())
    assert rec["status"] == "error" and rec["crosscheck"] is None
    assert rec["error"]["stage"] == "load" and rec["error"]["final"] is True
    assert rec["error"]["message"].startswith(f"{bad}: malformed JSON")  # the file's own path
    store = ResultsStore(tmp_path / "r")
    store.write(rec)  # with its checksum: what makes a record valid
    assert ResultsStore.valid(store.load(task.key), task.key) and ResultsStore.is_done(rec)


def test_a_file_changed_since_it_was_hashed_is_redone_not_recorded_as_final(tmp_path):
    f = write(tmp_path / "s.json", SQUARE)
    (task,) = make_tasks(discover_inputs([f]), [30.0], samples=10)
    write(f, {**SQUARE, "name": "edited"})
    rec = run_task(task.to_dict())
    assert rec["status"] == "error" and not ResultsStore.is_done(rec)


def test_store_sees_whole_records_only(tmp_path):
    store = ResultsStore(tmp_path / "r")
    store.create()
    (task,) = make_tasks(discover_inputs(["square"]), [30.0], samples=10, methods="dual")
    rec = run_task(task.to_dict())
    store.write(rec)
    assert store.load(task.key)["crosscheck"] == rec["crosscheck"]
    assert oct(store.path(task.key).stat().st_mode & 0o777) == "0o644"
    text = store.path(task.key).read_text()
    write(store.path("0" * 32), text[: len(text) // 2])  # a truncated record
    write(store.tasks_dir / f".{task.key}.json.abc.tmp", text[:10])  # a temporary file
    write(store.path("1" * 32), text)  # a whole record under another key
    assert store.keys() == ["0" * 32, "1" * 32, task.key]
    assert store.load("0" * 32) is None and store.load("1" * 32) is None
    assert store.check("0" * 32) == (None, "not whole JSON")
    assert store.check("1" * 32) == (None, "its key is not its file's name")
    assert [r["key"] for r in store.records([task.key, "2" * 32])] == [task.key]  # 2...: none
    with pytest.raises(InputError, match="0{32}.json: damaged audit record"):
        list(store.records())  # never trusted: named


def test_summary_counts_shapes_pairs_causes_errors_and_slowest(tmp_path):
    bad = write(tmp_path / "bad.json", "{")
    tasks = make_tasks(discover_inputs(["L-shape", "square", bad]), [20.0, 30.0], samples=20, methods="dual,closed_form")  # fmt: skip
    records = [run_task(t.to_dict()) for t in tasks]
    s = summarise_records(records)
    assert (s["shapes"], s["tasks"], s["ok"], s["errors"]) == (3, 6, 4, 2)
    assert s["pairs"] == 4 * 380 and s["unexplained"] == 0
    assert s["causes"]["orientation"] == sum(
        r["crosscheck"]["causes"]["orientation"] for r in records if r["status"] == "ok"
    )
    assert len(s["slowest"]) == 3 and s["angles"] == [20.0, 30.0]


# ---- the report -----------------------------------------------------------------------


def test_audit_report_escapes_names_and_is_written_whole(tmp_path):
    evil = write(tmp_path / "in" / "a&b.json", {**SQUARE, "name": "<script>alert(1)</script>|x"})
    bad = write(tmp_path / "in" / "<img>.json", "{")
    store = ResultsStore(tmp_path / "results")
    store.create()
    for t in make_tasks(discover_inputs([evil, bad]), [30.0], samples=12, methods="dual,closed_form"):  # fmt: skip
        store.write(run_task(t.to_dict()))
    out = tmp_path / "report"
    summary = write_audit_report(store.root, out)
    assert sorted(p.name for p in out.iterdir()) == [".dualgrasp-output", "figures", "index.html", "report.md", "summary.json"]  # fmt: skip
    page = (out / "index.html").read_text()
    assert "<script>" not in page and "&lt;script&gt;" in page and "<img>" not in page
    md = (out / "report.md").read_text()
    assert "<script>" not in md and "\\|x" in md
    assert json.loads((out / "summary.json").read_text()) == summary
    assert summary["totals"]["errors"] == 1 and not summary["complete"]  # no index.json
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp dir left
    write_audit_report(store.root, out)  # replaces an existing report
    with pytest.raises(InputError):
        write_audit_report(tmp_path / "in", tmp_path / "r2")  # no records there


def test_cli_audit_refuses_a_missing_input_in_one_line(cli, tmp_path):
    r = cli("audit", "no-such-shape", "--angle", "30", "--out", tmp_path / "r")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "no-such-shape" in r.stderr
    assert not (tmp_path / "r").exists()
    r = cli("audit", "square", "--angle", "95", "--out", tmp_path / "r")
    assert r.returncode == 2


def test_audit_module_imports_no_dask_cvxpy_or_matplotlib():
    import subprocess
    import sys

    code = (
        "import sys, dualgrasp.audit.run, dualgrasp.report.audit, dualgrasp.bench;"
        "print(sorted({m.split('.')[0] for m in sys.modules} & {'distributed', 'cvxpy', 'matplotlib'}))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_docstring_examples_run():
    import doctest

    import dualgrasp.audit.run
    import dualgrasp.report.audit

    for module in (dualgrasp.audit.run, dualgrasp.report.audit):
        result = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
        assert result.failed == 0 and result.attempted > 0, module.__name__


def test_the_audit_report_md_shows_its_figures_as_files(tmp_path):
    # stop 47's report audit: report.md said "Figure (in index.html)" and had no figure
    store = ResultsStore(tmp_path / "results")
    store.create()
    for t in make_tasks(discover_inputs(["square"]), [30.0], samples=12, methods="dual,closed_form"):  # fmt: skip
        store.write(run_task(t.to_dict()))
    write_audit_report(store.root, tmp_path / "report")
    md = (tmp_path / "report" / "report.md").read_text()
    html = (tmp_path / "report" / "index.html").read_text()
    assert "Figure (in index.html)" not in md
    for name in ("agreement", "causes"):
        assert (tmp_path / "report" / "figures" / f"{name}.svg").is_file()
        assert f"figures/{name}.png" in md and f"figures/{name}." in html
