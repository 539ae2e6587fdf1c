"""Ingestion: validate every row, write in one transaction or not at all (batch rollback: ``app.ingest.rollback``)."""

from __future__ import annotations

import hashlib
import json
import logging
import sqlite3
import threading
import time
from collections.abc import Callable
from contextlib import closing
from dataclasses import dataclass, field
from datetime import datetime
from typing import Any, BinaryIO, cast

from sqlalchemy import ColumnElement, Connection, Engine, Table, and_, insert, select, text, update
from sqlalchemy.exc import DBAPIError, IntegrityError

import app.derivatives.suspects as suspects  # the per-series checks after the write
from app import store_version
from app.config import get_settings
from app.configurations.models import Configuration
from app.db import get_engine
from app.derivatives.models import DerivativeValue, IngestBatch, ValueSeries
from app.ingest.cells import ErrorCollector
from app.ingest.chunks import ChunkSource, CsvSource, ParquetSource, Pipeline, RowsSource
from app.ingest.header import HeaderCheck, check_header, detect_shape
from app.ingest.options import IngestOptions
from app.ingest.pacing import pacer
from app.ingest.reader import is_parquet, sha256_of
from app.ingest.report import IngestReport
from app.ingest.retry import is_transient, is_unique_violation, retrying
from app.ingest.rollback import rollback_batch as rollback_batch  # the service's other door
from app.ingest.validate import ChunkValidator
from app.ingest.writer import BulkWriter
from app.sources.models import Source
from app.timeutil import utcnow

log = logging.getLogger("stabdb.ingest")
ANALYZE_AFTER_ROWS = 50_000  # a batch this large changes the table enough to re-plan its lookups
ANALYZE_STATISTICS_TARGET = 10  # PostgreSQL samples 300 rows per unit of target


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
    source: ChunkSource
    if is_parquet(fh):
        source = ParquetSource(fh, settings.ingest_chunk_rows)
        kind = "parquet" if kind == "csv" else kind
    else:
        source = CsvSource(fh, settings.ingest_chunk_rows)
    return _ingest(source, file_name, sha, opts, created_by, kind, engine or get_engine(), progress)


Prepare = Callable[[Connection], None]


def ingest_rows(rows: list[dict[str, Any]], file_name: str, opts: IngestOptions, *, created_by: str = "",
                kind: str = "api", engine: Engine | None = None, sha256: str | None = None,
                lines: list[int] | None = None, prepare: Prepare | None = None) -> IngestReport:
    """Ingest values given as dicts with the long-shape column names (item n = line n unless ``lines`` gives
    each row's line in the file it came from), handed to the validator as typed columns, numbers as float64 as
    the Parquet reader hands them (``app.ingest.chunks.rows_table``). ``prepare`` runs first inside the write
    transaction (an importer creates the configuration and source there, so a rejected file leaves nothing
    behind)."""
    opts.check()
    sha = sha256 or hashlib.sha256(json.dumps(rows, sort_keys=True, default=str).encode()).hexdigest()
    return _ingest(RowsSource(rows, lines), file_name, sha, opts, created_by, kind, engine or get_engine(), None,
                   prepare)


def _by_line(e: dict[str, Any]) -> tuple[int, str]:
    return e.get("line") or 0, e.get("column") or ""


@dataclass
class _Job:
    """One ingest: what its attempts share, and the one place its report is made, once, in its final form."""

    source: ChunkSource
    file_name: str
    opts: IngestOptions
    created_by: str
    kind: str
    engine: Engine
    header: HeaderCheck
    t0: float
    sha256: str  # "" until known: ``later`` gives it once the file is read (a file still arriving)
    later: Callable[[], str] | None
    prepare: Prepare | None = None
    pairs: set[tuple[int, int]] = field(default_factory=set)  # (configuration, source) pairs met, locked by a retry

    def report(self, status: str, errors: list[dict[str, Any]] | None = None, total: int = 0, *, message: str = "",
               note: str = "",
               batch: int | None = None, rows_total: int = 0, counts: dict[str, int] | None = None,
               found: list[dict[str, Any]] | None = None) -> IngestReport:
        listed = sorted(errors or [], key=_by_line)
        if total and not message:
            first = listed[0]
            where = f"line {first.get('line')}" + (f", column {first['column']}" if first.get("column") else "")
            message = f"{total} error(s); nothing was written. First: {where}: {first['message']}"
        n = counts or {}
        return IngestReport(status=status, file_name=self.file_name, sha256=self.sha256,
                            shape=detect_shape(self.source.columns), batch=batch, rows_total=rows_total,
                            inserted=n.get("inserted", 0), replaced=n.get("replaced", 0), skipped=n.get("skipped", 0),
                            error_count=total, errors=listed, on_conflict=self.opts.on_conflict,
                            elapsed_s=round(time.perf_counter() - self.t0, 4), message=message + note,
                            suspects=found or [])

    def already(self, prior: int) -> IngestReport:
        return self.report("already_ingested", batch=prior,
                           message=f"this file (sha256 {self.sha256[:12]}…) is already ingested as batch {prior}")


