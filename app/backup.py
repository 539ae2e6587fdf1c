"""Whole-store dump and restore: JSON Lines, every table, every row, ids kept; lossless on both engines.

Line 1 is a header (format, version, the store's schema revision, its tables in foreign-key order); then one
``{"t": table, "r": row}`` per row in that order; the last line is a trailer with the row count of every table,
so a truncated dump is refused. Floats go through ``repr`` (JSON) and come back bit for bit; datetimes as
ISO 8601 with their offset. Restore runs in one transaction into an empty store.

The format has been the same (version 1) since the first dump, at schema revision 0002. A dump holds the tables
and columns of its revision: the exporter reads what the store has, so a store not yet upgraded can be dumped by
this StabDB too. A dump from an earlier revision is restored by taking the empty store down to that revision,
loading the rows there and running the migrations up again, all in the one transaction: the same upgrade an
existing store goes through (docs/upgrades.md). A dump from a later revision, or one this StabDB does not know,
is refused naming both revisions.
"""

from __future__ import annotations

import json
import warnings
from collections.abc import Iterator
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import IO, Any

from sqlalchemy import Column, Connection, DateTime, Engine, MetaData, Table, func, insert, inspect, select, text

from app import models, revisions, store_version
from app.errors import Conflict, Invalid

FORMAT = "stabdb-dump"
VERSION = 1
BATCH = 5000


@dataclass(frozen=True)
class Restored:
    counts: dict[str, int]  # rows per table, as the dump held them
    revision: str  # the store's schema revision, before and after
    dump_revision: str  # the dump's; a different one was upgraded to ``revision`` on the way in


def _tables(conn: Connection) -> list[Table]:
    """The models' tables as this store has them, parents first: all of them at the head revision; at an earlier one
    (a store not yet upgraded, or an empty one taken down to a dump's revision) those it has, with the columns it
    has, typed as the models type them, in the order of the foreign keys it has (before 0004 derivative_value
    referenced its batch and source). store_version is bookkeeping for caches, not data: a restore bumps it."""
    tables = {t.name: t for t in models.metadata.sorted_tables if t.name != "store_version"}
    if revisions.current(conn) in ("", revisions.head()):
        return list(tables.values())
    stored = MetaData()
    with warnings.catch_warnings():  # SQLite's expression indexes are not reflected; only columns and keys are read
        warnings.simplefilter("ignore")
        stored.reflect(conn, only=[n for n in inspect(conn).get_table_names() if n in tables])
    return [Table(t.name, MetaData(), *[Column(c.name, c.type, primary_key=c.primary_key)
                                        for c in tables[t.name].columns if c.name in t.columns])
            for t in stored.sorted_tables]


def _encode(table: Table, row: Any) -> dict[str, Any]:
    out = {}
    for col in table.columns:
        v = getattr(row, col.name)
        if isinstance(v, datetime):  # the store keeps UTC; SQLite hands it back without the offset
            v = (v if v.tzinfo else v.replace(tzinfo=UTC)).astimezone(UTC).isoformat()
        out[col.name] = v
    return out


def dump(engine: Engine, fh: IO[str]) -> dict[str, int]:
    """Write the whole store to ``fh``; returns the row count per table. One read transaction (a consistent
    snapshot on PostgreSQL, REPEATABLE READ)."""
    counts: dict[str, int] = {}
    with engine.connect() as conn:
        if engine.dialect.name == "postgresql":
            conn.execute(text("SET TRANSACTION ISOLATION LEVEL REPEATABLE READ READ ONLY"))
        tables = _tables(conn)
        fh.write(json.dumps({"format": FORMAT, "version": VERSION, "revision": revisions.current(conn),
                             "tables": [t.name for t in tables]}) + "\n")
        for table in tables:
            n = 0
            pk = list(table.primary_key.columns)
            for row in conn.execution_options(yield_per=BATCH).execute(select(table).order_by(*pk)):
                fh.write(json.dumps({"t": table.name, "r": _encode(table, row)}, allow_nan=False) + "\n")
                n += 1
            counts[table.name] = n
        fh.write(json.dumps({"end": counts}) + "\n")
    return counts


def _lines(fh: IO[str]) -> Iterator[tuple[int, dict[str, Any]]]:
    for i, line in enumerate(fh, 1):
        if not line.strip():
            continue
        try:
            yield i, json.loads(line)
        except json.JSONDecodeError as exc:
            raise Invalid(f"line {i}: not JSON ({exc.msg}); nothing was restored",
                          [{"line": i, "field": "dump", "value": line[:80], "message": exc.msg}]) from exc


