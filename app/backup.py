"""Whole-store dump and restore: JSON Lines, every table, every row, ids kept; lossless on both engines.

Line 1 is a header (format, version, schema revision, row counts come at the end); then one
``{"t": table, "r": row}`` per row in foreign-key order; the last line is a trailer with the row count of
every table, so a truncated dump is refused. Floats go through ``repr`` (JSON) and come back bit for bit;
datetimes as ISO 8601 with their offset. Restore runs in one transaction into an empty store.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from datetime import UTC, datetime
from typing import IO, Any

from sqlalchemy import DateTime, Engine, Table, func, insert, inspect, select, text

from app import models, store_version
from app.errors import Conflict, Invalid

FORMAT = "stabdb-dump"
VERSION = 1
BATCH = 5000


def _tables() -> list[Table]:
    # store_version is bookkeeping for caches, not data: a restore bumps it instead
    return [t for t in models.metadata.sorted_tables if t.name != "store_version"]


def _revision(conn: Any) -> str:
    if not inspect(conn).has_table("alembic_version"):  # a store created without Alembic
        return ""
    return str(conn.execute(text("SELECT version_num FROM alembic_version")).scalar() or "")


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
        fh.write(json.dumps({"format": FORMAT, "version": VERSION, "revision": _revision(conn),
                             "tables": [t.name for t in _tables()]}) + "\n")
        for table in _tables():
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


def restore(engine: Engine, fh: IO[str]) -> dict[str, int]:
    """Load a dump into an empty store, in one transaction; refuse a non-empty store or a damaged dump."""
    tables = {t.name: t for t in _tables()}
    lines = _lines(fh)
    first = next(lines, None)
    if first is None or first[1].get("format") != FORMAT:
        raise Invalid("not a StabDB dump (no stabdb-dump header on line 1); nothing was restored")
    if first[1].get("version") != VERSION:
        raise Invalid(f"dump version {first[1].get('version')} is not {VERSION}; nothing was restored")
    counts = dict.fromkeys(tables, 0)
    with engine.begin() as conn:
        rev = _revision(conn)
        if first[1].get("revision") and rev and first[1]["revision"] != rev:
            raise Invalid(f"the dump is of schema revision {first[1]['revision']}, this store is at {rev}: "
                          "migrate one of them first; nothing was restored")
        busy = [n for n, t in tables.items() if conn.execute(select(func.count()).select_from(t)).scalar_one()]
        if busy:
            raise Conflict(f"restore needs an empty store; these tables hold rows: {', '.join(busy)}",
                           [{"field": t, "value": None, "message": "not empty"} for t in busy])
        order = list(tables)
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
                raise Invalid(f"line {line_no}: unknown table {name!r}; nothing was restored")
            if name != current:
                if current is not None and order.index(name) < order.index(current):
                    raise Invalid(f"line {line_no}: table {name} out of foreign-key order; nothing was restored")
                flush()
                current = name
            row = dict(rec["r"])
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
        store_version.bump(conn)  # caches in running servers must not keep answers from before the restore
        if engine.dialect.name == "postgresql":  # ids were kept: move each sequence past them
            for name, table in tables.items():
                if "id" in table.columns:
                    conn.execute(text(f"SELECT setval(pg_get_serial_sequence('{name}', 'id'), "
                                      f"COALESCE((SELECT max(id) FROM {name}), 0) + 1, false)"))
    return counts