def _ingest(source: ChunkSource, file_name: str, sha: str | Callable[[], str], opts: IngestOptions,
            created_by: str, kind: str, engine: Engine, progress: Callable[[int], None] | None,
            prepare: Prepare | None = None) -> IngestReport:
    """``sha`` as a function: the hash is known only once the file is read (the report of a file refused at its
    header then has sha256 "", for the caller to fill in)."""
    t0 = time.perf_counter()
    header = check_header(source.columns, detect_shape(source.columns), opts.with_directives(source.directives),
                          source.header_line)
    job = _Job(source, file_name, opts, created_by, kind, engine, header, t0, sha if isinstance(sha, str) else "",
               None if isinstance(sha, str) else sha, prepare)
    if not header.rows_checkable:
        return job.report("rejected", header.errors, len(header.errors),
                          note=" (the rows were not checked: they cannot be until the header is fixed)")
    staging = opts.dry_run or opts.on_conflict != "reject" or bool(header.errors)

    def attempt(n: int) -> IngestReport:
        # a retry (a deadlock or lock-timeout victim) runs the whole file again from its start
        try:
            return _run(job, staging, progress if n == 1 else None)
        except _Recheck:
            pass
        except Exception as exc:
            if staging or not (isinstance(exc, (IntegrityError, sqlite3.IntegrityError)) or is_unique_violation(exc)):
                raise
        # Optimistic direct write hit the unique index, or found errors: redo on a staging table to list every
        # error, duplicate and conflict by line at once (nothing from the first attempt was committed).
        return _run(job, True, None)

    return retrying(f"the ingest of {file_name!r}", attempt)


class _Recheck(Exception):
    """A direct write met an error: it stops there, and the file is checked again on a staging table, which
    keeps checking past errors (a clean file is read once; only a refused one twice)."""


@dataclass
class _Written:
    """What one attempt's pass over the rows left: its errors, its writer, the slugs it looked up and the sums
    of its sweeps."""

    errors: ErrorCollector
    writer: BulkWriter
    configs: _Resolver
    sources: _Resolver
    sweeps: suspects.SweepStats
    rows_total: int

    def suspects(self, conn: Connection, batch_id: int) -> list[dict[str, Any]]:
        """The series of the batch the checks flag (app.derivatives.suspects), of the slugs the rows named."""
        return suspects.check_batch(conn, batch_id, self.configs.cache.values(), self.sources.cache.values(),
                                    self.sweeps)

    def refused(self, on_conflict: str) -> tuple[list[dict[str, Any]], int] | None:
        """The errors (the first ``cap``) and their count, when there are any: the rows' own, then (on the staging
        table) every duplicate and conflict of the rows without errors, in the same report."""
        errors, staged = self.errors, self.writer.staging
        if not (errors.total or staged):
            return None
        n_dup, dups = self.writer.duplicates(errors.cap)
        n_conf, confs = (0, []) if on_conflict != "reject" else self.writer.conflicts(errors.cap)
        if errors.total:
            return sorted([*errors.items, *dups, *confs], key=_by_line)[:errors.cap], errors.total + n_dup + n_conf
        if n_dup or n_conf:
            return (dups + confs)[:errors.cap], n_dup + n_conf
        return None


def _open_batch(conn: Connection, job: _Job, now: datetime) -> int:
    """The batch row comes first: on SQLite that write takes the one write lock (waiting busy_timeout for it)
    before anything is read; a read first would pin a snapshot that a writer committing meanwhile makes stale,
    and the first write then fails at once with "database is locked" (SQLITE_BUSY_SNAPSHOT, sqlite.org/wal.html).
    A dry run writes its batch row too, inside the transaction it rolls back."""
    return int(conn.execute(insert(IngestBatch).values(
        file_name=job.file_name[:255], sha256=job.sha256, kind=job.kind, status="committed",
        on_conflict=job.opts.on_conflict, created_at=now, created_by=job.created_by[:200], notes="",
        rows_total=0, rows_inserted=0, rows_replaced=0, rows_skipped=0,
    ).returning(IngestBatch.id)).scalar_one())