def _revision_to_load_at(theirs: str, ours: str) -> str:
    """The revision the dump's rows go in at: the store's own, or the dump's earlier one (upgraded afterwards).
    A dump from a later revision than the store's, or from one this StabDB does not know, is refused."""
    if not theirs or not ours or theirs == ours:
        return ours
    known = revisions.known()
    detail = [{"field": "revision", "value": theirs, "message": f"the store is at {ours}"}]
    if theirs not in known:
        raise Invalid(f"the dump is of schema revision {theirs}, which this StabDB does not know (its newest is "
                      f"{known[-1]}; the store is at {ours}): restore it with the StabDB that wrote it or a later "
                      "one; nothing was restored", detail)
    if ours not in known:
        raise Invalid(f"this store is at schema revision {ours}, which this StabDB does not know (its newest is "
                      f"{known[-1]}; the dump is of {theirs}); nothing was restored", detail)
    if not revisions.is_before(theirs, ours):
        raise Invalid(f"the dump is of schema revision {theirs}, later than this store's {ours}: upgrade the store "
                      f"(stabdb db upgrade) and restore again; nothing was restored", detail)
    return theirs


def _require_empty(conn: Connection) -> None:
    busy = [t.name for t in _tables(conn) if conn.execute(select(func.count()).select_from(t)).scalar_one()]
    if busy:
        raise Conflict(f"restore needs an empty store; these tables hold rows: {', '.join(busy)}",
                       [{"field": t, "value": None, "message": "not empty"} for t in busy])


def restore(engine: Engine, fh: IO[str]) -> Restored:
    """Load a dump into an empty store, in one transaction; refuse a non-empty store, a damaged dump or one from a
    later schema revision. A dump from an earlier revision is loaded at that revision and upgraded."""
    lines = _lines(fh)
    first = next(lines, None)
    if first is None or first[1].get("format") != FORMAT:
        raise Invalid("not a StabDB dump (no stabdb-dump header on line 1); nothing was restored")
    header = first[1]
    if header.get("version") != VERSION:
        raise Invalid(f"dump version {header.get('version')} is not {VERSION}; nothing was restored")
    theirs = str(header.get("revision") or "")
    with engine.begin() as conn:
        ours = revisions.current(conn)
        load_at = _revision_to_load_at(theirs, ours)
        _require_empty(conn)
        revisions.migrate(conn, load_at)  # an empty store: only its tables' shapes change
        counts = _load(conn, lines, header, load_at)
        revisions.migrate(conn, ours)
        if inspect(conn).has_table("store_version"):
            store_version.bump(conn)  # caches in running servers must not keep answers from before the restore
        if engine.dialect.name == "postgresql":  # ids were kept: move each sequence past them
            for table in _tables(conn):
                if "id" in table.columns:
                    conn.execute(text(f"SELECT setval(pg_get_serial_sequence('{table.name}', 'id'), "
                                      f"COALESCE((SELECT max(id) FROM {table.name}), 0) + 1, false)"))
    return Restored(counts=counts, revision=ours, dump_revision=theirs or ours)


def _load(conn: Connection, lines: Iterator[tuple[int, dict[str, Any]]], header: dict[str, Any],
          revision: str) -> dict[str, int]:
    """Insert the dump's rows into the store's tables as they are at ``revision``, table by table."""
    tables = {t.name: t for t in _tables(conn)}
    listed = header.get("tables")  # the dumping StabDB's foreign-key order (its models' may differ from ours)
    order = [n for n in listed if n in tables] if isinstance(listed, list) else []
    order += [n for n in tables if n not in order]
    counts = dict.fromkeys(tables, 0)
    stamps = {n: [c.name for c in t.columns if isinstance(getattr(c.type, "impl", c.type), DateTime)]
              for n, t in tables.items()}
    current: str | None = None  # rows come table by table in foreign-key order: one batch at a time
    batch: list[dict[str, Any]] = []
    trailer: dict[str, int] | None = None

    def flush() -> None:
        if batch:
            conn.execute(insert(tables[current or ""]), batch)
            batch.clear()

    for line_no, rec in lines:
        if "end" in rec:
            trailer = rec["end"]
            break
        name = rec.get("t")
        if name not in tables:
            raise Invalid(f"line {line_no}: unknown table {name!r} at schema revision {revision}; "
                          "nothing was restored")
        if name != current:
            if current is not None and order.index(name) < order.index(current):
                raise Invalid(f"line {line_no}: table {name} out of foreign-key order; nothing was restored")
            flush()
            current = name
        row = dict(rec["r"])
        extra = row.keys() - tables[name].columns.keys()
        if extra:
            raise Invalid(f"line {line_no}: table {name} has no column {sorted(extra)[0]!r} at schema revision "
                          f"{revision}; nothing was restored")
        for col in stamps[name]:
            if row.get(col) is not None:
                row[col] = datetime.fromisoformat(row[col])
        batch.append(row)
        counts[name] += 1
        if len(batch) >= BATCH:
            flush()
    if trailer is None:
        raise Invalid("the dump ends without its trailer line: truncated; nothing was restored")
    if {k: v for k, v in trailer.items() if v} != {k: v for k, v in counts.items() if v}:
        raise Invalid(f"the dump's trailer says {trailer}, its lines hold {counts}: damaged; nothing was restored")
    flush()
    return counts
