"""Clients behind a reverse proxy (app/proxy.py): whose forwarded address is believed, what counts as local for
open-local and the rate limit, what `stabdb serve` refuses at start; and a real nginx in front of two workers."""

from __future__ import annotations

import ipaddress
import json
import time
from collections.abc import Iterator
from pathlib import Path

import httpx
import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from app.proxy import Client, TrustedProxies, open_local_refusal
from tests.helpers.api import assert_envelope
from tests.helpers.cli import run_cli
from tests.helpers.metrics import samples, value
from tests.helpers.nginx import nginx
from tests.helpers.server import Server, chunked_post, serve
from tests.helpers.settings import settings_from

TRUSTED = TrustedProxies([ipaddress.ip_network("127.0.0.1/32"), ipaddress.ip_network("10.0.0.0/8")])


def _resolve(peer: str, trusted: TrustedProxies = TRUSTED, **headers: str) -> Client:
    return trusted.resolve(peer, [(k.replace("_", "-").lower().encode(), v.encode()) for k, v in headers.items()])


def test_the_client_is_the_right_most_address_no_trusted_proxy_wrote() -> None:
    assert _resolve("10.1.1.1", x_forwarded_for="203.0.113.9, 10.2.2.2") == Client("203.0.113.9", False, "10.1.1.1")
    # a client's own X-Forwarded-For is left of the address its proxy appended: never believed
    assert _resolve("127.0.0.1", x_forwarded_for="127.0.0.1,198.51.100.7").host == "198.51.100.7"
    assert _resolve("127.0.0.1", forwarded='for="[2001:db8::1]:4711";proto=https, For=10.0.0.2').host == "2001:db8::1"
    assert _resolve("127.0.0.1", forwarded="for=192.0.2.60:8080;by=10.0.0.1").host == "192.0.2.60"
    assert _resolve("127.0.0.1", x_forwarded_for="10.3.3.3") == Client("10.3.3.3", False, "127.0.0.1")  # all trusted
    assert _resolve("127.0.0.1", x_forwarded_for="127.0.0.2") == Client("127.0.0.2", True, "127.0.0.1")
    for unknown in ({"forwarded": "for=_hidden"}, {"forwarded": "for=unknown"}, {"x_forwarded_for": "junk"},
                    {"x_forwarded_for": "192.0.2.1", "forwarded": "for=192.0.2.2"}):  # two headers disagreeing
        assert _resolve("127.0.0.1", **unknown) == Client("127.0.0.1", False, "127.0.0.1"), unknown
    assert _resolve("127.0.0.1", x_forwarded_for="192.0.2.1", forwarded="for=192.0.2.1").host == "192.0.2.1"


def test_a_trusted_proxy_also_says_the_scheme(monkeypatch: pytest.MonkeyPatch) -> None:
    import asyncio

    from app.proxy import ClientAddress

    seen: list[tuple[str, object]] = []

    async def inner(scope: dict, _r: object, _s: object) -> None:  # type: ignore[type-arg]
        seen.append((scope["scheme"], scope["client"]))

    headers = [(b"x-forwarded-proto", b"https"), (b"x-forwarded-for", b"192.0.2.8")]
    with settings_from(monkeypatch, STABDB_TRUSTED_PROXIES="127.0.0.1"):
        for peer in ("127.0.0.1", "127.0.0.9"):
            scope = {"type": "http", "scheme": "http", "headers": headers, "client": (peer, 1)}
            asyncio.run(ClientAddress(inner)(scope, None, None))  # type: ignore[arg-type]
    assert seen == [("https", ("192.0.2.8", 0)), ("http", ("127.0.0.9", 1))]  # believed from the trusted one only


