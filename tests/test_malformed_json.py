"""Malformed JSON is a 422 in the error envelope on every JSON route, with a key and without (a route that needs a
key answers 401 first), in process on both engines and from a real server."""

from __future__ import annotations

from collections.abc import Iterator

import httpx
import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from app.main import app
from tests.helpers.api import assert_envelope
from tests.helpers.openapi import Operation, operations
from tests.helpers.server import Server, serve_param
from tests.helpers.settings import settings_from

BROKEN = [b'{"__invalid__":', b"{", b'{"a": 1}}', b"[1, 2", b"nul", b'{"a": "\x80"}', b"\xff\xfe\x00", b"{'a': 1}"]
JSON = {"content-type": "application/json"}


def _json_ops() -> list[Operation]:
    return [op for op in operations(app.openapi()) if "application/json" in op.content()]


def _assert_malformed(resp: httpx.Response, op: Operation, body: bytes) -> None:
    err = assert_envelope(resp, 422)
    assert err["code"] == "invalid" and err["details"][0]["field"] == "body", (op.path, body, err)
    assert "not valid JSON" in err["message"], (op.path, body, err)


def test_every_json_route_refuses_malformed_json(client: TestClient, anonymous: TestClient) -> None:
    ops = _json_ops()
    assert len(ops) >= 19
    keyless = 0
    for op in ops:
        needs_key = anonymous.request(op.method, op.url).status_code == 401
        keyless += needs_key
        for body in BROKEN:
            _assert_malformed(client.request(op.method, op.url, content=body, headers=JSON), op, body)
            resp = anonymous.request(op.method, op.url, content=body, headers=JSON)
            if needs_key:
                assert_envelope(resp, 401)
            else:
                _assert_malformed(resp, op, body)
    assert keyless >= 8  # configurations, sources, mass cases, geometry, derivatives, estimate, keys


def test_the_reported_estimate_body_is_a_422_not_a_500(client: TestClient) -> None:
    """`{"__invalid__":` to the estimate (which reads its JSON by hand) was an IndexError."""
    resp = client.post("/api/v1/estimate/datcom", content=b'{"__invalid__":', headers=JSON)
    err = assert_envelope(resp, 422)
    assert err["message"].startswith("invalid body: not valid JSON") and "EOF" in err["message"]
    # FastAPI's own parse names the character where it stopped
    err = assert_envelope(client.post("/api/v1/convert/units", content=b'{"__invalid__":', headers=JSON), 422)
    assert err["details"][0]["message"].startswith("not valid JSON at character 15")


def test_with_keyed_reads_a_missing_key_comes_before_the_parse(engine: Engine, monkeypatch: pytest.MonkeyPatch) -> None:
    anonymous = TestClient(app, raise_server_exceptions=False)
    with settings_from(monkeypatch, STABDB_READ_AUTH="required"):
        for op in _json_ops():
            assert_envelope(anonymous.request(op.method, op.url, content=BROKEN[0], headers=JSON), 401)


@pytest.fixture(params=["sqlite", "postgres"])
def server(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    with serve_param(request, tmp_path_factory, "malformed") as s:
        yield s


def test_a_real_server_refuses_malformed_json_on_every_json_route(server: Server) -> None:
    admin = {"Authorization": f"Bearer {server.admin}", **JSON}
    with httpx.Client(base_url=server.base, timeout=30) as c:
        for op in _json_ops():
            for body in BROKEN[:3]:
                _assert_malformed(c.request(op.method, op.url, content=body, headers=admin), op, body)
