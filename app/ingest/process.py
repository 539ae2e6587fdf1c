"""Uploads ingested in a separate process: a web worker serves requests on threads that share one interpreter
lock with everything else in it, so a 1M-row ingest run there slowed its neighbours' requests and was slowed
by them (the ingest load test, bench/load_test.py: docs/benchmarks_history.md, session 6). The pool
(``app.processes``) is started as the web app starts and kept.

The ingest processes live and die with the web worker that started them (``app.processes``,
docs/ingest_crashes.md), and a commit checks the parent right before COMMIT, so a batch whose client can no longer
be told is not committed. Killing an ingest process closes its database connection, which rolls back its
transaction (PostgreSQL aborts a transaction whose client is gone; SQLite's write lock is a file lock the kernel
releases, and a transaction without its commit record is ignored by the next reader). An ingest process that dies
under a running ingest is answered with a 503 and Retry-After, and a new pool is started for the next ingest."""

from __future__ import annotations

import asyncio
import contextlib
import io
import logging
import os
from collections.abc import AsyncIterator
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from typing import Any

import anyio
from sqlalchemy import Connection, Engine, event

from app import errors
from app.arrow_start import arrow_without_pandas
from app.config import get_settings
from app.db import engine_url, make_engine
from app.errors import TooLarge
from app.ingest.arriving import Abandoned, Arrival, ArrivingFile
from app.ingest.options import IngestOptions
from app.ingest.pacing import serves
from app.ingest.reader import BLOCK
from app.ingest.report import IngestReport
from app.ingest.service import ingest_file
from app.processes import Pool, Raised, answer, parent_gone
from app.spool import own_spool

log = logging.getLogger("stabdb.ingest")
_engines: dict[str, Engine] = {}  # in the ingest process: one engine per database URL
CLIENT_CHECK_MS = 1000  # [ms] PostgreSQL: how often a busy ingest backend checks that its client is there


def _run(url: str, path: str, file_name: str, opts: IngestOptions, created_by: str,
         sha256: str | None = None, arriving: bool = False) -> IngestReport | Raised:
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
        return Raised.of(exc)
    except Abandoned as exc:  # nobody waits for this answer: the web worker answers with its own error
        return Raised("AppError", str(exc))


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
    if parent_gone():
        os._exit(70)  # nothing to answer to; exiting drops the connection, which rolls the transaction back


def _lower_priority() -> None:
    """In each ingest process as it starts: nice(2) by ``STABDB_INGEST_NICE``, so that the web workers' requests
    get the cores first while a large file goes in (docs/benchmarks_history.md, Session 18, "Reads during an ingest")."""
    step = get_settings().ingest_nice
    if step > 0 and hasattr(os, "nice"):
        try:
            os.nice(step)
        except OSError as exc:
            log.warning("the ingest process could not lower its priority: %s", exc)


def _renice_backend(dbapi_conn: Any, _record: Any) -> None:
    """PostgreSQL with ``STABDB_INGEST_NICE_BACKEND``: the server process of this ingest connection (it runs the
    COPY and the index upkeep, most of an ingest's CPU) at the ingest's niceness, by its pid. Only the process of
    this host that holds the server's end of this very connection is reniced (``app.ingest.pacing.serves``): a
    server elsewhere (on another host, or in a container with pids of its own) has no such process here."""
    try:
        with dbapi_conn.cursor() as cur:
            cur.execute("SELECT pg_backend_pid()")
            pid = int(cur.fetchone()[0])
        dbapi_conn.commit()
        if not serves(pid, dbapi_conn.pgconn.socket):
            log.info("the ingest connection's server process is not on this host (or not visible): not reniced")
            return
        os.setpriority(os.PRIO_PROCESS, pid, get_settings().ingest_nice)
    except Exception as exc:  # no permission to see or renice the server's process
        with contextlib.suppress(Exception):
            dbapi_conn.rollback()
        log.warning("the ingest connection's server process was not reniced: %s", exc)


def _start(url: str) -> None:
    """In each ingest process as it starts (bound to its web worker by then, ``app.processes``): what the first
    ingest would otherwise pay in its hot path (a first 1M-row ingest in a fresh process was measurably slower:
    bench/ingest_bench.py, docs/benchmarks_history.md, session 15): pyarrow's first array
    without its look for pandas, the database driver's import and the engine's first connection."""
    _lower_priority()
    arrow_without_pandas()
    try:
        with _engine(url).connect():
            pass
    except Exception:  # a database down at start-up is reported by the first ingest, not here
        log.warning("the ingest process could not connect at start-up", exc_info=True)


POOL = Pool("stabdb-ingest", lambda: get_settings().ingest_processes,
            "the ingest process died during this ingest (nothing of it was written); try again",
            _start, lambda: (engine_url(),))
warm = POOL.warm  # web app startup: every ingest process started, not waited for
shutdown = POOL.shutdown  # web app shutdown: a running ingest finishes, queued ones are dropped


def ingest_path(path: Path, file_name: str, opts: IngestOptions, created_by: str = "",
                sha256: str | None = None) -> IngestReport:
    """Ingest the file at ``path`` into the app's database, in an ingest process (``STABDB_INGEST_PROCESSES``;
    0: here). The file must stay in place until this returns. ``sha256``: the file's, when the caller hashed
    it as it arrived (the file is then not read twice)."""
    size = get_settings().ingest_processes
    if size == 0:
        with path.open("rb") as fh:
            return ingest_file(fh, file_name, opts, created_by=created_by, sha256=sha256)
    return POOL.run(_run, engine_url(), str(path), file_name, opts, created_by, sha256)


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
        pool, future = POOL.submit(_run, engine_url(), str(arrival.path), file_name, opts, created_by, None, True)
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
            report = answer(await asyncio.wrap_future(future))
        except BrokenProcessPool as exc:
            raise POOL.lost(pool, exc) from exc
        report.sha256 = report.sha256 or arrival.sha256
        return report
    finally:
        arrival.close()


def _append(arrival: Arrival, block: bytes, keep: bool = True) -> None:
    if not arrival.write(block, keep):
        raise TooLarge.upload(arrival.limit)
