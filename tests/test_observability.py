"""Request ids, structured request logs, health and readiness."""

from __future__ import annotations

import json
import logging

import pytest
from fastapi.testclient import TestClient


def test_every_response_has_a_request_id_and_one_json_log_line(client: TestClient,
                                                               caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.INFO, logger="stabdb.access"):
        r = client.get("/api/v1/configurations", headers={"X-Request-ID": "trace-123"})
        r2 = client.get("/api/v1/configurations/none-such")
    assert r.headers["x-request-id"] == "trace-123"
    rid = r2.headers["x-request-id"]
    assert len(rid) == 32 and r2.status_code == 404
    lines = [json.loads(rec.getMessage()) for rec in caplog.records if rec.name == "stabdb.access"]
    by = {ln["request_id"]: ln for ln in lines}
    assert by["trace-123"]["status"] == 200 and by["trace-123"]["path"] == "/api/v1/configurations"
    assert by[rid]["status"] == 404 and by[rid]["method"] == "GET" and by[rid]["ms"] >= 0
    bad = client.get("/healthz", headers={"X-Request-ID": "x" * 500 + "\n"})  # not echoed: a fresh id instead
    assert len(bad.headers["x-request-id"]) == 32


def test_health_and_readiness(client: TestClient) -> None:
    assert client.get("/healthz").json() == {"status": "ok"}
    ready = client.get("/readyz")
    assert ready.status_code == 200
