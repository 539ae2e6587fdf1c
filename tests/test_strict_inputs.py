"""Strict inputs: an unknown query parameter, form field or JSON field is a 422 naming it (and the nearest known
name), on every route; a missing key is a 401 first (docs/conventions.md, "Strict inputs")."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any, get_args

import httpx
import pytest
from fastapi.testclient import TestClient
from pydantic import BaseModel
from sqlalchemy import Engine

from app.main import app
from tests.helpers.api import assert_envelope, count_values
from tests.helpers.decks import ex3
from tests.helpers.openapi import Operation, form_files, operations
from tests.helpers.server import Server, serve_param
from tests.helpers.settings import settings_from

UNKNOWN = "zzqx"  # no route takes anything near it


def _unknown_named(resp: httpx.Response, name: str, kind: str) -> dict[str, Any]:
    err = assert_envelope(resp, 422)
    first = err["details"][0]
    assert first["field"] == name and first["message"].startswith(f"unknown {kind}"), err
    assert err["message"].startswith(f"{name}: unknown {kind}"), err
    return err


def _bare(c: TestClient, op: Operation, params: dict[str, str] | None = None) -> httpx.Response:
    return c.request(op.method, op.url, params=params)


def test_every_operation_refuses_an_unknown_query_parameter(client: TestClient, anonymous: TestClient) -> None:
    """Every operation of the OpenAPI document (and HEAD beside each GET), with a key and without. Without one,
    a route that needs a key answers 401 before it looks at the query (as the same request without the unknown
    parameter does); every other answer is the 422 naming the parameter."""
    walked = keyless = 0
    for op in operations(app.openapi()):
        _unknown_named(_bare(client, op, {UNKNOWN: "1"}), UNKNOWN, "parameter")
        if op.method == "get":
            head = client.head(op.url, params={UNKNOWN: "1"})
            assert head.status_code == 422 and head.content == b"", op.path
        if _bare(anonymous, op).status_code == 401:  # the route needs a key
            assert_envelope(_bare(anonymous, op, {UNKNOWN: "1"}), 401)
            keyless += 1
        else:
            _unknown_named(_bare(anonymous, op, {UNKNOWN: "1"}), UNKNOWN, "parameter")
        walked += 1
    assert walked == len([1 for ops in app.openapi()["paths"].values() for _ in ops]) > 40
    assert keyless >= 15  # every write, and the admin's key routes


def test_with_keyed_reads_a_missing_key_comes_first(engine: Engine, monkeypatch: pytest.MonkeyPatch) -> None:
    anonymous = TestClient(app, raise_server_exceptions=False)
    with settings_from(monkeypatch, STABDB_READ_AUTH="required"):
        for op in operations(app.openapi()):
            resp = _bare(anonymous, op, {UNKNOWN: "1"})
            if op.path.startswith("/api/"):
                assert_envelope(resp, 401)
            else:  # /healthz and /readyz stay open
                _unknown_named(resp, UNKNOWN, "parameter")


def test_a_misspelt_parameter_is_named_with_the_nearest_known_one(client: TestClient, seeded: Engine) -> None:
    q = {"configuration": "btt-missile", "coefficient": "Cm_q", "mach": "0.8"}
    err = _unknown_named(client.get("/api/v1/curves", params={**q, "unit": "per_deg"}), "unit", "parameter")
    assert err["message"] == "unit: unknown parameter; did you mean units?"
    assert err["details"][0]["value"] == "per_deg"
    assert client.get("/api/v1/curves", params={**q, "units": "per_deg"}).status_code == 200
    err = _unknown_named(client.get("/api/v1/values/interpolate", params={**q, "alpha_deg": "2", "alpha": "3"}),
                         "alpha", "parameter")
    assert err["message"].endswith("did you mean alpha_deg?")
    # a parameter of another part of the request says where it belongs
    err = assert_envelope(client.post("/api/v1/ingest?dry_run=true", files={"file": ("a.csv", b"x\n")}), 422)
    assert err["details"][0]["field"] == "dry_run" and "form field" in err["message"]
    err = assert_envelope(client.post("/api/v1/derivatives?on_conflict=skip", json={}), 422)
    assert err["details"][0]["field"] == "on_conflict" and "body" in err["message"]


def test_every_form_route_refuses_an_unknown_form_field(client: TestClient, anonymous: TestClient) -> None:
    schema = app.openapi()
    walked = 0
    for op in operations(schema):
        files = form_files(schema, op)
        if not files:
            continue
        upload = {f: ("x.csv", b"a,b\n1,2\n") for f in files}
        resp = client.request(op.method, op.url, files=upload, data={UNKNOWN: "1"})
        assert _unknown_named(resp, UNKNOWN, "form field")["details"][0]["value"] == "1"
        if _bare(anonymous, op).status_code == 401:
            assert_envelope(anonymous.request(op.method, op.url, files=upload, data={UNKNOWN: "1"}), 401)
        else:
            _unknown_named(anonymous.request(op.method, op.url, files=upload, data={UNKNOWN: "1"}), UNKNOWN,
                           "form field")
        walked += 1
    assert walked == 4  # ingest, reduction, import, estimate
    err = _unknown_named(client.post("/api/v1/ingest", files={"file": ("a.csv", b"x\n")}, data={"dry_runn": "true"}),
                         "dry_runn", "form field")
    assert err["message"].endswith("did you mean dry_run?")


def test_every_json_route_refuses_an_unknown_field(client: TestClient, anonymous: TestClient) -> None:
    walked = 0
    for op in operations(app.openapi()):
        if "application/json" not in op.content():
            continue
        for c in (client, anonymous):
            resp = c.request(op.method, op.url, json={UNKNOWN: 1})
            if c is anonymous and _bare(anonymous, op).status_code == 401:
                assert_envelope(resp, 401)
                continue
            err = assert_envelope(resp, 422)
            assert err["details"][0]["field"] == UNKNOWN, (op.path, err)
            assert err["details"][0]["message"].startswith("unknown field"), (op.path, err)
        walked += 1
    assert walked >= 19  # every JSON body of the API


def test_a_nested_unknown_field_is_named_with_its_neighbours(client: TestClient) -> None:
    body = {"from": "per_rad", "to": "per_deg", "derivatives": {"Cm_q": -10.0}}
    assert client.post("/api/v1/convert/units", json=body).status_code == 200
    err = assert_envelope(client.post("/api/v1/convert/units", json={**body, "too": "per_deg"}), 422)
    assert err["message"] == "too: unknown field; did you mean to?"
    err = assert_envelope(client.post("/api/v1/estimate/datcom", json={
        "configuration": "x", "conditions": {"mach": [0.2], "alpha_deg": [0.0], "machs": [0.3]}}), 422)
    assert err["message"] == "conditions.machs: unknown field; did you mean mach?"
    err = assert_envelope(client.post("/api/v1/analysis/modes", json={"stored": {
        "configuration": "x", "mach": 0.8, "altitude_m": 0.0, "altitudee": 1}}), 422)
    unknown = [d for d in err["details"] if d["field"] == "stored.altitudee"]
    assert unknown and unknown[0]["message"].startswith("unknown field"), err


def _models(tp: Any, seen: set[type[BaseModel]]) -> None:
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        if tp in seen:
            return
        seen.add(tp)
        for f in tp.model_fields.values():
            _models(f.annotation, seen)
    for arg in get_args(tp):
        _models(arg, seen)


def test_every_request_model_forbids_extra_fields() -> None:
    """Every pydantic model a JSON body (or part of one) is validated with: FastAPI's declared bodies and the
    estimate's body validated by hand."""
    from app.errors import api_routes
    from app.estimates.schemas import EstimateRequest

    seen: set[type[BaseModel]] = set()
    for _, route in api_routes(app.router.routes):
        for param in route.dependant.body_params:
            _models(param.field_info.annotation, seen)
    _models(EstimateRequest, seen)
    assert len(seen) > 25
    lax = sorted(m.__name__ for m in seen if m.model_config.get("extra") != "forbid")
    assert lax == []


