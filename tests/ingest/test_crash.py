"""A server killed in the middle of an ingest: its ingest processes end with it and commit nothing, no
transaction or lock of it outlives it, its spool files go (at the latest when the server starts again), and the
same upload sent to the restarted server commits at once. An ingest process killed under a running ingest is a
503 with Retry-After, and the next ingest works. Real servers (`stabdb serve`), SQLite and PostgreSQL."""

from __future__ import annotations

import os
import select
import signal
import socket
import sqlite3
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import httpx
import pytest
from sqlalchemy import Engine, make_url, text

from app.config import REPO_ROOT
from app.db import make_engine
from tests.helpers.api import count_values
from tests.helpers.db import PG_URL, create_pg_database, drop_pg_database
from tests.helpers.server import (
    Server,
    alive,
    cmdline,
    descendants,
    launch,
    pool_processes,
    prepare_store,
    spool_files,
)

ROWS = 200_000  # big enough that the ingest is still running when the test has seen it start and kills
GONE_S = 5.0  # [s] what the processes and transactions of a killed server may take to go
BOUNDARY = "crash-test-boundary"


@dataclass
class Store:
    backend: str
    url: str
    engine: Engine
    keys: list[str]
    spool: Path


@pytest.fixture(params=["sqlite", "postgres"])
def store(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[Store]:
    if request.param == "postgres" and not PG_URL:
        pytest.skip("STABDB_TEST_POSTGRES_URL not set")
    url = create_pg_database("stabdb_crash") if request.param == "postgres" else f"sqlite:///{tmp_path / 'crash.db'}"
    engine = make_engine(url)
    try:
        yield Store(request.param, url, engine, prepare_store(url, ("writer", "admin")), tmp_path / "spool")
    finally:
        engine.dispose()
        if request.param == "postgres":
            drop_pg_database(url)


@pytest.fixture(scope="module")
def big_csv(tmp_path_factory: pytest.TempPathFactory) -> bytes:
    lines = ["configuration,source,coefficient,mach,alpha_deg,beta_deg,value"]
    lines += [f"saccon,seed001-saccon-fluent,Cm_de,{1 + i // 1000 / 1000},{i % 1000 / 10},0,{i % 997 / 1e4}"
              for i in range(ROWS)]
    return ("\n".join(lines) + "\n").encode()


def _multipart(data: bytes) -> tuple[dict[str, str], bytes]:
    head = (f'--{BOUNDARY}\r\nContent-Disposition: form-data; name="file"; filename="crash.csv"\r\n'
            "Content-Type: text/csv\r\n\r\n").encode()
    return {"Content-Type": f"multipart/form-data; boundary={BOUNDARY}"}, head + data + f"\r\n--{BOUNDARY}--\r\n".encode()


def _request(server: Server, path: str, headers: dict[str, str], length: int) -> socket.socket:
    """A raw connection with the request line and headers of a body of ``length`` bytes sent; the test sends the
    body (or part of it) itself."""
    host, port = server.base.removeprefix("http://").split(":")
    sock = socket.create_connection((host, int(port)))
    lines = [f"POST {path} HTTP/1.1", f"Host: {host}:{port}", f"Content-Length: {length}", "Connection: close",
             f"Authorization: Bearer {server.key}", *(f"{k}: {v}" for k, v in headers.items())]
    sock.sendall(("\r\n".join(lines) + "\r\n\r\n").encode())
    return sock


def _reply(sock: socket.socket) -> bytes:
    """Everything the server sends until it closes (b"" for a server that died without answering)."""
    sock.settimeout(60)
    out = b""
    try:
        while more := sock.recv(65536):
            out += more
    except ConnectionResetError:
        pass
    finally:
        sock.close()
    return out


def _sqlite_writable(url: str) -> bool:
    """A write transaction starts at once (no other process holds SQLite's write lock)."""
    con = sqlite3.connect(str(make_url(url).database), timeout=0, isolation_level=None)
    try:
        con.execute("BEGIN IMMEDIATE")
        con.execute("ROLLBACK")
        return True
    except sqlite3.OperationalError:
        return False
    finally:
        con.close()


def _open_transactions(store: Store) -> int:
    """PostgreSQL: transactions open on the store's database by anyone else (the killed server's would be)."""
    with store.engine.connect() as conn:
        return int(conn.execute(text(
            "SELECT count(*) FROM pg_stat_activity WHERE datname = current_database() AND pid <> pg_backend_pid() "
            "AND xact_start IS NOT NULL")).scalar_one())


def _writing(store: Store) -> bool:
    """An ingest transaction has written: PostgreSQL gave it a transaction id, or SQLite's write lock is taken."""
    if store.backend == "sqlite":
        return not _sqlite_writable(store.url)
    with store.engine.connect() as conn:
        return bool(conn.execute(text(
            "SELECT count(*) FROM pg_stat_activity WHERE datname = current_database() AND pid <> pg_backend_pid() "
            "AND backend_xid IS NOT NULL")).scalar_one())


def _poll(condition: Callable[[], bool], timeout: float, sock: socket.socket | None = None) -> bool:
    """Wait until ``condition`` holds (True) or ``timeout`` [s] passes (False); with ``sock``, fail if the server
    answers first (the ingest ended before the test could catch it running)."""
    deadline = time.monotonic() + timeout
    while not condition():
        if sock is not None and select.select([sock], [], [], 0)[0]:
            pytest.fail(f"the ingest answered before it was caught running: {_reply(sock)[:300]!r}")
        if time.monotonic() > deadline:
            return False
        time.sleep(0.01)
    return True


def _batches(store: Store) -> list[Any]:
    with store.engine.connect() as conn:
        return list(conn.execute(text("SELECT id, file_name, status FROM ingest_batch WHERE file_name = 'crash.csv'")))


def _post(server: Server, stream: bool, data: bytes) -> httpx.Response:
    auth = {"Authorization": f"Bearer {server.key}"}
    if stream:
        return httpx.post(f"{server.base}/api/v1/ingest/stream", params={"file_name": "crash.csv"}, content=data,
                          headers={**auth, "Content-Type": "text/csv"}, timeout=60)
    return httpx.post(f"{server.base}/api/v1/ingest", files={"file": ("crash.csv", data, "text/csv")}, headers=auth,
                      timeout=60)


@pytest.mark.parametrize("stream", [False, True], ids=["multipart", "stream"])
def test_a_server_killed_mid_ingest_leaves_nothing_behind(store: Store, big_csv: bytes, stream: bool) -> None:
    before = count_values(store.engine)
    seen: dict[str, Any] = {}
    with launch(store.url, store.spool, store.keys) as (proc, server):
        if stream:  # half the body: the ingest is writing what arrived and waits for the rest
            sock = _request(server, "/api/v1/ingest/stream?file_name=crash.csv", {"Content-Type": "text/csv"},
                            len(big_csv))
            sock.sendall(big_csv[: len(big_csv) // 2])
        else:  # the whole body: the ingest runs once the upload is spooled
            headers, body = _multipart(big_csv)
            sock = _request(server, "/api/v1/ingest", headers, len(body))
            sock.sendall(body)
        assert _poll(lambda: _writing(store), 60, sock), "the ingest never started writing"
        tree = descendants(server.pid)
        old_pid = server.pid
        os.kill(server.pid, signal.SIGKILL)
        proc.wait()
    try:
        seen["reply"] = _reply(sock)
        _poll(lambda: not any(alive(p) for p in tree), GONE_S)
        seen["alive after 5 s"] = [cmdline(p) for p in tree if alive(p)]
        if store.backend == "postgres":
            _poll(lambda: _open_transactions(store) == 0, GONE_S)
            seen["open transactions"] = _open_transactions(store)
        else:
            seen["write lock free"] = _sqlite_writable(store.url)
        seen["values added"] = count_values(store.engine) - before
        seen["batches"] = _batches(store)
        with launch(store.url, store.spool, store.keys) as (_proc, again):
            seen["spool files"] = spool_files(store.spool)
            seen["spool of the killed server"] = [p.name for p in store.spool.iterdir() if str(old_pid) in p.name]
            try:
                retry = _post(again, stream, big_csv)
                seen["retry"] = (retry.status_code, retry.json().get("status"), retry.json().get("inserted"))
            except httpx.TimeoutException:
                seen["retry"] = "no answer in 60 s"
    finally:
        for p in tree:  # what the fix is for; without it, end the orphans here, not leave them running
            if alive(p):
                os.kill(p, signal.SIGKILL)
    expected: dict[str, Any] = {"reply": b"", "alive after 5 s": [], "values added": 0, "batches": [],
                                "spool files": [], "spool of the killed server": [],
                                "retry": (201, "committed", ROWS)}
    expected.update({"open transactions": 0} if store.backend == "postgres" else {"write lock free": True})
    assert seen == expected


@pytest.mark.parametrize("stream", [False, True], ids=["multipart", "stream"])
def test_a_killed_ingest_process_is_a_503_and_the_next_ingest_works(store: Store, big_csv: bytes,
                                                                    stream: bool) -> None:
    before = count_values(store.engine)
    with launch(store.url, store.spool, store.keys, STABDB_INGEST_PROCESSES="1") as (_proc, server):
        if stream:  # half the body now, the rest after the kill
            sock = _request(server, "/api/v1/ingest/stream?file_name=crash.csv", {"Content-Type": "text/csv"},
                            len(big_csv))
            body, rest = big_csv[: len(big_csv) // 2], big_csv[len(big_csv) // 2:]
        else:
            headers, body = _multipart(big_csv)
            sock, rest = _request(server, "/api/v1/ingest", headers, len(body)), b""
        sock.sendall(body)
        assert _poll(lambda: _writing(store), 60, sock), "the ingest never started writing"
        workers = pool_processes(server.pid, "stabdb-ingest")
        assert len(workers) == 1, [cmdline(p) for p in descendants(server.pid)]
        os.kill(workers[0], signal.SIGKILL)
        for i in range(0, len(rest), 64 * 1024):  # the rest, until the server answers (it need not read it all)
            if select.select([sock], [], [], 0)[0]:
                break
            try:
                sock.sendall(rest[i:i + 64 * 1024])
            except (BrokenPipeError, ConnectionResetError):
                break
        reply = _reply(sock)
        head, _, payload = reply.partition(b"\r\n\r\n")
        status_line, *header_lines = head.decode().split("\r\n")
        got = {k.lower(): v.strip() for k, v in (h.split(":", 1) for h in header_lines)}
        assert status_line.split()[1] == "503", reply[:500]
        assert got.get("retry-after", "").isdigit(), got
        err = httpx.Response(503, content=payload).json()["error"]
        assert err["code"] == "unavailable" and "ingest process" in err["message"], err
        assert count_values(store.engine) == before and _batches(store) == []
        retry = _post(server, stream, big_csv)
        assert retry.status_code == 201, retry.text
        assert retry.json()["inserted"] == ROWS
        assert pool_processes(server.pid, "stabdb-ingest") != workers  # a new process did it


_GUARDED = """
import os, sys
from app import processes
from app.ingest import process
from app.ingest.options import IngestOptions
processes._parent = os.getppid() if sys.argv[3] == "alive" else os.getppid() + 1
out = process._run(sys.argv[1], sys.argv[2], "guard.csv", IngestOptions(), "tests")
print(out.status if hasattr(out, "status") else out, flush=True)
"""


@pytest.mark.parametrize("parent", ["alive", "gone"])
def test_an_ingest_process_commits_only_while_its_parent_lives(store: Store, tmp_path: Path, parent: str) -> None:
    """The check right before COMMIT (the one guard left when the parent dies during the ingest's last
    statement): with the parent gone the process ends there, and its transaction with it."""
    csv = tmp_path / "guard.csv"
    csv.write_text("configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"
                   + "".join(f"saccon,seed001-saccon-fluent,Cm_de,2.5,{a},0,0.1\n" for a in range(100)))
    before = count_values(store.engine)
    done = subprocess.run([sys.executable, "-c", _GUARDED, store.url, str(csv), parent], cwd=REPO_ROOT,
                          capture_output=True, text=True, timeout=120)
    added = count_values(store.engine) - before
    with store.engine.connect() as conn:
        batches = conn.execute(text("SELECT count(*) FROM ingest_batch WHERE file_name = 'guard.csv'")).scalar_one()
    if parent == "alive":
        assert (done.returncode, done.stdout.strip(), added, batches) == (0, "committed", 100, 1), done.stderr
    else:
        assert (done.returncode, done.stdout.strip(), added, batches) == (70, "", 0, 0), done.stderr


_WATCHED = """
import os, threading, time
from app import processes
threading.Thread(target=processes._watch_parent, args=(os.getppid(),), daemon=True).start()
print("watching", flush=True)
time.sleep(120)
"""
_MIDDLE = """
import subprocess, sys, time
child = subprocess.Popen([sys.executable, "-c", sys.argv[1]])
print(child.pid, flush=True)
time.sleep(120)
"""


def test_the_parent_watch_ends_an_ingest_process_without_the_death_signal() -> None:
    """The portable guard alone (no PR_SET_PDEATHSIG): a process whose parent is killed ends within GONE_S."""
    middle = subprocess.Popen([sys.executable, "-c", _MIDDLE, _WATCHED], cwd=REPO_ROOT, stdout=subprocess.PIPE,
                              text=True)
    assert middle.stdout is not None
    watched = int(middle.stdout.readline())
    try:
        assert middle.stdout.readline().strip() == "watching"  # the child shares the pipe
        middle.kill()
        middle.wait()
        assert _poll(lambda: not alive(watched), GONE_S), cmdline(watched)
    finally:
        if alive(watched):
            os.kill(watched, signal.SIGKILL)


_BLOCKED = """
import sys
from sqlalchemy import text
from app.ingest import process
with process._engine(sys.argv[1]).connect() as conn:
    conn.execute(text("SELECT 1"))
    print("locking", flush=True)
    conn.execute(text("LOCK TABLE store_version IN EXCLUSIVE MODE"))
"""


def _waiting_on_locks(engine: Engine) -> int:
    with engine.connect() as conn:
        return int(conn.execute(text("SELECT count(*) FROM pg_stat_activity WHERE datname = current_database() "
                                     "AND wait_event_type = 'Lock'")).scalar_one())


def test_a_killed_ingest_process_waiting_on_a_lock_lets_go_of_its_transaction(tmp_path: Path) -> None:
    """PostgreSQL: the backend of a killed ingest process that was waiting on a lock (or busy with one long
    statement) sees within about a second that its client is gone, and ends its transaction, instead of keeping
    it and its locks until the lock is granted."""
    if not PG_URL:
        pytest.skip("STABDB_TEST_POSTGRES_URL not set")
    url = create_pg_database("stabdb_crash")
    engine = make_engine(url)
    try:
        prepare_store(url)
        with engine.connect() as holder, holder.begin():
            holder.execute(text("LOCK TABLE store_version IN ACCESS EXCLUSIVE MODE"))
            child = subprocess.Popen([sys.executable, "-c", _BLOCKED, url], cwd=REPO_ROOT, stdout=subprocess.PIPE,
                                     text=True)
            try:
                assert child.stdout is not None and child.stdout.readline().strip() == "locking"
                assert _poll(lambda: _waiting_on_locks(engine) == 1, 60), "the ingest connection never waited"
            finally:
                child.kill()
                child.wait()
            assert _poll(lambda: _waiting_on_locks(engine) == 0, GONE_S), "its backend still waits on the lock"
    finally:
        engine.dispose()
        drop_pg_database(url)
