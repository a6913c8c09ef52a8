"""Progress bars on stderr for long runs (the library only reports progress)."""

from __future__ import annotations

import sys
from typing import Any


class ProgressBars:
    """A ``progress(task, done, total)`` callback drawing one tqdm bar per task on stderr.

    Bars appear only when stderr is a terminal or ``force`` is set, and only for tasks of at
    least ``min_total`` items, so short runs and pipelines stay quiet.
    """

    def __init__(self, *, force: bool = False, min_total: int = 2000) -> None:
        self.enabled = force or sys.stderr.isatty()
        self.min_total = min_total
        self._bars: dict[str, Any] = {}

    def __call__(self, task: str, done: int, total: int) -> None:
        if not self.enabled or total < self.min_total:
            return
        bar = self._bars.get(task)
        if bar is None:
            from tqdm import tqdm

            bar = tqdm(
                total=total,
                desc=task,
                unit="pair",
                file=sys.stderr,
                leave=False,
                dynamic_ncols=True,
            )
            self._bars[task] = bar
        bar.update(done - bar.n)
        if done >= total:
            bar.close()

    def close(self) -> None:
        for bar in self._bars.values():
            bar.close()
        self._bars.clear()

    def __enter__(self) -> ProgressBars:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
