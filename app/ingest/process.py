"""Uploads ingested in a separate process: a web worker serves requests on threads that share one interpreter
lock with everything else in it, so a 1M-row ingest run there slowed its neighbours' requests and was slowed
by them (under the ingest load test (docs/benchmarks.md) it took 3.3-3.8x its time alone; in its own process 1.3-2.0x,
docs/benchmarks.md, session 6). The pool is started on first use and kept: spawning a process and importing the
ingest costs about a second, so the web app starts one as it starts (``warm``), not on the first upload.

An application error raised in the ingest process (an invalid option, say) comes back as the same error
class, so the error envelope is the same as in-process.

The ingest processes live and die with the web worker that started them (docs/ingest_crashes.md): on
Linux the kernel kills them when it ends (``prctl(PR_SET_PDEATHSIG, SIGKILL)``); elsewhere, and as a second guard,
a thread in each polls its parent pid and ends the process when the parent is gone; and a commit checks the parent
right before COMMIT, so a batch whose client can no longer be told is not committed. Killing an ingest process
closes its database connection, which rolls back its transaction (PostgreSQL aborts a transaction whose client is
gone; SQLite's write lock is a file lock the kernel releases, and a transaction without its commit record is
ignored by the next reader). An ingest process that dies under a running ingest is answered with a 503
and Retry-After, and a new pool is started for the next ingest."""

from __future__ import annotations

import asyncio
import contextlib
import ctypes
import io
import logging
import multiprocessing
import os
import queue
import signal
import sys
import threading
import time
from collections.abc import AsyncIterator, Callable
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

import anyio
from sqlalchemy import Connection, Engine, event

from app import errors
from app.arrow_start import arrow_without_pandas
from app.config import get_settings
from app.db import get_engine, make_engine
from app.errors import TooLarge, Unavailable
from app.ingest.arriving import Abandoned, Arrival, ArrivingFile
from app.ingest.options import IngestOptions
from app.ingest.reader import BLOCK
from app.ingest.report import IngestReport
from app.ingest.service import ingest_file
from app.spool import own_spool

T = TypeVar("T")
log = logging.getLogger("stabdb.ingest")
_pool: ProcessPoolExecutor | None = None
_pool_lock = threading.Lock()
_engines: dict[str, Engine] = {}  # in the ingest process: one engine per database URL
_parent: int | None = None  # in the ingest process: the pid of the web worker that started it
PR_SET_PDEATHSIG = 1  # <linux/prctl.h>
WATCH_S = 0.05  # [s] how often an ingest process checks that its web worker is still there (the fallback guard)
CLIENT_CHECK_MS = 1000  # [ms] PostgreSQL: how often a busy ingest backend checks that its client is there
RETRY_AFTER_S = 1  # [s] a 503 for a lost ingest process: a new pool is ready in about a second


@dataclass(frozen=True)
class _Raised:
    kind: str
    message: str
    details: list[dict[str, Any]] = field(default_factory=list)
    extra: dict[str, Any] = field(default_factory=dict)


def _run(url: str, path: str, file_name: str, opts: IngestOptions, created_by: str,
         sha256: str | None = None, arriving: bool = False) -> IngestReport | _Raised:
    """In the ingest process. ``arriving``: the file is still being written (``app.ingest.arriving``)."""
    engine = _engine(url)
    try:
        if arriving:
            raw = ArrivingFile(Path(path))
            with io.BufferedReader(raw, buffer_size=BLOCK) as fh:
                return ingest_file(fh, file_name, opts, created_by=created_by, engine=engine, sha256=raw.sha256)
        with open(path, "rb") as fh:
            return ingest_file(fh, file_name, opts, created_by=created_by, engine=engine, sha256=sha256)
    except errors.AppError as exc:
        return _Raised(type(exc).__name__, exc.message, exc.details, exc.extra)
    except Abandoned as exc:  # nobody waits for this answer: the web worker answers with its own error
        return _Raised("AppError", str(exc))


