"""References from derivative_value without per-row foreign keys (migration 0004): a configuration, source or
batch that values reference cannot be deleted or renumbered, on both engines; on PostgreSQL a delete racing
an ingest waits for it (the ingest holds FOR KEY SHARE on the rows it references) and is then refused."""

from __future__ import annotations

from datetime import UTC, datetime
from pathlib import Path

import pytest
from sqlalchemy import Engine, text
from sqlalchemy.exc import DBAPIError, IntegrityError, OperationalError

from app.ingest.options import IngestOptions
from app.ingest.service import ingest_file
from tests.helpers.api import count_values

HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"


def _new_configuration(engine: Engine, slug: str) -> None:
    now = datetime.now(UTC)
    with engine.begin() as c:
        c.execute(text("INSERT INTO configuration (slug, name, vehicle_kind, description, s_ref, b_ref, c_ref, mrp_datum, "
                       "created_at, updated_at) VALUES (:s, :s, 'aircraft', '', 1, 1, 1, '', :t, :t)"), {"s": slug, "t": now})


def _ingest(path: Path, **kw: object) -> object:
    with path.open("rb") as fh:
        return ingest_file(fh, path.name, IngestOptions(), **kw)  # type: ignore[arg-type]


@pytest.mark.parametrize(("table", "where"), [
    ("configuration", "slug = 'saccon'"),
    ("source", "slug = 'seed001-saccon-fluent'"),
    ("ingest_batch", "id = (SELECT min(batch_id) FROM derivative_value)"),
])
def test_referenced_rows_cannot_be_deleted_or_renumbered(seeded: Engine, table: str, where: str) -> None:
    before = count_values(seeded)
    for sql in (f"DELETE FROM {table} WHERE {where}", f"UPDATE {table} SET id = id + 100000 WHERE {where}"):
        with pytest.raises(IntegrityError, match=r"(?i)foreign key|references"), seeded.begin() as c:
            c.execute(text(sql))
    assert count_values(seeded) == before


def test_unreferenced_rows_can_be_deleted(seeded: Engine) -> None:
    _new_configuration(seeded, "scratch")
    with seeded.begin() as c:
        assert c.execute(text("DELETE FROM configuration WHERE slug = 'scratch'")).rowcount == 1
    with seeded.begin() as c:  # and a referenced one once its values are gone (tests' own cleanup order)
        c.execute(text("DELETE FROM value_history"))
        c.execute(text("DELETE FROM derivative_value WHERE configuration_id = (SELECT id FROM configuration "
                       "WHERE slug = 'saccon')"))
        c.execute(text("DELETE FROM mass_case WHERE configuration_id = (SELECT id FROM configuration WHERE slug = 'saccon')"))
        assert c.execute(text("DELETE FROM configuration WHERE slug = 'saccon'")).rowcount == 1


def test_an_ingest_holds_off_a_delete_of_what_it_references(seeded: Engine, tmp_path: Path) -> None:
    if seeded.dialect.name != "postgresql":
        pytest.skip("SQLite's single writer makes the race impossible")
    _new_configuration(seeded, "scratch")
    path = tmp_path / "scratch.csv"
    path.write_text(HEAD + "".join(f"scratch,seed001-saccon-fluent,Cl_p,0.3,{a / 2},0,-0.4\n" for a in range(200)))
    attempts: list[str] = []

    def try_delete(_rows: int) -> None:  # called inside the ingest's transaction, after its first chunk
        with seeded.connect() as c:
            c.execute(text("SET lock_timeout = '300ms'"))
            try:
                c.execute(text("DELETE FROM configuration WHERE slug = 'scratch'"))
                attempts.append("deleted")
            except OperationalError as exc:
                attempts.append("waited" if "lock timeout" in str(exc).lower() else str(exc))
            c.rollback()

    report = _ingest(path, engine=seeded, progress=try_delete)
    assert report.status == "committed" and attempts == ["waited"], (report, attempts)  # type: ignore[attr-defined]
    with pytest.raises(DBAPIError, match="references"), seeded.begin() as c:
        c.execute(text("DELETE FROM configuration WHERE slug = 'scratch'"))
