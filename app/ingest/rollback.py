"""Rolling a committed batch back: its values go to the history, the values it replaced come back."""

from __future__ import annotations

from typing import Any, cast

from sqlalchemy import DateTime, Engine, Table, bindparam, insert, literal, select, text, update

from app import store_version
from app.db import get_engine
from app.derivatives.models import DerivativeValue, IngestBatch, ValueHistory
from app.errors import Conflict, NotFound
from app.ingest.retry import retrying
from app.ingest.series import PairLocks
from app.ingest.writer import VALUE_COLUMNS
from app.timeutil import utcnow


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

