"""Ingestion: validate every row, write in one transaction or not at all; batch rollback."""

from __future__ import annotations

import hashlib
import json
import logging
import queue
import random
import sqlite3
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from typing import Any, BinaryIO, TypeVar, cast

import numpy as np
import pyarrow as pa
from sqlalchemy import ColumnElement, Connection, DateTime, Engine, Table, and_, bindparam, insert, literal, select, text, update
from sqlalchemy.exc import DBAPIError, IntegrityError

import app.derivatives.suspects as suspects  # the per-series checks after the write
from app import store_version
from app.config import get_settings
from app.configurations.models import Configuration
from app.db import get_engine
from app.derivatives.models import DerivativeValue, IngestBatch, ValueHistory, ValueSeries
from app.errors import Conflict, NotFound, Unavailable
from app.ingest.options import IngestOptions
from app.ingest.reader import Chunk, CsvStream, ParquetStream, is_parquet, sha256_of
from app.ingest.report import IngestReport
from app.ingest.validate import (
    LONG_OPTIONAL,
    LONG_REQUIRED,
    ChunkValidator,
    ErrorCollector,
    HeaderCheck,
    check_header,
    detect_shape,
)
from app.ingest.writer import VALUE_COLUMNS, BulkWriter, Encoded, PairLocks
from app.sources.models import Source
from app.timeutil import utcnow

log = logging.getLogger("stabdb.ingest")
ANALYZE_AFTER_ROWS = 50_000  # a batch this large changes the table enough to re-plan its lookups
ANALYZE_STATISTICS_TARGET = 10  # PostgreSQL samples 300 rows per unit of target


def _is_unique_violation(exc: BaseException) -> bool:
    """psycopg's UniqueViolation (SQLSTATE 23505), matched without importing the driver: the CLI ingesting into
    SQLite does not load it at start-up. Raw-driver errors (COPY, executemany) are not wrapped by SQLAlchemy."""
    return getattr(exc, "sqlstate", None) == "23505"


WRITE_ATTEMPTS = 4  # a write that lost to a concurrent one is run again, from the start, this many times in all
TRANSIENT_SQLSTATES = ("40P01", "40001")  # deadlock_detected, serialization_failure (PostgreSQL, Appendix A)


def is_transient(exc: BaseException) -> bool:
    """The transaction lost to a concurrent one and may simply be run again: PostgreSQL aborted it as a deadlock
    or serialization victim, or SQLite's write lock stayed taken past busy_timeout ("database is locked",
    SQLITE_BUSY). Raw-driver errors (COPY, executemany) come unwrapped, the others inside SQLAlchemy's."""
    orig = getattr(exc, "orig", None) or exc
    if getattr(orig, "sqlstate", None) in TRANSIENT_SQLSTATES:
        return True
    if isinstance(orig, sqlite3.OperationalError):
        message = str(orig).lower()
        return "locked" in message or "busy" in message
    return False


T = TypeVar("T")


def retrying(what: str, attempt: Callable[[int], T]) -> T:
    """``attempt(n)`` for n = 1, 2, …, each a whole transaction, until one ends without losing to a concurrent
    write (``is_transient``); a short random pause between, so two victims do not meet again at once. After
    WRITE_ATTEMPTS lost ones: a 503, and nothing written (each attempt rolled back whole)."""
    for n in range(1, WRITE_ATTEMPTS + 1):
        try:
            return attempt(n)
        except Exception as exc:
            if not is_transient(exc):
                raise
            reason = str(getattr(exc, "orig", None) or exc).splitlines()[0][:200]
            if n == WRITE_ATTEMPTS:
                log.warning("%s lost to concurrent writes %d times; giving up: %s", what, n, reason)
                raise Unavailable(f"{what} lost to concurrent writes {n} times and was not written; try again",
                                  [{"field": None, "value": None, "message": reason}],
                                  headers={"Retry-After": "1"}) from exc
            log.info("%s lost to a concurrent write (attempt %d), running it again: %s", what, n, reason)
            time.sleep(random.uniform(0.05, 0.25) * n)
    raise AssertionError("unreachable")


