"""Two rollbacks of one batch at once: one rolls it back, the other is a 409, and the values go
to the history once. Both used to answer 200 on PostgreSQL; on SQLite the second failed with "database is locked"."""

from __future__ import annotations

import threading
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine, event, text

from app.db import make_engine
from app.errors import AppError, Unavailable
from app.ingest.options import IngestOptions
from app.ingest.service import ingest_file, rollback_batch
from tests.helpers.api import assert_envelope

CFG = {"slug": "rb-race", "name": "race", "vehicle_kind": "aircraft", "s_ref": 1.0, "b_ref": 1.0, "c_ref": 1.0}
SOURCE = {"slug": "rb-src", "kind": "measured", "name": "race"}
HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"


def _batch(client: TestClient, value: float, policy: str = "reject", n_mach: int = 20, n_alpha: int = 500) -> int:
    rows = "".join(f"rb-race,rb-src,Cm_q,{0.2 + m / 100:.2f},{a / 10:.1f},0,{value}\n"
                   for m in range(n_mach) for a in range(n_alpha))
    r = client.post("/api/v1/ingest", files={"file": (f"v{value}.csv", (HEAD + rows).encode())},
                    data={"on_conflict": policy})
    assert r.status_code == 201, r.text[:300]
    return int(r.json()["batch"])


def _at_once(engine: Engine, batch: int) -> list[dict[str, Any] | AppError]:
    out: list[dict[str, Any] | AppError] = []
    start = threading.Barrier(2)

    def run() -> None:
        start.wait()
        try:
            out.append(rollback_batch(batch, engine))
        except AppError as exc:  # anything else fails the test in the thread, and the count below
            out.append(exc)

    threads = [threading.Thread(target=run) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(120)
    return out


def _counts(engine: Engine, batch: int) -> tuple[int, int, int, str]:
    with engine.connect() as c:
        values = c.execute(text("SELECT count(*) FROM derivative_value WHERE batch_id = :b"), {"b": batch}).scalar_one()
        gone = c.execute(text("SELECT count(*) FROM value_history WHERE batch_id = :b AND reason = 'rolled_back'"),
                         {"b": batch}).scalar_one()
        back = c.execute(text("SELECT count(*) FROM derivative_value d JOIN value_history h ON h.value_id = d.id "
                              "WHERE h.replaced_by_batch_id = :b"), {"b": batch}).scalar_one()
        status = c.execute(text("SELECT status FROM ingest_batch WHERE id = :b"), {"b": batch}).scalar_one()
    return int(values), int(gone), int(back), str(status)


def test_two_rollbacks_at_once_one_200_one_409(client: TestClient, engine: Engine) -> None:
    assert client.post("/api/v1/configurations", json=CFG).status_code == 201
    assert client.post("/api/v1/sources", json=SOURCE).status_code == 201
    first = _batch(client, -1.0)
    for round_ in range(3):  # a batch that replaced another: its rollback also brings the replaced values back
        batch = _batch(client, -2.0 - round_, "replace")
        outcomes = _at_once(engine, batch)
        done = [o for o in outcomes if isinstance(o, dict)]
        refused = [o for o in outcomes if isinstance(o, AppError)]
        assert (len(done), len(refused)) == (1, 1), outcomes
        assert refused[0].status == 409 and f"batch {batch} is rolled_back" in refused[0].message
        assert done[0]["history_rows"] == 10_000 and done[0]["restored"] == 10_000
        assert _counts(engine, batch) == (0, 10_000, 10_000, "rolled_back")  # moved once, restored once
        assert _counts(engine, first)[0] == 10_000  # the first batch's values are back, each once
    err = assert_envelope(client.delete(f"/api/v1/ingest/{batch}"), 409)
    assert err["details"][0] == {"field": "batch", "value": batch, "message": "rolled_back"}
    assert_envelope(client.delete("/api/v1/ingest/999999"), 404)


def test_sqlite_locked_past_busy_timeout_is_a_503_and_nothing_written(client: TestClient, engine: Engine,
                                                                      tmp_path: Path) -> None:
    """SQLite: a write that cannot get the write lock within busy_timeout ("database is locked") is tried again
    and then answered 503 (Unavailable), never 500; the ingest and the rollback write nothing."""
    if engine.dialect.name != "sqlite":
        pytest.skip("SQLite's write lock")
    assert client.post("/api/v1/configurations", json=CFG).status_code == 201
    assert client.post("/api/v1/sources", json=SOURCE).status_code == 201
    batch = _batch(client, -1.0, n_mach=2, n_alpha=10)
    impatient = make_engine(engine.url.render_as_string(hide_password=False))
    event.listen(impatient, "connect", lambda dbapi, _r: dbapi.execute("PRAGMA busy_timeout = 20"))
    path = tmp_path / "more.csv"
    path.write_text(HEAD + "rb-race,rb-src,Cm_q,0.9,1.0,0,-3\n")
    holder = engine.raw_connection()  # the driver's own connection: no BEGIN from SQLAlchemy before ours
    try:
        holder.cursor().execute("BEGIN IMMEDIATE")  # another writer holds the lock throughout
        with pytest.raises(Unavailable, match="lost to concurrent writes 4 times") as refused:
            rollback_batch(batch, impatient)
        with pytest.raises(Unavailable, match="lost to concurrent writes 4 times"), path.open("rb") as fh:
            ingest_file(fh, path.name, IngestOptions(), engine=impatient)
        holder.cursor().execute("ROLLBACK")
    finally:
        holder.close()
        impatient.dispose()
    assert _counts(engine, batch) == (20, 0, 0, "committed")
    with engine.connect() as c:
        assert c.execute(text("SELECT count(*) FROM derivative_value WHERE mach = 0.9")).scalar_one() == 0
    assert refused.value.status == 503 and refused.value.extra["headers"] == {"Retry-After": "1"}
