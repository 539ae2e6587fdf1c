"""Uploads ingested in a separate process: a web worker serves requests on threads that share one interpreter
lock with everything else in it, so a 1M-row ingest run there slowed its neighbours' requests and was slowed
by them (under the ingest load test (docs/benchmarks.md) it took 3.3-3.8x its time alone; in its own process 1.3-2.0x,
docs/benchmarks.md, session 6). The pool is started on first use and kept: spawning a process and importing the
ingest costs about a second, so the web app starts one as it starts (``warm``), not on the first upload.

An application error raised in the ingest process (an invalid option, say) comes back as the same error
class, so the error envelope is the same as in-process."""

from __future__ import annotations

import asyncio
import contextlib
import io
import logging
import multiprocessing
import threading
from collections.abc import AsyncIterator
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import anyio
from sqlalchemy import Engine

from app import errors
from app.arrow_start import arrow_without_pandas
from app.config import get_settings
from app.db import get_engine, make_engine
from app.errors import TooLarge
from app.ingest.arriving import Abandoned, Arrival, ArrivingFile
from app.ingest.options import IngestOptions
from app.ingest.reader import BLOCK
from app.ingest.report import IngestReport
from app.ingest.service import ingest_file
from app.spool import own_spool

log = logging.getLogger("stabdb.ingest")
_pool: ProcessPoolExecutor | None = None
_pool_lock = threading.Lock()
_engines: dict[str, Engine] = {}  # in the ingest process: one engine per database URL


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
    """In the ingest process: its one engine for ``url``."""
    return _engines.get(url) or _engines.setdefault(url, make_engine(url))


def _start(url: str) -> None:
    """In each ingest process as it starts: what the first ingest would otherwise pay in its hot path (measured,
    1M rows on PostgreSQL: 3.4-4.0 s in a process that had not ingested before against 3.1-3.2 s in one that had,
    docs/benchmarks.md, session 15): pyarrow's first array without its look for pandas, the database driver's
    import and the engine's first connection."""
    arrow_without_pandas()
    try:
        with _engine(url).connect():
            pass
    except Exception:  # a database down at start-up is reported by the first ingest, not here
        log.warning("the ingest process could not connect at start-up", exc_info=True)


def _url() -> str:
    """The app's database URL, password included, for the ingest processes."""
    return get_engine().url.render_as_string(hide_password=False)


def _executor(size: int) -> ProcessPoolExecutor:
    global _pool
    with _pool_lock:
        if _pool is None:
            _pool = ProcessPoolExecutor(max_workers=size, mp_context=multiprocessing.get_context("spawn"),
                                        initializer=_start, initargs=(_url(),))
        return _pool


def _forget_pool() -> None:
    """The ingest process died (killed, out of memory; its transaction never committed): the next ingest starts a
    new pool."""
    global _pool
    with _pool_lock:
        _pool = None


def _ready() -> bool:
    return True


def warm() -> None:
    """Start every ingest process now, without waiting for them (web app startup): processes start on demand, one
    per job submitted while none is idle, so ``size`` jobs at once start ``size`` of them."""
    size = get_settings().ingest_processes
    if size:
        pool = _executor(size)
        for _ in range(size):
            pool.submit(_ready)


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
    try:
        out = _executor(size).submit(_run, _url(), str(path), file_name, opts, created_by, sha256).result()
    except BrokenProcessPool:
        _forget_pool()
        raise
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
        future = _executor(size).submit(_run, _url(), str(arrival.path), file_name, opts, created_by, None, True)
        try:
            async for block in body:
                # answered before the end (a header error, say): the rest is only hashed, for the report
                _append(arrival, block, keep=not future.done())
            arrival.end()
        except BaseException:
            arrival.abandon()
            if not future.cancel():
                with contextlib.suppress(Exception):
                    await asyncio.wrap_future(future)  # its transaction rolled back before the error is answered
            raise
        try:
            report = _answer(await asyncio.wrap_future(future))
        except BrokenProcessPool:
            _forget_pool()
            raise
        report.sha256 = report.sha256 or arrival.sha256
        return report
    finally:
        arrival.close()


def _append(arrival: Arrival, block: bytes, keep: bool = True) -> None:
    if not arrival.write(block, keep):
        raise TooLarge.upload(arrival.limit)
