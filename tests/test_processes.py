"""The worker's process pools (app/processes.py): a pool's own record of its processes (through the context it
gives the executor, not the executor's private state) is the processes the system shows under the pool's name,
and a pool stopped while its processes are still starting ends them at once."""

from __future__ import annotations

import os
import time

from app.processes import Pool
from tests.helpers.server import alive, pool_processes


def _slow_start() -> None:
    """A pool's start-up that takes far longer than any test: a process still in it has not finished starting."""
    time.sleep(600)


def _named(name: str, n: int) -> list[int]:
    """This process's children called ``name``, once there are ``n`` of them (named as each starts)."""
    deadline = time.monotonic() + 60
    while len(found := pool_processes(os.getpid(), name)) < n and time.monotonic() < deadline:
        time.sleep(0.05)
    return sorted(found)


def test_a_pool_knows_its_processes_as_the_system_shows_them() -> None:
    pool = Pool("stabdb-ptest", lambda: 2, "lost")
    assert pool.pids() == []
    try:
        assert pool.wait_started(60)
        pids = sorted(pool.pids())
        assert len(pids) == 2 and os.getpid() not in pids
        assert _named("stabdb-ptest", 2) == pids  # fails if the executor stops starting them through its context
    finally:
        pool.shutdown()
    assert pool.pids() == []
    assert not any(alive(p) for p in pids)


def test_a_pool_stopped_while_its_processes_start_ends_them_at_once() -> None:
    pool = Pool("stabdb-pslow", lambda: 2, "lost", _slow_start)
    pool.warm()
    try:
        pids = _named("stabdb-pslow", 2)  # named before their start-up, which then sleeps
        assert len(pids) == 2 and sorted(pool.pids()) == pids
        assert not pool.wait_started(0.5)
    finally:
        pool.shutdown()  # returns once they are ended: not after their ten-minute start-up
    assert not any(alive(p) for p in pids)
