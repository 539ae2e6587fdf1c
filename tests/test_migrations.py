"""Alembic from empty and back on both engines; models and migrations agree."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from alembic import command
from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext
from sqlalchemy import CheckConstraint, Connection, inspect, text
from sqlalchemy.exc import IntegrityError

from app import revisions
from app.db import make_engine
from app.models import metadata
from tests.helpers.db import PG_URL, ScratchStores, alembic_config, create_pg_database, drop_pg_database
from tests.helpers.revisions import (
    CONTENT_FROM,
    GEOMETRY,
    answers,
    content_of,
    engine_for,
    fill,
    navion_values,
    replacement,
    snapshot,
)


@pytest.fixture(params=["sqlite", "postgres"])
def empty_url(request: pytest.FixtureRequest, tmp_path: Path) -> Iterator[str]:
    if request.param == "sqlite":
        yield f"sqlite:///{tmp_path / 'empty.sqlite3'}"
        return
    if not PG_URL:
        pytest.skip("STABDB_TEST_POSTGRES_URL not set")
    url = create_pg_database("stabdb_mig")
    yield url
    drop_pg_database(url)


def _tables(url: str) -> set[str]:
    eng = make_engine(url)
    try:
        return set(inspect(eng).get_table_names()) - {"alembic_version"}
    finally:
        eng.dispose()


def test_upgrade_from_empty_then_downgrade_to_base(empty_url: str) -> None:
    cfg = alembic_config(empty_url)
    command.upgrade(cfg, "head")
    assert _tables(empty_url) == set(metadata.tables)
    command.downgrade(cfg, "base")
    assert _tables(empty_url) == set()
    command.upgrade(cfg, "head")  # and again: downgrade left nothing behind
    assert _tables(empty_url) == set(metadata.tables)


def test_autogenerate_finds_no_difference(empty_url: str) -> None:
    command.upgrade(alembic_config(empty_url), "head")
    eng = make_engine(empty_url)
    with eng.connect() as conn, warnings.catch_warnings():
        warnings.simplefilter("ignore")  # SQLite cannot reflect expression indexes (checked below)
        diff = compare_metadata(MigrationContext.configure(conn), metadata)
    eng.dispose()
    assert diff == []


def test_check_constraints_carry_the_names_the_models_give(empty_url: str) -> None:
    """Each check constraint is named once by the convention (``ck_<table>_<name>``), as the models name it; 0004
    had doubled the prefix on derivative_value (``ck_derivative_value_ck_derivative_value_…``) until 0007."""
    command.upgrade(alembic_config(empty_url), "head")
    want = {(t.name, str(c.name)) for t in metadata.tables.values() for c in t.constraints
            if isinstance(c, CheckConstraint)}  # the name the convention gives (app/db.py NAMING)
    eng = make_engine(empty_url)
    try:
        insp = inspect(eng)
        have = {(t, c["name"]) for t in insp.get_table_names() for c in insp.get_check_constraints(t)}
        with eng.connect() as conn, pytest.raises(IntegrityError, match="alpha_range"):  # and still enforced
            conn.execute(text("INSERT INTO derivative_value (series_id, configuration_id, source_id, coefficient, "
                              "mach, alpha_deg, beta_deg, axes, value, batch_id, updated_at) "
                              "VALUES (1, 1, 1, 'Cm_q', 0.5, 500, 0, 'body', 1.0, 1, CURRENT_TIMESTAMP)"))
    finally:
        eng.dispose()
    assert len(want) == 13 and have == want


def test_unique_keys_are_the_series_and_the_point(empty_url: str) -> None:
    """value_series is unique over its twelve fields with one NULL equal to another (SQLite: COALESCE sentinel;
    PostgreSQL: plain columns, NULLS NOT DISTINCT); derivative_value over (series, α) (migration 0006)."""
    command.upgrade(alembic_config(empty_url), "head")
    eng = make_engine(empty_url)
    with eng.connect() as conn:
        if eng.dialect.name == "sqlite":
            sql, point = (conn.exec_driver_sql(f"SELECT sql FROM sqlite_master WHERE name = '{n}'").scalar_one()
                          for n in ("uq_value_series_key", "uq_derivative_value_point"))
            old = conn.exec_driver_sql("SELECT count(*) FROM sqlite_master WHERE name = 'uq_derivative_value_index'")
        else:
            sql, point = (conn.exec_driver_sql(f"SELECT indexdef FROM pg_indexes WHERE indexname = '{n}'").scalar_one()
                          for n in ("uq_value_series_key", "uq_derivative_value_point"))
            old = conn.exec_driver_sql("SELECT count(*) FROM pg_indexes WHERE indexname = 'uq_derivative_value_index'")
        assert old.scalar_one() == 0
    eng.dispose()
    assert "UNIQUE" in sql.upper() and "UNIQUE" in point.upper()
    assert point.replace('"', "").endswith("(series_id, alpha_deg)"), point
    optional = ("offset_x", "offset_y", "offset_z", "delta_deg", "k", "amplitude_deg", "reynolds")
    assert "alpha_deg" not in sql
    if eng.dialect.name == "sqlite":  # NULL folded into a sentinel: SQLite's unique index keeps NULLs distinct
        for col in optional:
            assert f"coalesce({col}" in sql.lower()
    else:  # plain columns, one NULL equal to another
        assert "NULLS NOT DISTINCT" in sql.upper()
        assert "coalesce" not in sql.lower()
        for col in optional:
            assert col in sql


def _foreign_keys(url: str) -> list[str]:
    eng = make_engine(url)
    try:
        return sorted(fk["referred_table"] for fk in inspect(eng).get_foreign_keys("derivative_value"))
    finally:
        eng.dispose()


def _parents(c: Connection) -> None:
    """Configuration 7, source 8 and batch 9, for values inserted by hand."""
    c.execute(text("INSERT INTO configuration (id, slug, name, vehicle_kind, description, s_ref, b_ref, c_ref, mrp_datum, "
                   "created_at, updated_at) VALUES (7, 'c', 'c', 'aircraft', '', 1, 1, 1, '', '2026-01-01', '2026-01-01')"))
    c.execute(text("INSERT INTO source (id, slug, kind, name, facility, method, citation, date, notes, created_at) "
                   "VALUES (8, 's', 'measured', 's', '', '', '', '', '', '2026-01-01')"))
    c.execute(text("INSERT INTO ingest_batch (id, file_name, sha256, kind, status, on_conflict, rows_total, rows_inserted, "
                   "rows_replaced, rows_skipped, created_by, notes, created_at) VALUES "
                   "(9, 'f', 'x', 'csv', 'committed', 'reject', 1, 1, 0, 0, '', '', '2026-01-01')"))


def test_0004_keeps_stored_values_and_moves_the_foreign_keys_to_delete_guards(empty_url: str) -> None:
    """An existing store goes through 0004 with its values; the per-row foreign keys give way to triggers
    (the same refusal), and downgrading brings the foreign keys back."""
    from sqlalchemy.exc import IntegrityError

    cfg = alembic_config(empty_url)
    command.upgrade(cfg, "0003")
    assert _foreign_keys(empty_url) == ["configuration", "ingest_batch", "source"]
    eng = make_engine(empty_url)
    with eng.begin() as c:
        _parents(c)
        c.execute(text("INSERT INTO derivative_value (id, configuration_id, source_id, coefficient, mach, alpha_deg, beta_deg, "
                       "axes, value, batch_id, updated_at) VALUES (11, 7, 8, 'Cm_q', 0.3, 2.0, 0.0, 'body', -9.5, 9, "
                       "'2026-01-01')"))
    eng.dispose()
    command.upgrade(cfg, "head")
    assert _foreign_keys(empty_url) == []
    eng = make_engine(empty_url)
    try:
        with eng.connect() as c:
            assert c.execute(text("SELECT id, value, batch_id FROM derivative_value")).one() == (11, -9.5, 9)
        for table in ("configuration", "source", "ingest_batch"):
            with pytest.raises(IntegrityError), eng.begin() as c:
                c.execute(text(f"DELETE FROM {table}"))
        with pytest.raises(IntegrityError), eng.begin() as c:  # the unique index came through the rebuild
            c.execute(text("INSERT INTO derivative_value (configuration_id, source_id, coefficient, mach, alpha_deg, "
                           "beta_deg, axes, value, batch_id, updated_at) "
                           "VALUES (7, 8, 'Cm_q', 0.3, 2.0, 0.0, 'body', -1, 9, '2026-01-01')"))
    finally:
        eng.dispose()
    command.downgrade(cfg, "0003")
    assert _foreign_keys(empty_url) == ["configuration", "ingest_batch", "source"]
    eng = make_engine(empty_url)
    try:
        with eng.connect() as c:
            assert c.execute(text("SELECT id, value FROM derivative_value")).one() == (11, -9.5)
    finally:
        eng.dispose()


def test_0005_keeps_values_and_uniqueness_with_a_leaner_postgres_key(empty_url: str) -> None:
    """0005 on a store with values: on PostgreSQL the unique index becomes plain columns with NULLS NOT DISTINCT
    (a second single-vehicle value at the same index is still refused), coefficient takes the C collation, ids
    become BIGINT drawn in blocks of 1,024; downgrading restores 0004's shape. On SQLite 0005 changes nothing."""
    from sqlalchemy.exc import IntegrityError

    cfg = alembic_config(empty_url)
    command.upgrade(cfg, "0004")
    value = ("INSERT INTO derivative_value ({id}configuration_id, source_id, coefficient, mach, alpha_deg, beta_deg, "
             "offset_x, offset_y, offset_z, axes, value, batch_id, updated_at) VALUES ({idv}7, 8, 'Cm_q', 0.3, 2.0, 0.0, "
             "{off}, 'body', -9.5, 9, '2026-01-01')")
    eng = make_engine(empty_url)
    with eng.begin() as c:
        _parents(c)
        c.execute(text(value.format(id="id, ", idv="11, ", off="NULL, NULL, NULL")))
        c.execute(text(value.format(id="id, ", idv="12, ", off="1.5, 0, 0")))
    eng.dispose()
    command.upgrade(cfg, "0005")
    eng = make_engine(empty_url)
    pg = eng.dialect.name == "postgresql"
    try:
        with eng.connect() as c:
            assert c.execute(text("SELECT id, offset_x FROM derivative_value ORDER BY id")).all() == [(11, None), (12, 1.5)]
            if pg:
                assert c.execute(text("SELECT data_type FROM information_schema.columns WHERE table_name = "
                                      "'derivative_value' AND column_name = 'id'")).scalar_one() == "bigint"
                assert c.execute(text("SELECT collation_name FROM information_schema.columns WHERE table_name = "
                                      "'derivative_value' AND column_name = 'coefficient'")).scalar_one() == "C"
                assert c.execute(text("SELECT data_type FROM information_schema.columns WHERE table_name = "
                                      "'value_history' AND column_name = 'value_id'")).scalar_one() == "bigint"
        for off in ("NULL, NULL, NULL", "1.5, 0, 0"):  # the same index again, single vehicle and in formation
            with pytest.raises(IntegrityError), eng.begin() as c:
                c.execute(text(value.format(id="", idv="", off=off)))
        with eng.begin() as c:  # a new index is taken, numbered by the default
            new_id = c.execute(text(value.format(id="", idv="", off="NULL, NULL, 2").replace("-9.5, 9,", "-1, 9,")
                                    + " RETURNING id")).scalar_one()
            again = c.execute(text(value.format(id="", idv="", off="NULL, NULL, 3") + " RETURNING id")).scalar_one()
        assert again - new_id == (1024 if pg else 1)
    finally:
        eng.dispose()
    command.downgrade(cfg, "0004")
    if pg:
        eng = make_engine(empty_url)
        try:
            with eng.connect() as c:
                sql = c.execute(text("SELECT indexdef FROM pg_indexes WHERE indexname = 'uq_derivative_value_index'")
                                ).scalar_one()
                assert "coalesce(offset_x" in sql.lower() and "NULLS NOT DISTINCT" not in sql.upper()
                assert c.execute(text("SELECT count(*) FROM derivative_value")).scalar_one() == 4
        finally:
            eng.dispose()


