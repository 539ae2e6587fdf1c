"""Test databases: the real PostgreSQL server (STABDB_TEST_POSTGRES_URL) and Alembic on a URL."""

from __future__ import annotations

import os
import uuid
from pathlib import Path

from alembic.config import Config
from sqlalchemy import create_engine, text
from sqlalchemy.engine import make_url

from app.config import REPO_ROOT

PG_URL = os.environ.get("STABDB_TEST_POSTGRES_URL")


def alembic_config(url: str) -> Config:
    cfg = Config(str(REPO_ROOT / "alembic.ini"))
    cfg.set_main_option("script_location", str(REPO_ROOT / "migrations"))
    cfg.attributes["url"] = url
    return cfg


def create_pg_database(prefix: str = "stabdb_t") -> str:
    assert PG_URL
    name = f"{prefix}_{os.getpid()}_{uuid.uuid4().hex[:8]}"
    admin = create_engine(PG_URL, isolation_level="AUTOCOMMIT")
    with admin.connect() as conn:
        conn.execute(text(f'CREATE DATABASE "{name}"'))
    admin.dispose()
    return make_url(PG_URL).set(database=name).render_as_string(hide_password=False)


def drop_pg_database(url: str) -> None:
    assert PG_URL
    name = make_url(url).database
    admin = create_engine(PG_URL, isolation_level="AUTOCOMMIT")
    with admin.connect() as conn:
        conn.execute(text(f'DROP DATABASE IF EXISTS "{name}" WITH (FORCE)'))
    admin.dispose()


def load_seed_data() -> None:
    """seed_data/ into the app's current engine through the product's own seed; every file must commit."""
    from app.seed import load_seed

    reports = load_seed(REPO_ROOT / "seed_data")
    assert all(r.status == "committed" for r in reports), [r.message for r in reports]


class ScratchStores:
    """Empty stores one after another, for tests that make many: a new SQLite file each time, or one PostgreSQL
    database of their own whose schema is dropped and made again (0.4 s against 4.3 s to create and drop a
    database, measured under load). Every engine on the previous store must be disposed by then."""

    def __init__(self, tmp: Path) -> None:
        self.tmp = tmp
        self.pg: str | None = None
        self.n = 0

    def fresh(self, kind: str) -> str:
        self.n += 1
        if kind == "sqlite":
            return f"sqlite:///{self.tmp / f'store{self.n}.sqlite3'}"
        if self.pg is None:
            self.pg = create_pg_database("stabdb_scratch")
        admin = create_engine(self.pg)
        with admin.begin() as conn:
            conn.execute(text("DROP SCHEMA public CASCADE"))
            conn.execute(text("CREATE SCHEMA public"))
        admin.dispose()
        return self.pg

    def close(self) -> None:
        if self.pg is not None:
            drop_pg_database(self.pg)