def _write(conn: Connection, job: _Job, batch_id: int, now: datetime, staging: bool,
           progress: Callable[[int], None] | None) -> _Written:
    """Every chunk read, validated and written, to the store or (``staging``) the staging table. The header's
    errors are listed with the rows' and its unknown columns left out of the checks. A direct (not staging)
    write raises ``_Recheck`` at its first error."""
    settings = get_settings()
    errors = ErrorCollector(cap=settings.error_list_cap)
    columns, drop = job.source.columns, frozenset[int]()
    if job.header.errors:
        for e in job.header.errors:
            errors.add(e["line"], e["column"], e["value"], e["message"])
        drop = job.header.drop
        columns = [c for i, c in enumerate(columns) if i not in drop]
    db_lock = threading.Lock()  # the reading thread resolves slugs on the connection the writes use
    configs, sources = _Resolver(conn, Configuration, db_lock), _Resolver(conn, Source, db_lock)
    validator = ChunkValidator(columns, job.opts, configs, sources, errors, job.source.directives)
    writer = BulkWriter(conn, batch_id, now, staging=staging, lock=db_lock, chunk_rows=settings.ingest_chunk_rows,
                        pairs=job.pairs)
    sweeps = suspects.SweepStats()
    pace = pacer(conn, settings.ingest_duty, settings.ingest_busy_cores)
    total_rows = 0
    pipeline = Pipeline(validator, writer, sweeps, staging, drop)
    try:
        with closing(pipeline.run(job.source.chunks())) as chunks:
            for n, encoded in chunks:
                total_rows += n
                if errors.total and not staging:
                    raise _Recheck
                if encoded is not None:
                    started = time.monotonic()
                    with db_lock:
                        writer.send(encoded)
                    pace.after_batch(time.monotonic() - started)
                if progress:
                    progress(n)
    except Exception as exc:
        # the reading thread lost its lock wait as a deadlock victim while this one wrote: the write then failed
        # on the aborted transaction ("current transaction is aborted"), and the deadlock is what to retry
        if pipeline.failed is not None and pipeline.failed is not exc and is_transient(pipeline.failed):
            raise pipeline.failed from exc
        raise
    if pace.pauses:
        log.info("the ingest paused %d times (%.1f s in all) for the work beside it", pace.pauses, pace.paused_s)
    return _Written(errors, writer, configs, sources, sweeps, writer.rows if errors.total == 0 else total_rows)


def _run(job: _Job, staging: bool, progress: Callable[[int], None] | None) -> IngestReport:
    """One attempt in one transaction. A file whose hash is known only once it is all read (``job.later``) is
    checked against the batches already ingested after its rows are sent (and they are rolled back if it is
    one of them). ``job.pairs``: the (configuration, source) pairs an earlier attempt met (``PairLocks``)."""
    opts = job.opts
    check_prior = not opts.dry_run and opts.on_conflict == "reject"
    later = None if job.sha256 else job.later
    with job.engine.connect() as conn:
        with conn.begin() as tx:
            now = utcnow()
            batch_id = _open_batch(conn, job, now)
            if check_prior and later is None and (prior := _prior_batch(conn, job.sha256, batch_id)) is not None:
                tx.rollback()
                return job.already(prior)
            if job.prepare is not None:
                job.prepare(conn)
            w = _write(conn, job, batch_id, now, staging, progress)
            if later is not None:
                job.sha256 = later()
                if check_prior and (prior := _prior_batch(conn, job.sha256, batch_id)) is not None:
                    tx.rollback()
                    return job.already(prior)
            refused = w.refused(opts.on_conflict)
            if refused is not None:
                tx.rollback()
                return job.report("rejected", *refused, rows_total=w.rows_total)
            counts = w.writer.apply(opts.on_conflict) if staging else {"inserted": w.writer.rows, "replaced": 0,
                                                                       "skipped": 0}
            mach_free = opts.with_directives(job.source.directives).mach_independent  # or `# mach = independent`
            if mach_free and (wrong := _mark_mach_independent(conn, batch_id, mach_free)) is not None:
                tx.rollback()
                return job.report("rejected", [{"line": None, "column": "mach", "value": wrong[1], "message":
                                                f"{wrong[0]}: a Mach-independent table is stored once, at mach 0 "
                                                "(`# mach = independent`)"}], 1, rows_total=w.rows_total, counts=counts)
            if opts.dry_run:
                found = [{**s, "id": None, "batch": None} for s in w.suspects(conn, batch_id)]  # rolled back with it
                tx.rollback()
                return job.report("dry_run", message="dry run: nothing was written", rows_total=w.rows_total,
                                  counts=counts, found=found)
            conn.execute(update(IngestBatch).where(IngestBatch.id == batch_id).values(
                sha256=job.sha256, rows_total=w.rows_total, rows_inserted=counts["inserted"],
                rows_replaced=counts["replaced"], rows_skipped=counts["skipped"]))
            # per series, after the rows are written, of the configurations and sources the rows named
            found = w.suspects(conn, batch_id)
            store_version.bump(conn)
        if counts["inserted"] + counts["replaced"] >= ANALYZE_AFTER_ROWS:
            _analyze(conn)
        message = (f"batch {batch_id}: {counts['inserted']} inserted, {counts['replaced']} replaced, "
                   f"{counts['skipped']} skipped") + (f"; {len(found)} suspect series flagged (see suspects)"
                                                      if found else "")
        return job.report("committed", message=message, batch=batch_id, rows_total=w.rows_total, counts=counts,
                          found=found)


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


def _analyze(conn: Connection) -> None:
    """PostgreSQL: refresh derivative_value's planner statistics after a large batch. Until autovacuum gets to
    it (a minute or more), the planner would plan every lookup for the table as it was before the load, and
    lookups right after a bulk load were measurably slower (docs/benchmarks_history.md, Session 4, "Query API again").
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
