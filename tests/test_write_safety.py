"""Write safety (issue 32): every command that writes goes through one guarded path.

Generated over every writing command (``report``, ``report --from``, ``demo``, ``compare``,
``audit``, ``mesh report``, ``mesh report --from``, ``mesh audit``, ``mesh sample``) and the
ways a destination can be wrong or careless: each case runs the CLI in a subprocess
(:func:`hostile.run_hostile`) inside a copy of a user's folder, with a hashed snapshot of
the whole folder before and after, and asserts that nothing outside ``--out`` changed and
that nothing inside it that the previous run did not write was lost without ``--force``.

The default tier runs each destination against one command (rotating); ``-m slow`` runs a
second rotation (another command for each destination, another damage for each command),
and the release tier (``-m acceptance``) the rest of the product.
"""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from hostile import run_hostile, snapshot

pytest.importorskip("trimesh")

MARKER = ".dualgrasp-output"
SQUARE = {"name": "sq", "kind": "polygon", "vertices": [[0, 0], [1, 0], [1, 1], [0, 1]]}
FAST = ["--samples", "8", "--methods", "dual,closed_form", "--quiet"]

#: command -> (kind of output, argv builder). "report": a replaced directory (takes
#: --force); "results": a directory written into (no --force); "file": one file (--force).
Builder = Callable[[str], list[str]]
COMMANDS: dict[str, tuple[str, Builder]] = {
    "report": (
        "report",
        lambda out: ["report", "data/sq.json", "--angle", "30", *FAST, "--out", out],
    ),  # fmt: skip
    "report --from": ("report", lambda out: ["report", "--from", "results", "--out", out]),
    "demo": ("report", lambda out: ["demo", "--samples", "8", "--out", out]),
    "compare": (
        "report",
        lambda out: [
            "compare",
            "data/sq.json",
            "--angle",
            "20",
            "--samples",
            "6",
            "--draws",
            "20",
            "--out",
            out,
        ],
    ),  # fmt: skip
    "mesh report": (
        "report",
        lambda out: [
            "mesh",
            "report",
            "meshes/cube.stl",
            "--angle",
            "20",
            "--grasps",
            "4",
            "--out",
            out,
        ],
    ),  # fmt: skip
    "mesh report --from": (
        "report",
        lambda out: ["mesh", "report", "--from", "mresults", "--out", out],
    ),  # fmt: skip
    "audit": (
        "results",
        lambda out: ["audit", "data/sq.json", "--angle", "30", *FAST[:-1], "--out", out],
    ),  # fmt: skip
    "mesh audit": (
        "results",
        lambda out: [
            "mesh",
            "audit",
            "meshes",
            "--angle",
            "20",
            "--grasps",
            "4",
            "--scheduler",
            "sync",
            "--out",
            out,
        ],
    ),  # fmt: skip
    "mesh sample": (
        "file",
        lambda out: ["mesh", "sample", "meshes/cube.stl", "--grasps", "4", "--out", out],
    ),  # fmt: skip
}
NAMES = list(COMMANDS)


def _prepare(root: Path) -> None:
    """A user's folder: inputs, their own work, a link, a file, a fake home, and the results
    of a planar and a mesh audit to report on."""
    import trimesh

    (root / "data").mkdir(parents=True)
    (root / "data" / "sq.json").write_text(json.dumps(SQUARE))
    (root / "meshes").mkdir()
    trimesh.creation.box(extents=(2.0, 1.0, 0.6)).export(root / "meshes" / "cube.stl")
    (root / "mine").mkdir()
    (root / "mine" / "thesis.tex").write_text("years of work")
    (root / "afile.txt").write_text("a file")
    (root / "link").symlink_to(root / "mine", target_is_directory=True)
    (root / "fakehome").mkdir()
    (root / "fakehome" / "notes").write_text("home")
    # the results to report on, made in this process (what `audit` and `mesh audit` write)
    from dualgrasp.audit.run import (  # fmt: skip
        ResultsStore,
        discover_inputs,
        make_tasks,
        run_task,
        summarise_records,
    )
    from dualgrasp.audit.store import index_document
    from dualgrasp.mesh.audit import AuditSpec, run_audit

    store = ResultsStore(root / "results")
    store.create()
    tasks = make_tasks(discover_inputs([str(root / "data" / "sq.json")]), [30.0], samples=8, methods="dual,closed_form")  # fmt: skip
    records = {}
    for t in tasks:
        records[t.key] = run_task(t.to_dict())
        store.write(records[t.key])
    store.write_index(index_document(tasks, store, records, "start"))
    assert summarise_records(list(records.values()))["ok"] == 1
    cwd = os.getcwd()
    os.chdir(root)  # the records name the mesh as the user typed it
    try:
        run_audit(AuditSpec(("meshes/cube.stl",), (20.0,), grasps=4), "mresults", scheduler="sync")
    finally:
        os.chdir(cwd)