def _pk(c: Connection) -> int:
    return int(c.execute(text("SELECT count(*) FROM pg_constraint WHERE conrelid = 'derivative_value'::regclass "
                              "AND contype = 'p'")).scalar_one())


def test_0006_groups_stored_values_into_series_and_back(empty_url: str) -> None:
    """0006 on a store with values and history: one series per distinct twelve fields (NULL equal to NULL), every
    value and history row pointing at the series with its own fields; the same point is refused again through
    (series, α); downgrading restores the 13-column unique index with every value."""
    from sqlalchemy.exc import IntegrityError

    cfg = alembic_config(empty_url)
    pg = empty_url.startswith("postgresql")
    command.upgrade(cfg, "0005")
    value = ("INSERT INTO derivative_value (configuration_id, source_id, coefficient, mach, alpha_deg, beta_deg, "
             "offset_x, offset_y, offset_z, k, axes, value, batch_id, updated_at) VALUES (7, 8, '{c}', 0.3, {a}, 0.0, "
             "{off}, {k}, 'body', -9.5, 9, '2026-01-01')")
    rows = [(c, a, off, k) for c in ("Cm_q", "Cl_p") for a in (0.0, 2.0, 4.0)
            for off in ("NULL, NULL, NULL", "1.5, 0, 0") for k in ("NULL", "0.05")]
    eng = make_engine(empty_url)
    with eng.begin() as c:
        _parents(c)
        for coef, a, off, k in rows:
            c.execute(text(value.format(c=coef, a=a, off=off, k=k)))
        c.execute(text("INSERT INTO value_history (value_id, configuration_id, source_id, coefficient, mach, alpha_deg, "
                       "beta_deg, k, axes, value, batch_id, reason, recorded_at) VALUES (1, 7, 8, 'Cl_p', 0.3, 2.0, 0.0, "
                       "0.05, 'body', 1.0, 9, 'replaced', '2026-01-01')"))
    eng.dispose()
    command.upgrade(cfg, "head")
    eng = make_engine(empty_url)
    try:
        with eng.connect() as c:
            assert c.execute(text("SELECT count(*) FROM value_series")).scalar_one() == 2 * 2 * 2
            assert c.execute(text("SELECT count(*) FROM derivative_value")).scalar_one() == len(rows)
            same = " AND ".join(f"(s.{f} = d.{f} OR (s.{f} IS NULL AND d.{f} IS NULL))" for f in (
                "configuration_id", "source_id", "coefficient", "mach", "beta_deg", "offset_x", "offset_y", "offset_z",
                "delta_deg", "k", "amplitude_deg", "reynolds"))
            for table in ("derivative_value", "value_history"):
                assert c.execute(text(f"SELECT count(*) FROM {table} d JOIN value_series s ON s.id = d.series_id "
                                      f"WHERE {same}")).scalar_one() == c.execute(
                    text(f"SELECT count(*) FROM {table}")).scalar_one()
            series = c.execute(text("SELECT series_id FROM derivative_value WHERE coefficient = 'Cm_q' AND alpha_deg = 2 "
                                    "AND offset_x IS NULL AND k IS NULL")).scalar_one()
            if pg:  # the (series, α) key is the table's identity; id keeps no index of its own
                assert _pk(c) == 0
                assert c.execute(text("SELECT relreplident FROM pg_class WHERE relname = 'derivative_value'")
                                 ).scalar_one() == "i"
        with pytest.raises(IntegrityError), eng.begin() as c:
            c.execute(text("INSERT INTO derivative_value (series_id, configuration_id, source_id, coefficient, mach, "
                           "alpha_deg, beta_deg, axes, value, batch_id, updated_at) VALUES "
                           f"({series}, 7, 8, 'Cm_q', 0.3, 2.0, 0.0, 'body', 1.0, 9, '2026-01-01')"))
    finally:
        eng.dispose()
    command.downgrade(cfg, "0005")
    assert "value_series" not in _tables(empty_url)
    eng = make_engine(empty_url)
    try:
        with eng.begin() as c:
            assert c.execute(text("SELECT count(*) FROM derivative_value")).scalar_one() == len(rows)
            if pg:
                assert _pk(c) == 1
        with pytest.raises(IntegrityError), eng.begin() as c:  # the 13-column key is back
            c.execute(text(value.format(c="Cm_q", a=2.0, off="NULL, NULL, NULL", k="NULL")))
    finally:
        eng.dispose()


