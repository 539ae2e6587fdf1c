"""The value_series of a chunk's rows (migration 0006), the value ids of a PostgreSQL bulk load, and the
per-(configuration, source) locks every write takes."""

from __future__ import annotations

import threading
from collections.abc import Iterable
from typing import Any, cast

import numpy as np
import pyarrow as pa
from sqlalchemy import Connection, select, text, tuple_
from sqlalchemy.dialects import postgresql, sqlite

from app.derivatives.models import NULL_SENTINEL, SERIES_KEY, ValueSeries

SERIES_PER_INSERT = 1000  # 12 parameters a row: well inside SQLite's 32,766 per statement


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