def _engine(url: str) -> Engine:
    """In the ingest process: its one engine for ``url``, which commits only while the web worker is alive."""
    if url not in _engines:
        engine = make_engine(url)
        event.listen(engine, "commit", _commit_guard)
        if engine.dialect.name == "postgresql":
            event.listen(engine, "connect", _check_client)
            if get_settings().ingest_nice_backend and get_settings().ingest_nice > 0:
                event.listen(engine, "connect", _renice_backend)
        _engines[url] = engine
    return _engines[url]


def _check_client(dbapi_conn: Any, _record: Any) -> None:
    """PostgreSQL: the backend of an ingest connection checks every ``CLIENT_CHECK_MS`` during a statement that its
    client is still there, and aborts the statement and the transaction if not (``client_connection_check_interval``,
    PostgreSQL 14+, docs/ingest_crashes.md). Without it, a killed ingest process's backend waiting on a lock, or
    busy with a long statement, keeps its transaction and its locks until that statement ends."""
    try:
        with dbapi_conn.cursor() as cur:
            cur.execute(f"SET client_connection_check_interval = {CLIENT_CHECK_MS}")
        dbapi_conn.commit()
    except Exception as exc:  # a server before 14: ingests work, a dead client's statement runs to its end
        dbapi_conn.rollback()
        log.warning("client_connection_check_interval not set on the ingest connection: %s", exc)


def _commit_guard(_conn: Connection) -> None:
    """Right before COMMIT (SQLAlchemy's ``commit`` event fires just before the driver's commit): if the web
    worker has gone, nobody can be told of the batch, so end the process instead: its connection drops and the
    database rolls the transaction back."""
    if _parent is not None and os.getppid() != _parent:
        os._exit(70)  # nothing to answer to; exiting drops the connection, which rolls the transaction back


def _watch_parent(parent: int) -> None:
    """The portable guard (and the one that covers a lost death signal): end this process once its parent is gone
    (the process is then re-parented, so ``getppid`` changes)."""
    while os.getppid() == parent:
        time.sleep(WATCH_S)
    os._exit(70)


def _bind_to_parent(parent: int) -> None:
    """In each ingest process as it starts: end with the web worker ``parent``. On Linux the kernel sends SIGKILL
    the moment the parent thread ends (prctl(2), PR_SET_PDEATHSIG); the pool starts its processes from one thread
    that lives as long as the worker (``_on_keeper``). A parent that died before the signal was asked for is seen
    by the ``getppid`` check after it."""
    global _parent
    _parent = parent
    if sys.platform == "linux":
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(PR_SET_PDEATHSIG, ctypes.c_ulong(signal.SIGKILL), ctypes.c_ulong(0), ctypes.c_ulong(0),
                      ctypes.c_ulong(0)) != 0:
            log.warning("prctl(PR_SET_PDEATHSIG) failed (errno %d): only the parent watch ends this process",
                        ctypes.get_errno())
    if os.getppid() != parent:
        os._exit(70)
    threading.Thread(target=_watch_parent, args=(parent,), name="stabdb-parent-watch", daemon=True).start()


def _lower_priority() -> None:
    """In each ingest process as it starts: nice(2) by ``STABDB_INGEST_NICE``, so that the web workers' requests
    get the cores first while a large file goes in (docs/benchmarks.md, Session 18, "Reads during an ingest")."""
    step = get_settings().ingest_nice
    if step > 0 and hasattr(os, "nice"):
        try:
            os.nice(step)
        except OSError as exc:
            log.warning("the ingest process could not lower its priority: %s", exc)


