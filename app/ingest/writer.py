"""Bulk writers per engine: PostgreSQL binary COPY, SQLite executemany, and the set-based SQL
that checks duplicates and conflicts and applies the conflict policy on a staging table."""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from datetime import datetime
from typing import Any, cast

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
from sqlalchemy import Connection, DateTime, select, text, tuple_
from sqlalchemy.dialects import postgresql, sqlite

from app.derivatives.models import CONDITION_FIELDS, NULL_SENTINEL, OPTIONAL_INDEX, SERIES_KEY, ValueSeries
from app.ingest import pgcopy

VALUE_COLUMNS = ("series_id", "configuration_id", "source_id", "coefficient", *CONDITION_FIELDS, "axes", "value",
                 "uncertainty")
STAGING = "stg_ingest"
ROWS_PER_INSERT = 32
SERIES_PER_INSERT = 1000  # 12 parameters a row: well inside SQLite's 32,766 per statement

# a value's identity is its series and α (migration 0006); the series carries the other twelve index fields
KEY_JOIN = "d.series_id = s.series_id AND d.alpha_deg = s.alpha_deg"
# a staged value differs from the stored one at its key (NULL uncertainty equal to NULL, on both engines)
CHANGED = ("NOT (d.value = s.value AND d.axes = s.axes AND (d.uncertainty = s.uncertainty "
           "OR (d.uncertainty IS NULL AND s.uncertainty IS NULL)))")
KEY_GROUP = "s.series_id, s.alpha_deg"


def _kind(column: str, staging: bool) -> str:
    """A column's type as binary COPY sends it: the staging table holds BIGINT references, derivative_value
    INTEGER ones but for its series; its own (BIGINT) id and timestamps (microseconds) go as int8."""
    if column in ("id", "series_id", "line", "updated_at"):
        return "int8"
    if column.endswith("_id"):
        return "int8" if staging else "int4"
    return "text" if column in ("coefficient", "axes") else "float8"


_STAGING_SQL = {"int8": "BIGINT", "text": "VARCHAR(64)", "float8": "DOUBLE PRECISION"}
_ARROW = {"int4": pa.int64(), "int8": pa.int64(), "text": pa.string(), "float8": pa.float64()}


@dataclass(frozen=True)
class Encoded:
    """One chunk ready for its engine, as (statement, data) steps: one binary COPY (PostgreSQL), or for
    SQLite the 32-row INSERT with its parameter groups and the one-row INSERT for the rows left over."""

    rows: int
    steps: tuple[tuple[str, Any], ...]