class _Resolver:
    def __init__(self, conn: Connection, model: type[Configuration] | type[Source], lock: threading.Lock):
        self.conn, self.model, self.lock, self.cache = conn, model, lock, {}  # type: ignore[var-annotated]

    def __call__(self, slug: str) -> int | None:
        if slug in self.cache:
            return self.cache[slug]  # type: ignore[no-any-return]
        with self.lock:
            # FOR KEY SHARE (PostgreSQL; SQLite's write transaction excludes every other writer): the row cannot
            # be deleted until this ingest ends, which the per-row foreign key used to ensure (migration 0004)
            self.cache[slug] = self.conn.execute(
                select(self.model.id).where(self.model.slug == slug).with_for_update(read=True, key_share=True)).scalar()
        return self.cache[slug]  # type: ignore[no-any-return]


_END = object()


def _pipelined(chunks: Iterable[Chunk], validator: ChunkValidator, writer: BulkWriter,
               sweeps: suspects.SweepStats, keep_checking: bool,
               drop: frozenset[int] = frozenset()) -> Iterator[tuple[int, Encoded | None]]:
    """(rows, encoded chunk or None when it had errors), read, validated and encoded on a second thread while
    this one writes the previous chunk, so parsing overlaps the database's own work (PostgreSQL's COPY runs in
    the server, SQLite's inserts without the GIL). One chunk waits in between, so memory stays flat.
    ``keep_checking`` (a staging write): once there are errors, the rows that have none are still encoded, for
    the duplicate and conflict checks. ``drop``: the positions of columns whose cells are not checked."""
    q: queue.Queue[Any] = queue.Queue(maxsize=1)
    stop = threading.Event()

    def put(item: Any) -> bool:
        while not stop.is_set():
            try:
                q.put(item, timeout=0.1)
                return True
            except queue.Full:
                continue
        return False

    def produce() -> None:
        try:
            for chunk in chunks:
                for p in chunk.problems:  # rows the reader could not split into the header's columns
                    validator.errors.add(p["line"], p["column"], p["value"], p["message"])
                table = chunk.table
                if drop:
                    table = table.select([i for i in range(table.num_columns) if i not in drop])
                typed = validator.validate(table, chunk.lines, keep_clean=keep_checking)
                clean = validator.errors.total == 0
                encoded = writer.encode(typed) if typed is not None and (clean or keep_checking) else None
                if encoded is not None and typed is not None and clean:
                    sweeps.add(typed)  # per-sweep sums for the suspect checks (app.derivatives.suspects)
                if not put((chunk.table.num_rows, encoded)):
                    return
            put(_END)
        except BaseException as exc:  # handed to the writing thread, raised there
            put(exc)

    thread = threading.Thread(target=produce, name="stabdb-ingest-read", daemon=True)
    thread.start()
    try:
        while (item := q.get()) is not _END:
            if isinstance(item, BaseException):
                raise item
            yield item
    finally:
        stop.set()
        thread.join()


ChunkSource = Callable[[], tuple[list[str], dict[str, str], int, Iterable[Chunk]]]


def _csv_chunks(fh: BinaryIO, chunk_rows: int) -> ChunkSource:
    def open_stream() -> tuple[list[str], dict[str, str], int, Iterable[Chunk]]:
        stream = CsvStream(fh, chunk_rows)
        return stream.header.columns, stream.header.directives, stream.header.header_line, stream
    return open_stream


def _parquet_chunks(fh: BinaryIO, chunk_rows: int) -> ChunkSource:
    def open_stream() -> tuple[list[str], dict[str, str], int, Iterable[Chunk]]:
        stream = ParquetStream(fh, chunk_rows)
        return stream.columns, {}, 0, stream
    return open_stream


def ingest_file(fh: BinaryIO, file_name: str, opts: IngestOptions, *, created_by: str = "",
                kind: str = "csv", engine: Engine | None = None,
                progress: Callable[[int], None] | None = None,
                sha256: str | Callable[[], str] | None = None) -> IngestReport:
    """Ingest one CSV or Parquet file (long or wide shape; Parquet known by its magic bytes) from an open binary
    file (``sha256``: its hash, when known; or a function that gives it once the file has been read, for a file
    still arriving, ``app.ingest.arriving``). The same validation and write either way."""
    opts.check()
    sha = sha256 or sha256_of(fh)
    settings = get_settings()
    if is_parquet(fh):
        chunks = _parquet_chunks(fh, settings.ingest_chunk_rows)
        kind = "parquet" if kind == "csv" else kind
    else:
        chunks = _csv_chunks(fh, settings.ingest_chunk_rows)
    return _ingest(chunks, file_name, sha, opts, created_by, kind, engine or get_engine(), progress)


Prepare = Callable[[Connection], None]


