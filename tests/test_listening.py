"""`stabdb serve --workers 2`: new connections are spread over the workers whatever each is doing as they arrive
(app/listening.py), so a worker that is busy for a moment (receiving an upload) does not leave every client that
connected meanwhile to the other for as long as they keep their connections."""

from __future__ import annotations

import os
import select
import signal
import socket
import subprocess
import time
from pathlib import Path

import httpx
import pytest

from app import listening
from app.config import REPO_ROOT
from tests.helpers.server import CLI, connection_owners, serve, server_environ, web_workers

pytestmark = pytest.mark.skipif(not listening.available(),
                                reason="SO_REUSEPORT spreads connections on Linux only (and /proc tells their owner)")
CLIENTS = 32
REQUEST = b"GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"


def _answered(conns: list[socket.socket], pending: set[int], wait: float) -> None:
    """Read the answers that arrive within ``wait`` [s] of each other (each is one short response)."""
    while pending:
        ready, _, _ = select.select([conns[i] for i in pending], [], [], wait)
        if not ready:
            return
        for sock in ready:
            assert sock.recv(65536).startswith(b"HTTP/1.1 200"), "a /healthz answer that is not a 200"
            pending.discard(conns.index(sock))


def _both_started(log: Path) -> None:
    """Until both workers have started (a worker still starting listens on nothing yet)."""
    deadline = time.monotonic() + 120
    while log.read_text().count("Application startup complete") < 2:
        assert time.monotonic() < deadline, log.read_text()[-2000:]
        time.sleep(0.1)


def test_connections_made_while_a_worker_is_busy_still_reach_it(tmp_path: Path) -> None:
    """One worker stopped (SIGSTOP: the stand-in for an event loop busy with an upload's body, made
    deterministic) while 32 clients connect and send a request: with the one socket both workers shared, the
    other worker accepted all 32 and the stopped one got none for as long as the clients stayed; with a socket
    per worker (SO_REUSEPORT) the kernel queues about half for the stopped worker, which answers them once it
    runs again. Every request is answered either way. The stop is kept under uvicorn's worker health check
    (5 s), which would otherwise replace the stopped worker."""
    log = tmp_path / "serve.log"
    with serve("sqlite", tmp_path, workers=2, log=log) as s:
        port = int(s.base.rsplit(":", 1)[1])
        _both_started(log)
        workers = web_workers(s.pid)
        assert len(workers) == 2, workers
        stopped = workers[0]
        conns: list[socket.socket] = []
        os.kill(stopped, signal.SIGSTOP)
        try:
            for _ in range(CLIENTS):
                conn = socket.create_connection(("127.0.0.1", port), timeout=30)  # the kernel completes it
                conn.sendall(REQUEST)
                conns.append(conn)
            pending = set(range(CLIENTS))
            deadline = time.monotonic() + 3.0
            while pending and time.monotonic() < deadline:  # the running worker answers what it accepted
                before = len(pending)
                _answered(conns, pending, 0.5)
                if len(pending) == before:
                    break
        finally:
            os.kill(stopped, signal.SIGCONT)
        try:
            _answered(conns, pending, 30.0)
            assert not pending, f"{len(pending)} of {CLIENTS} requests unanswered"
            owners = connection_owners(s.pid, port, [c.getsockname()[1] for c in conns])
            assert len(owners) == CLIENTS, owners
            per_worker = {w: list(owners.values()).count(w) for w in workers}
            # the kernel's hash puts each connection on either socket with even odds: fewer than 4 of 32 on one
            # is a chance of 3 in a million
            assert min(per_worker.values()) >= 4, f"connections per worker (the first was stopped): {per_worker}"
        finally:
            for conn in conns:
                conn.close()


def test_a_second_server_on_a_served_port_is_refused(tmp_path: Path) -> None:
    """The workers' sockets share their port (SO_REUSEPORT), but another server started on it is refused, as
    with the one shared socket: it would otherwise take a share of the first one's connections."""
    with serve("sqlite", tmp_path, workers=2) as s:
        port = int(s.base.rsplit(":", 1)[1])
        second = subprocess.run([*CLI, "serve", "--host", "127.0.0.1", "--port", str(port), "--workers", "2"],
                                env={**server_environ(), "STABDB_DATABASE_URL": s.url}, cwd=REPO_ROOT,
                                capture_output=True, text=True, timeout=300)
        assert second.returncode != 0
        assert "address already in use" in second.stderr.lower(), second.stderr[-2000:]
        with socket.socket() as plain, pytest.raises(OSError):
            plain.bind(("127.0.0.1", port))
        assert httpx.get(f"{s.base}/healthz").status_code == 200