def test_what_counts_as_local() -> None:
    nobody = TrustedProxies([])
    assert _resolve("127.0.0.1", nobody) == Client("127.0.0.1", True, "127.0.0.1")  # a local client
    # forwarded by a proxy nobody declared (one on this host): the headers are believed for nothing, not local
    assert _resolve("127.0.0.1", nobody, x_forwarded_for="127.0.0.1") == Client("127.0.0.1", False, "127.0.0.1")
    assert _resolve("::1", nobody, forwarded="for=127.0.0.1").local is False
    assert _resolve("127.0.0.1").local is False  # a trusted proxy that did not say whom it forwarded
    assert _resolve("192.0.2.5", x_forwarded_for="127.0.0.1") == Client("192.0.2.5", False, "192.0.2.5")


def test_serve_refuses_open_local_with_a_proxy_on_another_host(engine: Engine) -> None:
    assert open_local_refusal("127.0.0.1", TRUSTED) is not None  # 10.0.0.0/8 is not this host
    here = TrustedProxies([ipaddress.ip_network("127.0.0.0/8"), ipaddress.ip_network("::1/128")])
    assert open_local_refusal("127.0.0.1", here) is None and open_local_refusal("localhost", here) is None
    assert "non-loopback" in str(open_local_refusal("0.0.0.0", here))
    r = run_cli(engine, "serve", "--port", "1", STABDB_WRITE_AUTH="open-local", STABDB_TRUSTED_PROXIES="192.0.2.10")
    assert r.returncode == 2 and "192.0.2.10/32" in r.stderr


CFG = {"slug": "px", "name": "p", "vehicle_kind": "aircraft", "s_ref": 1.0, "b_ref": 1.0, "c_ref": 1.0}


def test_open_local_refuses_a_forwarded_request_from_an_undeclared_proxy(engine: Engine,
                                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    from app.main import create_app

    with settings_from(monkeypatch, STABDB_WRITE_AUTH="open-local"):
        local = TestClient(create_app(), raise_server_exceptions=False, client=("127.0.0.1", 5000))
        err = assert_envelope(local.post("/api/v1/configurations", json=CFG,
                                         headers={"X-Forwarded-For": "203.0.113.4"}), 401)
        assert "STABDB_TRUSTED_PROXIES" in err["message"] and err["details"][0]["field"] == "X-Forwarded-For"
        assert local.post("/api/v1/configurations", json=CFG).status_code == 201  # no header: the local client


ROW = {"configuration": "saccon", "source": "seed001-saccon-fluent", "coefficient": "Cm_q", "mach": 0.3,
       "alpha_deg": 1.5, "beta_deg": 0.0, "value": -1.0}


def _from(address: str, base: str) -> httpx.Client:
    """A client whose connections come from ``address`` (any of 127.0.0.0/8 is this host)."""
    return httpx.Client(base_url=base, transport=httpx.HTTPTransport(local_address=address), timeout=30)


@pytest.fixture(scope="module", params=["sqlite", "postgres"])
def proxied(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Server, str, Path]]:
    """`stabdb serve --workers 2` behind nginx (open-local, nginx trusted), and the server's JSON log."""
    from tests.helpers.db import PG_URL

    if request.param == "postgres" and not PG_URL:
        pytest.skip("STABDB_TEST_POSTGRES_URL not set")
    tmp = tmp_path_factory.mktemp(f"proxy-{request.param}")
    log = tmp / "server.log"
    with serve(request.param, tmp, workers=2, log=log, STABDB_WRITE_AUTH="open-local", STABDB_TRUSTED_PROXIES="127.0.0.1",
               STABDB_RATE_LIMIT_PER_MINUTE="6", STABDB_RATE_LIMIT_LOOPBACK="true", STABDB_MAX_UPLOAD_MB="1",
               STABDB_LOG_FORMAT="json", STABDB_INGEST_PROCESSES="0") as server, \
            nginx(tmp / "nginx", [server.base.removeprefix("http://")]) as front:
        yield server, front, log


