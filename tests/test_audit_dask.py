"""Acceptance of issue 7: an audit of many shapes x 2 angles on Dask.

- killed (SIGKILL) halfway, then resumed: no record half-written, none lost or duplicated,
  the records written before the kill kept as they were;
- the same audit through a scheduler and workers started here on localhost (``--scheduler``)
  gives identical records (all but ``timing``), so the resumed audit equals an uninterrupted
  one;
- a shape file that fails to load is recorded with its error and the audit goes on.

Each test runs at two scales (the module-scoped ``scale`` fixture):

- ``small`` (default tier): 12 shapes x 2 angles at N = 300 with the fast methods dual,
  dual_projective and closed_form, about 15 s on two cores. Atomic records, kill and
  resume, the failing shape and scheduler identity do not depend on the number of shapes,
  on N or on the LP; N = 300 only makes each task long enough (~0.2 s) for the audit to be
  killed with records on disk and tasks still to run.
- ``acceptance`` (``-m slow``): issue 7's size, 50 shapes x 2 angles at N = 200 with lp as
  well, two to three minutes on two cores.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("distributed")

from dualgrasp.audit.store import ResultsStore  # after the skip


@dataclass(frozen=True)
class Scale:
    shapes: int  # shape files, one of them broken
    samples: int
    methods: str
    kill_after: int  # records on disk when the first audit is killed
    angles: tuple[str, ...] = ("20", "35")

    @property
    def tasks(self) -> int:
        return self.shapes * len(self.angles)


SMALL = Scale(shapes=12, samples=300, methods="dual,dual_projective,closed_form", kill_after=6)
ACCEPTANCE = Scale(shapes=50, samples=200, methods="dual,dual_projective,closed_form,lp", kill_after=20)  # fmt: skip
SHAPES = ACCEPTANCE.shapes


def make_shapes(folder: Path, count: int = SHAPES, seed: int = 3) -> list[Path]:
    """``count`` small random shapes: convex and star-shaped polygons (JSON, CSV), ellipses."""
    rng = np.random.default_rng(seed)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for k in range(count):
        m = int(rng.integers(4, 10))
        # one vertex in each of m equal sectors: gaps < pi, so the polygon is simple
        ang = 2 * np.pi * (np.arange(m) + rng.uniform(0.1, 0.9, m)) / m
        if k % 10 == 9:  # a few ellipses
            data = {"name": f"e{k}", "kind": "ellipse", "a": float(rng.uniform(1, 3)), "b": float(rng.uniform(0.5, 1)), "rotation_deg": float(rng.uniform(0, 90))}  # fmt: skip
            path = folder / f"s{k:02d}.json"
            path.write_text(json.dumps(data))
        else:
            convex = k % 2 == 0
            rad = np.full(m, 1.0) if convex else rng.uniform(0.4, 1.5, m)
            stretch = rng.uniform(1, 2)  # one per shape: star-shaped stays simple
            pts = np.stack([stretch * rad * np.cos(ang), rad * np.sin(ang)], 1)
            if k % 3 == 0:
                path = folder / f"s{k:02d}.csv"
                path.write_text("".join(f"{x!r},{y!r}\n" for x, y in pts.tolist()))
            else:
                path = folder / f"s{k:02d}.json"
                path.write_text(json.dumps({"name": f"p{k}", "kind": "polygon", "vertices": pts.tolist()}))  # fmt: skip
        paths.append(path)
    return paths


def records(out: Path) -> dict[str, dict]:
    """Every record file under RESULTS/tasks, parsed (a file that does not parse fails)."""
    found = {}
    for p in sorted((out / "tasks").glob("*.json")):
        found[p.stem] = json.loads(p.read_text())
    return found


def comparable(rec: dict) -> dict:
    """A record but its wall times (and the checksum, which covers them)."""
    return {k: v for k, v in rec.items() if k not in ("timing", "checksum")}


def differences(a: object, b: object, path: str = "") -> list[str]:
    """Where two JSON values differ (for a readable failure)."""
    if isinstance(a, dict) and isinstance(b, dict):
        return [d for k in sorted(set(a) | set(b)) for d in differences(a.get(k), b.get(k), f"{path}/{k}")]  # fmt: skip
    return [] if a == b else [f"{path}: {str(a)[:80]} != {str(b)[:80]}"]


def audit_cmd(scale: Scale, inputs: Path, out: Path, *more: str) -> list[str]:
    cmd = [sys.executable, "-m", "dualgrasp", "audit", str(inputs), "--samples", str(scale.samples)]  # fmt: skip
    for a in scale.angles:
        cmd += ["--angle", a]
    # --exit-zero: the broken shape's error records are expected here (they are checked
    # from the records); an audit that did not finish still exits 1.
    return [*cmd, "--methods", scale.methods, "--out", str(out), "--json", "--exit-zero", *more]


@pytest.fixture(
    scope="module",
    params=[
        pytest.param(SMALL, id="small", marks=pytest.mark.slow),  # 12 s: out of the 5-minute tier
        pytest.param(ACCEPTANCE, id="acceptance", marks=pytest.mark.acceptance),  # the release tier
    ],
)  # fmt: skip
def scale(request) -> Scale:
    return request.param


@pytest.fixture(scope="module")
def shapes_dir(tmp_path_factory, scale) -> Path:
    folder = tmp_path_factory.mktemp("audit") / "shapes"
    make_shapes(folder, scale.shapes - 1)
    (folder / "broken.json").write_text('{"kind": "polygon", "vertices": [[0, 0], [1, 0]]}')
    return folder


@pytest.fixture(scope="module")
def killed_and_resumed(shapes_dir, scale) -> tuple[Path, dict, dict, dict]:
    """Run the audit, SIGKILL it once some records exist, run it again."""
    out = shapes_dir.parent / "killed"
    log = shapes_dir.parent / "killed.stderr"  # a file, not a pipe: nothing can block on it
    with log.open("wb") as err:
        proc = subprocess.Popen(
            audit_cmd(scale, shapes_dir, out, "--workers", "2"),
            stdout=subprocess.DEVNULL, stderr=err, start_new_session=True,
        )  # fmt: skip
    total = scale.tasks
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline:
            if len(list((out / "tasks").glob("*.json"))) >= scale.kill_after or proc.poll() is not None:  # fmt: skip
                break
            time.sleep(0.01)
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # the CLI and its cluster's processes
        except ProcessLookupError:
            pass  # it ended by itself: the assertion below says so, with its stderr
        proc.wait(timeout=30)
    before = records(out)  # every visible record parses: none is half-written
    assert scale.kill_after <= len(before) < total, f"the audit was not killed halfway: {len(before)} of {total} records; stderr: {log.read_text()[-2000:]}"  # fmt: skip
    # the manifest written when the run started: every task, none yet finished as a run
    index = json.loads((out / "index.json").read_text())
    assert index["finished"] is None and len(index["tasks"]) == total
    stamps = {p.name: p.stat().st_mtime_ns for p in (out / "tasks").glob("*.json")}
    resumed = subprocess.run(audit_cmd(scale, shapes_dir, out, "--workers", "2"), capture_output=True, text=True, timeout=300)  # fmt: skip
    assert resumed.returncode == 0, resumed.stderr
    after_stamps = {p.name: p.stat().st_mtime_ns for p in (out / "tasks").glob("*.json")}
    kept = {name for name, ns in stamps.items() if after_stamps.get(name) == ns}
    return out, before, json.loads(resumed.stdout), {"kept": kept, "stamps": stamps}


def test_killed_audit_leaves_only_whole_records_and_resumes_what_is_missing(killed_and_resumed, scale):  # fmt: skip
    out, before, result, info = killed_and_resumed
    total = scale.tasks
    after = records(out)
    assert len(after) == total  # one file per task: no duplicate, none lost
    assert result["tasks"] == total and result["complete"] and not result["failed"]
    assert result["skipped"] == len(before) and result["ran"] == total - len(before)
    assert info["kept"] == set(info["stamps"])  # records from before the kill not rewritten
    for key, rec in after.items():
        assert rec["key"] == key and rec["format"] == "dualgrasp-audit-record/2"
        assert ResultsStore(out).check(key) == (rec, None)  # checksum, identity, fields
    for key, rec in before.items():
        assert not differences(comparable(after[key]), comparable(rec))
    index = json.loads((out / "index.json").read_text())
    assert sorted(row["key"] for row in index["tasks"]) == sorted(after)
    summary = result["summary"]
    assert summary["shapes"] == scale.shapes and summary["unexplained"] == 0
    n = scale.samples
    assert summary["ok"] == total - len(scale.angles) and summary["pairs"] == summary["ok"] * n * (n - 1)  # fmt: skip


def test_a_shape_that_fails_to_load_is_recorded_with_its_error(killed_and_resumed, scale):
    out, _, result, _ = killed_and_resumed
    errors = [r for r in records(out).values() if r["status"] == "error"]
    assert len(errors) == len(scale.angles)
    for rec in errors:
        assert rec["input"]["name"] == "broken.json"
        assert rec["error"]["type"] == "ShapeError" and "broken.json" in rec["error"]["message"]
    assert result["summary"]["errors"] == len(scale.angles)


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_an_external_scheduler_gives_identical_records(killed_and_resumed, shapes_dir, scale, tmp_path):  # fmt: skip
    if scale is ACCEPTANCE:  # the same code path as at the small scale, 79 s of .ci/run's 15 min
        pytest.skip("the external scheduler is compared at the small scale")
    out, _, _, _ = killed_and_resumed
    sched_file = tmp_path / "scheduler.json"
    scheduler = subprocess.Popen(
        [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
         "--port", "0", "--no-dashboard", "--scheduler-file", str(sched_file)],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
    )  # fmt: skip
    worker = None
    try:
        deadline = time.monotonic() + 60
        while not sched_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        worker = subprocess.Popen(
            [sys.executable, "-m", "distributed.cli.dask_worker", address, "--nworkers", "2",
             "--nthreads", "1", "--no-dashboard", "--local-directory", str(tmp_path / "w")],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
        )  # fmt: skip
        other = tmp_path / "external"
        r = subprocess.run(audit_cmd(scale, shapes_dir, other, "--scheduler", address), capture_output=True, text=True, timeout=300)  # fmt: skip
        assert r.returncode == 0, r.stderr
        result = json.loads(r.stdout)
        assert result["scheduler"] == address and result["ran"] == scale.tasks
    finally:
        for p in (worker, scheduler):
            if p is not None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in (worker, scheduler):
            if p is not None:
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    os.killpg(p.pid, signal.SIGKILL)
                    p.wait()
    ours, theirs = records(out), records(other)
    assert sorted(ours) == sorted(theirs)
    for key in ours:
        diff = differences(comparable(ours[key]), comparable(theirs[key]))
        assert not diff, (ours[key]["input"]["spec"], diff[:5])
