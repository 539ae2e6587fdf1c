"""/metrics on both engines (app/metrics.py): what it counts, and who may read it. The sums over several workers
are checked behind nginx, on `stabdb serve --workers 2` (tests/test_proxy.py)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from app import metrics
from app.auth.service import create_key
from app.db import session_factory
from tests.helpers.api import assert_envelope
from tests.helpers.metrics import samples, value
from tests.helpers.settings import settings_from

ROW = {"configuration": "btt-missile", "source": "seed003-btt-datcom", "coefficient": "Cm_q", "mach": 0.8,
       "alpha_deg": 13.5, "beta_deg": 0.0, "value": -7.0}
CURVE = {"configuration": "btt-missile", "coefficient": "Cm_q", "mach": 0.8}


def _scrape(client: TestClient) -> dict[tuple[str, frozenset[tuple[str, str]]], float]:
    r = client.get("/metrics")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/plain; version=")
    return samples(r.text)


def test_requests_latency_ingests_cache_and_pool_are_counted(seeded: Engine, client: TestClient,
                                                             anonymous: TestClient) -> None:
    before = _scrape(client)
    assert anonymous.post("/api/v1/configurations", json={}).status_code == 401  # refused before routing
    for _ in range(3):
        assert client.get("/api/v1/configurations").status_code == 200
    assert client.get("/api/v1/configurations/none-such").status_code == 404
    assert client.post("/api/v1/derivatives", json={"values": [ROW]}).status_code == 201
    conflict = client.post("/api/v1/derivatives", json={"values": [{**ROW, "value": -6.0}]})
    assert conflict.status_code == 422, conflict.text  # another value where one is stored: rejected
    for _ in range(2):
        assert client.get("/api/v1/curves", params=CURVE).status_code == 200
    after = _scrape(client)

    def delta(name: str, **labels: str) -> float:
        return value(after, name, **labels) - value(before, name, **labels)

    route = {"route": "/api/v1/configurations", "method": "GET"}
    assert delta("stabdb_http_requests_total", **route, status="200") == 3
    assert delta("stabdb_http_requests_total", route="/api/v1/configurations/{slug}", method="GET", status="404") == 1
    assert delta("stabdb_http_request_duration_seconds_count", **route) == 3
    assert delta("stabdb_http_requests_total", route="/api/v1/configurations", method="POST", status="401") == 1
    assert delta("stabdb_http_request_duration_seconds_bucket", **route, le="+Inf") == 3
    assert delta("stabdb_ingest_batches_total", status="committed") == 1
    assert delta("stabdb_ingest_batches_total", status="rejected") == 1
    assert delta("stabdb_ingest_rows_total", outcome="inserted") == 1
    assert delta("stabdb_query_cache_lookups_total", result="hit") >= 1  # the second curve read
    assert delta("stabdb_query_cache_lookups_total", result="miss") >= 1
    assert value(after, "stabdb_db_connections", state="open") >= 1
    assert value(after, "stabdb_db_connections", state="in_use") >= 0


def test_heavy_refusals_are_counted(engine: Engine, monkeypatch: pytest.MonkeyPatch) -> None:
    from app.main import create_app

    with settings_from(monkeypatch, STABDB_RATE_LIMIT_PER_MINUTE="6"):
        c = TestClient(create_app(), raise_server_exceptions=False, client=("192.0.2.77", 1000))
        before = value(_scrape(c), "stabdb_heavy_refusals_total", reason="rate_limit")
        answers = [c.post("/api/v1/analysis/modes", json={}).status_code for _ in range(3)]
        assert answers.count(429) >= 2, answers  # a burst of one (the bucket is the process's), then refused
        assert value(_scrape(c), "stabdb_heavy_refusals_total", reason="rate_limit") - before == answers.count(429)


def test_metrics_can_be_keyed(engine: Engine, monkeypatch: pytest.MonkeyPatch) -> None:
    from app.main import create_app

    with session_factory()() as db:
        _, key = create_key(db, "reader", "scraper")
    with settings_from(monkeypatch, STABDB_METRICS_AUTH="required"):
        anonymous = TestClient(create_app(), raise_server_exceptions=False)
        assert "key" in assert_envelope(anonymous.get("/metrics"), 401)["message"]
        keyed = anonymous.get("/metrics", headers={"Authorization": f"Bearer {key}"})
        assert keyed.status_code == 200 and "stabdb_http_requests_total" in keyed.text
    assert TestClient(create_app()).get("/metrics").status_code == 200  # open by default


def test_several_workers_share_a_directory_emptied_at_start(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    assert metrics.MULTIPROC_ENV not in os.environ  # set and unset here by hand: monkeypatch would put back a stale one
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", None)  # TMPDIR read again
    try:
        assert metrics.prepare_multiprocess(1) == (None, False)  # one worker: in memory
        made, ours = metrics.prepare_multiprocess(2)
        assert ours and made is not None and made.parent == tmp_path and os.environ[metrics.MULTIPROC_ENV] == str(made)
        given = tmp_path / "given"
        given.mkdir()
        (given / "counter_123.db").write_bytes(b"old run")
        os.environ[metrics.MULTIPROC_ENV] = str(given)
        assert metrics.prepare_multiprocess(4) == (given, False) and not list(given.iterdir())
        metrics.finish_multiprocess(given, False)
        metrics.finish_multiprocess(made, True)
        assert given.is_dir() and not made.exists()  # the operator's directory stays
    finally:
        os.environ.pop(metrics.MULTIPROC_ENV, None)
