"""Hostile suite, writes (issue 14, Deliver 1, 5 and 6): what ``--out`` may replace, full,
read-only and vanished destinations, leftovers of killed runs, signals and errors.

Each family is generated over the commands that write an output directory (``report``,
``report --from``, ``demo``, ``audit``) and the ways a destination can be wrong; every case
runs the CLI in a subprocess under the harness's memory and time limits
(:func:`hostile.run_hostile`) and asserts exit 2, one line on stderr naming the reason, and
that nothing in the sandbox changed. Mount points, full and read-only file systems are real
tmpfs mounts in a private mount namespace (``unshare -rm``; skipped where that is not
allowed). Refusals come before any analysis, so each case takes about 0.4 s.
"""

from __future__ import annotations

import errno
import json
import os
import shlex
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hostile import HostileResult, run_hostile, snapshot

SQUARE = {"name": "sq", "kind": "polygon", "vertices": [[0, 0], [1, 0], [1, 1], [0, 1]]}
FAST = ["--samples", "8", "--methods", "dual,closed_form", "--quiet"]
MARKER = ".dualgrasp-output"


@pytest.fixture(scope="module")
def sandbox(tmp_path_factory) -> Path:
    """A user's directory: shape files, their own files, a previous report, an audit."""
    root = tmp_path_factory.mktemp("sandbox")
    (root / "data" / "sub").mkdir(parents=True)
    (root / "data" / "sub" / "sq.json").write_text(json.dumps(SQUARE))
    (root / "mine").mkdir()
    (root / "mine" / "thesis.tex").write_text("years of work")
    (root / "empty").mkdir()
    (root / "afile.txt").write_text("a file")
    (root / "link").symlink_to(root / "mine", target_is_directory=True)
    (root / "fakehome").mkdir()
    (root / "fakehome" / "notes").write_text("home")
    from dualgrasp.audit.run import ResultsStore, discover_inputs, make_tasks, run_task

    store = ResultsStore(root / "results")
    store.create()
    for t in make_tasks(discover_inputs(["square"]), [30.0], samples=8, methods="dual,closed_form"):  # fmt: skip
        store.write(run_task(t.to_dict()))
    return root


def run(sandbox: Path, *args: str | os.PathLike[str], allowed=(), **kw) -> HostileResult:
    env = {"HOME": str(sandbox / "fakehome"), **kw.pop("env", {})}
    return run_hostile(list(args), watch=sandbox, allowed=list(allowed), cwd=sandbox, env=env, **kw)  # fmt: skip


SHAPE = "data/sub/sq.json"
# (where --out points, a fragment of the one line): refused whatever the command, even
# with --force (a protected directory) or without it (a directory that is not ours).
PROTECTED = [
    (".", "working directory"),
    ("..", "holds the working directory"),
    ("/", "root directory"),
    ("fakehome", "home directory"),
    ("link", "symbolic link"),
    ("afile.txt", "not a directory"),
    ("afile.txt/sub", "not a directory"),
    (SHAPE, "not a directory"),
]
INPUT_DIRS = [("data/sub", "holds the input"), ("data", "holds the input")]
NOT_OURS = [("mine", "did not write"), ("results", "audit's results")]


def report_cmd(out: str, *more: str) -> list[str]:
    return ["report", SHAPE, "--angle", "30", *FAST, "--out", out, *more]


def from_cmd(out: str, *more: str) -> list[str]:
    return ["report", "--from", "results", "--out", out, *more]


def demo_cmd(out: str, *more: str) -> list[str]:
    return ["demo", "--samples", "8", "--out", out, *more]


COMMANDS = {"report": report_cmd, "report --from": from_cmd, "demo": demo_cmd}


