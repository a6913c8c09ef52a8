"""The comparison's corpus and how its tasks are run (in process, or on Dask like ``audit``).

A corpus item is what ``dualgrasp audit`` takes (a shape file, a directory or glob of them,
a built-in name: :func:`dualgrasp.audit.inputs.discover_inputs`), or a random family of the
verification campaign: ``random:COUNT[:SEED]`` (the families of
:data:`dualgrasp.geometry.families.FAMILIES` in turn) or ``random:FAMILY:COUNT[:SEED]``.

Examples
--------
>>> [s.name for s in corpus_shapes(["square", "random:ellipse:2:1"])]
['square', 'ellipse-000', 'ellipse-001']
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from dualgrasp._cluster import open_client
from dualgrasp.config import COMPARE_MAX_RANDOM
from dualgrasp.errors import InputError
from dualgrasp.geometry.shapes import Shape
from dualgrasp.robustness.comparison import TaskResult, evaluate_task

__all__ = ["corpus_shapes", "run_tasks"]

log = logging.getLogger(__name__)


def _random_spec(text: str) -> list[Shape]:
    from dualgrasp.geometry.families import FAMILIES, random_shape

    parts = text.split(":")[1:]
    fams: Sequence[str] = FAMILIES
    if parts and not parts[0].isdigit():
        fams = [parts.pop(0)]
        if fams[0] not in FAMILIES:
            raise InputError(f"{text!r}: unknown family {fams[0]!r} (known: {', '.join(FAMILIES)})")  # fmt: skip
    try:
        count = int(parts[0])
        seed = int(parts[1]) if len(parts) > 1 else 0
    except (IndexError, ValueError):
        raise InputError(f"{text!r}: expected random:[FAMILY:]COUNT[:SEED] with integers") from None  # fmt: skip
    if count < 1 or len(parts) > 2:
        raise InputError(f"{text!r}: expected random:[FAMILY:]COUNT[:SEED], COUNT >= 1")
    if count > COMPARE_MAX_RANDOM:  # checked before any shape is made
        raise InputError(f"{text!r}: at most {COMPARE_MAX_RANDOM:,} random shapes per item, got {count:,}")  # fmt: skip
    if seed < 0:
        raise InputError(f"{text!r}: the seed must be an integer >= 0, got {seed}")
    rng = np.random.default_rng(seed)
    out = []
    for k in range(count):
        fam = fams[k % len(fams)]
        out.append(random_shape(rng, fam, name=f"{fam}-{k:03d}"))
    return out


def corpus_shapes(specs: Sequence[str]) -> list[Shape]:
    """The shapes of corpus items, in order (see the module's docstring).

    Raises
    ------
    InputError, ShapeError
        An item that is none of these, or a file the loaders refuse.
    """
    from dualgrasp.audit.inputs import discover_inputs, load_input_file
    from dualgrasp.geometry.shapes import builtin

    shapes: list[Shape] = []
    plain: list[str] = []

    def flush() -> None:
        if not plain:
            return
        for inp in discover_inputs(plain):
            if inp.kind == "builtin":
                shapes.append(builtin(inp.name))
            elif inp.read_error:
                raise InputError(f"{inp.spec}: {inp.read_error}")
            else:
                shapes.append(load_input_file(inp.to_dict()))
        plain.clear()

    for text in specs:
        if str(text).startswith("random:"):
            flush()
            shapes.extend(_random_spec(str(text)))
        else:
            plain.append(str(text))
    flush()
    if not shapes:
        raise InputError("the corpus is empty")
    return shapes


def _one(shape: Shape, deg: float, options: dict[str, Any]) -> dict[str, Any]:
    return evaluate_task(shape, deg, **options).to_dict()


def run_tasks(
    shapes: Sequence[Shape],
    angles: Sequence[float],
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[int, int], None] | None = None,
    **options: Any,
) -> list[TaskResult]:
    """Evaluate every (shape, angle): in this process, or on Dask when ``workers`` or
    ``scheduler`` is given (:func:`dualgrasp._cluster.open_client`: a LocalCluster of
    ``workers`` processes, or a running scheduler). Results are in (shape, angle) order."""
    tasks = [(s, float(a)) for s in shapes for a in angles]
    total = len(tasks)
    if workers is None and scheduler is None:
        out = []
        for k, (s, a) in enumerate(tasks):
            out.append(evaluate_task(s, a, **options))
            if progress is not None:
                progress(k + 1, total)
        return out
    from distributed import as_completed

    client, close = open_client(scheduler, workers)
    try:
        futures = [client.submit(_one, s, a, options, pure=False) for s, a in tasks]
        index = {f.key: k for k, f in enumerate(futures)}
        results: list[dict[str, Any] | None] = [None] * total
        for done, fut in enumerate(as_completed(futures), start=1):
            results[index[fut.key]] = fut.result()
            if progress is not None:
                progress(done, total)
    finally:
        close()
    return [TaskResult.from_dict(r) for r in results if r is not None]
