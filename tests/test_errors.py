"""One error envelope for every 4xx and 5xx, on every route."""

from __future__ import annotations

from fastapi.testclient import TestClient

from app.main import app
from tests.helpers.api import assert_envelope


def test_every_route_answers_errors_in_the_envelope(client: TestClient, anonymous: TestClient) -> None:
    """Walk every operation of the OpenAPI document with a request it must refuse (bad path value or bad body),
    with a key and without one."""
    import re

    walked = 0
    for path, ops in app.openapi()["paths"].items():
        if not path.startswith("/api/"):
            continue
        for method in ops:
            url = re.sub(r"\{[^}]+\}", "999999", path.replace("{slug}", "no-such-slug").replace("{name}", "NoSuchName"))
            for c in (client, anonymous):
                if method in ("post", "put", "patch"):
                    resp = c.request(method, url, content=b"{not json", headers={"content-type": "application/json"})
                else:
                    resp = c.request(method, url, params={"mach": "not-a-number"} if "{" not in path else None)
                if resp.status_code < 400:
                    continue  # e.g. a list route ignores nothing it was given: fine
                assert_envelope(resp, resp.status_code)
                walked += 1
        # a method the path does not have: 405 in the envelope, Allow listing the declared ones
        resp = client.request("TRACE", re.sub(r"\{[^}]+\}", "1", path))  # "1": a slug, a name or a batch number
        err = assert_envelope(resp, 405)
        assert err["code"] == "method_not_allowed"
        declared = {m.upper() for m in ops} | ({"HEAD"} if "get" in ops else set())
        allow = set(resp.headers["allow"].split(", "))
        # a concrete path lists its own methods only (POST /ingest/stream is not also /ingest/{batch})
        assert allow == declared if "{" not in path else allow >= declared, (path, allow)
    assert walked > 40


def test_unknown_route_and_wrong_method(client: TestClient) -> None:
    assert_envelope(client.get("/api/v1/nothing-here"), 404)
    assert_envelope(client.delete("/api/v1/configurations"), 405)
    # a batch is a number: /ingest/stream is the upload route only, and /ingest/abc no route at all
    resp = client.get("/api/v1/ingest/stream")
    assert assert_envelope(resp, 405) and resp.headers["allow"] == "POST"
    assert_envelope(client.get("/api/v1/ingest/abc"), 404)
    assert client.get("/api/v1/ingest/999999").status_code == 404


def test_query_validation_names_the_field(client: TestClient) -> None:
    err = assert_envelope(client.get("/api/v1/derivatives", params={"alpha_deg": 200}), 422)
    assert err["details"][0]["field"] == "alpha_deg" and err["details"][0]["value"] == "200"


def test_unhandled_error_is_a_500_envelope_without_trace(client: TestClient) -> None:
    @app.get("/api/v1/_boom_for_test", include_in_schema=False)
    def boom() -> None:
        raise RuntimeError("secret internals")

    app.router.routes.insert(0, app.router.routes.pop())  # ahead of the static mount at "/"
    try:
        resp = client.get("/api/v1/_boom_for_test")
        err = assert_envelope(resp, 500)
        assert "secret" not in resp.text and "Traceback" not in resp.text
        assert err["code"] == "internal"
    finally:
        app.router.routes[:] = [r for r in app.router.routes if getattr(r, "path", "") != "/api/v1/_boom_for_test"]


def test_api_docs_are_served_without_a_cdn(client: TestClient) -> None:
    r = client.get("/docs")
    assert r.status_code == 200 and "/vendor/swagger-ui/swagger-ui-bundle.js" in r.text
    assert "cdn.jsdelivr" not in r.text and "unpkg" not in r.text
    assert client.get("/vendor/swagger-ui/swagger-ui-bundle.js").status_code == 200
    assert client.get("/vendor/swagger-ui/swagger-ui.css").status_code == 200


def test_nul_characters_are_a_422_not_a_database_error(client: TestClient) -> None:
    """Found by the schemathesis run: PostgreSQL text cannot hold NUL; the answer must be a 4xx, never a 500."""
    resp = client.get("/api/v1/index", params={"configuration": "\x00"})
    assert resp.status_code in (404, 422)
    assert_envelope(resp, resp.status_code)
    resp = client.post("/api/v1/sources", json={"slug": "nul-src", "kind": "cfd", "name": "a\x00b"})
    assert resp.status_code in (201, 422)  # SQLite stores NUL; PostgreSQL refuses it with a 422
    if resp.status_code == 422:
        assert_envelope(resp, 422)
