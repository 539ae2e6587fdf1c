"""Schemathesis against the app's own OpenAPI schema, on both engines, on seeded data.

A bounded number of examples per operation keeps this inside CI time. Every response must be a non-5xx,
conform to the documented schema (status code, content type, body), and errors come in the one envelope.
Writes are sent with an admin key, so the generated bodies reach validation and the services. Uploads are ingested
in the request's own worker here (STABDB_INGEST_PROCESSES=0): the same validation and write, without an ingest
process started and stopped with the app for every operation (about 1 s each); the process pool is tested on its own
(tests/ingest/test_process.py, tests/test_hostile_server.py).
"""

from __future__ import annotations

import os
from collections.abc import Iterator

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.specs.openapi.checks import positive_data_acceptance
from sqlalchemy import Engine

from app.config import get_settings
from app.main import app

schema = schemathesis.openapi.from_asgi("/openapi.json", app)
EXAMPLES = int(os.environ.get("STABDB_FUZZ_EXAMPLES", "12"))


@pytest.fixture(autouse=True)
def _ingest_in_the_worker(monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    monkeypatch.setenv("STABDB_INGEST_PROCESSES", "0")
    get_settings.cache_clear()
    yield
    monkeypatch.undo()
    get_settings.cache_clear()


@pytest.fixture
def admin_key(seeded: Engine) -> str:
    from app.auth.service import create_key
    from app.db import session_factory

    with session_factory()() as db:
        return create_key(db, "admin", "fuzz")[1]


@schema.parametrize()
@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=list(HealthCheck), derandomize=True)
def test_api_conforms_to_its_schema(case: schemathesis.Case, admin_key: str) -> None:
    response = case.call(headers={"Authorization": f"Bearer {admin_key}"})
    # positive_data_acceptance expects any schema-valid request to succeed; a store has state (unknown slugs,
    # conflicts, physics the schema cannot express), so a 4xx there is right. Everything else is checked.
    case.validate_response(response, excluded_checks=[positive_data_acceptance])
    assert response.status_code < 500, response.text
    if response.status_code >= 400:
        body = response.json()
        assert set(body) == {"error"} and {"code", "message", "details"} <= set(body["error"]), body
