"""Helpers shared by the benchmarks: a seeded scratch database, a uvicorn server, timing and percentiles."""

from __future__ import annotations

import itertools
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import httpx
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.helpers.api import wait_ready  # noqa: E402


def cli(url: str, *args: str) -> None:
    env = {**os.environ, "STABDB_DATABASE_URL": url}
    subprocess.run([sys.executable, "-m", "app.cli_entry", *args], env=env, check=True, capture_output=True, cwd=ROOT)


@contextmanager
def scratch_postgres(server_url: str) -> Iterator[str]:
    """A new, empty database on the PostgreSQL server at ``server_url``; its URL, dropped on leaving."""
    import uuid

    from sqlalchemy import create_engine, text

    name = f"stabdb_bench_{uuid.uuid4().hex[:8]}"
    admin = create_engine(server_url, isolation_level="AUTOCOMMIT")
    with admin.connect() as conn:
        conn.execute(text(f'CREATE DATABASE "{name}"'))
    try:
        yield server_url.rsplit("/", 1)[0] + "/" + name
    finally:
        with admin.connect() as conn:
            conn.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
        admin.dispose()


def seeded_sqlite(prefix: str) -> str:
    """A new SQLite file, migrated and seeded; also made the in-process database (STABDB_DATABASE_URL)."""
    work = Path(tempfile.mkdtemp(prefix=prefix))
    url = f"sqlite:///{work / 'bench.sqlite3'}"
    cli(url, "db", "upgrade")
    cli(url, "seed")
    os.environ["STABDB_DATABASE_URL"] = url
    return url


@contextmanager
def server(url: str, port: int) -> Iterator[httpx.Client]:
    """uvicorn serving the app on 127.0.0.1:port against ``url``; yields a client once /healthz answers."""
    env = {**os.environ, "STABDB_DATABASE_URL": url}
    proc = subprocess.Popen([sys.executable, "-m", "uvicorn", "app.main:create_app", "--factory", "--port", str(port),
                             "--log-level", "warning"], env=env, cwd=ROOT)
    try:
        wait_ready(f"http://127.0.0.1:{port}", "/healthz")
        with httpx.Client(base_url=f"http://127.0.0.1:{port}", timeout=60) as client:
            yield client
    finally:
        proc.terminate()
        proc.wait(10)


def new_conditions(stored: dict[str, Any]) -> Iterator[dict[str, Any]]:
    """The ``stored`` model request at a new α on every call (moved by 1e-6 deg each time), so the stored lookup
    is never answered from the result cache; timing one repeated request would time a cache hit."""
    alpha0 = float(stored["motion"]["alpha_deg"])
    for i in itertools.count(1):
        yield {"stored": {**stored, "motion": {**stored["motion"], "alpha_deg": alpha0 + i * 1e-6}}}


def timeit(fn: Callable[[], object], n: int, warmup: int = 10) -> list[float]:
    """Wall times of ``n`` calls [ms] after ``warmup`` calls."""
    for _ in range(warmup):
        fn()
    out = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        out.append((time.perf_counter() - t0) * 1e3)
    return out


def pct(xs: list[float], q: float) -> float:
    return float(np.percentile(np.asarray(xs), q))


class RawHttp:
    """A minimal keep-alive HTTP/1.1 client for latency figures.

    httpx spends about a millisecond of CPU per request on this machine, more than some of the endpoints it
    times; this client sends prebuilt bytes and reads Content-Length bodies, so the figure is the server's."""

    def __init__(self, port: int, host: str = "127.0.0.1") -> None:
        self.host = host
        self.sock = socket.create_connection((host, port))
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buf = b""

    def _recv(self) -> None:
        chunk = self.sock.recv(65536)
        if not chunk:
            raise ConnectionError("server closed the connection")
        self.buf += chunk

    def _read_until(self, marker: bytes) -> bytes:
        while marker not in self.buf:
            self._recv()
        head, _, self.buf = self.buf.partition(marker)
        return head

    def request(self, method: str, path: str, body: bytes = b"", accept: str | None = None) -> tuple[int, bytes]:
        head = f"{method} {path} HTTP/1.1\r\nHost: {self.host}\r\n"
        if accept:
            head += f"Accept: {accept}\r\n"
        if body:
            head += f"Content-Type: application/json\r\nContent-Length: {len(body)}\r\n"
        self.sock.sendall(head.encode() + b"\r\n" + body)
        lines = self._read_until(b"\r\n\r\n").decode("latin-1").split("\r\n")
        status = int(lines[0].split(" ", 2)[1])
        length = next((int(ln.split(":", 1)[1]) for ln in lines if ln.lower().startswith("content-length:")), 0)
        while len(self.buf) < length:
            self._recv()
        data, self.buf = self.buf[:length], self.buf[length:]
        return status, data

    def post_json(self, path: str, payload: object, accept: str | None = None) -> tuple[int, bytes]:
        return self.request("POST", path, json.dumps(payload).encode(), accept)

    def close(self) -> None:
        self.sock.close()

