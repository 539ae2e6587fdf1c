"""Alembic from empty and back on both engines; models and migrations agree."""

from __future__ import annotations

import warnings
from collections.abc import Iterator
from pathlib import Path

import pytest
from alembic import command
from alembic.autogenerate import compare_metadata
from alembic.migration import MigrationContext
from sqlalchemy import inspect

from app.db import make_engine
from app.models import metadata
from tests.conftest import PG_URL, alembic_config, create_pg_database, drop_pg_database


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


def test_unique_index_exists_with_expressions(empty_url: str) -> None:
    command.upgrade(alembic_config(empty_url), "head")
    eng = make_engine(empty_url)
    with eng.connect() as conn:
        if eng.dialect.name == "sqlite":
            sql = conn.exec_driver_sql(
                "SELECT sql FROM sqlite_master WHERE name = 'uq_derivative_value_index'").scalar_one()
        else:
            sql = conn.exec_driver_sql(
                "SELECT indexdef FROM pg_indexes WHERE indexname = 'uq_derivative_value_index'").scalar_one()
    eng.dispose()
    assert "UNIQUE" in sql.upper()
    for col in ("offset_x", "offset_y", "offset_z", "delta_deg", "k", "amplitude_deg", "reynolds"):
        assert f"coalesce({col}" in sql.lower()