def _renice_backend(dbapi_conn: Any, _record: Any) -> None:
    """PostgreSQL with ``STABDB_INGEST_NICE_BACKEND``: the server process of this ingest connection (it runs the
    COPY and the index upkeep, most of an ingest's CPU) at the ingest's niceness, by its pid. Only a server on this
    host can be reniced, and only by a user allowed to; otherwise a warning and the ingest runs as before."""
    try:
        with dbapi_conn.cursor() as cur:
            cur.execute("SELECT pg_backend_pid()")
            pid = int(cur.fetchone()[0])
        dbapi_conn.commit()
        # a remote server's pid may name another process here: renice only a local postgres process
        if Path(f"/proc/{pid}/comm").read_text().strip() != "postgres":
            raise OSError(f"process {pid} on this host is not a PostgreSQL backend")
        os.setpriority(os.PRIO_PROCESS, pid, get_settings().ingest_nice)
    except Exception as exc:  # a remote server (no such local pid), or no permission
        with contextlib.suppress(Exception):
            dbapi_conn.rollback()
        log.warning("the ingest connection's server process was not reniced: %s", exc)


def _start(url: str, parent: int | None = None) -> None:
    """In each ingest process as it starts: bound to its web worker ``parent`` (``_bind_to_parent``), then what
    the first ingest would otherwise pay in its hot path (measured, 1M rows on PostgreSQL: 3.4-4.0 s in a process
    that had not ingested before against 3.1-3.2 s in one that had, docs/benchmarks.md, session 15): pyarrow's
    first array without its look for pandas, the database driver's import and the engine's first connection."""
    if parent is not None:
        _bind_to_parent(parent)
    _lower_priority()
    arrow_without_pandas()
    try:
        with _engine(url).connect():
            pass
    except Exception:  # a database down at start-up is reported by the first ingest, not here
        log.warning("the ingest process could not connect at start-up", exc_info=True)


def _url() -> str:
    """The app's database URL, password included, for the ingest processes."""
    return get_engine().url.render_as_string(hide_password=False)


_keeper: threading.Thread | None = None
_keeper_jobs: queue.SimpleQueue[tuple[Callable[[], Any], Future[Any]]] = queue.SimpleQueue()


def _keep() -> None:
    while True:
        job, done = _keeper_jobs.get()
        try:
            done.set_result(job())
        except BaseException as exc:
            done.set_exception(exc)


def _on_keeper(job: Callable[[], T]) -> T:
    """``job()`` on the one thread that starts ingest processes. PR_SET_PDEATHSIG fires when the thread that
    started a process ends, not its process (prctl(2)), and request threads come and go (anyio ends a thread idle
    for 10 s), so the processes are all started from this thread, which lives as long as the web worker."""
    global _keeper
    if threading.current_thread() is _keeper:
        return job()
    if _keeper is None or not _keeper.is_alive():
        _keeper = threading.Thread(target=_keep, name="stabdb-ingest-keeper", daemon=True)
        _keeper.start()
    done: Future[T] = Future()
    _keeper_jobs.put((job, done))
    return done.result()


def _new_pool(size: int) -> ProcessPoolExecutor:
    """A pool with its ``size`` processes started (on the keeper thread), not waited for: processes start on
    demand, one per job submitted while none is idle, so ``size`` jobs at once start ``size`` of them, and no
    later submit starts another."""
    pool = ProcessPoolExecutor(max_workers=size, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_start, initargs=(_url(), os.getpid()))
    for _ in range(size):
        pool.submit(_ready)
    return pool


def _executor(size: int) -> ProcessPoolExecutor:
    global _pool
    with _pool_lock:
        if _pool is None:
            _pool = _on_keeper(lambda: _new_pool(size))
        return _pool


def _lost(broken: ProcessPoolExecutor, exc: BrokenProcessPool) -> Unavailable:
    """An ingest process died under an ingest (killed, out of memory; its transaction never committed): a new pool
    for the next one (unless another request has already started it), and the 503 to answer."""
    global _pool
    log.error("an ingest process died during an ingest: %s", exc)
    with _pool_lock:
        if _pool is broken:
            _pool = None
    broken.shutdown(wait=False, cancel_futures=True)
    with contextlib.suppress(Exception):  # a pool that cannot start is reported by the next ingest
        warm()
    return Unavailable("the ingest process died during this ingest (nothing of it was written); try again",
                       headers={"Retry-After": str(RETRY_AFTER_S)})