def test_dry_run_in_the_query_means_what_it_means_in_the_body(client: TestClient, engine: Engine) -> None:
    assert client.post("/api/v1/estimate/datcom", files={"file": ("ex3.dcm", ex3().encode())}).status_code == 201
    body = {"configuration": "example-3-wing-body-tail", "source": "m02",
            "conditions": {"mach": [0.2, 0.4], "alpha_deg": [0.0, 5.0]}}
    before = count_values(engine)
    r = client.post("/api/v1/estimate/datcom?dry_run=true", json=body)
    assert r.status_code == 200 and r.json()["status"] == "dry_run", r.text
    assert r.json()["estimate"]["values"]["CL_alpha"][0][0] > 0 and count_values(engine) == before
    r = client.post("/api/v1/estimate/datcom?dry_run=true", json={**body, "dry_run": True})
    assert r.status_code == 200 and count_values(engine) == before
    err = assert_envelope(client.post("/api/v1/estimate/datcom?dry_run=true", json={**body, "dry_run": False}), 422)
    assert err["details"][0]["field"] == "dry_run"
    r = client.post("/api/v1/estimate/datcom?dry_run=true", files={"file": ("ex3.dcm", ex3().encode())},
                    data={"source": "deck-dry"})
    assert r.status_code == 200 and r.json()["status"] == "dry_run" and count_values(engine) == before
    r = client.post("/api/v1/estimate/datcom?dry_run=false", json=body)
    assert r.status_code == 201 and count_values(engine) == before + r.json()["inserted"] > before


@pytest.fixture(params=["sqlite", "postgres"])
def server(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    with serve_param(request, tmp_path_factory, "strict") as s:
        yield s


def test_a_real_server_refuses_unknown_inputs(server: Server) -> None:
    key = {"Authorization": f"Bearer {server.key}"}
    with httpx.Client(base_url=server.base, timeout=30) as c:
        r = c.get("/api/v1/curves", params={"configuration": "btt-missile", "coefficient": "Cm_q", "mach": 0.8,
                                            "unit": "per_deg"})
        assert assert_envelope(r, 422)["message"] == "unit: unknown parameter; did you mean units?"
        r = c.post("/api/v1/ingest", headers=key, files={"file": ("a.csv", b"x\n")}, data={"dry_runn": "1"})
        assert assert_envelope(r, 422)["details"][0]["field"] == "dry_runn"
        assert_envelope(c.post("/api/v1/ingest", files={"file": ("a.csv", b"x\n")}, data={"dry_runn": "1"}), 401)
        batches = len(c.get("/api/v1/ingest").json())
        r = c.post("/api/v1/estimate/datcom?dry_run=true", headers=key, json={  # the Navion's geometry is seeded
            "configuration": "navion", "conditions": {"mach": [0.2], "alpha_deg": [0.0, 2.0]}})
        assert r.status_code == 200 and r.json()["status"] == "dry_run" and r.json()["inserted"] > 0, r.text
        assert len(c.get("/api/v1/ingest").json()) == batches  # nothing stored
        r = c.post("/api/v1/convert/units", json={"from": "per_rad", "to": "per_deg", "derivatives": {}, "too": 1})
        assert assert_envelope(r, 422)["message"].startswith("too: unknown field")