def _protected_cases() -> list:
    """Every (command, destination, force); one command per destination (rotating, --force
    alternating) in the default tier, the full product with ``-m slow``."""
    cases = []
    names = list(COMMANDS)
    for i, (out, why) in enumerate(PROTECTED + INPUT_DIRS):
        for j, command in enumerate(names):
            for force in (False, True):
                if command != "report" and (out, why) in INPUT_DIRS:
                    if force:
                        continue  # not this command's input: --force may replace it (below)
                    why_here = "did not write"
                else:
                    why_here = why
                quick = j == i % len(names) and force == bool(i % 2) or (command != "report" and (out, why) in INPUT_DIRS and j == i % len(names))  # fmt: skip
                cases.append(pytest.param(command, out, why_here, force, id=f"{command}-{out}{'-force' if force else ''}", marks=() if quick else pytest.mark.slow))  # fmt: skip
    return cases


@pytest.mark.parametrize("command, out, why, force", _protected_cases())
def test_protected_destinations_are_refused_even_with_force(sandbox, command, out, why, force):
    r = run(sandbox, *COMMANDS[command](out, *(["--force"] if force else [])))
    r.assert_refused(why)


def test_report_from_never_replaces_or_nests_in_its_results(sandbox):
    run(sandbox, *from_cmd("results", "--force")).assert_refused("is the input results")
    run(sandbox, *from_cmd("results/rep")).assert_refused("inside the input directory")


@pytest.mark.parametrize("out, why", NOT_OURS, ids=[o for o, _ in NOT_OURS])
@pytest.mark.parametrize("command", list(COMMANDS))
def test_a_directory_that_is_not_ours_is_refused_without_force(sandbox, command, out, why):
    if command == "report --from" and out == "results":
        pytest.skip("its own input: refused even with --force (below)")
    run(sandbox, *COMMANDS[command](out)).assert_refused(why, "--force")


@pytest.mark.parametrize(
    "out, why",
    [(".", "working directory"), ("mine", "not an audit's results"), ("afile.txt", "not a directory"),
     ("link", "symbolic link"), ("fakehome", "home directory"), ("data/sub", "holds the input")],
)  # fmt: skip
def test_audit_writes_only_into_a_new_empty_or_audit_directory(sandbox, out, why):
    r = run(sandbox, "audit", "square", SHAPE, "--angle", "30", "--samples", "8", "--out", out)
    r.assert_refused(why)


def test_two_audits_on_one_results_directory_cannot_both_run(sandbox, tmp_path):
    import fcntl

    results = tmp_path / "res"
    from dualgrasp.audit.store import ResultsStore

    store = ResultsStore(results)
    store.create()
    with store.lock():  # another audit holds it
        r = run_hostile(["audit", "square", "--angle", "30", "--samples", "8", "--out", results], watch=tmp_path)  # fmt: skip
        r.assert_refused("another audit is running", f"pid {os.getpid()}")
    fd = os.open(results / ".lock", os.O_RDWR)
    try:  # released: the kernel drops a flock when its holder ends, however it ends
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    finally:
        os.close(fd)


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_allowed_destinations_new_previous_empty_and_forced(sandbox, tmp_path):
    """``report --from`` (the same writer and rules as ``report``, no figures: fast)."""
    work = tmp_path / "w"
    shutil.copytree(sandbox / "results", work / "results")
    (work / "mine").mkdir()
    (work / "mine" / "keep.txt").write_text("x")
    (work / "empty").mkdir()
    # a new directory (and its missing parents), then the same again: a previous output
    for _ in range(2):
        r = run_hostile(from_cmd("out/rep"), watch=work, allowed=[work / "out"], cwd=work)
        assert r.returncode == 0 and not r.changed, (r.stderr, r.changed)
        assert json.loads((work / "out" / "rep" / MARKER).read_text())["kind"] == "report"
    # an empty directory; a user's directory with --force (its files are replaced)
    for out, more in (("empty", []), ("mine", ["--force"])):
        r = run_hostile(from_cmd(out, *more), watch=work, allowed=[work / out], cwd=work)
        assert r.returncode == 0 and not r.changed, (r.stderr, r.changed)
        assert (work / out / "index.html").is_file() and (work / out / MARKER).is_file()
    assert not (work / "mine" / "keep.txt").exists()
    assert sorted(p.name for p in work.iterdir()) == ["empty", "mine", "out", "results"]  # no leftovers  # fmt: skip
    assert sorted(p.name for p in (work / "out").iterdir()) == ["rep"]


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_a_report_replaces_its_previous_output(sandbox, tmp_path):
    shutil.copytree(sandbox / "data", tmp_path / "data")
    r = run_hostile(report_cmd("rep"), watch=tmp_path, allowed=[tmp_path / "rep"], cwd=tmp_path)
    assert r.returncode == 0 and not r.stderr_lines and not r.changed, (r.stderr, r.changed)
    first = json.loads((tmp_path / "rep" / MARKER).read_text())["files"]
    r = run_hostile(report_cmd("rep"), watch=tmp_path, allowed=[tmp_path / "rep"], cwd=tmp_path)
    assert r.returncode == 0 and not r.stderr_lines and not r.changed, (r.stderr, r.changed)
    assert sorted(json.loads((tmp_path / "rep" / MARKER).read_text())["files"]) == sorted(first)
    assert (tmp_path / "rep" / "figures").is_dir()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data", "rep"]


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_a_marker_without_a_manifest_licenses_nothing(sandbox, tmp_path):
    """A marker of the first format (no manifest) says a directory was a report, not which
    files it wrote: its files are the user's until --force (issue 32)."""
    shutil.copytree(sandbox / "data", tmp_path / "data")
    (tmp_path / "rep").mkdir()
    (tmp_path / "rep" / MARKER).write_text(json.dumps({"format": "dualgrasp-output/1", "kind": "report"}))  # fmt: skip
    (tmp_path / "rep" / "stale.html").write_text("old")
    r = run_hostile(report_cmd("rep"), watch=tmp_path, cwd=tmp_path)
    r.assert_refused("earlier dualgrasp", "--force")
    r = run_hostile(report_cmd("rep", "--force"), watch=tmp_path, allowed=[tmp_path / "rep"], cwd=tmp_path)  # fmt: skip
    assert r.returncode == 0 and not r.changed, (r.stderr, r.changed)
    assert not (tmp_path / "rep" / "stale.html").exists() and (tmp_path / "rep" / "figures").is_dir()  # fmt: skip