def ingest_rows(rows: list[dict[str, Any]], file_name: str, opts: IngestOptions, *, created_by: str = "",
                kind: str = "api", engine: Engine | None = None, sha256: str | None = None,
                lines: list[int] | None = None, prepare: Prepare | None = None) -> IngestReport:
    """Ingest values given as dicts with the long-shape column names (item n = line n unless ``lines`` gives
    each row's line in the file it came from). ``prepare`` runs first inside the write transaction (an importer
    creates the configuration and source there, so a rejected file leaves nothing behind)."""
    opts.check()
    columns = [*LONG_REQUIRED, *LONG_OPTIONAL]

    def cell(v: Any) -> str:
        return "" if v is None else repr(v) if isinstance(v, float) else str(v)

    table = pa.table({c: pa.array([cell(r.get(c)) for r in rows], pa.string()) for c in columns})
    sha = sha256 or hashlib.sha256(json.dumps(rows, sort_keys=True, default=str).encode()).hexdigest()
    line_no = np.asarray(lines, dtype=np.int64) if lines is not None else np.arange(1, len(rows) + 1, dtype=np.int64)
    chunk = Chunk(table, line_no)
    return _ingest(lambda: (columns, {}, 0, [chunk]), file_name, sha, opts, created_by, kind,
                   engine or get_engine(), None, prepare)


def _ingest(open_chunks: ChunkSource, file_name: str, sha: str | Callable[[], str], opts: IngestOptions,
            created_by: str, kind: str, engine: Engine, progress: Callable[[int], None] | None,
            prepare: Prepare | None = None) -> IngestReport:
    """``sha`` as a function: the hash is known only once the file is read (the report of a file refused at its
    header then has sha256 "", for the caller to fill in)."""
    t0 = time.perf_counter()
    columns, directives, header_line, _ = open_chunks()
    shape = detect_shape(columns)
    known = sha if isinstance(sha, str) else ""
    later = None if isinstance(sha, str) else sha
    report = IngestReport(status="rejected", file_name=file_name, sha256=known, shape=shape,
                          on_conflict=opts.on_conflict)
    header = check_header(columns, shape, opts.with_directives(directives), header_line)
    if not header.rows_checkable:
        _finish(report, header.errors, len(header.errors), t0)
        report.message += " (the rows were not checked: they cannot be until the header is fixed)"
        return report

    staging = opts.dry_run or opts.on_conflict != "reject" or bool(header.errors)
    pairs: set[tuple[int, int]] = set()  # (configuration, source) pairs met, locked at once by a retry

    def fresh() -> IngestReport:
        return IngestReport(status="rejected", file_name=file_name, sha256=report.sha256, shape=shape,
                            on_conflict=opts.on_conflict)

    def attempt(n: int) -> IngestReport:
        # a retry (a deadlock or lock-timeout victim) runs the whole file again from its start
        first = report if n == 1 else fresh()
        sha_later = None if first.sha256 else later
        try:
            return _run(open_chunks, first, opts, created_by, kind, engine, staging, progress if n == 1 else None,
                        t0, prepare, sha_later, pairs, header)
        except _Recheck:
            pass
        except Exception as exc:
            if not (isinstance(exc, (IntegrityError, sqlite3.IntegrityError)) or _is_unique_violation(exc)):
                raise
            if staging:
                raise
        # Optimistic direct write hit the unique index, or found errors: redo on a staging table to list every
        # error, duplicate and conflict by line at once (nothing from the first attempt was committed).
        again = fresh()
        return _run(open_chunks, again, opts, created_by, kind, engine, True, None, t0, prepare,
                    None if again.sha256 else later, pairs, header)

    return retrying(f"the ingest of {file_name!r}", attempt)


class _Recheck(Exception):
    """A direct write met an error: it stops there, and the file is checked again on a staging table, which
    keeps checking past errors (a clean file is read once; only a refused one twice)."""


def _finish(report: IngestReport, errors: list[dict[str, Any]], total: int, t0: float,
            status: str = "rejected") -> IngestReport:
    report.errors = sorted(errors, key=lambda e: (e.get("line") or 0, e.get("column") or ""))
    report.error_count = total
    report.status = status
    report.elapsed_s = round(time.perf_counter() - t0, 4)
    if total and not report.message:
        first = report.errors[0]
        where = f"line {first.get('line')}" + (f", column {first['column']}" if first.get("column") else "")
        report.message = f"{total} error(s); nothing was written. First: {where}: {first['message']}"
    return report


