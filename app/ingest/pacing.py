"""An ingest that leaves the cores to the reads beside it, and takes them when nobody else wants them.

A 1M-row ingest into PostgreSQL spends most of its CPU in its own process (parsing, validating, encoding) and in
the database backend that runs its COPY and keeps the indexes; on a host whose cores the web workers and their
backends share, reads lose that CPU while it runs (docs/benchmarks.md, "Reads during an ingest"). Lowering the
ingest process's priority (``STABDB_INGEST_NICE``) leaves the backend's share untouched, and lowering the
backend's (``STABDB_INGEST_NICE_BACKEND``) makes readers wait behind a preempted backend that holds a page lock.
What holds the reads is time: after each COPY batch (``STABDB_INGEST_CHUNK_ROWS`` rows) the ingest pauses for
(1/duty − 1) times the batch's write (``STABDB_INGEST_DUTY``), so its process and its backend together work at
most ``duty`` of the time.

A pause helps only when something else wants the cores. Before each pause the ingest looks at the host
(``HostLoad``): the busy time of all cores in /proc/stat less its own process's and its backend's
(/proc/PID/stat), over the last ``WINDOW_S`` at least. Below ``STABDB_INGEST_BUSY_CORES`` cores busy with other
work, it does not pause: an ingest with no reads beside it runs at full speed. Where /proc cannot be read (not
Linux) it always paces.
"""

from __future__ import annotations

import contextlib
import logging
import os
import socket
import struct
import time
from dataclasses import dataclass
from pathlib import Path

from sqlalchemy import Connection

log = logging.getLogger("stabdb.ingest")
WINDOW_S = 0.2  # [s] shortest span the host's load is measured over (/proc/stat counts in 10 ms ticks)
_TICKS_PER_S = float(os.sysconf("SC_CLK_TCK")) if hasattr(os, "sysconf") else 100.0


def _busy_ticks() -> int:
    """All cores' busy time since boot [ticks]: /proc/stat's first line less idle and iowait (proc(5))."""
    with open("/proc/stat", "rb") as fh:
        fields = [int(v) for v in fh.readline().split()[1:9]]
    user, nice, system, _idle, _iowait, irq, softirq, steal = fields
    return user + nice + system + irq + softirq + steal


def _process_ticks(pid: int) -> int:
    """Process ``pid``'s CPU time, all its threads, user and system [ticks]: fields 14 and 15 of /proc/PID/stat."""
    with open(f"/proc/{pid}/stat", "rb") as fh:
        after_name = fh.read().rsplit(b")", 1)[1].split()
    return int(after_name[11]) + int(after_name[12])


class HostLoad:
    """The cores the rest of the host keeps busy [cores]: everything /proc/stat counts busy, less ``pids`` (this
    process and the ingest's database backend, when it runs on this host), averaged over the last completed span
    of at least ``WINDOW_S``."""

    def __init__(self, pids: tuple[int, ...]) -> None:
        self.pids = pids
        self._last = self._sample()
        self.others: float | None = None  # unknown until the first span completes

    def _sample(self) -> tuple[float, int]:
        own = 0
        for pid in self.pids:
            with contextlib.suppress(OSError, ValueError, IndexError):  # a backend that ended counts nothing
                own += _process_ticks(pid)
        return time.monotonic(), _busy_ticks() - own

    def update(self) -> float | None:
        """The latest completed span's figure [cores], a new span begun when this one is long enough."""
        wall, busy = time.monotonic(), self._last[1]
        if wall - self._last[0] >= WINDOW_S:
            wall, busy = self._sample()
            self.others = max(0.0, (busy - self._last[1]) / _TICKS_PER_S / (wall - self._last[0]))
            self._last = (wall, busy)
        return self.others


@dataclass
class Pacer:
    """After each COPY batch: a pause of (1/``duty`` − 1) × the batch's write [s], while the rest of the host keeps
    at least ``busy_cores`` busy (``load``; None: always). ``pauses`` counts them, ``paused_s`` sums them."""

    duty: float
    busy_cores: float
    load: HostLoad | None
    pauses: int = 0
    paused_s: float = 0.0

    def after_batch(self, spent: float) -> None:
        if self.duty >= 1.0 or spent <= 0.0:
            return
        if self.load is not None and self.busy_cores > 0.0:
            others = self.load.update()
            if others is not None and others < self.busy_cores:
                return
        pause = spent * (1.0 / self.duty - 1.0)
        self.pauses += 1
        self.paused_s += pause
        time.sleep(pause)


def pacer(conn: Connection, duty: float, busy_cores: float) -> Pacer:
    """The pacer of an ingest writing on ``conn``: it watches the host when it can read /proc, with this process
    and (PostgreSQL) the connection's own backend, when that runs on this host, counted as the ingest's."""
    if duty >= 1.0 or busy_cores <= 0.0:
        return Pacer(duty, busy_cores, None)
    pids = [os.getpid()]
    if conn.dialect.name == "postgresql":
        with contextlib.suppress(Exception):  # a backend not visible here: its CPU is not on these cores
            pid = int(conn.exec_driver_sql("SELECT pg_backend_pid()").scalar_one())
            if serves(pid, conn.connection.dbapi_connection.pgconn.socket):  # type: ignore[union-attr]
                pids.append(pid)
    try:
        return Pacer(duty, busy_cores, HostLoad(tuple(pids)))
    except (OSError, ValueError) as exc:  # no /proc: pace always
        log.info("the host's load cannot be read (%s): the ingest paces every batch", exc)
        return Pacer(duty, busy_cores, None)


def serves(pid: int, fd: int) -> bool:
    """Whether process ``pid`` of this host is the PostgreSQL backend at the other end of our connection's socket
    ``fd``: over TCP, it holds the socket whose ports are ours swapped (/proc/net/tcp); over a Unix socket, its
    parent is the process that listens there (SO_PEERCRED names the postmaster). A server elsewhere (another host,
    a container with pids of its own) has no such process here."""
    with socket.socket(fileno=os.dup(fd)) as sock:
        if sock.family == socket.AF_UNIX:
            peer = int(struct.unpack("3i", sock.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, 12))[0])
            stat = Path(f"/proc/{pid}/stat").read_text()
            return peer > 0 and int(stat.rsplit(")", 1)[1].split()[1]) == peer
        mine, theirs = int(sock.getsockname()[1]), int(sock.getpeername()[1])
    inodes = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        with contextlib.suppress(OSError):
            for line in Path(table).read_text().splitlines()[1:]:
                f = line.split()
                if int(f[1].rsplit(":", 1)[1], 16) == theirs and int(f[2].rsplit(":", 1)[1], 16) == mine:
                    inodes.add(f"socket:[{f[9]}]")
    if not inodes or Path(f"/proc/{pid}/comm").read_text().strip() != "postgres":
        return False
    return any(os.readlink(entry) in inodes for entry in Path(f"/proc/{pid}/fd").iterdir())

