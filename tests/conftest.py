"""Fixtures: every store test runs on a real SQLite file and on the real PostgreSQL server.

PostgreSQL comes from STABDB_TEST_POSTGRES_URL (``.ci/run`` sets it). Without it the
PostgreSQL half is skipped locally; with it set, an unreachable server is an error.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from typing import Any

import pytest
from alembic import command
from fastapi.testclient import TestClient
from sqlalchemy import Engine, insert, select, text

from app.db import make_engine, set_engine
from tests.helpers.db import PG_URL, alembic_config, create_pg_database, drop_pg_database, load_seed_data
from tests.helpers.server import IN_PROCESS_ONLY

# The in-process client calls from "testclient", which is not loopback, so the heavy routes' rate limit would
# apply to the whole suite; it is off here and tested on its own server (tests/test_hostile_server.py).
os.environ.setdefault("STABDB_RATE_LIMIT_PER_MINUTE", "0")
for _name, _value in IN_PROCESS_ONLY.items():  # analyses computed on the request's thread (tests/helpers/server.py)
    os.environ.setdefault(_name, _value)
TABLES = ("suspect_flag",  # references ingest_batch, configuration and source (migration 0009)
          "value_history", "derivative_value", "value_series", "mass_case", "configuration_geometry", "ingest_batch", "source",
          "configuration", "api_key")
BACKENDS = ["sqlite", "postgres"]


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


_SEEDED: dict[str, dict[str, list[dict[str, Any]]]] = {}  # per engine: every row load_seed left, by table


@pytest.fixture
def seeded(engine: Engine) -> Engine:
    """The seed data (seed_data/) in the emptied store. The first test on each engine loads it through the product's
    own seed (``load_seed``: the ingest and the importers) and keeps what it wrote; later tests put those same rows
    back directly, ids included, in a fraction of the time."""
    from app.models import metadata

    tables = [t for t in metadata.sorted_tables if t.name in TABLES and t.name != "api_key"]  # keys: the test's own
    kept = _SEEDED.get(engine.url.render_as_string())
    if kept is None:
        load_seed_data()
        with engine.connect() as conn:
            kept = {t.name: [dict(r._mapping) for r in conn.execute(select(t))] for t in tables}
        _SEEDED[engine.url.render_as_string()] = kept
        return engine
    with engine.begin() as conn:
        for t in tables:  # parents first
            if kept[t.name]:
                conn.execute(insert(t), kept[t.name])
        conn.execute(text("UPDATE store_version SET version = version + 1"))
    return engine

