"""app.limits in the app, on both engines: /healthz answered ahead of everything, and heavy requests that would be
refused anyway (rate limit, full pool) refused before their bodies are read. Functional only: no times asserted
(bench/health_under_load.py measures them)."""

from __future__ import annotations

import itertools
from collections.abc import Iterator

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from app.config import get_settings
from app.limits import POOL
from tests.helpers.api import assert_envelope
from tests.helpers.models import navion_inline_nd

MALFORMED = b'{"inline": '  # what the app would answer 422 to, had it read the body


@pytest.fixture
def settings_env(monkeypatch: pytest.MonkeyPatch) -> Iterator[pytest.MonkeyPatch]:
    get_settings.cache_clear()
    yield monkeypatch
    get_settings.cache_clear()


_ADDRESSES = itertools.count(1)  # one per client in this process, where the rate limit's buckets live


def _client(engine: Engine) -> TestClient:
    """The app as seen from an address of its own (the rate limit's buckets are per address): a new one each call,
    where a random one of 250 had let two clients share a bucket now and then."""
    from app.main import create_app

    n = next(_ADDRESSES)
    return TestClient(create_app(), raise_server_exceptions=False, client=(f"10.{n // 256 % 256}.{n % 256}.1", 50000))


def _post(c: TestClient, body: bytes) -> object:
    return c.post("/api/v1/analysis/modes", content=body, headers={"Content-Type": "application/json"})


def test_healthz_answers_while_every_analysis_place_is_taken(engine: Engine, settings_env: pytest.MonkeyPatch) -> None:
    settings_env.setenv("STABDB_ANALYSIS_QUEUE", "0")
    c = _client(engine)
    assert _post(c, MALFORMED).status_code == 422  # a free place: the body is read, and refused
    assert POOL.acquire(get_settings().analysis_concurrency, 0, 0.0)  # the worker's one place, as a running analysis
    try:
        for _ in range(3):
            r = c.get("/healthz", headers={"X-Request-ID": "probe-1"})
            assert (r.status_code, r.json(), r.headers["x-request-id"]) == (200, {"status": "ok"}, "probe-1")
        head = c.head("/healthz")
        assert head.status_code == 200 and head.content == b""
        busy = assert_envelope(_post(c, MALFORMED), 503)  # refused before its body was parsed: not the 422
        assert busy["code"] == "unavailable" and "STABDB_ANALYSIS_QUEUE" in busy["message"]
        assert _post(c, MALFORMED).headers["retry-after"] == "1"  # type: ignore[attr-defined]
        assert c.get("/api/v1/configurations").status_code == 200  # reads go on
    finally:
        POOL.release()
    assert _post(c, b"[1, 2]").status_code == 422 and _post(c, MALFORMED).status_code == 422  # in again


def test_rate_limit_refuses_before_the_body_is_read(engine: Engine, settings_env: pytest.MonkeyPatch) -> None:
    settings_env.setenv("STABDB_RATE_LIMIT_PER_MINUTE", "6")  # a burst of one, then one every 10 s
    c = _client(engine)
    assert c.post("/api/v1/analysis/modes", json=navion_inline_nd()).status_code == 200
    over = assert_envelope(_post(c, MALFORMED), 429)  # not the 422 a read body would give
    assert over["code"] == "too_many_requests" and "STABDB_RATE_LIMIT_PER_MINUTE" in over["message"]
    assert 1 <= int(_post(c, MALFORMED).headers["retry-after"]) <= 10  # type: ignore[attr-defined]
    assert c.get("/healthz").status_code == 200 and c.get("/api/v1/configurations").status_code == 200
    other = _client(engine)  # another address has its own bucket
    assert _post(other, MALFORMED).status_code == 422
