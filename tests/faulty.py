"""Run test code under a fault of the catalogue: in a fresh interpreter on a faulty copy of
the package (dualgrasp.verify.faults.run_python), returning what the code printed as JSON."""

from __future__ import annotations

import json
import textwrap
from typing import Any

from dualgrasp.verify import faults


def under(fault: str, code: str, *, interpreted: bool = True, env: dict[str, str] | None = None) -> Any:  # fmt: skip
    """Run ``code`` under ``fault`` (run_python checks that the child imports the faulty copy);
    it must print one JSON document as its last line."""
    done = faults.run_python(fault, textwrap.dedent(code), interpreted=interpreted, env=env)
    assert done.returncode == 0, done.stderr[-3000:]
    return json.loads(done.stdout.strip().splitlines()[-1])
