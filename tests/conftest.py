"""Fixtures: every store test runs on a real SQLite file and on the real PostgreSQL server.

PostgreSQL comes from STABDB_TEST_POSTGRES_URL (``.ci/run`` sets it). Without it the
PostgreSQL half is skipped locally; with it set, an unreachable server is an error.
"""

from __future__ import annotations

import os
import uuid
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from alembic import command
from alembic.config import Config
from fastapi.testclient import TestClient
from sqlalchemy import Connection, Engine, create_engine, text
from sqlalchemy.engine import make_url

from app.config import REPO_ROOT
from app.db import make_engine, set_engine

PG_URL = os.environ.get("STABDB_TEST_POSTGRES_URL")
# The in-process client calls from "testclient", which is not loopback, so the heavy routes' rate limit would
# apply to the whole suite; it is off here and tested on its own server (tests/test_hostile_server.py).
os.environ.setdefault("STABDB_RATE_LIMIT_PER_MINUTE", "0")
TABLES = ("value_history", "derivative_value", "value_series", "mass_case", "ingest_batch", "source", "configuration", "api_key")
BACKENDS = ["sqlite", "postgres"]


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


@pytest.fixture(scope="session")
def backend_urls(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[str, str]]:
    urls = {"sqlite": f"sqlite:///{tmp_path_factory.mktemp('db') / 'stabdb.sqlite3'}"}
    if PG_URL:
        urls["postgres"] = create_pg_database()
    for url in urls.values():
        command.upgrade(alembic_config(url), "head")
    yield urls
    if "postgres" in urls:
        drop_pg_database(urls["postgres"])


@pytest.fixture(scope="session")
def _engines(backend_urls: dict[str, str]) -> Iterator[dict[str, Engine]]:
    engines = {name: make_engine(url) for name, url in backend_urls.items()}
    yield engines
    for e in engines.values():
        e.dispose()


@pytest.fixture(params=BACKENDS)
def engine(request: pytest.FixtureRequest, _engines: dict[str, Engine]) -> Iterator[Engine]:
    """A migrated, emptied database on each backend, installed as the app's engine."""
    if request.param not in _engines:
        pytest.skip("STABDB_TEST_POSTGRES_URL not set")
    eng = _engines[request.param]
    with eng.begin() as conn:
        for t in TABLES:
            conn.execute(text(f"DELETE FROM {t}"))
        conn.execute(text("UPDATE store_version SET version = version + 1"))  # an out-of-band write, as any other
    set_engine(eng)
    yield eng


@pytest.fixture
def client(engine: Engine) -> TestClient:
    """The app with an admin key in every request (writes need one; STABDB_WRITE_AUTH=required is the default)."""
    from app.auth.service import create_key
    from app.db import session_factory
    from app.main import app

    with session_factory()() as db:
        _, key = create_key(db, "admin", "tests")
    return TestClient(app, raise_server_exceptions=False, headers={"Authorization": f"Bearer {key}"})


@pytest.fixture
def anonymous(engine: Engine) -> TestClient:
    """The app without a key."""
    from app.main import app

    return TestClient(app, raise_server_exceptions=False)


@pytest.fixture
def seeded(engine: Engine) -> Engine:
    from app.seed import load_seed

    reports = load_seed(REPO_ROOT / "seed_data")
    assert all(r.status == "committed" for r in reports), [r.message for r in reports]
    return engine


@pytest.fixture
def data_dir() -> Path:
    return Path(__file__).parent / "data"


def insert_values(conn: Connection, rows: list[dict[str, Any]]) -> list[int]:
    """Values written by hand (not by an ingest), each in its series as the ingest would put it; their ids."""
    import threading

    from sqlalchemy import insert

    from app.derivatives.models import DerivativeValue
    from app.ingest.writer import SeriesIds

    series = SeriesIds(conn, threading.Lock(), defer=False).for_rows(rows)
    return [int(conn.execute(insert(DerivativeValue).values(**row, series_id=sid).returning(DerivativeValue.id))
                .scalar_one()) for row, sid in zip(rows, series, strict=True)]


def count_values(engine: Engine) -> int:
    with engine.connect() as conn:
        return int(conn.execute(text("SELECT count(*) FROM derivative_value")).scalar_one())


def assert_envelope(resp: object, status: int) -> dict:  # type: ignore[type-arg]
    from httpx import Response

    assert isinstance(resp, Response)
    assert resp.status_code == status, resp.text
    body = resp.json()
    assert set(body) == {"error"}, body
    err = body["error"]
    assert isinstance(err["code"], str) and err["code"]
    assert isinstance(err["message"], str) and err["message"]
    assert isinstance(err["details"], list)
    return err  # type: ignore[no-any-return]


def wait_ready(base: str, path: str = "/readyz", tries: int = 300) -> None:
    """Poll a just-started server until ``path`` answers 200 (about 30 s at most)."""
    import time

    import httpx

    for _ in range(tries):
        try:
            if httpx.get(f"{base}{path}", timeout=1).status_code == 200:
                return
        except httpx.TransportError:
            pass
        time.sleep(0.1)
    raise RuntimeError(f"{base}{path} did not answer")
