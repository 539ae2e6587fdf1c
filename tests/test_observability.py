"""Request ids, the request log in its two formats, health and readiness."""

from __future__ import annotations

import json
import logging

import pytest
from fastapi.testclient import TestClient

from app.observability import JsonFormatter, RequestIdFilter, log_config
from tests.helpers.api import assert_envelope


def test_every_response_has_a_request_id_and_one_access_line(client: TestClient,
                                                             caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.INFO, logger="stabdb.access"):
        r = client.get("/api/v1/configurations", headers={"X-Request-ID": "trace-123"})
        r2 = client.get("/api/v1/configurations/none-such")
    assert r.headers["x-request-id"] == "trace-123"
    rid = r2.headers["x-request-id"]
    assert len(rid) == 32 and r2.status_code == 404
    records = [rec for rec in caplog.records if rec.name == "stabdb.access"]
    assert "GET /api/v1/configurations 200 " in records[0].getMessage()  # the text format, for people
    lines = [json.loads(JsonFormatter().format(rec)) for rec in records]  # STABDB_LOG_FORMAT=json
    by = {ln["request_id"]: ln for ln in lines}
    assert by["trace-123"]["status"] == 200 and by["trace-123"]["path"] == "/api/v1/configurations"
    assert by[rid]["status"] == 404 and by[rid]["method"] == "GET" and by[rid]["ms"] >= 0
    assert by[rid]["route"] == "/api/v1/configurations/{slug}" and by[rid]["logger"] == "stabdb.access"
    bad = client.get("/healthz", headers={"X-Request-ID": "x" * 500 + "\n"})  # not echoed: a fresh id instead
    assert len(bad.headers["x-request-id"]) == 32


def test_error_envelopes_repeat_the_request_id(client: TestClient) -> None:
    err = assert_envelope(client.get("/api/v1/configurations/none-such", headers={"X-Request-ID": "e-1"}), 404)
    assert err["request_id"] == "e-1"
    big = client.post("/api/v1/configurations", content=b"{" * (3 * 1024 * 1024),  # refused before the router
                      headers={"Content-Type": "application/json", "X-Request-ID": "e-2"})
    assert assert_envelope(big, 413)["request_id"] == "e-2"
    assert_envelope(client.post("/api/v1/configurations", json={"slug": "x"}), 422)  # a fresh id, the same in both


def test_log_formats_text_by_default_json_on_request() -> None:
    text, js = log_config("text"), log_config("json")
    assert "request_id" in text["formatters"]["stabdb"]["fmt"]
    assert {f["()"] for f in js["formatters"].values()} == {"app.observability.JsonFormatter"}
    assert all(h["filters"] == ["request_id"] for h in js["handlers"].values())
    rec = logging.LogRecord("uvicorn.error", logging.ERROR, __file__, 1, "boom %s", ("x",), None)
    RequestIdFilter().filter(rec)
    assert json.loads(JsonFormatter().format(rec)) | {"ts": None} == {
        "ts": None, "level": "error", "logger": "uvicorn.error", "message": "boom x", "request_id": "-"}


def test_health_and_readiness(client: TestClient) -> None:
    assert client.get("/healthz").json() == {"status": "ok"}
    ready = client.get("/readyz")
    assert ready.status_code == 200
