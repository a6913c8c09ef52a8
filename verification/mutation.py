"""Mutation testing of the checker: mutants nobody chose, and which of our checks kill them.

Uses cosmic-ray (a maintained mutation tool) on a *copy* of the source tree (the checkout is
never mutated), over the core: geometry, dual construction and GSI, closure oracles and the
cross-checker's classifier. Every mutant is first run against ``dualgrasp verify --quick
--no-faults`` (the campaign alone: cases with expected values, random shapes, every method
cross-checked); the mutants verify lets through are then run against the fast test suite.

The mutants are a sample drawn with a seeded generator, uniformly over cosmic-ray's work
items within each module, the count per module proportional to its number of mutants (at
least one), so the sample is reproducible and not chosen by hand. Mutants listed in
``verification/mutation-equivalent.json`` (matched by module and diff) are equivalent: each
entry says in a sentence why no behaviour changes; they are left out of the scores.

Usage::

    python verification/mutation.py --sample 80 --seed 1          # ~1 hour on 2 cores
    python verification/mutation.py --sample 80 --seed 1 --table  # rewrite the table only
    python verification/mutation.py --sample 30 --seed 7 --module src/dualgrasp/geometry/segments.py \
        --out verification/mutation/kernels                       # one module's mutants only

Writes ``verification/mutation/results.json`` (every mutant: module, operator, diff, which
killer caught it) and ``verification/mutation/table.md`` (the table of
verification/README.md). Needs ``pip install -e '.[mutation]'``.
"""

from __future__ import annotations

import argparse
import ast
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
from collections import Counter, defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
OUT = REPO / "verification" / "mutation"
EQUIVALENT = REPO / "verification" / "mutation-equivalent.json"

#: The core whose mutants are drawn: every formula and tolerance the verdicts rest on.
CORE = (
    "src/dualgrasp/geometry/shapes.py",
    "src/dualgrasp/geometry/curves.py",
    "src/dualgrasp/geometry/parameters.py",
    "src/dualgrasp/geometry/library.py",
    "src/dualgrasp/geometry/contacts.py",
    "src/dualgrasp/geometry/segments.py",
    "src/dualgrasp/geometry/pairs.py",
    "src/dualgrasp/geometry/checks.py",
    "src/dualgrasp/dual/steps.py",
    "src/dualgrasp/dual/construction.py",
    "src/dualgrasp/dual/projective.py",
    "src/dualgrasp/dual/gsi/pairs.py",
    "src/dualgrasp/dual/gsi/curve.py",
    "src/dualgrasp/dual/gsi/map.py",
    "src/dualgrasp/closure/closed_form.py",
    "src/dualgrasp/closure/fused.py",
    "src/dualgrasp/closure/common.py",
    "src/dualgrasp/closure/grasp.py",
    "src/dualgrasp/closure/programs.py",
    "src/dualgrasp/closure/solve.py",
    "src/dualgrasp/compare/classify.py",
    "src/dualgrasp/config.py",
)

VERIFY = "{python} -m dualgrasp verify --quick --no-faults"
#: The packages beyond the planar core (issue 28), each sampled on its own (``--package``).
#: Their killer is the same campaign with its random planar shapes cut off by the budget
#: (``--budget-s 0.01``: the cases and every check of verify/oracles.py run, the bulk of
#: random planar pairs, which touches none of these modules, does not): 44 s a mutant.
PACKAGES: dict[str, tuple[str, ...]] = {
    "grasps": tuple(
        f"src/dualgrasp/grasps/{m}.py"
        for m in ("programs", "solve", "matrix", "cones", "closed_form", "hull", "model", "oracles")
    ),  # fmt: skip
    "mesh": tuple(
        f"src/dualgrasp/mesh/{m}.py" for m in ("jaw", "section", "walk", "analysis", "oracles3d")
    ),  # fmt: skip
    "robustness": tuple(
        f"src/dualgrasp/robustness/{m}.py" for m in ("probability", "regions", "edges", "kernel")
    ),  # fmt: skip
    "classifier": (
        "src/dualgrasp/compare/classify.py",
        "src/dualgrasp/grasps/classify.py",
        "src/dualgrasp/mesh/causes.py",
    ),  # fmt: skip
}
VERIFY_CHECKS = VERIFY + " --budget-s 0.01"
SUITE = "{python} -m pytest -q -x -p no:cacheprovider -n 2 --dist loadfile tests"


