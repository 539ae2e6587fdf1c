"""The seeded real aircraft (seed_data/real, SOURCES.md): a stored modal analysis of one works at once."""

from __future__ import annotations

import math

from fastapi.testclient import TestClient
from sqlalchemy import Engine


def test_stored_modal_analysis_of_the_seeded_navion(seeded: Engine, client: TestClient) -> None:
    """The Navion's DATCOM derivatives (seed_data/real/Navion.out) and Nelson's mass properties at the DATCOM
    flight condition: every lateral mode of a conventional light aircraft appears, stable, and the derivatives
    DATCOM does not print are listed as assumed zero, never silently."""
    r = client.post("/api/v1/analysis/modes", json={"stored": {
        "configuration": "navion", "condition": {"mach": 0.158, "altitude": 609.6},
        "motion": {"alpha_deg": 0.6, "load_factor": 1}}})
    assert r.status_code == 200, r.text
    body = r.json()
    names = [m["name"] for m in body["modes"]]
    assert {"dutch_roll", "roll", "spiral", "phugoid"} <= set(names)
    assert all(m["eigenvalue"]["re"] < 0 for m in body["modes"])
    dutch = next(m for m in body["modes"] if m["name"] == "dutch_roll")
    assert 0.5 < dutch["wn"] < 5.0 and 0.0 < dutch["zeta"] < 1.0  # a light aircraft's dutch roll
    assert "CY_r" in body["assumed_zero"]  # DATCOM's dynamic table has no CYR
    used = {u["name"]: u for u in body["derivatives_used"]}
    assert used["Cm_q"]["source"] == "datcom-navion" and math.isfinite(used["Cm_q"]["value"])