def _ready() -> bool:
    return True


def warm() -> None:
    """Start every ingest process now, without waiting for them (web app startup)."""
    size = get_settings().ingest_processes
    if size:
        _executor(size)


def shutdown() -> None:
    """Let a running ingest finish, drop queued ones, and stop the ingest processes (web app shutdown)."""
    global _pool
    with _pool_lock:
        pool, _pool = _pool, None
    if pool is not None:
        pool.shutdown(wait=True, cancel_futures=True)


def ingest_path(path: Path, file_name: str, opts: IngestOptions, created_by: str = "",
                sha256: str | None = None) -> IngestReport:
    """Ingest the file at ``path`` into the app's database, in an ingest process (``STABDB_INGEST_PROCESSES``;
    0: here). The file must stay in place until this returns. ``sha256``: the file's, when the caller hashed
    it as it arrived (the file is then not read twice)."""
    size = get_settings().ingest_processes
    if size == 0:
        with path.open("rb") as fh:
            return ingest_file(fh, file_name, opts, created_by=created_by, sha256=sha256)
    pool = _executor(size)
    try:
        out = pool.submit(_run, _url(), str(path), file_name, opts, created_by, sha256).result()
    except BrokenProcessPool as exc:
        raise _lost(pool, exc) from exc
    return _answer(out)


def _answer(out: IngestReport | _Raised) -> IngestReport:
    if isinstance(out, _Raised):
        cls = getattr(errors, out.kind, errors.AppError)
        raise cls(out.message, out.details, **out.extra)
    return out


async def ingest_body(body: AsyncIterator[bytes], file_name: str, opts: IngestOptions,
                      created_by: str = "") -> IngestReport:
    """Ingest a request body as it arrives (``POST /api/v1/ingest/stream``): each block goes to a spool file that
    the ingest process reads behind it (``app.ingest.arriving``), so the file is parsed and written while it is
    still being sent; with ``STABDB_INGEST_PROCESSES=0`` it is spooled whole, then ingested here. A body over
    STABDB_MAX_UPLOAD_MB is a 413 and a client that goes away ends the ingest; either way its transaction is
    rolled back before this returns, so nothing of it is written."""
    opts.check()  # an invalid option is answered before the body is read
    settings = get_settings()
    arrival = Arrival(own_spool(), settings.max_upload_bytes)
    try:
        size = settings.ingest_processes
        if size == 0:
            async for block in body:
                _append(arrival, block)
            arrival.end()
            return await anyio.to_thread.run_sync(
                ingest_path, arrival.path, file_name, opts, created_by, arrival.sha256)
        pool = _executor(size)
        try:
            future = pool.submit(_run, _url(), str(arrival.path), file_name, opts, created_by, None, True)
        except BrokenProcessPool as exc:
            raise _lost(pool, exc) from exc
        try:
            async for block in body:
                # answered before the end (a header error, say): the rest is only hashed, for the report
                _append(arrival, block, keep=not future.done())
                if future.done() and isinstance(future.exception(), BrokenProcessPool):
                    break  # the ingest process died: answered now, not after the rest of the body
            arrival.end()
        except BaseException:
            arrival.abandon()
            if not future.cancel():
                with contextlib.suppress(Exception):
                    await asyncio.wrap_future(future)  # its transaction rolled back before the error is answered
            raise
        try:
            report = _answer(await asyncio.wrap_future(future))
        except BrokenProcessPool as exc:
            raise _lost(pool, exc) from exc
        report.sha256 = report.sha256 or arrival.sha256
        return report
    finally:
        arrival.close()


def _append(arrival: Arrival, block: bytes, keep: bool = True) -> None:
    if not arrival.write(block, keep):
        raise TooLarge.upload(arrival.limit)
