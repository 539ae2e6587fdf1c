"""No silent zeros: a model lacking a derivative that decides whether a mode exists is refused (422 naming each
one and where it was looked for) unless the request assumes it zero, and then every mode it affects says so."""

from __future__ import annotations

from typing import Any

import pytest
from fastapi.testclient import TestClient

from app.analysis.service import modes
from app.errors import Invalid
from tests.helpers import cases
from tests.helpers.api import assert_envelope

YTT = {"configuration": "ytt-missile", "condition": {"mach": 1.3, "altitude": 3048.0}, "motion": {"alpha_deg": 6.5}}
STATICS = ["CL_alpha", "Cm_alpha", "CY_beta", "Cn_beta", "Cl_beta"]


def test_yaw_to_turn_missile_without_statics_is_refused(seeded: Any, client: TestClient) -> None:
    err = assert_envelope(client.post("/api/v1/analysis/modes", json={"stored": YTT}), 422)
    assert [d["value"] for d in err["details"]] == STATICS  # the tunnel table has the dynamic ones only
    for d in err["details"]:
        assert d["field"] == "stored.derivatives"
        assert "configuration ytt-missile" in d["message"] and "Mach 1.3" in d["message"] and "α 6.5 deg" in d["message"]
        assert "sources" in d["message"]
    assert "ytt-missile" in err["message"] and "assume_zero" in err["message"]


def test_allow_missing_flags_every_mode_that_involves_an_assumed_zero(seeded: Any, client: TestClient) -> None:
    r = client.post("/api/v1/analysis/modes", json={"stored": {**YTT, "allow_missing": True}})
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["warnings"][0].startswith("assumed zero on request: " + ", ".join(STATICS))
    assert "not physically meaningful" in out["warnings"][0]
    flagged = [m for m in out["modes"] if m["warnings"]]
    assert flagged, "with no static stability at all, some mode must involve the missing statics"
    for m in flagged:
        named = m["warnings"][0].split(": ", 1)[1].split(", ")
        assert set(named) <= set(STATICS)
    assert set(STATICS) <= set(out["assumed_zero"])


def test_assume_zero_names_them_one_by_one(seeded: Any, client: TestClient) -> None:
    partial = client.post("/api/v1/analysis/modes", json={"stored": {**YTT, "assume_zero": STATICS[:3]}})
    err = assert_envelope(partial, 422)
    assert [d["value"] for d in err["details"]] == STATICS[3:]
    r = client.post("/api/v1/analysis/modes", json={"stored": {**YTT, "assume_zero": STATICS}})
    assert r.status_code == 200, r.text


def test_complete_stored_model_carries_no_warnings(seeded: Any, client: TestClient) -> None:
    body = {"stored": {"configuration": "btt-missile", "condition": {"mach": 0.8, "altitude": 3048.0},
                       "motion": {"alpha_deg": 1.5}}}
    out = client.post("/api/v1/analysis/modes", json=body).json()
    assert all(m["warnings"] == [] for m in out["modes"])
    assert not any("assumed zero on request" in w for w in out["warnings"])


def test_notebook_entry_point_refuses_the_same(seeded: Any) -> None:
    with pytest.raises(Invalid) as exc:
        modes({"stored": YTT})
    assert [d["value"] for d in exc.value.details] == STATICS
    assert modes({"stored": {**YTT, "allow_missing": True}}).modes


def test_inline_dimensional_missing_names_dimensional_terms(client: TestClient) -> None:
    dim = dict(cases.NAVION_DIM_US)
    for k in ("Lp", "Nbeta"):
        dim.pop(k)
    body = {"inline": {"units": "us", "mass": {"mass": 2750 / cases.G_US, "Ix": 1048, "Iy": 3000, "Iz": 3530},
                       "condition": {"V": 176, "rho": 0.002377}, "motion": {"alpha_deg": 0}, "dimensional": dim}}
    err = assert_envelope(client.post("/api/v1/analysis/modes", json=body), 422)
    assert [(d["field"], d["value"]) for d in err["details"]] == [("inline.dimensional", "Nbeta"),
                                                                  ("inline.dimensional", "Lp")]
    body["inline"]["assume_zero"] = ["Nbeta", "Lp"]
    out = client.post("/api/v1/analysis/modes", json=body).json()
    roll_like = [m for m in out["modes"] if m["warnings"]]
    assert roll_like and all("Lp" in m["warnings"][0] or "Nbeta" in m["warnings"][0] for m in roll_like)
    assert all(m["name"] in ("roll", "spiral", "dutch_roll", "roll_spiral", "coupled") for m in roll_like)
