"""The bench's audit section: shapes per second of an audit on 1 and 2 Dask workers."""

from __future__ import annotations

import json
import logging
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

log = logging.getLogger("dualgrasp.bench")


def _bench_shapes(folder: Path, count: int) -> list[str]:
    """``count`` shape files: built-in shapes' outlines and seeded random polygons."""
    rng = np.random.default_rng(7)
    names = []
    for k in range(count):
        m = int(rng.integers(5, 12))
        ang = np.sort(rng.uniform(0, 2 * np.pi, m))
        rad = rng.uniform(0.6, 1.4, m) if k % 2 else np.full(m, 1.0)  # convex and not
        pts = np.stack([rad * np.cos(ang), rad * np.sin(ang)], 1)
        path = folder / f"shape{k:03d}.json"
        path.write_text(json.dumps({"name": path.stem, "kind": "polygon", "vertices": pts.tolist()}))  # fmt: skip
        names.append(str(path))
    return names


def _audit_rates(
    cfg: dict[str, Any], step: Callable[[str], None]
) -> tuple[dict[str, float], dict[str, float]]:
    """Audit shapes/s and cluster start-up seconds with 1 and 2 workers, by worker count."""
    audit_rate: dict[str, float] = {}
    starts: dict[str, float] = {}
    with tempfile.TemporaryDirectory(prefix="dualgrasp-bench-") as tmp:
        folder = Path(tmp) / "shapes"
        folder.mkdir()
        files = _bench_shapes(folder, cfg["audit_shapes"])
        for workers in (1, 2):
            step(f"audit {workers} worker{'s' if workers > 1 else ''}")
            audit_rate[str(workers)], starts[str(workers)] = _audit_rate(files, Path(tmp) / f"out{workers}", workers, cfg)  # fmt: skip
    return audit_rate, starts


def _warm() -> None:
    import dualgrasp.audit.run  # imports numpy, scipy, clarabel on the worker
    import dualgrasp.closure.clarabel_backend  # noqa: F401


def _audit_rate(files: list[str], out: Path, workers: int, cfg: dict[str, Any]) -> tuple[float, float]:  # fmt: skip
    from dualgrasp.audit.run import open_client, run_audit

    t0 = time.perf_counter()
    client, close = open_client(workers=workers)
    try:
        client.wait_for_workers(workers)
        client.run(_warm)
        start = time.perf_counter() - t0
        t1 = time.perf_counter()
        res = run_audit(
            files, [cfg["half_angle_deg"]], out, samples=cfg["audit_samples"],
            methods=cfg["audit_methods"], client=client,
        )  # fmt: skip
        sec = time.perf_counter() - t1
    finally:
        close()
    if not res.complete or res.summary["errors"]:
        log.warning("bench audit with %d workers: %s", workers, res.summary)
    return res.ran / sec, start
