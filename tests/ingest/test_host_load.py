"""app.ingest.pacing: what the pacer sees of the host (/proc/stat less the ingest's own processes) and what it
decides from it. A child process spinning on a core is the "other work"; the figures are CPU time the kernel
counted, compared between two views of the same span, not wall-clock targets."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import pytest
from sqlalchemy import Engine, text

from app.ingest.pacing import WINDOW_S, HostLoad, Pacer, pacer, serves

pytestmark = pytest.mark.skipif(not os.path.exists("/proc/stat"), reason="reads Linux's /proc")
SPIN = "import time\nt = time.monotonic()\nwhile time.monotonic() - t < 30: pass\n"


@contextmanager
def spinning() -> Iterator[int]:
    """A child process that keeps one core busy until it is stopped: its pid."""
    child = subprocess.Popen([sys.executable, "-c", SPIN])
    try:
        time.sleep(0.1)  # started and spinning
        yield child.pid
    finally:
        child.kill()
        child.wait()


def test_the_work_of_the_ingests_own_processes_is_not_counted_as_the_hosts() -> None:
    with spinning() as pid:
        everyone, without_child = HostLoad(()), HostLoad((pid,))
        time.sleep(3 * WINDOW_S)
        a, b = everyone.update(), without_child.update()
    assert a is not None and b is not None
    # the child spun through the span: it held most of a core, and only the view that counts it sees that core
    assert a - b > 0.3, (a, b)
    assert b >= 0.0


def test_the_figure_is_unknown_until_a_span_is_complete() -> None:
    load = HostLoad(())
    assert load.update() is None  # no span of WINDOW_S yet
    time.sleep(WINDOW_S * 1.2)
    assert load.update() is not None


def test_a_pacer_pauses_while_other_work_keeps_the_cores_busy_and_not_otherwise() -> None:
    with spinning():
        busy = Pacer(duty=0.5, busy_cores=0.3, load=HostLoad((os.getpid(),)))
        time.sleep(2 * WINDOW_S)
        busy.after_batch(0.001)
    assert busy.pauses == 1 and busy.paused_s == pytest.approx(0.001)  # (1/0.5 − 1) × the write
    idle = Pacer(duty=0.5, busy_cores=1e6, load=HostLoad((os.getpid(),)))  # more cores than any host has
    time.sleep(2 * WINDOW_S)
    idle.after_batch(0.001)
    assert idle.pauses == 0


def test_a_pacer_that_cannot_see_the_host_yet_paces() -> None:
    p = Pacer(duty=0.25, busy_cores=1e6, load=HostLoad(()))
    p.after_batch(0.002)  # the first span has not ended: unknown counts as busy
    assert p.pauses == 1 and p.paused_s == pytest.approx(0.006)
    unpaced = Pacer(duty=1.0, busy_cores=0.0, load=None)
    unpaced.after_batch(0.5)
    assert unpaced.pauses == 0


def test_an_ingest_counts_its_own_postgresql_backend_as_its_own(engine: Engine) -> None:
    with engine.connect() as conn:
        p = pacer(conn, duty=0.5, busy_cores=0.5)
        assert p.load is not None and p.load.pids[0] == os.getpid()
        if engine.dialect.name == "postgresql":  # the server of the tests runs on this host
            assert len(p.load.pids) == 2
            backend = int(conn.exec_driver_sql("SELECT pg_backend_pid()").scalar_one())
            assert p.load.pids[1] == backend
        else:  # SQLite writes in this process
            assert p.load.pids == (os.getpid(),)
        assert pacer(conn, duty=1.0, busy_cores=0.5).load is None  # unpaced: nothing watched
        assert pacer(conn, duty=0.5, busy_cores=0.0).load is None  # paced always: nothing to watch


def test_only_the_backend_of_this_very_connection_is_taken_for_renicing(seeded: Engine) -> None:
    """STABDB_INGEST_NICE_BACKEND renices the process pg_backend_pid() names only when it is the one at the other
    end of the ingest's own connection: a pid from a server elsewhere names some other process here."""
    if seeded.dialect.name != "postgresql":
        pytest.skip("a PostgreSQL backend")
    with seeded.connect() as a, seeded.connect() as b:
        pid_a, pid_b = (c.execute(text("SELECT pg_backend_pid()")).scalar_one() for c in (a, b))
        dbapi: Any = a.connection.dbapi_connection
        fd = dbapi.pgconn.socket
        assert serves(pid_a, fd)
        if not dbapi.info.host.startswith("/"):  # over a Unix socket any backend of its postmaster passes
            assert not serves(pid_b, fd)
        assert not serves(os.getpid(), fd)