def test_a_vanished_working_directory_is_one_line(tmp_path):
    gone = tmp_path / "gone"
    gone.mkdir()
    script = f"cd {shlex.quote(str(gone))} && rmdir {shlex.quote(str(gone))} && exec {shlex.quote(sys.executable)} -m dualgrasp report square --angle 30 --out rep"  # fmt: skip
    p = subprocess.run(["sh", "-c", script], capture_output=True, text=True, timeout=60)
    r = HostileResult(p.returncode, p.stdout, p.stderr, False)
    r.assert_refused("No such file or directory")


# ---- killed runs and their leftovers ---------------------------------------------------


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_a_killed_report_leaves_only_what_the_next_run_removes(sandbox, tmp_path):
    out = tmp_path / "rep"
    cmd = [sys.executable, "-m", "dualgrasp", "report", "square", "--angle", "30", *FAST, "--out", str(out)]  # fmt: skip
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while not list(tmp_path.glob(".rep.*.tmp/figures/*")) and time.monotonic() < deadline:
        time.sleep(0.01)
    p.send_signal(signal.SIGKILL)
    p.wait(timeout=30)
    leftover = list(tmp_path.glob(".rep.*.tmp"))
    assert len(leftover) == 1 and not out.exists()  # killed while drawing
    # killed mid-swap: a replaced output moved aside, its marker naming it and its target
    from dualgrasp._files.markers import _marker_bytes

    old = tmp_path / ".rep.abcd1234.old"
    (old / "previous").mkdir(parents=True)
    (old / MARKER).write_bytes(_marker_bytes("replaced", leftover={"dir": str(old), "target": str(out)}))  # fmt: skip
    # and a user's folder of the same shape, without that marker: never taken for one
    (tmp_path / ".rep.user.old" / "previous").mkdir(parents=True)
    r = run_hostile(["report", "--from", sandbox / "results", "--out", out], watch=tmp_path, allowed=[out, old, *leftover])  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == [".rep.user.old", "rep"]  # ours cleaned  # fmt: skip


