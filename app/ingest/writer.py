"""Bulk writers per engine: PostgreSQL binary COPY, SQLite executemany, and the set-based SQL
that checks duplicates and conflicts and applies the conflict policy on a staging table."""

from __future__ import annotations

import threading
from dataclasses import dataclass
from datetime import datetime
from typing import Any

import numpy as np
import pyarrow as pa
from sqlalchemy import Connection, DateTime, text

from app.derivatives.models import NULL_SENTINEL_SQL, OPTIONAL_INDEX
from app.ingest import pgcopy

VALUE_COLUMNS = ("configuration_id", "source_id", "coefficient", "mach", "alpha_deg", "beta_deg",
                 *OPTIONAL_INDEX, "axes", "value", "uncertainty")
STAGING = "stg_ingest"
ROWS_PER_INSERT = 32


def _k(alias: str, col: str) -> str:
    return f"coalesce({alias}.{col}, {NULL_SENTINEL_SQL})" if col in OPTIONAL_INDEX else f"{alias}.{col}"


KEY_COLUMNS = ("configuration_id", "coefficient", "mach", "beta_deg", "offset_x", "offset_y", "offset_z",
               "source_id", "alpha_deg", "delta_deg", "k", "amplitude_deg", "reynolds")
KEY_JOIN = " AND ".join(f"{_k('d', c)} = {_k('s', c)}" for c in KEY_COLUMNS)
KEY_GROUP = ", ".join(_k("s", c) for c in KEY_COLUMNS)


def _kind(column: str, staging: bool) -> str:
    """A column's type as binary COPY sends it: the staging table holds BIGINT references, derivative_value
    INTEGER ones; its own (BIGINT) id and timestamps (microseconds) go as int8."""
    if column in ("id", "line", "updated_at"):
        return "int8"
    if column.endswith("_id"):
        return "int8" if staging else "int4"
    return "text" if column in ("coefficient", "axes") else "float8"


_STAGING_SQL = {"int8": "BIGINT", "text": "VARCHAR(64)", "float8": "DOUBLE PRECISION"}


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

    def __init__(self, conn: Connection, lock: threading.Lock):
        self.conn = conn
        self.lock = lock
        self._mutex = threading.Lock()
        self._ids = np.empty(0, dtype=np.int64)
        self._want = 0
        self.seq = conn.execute(text("SELECT pg_get_serial_sequence('derivative_value', 'id')")).scalar_one()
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


class BulkWriter:
    """Writes validated Arrow tables into ``derivative_value`` (direct) or the staging table. ``lock`` guards the
    connection, which the reading thread shares (slug lookups, value ids)."""

    def __init__(self, conn: Connection, batch_id: int | None, now: datetime, staging: bool,
                 lock: threading.Lock, chunk_rows: int):
        self.conn = conn
        self.batch_id = batch_id
        self.now = now
        self.staging = staging
        self.pg = conn.dialect.name == "postgresql"
        self.rows = 0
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
        """The chunk in the form its engine takes (no database access: runs on the ingest's reading thread)."""
        name, cols = self.target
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
            return Encoded(n, ((f"COPY {name} ({', '.join(cols)}) FROM STDIN (FORMAT binary)",
                                pgcopy.encode(table, kinds)),))
        # the batch's own id and timestamp are constants of the statement, not parameters of every row
        literal = {} if self.staging else {"batch_id": str(int(self.batch_id or 0)),
                                           "updated_at": "'" + str(self.now_db).replace("'", "''") + "'"}
        one = "(" + ", ".join(literal.get(c, "?") for c in cols) + ")"
        insert = f"INSERT INTO {name} ({', '.join(cols)}) VALUES "
        bound = [c for c in cols if c not in literal]
        # ROWS_PER_INSERT rows per statement: one VM run and one GIL hand-over per 32 rows instead of per row
        # (SQLite's own per-statement limit is 32,766 parameters; 32 rows bind at most 32 × 18)
        flat = np.empty((n, len(bound)), dtype=object)
        for j, c in enumerate(bound):
            flat[:, j] = np.array(table.column(c).to_pylist(), dtype=object)
        m = n // ROWS_PER_INSERT * ROWS_PER_INSERT
        groups = flat[:m].reshape(-1, ROWS_PER_INSERT * len(bound)).tolist()
        return Encoded(n, ((insert + ", ".join([one] * ROWS_PER_INSERT), groups), (insert + one, flat[m:].tolist())))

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
        if self.ids is not None:
            self.ids.top_up(0)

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
        if policy == "replace":
            replaced = self.conn.execute(text(
                f"INSERT INTO value_history (value_id, {cols}, batch_id, replaced_by_batch_id, reason, recorded_at) "
                f"SELECT d.id, {', '.join('d.' + c for c in VALUE_COLUMNS)}, d.batch_id, :b, 'replaced', :now "
                f"FROM derivative_value d JOIN {STAGING} s ON {KEY_JOIN}"), params).rowcount
            self.conn.execute(text(
                f"UPDATE derivative_value SET value = s.value, uncertainty = s.uncertainty, axes = s.axes, "
                f"batch_id = :b, updated_at = :now FROM {STAGING} s "
                f"WHERE {KEY_JOIN.replace('d.', 'derivative_value.')}"), params)
        inserted = self.conn.execute(text(
            f"INSERT INTO derivative_value ({cols}, batch_id, updated_at) "
            f"SELECT {', '.join('s.' + c for c in VALUE_COLUMNS)}, :b, :now FROM {STAGING} s "
            f"WHERE NOT EXISTS (SELECT 1 FROM derivative_value d WHERE {KEY_JOIN})"), params).rowcount
        total = self.conn.execute(text(f"SELECT count(*) FROM {STAGING}")).scalar_one()
        self.conn.execute(text(f"DROP TABLE {STAGING}"))
        return {"inserted": inserted, "replaced": replaced, "skipped": int(total) - inserted - replaced}