def test_behind_nginx_the_client_is_the_one_nginx_saw(proxied: tuple[Server, str, Path]) -> None:
    server, front, log = proxied
    with _from("127.0.0.2", front) as c:
        # open-local: the proxied client 127.0.0.2 is on this host; what it says itself in X-Forwarded-For is not believed
        r = c.post("/api/v1/derivatives", json={"values": [ROW]}, headers={"X-Forwarded-For": "198.51.100.1",
                                                                           "X-Request-ID": "via-nginx-1"})
        assert r.status_code == 201, r.text
        assert c.get(f"/api/v1/ingest/{r.json()['batch']}").json()["created_by"] == "open-local 127.0.0.2"
        # the rate limit keys the proxied client: 6 a minute, a burst of 1 per worker, so of 4 at least 2 are refused
        refused = [c.post("/api/v1/analysis/modes", json={}) for _ in range(4)]
        limited = [assert_envelope(x, 429) for x in refused if x.status_code == 429]
        assert limited and all("from address 127.0.0.2" in e["message"] for e in limited), [x.text for x in refused]
        # a body past STABDB_MAX_UPLOAD_MB, declared or streamed chunked through nginx: StabDB's own 413
        big = c.post("/api/v1/ingest/stream?file_name=a.csv", content=b"x" * (3 * 1024 * 1024),
                     headers={"Content-Type": "text/csv"})
        assert assert_envelope(big, 413)["code"] == "too_large"
    status, sent, _ = chunked_post(front, "/api/v1/ingest/stream?file_name=b.csv", {"Content-Type": "text/csv"},
                                   total=16 * 1024 * 1024)
    assert status == 413 and sent < 16 * 1024 * 1024, (status, sent)
    # straight to the server from nginx's own address: a trusted proxy, so a forwarded address is believed...
    direct = httpx.post(server.base + "/api/v1/derivatives", json={"values": [ROW]},
                        headers={"X-Forwarded-For": "203.0.113.4", "X-Request-ID": "direct-1"})
    assert "not local" not in assert_envelope(direct, 401)["message"]  # a remote client: a key is needed
    # ...and without one the request is not local either (the proxy did not say whom it forwarded)
    assert "not local" in assert_envelope(httpx.post(server.base + "/api/v1/derivatives", json={"values": [ROW]}),
                                          401)["message"]
    lines = [json.loads(ln) for ln in log.read_text().splitlines() if ln.strip()]  # every line JSON
    access = [ln for ln in lines if ln["logger"] == "stabdb.access"]
    mine = next(ln for ln in access if ln["request_id"] == "via-nginx-1")
    assert (mine["client"], mine["peer"], mine["status"], mine["route"]) == ("127.0.0.2", "127.0.0.1", 201,
                                                                             "/api/v1/derivatives")
    assert next(ln["client"] for ln in access if ln["request_id"] == "direct-1") == "203.0.113.4"
    assert all(len(ln["request_id"]) >= 1 for ln in lines) and len({ln["request_id"] for ln in access}) == len(access)


def test_metrics_behind_nginx_are_summed_over_both_workers(proxied: tuple[Server, str, Path]) -> None:
    server, front, _log = proxied
    with _from("127.0.0.3", front) as c:
        # each worker's gauge, summed: one exposition for both (the second may still be starting: up to 30 s)
        deadline = time.monotonic() + 30
        while value(samples(c.get("/metrics").text), "stabdb_worker_processes") != 2:
            assert time.monotonic() < deadline, c.get("/metrics").text
            time.sleep(0.2)
        before = samples(c.get("/metrics").text)
        for _ in range(6):  # the kernel hands each connection to either worker
            assert c.get("/api/v1/sources", headers={"Connection": "close"}).status_code == 200
        after = samples(c.get("/metrics").text)
    labels = {"route": "/api/v1/sources", "method": "GET", "status": "200"}
    assert value(after, "stabdb_http_requests_total", **labels) - value(before, "stabdb_http_requests_total", **labels) == 6
    shared = list(server.spool.glob("stabdb-metrics-*"))  # TMPDIR of the server (tests/helpers/server.py)
    assert len(shared) == 1 and list(shared[0].glob("counter_*.db"))