def test_a_live_temporary_directory_is_not_taken_for_a_leftover(tmp_path):
    from dualgrasp._files import atomic_directory
    from dualgrasp._files.directory import _remove_leftovers

    with atomic_directory(tmp_path / "rep") as tmp:
        assert _remove_leftovers(tmp_path, "rep") == 0 and tmp.is_dir()  # its lock is held
    (tmp_path / ".rep.x.tmp").mkdir()  # not ours (no marker): left alone
    assert _remove_leftovers(tmp_path, "rep") == 0
    shutil.copy(tmp_path / "rep" / MARKER, tmp_path / ".rep.x.tmp" / MARKER)  # a copied marker
    assert _remove_leftovers(tmp_path, "rep") == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [".rep.x.tmp", "rep"]


# ---- full and read-only file systems, mount points: real tmpfs mounts ------------------


def in_mount_ns(tmp_path: Path, mount_opts: str, args: list[str], prepare: str = "") -> tuple[HostileResult, list[str]]:  # fmt: skip
    """Mount a tmpfs at ``tmp_path/mnt`` in a private mount namespace, run the CLI there
    (cwd ``tmp_path``); the result and what the tmpfs holds after."""
    mnt = tmp_path / "mnt"
    mnt.mkdir(exist_ok=True)
    listing = tmp_path / "listing.txt"
    q = shlex.quote
    script = (
        f"mount -t tmpfs -o {q(mount_opts)} tmpfs {q(str(mnt))} || exit 99; {prepare}"
        f" {q(sys.executable)} -m dualgrasp {' '.join(q(a) for a in args)}; rc=$?;"
        f" (cd {q(str(mnt))} && find . -mindepth 1 | sort) > {q(str(listing))}; exit $rc"
    )
    try:
        p = subprocess.run(["unshare", "-rm", "sh", "-c", script], capture_output=True, text=True, timeout=120, cwd=tmp_path)  # fmt: skip
    except FileNotFoundError:
        pytest.skip("no unshare here")
    if p.returncode == 99 or "unshare" in p.stderr:
        pytest.skip(f"cannot mount a tmpfs in a private namespace: {p.stderr.strip()}")
    return HostileResult(p.returncode, p.stdout, p.stderr, False), listing.read_text().split()


@pytest.mark.parametrize("command", ["report", pytest.param("report --from", marks=pytest.mark.slow), pytest.param("demo", marks=pytest.mark.slow)])  # fmt: skip
def test_a_mount_point_is_never_replaced(sandbox, tmp_path, command):
    shutil.copytree(sandbox / "results", tmp_path / "results")
    shutil.copytree(sandbox / "data", tmp_path / "data")
    before = snapshot(tmp_path)
    # a previous report on the mount: still not replaced (the rename would be EBUSY)
    prepare = f"{shlex.quote(sys.executable)} -c 'from dualgrasp._files import write_marker; write_marker(\"mnt\", \"report\")';"  # fmt: skip
    r, listing = in_mount_ns(tmp_path, "size=8m", COMMANDS[command]("mnt", "--force"), prepare)
    r.assert_refused("mnt: is a mount point")
    assert listing == [f"./{MARKER}"]  # nothing written, nothing left
    assert {k for k, v in snapshot(tmp_path).items() if before.get(k) != v} <= {"listing.txt", "mnt"}  # fmt: skip


@pytest.mark.parametrize("command", ["report", pytest.param("report --from", marks=pytest.mark.slow), pytest.param("demo", marks=pytest.mark.slow), "audit"])  # fmt: skip
def test_a_full_file_system_is_refused_before_the_work(sandbox, tmp_path, command):
    shutil.copytree(sandbox / "results", tmp_path / "results")
    shutil.copytree(sandbox / "data", tmp_path / "data")
    args = ["audit", "square", "--angle", "30", "--samples", "8", "--out", "mnt/res"] if command == "audit" else COMMANDS[command]("mnt/rep")  # fmt: skip
    r, listing = in_mount_ns(tmp_path, "size=64k", args)
    r.assert_refused("mnt: no space left for the output")
    assert listing == [] and "analysing" not in r.stderr  # refused before the analysis


