"""A configuration's geometry in DATCOM's terms: kept from a DATCOM import's echoed deck, versioned through the API,
refused with the field named (both engines)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from fastapi.testclient import TestClient

from app.configurations.deck import parse_deck
from app.configurations.geometry import from_deck_case
from tests.helpers.api import assert_envelope

DECK = Path(__file__).parents[1] / "aerodynamics" / "data" / "real" / "SenecaII.dcm"


def test_a_datcom_import_keeps_the_geometry_its_deck_gives(seeded: Any, client: TestClient) -> None:
    """The seed imports the Seneca II's print file; the geometry kept from its echo is the one the separately
    published input deck (SenecaII.dcm) gives, card for card, without the flight conditions."""
    r = client.get("/api/v1/configurations/seneca-ii/geometry")
    assert r.status_code == 200, r.text
    got = r.json()
    assert got["version"] == 1 and "SenecaII.out" in got["origin"]
    doc = got["document"]
    assert doc["dim"] == "FT" and "FLTCON" not in doc["namelists"]
    assert doc["namelists"]["WGPLNF"]["CHRDR"] == 7.36 and doc["namelists"]["BODY"]["X"] == [0.0, 1.54, 6.56, 9.25, 15.7, 26.6]
    assert {(n["surface"], n["series"], n["designation"]) for n in doc["naca"]} == {
        ("W", "5", "65415"), ("V", "4", "0009"), ("H", "4", "0009"), ("F", "4", "0009")}
    own = from_deck_case(parse_deck(DECK.read_text()).cases[0]).model_dump(mode="json")
    assert doc["namelists"] == own["namelists"] and doc["naca"] == own["naca"]


def test_geometry_versions_through_the_api(seeded: Any, client: TestClient, anonymous: TestClient) -> None:
    first = client.get("/api/v1/configurations/seneca-ii/geometry").json()
    new = {**first["document"], "namelists": {**first["document"]["namelists"],
                                              "WGPLNF": {**first["document"]["namelists"]["WGPLNF"], "CHRDR": 7.5}}}
    r = client.put("/api/v1/configurations/seneca-ii/geometry", json=new)
    assert r.status_code == 200, r.text
    assert r.json()["version"] == 2 and r.json()["document"]["namelists"]["WGPLNF"]["CHRDR"] == 7.5
    assert r.json()["origin"].startswith("api (")
    old = client.get("/api/v1/configurations/seneca-ii/geometry", params={"version": 1}).json()
    assert old["document"] == first["document"]  # nothing is rewritten
    assert client.get("/api/v1/configurations/seneca-ii/geometry").json()["version"] == 2
    assert_envelope(client.get("/api/v1/configurations/seneca-ii/geometry", params={"version": 9}), 404)
    assert_envelope(client.get("/api/v1/configurations/navion-none/geometry"), 404)
    assert_envelope(client.get("/api/v1/configurations/saccon/geometry"), 404)  # none stored: said, not empty
    # refusals name the field
    bad = assert_envelope(client.put("/api/v1/configurations/seneca-ii/geometry",
                                     json={**new, "namelists": {"FLTCON": {"MACH": [0.2]}}}), 422)
    assert "namelists" in str(bad["details"][0]["field"]) and "flight conditions" in bad["message"]
    bad = assert_envelope(client.put("/api/v1/configurations/seneca-ii/geometry",
                                     json={**new, "namelists": {"WGPLNF": {"chrdr": 1.0}}}), 422)
    assert "WGPLNF.chrdr" in bad["message"]
    assert_envelope(client.put("/api/v1/configurations/seneca-ii/geometry",
                               json={**new, "namelists": {"WGPLNF": {"CHRDR": "wide"}}}), 422)
    assert_envelope(client.put("/api/v1/configurations/seneca-ii/geometry", json={**new, "dim": "YD"}), 422)
    assert_envelope(anonymous.put("/api/v1/configurations/seneca-ii/geometry", json=new), 401)
    assert client.get("/api/v1/configurations/seneca-ii/geometry").json()["version"] == 2  # no refused write landed


def test_a_reimport_keeps_no_second_copy_of_the_same_geometry(seeded: Any, client: TestClient) -> None:
    """Importing the same print file into the existing configuration adds a geometry version only when the
    echoed geometry differs from the latest."""
    data = (Path(__file__).parents[2] / "seed_data" / "real" / "SenecaII.out").read_bytes()
    r = client.post("/api/v1/import/datcom", files={"file": ("SenecaII.out", data)},
                    data={"configuration": "seneca-ii", "source": "seneca-again", "on_conflict": "skip"})
    assert r.status_code in (200, 201), r.text
    assert client.get("/api/v1/configurations/seneca-ii/geometry").json()["version"] == 1