def _run(open_chunks: ChunkSource, report: IngestReport, opts: IngestOptions, created_by: str, kind: str,
         engine: Engine, staging: bool, progress: Callable[[int], None] | None, t0: float,
         prepare: Prepare | None = None, later_sha: Callable[[], str] | None = None,
         pairs: set[tuple[int, int]] | None = None, header: HeaderCheck | None = None) -> IngestReport:
    """One attempt in one transaction. ``later_sha``: the file's hash is known only once it is all read, so the
    check that it is not already ingested comes after the rows are sent (and rolls them back if it is).
    ``pairs``: the (configuration, source) pairs an earlier attempt met (``writer.PairLocks``). ``header``: its
    errors are listed with the rows' and its unknown columns left out of the checks. A direct (not staging)
    attempt raises ``_Recheck`` at its first error."""
    cap = get_settings().error_list_cap
    columns, directives, _line, chunks = open_chunks()
    check_prior = not opts.dry_run and opts.on_conflict == "reject"
    with engine.connect() as conn:
        with conn.begin() as tx:
            now = utcnow()
            # The batch row comes first: on SQLite that write takes the one write lock (waiting busy_timeout for
            # it) before anything is read; a read first would pin a snapshot that a writer committing meanwhile
            # makes stale, and the first write then fails at once with "database is locked" (SQLITE_BUSY_SNAPSHOT,
            # sqlite.org/wal.html). A dry run writes its batch row too, inside the transaction it rolls back.
            batch_id = conn.execute(insert(IngestBatch).values(
                file_name=report.file_name[:255], sha256=report.sha256, kind=kind, status="committed",
                on_conflict=opts.on_conflict, created_at=now, created_by=created_by[:200], notes="",
                rows_total=0, rows_inserted=0, rows_replaced=0, rows_skipped=0,
            ).returning(IngestBatch.id)).scalar_one()
            if check_prior and later_sha is None:
                prior = _prior_batch(conn, report.sha256, batch_id)
                if prior is not None:
                    tx.rollback()
                    return _already(report, prior, t0)
            if prepare is not None:
                prepare(conn)
            errors = ErrorCollector(cap=cap)
            drop: frozenset[int] = frozenset()
            if header is not None and header.errors:
                for e in header.errors:
                    errors.add(e["line"], e["column"], e["value"], e["message"])
                drop = header.drop
                columns = [c for i, c in enumerate(columns) if i not in drop]
            db_lock = threading.Lock()  # the reading thread resolves slugs on the connection the writes use
            configs, sources = _Resolver(conn, Configuration, db_lock), _Resolver(conn, Source, db_lock)
            validator = ChunkValidator(columns, opts, configs, sources, errors, directives)
            writer = BulkWriter(conn, batch_id, now, staging=staging, lock=db_lock,
                                chunk_rows=get_settings().ingest_chunk_rows, pairs=pairs)
            total_rows = 0
            sweeps = suspects.SweepStats()
            for n, encoded in _pipelined(chunks, validator, writer, sweeps, staging, drop):
                total_rows += n
                if errors.total and not staging:
                    raise _Recheck
                if encoded is not None:
                    with db_lock:
                        writer.send(encoded)
                if progress:
                    progress(n)
            report.rows_total = writer.rows if errors.total == 0 else total_rows
            if later_sha is not None:
                report.sha256 = later_sha()
                prior = _prior_batch(conn, report.sha256, batch_id) if check_prior else None
                if prior is not None:
                    tx.rollback()
                    return _already(report, prior, t0)
            if errors.total:  # and every duplicate and conflict of the rows without errors, in the same report
                n_dup, dups = writer.duplicates(cap)
                n_conf, confs = (0, []) if opts.on_conflict != "reject" else writer.conflicts(cap)
                tx.rollback()
                listed = sorted([*errors.items, *dups, *confs], key=lambda e: (e["line"] or 0, e["column"] or ""))
                return _finish(report, listed[:cap], errors.total + n_dup + n_conf, t0)
            if not staging:
                counts = {"inserted": writer.rows, "replaced": 0, "skipped": 0}
            else:
                n_dup, dups = writer.duplicates(cap)
                n_conf, confs = (0, []) if opts.on_conflict != "reject" else writer.conflicts(cap)
                if n_dup or n_conf:
                    tx.rollback()
                    return _finish(report, (dups + confs)[:cap], n_dup + n_conf, t0)
                counts = writer.apply(opts.on_conflict)
            report.inserted, report.replaced, report.skipped = counts["inserted"], counts["replaced"], counts["skipped"]
            mach_free = opts.with_directives(directives).mach_independent  # the option, or `# mach = independent`
            if mach_free:
                wrong = _mark_mach_independent(conn, batch_id, mach_free)
                if wrong is not None:
                    tx.rollback()
                    return _finish(report, [{"line": None, "column": "mach", "value": wrong[1], "message":
                                             f"{wrong[0]}: a Mach-independent table is stored once, at mach 0 "
                                             "(`# mach = independent`)"}], 1, t0)
            if opts.dry_run:
                found = suspects.check_batch(conn, batch_id, configs.cache.values(), sources.cache.values(), sweeps)
                report.suspects = [{**s, "id": None, "batch": None} for s in found]  # rolled back with the batch
                tx.rollback()
                report.message = "dry run: nothing was written"
                return _finish(report, [], 0, t0, "dry_run")
            conn.execute(update(IngestBatch).where(IngestBatch.id == batch_id).values(
                sha256=report.sha256, rows_total=report.rows_total, rows_inserted=report.inserted,
                rows_replaced=report.replaced, rows_skipped=report.skipped))
            # per series, after the rows are written, of the configurations and sources the rows named
            report.suspects = suspects.check_batch(conn, batch_id, configs.cache.values(), sources.cache.values(), sweeps)
            store_version.bump(conn)
            report.batch = batch_id
        if report.inserted + report.replaced >= ANALYZE_AFTER_ROWS:
            _analyze(conn)
        report.message = f"batch {batch_id}: {report.inserted} inserted, {report.replaced} replaced, " \
                         f"{report.skipped} skipped"
        if report.suspects:
            report.message += f"; {len(report.suspects)} suspect series flagged (see suspects)"
        return _finish(report, [], 0, t0, "committed")


