"""The bench's start-up section: whole-process seconds and peak memory of small commands."""

from __future__ import annotations

import math
import os
import tempfile
import time
from typing import Any

__all__ = ["STARTUP_COMMANDS", "startup_times"]

#: The commands timed by section ``startup`` (arguments of ``python -m dualgrasp``).
STARTUP_COMMANDS: dict[str, tuple[str, ...]] = {
    "help": ("--help",),
    "gsi": ("gsi", "paper-quadrangle", "--angle", "30"),
}


#: Run in the child before the command: its own peak resident memory (VmHWM of its address
#: space, not the parent's pages a fork copies into ru_maxrss) on stderr at exit (Linux).
_PEAK_PROBE = """
import atexit, sys
def _peak():
    try:
        with open("/proc/self/status") as f:
            kb = next(int(line.split()[1]) for line in f if line.startswith("VmHWM:"))
    except (OSError, StopIteration, ValueError):
        return
    sys.stderr.write(f"\\nDUALGRASP-PEAK-KB {kb}\\n")
atexit.register(_peak)
"""


def _startup_measured(startup: dict[str, Any]) -> dict[str, float]:
    """The values :data:`STARTUP_GOALS` judges, from :func:`startup_times`' dict (empty when
    the section was skipped)."""
    if not startup:
        return {}
    seconds, peak = startup["seconds"], startup["peak_mb"]
    return {
        "help_s": seconds["help"],
        "gsi_warm_s": seconds["gsi_warm"],
        "gsi_cold_s": seconds["gsi_cold"],
        "gsi_peak_mb": max(peak["gsi_warm"], peak["gsi_cold"]),
    }


def _one_process(args: list[str] | None, env: dict[str, str]) -> tuple[float, float]:
    """Wall seconds and peak resident MB of ``python -m dualgrasp ARGS`` (``python -c pass``
    when ``args`` is None), in a fresh process, to its end."""
    import subprocess
    import sys

    if args is None:
        code = _PEAK_PROBE
    else:
        code = _PEAK_PROBE + f"import runpy\nsys.argv = ['dualgrasp', *{args!r}]\nrunpy.run_module('dualgrasp', run_name='__main__', alter_sys=True)\n"  # fmt: skip
    t = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", code], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)  # fmt: skip
    seconds = time.perf_counter() - t
    err = done.stderr.decode(errors="replace")
    if done.returncode != 0:
        raise RuntimeError(f"bench: {' '.join(args or ['-c pass'])} exited {done.returncode}: {err[-300:]}")  # fmt: skip
    found = [line.split()[1] for line in err.splitlines() if line.startswith("DUALGRASP-PEAK-KB ")]
    return seconds, (int(found[-1]) / 1024.0 if found else math.nan)


def startup_times(repeats: int = 5) -> dict[str, Any]:
    """Whole-process seconds and peak MB of the small commands (issue 25), fresh each time.

    Each command of :data:`STARTUP_COMMANDS` runs ``repeats`` times as
    ``python -m dualgrasp ...`` in a fresh interpreter: ``warm`` with the kernel cache as it
    is, and ``gsi`` also ``cold``, with an empty kernel cache of its own (``NUMBA_CACHE_DIR``),
    as on the first run after ``pip install``. ``python -c pass`` gives the interpreter's own
    start on this machine, in the same run. The peak memory is the child's own high-water
    mark (``VmHWM``, Linux; NaN elsewhere): ``ru_maxrss`` of a forked child starts at the
    parent's size.

    Returns
    -------
    dict
        ``seconds`` (best) and ``median_seconds`` per ``interpreter``, ``help``, ``gsi_warm``,
        ``gsi_cold``; ``peak_mb`` per the same (NaN where the child could not say);
        ``commands``; ``repeats``.
    """
    import statistics

    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_DISABLE_JIT", "DUALGRASP_JIT")}
    runs: dict[str, list[tuple[float, float]]] = {}
    with tempfile.TemporaryDirectory(prefix="dualgrasp-startup-") as tmp:
        for r in range(repeats):
            runs.setdefault("interpreter", []).append(_one_process(None, env))
            runs.setdefault("help", []).append(_one_process(list(STARTUP_COMMANDS["help"]), env))
            gsi = list(STARTUP_COMMANDS["gsi"])
            runs.setdefault("gsi_warm", []).append(_one_process(gsi, env))
            cold = dict(env, NUMBA_CACHE_DIR=os.path.join(tmp, f"cold-{r}"))
            runs.setdefault("gsi_cold", []).append(_one_process(gsi, cold))
    seconds = {k: min(t for t, _ in v) for k, v in runs.items()}
    peak = {k: max((m for _, m in v if m == m), default=math.nan) for k, v in runs.items()}
    return {
        "seconds": seconds,
        "median_seconds": {k: statistics.median(t for t, _ in v) for k, v in runs.items()},
        "peak_mb": peak,
        "commands": {k: " ".join(v) for k, v in STARTUP_COMMANDS.items()},
        "repeats": repeats,
    }