def _copy_tree(dest: Path) -> None:
    """The checkout as the suite sees it (examples, benchmarks, reports, the docs' config...),
    without git, caches and the mutation results."""
    ignore = shutil.ignore_patterns(".git", "__pycache__", "*.egg-info", "mutation", ".hypothesis", ".pytest_cache", ".mypy_cache", ".ruff_cache", ".import_linter_cache", ".benchmarks", "build", "dist")  # fmt: skip
    for src in sorted(REPO.iterdir()):
        if src.name in (".git", ".hypothesis", ".pytest_cache", ".mypy_cache", ".ruff_cache", ".import_linter_cache", ".benchmarks"):  # fmt: skip
            continue
        if src.is_dir():
            shutil.copytree(src, dest / src.name, ignore=ignore)
        elif src.exists():
            shutil.copy2(src, dest / src.name)


def _env(work: Path) -> dict[str, str]:
    env = dict(os.environ)
    # The copy's sources come before the installed (editable) package on sys.path.
    # No empty entry: Python reads one as the working directory, and a test that removes its
    # working directory would then fail at start-up, before dualgrasp runs.
    old = env.get("PYTHONPATH", "")
    env["PYTHONPATH"] = str(work / "src") + (os.pathsep + old if old else "")
    env.setdefault("OMP_NUM_THREADS", "1")
    return env


def _config(work: Path, timeout: float, modules: tuple[str, ...], verify: str) -> Path:
    paths = ", ".join(f'"{p}"' for p in modules)
    text = (
        "[cosmic-ray]\n"
        f"module-path = [{paths}]\n"
        f"timeout = {timeout}\n"
        "excluded-modules = []\n"
        f'test-command = "{verify.format(python=sys.executable)}"\n\n'
        '[cosmic-ray.distributor]\nname = "local"\n'
    )
    cfg = work / "cosmic-ray.toml"
    cfg.write_text(text)
    return cfg


def _annotation_spans(module: Path) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """The (start, end) positions, (line, column) as cosmic-ray counts them, of every
    annotation in ``module``: arguments', returns' and annotated assignments'."""
    spans = []
    for node in ast.walk(ast.parse(module.read_text())):
        notes: list[ast.expr | None] = []
        if isinstance(node, ast.arg):
            notes.append(node.annotation)
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            notes.append(node.returns)
        elif isinstance(node, ast.AnnAssign):
            notes.append(node.annotation)
        for a in notes:
            if a is not None and a.end_lineno is not None and a.end_col_offset is not None:
                spans.append(((a.lineno, a.col_offset), (a.end_lineno, a.end_col_offset)))
    return spans


def _in_annotation(module: Path, pos: tuple[int, int], cache: dict[Path, list[tuple[tuple[int, int], tuple[int, int]]]]) -> bool:  # fmt: skip
    """Whether a mutant at ``pos`` edits an annotation. Every sampled module starts with
    ``from __future__ import annotations`` (tests/test_style.py), so its annotations are
    strings never evaluated: such a mutant is equivalent by construction, and is left out
    of the population before the draw instead of being argued one by one."""
    if module not in cache:
        text = module.read_text()
        cache[module] = _annotation_spans(module) if "from __future__ import annotations" in text else []  # fmt: skip
    return any(a <= pos < b for a, b in cache[module])


