"""A PostgreSQL primary and a streaming replica of it, started here: for the replica tests and `make loadtest`.

``cluster()`` runs the server binaries of ``pg_config --bindir`` (PostgreSQL 15 on the project machine): ``initdb``
a primary in a new temporary directory (``wal_level = replica``), start it on a free loopback port, take a base
backup of it with ``pg_basebackup -R -X stream`` (which writes ``standby.signal`` and the ``primary_conninfo``
the replica streams from) and start that as a hot standby on a second port. The servers run as the user
``postgres`` when this runs as root (PostgreSQL refuses root); trust authentication, loopback only, each with its
own socket directory. Leaving the block (a failure included) stops both with ``pg_ctl stop -m immediate`` and
removes the directory.
"""

from __future__ import annotations

import os
import pwd
import shutil
import subprocess
import tempfile
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from sqlalchemy import create_engine, text

DATABASE = "stabdb_repl"


def bindir() -> Path:
    try:
        out = subprocess.run(["pg_config", "--bindir"], check=True, capture_output=True, text=True).stdout.strip()
        if (Path(out) / "initdb").exists():
            return Path(out)
    except (OSError, subprocess.CalledProcessError):
        pass
    return Path("/usr/lib/postgresql/15/bin")


def available() -> bool:
    """The server binaries are here (initdb, pg_ctl, pg_basebackup), and a user to run them as when root."""
    b = bindir()
    if not all((b / n).exists() for n in ("initdb", "pg_ctl", "pg_basebackup")):
        return False
    if os.geteuid() == 0:
        try:
            pwd.getpwnam("postgres")
        except KeyError:
            return False
    return True


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass
class Node:
    data: Path
    port: int
    log: Path

    @property
    def url(self) -> str:
        return f"postgresql+psycopg://postgres@127.0.0.1:{self.port}/{DATABASE}"


@dataclass
class Cluster:
    root: Path
    primary: Node
    replica: Node

    def _run(self, *args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
        return _as_postgres([str(bindir() / args[0]), *args[1:]], check=check)

    def stop_replica(self) -> None:
        """The replica killed: ``pg_ctl stop -m immediate`` (no shutdown checkpoint, every client cut off)."""
        self._run("pg_ctl", "-D", str(self.replica.data), "-m", "immediate", "-w", "stop")

    def start_replica(self) -> None:
        """The replica started again: it recovers, then streams from the primary where it left off."""
        self._run("pg_ctl", "-D", str(self.replica.data), "-l", str(self.replica.log), "-w", "-t", "60", "start")

    def replica_sql(self, sql: str) -> object:
        """One statement on the replica's database (``pg_wal_replay_pause()``, say); its first value."""
        engine = create_engine(self.replica.url, isolation_level="AUTOCOMMIT")
        try:
            with engine.connect() as conn:
                return conn.execute(text(sql)).scalar()
        finally:
            engine.dispose()

    def wait_replayed(self, timeout: float = 30.0) -> None:
        """Until the replica has replayed all the primary has written (its WAL position at the call)."""
        primary = create_engine(self.primary.url, isolation_level="AUTOCOMMIT")
        try:
            with primary.connect() as conn:
                lsn = conn.execute(text("SELECT pg_current_wal_lsn()")).scalar()
        finally:
            primary.dispose()
        deadline = time.monotonic() + timeout
        while True:
            try:
                if self.replica_sql(f"SELECT pg_last_wal_replay_lsn() >= '{lsn}'::pg_lsn"):
                    return
            except Exception:  # still starting up
                if time.monotonic() > deadline:
                    raise
            if time.monotonic() > deadline:
                raise TimeoutError(f"the replica has not replayed {lsn} in {timeout} s")
            time.sleep(0.05)


def _as_postgres(cmd: Sequence[str], check: bool = True) -> subprocess.CompletedProcess[str]:
    full = ["runuser", "-u", "postgres", "--", *cmd] if os.geteuid() == 0 else list(cmd)
    done = subprocess.run(full, capture_output=True, text=True, cwd="/")
    if check and done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({done.returncode}): {done.stderr.strip()[-2000:]}")
    return done


def _configure(node: Node, root: Path, durable: bool) -> None:
    lines = [f"port = {node.port}", "listen_addresses = '127.0.0.1'", f"unix_socket_directories = '{root}'",
             "wal_level = replica", "max_wal_senders = 5", "hot_standby = on", "hot_standby_feedback = on",
             "max_connections = 100", "shared_buffers = 64MB", "logging_collector = off"]
    if not durable:  # tests: a crash of this throw-away cluster loses nothing anyone needs
        lines += ["fsync = off", "full_page_writes = off", "synchronous_commit = off"]
    with (node.data / "postgresql.conf").open("a") as f:
        f.write("\n# stabdb test cluster (tests/helpers/replication.py)\n" + "\n".join(lines) + "\n")


@contextmanager
def cluster(durable: bool = False) -> Iterator[Cluster]:
    """A primary with the empty database ``stabdb_repl`` and a streaming replica of it (module docstring).
    ``durable``: fsync and full-page writes on, as a real deployment (the load test); off for tests."""
    root = Path(tempfile.mkdtemp(prefix="stabdb-repl-"))
    if os.geteuid() == 0:
        pw = pwd.getpwnam("postgres")
        os.chown(root, pw.pw_uid, pw.pw_gid)
    root.chmod(0o700)
    primary = Node(root / "primary", _free_port(), root / "primary.log")
    replica = Node(root / "replica", _free_port(), root / "replica.log")
    c = Cluster(root, primary, replica)
    started: list[Node] = []
    try:
        c._run("initdb", "-D", str(primary.data), "-U", "postgres", "-A", "trust", "-E", "UTF8", "--locale=C",
               "--no-sync")
        _configure(primary, root, durable)
        c._run("pg_ctl", "-D", str(primary.data), "-l", str(primary.log), "-w", "-t", "60", "start")
        started.append(primary)
        admin = create_engine(primary.url.rsplit("/", 1)[0] + "/postgres", isolation_level="AUTOCOMMIT")
        try:
            with admin.connect() as conn:
                conn.execute(text(f'CREATE DATABASE "{DATABASE}"'))
        finally:
            admin.dispose()
        c._run("pg_basebackup", "-h", "127.0.0.1", "-p", str(primary.port), "-U", "postgres", "-D",
               str(replica.data), "-R", "-X", "stream", "--no-sync", "-c", "fast")
        with (replica.data / "postgresql.conf").open("a") as f:
            f.write(f"port = {replica.port}\n")  # the copied file names the primary's port: the last line wins
        c.start_replica()
        started.append(replica)
        c.wait_replayed()
        yield c
    except BaseException:
        for node in (primary, replica):
            if node.log.exists():
                print(f"--- {node.log.name} (last lines)\n" + "\n".join(node.log.read_text().splitlines()[-20:]))
        raise
    finally:
        for node in reversed(started):
            _as_postgres([str(bindir() / "pg_ctl"), "-D", str(node.data), "-m", "immediate", "-w", "stop"],
                         check=False)
        shutil.rmtree(root, ignore_errors=True)
