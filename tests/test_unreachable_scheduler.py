"""An unreachable scheduler is refused before anything is written (stop 46's CLI audit: the
audit of shapes left its results directory and index behind)."""

from __future__ import annotations

import socket

import pytest

import dualgrasp._cluster as cluster
from dualgrasp.audit.run import run_audit
from dualgrasp.errors import InputError
from dualgrasp.mesh.audit import AuditSpec
from dualgrasp.mesh.audit import run_audit as run_mesh_audit


@pytest.fixture
def nobody(monkeypatch):
    """The address of a port nothing listens on, and a short wait for it."""
    monkeypatch.setattr(cluster, "DASK_CONNECT_TIMEOUT_S", 1.0)
    with socket.socket() as s:  # a free port, closed again: connecting is refused
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    return f"tcp://127.0.0.1:{port}"


def test_an_audit_of_shapes_on_an_unreachable_scheduler_writes_nothing(tmp_path, nobody):
    out = tmp_path / "results"
    with pytest.raises(InputError, match=f"cannot connect to the Dask scheduler at {nobody}"):
        run_audit(["square"], [20.0], out, samples=40, scheduler=nobody)
    assert not out.exists()


def test_an_audit_of_objects_on_an_unreachable_scheduler_writes_nothing(tmp_path, nobody):
    out = tmp_path / "results"
    spec = AuditSpec(objects=("box",), half_angles=(16.7,), grasps=10, seed=0)
    with pytest.raises(InputError, match=f"cannot connect to the Dask scheduler at {nobody}"):
        run_mesh_audit(spec, out, scheduler=nobody)
    assert not out.exists()


def test_a_finished_audit_needs_no_scheduler_to_be_read_again(tmp_path, nobody):
    # every record is there: nothing to run, so the unreachable address is never dialled
    out = tmp_path / "results"
    spec = AuditSpec(objects=("box",), half_angles=(16.7,), grasps=10, seed=0)
    assert run_mesh_audit(spec, out, scheduler="sync").done == 1
    again = run_mesh_audit(spec, out, scheduler=nobody)
    assert (again.done, again.skipped, again.failed) == (1, 1, 0)