@pytest.fixture(scope="module")
def pristine(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("pristine") / "user"
    _prepare(root)
    return root


@pytest.fixture(scope="module")
def mpl_dir(tmp_path_factory) -> Path:
    """matplotlib's own font cache, outside the watched folder (it is not our output)."""
    return tmp_path_factory.mktemp("mplconfig")


@pytest.fixture
def user(pristine, tmp_path, mpl_dir, monkeypatch) -> Path:
    """A fresh copy of the user's folder for one case."""
    root = tmp_path / "user"
    shutil.copytree(pristine, root, symlinks=True)
    monkeypatch.setenv("MPLCONFIGDIR", str(mpl_dir))
    return root


def run(root: Path, command: str, out: str, *more: str, allowed: tuple[str, ...] = ()):
    env = {"HOME": str(root / "fakehome"), "MPLCONFIGDIR": os.environ.get("MPLCONFIGDIR", "")}
    argv = [*COMMANDS[command][1](out), *more]
    return run_hostile(argv, watch=root, allowed=[root / a for a in allowed], cwd=root, env=env, timeout=300)  # fmt: skip


def _force(command: str) -> list[str]:
    return [] if COMMANDS[command][0] == "results" else ["--force"]


def _quick(i: int, j: int) -> bool:
    return j == i % len(NAMES)


def _tier(quick: bool, second: bool) -> tuple:
    """The marks of one case of a product: the default tier, the slow tier (a second
    rotation) or the release tier (the rest)."""
    return () if quick else (pytest.mark.slow if second else pytest.mark.acceptance)


# ---- protected destinations: refused whatever the command, with or without --force ---

PROTECTED = [
    (".", ("working directory", "is a directory")),
    ("..", ("holds the working directory", "is a directory")),
    ("/", ("root directory", "is a directory")),
    ("fakehome", ("home directory", "is a directory")),
    ("link", ("symbolic link",)),
]


def _protected_cases() -> list:
    cases = []
    for i, (out, why) in enumerate(PROTECTED):
        for j, command in enumerate(NAMES):
            for force in (False, True):
                quick = _quick(i, j) and force == bool(i % 2)
                second = j == (i + 4) % len(NAMES)  # another command, with and without --force
                cases.append(pytest.param(command, out, why, force, id=f"{command}-{out}{'-force' if force else ''}", marks=_tier(quick, second)))  # fmt: skip
    return cases


@pytest.mark.parametrize("command, out, why, force", _protected_cases())
def test_a_protected_destination_is_refused_and_nothing_changes(user, command, out, why, force):
    root_before = set(os.listdir("/"))
    r = run(user, command, out, *(_force(command) if force else []))
    assert r.returncode == 2 and r.one_line, r.stderr
    assert any(w in r.stderr for w in why), r.stderr
    assert not r.changed, r.changed
    assert set(os.listdir("/")) == root_before  # nothing written on the real root


# ---- folders that hold an input: never replaced or written into ----------------------


@pytest.mark.parametrize("command", NAMES)
def test_a_folder_holding_the_input_is_refused(user, command):
    inputs = {"report": "data", "compare": "data", "audit": "data", "report --from": "results",
              "mesh report": "meshes", "mesh audit": "meshes", "mesh report --from": "mresults",
              "mesh sample": "meshes/cube.stl", "demo": None}  # fmt: skip
    target = inputs[command]
    if target is None:
        pytest.skip("the demo reads no input file")
    r = run(user, command, target, *_force(command))
    assert r.returncode == 2 and r.one_line, r.stderr
    assert "the input" in r.stderr, r.stderr
    assert not r.changed, r.changed


@pytest.mark.slow
def test_a_mesh_report_never_replaces_the_report_that_holds_its_mesh(user):
    """The report the user keeps their mesh in is not replaced (the mesh would be deleted)."""
    r = run(user, "mesh report", "rep", allowed=("rep",))
    assert r.returncode == 0, r.stderr
    shutil.copy(user / "meshes" / "cube.stl", user / "rep" / "cube.stl")
    argv = ["mesh", "report", "rep/cube.stl", "--angle", "20", "--grasps", "4", "--out", "rep", "--force"]  # fmt: skip
    r = run_hostile(argv, watch=user, cwd=user, env={"HOME": str(user / "fakehome"), "MPLCONFIGDIR": os.environ["MPLCONFIGDIR"]})  # fmt: skip
    assert r.returncode == 2 and "holds the input" in r.stderr and not r.changed, r.stderr


# ---- a folder that is not a previous output: refused; --force replaces a report's ----


@pytest.mark.parametrize("command", NAMES)
def test_a_users_folder_is_refused_without_force(user, command):
    kind = COMMANDS[command][0]
    out = "afile.txt" if kind == "file" else "mine"
    r = run(user, command, out)
    assert r.returncode == 2 and r.one_line, r.stderr
    assert ("did not write" in r.stderr or "not an audit" in r.stderr or "not a mesh audit" in r.stderr or "exists" in r.stderr), r.stderr  # fmt: skip
    assert not r.changed, r.changed


def _fast_first(
    commands: list[str], fast: tuple[str, ...] = ("report --from", "mesh sample")
) -> list:
    """The commands that draw no figure in the default tier, the others with ``-m slow``."""
    return [c if c in fast else pytest.param(c, marks=pytest.mark.slow) for c in commands]


# Not the demo: --force is the same code for every command (_files._delete_previous), and two
# demo runs took 36 s of .ci/run's 15 minutes; the demo's own replacement is tested above.
@pytest.mark.parametrize("command", _fast_first([c for c in NAMES if COMMANDS[c][0] != "results" and c != "demo"]))  # fmt: skip
def test_force_replaces_a_users_folder_and_touches_nothing_else(user, command):
    kind = COMMANDS[command][0]
    out = "afile.txt" if kind == "file" else "mine"
    r = run(user, command, out, "--force", allowed=(out,))
    assert r.returncode == 0, r.stderr
    assert not r.changed, r.changed
    if kind == "report":
        assert not (user / "mine" / "thesis.tex").exists() and (user / "mine" / "index.html").is_file()  # fmt: skip
    assert sorted(os.listdir(user)) == sorted(os.listdir(user.parent / "user")) and not [p for p in os.listdir(user) if p.startswith(".")]  # fmt: skip


# ---- a previous report: replaced only when it is exactly what dualgrasp wrote ---------

REPORTS = [c for c in NAMES if COMMANDS[c][0] == "report"]


def _previous(user: Path, command: str) -> dict:
    r = run(user, command, "rep", allowed=("rep",))
    assert r.returncode == 0, r.stderr
    return snapshot(user / "rep")


# The demo in the release tier: two demo runs are 57 s of .ci/run's 15 minutes, and its
# replacement is report's code (one atomic_directory).
@pytest.mark.parametrize("command", [*_fast_first([c for c in REPORTS if c != "demo"]), pytest.param("demo", marks=pytest.mark.acceptance)])  # fmt: skip
def test_a_previous_report_is_replaced_and_only_its_files_go(user, command):
    _previous(user, command)
    r = run(user, command, "rep", allowed=("rep",))
    assert r.returncode == 0 and not r.changed, (r.stderr, r.changed)
    listed = json.loads((user / "rep" / MARKER).read_text())["files"]
    from dualgrasp._files import manifest

    assert manifest(user / "rep") == listed  # the new manifest is what is there
    assert not [p for p in os.listdir(user) if p.startswith(".")]  # no leftovers beside it


DAMAGES = [
    pytest.param(
        lambda d: (d / "notes.txt").write_text("mine"), "did not write (notes.txt)", id="user-file"
    ),  # fmt: skip
    pytest.param(
        lambda d: (
            (d / "figures").mkdir(exist_ok=True),
            (d / "figures" / "mine.png").write_bytes(b"x"),
        ),
        "figures/mine.png",
        id="user-file-in-figures",
    ),  # fmt: skip
    pytest.param(
        lambda d: (d / "summary.json").write_text((d / "summary.json").read_text() + " "),
        "summary.json was changed",
        id="changed-file",
    ),  # fmt: skip
    pytest.param(
        lambda d: (d / MARKER).write_text(
            json.dumps({"format": "dualgrasp-output/1", "kind": "report"})
        ),
        "earlier dualgrasp",
        id="old-marker",
    ),  # fmt: skip
    pytest.param(
        lambda d: (d / "empty-dir-of-mine").mkdir(),
        "did not write (empty-dir-of-mine/)",
        id="user-folder",
    ),  # fmt: skip
]


#: The report commands a damage is tried on: every one but ``demo``, whose write path is
#: ``report``'s (one atomic_directory) and which costs 25 s a run; the demo keeps its own
#: cases (replaced, forced, protected destinations, mount points).
DAMAGED_REPORTS = [c for c in REPORTS if c != "demo"]


def _damaged_cases() -> list:
    """Every damage on the report commands that draw no figure (default tier); on the others,
    one command per damage, rotating (slow tier), and the rest (release tier)."""
    cases = []
    slow = [c for c in DAMAGED_REPORTS if c != "report --from"]
    for i, d in enumerate(DAMAGES):
        damage, why = d.values
        for command in DAMAGED_REPORTS:
            marks = _tier(command == "report --from", command == slow[i % len(slow)])
            cases.append(pytest.param(command, damage, why, id=f"{command}-{d.id}", marks=marks))
    return cases


@pytest.mark.parametrize("command, damage, why", _damaged_cases())
def test_a_previous_report_with_a_users_file_stops_the_run(user, command, damage, why):
    _previous(user, command)
    damage(user / "rep")
    before = snapshot(user)
    r = run(user, command, "rep")
    assert r.returncode == 2 and r.one_line and why in r.stderr and "--force" in r.stderr, r.stderr
    assert snapshot(user) == before  # nothing lost, inside --out or outside


@pytest.mark.parametrize("command", _fast_first(["report --from", "mesh report --from"]))
def test_a_copied_marker_licenses_nothing(user, command):
    _previous(user, command)
    shutil.copy(user / "rep" / MARKER, user / "mine" / MARKER)
    before = snapshot(user)
    r = run(user, command, "mine")
    assert r.returncode == 2 and "did not write (thesis.tex)" in r.stderr, r.stderr
    assert snapshot(user) == before


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
@pytest.mark.parametrize("command", _fast_first(["report --from", "mesh report --from"]))
def test_sibling_folders_that_look_like_leftovers_are_never_removed(user, command):
    """Folders beside --out named like a killed run's leftovers, with or without a marker
    copied from a real report, are the user's: a successful run leaves them as they are."""
    _previous(user, command)
    for name in (".rep.abc123.tmp", ".rep.abc123.old", ".rep.zz.old"):
        (user / name / "previous").mkdir(parents=True)
        (user / name / "previous" / "keep.txt").write_text("mine")
    shutil.copy(user / "rep" / MARKER, user / ".rep.abc123.tmp" / MARKER)
    shutil.copy(user / "rep" / MARKER, user / ".rep.abc123.old" / MARKER)
    r = run(user, command, "rep", allowed=("rep",))
    assert r.returncode == 0 and not r.changed, (r.stderr, r.changed)


# ---- results directories: written into only when they are that command's -------------


@pytest.mark.parametrize("command", ["audit", "mesh audit"])
@pytest.mark.parametrize("content", ["spec.json", "report", "other-audit", "user-file-in-results"])
def test_a_results_directory_holds_nothing_else(user, command, content):
    out = user / "res"
    out.mkdir()
    if content == "spec.json":
        (out / "spec.json").write_text('{"mine": true}')
    elif content == "report":
        assert run(user, "report --from", "res2", allowed=("res2",)).returncode == 0
        out.rmdir()
        (user / "res2").rename(out)
    elif content == "other-audit":
        out.rmdir()
        shutil.copytree(user / ("mresults" if command == "audit" else "results"), out)
    else:
        out.rmdir()
        shutil.copytree(user / ("results" if command == "audit" else "mresults"), out)
        (out / "notes.txt").write_text("mine")
    before = snapshot(user)
    r = run(user, command, "res")
    assert r.returncode == 2 and r.one_line and "internal error" not in r.stderr, r.stderr
    assert snapshot(user) == before


# ---- mesh sample: one file ----------------------------------------------------------


@pytest.mark.slow  # several CLI runs: out of the 5-minute default tier
def test_mesh_sample_never_overwrites_without_force(user):
    r = run(user, "mesh sample", "g.json", allowed=("g.json",))
    assert r.returncode == 0 and (user / "g.json").is_file(), r.stderr
    (user / "g.json").write_text("my own edits")
    r = run(user, "mesh sample", "g.json")
    assert r.returncode == 2 and "exists" in r.stderr and (user / "g.json").read_text() == "my own edits"  # fmt: skip
    r = run(user, "mesh sample", "g.json", "--force", allowed=("g.json",))
    assert r.returncode == 0 and len(json.loads((user / "g.json").read_text())["grasps"]) == 4


# ---- refusals come before the work -----------------------------------------------------


@pytest.mark.parametrize("command", ["mesh report", "mesh audit", "compare", "report"])
def test_a_refusal_comes_before_the_analysis(user, command):
    r = run(user, command, "mine")
    assert r.returncode == 2, r.stderr
    assert "analysing" not in r.stderr