@pytest.mark.slow  # timed out of the default tier (issue 27: it must finish in 5 min)
def test_a_disk_that_fills_during_the_report_is_one_line_and_leaves_nothing(sandbox, tmp_path):
    # 640 kB free passes the 512 KiB check; the figures need about 0.8 MB
    args = ["report", "square", "--angle", "30", *FAST, "--out", "mnt/rep"]
    r, listing = in_mount_ns(tmp_path, "size=640k", args)
    assert r.returncode == 2 and r.one_line, r.stderr
    assert "No space left on device" in r.stderr
    assert listing == []  # the temporary directory is removed


def test_a_read_only_file_system_is_refused_before_the_work(tmp_path):
    r, listing = in_mount_ns(tmp_path, "ro,size=1m", ["report", "square", "--angle", "30", "--out", "mnt/rep"])  # fmt: skip
    r.assert_refused("mnt: cannot write here: Read-only file system")
    r, _ = in_mount_ns(tmp_path, "ro,size=1m", ["audit", "square", "--angle", "30", "--out", "mnt/res"])  # fmt: skip
    r.assert_refused("cannot write here: Read-only file system")


# ---- ENOSPC inside the process: every writer, one line, exit 2 --------------------------


def _enospc(*args, **kwargs):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), "somewhere/file.json")


