"""A real StabDB server process for tests: a migrated, seeded store on SQLite or PostgreSQL, `stabdb serve` on a
free loopback port with the environment the test asks for, a writer key, and the process tree's memory."""

from __future__ import annotations

import os
import select
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import urlparse

import pytest
from alembic import command

from app.config import REPO_ROOT
from app.db import get_engine, make_engine, session_factory, set_engine
from tests.helpers.api import wait_ready
from tests.helpers.db import PG_URL, alembic_config, create_pg_database, drop_pg_database, load_seed_data

CLI = [sys.executable, "-m", "app.cli_entry"]
# Settings for the in-process app of the test process only (tests/conftest.py): its analyses are computed on the
# request's thread, so a test's changed settings apply to them. A server process the tests start gets its defaults.
IN_PROCESS_ONLY = {"STABDB_ANALYSIS_PROCESSES": "0"}


def server_environ() -> dict[str, str]:
    """The test process's environment for a server process: without the in-process-only settings."""
    return {k: v for k, v in os.environ.items() if k not in IN_PROCESS_ONLY}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def children(pid: int) -> list[int]:
    out = []
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                if int((p / "stat").read_text().split(") ", 1)[1].split()[1]) == pid:
                    out.append(int(p.name))
            except (OSError, IndexError, ValueError):
                continue
    return out