# --- Upgrades that lose nothing: a store at each earlier revision, filled as that revision's StabDB left it ---

@pytest.fixture(scope="module")
def fresh_store(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    """An empty store on each call (SQLite: a new file; PostgreSQL: this module's database, emptied)."""
    stores = ScratchStores(tmp_path_factory.mktemp("up"))

    def fresh(kind: str) -> str:
        if kind == "postgres" and not PG_URL:
            pytest.skip("STABDB_TEST_POSTGRES_URL not set")
        return stores.fresh(kind)

    yield fresh
    stores.close()


@pytest.fixture(scope="module")
def head_way(fresh_store: Any) -> Any:
    """Per engine and kind of data: (snapshot, answers) of a store made at head and filled the head way."""
    cache: dict[tuple[str, str], Any] = {}

    def get(kind: str, content: str) -> Any:
        if (kind, content) not in cache:
            url = fresh_store(kind)
            command.upgrade(alembic_config(url), "head")
            eng = engine_for(url)
            with eng.begin() as conn:
                written = fill(conn, revisions.head(), content)
            snap = snapshot(eng)
            assert {t: len(r) for t, r in snap.items()} == {t: len(r) for t, r in written.items()}
            cache[(kind, content)] = snap, answers(eng, content)
            eng.dispose()
        return cache[(kind, content)]

    return get


@pytest.mark.parametrize("revision", revisions.known()[:-1])
@pytest.mark.parametrize("kind", ["sqlite", "postgres"])
def test_upgrading_from_each_revision_loses_nothing(kind: str, revision: str, head_way: Any,
                                                    fresh_store: Any) -> None:
    """A store at ``revision`` with data of every kind that revision holds (plain SQL on its tables), upgraded to
    head: every row of every table is the one the same data written at head has, and the store answers as that
    one does (a curve, the modal analysis of its values, keys, geometry, suspect flags, batch rollbacks that put the
    replaced value back from the history), and as the data says."""
    content = content_of(revision)
    snap, expected = head_way(kind, content)  # first: on PostgreSQL both use the module's one database
    url = fresh_store(kind)
    command.upgrade(alembic_config(url), revision)
    eng = engine_for(url)
    with eng.begin() as conn:
        fill(conn, revision, revision)
    command.upgrade(alembic_config(url), "head")
    assert snapshot(eng) == snap
    got = answers(eng, content)
    eng.dispose()
    assert got == expected
    values = navion_values()
    assert got["curve"] == [(0.0, replacement()), (4.0, values[("Cm_q", 4.0)])]
    assert got["after"] == [(0.0, values[("Cm_q", 0.0)]), (4.0, values[("Cm_q", 4.0)])]  # bit for bit, from history
    assert [(r["restored"], r["removed"]) for r in got["rollbacks"]] == [(1, 0), (0, 4)]  # the fix; the reduction
    used = {u["name"]: u for u in got["modes"]["derivatives_used"]}
    assert used["Cm_q"]["value"] == pytest.approx((replacement() + values[("Cm_q", 4.0)]) / 2)
    assert sorted(m["name"] for m in got["modes"]["modes"]) == ["dutch_roll", "phugoid", "roll", "short_period",
                                                                "spiral"]
    if content >= CONTENT_FROM["api_key"]:
        assert got["revoked"] == (401, "unauthorized")
    if content >= CONTENT_FROM["configuration_geometry"]:
        assert got["geometry"]["document"] == GEOMETRY
