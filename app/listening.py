"""The listening sockets of ``stabdb serve --workers N``: on Linux, one socket per worker in a ``SO_REUSEPORT``
group, so that the kernel spreads new connections over the workers (by a hash of each connection's addresses)
whatever each worker is doing when they arrive.

uvicorn's own multi-worker mode binds one socket that every worker shares. The worker whose event loop wakes first
takes every connection then waiting (asyncio accepts up to the backlog at each wake-up), and a keep-alive client
stays on the worker that took it. Clients that connected while one worker's loop was busy (receiving an upload's
body, say) all went to the other, which then served every read alone while the first sat idle: the reads during a
1M-row ingest fell to about half their rate (bench/load_test.py --phases reads: docs/benchmarks_history.md,
Session 21).

``listener`` binds a socket in the supervisor that holds the port and never listens; uvicorn hands its sockets to
every worker it starts (or restarts) by pickling them, and this socket unpickles in the worker as a new socket of
the worker's own, bound to the same address with ``SO_REUSEPORT`` (``_bind_own``), on which the worker listens.
A worker that dies takes with it the connections waiting in its own queue (the kernel resets them); its
replacement binds again. ``STABDB_REUSE_PORT=false``, or a platform other than Linux (where ``SO_REUSEPORT``
does not spread connections), keeps uvicorn's one shared socket.
"""

from __future__ import annotations

import logging
import socket
import sys
from typing import Any

log = logging.getLogger("uvicorn.error")
STARTUP_FAILURE = 3  # uvicorn's exit code for a worker that cannot start: its supervisor stops instead of retrying


def available() -> bool:
    """Whether this platform spreads connections over a SO_REUSEPORT group (Linux 3.9+)."""
    return sys.platform == "linux" and hasattr(socket, "SO_REUSEPORT")


def _options(sock: socket.socket) -> None:
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)


def _bind_own(family: int, address: tuple[Any, ...]) -> socket.socket:
    """In a worker, as uvicorn's socket reaches it: a socket of its own in the port's SO_REUSEPORT group."""
    sock = socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    try:
        _options(sock)
        sock.bind(address)
    except OSError as exc:
        sock.close()
        log.error("the worker could not bind its own socket to %s: %s", address, exc)
        sys.exit(STARTUP_FAILURE)
    return sock  # not inheritable: a process the worker starts must not hold its queue


class WorkerListener(socket.socket):
    """Bound in the supervisor, never listening: each worker that receives it binds a socket of its own."""

    def __reduce__(self) -> tuple[Any, ...]:
        return _bind_own, (self.family, self.getsockname()[:2])


def listener(host: str, port: int) -> WorkerListener:
    """The supervisor's socket on ``host``:``port`` (an OSError when the port is taken). A port served already, by
    another ``stabdb serve`` too (whose sockets are SO_REUSEPORT as well, and would share the port), is refused
    like uvicorn refuses it: a first bind without SO_REUSEPORT fails on any socket bound there."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM, socket.IPPROTO_TCP) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        probe.bind((host, port))
        port = int(probe.getsockname()[1])  # port 0: the one the kernel chose, for every worker
    holder = WorkerListener(family, socket.SOCK_STREAM, socket.IPPROTO_TCP)
    try:
        _options(holder)
        holder.bind((host, port))
    except OSError:
        holder.close()
        raise
    return holder


def run_workers(app: str, host: str, port: int, workers: int, **options: Any) -> None:
    """``uvicorn.run(app, host=host, port=port, workers=workers, **options)`` with a socket per worker."""
    from uvicorn import Config
    from uvicorn.supervisors import Multiprocess

    config = Config(app, host=host, port=port, workers=workers, **options)  # logging configured here
    try:
        sock = listener(host, port)
    except OSError as exc:
        log.error(exc)
        sys.exit(STARTUP_FAILURE)
    shown = f"[{host}]" if ":" in host else host
    log.info("Uvicorn running on http://%s:%d (Press CTRL+C to quit); a socket per worker (SO_REUSEPORT)", shown,
             sock.getsockname()[1])
    try:
        Multiprocess(config, sockets=[sock]).run()
    except KeyboardInterrupt:
        pass
    finally:
        sock.close()