def _sample(db_path: Path, k: int, seed: int, work: Path) -> tuple[list[str], int]:
    """Mark all but a stratified sample of k work items as skipped; return the kept ids
    and how many items were left out of the population as annotation edits."""
    from cosmic_ray.work_db import WorkDB, use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult

    with use_db(str(db_path), WorkDB.Mode.open) as db:
        items = list(db.work_items)
        by_module: dict[str, list[str]] = defaultdict(list)
        spans: dict[Path, list[tuple[tuple[int, int], tuple[int, int]]]] = {}
        annotations = 0
        for it in items:
            m = it.mutations[0]
            if _in_annotation(work / str(m.module_path), tuple(m.start_pos), spans):
                annotations += 1
                continue
            by_module[str(m.module_path)].append(it.job_id)
        rng = random.Random(seed)
        total = sum(len(v) for v in by_module.values())
        keep: list[str] = []
        for module in sorted(by_module):
            ids = sorted(by_module[module])
            n = max(1, round(k * len(ids) / total))
            keep += rng.sample(ids, min(n, len(ids)))
        kept = set(keep)
        for it in items:
            if it.job_id not in kept:
                db.set_result(it.job_id, WorkResult(worker_outcome=WorkerOutcome.SKIPPED))
        return sorted(kept), annotations


def _results(db_path: Path, kept: set[str]) -> list[dict[str, object]]:
    from cosmic_ray.work_db import WorkDB, use_db

    out = []
    with use_db(str(db_path), WorkDB.Mode.open) as db:
        for item, result in db.completed_work_items:
            if item.job_id not in kept:
                continue
            m = item.mutations[0]
            out.append({
                "job_id": item.job_id,
                "module": str(m.module_path),
                "operator": m.operator_name,
                "occurrence": m.occurrence,
                "line": m.start_pos[0],
                "diff": result.diff or "",
                "verify": str(result.test_outcome.value) if result.test_outcome else str(result.worker_outcome.value),  # fmt: skip
            })  # fmt: skip
    return out


def _equivalents() -> list[dict[str, str]]:
    if not EQUIVALENT.is_file():
        return []
    return json.loads(EQUIVALENT.read_text())["equivalent"]


def _is_equivalent(m: dict[str, object], eq: list[dict[str, str]]) -> str | None:
    diff_lines = [ln[1:].strip() for ln in str(m["diff"]).splitlines() if ln.startswith(("+", "-")) and not ln.startswith(("+++", "---"))]  # fmt: skip
    for e in eq:
        if e["module"] == m["module"] and e["before"].strip() in diff_lines and e["after"].strip() in diff_lines:  # fmt: skip
            return e["why"]
    return None