def tree_rss(pid: int) -> int:
    """Resident memory [bytes] of a process and all its descendants."""
    total, todo = 0, [pid]
    while todo:
        p = todo.pop()
        try:
            for line in Path(f"/proc/{p}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    total += int(line.split()[1]) * 1024
        except OSError:
            continue
        todo.extend(children(p))
    return total


def prepare_store(url: str, roles: Sequence[str] = (), seed: bool = True) -> list[str]:
    """Migrate and seed the store at ``url`` and create one key per role (returned in order), here in the test
    process: what `stabdb db upgrade`, `stabdb seed` and `stabdb keys create` do (tests/test_cli.py runs those
    commands themselves), without an interpreter start-up for each. The app's engine is left as it was.
    ``seed=False``: migrated only, for a test that writes the little data it needs."""
    from app.auth.service import create_key

    command.upgrade(alembic_config(url), "head")
    previous, engine = get_engine(), make_engine(url)
    set_engine(engine)
    try:
        if seed:
            load_seed_data()
        with session_factory()() as db:
            return [create_key(db, role, "tests")[1] for role in roles]
    finally:
        set_engine(previous)
        engine.dispose()


@dataclass
class Server:
    base: str
    pid: int
    key: str  # a writer key
    admin: str  # an admin key
    spool: Path
    url: str = ""  # the store's database URL, for tests that check what was written

    @contextmanager
    def peak_rss(self) -> Iterator[list[int]]:
        """Sample the tree's RSS every 20 ms while the block runs; yields [baseline, peak] (filled on exit)."""
        out = [tree_rss(self.pid), 0]
        stop = threading.Event()

        def sample() -> None:
            while not stop.is_set():
                out[1] = max(out[1], tree_rss(self.pid))
                stop.wait(0.02)

        t = threading.Thread(target=sample, daemon=True)
        t.start()
        try:
            yield out
        finally:
            stop.set()
            t.join()
            out[1] = max(out[1], tree_rss(self.pid))


@contextmanager
def serve_param(request: pytest.FixtureRequest, factory: pytest.TempPathFactory, name: str) -> Iterator[Server]:
    """``serve`` on the engine a fixture's ``params=["sqlite", "postgres"]`` names (PostgreSQL skipped when
    STABDB_TEST_POSTGRES_URL is not set), in a new directory ``name``-engine."""
    if request.param == "postgres" and not PG_URL:
        pytest.skip("STABDB_TEST_POSTGRES_URL not set")
    with serve(request.param, factory.mktemp(f"{name}-{request.param}")) as s:
        yield s


@contextmanager
def serve(backend: str, tmp: Path, workers: int = 1, log: Path | None = None, **env: str) -> Iterator[Server]:
    """A seeded store on ``backend`` served by `stabdb serve` with ``STABDB_*`` overrides (its stderr, the log, to the
    file ``log`` when given)."""
    if backend == "postgres":
        assert PG_URL
        url = create_pg_database("stabdb_hs")
    else:
        url = f"sqlite:///{tmp / 'hostile.sqlite3'}"
    spool = tmp / "spool"
    spool.mkdir(parents=True, exist_ok=True)
    try:
        keys = prepare_store(url, ("writer", "admin"))
        with launch(url, spool, keys, workers, log, **env) as (_proc, server):
            yield server
    finally:
        if backend == "postgres":
            drop_pg_database(url)


@contextmanager
def launch(url: str, spool: Path, keys: Sequence[str], workers: int = 1, log: Path | None = None,
           **env: str) -> Iterator[tuple[subprocess.Popen[bytes], Server]]:
    """`stabdb serve` on the prepared store at ``url`` (``keys``: its writer and admin keys), spooling to ``spool``;
    stopped (SIGTERM, then SIGKILL) on leaving unless the test already ended it. Launched again on the same store
    and spool, it is the same server restarted."""
    spool.mkdir(parents=True, exist_ok=True)
    full = {**server_environ(), "STABDB_DATABASE_URL": url, "STABDB_WRITE_AUTH": "required", "STABDB_SPOOL_DIR": str(spool),
            "TMPDIR": str(spool), **env}
    port = free_port()
    stderr = log.open("wb") if log is not None else None
    proc = subprocess.Popen([*CLI, "serve", "--host", "127.0.0.1", "--port", str(port), "--workers", str(workers)],
                            env=full, cwd=REPO_ROOT, stdout=subprocess.DEVNULL,
                            stderr=stderr or subprocess.DEVNULL, start_new_session=True)
    base = f"http://127.0.0.1:{port}"
    try:
        wait_ready(base)
        time.sleep(0.3)  # the ingest and analysis processes start with the worker
        yield proc, Server(base, proc.pid, keys[0], keys[1], spool, url)
    finally:
        stop_process(proc)
        if stderr is not None:
            stderr.close()


def stop_process(proc: subprocess.Popen[bytes], grace_s: float = 10.0) -> None:
    """SIGTERM, up to ``grace_s`` [s] for a clean exit, then SIGKILL: every server, proxy and browser the tests
    start is stopped this way."""
    proc.terminate()
    try:
        proc.wait(grace_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()


def spool_files(spool: Path) -> list[str]:
    """Every file under ``spool`` (each web worker spools in a directory of its own there), relative to it."""
    return sorted(str(p.relative_to(spool)) for p in spool.rglob("*") if p.is_file())


def descendants(pid: int) -> list[int]:
    """Every process below ``pid`` (children, their children, ...)."""
    out, todo = [], [pid]
    while todo:
        kids = children(todo.pop())
        out.extend(kids)
        todo.extend(kids)
    return out


def alive(pid: int) -> bool:
    """The process exists and is not a zombie (one whose parent has not yet collected it has ended all the same)."""
    try:
        return (Path(f"/proc/{pid}/stat").read_text().split(") ", 1)[1].split()[0]) not in ("Z", "X")
    except (OSError, IndexError):
        return False


def cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace").strip()
    except OSError:
        return ""


def pool_processes(pid: int, name: str) -> list[int]:
    """The processes below ``pid`` of the pool called ``name`` (``stabdb-ingest``, ``stabdb-analysis``: the name
    app.processes gives them, as ps and /proc/<pid>/comm show it)."""
    out = []
    for p in descendants(pid):
        try:
            if Path(f"/proc/{p}/comm").read_text().strip() == name:
                out.append(p)
        except OSError:
            continue
    return out


def chunked_post(base: str, path: str, headers: dict[str, str], total: int, piece: int = 64 * 1024,
             prefix: bytes = b"", block: bytes | None = None) -> tuple[int, int, float]:
    """POST ``prefix`` then ``total`` bytes (``block`` repeated, by default ``piece`` bytes of hex digits) with
    Transfer-Encoding: chunked on a raw socket, stopping as soon as the server answers. Returns (status, bytes
    sent, seconds)."""
    u = urlparse(base)
    sock = socket.create_connection((u.hostname, u.port))
    head = [f"POST {path} HTTP/1.1", f"Host: {u.hostname}:{u.port}", "Transfer-Encoding: chunked", "Connection: close",
            *(f"{k}: {v}" for k, v in headers.items())]
    t0 = time.perf_counter()
    sock.sendall(("\r\n".join(head) + "\r\n\r\n").encode())
    if prefix:
        sock.sendall(f"{len(prefix):x}\r\n".encode() + prefix + b"\r\n")
    block = block or b"0123456789abcdef" * (piece // 16)
    frame = f"{len(block):x}\r\n".encode() + block + b"\r\n"
    sent = 0
    try:
        while sent < total:
            if select.select([sock], [], [], 0)[0]:
                break  # the server has answered (or closed): stop sending
            try:
                sock.sendall(frame)
            except (BrokenPipeError, ConnectionResetError):
                break
            sent += len(block)
        else:
            sock.sendall(b"0\r\n\r\n")
        sock.settimeout(10)
        reply = b""
        while b"\r\n" not in reply:
            more = sock.recv(4096)
            if not more:
                break
            reply += more
    finally:
        sock.close()
    status = int(reply.split(b" ", 2)[1]) if reply.startswith(b"HTTP/") else 0
    return status, sent, time.perf_counter() - t0


def web_workers(pid: int) -> list[int]:
    """The web workers of the `stabdb serve` process ``pid``: its uvicorn worker processes, or the process itself
    when it serves alone (one worker)."""
    kids = []
    for kid in children(pid):
        try:
            args, name = Path(f"/proc/{kid}/cmdline").read_bytes(), Path(f"/proc/{kid}/comm").read_text()
        except OSError:
            continue
        # not the resource tracker multiprocessing starts beside them, nor a lone worker's own process pools
        # (app/processes.py names them stabdb-ingest, stabdb-analysis)
        if b"spawn_main" in args and not name.startswith("stabdb-"):
            kids.append(kid)
    return sorted(kids) or [pid]


def connection_owners(pid: int, port: int, client_ports: Sequence[int]) -> dict[int, int]:
    """Which web worker of the server ``pid`` (listening on ``port``) holds the server side of each of this host's
    TCP connections from ``client_ports``: {client port: worker pid}, read from /proc (Linux)."""
    wanted, inodes = set(client_ports), {}
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            f = line.split()
            local, remote = int(f[1].rsplit(":", 1)[1], 16), int(f[2].rsplit(":", 1)[1], 16)
            if local == port and remote in wanted and f[3] == "01":  # 01: established
                inodes[f"socket:[{f[9]}]"] = remote
    owners = {}
    for worker in web_workers(pid):
        try:
            fds = list(Path(f"/proc/{worker}/fd").iterdir())
        except OSError:
            continue
        for fd in fds:
            try:
                target = os.readlink(fd)
            except OSError:
                continue
            if target in inodes:
                owners[inodes[target]] = worker
    return owners