def _mark_mach_independent(conn: Connection, batch_id: int, coefficients: tuple[str, ...]
                           ) -> tuple[str, float] | None:
    """Flag the series this batch wrote values to (of these coefficients; "*" all) as holding at every Mach
    (migration 0010), in the ingest's own transaction; or, when one of them is not keyed at Mach 0, its
    (coefficient, Mach) and nothing flagged."""
    vs = cast(Table, ValueSeries.__table__)
    dv = DerivativeValue.__table__.c
    cond: ColumnElement[bool] = vs.c.id.in_(select(dv.series_id).where(dv.batch_id == batch_id).distinct())
    if "*" not in coefficients:
        cond = and_(cond, vs.c.coefficient.in_(list(coefficients)))
    wrong = conn.execute(select(vs.c.coefficient, vs.c.mach).where(cond, vs.c.mach != 0.0).limit(1)).first()
    if wrong is not None:
        return str(wrong[0]), float(wrong[1])
    conn.execute(update(vs).where(cond).values(mach_independent=True))
    return None


def _prior_batch(conn: Connection, sha256: str, this_batch: int | None = None) -> int | None:
    """The committed batch of the file with this hash, other than ``this_batch``."""
    query = select(IngestBatch.id).where(IngestBatch.sha256 == sha256, IngestBatch.status == "committed")
    if this_batch is not None:
        query = query.where(IngestBatch.id != this_batch)
    return conn.execute(query.order_by(IngestBatch.id).limit(1)).scalar()


def _already(report: IngestReport, prior: int, t0: float) -> IngestReport:
    report.batch = prior
    report.message = f"this file (sha256 {report.sha256[:12]}…) is already ingested as batch {prior}"
    report.rows_total = report.inserted = report.replaced = report.skipped = 0
    return _finish(report, [], 0, t0, "already_ingested")


def _analyze(conn: Connection) -> None:
    """PostgreSQL: refresh derivative_value's planner statistics after a large batch. Until autovacuum gets to
    it (a minute or more), the planner would plan every lookup for the table as it was before the load, and
    lookups right after a bulk load were measurably slower (docs/benchmarks.md, Session 4, "Query API again").
    SQLite's planner keeps no statistics unless asked, so nothing to do there.

    The sample is small (``ANALYZE_STATISTICS_TARGET``: 3,000 rows instead of the default 30,000, which on a
    1M-value table is every page of it): a tenth of the time after a 1M-row load, and the plans of the curve,
    interpolation and index queries came out the same with either sample (measured in docs/benchmarks.md). The
    statistics then stay that coarse until autovacuum next analyses the table, with its own target."""
    if conn.dialect.name != "postgresql":
        return
    try:
        with conn.begin():
            conn.execute(text(f"SET LOCAL default_statistics_target = {ANALYZE_STATISTICS_TARGET}"))
            conn.execute(text("ANALYZE derivative_value, value_series"))
    except DBAPIError as exc:  # not the table's owner, say: the batch is committed either way
        log.warning("ANALYZE derivative_value after a large batch failed: %s", str(exc).splitlines()[0])