def table(results: list[dict[str, object]], meta: dict[str, object]) -> str:
    """The Markdown table of verification/README.md."""
    eq = _equivalents()
    rows: dict[str, Counter[str]] = defaultdict(Counter)
    survivors = []
    for m in results:
        mod = Path(str(m["module"])).relative_to("src/dualgrasp").as_posix() if str(m["module"]).startswith("src/") else str(m["module"])  # fmt: skip
        why = _is_equivalent(m, eq)
        c = rows[mod]
        c["run"] += 1
        if why:
            c["equivalent"] += 1
        elif m["verify"] == "removed":
            c["removed"] += 1
        elif m["verify"] == "killed":
            c["verify"] += 1
        elif m.get("suite") == "killed":
            c["suite"] += 1
        else:
            c["survived"] += 1
            survivors.append(m)
    tot: Counter[str] = Counter()
    for c in rows.values():
        tot.update(c)
    mods = meta.get("modules")
    where = "the core" if not mods or set(mods) == set(CORE) else ", ".join(f"`{m.removeprefix('src/dualgrasp/')}`" for m in mods)  # fmt: skip
    lines = [
        f"Sample of {meta['sample']} mutants (seed {meta['seed']}) out of {meta['total']} that "
        f"cosmic-ray {meta['tool']} generates over {where}; {meta['minutes']:.0f} minutes on "
        f"this machine{' (survivors of verify re-run against the checks as committed)' if meta.get('rechecked') else ''}. "
        "Killed by verify: `dualgrasp verify --quick --no-faults` fails; by the suite: verify "
        "passed, the fast test tier fails."
        + (
            f" {meta['annotations_left_out']} mutants that edit only an annotation (never evaluated: `from __future__ import annotations`) were left out before the draw."
            if meta.get("annotations_left_out")
            else ""
        ),  # fmt: skip
        "",
        "| module | mutants run | killed by verify | killed by the suite (only) | equivalent | survived |",  # fmt: skip
        "|---|---:|---:|---:|---:|---:|",
    ]
    for mod in sorted(rows):
        c = rows[mod]
        lines.append(f"| `{mod}` | {c['run']} | {c['verify']} | {c['suite']} | {c['equivalent']} | {c['survived']} |")  # fmt: skip
    lines.append(f"| **all** | **{tot['run']}** | **{tot['verify']}** | **{tot['suite']}** | **{tot['equivalent']}** | **{tot['survived']}** |")  # fmt: skip
    live = tot["run"] - tot["equivalent"] - tot["removed"]
    if tot["removed"]:
        lines += ["", f"{tot['removed']} mutated line(s) deleted since the draw (dead code), left out below."]  # fmt: skip
    if live:
        lines += [
            "",
            f"Of the {live} non-equivalent mutants, verify alone killed "
            f"{tot['verify']} ({100 * tot['verify'] / live:.0f}%), verify and the suite "
            f"{tot['verify'] + tot['suite']} ({100 * (tot['verify'] + tot['suite']) / live:.0f}%).",
        ]
    if survivors:
        lines += ["", "Survivors:", ""]
        for m in survivors:
            change = " / ".join(ln.strip() for ln in str(m["diff"]).splitlines() if ln.startswith(("+", "-")) and not ln.startswith(("+++", "---")))  # fmt: skip
            lines.append(f"- `{m['module']}` line {m['line']} ({m['operator']}): `{change[:160]}`")  # fmt: skip
    return "\n".join(lines) + "\n"


def _removed(module: Path, diff: str) -> bool:
    """Whether a mutant's removed line (its recorded diff) is no longer in the module, nor
    anything like it once whitespace is ignored: its code was deleted since the draw."""
    minus = [ln[1:].strip() for ln in diff.splitlines() if ln.startswith("-") and not ln.startswith("---")]  # fmt: skip
    if len(minus) != 1 or not module.exists():
        return False
    return all(ln.strip() != minus[0] for ln in module.read_text().splitlines())


def _apply_diff(module: Path, diff: str) -> bool:
    """Apply a one-line mutant by its recorded diff: its removed line, found once in the
    module as it is now, becomes its added line. False when that line is not there once
    (the module moved on): the caller then applies cosmic-ray's occurrence, which counts
    from the file's start and so lands elsewhere once code was added above the mutant."""
    minus = [ln[1:] for ln in diff.splitlines() if ln.startswith("-") and not ln.startswith("---")]  # fmt: skip
    plus = [ln[1:] for ln in diff.splitlines() if ln.startswith("+") and not ln.startswith("+++")]  # fmt: skip
    text = module.read_text()
    if len(minus) != 1 or len(plus) != 1 or text.count(minus[0] + "\n") != 1:
        return False
    module.write_text(text.replace(minus[0] + "\n", plus[0] + "\n", 1))
    return True


def _run_killer(work: Path, mutant: dict[str, object], command: str, timeout: float) -> str:
    """Apply one mutant in the copy, run ``command``, restore the file: killed / survived."""
    module = work / str(mutant["module"])
    backup = module.read_bytes()
    try:
        if not _apply_diff(module, str(mutant.get("diff", ""))):
            subprocess.run(
                ["cosmic-ray", "apply", str(mutant["module"]), str(mutant["operator"]), str(mutant["occurrence"])],  # fmt: skip
                cwd=work, check=True, capture_output=True,
            )  # fmt: skip
        try:
            r = subprocess.run(command.format(python=sys.executable).split(), cwd=work, env=_env(work), capture_output=True, timeout=timeout)  # fmt: skip
        except subprocess.TimeoutExpired:
            return "killed"
        return "survived" if r.returncode == 0 else "killed"
    finally:
        module.write_bytes(backup)


