"""Bulk writers per engine: PostgreSQL binary COPY, SQLite executemany, and the set-based SQL
that checks duplicates and conflicts and applies the conflict policy on a staging table."""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from datetime import datetime
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
from sqlalchemy import Connection, DateTime, text

from app.derivatives.models import CONDITION_FIELDS, OPTIONAL_INDEX, SERIES_KEY
from app.ingest import pgcopy
from app.ingest.series import IdPool, PairLocks, SeriesIds

VALUE_COLUMNS = ("series_id", "configuration_id", "source_id", "coefficient", *CONDITION_FIELDS, "axes", "value",
                 "uncertainty")
STAGING = "stg_ingest"
ROWS_PER_INSERT = 32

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
        full row, bound under the GIL, and the rest copied in C (bench/ingest_bench.py measured it)."""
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
