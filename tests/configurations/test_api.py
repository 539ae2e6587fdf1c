from __future__ import annotations

from fastapi.testclient import TestClient

from tests.helpers.api import assert_envelope

CFG = {"slug": "f16-like", "name": "F-16-like", "vehicle_kind": "aircraft", "s_ref": 27.87, "b_ref": 9.144,
       "c_ref": 3.45, "mrp_x": 0.35, "mrp_datum": "fraction of c from LE",
       "mass_cases": [{"name": "nominal", "mass": 9295.0, "ix": 12875.0, "iy": 75674.0, "iz": 85552.0, "ixz": 1331.0}]}


def test_create_get_list_patch(client: TestClient) -> None:
    r = client.post("/api/v1/configurations", json=CFG)
    assert r.status_code == 201, r.text
    got = client.get("/api/v1/configurations/f16-like").json()
    assert got["mass_cases"][0]["ixz"] == 1331.0 and got["b_ref"] == 9.144
    assert [c["slug"] for c in client.get("/api/v1/configurations").json()] == ["f16-like"]
    r = client.patch("/api/v1/configurations/f16-like", json={"description": "updated", "s_ref": 28.0})
    assert r.status_code == 200 and r.json()["s_ref"] == 28.0 and r.json()["description"] == "updated"
    r = client.put("/api/v1/configurations/f16-like/mass-cases/heavy",
                   json={"name": "heavy", "mass": 12000, "ix": 13000, "iy": 76000, "iz": 86000})
    assert r.status_code == 200 and [m["name"] for m in r.json()["mass_cases"]] == ["nominal", "heavy"]


def test_duplicate_slug_is_409(client: TestClient) -> None:
    assert client.post("/api/v1/configurations", json=CFG).status_code == 201
    err = assert_envelope(client.post("/api/v1/configurations", json=CFG), 409)
    assert err["details"][0]["field"] == "slug" and err["details"][0]["value"] == "f16-like"


def test_bad_configuration_names_field_and_value(client: TestClient) -> None:
    for field, value in [("slug", "Not A Slug"), ("s_ref", -1.0), ("b_ref", 0), ("vehicle_kind", "zeppelin")]:
        err = assert_envelope(client.post("/api/v1/configurations", json={**CFG, field: value}), 422)
        assert err["details"][0]["field"] == field and err["details"][0]["value"] == value, err
    bad_mass = {**CFG, "mass_cases": [{**CFG["mass_cases"][0], "ixz": 40000.0}]}  # type: ignore[dict-item]
    err = assert_envelope(client.post("/api/v1/configurations", json=bad_mass), 422)
    assert "positive definite" in err["details"][0]["message"]
    assert client.get("/api/v1/configurations").json() == []


def test_seed_configurations_listed(client: TestClient, seeded: object) -> None:
    slugs = {c["slug"] for c in client.get("/api/v1/configurations").json()}
    assert slugs == {"btt-missile", "ytt-missile", "saccon", "nae-aircraft-model", "navion", "seneca-ii", "f-16"}
    btt = client.get("/api/v1/configurations/btt-missile").json()
    # AEDC missile sensitivity Table 3: 5.75 slug, Iy 34.1 slug ft^2, S 0.458 ft^2, d 0.7633 ft, converted to SI
    assert abs(btt["mass_cases"][0]["mass"] - 5.75 * 14.59390294) < 1e-9
    assert abs(btt["mass_cases"][0]["iy"] - 34.1 * 14.59390294 * 0.3048**2) < 1e-9
    assert abs(btt["s_ref"] - 0.458 * 0.3048**2) < 1e-12 and btt["b_ref"] == btt["c_ref"]
    saccon = client.get("/api/v1/configurations/saccon").json()
    assert (saccon["b_ref"], saccon["c_ref"], saccon["s_ref"], saccon["mrp_x"]) == (1.53, 0.479, 0.77, 0.6)