def _survivors(
    out: Path, prefix: str, visit: Callable[[Path, dict[str, Any]], None], rechecked: bool = False
) -> int:
    """Call ``visit(work, m)`` on each mutant of ``out``'s results that survived verify (not
    equivalent, not removed), in a fresh copy of the checkout; then rewrite results and table."""
    data = json.loads((out / "results.json").read_text())
    work = Path(tempfile.mkdtemp(prefix=prefix))
    try:
        _copy_tree(work)
        eq = _equivalents()
        for m in data["mutants"]:
            if m["verify"] in ("killed", "removed") or _is_equivalent(m, eq):
                continue
            visit(work, m)
        if rechecked:
            data["meta"]["rechecked"] = True
        (out / "results.json").write_text(json.dumps(data, indent=1))
        (out / "table.md").write_text(table(data["mutants"], data["meta"]))
        print((out / "table.md").read_text())
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 0


def recheck(out: Path, verify: str, timeout: float, suite: bool = True) -> int:
    """The survivors of a run, against the checks as they are now (same mutants: the
    core modules must not have changed, which the diff of each mutant shows)."""

    def visit(work: Path, m: dict[str, Any]) -> None:
        m["verify_before_recheck"] = m["verify"]
        if _removed(work / str(m["module"]), str(m.get("diff", ""))):
            # The mutated code was deleted since the draw (dead code its survival showed):
            # no mutant left to run, and cosmic-ray's occurrence would mutate another line.
            m["verify"] = "removed"
            print(f"  {m['module']}:{m['line']} {m['operator']}: removed since the draw", flush=True)  # fmt: skip
            return
        m["verify"] = _run_killer(work, m, verify, timeout)
        if m["verify"] != "killed" and suite:
            m["suite"] = _run_killer(work, m, SUITE, timeout * 3)
        print(f"  {m['module']}:{m['line']} {m['operator']}: verify {m['verify']}, suite {m.get('suite', '-')}", flush=True)  # fmt: skip

    return _survivors(out, "dualgrasp-recheck-", visit, rechecked=True)


