from __future__ import annotations

from fastapi.testclient import TestClient

from tests.helpers.api import assert_envelope

SRC = {"slug": "ames-6x6", "kind": "measured", "name": "Ames 6x6", "facility": "NASA Ames", "default_k": 0.08}


def test_create_get_patch(client: TestClient) -> None:
    assert client.post("/api/v1/sources", json=SRC).status_code == 201
    assert client.get("/api/v1/sources/ames-6x6").json()["default_k"] == 0.08
    r = client.patch("/api/v1/sources/ames-6x6", json={"citation": "NAE LR-xxx"})
    assert r.json()["citation"] == "NAE LR-xxx"
    assert [s["slug"] for s in client.get("/api/v1/sources").json()] == ["ames-6x6"]


def test_bad_kind_and_unknown_slug(client: TestClient) -> None:
    err = assert_envelope(client.post("/api/v1/sources", json={**SRC, "kind": "guess"}), 422)
    assert err["details"][0]["field"] == "kind" and err["details"][0]["value"] == "guess"
    err = assert_envelope(client.get("/api/v1/sources/nope"), 404)
    assert err["details"][0]["value"] == "nope"


def test_seed_sources_have_the_kinds_the_papers_give(client: TestClient, seeded: object) -> None:
    kinds = {s["slug"]: s["kind"] for s in client.get("/api/v1/sources").json()}
    assert kinds["seed003-btt-datcom"] == "estimated"  # AEDC missile sensitivity: DATCOM estimates
    assert kinds["seed003-ytt-tunnel"] == "measured"  # AEDC missile sensitivity: tunnel data
    assert kinds["seed001-saccon-fluent"] == "cfd"