def test_enospc_while_writing_report_from_is_one_line(sandbox, tmp_path, monkeypatch, capsys):
    from dualgrasp.cli import main
    from dualgrasp.report import audit as report_audit

    monkeypatch.setattr(report_audit, "write_documents", _enospc)
    assert main(["report", "--from", str(sandbox / "results"), "--out", str(tmp_path / "rep")]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err == ["dualgrasp report: error: somewhere/file.json: No space left on device"]
    assert list(tmp_path.iterdir()) == []  # the temporary directory is removed


def test_enospc_when_the_probe_writes_is_a_refusal_before_the_work(tmp_path, monkeypatch, capsys):
    from dualgrasp.cli import main

    monkeypatch.setattr(os, "fsync", _enospc)  # every fsync: the probe's first
    assert main(["report", "square", "--angle", "30", "--out", str(tmp_path / "rep")]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert "cannot write here: No space left on device" in line
    assert list(tmp_path.iterdir()) == []


def test_enospc_while_an_audit_writes_its_records_is_one_line(tmp_path, monkeypatch, capsys):
    pytest.importorskip("distributed")
    from distributed import Client

    from dualgrasp.audit import run as audit_run
    from dualgrasp.audit.store import ResultsStore
    from dualgrasp.cli import main

    def in_process(scheduler=None, workers=None):
        client = Client(processes=False, n_workers=1, threads_per_worker=1, dashboard_address=None)  # fmt: skip
        return client, client.close

    monkeypatch.setattr(audit_run, "open_client", in_process)
    monkeypatch.setattr(ResultsStore, "write", _enospc)
    out = tmp_path / "res"
    assert main(["audit", "square", "--angle", "30", "--samples", "8", "--methods", "dual", "--out", str(out)]) == 2  # fmt: skip
    assert capsys.readouterr().err.splitlines() == ["dualgrasp audit: error: somewhere/file.json: No space left on device"]  # fmt: skip
    assert sorted(p.name for p in out.iterdir()) == [
        MARKER,
        ".lock",
        "index.json",
        "tasks",
    ]  # the manifest of the tasks to come
    assert list((out / "tasks").iterdir()) == []


# ---- every other error: one line --------------------------------------------------------


@pytest.mark.parametrize(
    "exc, expected",
    [
        (RecursionError("maximum recursion depth exceeded"), "error: input nested too deeply"),
        (PermissionError(errno.EACCES, "Permission denied", "/x/y"), "error: /x/y: Permission denied"),
        (OSError(errno.EBUSY, "Device or resource busy", "a", None, "b"), "error: a -> b: Device or resource busy"),
        (MemoryError(), "error: out of memory"),
        (TypeError("unsupported operand\ntype(s)"), "internal error: TypeError: unsupported operand type(s) (a bug in dualgrasp"),
    ],
)  # fmt: skip
def test_every_exception_reaching_main_is_one_line_exit_2(monkeypatch, capsys, exc, expected):
    from dualgrasp.cli import info, main

    def boom(args):
        raise exc

    monkeypatch.setattr(info, "run", boom)
    assert main(["info", "square"]) == 2
    (line,) = capsys.readouterr().err.splitlines()
    assert line.startswith(f"dualgrasp info: {expected}"), line


# ---- signals --------------------------------------------------------------------------


def test_sigterm_unwinds_as_an_interrupt_and_exits_143(monkeypatch, capsys, tmp_path):
    from dualgrasp.cli import info, main

    def killed(args):
        with open(tmp_path / "f", "w"):  # unwinds through with-blocks, as Ctrl-C does
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(5)

    monkeypatch.setattr(info, "run", killed)
    assert main(["info", "square"]) == 143
    assert capsys.readouterr().err.splitlines() == ["dualgrasp info: terminated (SIGTERM)"]
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # restored


@pytest.mark.parametrize("sig, status, line", [pytest.param(signal.SIGINT, 130, "dualgrasp audit: interrupted", marks=pytest.mark.slow), pytest.param(signal.SIGTERM, 143, "dualgrasp audit: terminated (SIGTERM)", marks=pytest.mark.slow)])  # fmt: skip
def test_a_signal_during_an_audit_is_one_line_and_no_worker_traceback(tmp_path, sig, status, line):
    """Sent to the whole process group, as a terminal's Ctrl-C is: the workers too."""
    pytest.importorskip("distributed")
    out = tmp_path / "res"
    # 18 tasks of 1,200 samples: on 2 quiet cores the first lands at ~3 s and the last ~5 s
    # later, so the signal sent on the first one arrives with most of the work still to do
    # (with 6 tasks of 300 samples they all landed within 0.15 s, and the audit sometimes
    # finished before the signal reached it).
    angles = [a for deg in (10, 20, 30, 40, 50, 60) for a in ("--angle", str(deg))]
    cmd = [sys.executable, "-m", "dualgrasp", "audit", "square", "L-shape", "comb", *angles, "--samples", "1200", "--methods", "dual,closed_form", "--workers", "2", "--out", str(out)]  # fmt: skip

    # The child starts with SIGINT at its default: a shell's background job (`.ci/run &`, the
    # way the clean-clone runs were started) ignores SIGINT, the ignore is inherited, and
    # Python then keeps it ignored, so the audit ran to the end and exited 0 (the clean-clone
    # failures of this test, twice). A terminal's Ctrl-C never meets an ignored SIGINT.
    def default_sigint() -> None:  # pragma: no cover - runs in the child
        signal.signal(signal.SIGINT, signal.SIG_DFL)

    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, start_new_session=True, preexec_fn=default_sigint)  # fmt: skip
    try:
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline and p.poll() is None:
            if (out / "tasks").is_dir() and any(not n.startswith(".") for n in os.listdir(out / "tasks")):  # fmt: skip
                break
            time.sleep(0.02)
        assert p.poll() is None, "the audit ended before it could be stopped"
        os.killpg(p.pid, sig)
        _, err = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    assert p.returncode == status, err
    assert err.splitlines() == [line]
    # and the next run does what is left
    r = run_hostile(cmd[3:], watch=tmp_path, allowed=[out])
    assert r.returncode == 0 and not r.stderr_lines, r.stderr


@pytest.mark.parametrize("args", [["shapes"], ["info", "square", "--json"], ["methods"]])
def test_a_full_stdout_is_one_line(args):
    if not os.path.exists("/dev/full"):
        pytest.skip("no /dev/full")
    with open("/dev/full", "w") as full:
        p = subprocess.run([sys.executable, "-m", "dualgrasp", *args], stdout=full, stderr=subprocess.PIPE, text=True, timeout=60)  # fmt: skip
    assert p.returncode == 2 and p.stderr.splitlines() == [f"dualgrasp {args[0]}: error: No space left on device"]  # fmt: skip