def suite_only(out: Path, timeout: float) -> int:
    """Run the fast tier on the mutants results.json says survived verify (and are not
    equivalent), and record its outcome: the suite column of a run made with --no-suite."""

    def visit(work: Path, m: dict[str, Any]) -> None:
        m["suite"] = _run_killer(work, m, SUITE, timeout * 3)
        print(f"  suite on {m['module']}:{m['line']} {m['operator']}: {m['suite']}", flush=True)  # fmt: skip

    return _survivors(out, "dualgrasp-suite-", visit)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sample", type=int, default=80, help="mutants to run (default 80)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the sample (default 1)")
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds per killer run")
    ap.add_argument("--no-suite", action="store_true", help="do not run the suite on verify's survivors")  # fmt: skip
    ap.add_argument("--table", action="store_true", help="only rewrite table.md from results.json")  # fmt: skip
    ap.add_argument("--keep", action="store_true", help="keep the mutated copy (prints its path)")  # fmt: skip
    ap.add_argument("--out", type=Path, default=None, help="where results.json and table.md go (default verification/mutation)")  # fmt: skip
    ap.add_argument("--recheck", action="store_true", help="run today's verify (then the suite) again on the mutants results.json says survived verify")  # fmt: skip
    ap.add_argument("--suite-only", action="store_true", help="run only the suite, on the mutants results.json says survived verify")  # fmt: skip
    ap.add_argument("--module", action="append", default=None, metavar="PATH", help="mutate only this module of the core (repeatable; default: the whole core)")  # fmt: skip
    ap.add_argument("--package", choices=sorted(PACKAGES), default=None, help="sample this package beyond the core instead (its killer: verify with the random bulk cut off)")  # fmt: skip
    args = ap.parse_args(argv)
    verify = VERIFY_CHECKS if args.package else VERIFY
    out: Path = args.out or OUT
    out.mkdir(parents=True, exist_ok=True)
    if args.table:
        data = json.loads((out / "results.json").read_text())
        (out / "table.md").write_text(table(data["mutants"], data["meta"]))
        print((out / "table.md").read_text())
        return 0
    if args.recheck:
        return recheck(out, verify, args.timeout, suite=not args.no_suite)
    if args.suite_only:
        return suite_only(out, args.timeout)
    if shutil.which("cosmic-ray") is None:
        print("mutation.py: cosmic-ray is not installed (pip install -e '.[mutation]')", file=sys.stderr)  # fmt: skip
        return 2
    import cosmic_ray

    modules = PACKAGES[args.package] if args.package else (tuple(args.module) if args.module else CORE)  # fmt: skip
    unknown = sorted(set(modules) - set(CORE) - {m for ms in PACKAGES.values() for m in ms})
    if unknown:  # refused before the tree is copied
        print(f"mutation.py: not in the core: {', '.join(unknown)}", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    work = Path(tempfile.mkdtemp(prefix="dualgrasp-mutation-"))
    try:
        _copy_tree(work)
        # The killer must pass on the copy as it is: a check that fails unmutated would
        # count every mutant killed (the copy is of the working tree, edits and all).
        clean = subprocess.run(verify.format(python=sys.executable).split(), cwd=work, env=_env(work), capture_output=True, timeout=args.timeout)  # fmt: skip
        if clean.returncode != 0:
            print(f"mutation.py: the killer fails on the unmutated copy (exit {clean.returncode}); fix the checkout first:\n{clean.stdout.decode(errors='replace')[-2000:]}", file=sys.stderr)  # fmt: skip
            return 2
        cfg = _config(work, args.timeout, modules, verify)
        db = work / "session.sqlite"
        subprocess.run(["cosmic-ray", "init", str(cfg), str(db)], cwd=work, check=True, env=_env(work))  # fmt: skip
        kept, annotations = _sample(db, args.sample, args.seed, work)
        from cosmic_ray.work_db import WorkDB, use_db

        with use_db(str(db), WorkDB.Mode.open) as d:
            total = d.num_work_items - annotations
        print(f"{len(kept)} of {total} mutants sampled ({annotations} annotation edits left out); running verify on each", flush=True)  # fmt: skip
        subprocess.run(["cosmic-ray", "exec", str(cfg), str(db)], cwd=work, check=True, env=_env(work))  # fmt: skip
        results = _results(db, set(kept))
        eq = _equivalents()
        for m in results:
            if m["verify"] != "killed" and not args.no_suite and not _is_equivalent(m, eq):
                m["suite"] = _run_killer(work, m, SUITE, args.timeout * 3)
                print(f"  suite on {m['module']}:{m['line']} {m['operator']}: {m['suite']}", flush=True)  # fmt: skip
        meta = {
            "sample": len(kept), "seed": args.seed, "total": total,
            "annotations_left_out": annotations,
            "tool": getattr(cosmic_ray, "__version__", "8"),
            "minutes": (time.perf_counter() - t0) / 60, "verify": verify.format(python="python"),
            "suite": SUITE.format(python="python"), "modules": list(modules),
            "package": args.package or "core",
        }  # fmt: skip
        (out / "results.json").write_text(json.dumps({"meta": meta, "mutants": results}, indent=1))
        (out / "table.md").write_text(table(results, meta))
        print((out / "table.md").read_text())
    finally:
        if args.keep:
            print(f"mutated copy kept in {work}")
        else:
            shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