def rollback_batch(batch_id: int, engine: Engine | None = None) -> dict[str, Any]:
    """Undo a committed batch: its values go to the history, the values it replaced come back. Of two
    rollbacks of one batch at once, one does it and the other is a 409."""
    return retrying(f"the rollback of batch {batch_id}", lambda _n: _rollback(batch_id, engine or get_engine()))


def _rollback(batch_id: int, engine: Engine) -> dict[str, Any]:
    with engine.begin() as conn:
        now = utcnow()
        # The batch is claimed first, by a conditional UPDATE: a second rollback at once waits for the first's row
        # lock (PostgreSQL re-checks the condition on the row the first committed; SQLite's second writer waits for
        # the write lock this first write takes) and then finds the batch no longer committed.
        claimed = conn.execute(update(IngestBatch).where(IngestBatch.id == batch_id, IngestBatch.status == "committed")
                               .values(status="rolled_back", rolled_back_at=now)).rowcount
        if not claimed:
            status = conn.execute(select(IngestBatch.status).where(IngestBatch.id == batch_id)).scalar()
            if status is None:
                raise NotFound(f"no ingest batch {batch_id}",
                               [{"field": "batch", "value": batch_id, "message": "unknown"}])
            raise Conflict(f"batch {batch_id} is {status}, not committed",
                           [{"field": "batch", "value": batch_id, "message": status}])
        # its values' (configuration, source) pairs, locked before anything is read, as an ingest locks them
        pairs = conn.execute(text(
            "SELECT configuration_id, source_id FROM derivative_value WHERE batch_id = :b UNION "
            "SELECT configuration_id, source_id FROM value_history WHERE batch_id = :b OR replaced_by_batch_id = :b"),
            {"b": batch_id}).all()
        PairLocks(conn).take((int(c), int(s)) for c, s in pairs)
        later = conn.execute(text(
            "SELECT DISTINCT h.replaced_by_batch_id FROM value_history h JOIN ingest_batch b "
            "ON b.id = h.replaced_by_batch_id WHERE h.batch_id = :b AND h.reason = 'replaced' "
            "AND b.status = 'committed' AND h.replaced_by_batch_id <> :b"), {"b": batch_id}).scalars().all()
        if later:
            raise Conflict(f"values of batch {batch_id} were since replaced by batch(es) "
                           f"{', '.join(map(str, sorted(later)))}; roll those back first",
                           [{"field": "batch", "value": b, "message": "later batch replaced values"} for b in later])
        cols = ", ".join(VALUE_COLUMNS)
        dv = cast(Table, DerivativeValue.__table__)
        conn.execute(insert(ValueHistory).from_select(
            ["value_id", *VALUE_COLUMNS, "batch_id", "reason", "recorded_at"],
            select(dv.c.id, *[dv.c[c] for c in VALUE_COLUMNS], dv.c.batch_id,
                   literal("rolled_back"), literal(now, DateTime(timezone=True))).where(dv.c.batch_id == batch_id),
        ))
        moved = conn.execute(dv.delete().where(dv.c.batch_id == batch_id)).rowcount
        restored = conn.execute(text(
            f"INSERT INTO derivative_value (id, {cols}, batch_id, updated_at) "
            f"SELECT h.value_id, {', '.join('h.' + c for c in VALUE_COLUMNS)}, h.batch_id, :now "
            f"FROM value_history h WHERE h.replaced_by_batch_id = :b AND h.reason = 'replaced'"
        ).bindparams(bindparam("now", type_=DateTime(timezone=True))), {"b": batch_id, "now": now}).rowcount
        # the series the batch brought go with their last value (a series is only the index of its values)
        conn.execute(text(
            "DELETE FROM value_series WHERE id IN (SELECT h.series_id FROM value_history h WHERE h.batch_id = :b "
            "AND h.reason = 'rolled_back') AND NOT EXISTS (SELECT 1 FROM derivative_value d "
            "WHERE d.series_id = value_series.id)"), {"b": batch_id})
        store_version.bump(conn)
    return {"batch": batch_id, "status": "rolled_back", "removed": moved - restored, "restored": restored,
            "history_rows": moved}

