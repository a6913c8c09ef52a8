"""The hostile-input harness: run the CLI as an adversary would, under a memory and time limit.

Every case of the hostile suite (``tests/test_hostile_*.py``) goes through :func:`run_hostile`,
which runs ``python -m dualgrasp ARGS`` in a subprocess with an address-space limit
(``RLIMIT_AS``) and a wall-clock timeout, snapshots every file under ``watch`` before and after,
and returns what a test needs to assert the promises of issue 14: exactly one line on stderr,
the exit status, the bound (the run finished inside its limits) and that nothing outside
``allowed`` changed.

Examples
--------
>>> r = run_hostile(["info", "no-such-shape"], watch=None)  # doctest: +SKIP
>>> r.returncode, r.one_line  # doctest: +SKIP
(2, True)
"""

from __future__ import annotations

import hashlib
import os
import resource
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

#: Address-space limit of a hostile run: numpy, scipy and matplotlib map about 1 GiB of
#: virtual memory on import; 2 GiB leaves room for the bounded work and no more.
DEFAULT_MEMORY = 2 << 30
#: Seconds a hostile run may take: every refusal must come before the work starts.
DEFAULT_TIMEOUT = 60.0


def snapshot(root: Path | None) -> dict[str, tuple[int, str]]:
    """Map every path under ``root`` (files, directories, links) to (mode, content digest)."""
    if root is None or not root.exists():
        return {}
    out: dict[str, tuple[int, str]] = {}
    for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
        for name in dirnames + filenames:
            p = Path(dirpath) / name
            rel = str(p.relative_to(root))
            st = p.lstat()
            if p.is_symlink():
                out[rel] = (st.st_mode, "link:" + os.readlink(p))
            elif p.is_file():
                out[rel] = (st.st_mode, hashlib.sha256(p.read_bytes()).hexdigest())
            else:
                out[rel] = (st.st_mode, "dir")
    return out


@dataclass
class HostileResult:
    """What a hostile run did: its status, its streams and the files it changed."""

    returncode: int
    stdout: str
    stderr: str
    timed_out: bool
    changed: list[str] = field(default_factory=list)

    @property
    def stderr_lines(self) -> list[str]:
        return [line for line in self.stderr.splitlines() if line.strip()]

    @property
    def one_line(self) -> bool:
        """Exactly one non-empty line on stderr, and no traceback."""
        return len(self.stderr_lines) == 1 and "Traceback" not in self.stderr

    def assert_refused(self, *fragments: str) -> None:
        """Exit 2, one line on stderr naming each fragment (case-insensitive), nothing changed."""
        assert not self.timed_out, "the run was not bounded: it hit the harness's time limit"
        assert self.returncode == 2, (self.returncode, self.stderr[-2000:])
        assert self.one_line, self.stderr[-2000:]
        for frag in fragments:
            assert frag.lower() in self.stderr.lower(), (frag, self.stderr)
        assert not self.changed, f"files outside --out changed: {self.changed}"


def run_hostile(
    args: Sequence[str | os.PathLike[str]],
    *,
    watch: Path | None,
    allowed: Sequence[Path] = (),
    cwd: Path | None = None,
    memory: int = DEFAULT_MEMORY,
    timeout: float = DEFAULT_TIMEOUT,
    env: dict[str, str] | None = None,
) -> HostileResult:
    """Run ``python -m dualgrasp ARGS`` under ``memory`` bytes of address space and ``timeout`` s.

    ``watch`` is the directory whose files must not change, except those under ``allowed``
    (the run's ``--out``).
    """

    def limit() -> None:  # pragma: no cover - runs in the child
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))

    before = snapshot(watch)
    run_env = {**os.environ, "PYTHONWARNINGS": "default", **(env or {})}
    try:
        proc = subprocess.run(
            [sys.executable, "-m", "dualgrasp", *map(str, args)],
            capture_output=True, text=True, cwd=cwd, timeout=timeout,
            preexec_fn=limit, env=run_env,
        )  # fmt: skip
        result = HostileResult(proc.returncode, proc.stdout, proc.stderr, False)
    except subprocess.TimeoutExpired as exc:
        out = exc.stdout.decode() if isinstance(exc.stdout, bytes) else (exc.stdout or "")
        err = exc.stderr.decode() if isinstance(exc.stderr, bytes) else (exc.stderr or "")
        result = HostileResult(-9, out, err, True)
    after = snapshot(watch)
    allowed_rel = []
    if watch is not None:
        for a in allowed:
            try:
                allowed_rel.append(str(Path(a).resolve().relative_to(watch.resolve())))
            except ValueError:
                continue
    result.changed = sorted(
        k
        for k in set(before) | set(after)
        if before.get(k) != after.get(k)
        and not any(k == a or k.startswith(a + os.sep) for a in allowed_rel)
    )
    return result
