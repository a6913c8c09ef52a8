"""Connecting to Dask: a scheduler's address checked, a client opened and closed.

The one place the package meets ``dask.distributed``'s clients (the audits of shapes and
of object sets, the robustness corpus, the bench), below every layer that runs tasks.

Examples
--------
>>> check_scheduler("tcp://127.0.0.1:8786")
'tcp://127.0.0.1:8786'
"""

from __future__ import annotations

import contextlib
import logging
import signal
import threading
from collections.abc import Callable, Iterator
from typing import Any

from dualgrasp.config import DASK_CONNECT_TIMEOUT_S, available_cores, cap_workers
from dualgrasp.errors import InputError, token

__all__ = ["check_scheduler", "open_client", "silence_dask"]

log = logging.getLogger(__name__)


def check_scheduler(address: str) -> str:
    """``address`` if it is a Dask scheduler's address (``tcp://HOST:PORT``, ``tls://``,
    ``ws://``, ``wss://``, or ``HOST:PORT``), else :class:`~dualgrasp.errors.InputError`
    naming what is wrong: checked before anything is written, so that a mistyped address is
    one line, not an internal error after the results directory exists.

    Examples
    --------
    >>> check_scheduler("tcp://127.0.0.1:8786")
    'tcp://127.0.0.1:8786'
    >>> check_scheduler("bogus")
    Traceback (most recent call last):
    ...
    dualgrasp.errors.InputError: bogus is not a Dask scheduler address (tcp://HOST:PORT): missing port number in address 'bogus'
    """
    try:
        from distributed.comm import get_address_host_port
    except ImportError:  # pragma: no cover - a dependency
        raise InputError("dask.distributed is not installed: pip install 'dask[distributed]'") from None  # fmt: skip
    try:
        get_address_host_port(address)
    except (ValueError, TypeError) as exc:
        raise InputError(f"{token(address, 80)} is not a Dask scheduler address (tcp://HOST:PORT): {exc}") from None  # fmt: skip
    return address


def open_client(scheduler: str | None = None, workers: int | None = None) -> tuple[Any, Callable[[], None]]:  # fmt: skip
    """A ``dask.distributed.Client`` and the function that closes what was opened.

    Parameters
    ----------
    scheduler : str, optional
        Address of a running scheduler (``tcp://host:8786``); the client connects to it.
    workers : int, optional
        Without ``scheduler``: a ``LocalCluster`` of this many worker processes (default
        one per available CPU), one thread each: the solvers have threads of their own.

    Raises
    ------
    InputError
        dask.distributed is not installed, or the scheduler cannot be reached.
    """
    try:
        from distributed import Client, LocalCluster
    except ImportError:  # pragma: no cover - a dependency
        raise InputError("dask.distributed is not installed: pip install 'dask[distributed]'") from None  # fmt: skip
    if scheduler:
        check_scheduler(scheduler)
        try:
            client = Client(scheduler, timeout=f"{DASK_CONNECT_TIMEOUT_S}s")
        except (OSError, TimeoutError) as exc:
            raise InputError(f"cannot connect to the Dask scheduler at {scheduler}: {exc}") from None  # fmt: skip
        return client, client.close
    n = available_cores() if workers is None else int(workers)
    if n < 1:
        raise InputError(f"workers must be >= 1, got {workers!r}")
    if n > cap_workers(n):  # more processes than cores only cost memory and start-up
        log.warning("workers=%d is more than the %d cores this process may run on; using %d", n, available_cores(), cap_workers(n))  # fmt: skip
        n = cap_workers(n)
    with _sigint_ignored():  # inherited by the worker processes: Ctrl-C stops the client only
        cluster = LocalCluster(
            n_workers=n,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            # the scheduler's HTTP server (health, metrics) even without a dashboard: on a
            # free port, not 8787 (another cluster's, which warned and leaked a socket)
            scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
            silence_logs=logging.CRITICAL,  # worker-side logs: what matters is in the records
        )
        client = Client(cluster)

    def close() -> None:
        client.close()
        cluster.close()

    return client, close


@contextlib.contextmanager
def _sigint_ignored() -> Iterator[None]:
    """Ignore SIGINT while the body starts processes (they inherit it, and Python keeps an
    ignored SIGINT ignored): Ctrl-C in a terminal reaches every process of the group, and
    workers that died of it would print their tracebacks; the client's process alone
    handles it and closes the cluster."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def silence_dask() -> None:
    """Nothing more from distributed's loggers: the audit is stopping (Ctrl-C, SIGTERM, an
    error) and closing the cluster logs every worker's end, with tracebacks."""
    for name in ("distributed", "dask", "tornado", "asyncio"):
        logging.getLogger(name).setLevel(logging.CRITICAL + 1)