class IdPool:
    """Value ids for a PostgreSQL bulk load. The sequence hands out a block of ids per nextval (1,024 since
    migration 0005) and the ingest numbers its rows itself: one sequence call per block instead of the server
    calling nextval for every row, which was 8-10% of its COPY time. A sequence never gives a value twice, so
    the ids are unique whatever else inserts meanwhile.

    The writing thread tops the pool up between chunks, holding the connection lock; the reading thread takes
    from it while it encodes a chunk, and draws on the connection itself (under the lock) only if the pool ran
    short."""

    def __init__(self, conn: Connection, lock: threading.Lock, table: str = "derivative_value"):
        self.conn = conn
        self.lock = lock
        self._mutex = threading.Lock()
        self._ids = np.empty(0, dtype=np.int64)
        self._want = 0
        self.seq = conn.execute(text("SELECT pg_get_serial_sequence(:t, 'id')"), {"t": table}).scalar_one()
        self.block = int(conn.execute(text("SELECT seqincrement FROM pg_sequence WHERE seqrelid = CAST(:s AS regclass)"),
                                      {"s": self.seq}).scalar_one())
        if self.block < 1:
            raise RuntimeError(f"{self.seq} counts down (increment {self.block}); ids need an increasing sequence")

    def top_up(self, rows: int) -> None:
        """Have at least ``rows`` ids in hand, and three chunks' worth of the largest chunk taken so far
        (call with the connection lock held)."""
        with self._mutex:
            short = max(rows, 3 * self._want) - len(self._ids)
        if short <= 0:
            return
        k = -(-short // self.block)
        starts = np.fromiter(self.conn.execute(text("SELECT nextval(CAST(:s AS regclass)) FROM generate_series(1, :k)"),
                                               {"s": self.seq, "k": k}).scalars(), dtype=np.int64, count=k)
        more = (starts[:, None] + np.arange(self.block, dtype=np.int64)).ravel()
        with self._mutex:
            self._ids = np.concatenate([self._ids, more])

    def take(self, n: int) -> np.ndarray:
        with self._mutex:
            self._want = max(self._want, n)
            if len(self._ids) >= n:
                out, self._ids = self._ids[:n], self._ids[n:]
                return out
        with self.lock:
            self.top_up(n)
        return self.take(n)


def _codes(values: np.ndarray) -> tuple[np.ndarray, int]:
    """Dense codes 0..k-1 of a column's values in a chunk (a constant column is all zeros), and k."""
    if len(values) == 0 or values.min() == values.max():
        return np.zeros(len(values), dtype=np.int64), 1
    uniq, inverse = np.unique(values, return_inverse=True)
    return inverse.astype(np.int64), len(uniq)


SeriesKey = tuple[object, ...]


def group_series(table: pa.Table) -> tuple[list[SeriesKey], np.ndarray]:
    """The distinct series of a validated chunk (their twelve fields in SERIES_KEY order, None for NULL) and the
    number of each row's series in that list. Columns are coded densely one by one and the codes combined,
    re-densified after each column, so the code stays below the row count however many columns vary."""
    n = table.num_rows
    code = np.zeros(n, dtype=np.int64)
    for c in SERIES_KEY:
        col = table.column(c)
        if col.null_count == n:
            continue
        if c == "coefficient":
            values = col.combine_chunks().dictionary_encode().indices.to_numpy(zero_copy_only=False)
        else:  # validated: no NaN, and nothing as far out as the sentinel
            values = col.fill_null(NULL_SENTINEL).to_numpy(zero_copy_only=False)
        part, k = _codes(values)
        if k > 1:
            code, _ = _codes(code * k + part)
    _, first, inverse = np.unique(code, return_index=True, return_inverse=True)
    keys = [tuple(r[c] for c in SERIES_KEY) for r in table.select(list(SERIES_KEY)).take(first).to_pylist()]
    return keys, inverse.reshape(-1)


class PairLocks:
    """PostgreSQL: one transaction-level advisory lock per (configuration, source) a write touches, so two writes
    of the same values take turns instead of inserting the same series and values in two different orders, which
    deadlocked on the series key (two ingests of the same 200,000 points, one file in reverse order,
    one answered 500 in 3 runs of 3). Every series and value belongs to one pair, so writers of different pairs
    still run side by side. The locks go when the transaction ends (PostgreSQL docs, "Advisory Locks").

    Pairs are locked in sorted order within one call. A file is read as it arrives, so a pair it reaches later is
    locked later: two multi-pair files can still wait on each other, and PostgreSQL then aborts one of them
    (deadlock_timeout, 1 s by default); the ingest retries that one with every pair of the file, as ``seen``
    records them, locked at the start in sorted order (``app.ingest.service``). SQLite needs none of this: a
    write transaction holds the database's one write lock."""

    def __init__(self, conn: Connection, seen: set[tuple[int, int]] | None = None):
        self.conn = conn
        self.pg = conn.dialect.name == "postgresql"
        self.seen = seen if seen is not None else set()
        self._held: set[tuple[int, int]] = set()

    def take(self, pairs: Iterable[tuple[int, int]]) -> None:
        """Hold the lock of each (configuration id, source id) pair, waiting for the writer that has it
        (call with the connection lock held)."""
        todo = sorted({(int(c), int(s)) for c, s in pairs} - self._held)
        self.seen.update(todo)
        if not self.pg:
            return
        for configuration_id, source_id in todo:
            self.conn.execute(text("SELECT pg_advisory_xact_lock(:c, :s)"), {"c": configuration_id, "s": source_id})
            self._held.add((configuration_id, source_id))


class SeriesIds:
    """The value_series id of every row of a chunk, and the series a file brings (migration 0006).

    A chunk's rows are grouped by their twelve series fields with numpy (dense codes per column, combined); each
    distinct series is looked up once per ingest. The first time a (configuration, source) comes up, every stored
    series of it is read at once (a query per pair, not per chunk: the reading thread then never waits for the
    connection while a chunk is being written); a series not among them is new.

    ``defer`` (the direct write): a new series is numbered here (PostgreSQL: from its sequence, like values;
    SQLite: after the largest id, as this ingest holds SQLite's one write lock) and its row waits in ``pending``
    to be written just before the first values that use it. A concurrent ingest that created the same series
    meanwhile makes that insert fail on the series key, and the ingest is redone on the staging path. Without
    ``defer`` new series are inserted at once, ON CONFLICT DO NOTHING, and read back: a concurrent ingest's
    series is then shared (PostgreSQL waits for it to end). The reading thread calls ``ids``; the database is
    used under the connection lock."""

    def __init__(self, conn: Connection, lock: threading.Lock, defer: bool, pairs: PairLocks | None = None):
        self.conn = conn
        self.lock = lock
        self.defer = defer
        self.pairs = pairs  # the ingest's locks; a writer without them (a test's hand-written rows) takes none
        self.known: dict[SeriesKey, int] = {}
        self.pending: list[dict[str, Any]] = []
        self._loaded: set[tuple[object, ...]] = set()
        pg = conn.dialect.name == "postgresql"
        self.pool = IdPool(conn, lock, "value_series") if defer and pg else None
        self._next = 0
        if defer and not pg:
            self._next = 1 + int(conn.execute(text(
                "SELECT max(coalesce((SELECT seq FROM sqlite_sequence WHERE name = 'value_series'), 0), "
                "coalesce((SELECT max(id) FROM value_series), 0))")).scalar_one())
        dialect = postgresql if pg else sqlite
        self._insert = dialect.insert(ValueSeries.__table__).on_conflict_do_nothing()  # type: ignore[attr-defined]

    def ids(self, table: pa.Table) -> np.ndarray:
        keys, inverse = group_series(table)
        self._learn(keys)
        ids = np.fromiter((self.known[key] for key in keys), dtype=np.int64, count=len(keys))
        per_row: np.ndarray = ids[inverse]
        return per_row

    def for_rows(self, rows: list[dict[str, Any]]) -> list[int]:
        """The series id of each row given as a dict with (at least) the series fields; absent fields are NULL."""
        keys = [tuple(r.get(c) for c in SERIES_KEY) for r in rows]
        self._learn(keys)
        return [self.known[key] for key in keys]

    def take_pending(self) -> list[dict[str, Any]]:
        out, self.pending = self.pending, []
        return out

    def _learn(self, keys: list[SeriesKey]) -> None:
        missing = [key for key in dict.fromkeys(keys) if key not in self.known]
        if not missing:
            return
        self._preload({(k[0], k[7]) for k in missing})  # (configuration, source)
        new = [key for key in missing if key not in self.known]
        if not new:
            return
        if not self.defer:
            self._insert_now(new)
            return
        if self.pool is not None:
            ids = self.pool.take(len(new)).tolist()
        else:
            ids = list(range(self._next, self._next + len(new)))
            self._next += len(new)
        for sid, key in zip(ids, new, strict=True):
            self.known[key] = sid
            self.pending.append({"id": sid, **dict(zip(SERIES_KEY, key, strict=True))})

    def _read(self, *where: Any) -> None:
        """Learn the ids of the stored series matching ``where`` (call with the connection lock held)."""
        vs = ValueSeries.__table__.c
        for sid, *key in self.conn.execute(select(vs.id, *[vs[c] for c in SERIES_KEY]).where(*where)):
            self.known[tuple(key)] = sid

    def _preload(self, pairs: set[tuple[object, ...]]) -> None:
        todo = sorted(pairs - self._loaded, key=repr)
        if not todo:
            return
        vs = ValueSeries.__table__.c
        with self.lock:
            if self.pairs is not None:  # before the read: a writer of the same pair has committed or rolled back
                self.pairs.take(cast(list[tuple[int, int]], todo))
            self._read(tuple_(vs.configuration_id, vs.source_id).in_(todo))
        self._loaded.update(todo)

    def _insert_now(self, keys: list[SeriesKey]) -> None:
        rows = [dict(zip(SERIES_KEY, key, strict=True)) for key in keys]
        vs = ValueSeries.__table__.c
        lead = {c: list({r[c] for r in rows}) for c in ("configuration_id", "source_id", "coefficient", "mach")}
        with self.lock:
            for i in range(0, len(rows), SERIES_PER_INSERT):
                self.conn.execute(self._insert, rows[i:i + SERIES_PER_INSERT])
            # read back (ours, or a concurrent ingest's): every series sharing their leading fields, matched exactly
            self._read(*[vs[c].in_(v) for c, v in lead.items()])
        lost = [key for key in keys if key not in self.known]
        if lost:  # cannot happen short of a bug: the insert above made every one of them exist
            raise RuntimeError(f"value_series rows not found after insert: {lost[:3]}")


def _sql_text(value: str) -> str:
    """A string as an SQL literal (quotes doubled)."""
    return "'" + value.replace("'", "''") + "'"


def _pylist(col: pa.ChunkedArray) -> list[Any]:
    """A column as Python objects: through numpy when it has no NULLs (several times faster than to_pylist)."""
    if col.null_count == 0 and pa.types.is_primitive(col.type):
        out: list[Any] = col.to_numpy().tolist()
        return out
    rows: list[Any] = col.to_pylist()
    return rows


def _grouped(statement: Callable[[int], str], columns: list[pa.ChunkedArray]) -> tuple[tuple[str, Any], ...]:
    """Executemany steps for SQLite: ROWS_PER_INSERT rows per statement (one VM run and one GIL hand-over per 32
    rows instead of per row; SQLite's own per-statement limit is 32,766 parameters), then one-row statements
    for the rows left over. ``statement`` gives the INSERT for a number of rows."""
    n = len(columns[0]) if columns else 0
    flat = np.empty((n, len(columns)), dtype=object)
    for j, col in enumerate(columns):
        flat[:, j] = _pylist(col)
    m = n // ROWS_PER_INSERT * ROWS_PER_INSERT
    return ((statement(ROWS_PER_INSERT), flat[:m].reshape(-1, ROWS_PER_INSERT * len(columns)).tolist()),
            (statement(1), flat[m:].tolist()))


class BulkWriter:
    """Writes validated Arrow tables into ``derivative_value`` (direct) or the staging table. ``lock`` guards the
    connection, which the reading thread shares (slug lookups, value ids)."""

    def __init__(self, conn: Connection, batch_id: int | None, now: datetime, staging: bool,
                 lock: threading.Lock, chunk_rows: int, pairs: set[tuple[int, int]] | None = None):
        """``pairs``: the (configuration, source) pairs an earlier attempt at the same file met, locked here at
        once in sorted order; the pairs this attempt meets are added to it."""
        self.conn = conn
        self.batch_id = batch_id
        self.now = now
        self.staging = staging
        self.pg = conn.dialect.name == "postgresql"
        self.rows = 0
        locks = PairLocks(conn, pairs)
        locks.take(sorted(locks.seen))
        self.series = SeriesIds(conn, lock, defer=not staging, pairs=locks)
        self.ids: IdPool | None = None
        if self.pg and not staging:
            self.ids = IdPool(conn, lock)
            self.ids.top_up(3 * chunk_rows)
        if staging:
            self._create_staging()
        dt_type = conn.dialect.type_descriptor(DateTime(timezone=True))
        proc = dt_type.bind_processor(conn.dialect)
        self.now_db: Any = proc(now) if proc else now

    def _create_staging(self) -> None:
        cols = ", ".join(f"{c} {_STAGING_SQL[_kind(c, staging=True)]}" for c in VALUE_COLUMNS)
        self.conn.execute(text(f"DROP TABLE IF EXISTS {STAGING}"))
        self.conn.execute(text(f"CREATE TEMPORARY TABLE {STAGING} (line BIGINT NOT NULL, {cols})"))

    @property
    def target(self) -> tuple[str, tuple[str, ...]]:
        if self.staging:
            return STAGING, ("line", *VALUE_COLUMNS)
        if self.ids is not None:
            return "derivative_value", ("id", *VALUE_COLUMNS, "batch_id", "updated_at")
        return "derivative_value", (*VALUE_COLUMNS, "batch_id", "updated_at")

    def encode(self, table: pa.Table) -> Encoded:
        """The chunk in the form its engine takes, with its series ids (runs on the ingest's reading thread; it uses
        the database, under the lock, only for series and value ids it does not hold yet)."""
        name, cols = self.target
        table = table.append_column("series_id", pa.array(self.series.ids(table)))
        # an optional column that is empty in the whole chunk is left to its NULL default: binding or copying
        # seven NULLs per row cost a third of SQLite's insert time
        cols = tuple(c for c in cols if c not in OPTIONAL_INDEX or table.column(c).null_count < table.num_rows)
        n = table.num_rows
        if self.pg:
            if self.ids is not None:
                table = table.append_column("id", pa.array(self.ids.take(n)))
            if not self.staging:
                table = table.append_column("batch_id", pa.array(np.full(n, self.batch_id, dtype=np.int64)))
                table = table.append_column("updated_at", pa.array(np.full(n, pgcopy.timestamptz(self.now))))
            kinds = {c: _kind(c, self.staging) for c in cols}
            return Encoded(n, (*self._new_series(), (f"COPY {name} ({', '.join(cols)}) FROM STDIN (FORMAT binary)",
                                                     pgcopy.encode(table, kinds))))
        if not self.staging:
            return Encoded(n, (*self._new_series(), *self._sqlite_direct(table)))
        one = "(" + ", ".join("?" for _ in cols) + ")"

        def staged(rows: int) -> str:
            return f"INSERT INTO {name} ({', '.join(cols)}) VALUES {', '.join([one] * rows)}"

        return Encoded(n, (*self._new_series(), *_grouped(staged, [table.column(c) for c in cols])))

    def _sqlite_direct(self, table: pa.Table) -> tuple[tuple[str, Any], ...]:
        """SQLite's direct write: each row binds only what is its own (series id, α, value, uncertainty, and
        its axes if they vary in the chunk); the series fields every value keeps a copy of are read from the
        series row, written just before, by one rowid lookup inside SQLite. A third of the parameters of a
        full row, bound under the GIL, and the rest copied in C (1M rows: 2.6 → 1.6 s of inserts)."""
        bound = ["series_id", "alpha_deg", "value"]
        sel = {"series_id": "s.id", "alpha_deg": "v.column2", "value": "v.column3",
               "batch_id": str(int(self.batch_id or 0)), "updated_at": _sql_text(str(self.now_db))}

        def bind(c: str) -> None:
            bound.append(c)
            sel[c] = f"v.column{len(bound)}"

        if table.column("uncertainty").null_count == table.num_rows:
            sel["uncertainty"] = "NULL"
        else:
            bind("uncertainty")
        axes = pc.unique(table.column("axes"))
        if len(axes) == 1:  # one axis system in the whole chunk: a constant of the statement
            sel["axes"] = _sql_text(str(axes[0].as_py()))
        else:
            bind("axes")
        cols = ("series_id", "configuration_id", "source_id", "coefficient", *CONDITION_FIELDS, "axes", "value",
                "uncertainty", "batch_id", "updated_at")
        exprs = ", ".join(sel.get(c, f"s.{c}") for c in cols)
        one = "(" + ", ".join("?" for _ in bound) + ")"

        def statement(rows: int) -> str:
            return (f"INSERT INTO derivative_value ({', '.join(cols)}) SELECT {exprs} FROM (VALUES "
                    f"{', '.join([one] * rows)}) AS v JOIN value_series s ON s.id = v.column1")

        return _grouped(statement, [table.column(c) for c in bound])

    def _new_series(self) -> tuple[tuple[str, Any], ...]:
        """The step writing the series this chunk is the first to use (none without ``defer``)."""
        rows = self.series.take_pending()
        if not rows:
            return ()
        cols = ("id", *SERIES_KEY)
        if self.pg:
            kinds = {c: _kind(c, staging=False) for c in cols}
            table = pa.table({c: pa.array([r[c] for r in rows], _ARROW[kinds[c]]) for c in cols})
            return ((f"COPY value_series ({', '.join(cols)}) FROM STDIN (FORMAT binary)", pgcopy.encode(table, kinds)),)
        return ((f"INSERT INTO value_series ({', '.join(cols)}) VALUES ({', '.join('?' * len(cols))})",
                 [tuple(r[c] for c in cols) for r in rows]),)

    def send(self, enc: Encoded) -> None:
        """Write one encoded chunk on this writer's connection (the caller holds the connection lock)."""
        if enc.rows == 0:
            return
        raw: Any = self.conn.connection.driver_connection
        for statement, data in enc.steps:
            if self.pg:
                with raw.cursor() as cur, cur.copy(statement) as cp:
                    cp.write(data)
            elif data:
                cur = raw.cursor()
                try:
                    cur.executemany(statement, data)
                finally:
                    cur.close()
        self.rows += enc.rows
        for pool in (self.ids, self.series.pool):
            if pool is not None:
                pool.top_up(0)

    # -- staging-table checks ----------------------------------------------------------
    def duplicates(self, limit: int) -> tuple[int, list[dict[str, Any]]]:
        sql = (f"SELECT min(s.line) AS first, max(s.line) AS last, count(*) AS n, min(s.coefficient) AS coef "
               f"FROM {STAGING} s GROUP BY {KEY_GROUP} HAVING count(*) > 1 ORDER BY first")
        rows = self.conn.execute(text(sql)).all()
        errs = [{"line": int(r.last), "column": "coefficient", "value": r.coef,
                 "message": f"duplicate index: same {r.coef} index as line {int(r.first)}"
                            + (f" ({int(r.n)} rows in all)" if r.n > 2 else "")} for r in rows[:limit]]
        return len(rows), errs

    def conflicts(self, limit: int) -> tuple[int, list[dict[str, Any]]]:
        total = self.conn.execute(text(f"SELECT count(*) FROM {STAGING} s JOIN derivative_value d ON {KEY_JOIN}")).scalar_one()
        rows = self.conn.execute(text(
            f"SELECT s.line, s.coefficient, s.value AS new, d.value AS old, d.batch_id FROM {STAGING} s "
            f"JOIN derivative_value d ON {KEY_JOIN} ORDER BY s.line LIMIT :lim"), {"lim": limit}).all()
        errs = [{"line": int(r.line), "column": "value", "value": r.new,
                 "message": f"conflicts with the stored {r.coefficient} = {r.old!r} (batch {r.batch_id}); "
                            f"use on_conflict=replace or skip"} for r in rows]
        return int(total), errs

    def apply(self, policy: str) -> dict[str, int]:
        """Move staging rows into the store under ``policy``; returns counts."""
        params = {"b": self.batch_id, "now": self.now_db}
        replaced = 0
        cols = ", ".join(VALUE_COLUMNS)
        if policy == "replace":  # a value sent again unchanged stays as it is: no history, not counted replaced
            replaced = self.conn.execute(text(
                f"INSERT INTO value_history (value_id, {cols}, batch_id, replaced_by_batch_id, reason, recorded_at) "
                f"SELECT d.id, {', '.join('d.' + c for c in VALUE_COLUMNS)}, d.batch_id, :b, 'replaced', :now "
                f"FROM derivative_value d JOIN {STAGING} s ON {KEY_JOIN} WHERE {CHANGED}"), params).rowcount
            changed = CHANGED.replace("d.", "derivative_value.")
            self.conn.execute(text(
                f"UPDATE derivative_value SET value = s.value, uncertainty = s.uncertainty, axes = s.axes, "
                f"batch_id = :b, updated_at = :now FROM {STAGING} s "
                f"WHERE {KEY_JOIN.replace('d.', 'derivative_value.')} AND {changed}"), params)
        inserted = self.conn.execute(text(
            f"INSERT INTO derivative_value ({cols}, batch_id, updated_at) "
            f"SELECT {', '.join('s.' + c for c in VALUE_COLUMNS)}, :b, :now FROM {STAGING} s "
            f"WHERE NOT EXISTS (SELECT 1 FROM derivative_value d WHERE {KEY_JOIN})"), params).rowcount
        total = self.conn.execute(text(f"SELECT count(*) FROM {STAGING}")).scalar_one()
        self.conn.execute(text(f"DROP TABLE {STAGING}"))
        return {"inserted": inserted, "replaced": replaced, "skipped": int(total) - inserted - replaced}
