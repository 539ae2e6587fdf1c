"""POST /api/v1/analysis/modes on both engines: the contract example, both inline forms, the store path."""

from __future__ import annotations

import math
from typing import Any

import pytest
from fastapi.testclient import TestClient

from tests.helpers import cases
from tests.helpers.api import assert_envelope
from tests.helpers.models import navion_inline_nd

FT, SLUG = cases.FT, cases.SLUG


def _check_navion(body: dict[str, Any]) -> None:
    modes = {m["name"]: m for m in body["modes"]}
    assert set(modes) == set(cases.NAVION_PUBLISHED)
    for name, lam in cases.NAVION_PUBLISHED.items():
        assert modes[name]["wn"] == pytest.approx(abs(lam), rel=0.01)
        assert modes[name]["zeta"] == pytest.approx(-lam.real / abs(lam), rel=0.01)
        assert modes[name]["eigenvalue"]["im"] >= 0


def test_contract_example_runs(client: TestClient) -> None:
    """The first modes contract's example body: a Navion-like airplane with two derivatives. It lacks six that
    decide whether a mode exists, so it is refused naming each; with allow_missing it runs and says so."""
    body = {"inline": {
        "units": "si",
        "mass": {"mass": 1247.0, "Ix": 1421.0, "Iy": 4067.0, "Iz": 4786.0, "Ixz": 0.0},
        "reference": {"S": 17.09, "b": 10.18, "c": 1.737},
        "condition": {"V": 53.6, "rho": 1.225},
        "motion": {"alpha_deg": 0.6, "gamma_deg": 0, "load_factor": 1},
        "axes": "stability",
        "coefficients": {"CL": 0.41, "CD": 0.05},
        "derivatives": {"CL_alpha": 4.44, "Cm_q": -9.96},
    }}
    refused = assert_envelope(client.post("/api/v1/analysis/modes", json=body), 422)
    assert [d["value"] for d in refused["details"]] == ["Cm_alpha", "CY_beta", "Cn_beta", "Cl_beta", "Cl_p", "Cn_r"]
    assert all(d["field"] == "inline.derivatives" for d in refused["details"])
    body["inline"]["allow_missing"] = True
    r = client.post("/api/v1/analysis/modes", json=body)
    assert r.status_code == 200, r.text
    out = r.json()
    assert any("Cm_alpha" in w and "not physically meaningful" in w for w in out["warnings"])
    assert any(m["warnings"] for m in out["modes"])
    assert out["states"] == ["u", "v", "w", "p", "q", "r", "phi", "theta"]
    assert len(out["state_matrix"]) == 8 and all(len(row) == 8 for row in out["state_matrix"])
    assert "Cm_alpha" in out["assumed_zero"] and "CL_alpha" not in out["assumed_zero"]
    assert sum(len(m["roots"]) or (1 if m["period"] is None else 2) for m in out["modes"]) == 8
    for key in ("name", "eigenvalue", "wn", "zeta", "period", "t_half", "t_double", "cycles_to_half",
                "longitudinal_participation", "eigenvector"):
        assert key in out["modes"][0]
    assert isinstance(out["criteria"], list)


def test_navion_nondimensional_over_http(client: TestClient) -> None:
    r = client.post("/api/v1/analysis/modes", json=navion_inline_nd())
    assert r.status_code == 200, r.text
    body = r.json()
    _check_navion(body)
    assert body["decoupled"] and {q["block"] for q in body["quartics"]} == {"longitudinal", "lateral"}
    levels = {(v["mode"], v["quantity"]): v["level"] for v in body["criteria"] if v["criterion"].startswith("MIL")}
    assert levels[("short_period", "zeta")] == 1


def test_navion_dimensional_in_us_units_over_http(client: TestClient) -> None:
    m = cases.NAVION_MASS
    body = {"inline": {
        "units": "us",
        "mass": {"mass": m["mass"] / SLUG, "Ix": 1048, "Iy": 3000, "Iz": 3530, "Ixz": 0},
        "condition": {"V": 176, "rho": 0.002377},
        "motion": {"alpha_deg": 0},
        "dimensional": dict(cases.NAVION_DIM_US, primed=False),
    }}
    r = client.post("/api/v1/analysis/modes", json=body)
    assert r.status_code == 200, r.text
    _check_navion(r.json())
    assert r.json()["state_axes"] == "stability"


@pytest.mark.parametrize(
    ("mutate", "field"),
    [
        (lambda b: b["inline"]["mass"].update(mass=-1), "inline.mass.mass"),
        (lambda b: b["inline"].update(dimensional={"Xu": 1.0}), "inline"),
        (lambda b: b["inline"]["motion"].update(load_factor=0.5), "inline.motion.load_factor"),
        (lambda b: b.update(stored={"configuration": "btt-missile", "condition": {"mach": 0.8, "altitude": 3048},
                                    "motion": {}}), ""),
        (lambda b: b["inline"]["condition"].pop("rho"), "inline.condition"),
        (lambda b: b["inline"]["derivatives"].update(Cm_q=float("inf")), "inline.derivatives.Cm_q"),
    ],
)
def test_bad_requests_get_the_envelope_naming_the_field(client: TestClient, mutate: Any, field: str) -> None:
    body = navion_inline_nd()
    mutate(body)
    r = client.post("/api/v1/analysis/modes", content=_json_with_inf(body), headers={"content-type": "application/json"})
    assert r.status_code == 422, r.text
    err = assert_envelope(r, 422)
    fields = [d.get("field") or "" for d in err["details"]]
    assert any(f.startswith(field) for f in fields), fields


def _json_with_inf(body: dict[str, Any]) -> str:
    import json

    return json.dumps(body).replace("Infinity", "1e999")


def _stored(**kw: Any) -> dict[str, Any]:
    stored = {"configuration": "btt-missile", "condition": {"mach": 0.8, "altitude": 3048.0},
              "motion": {"alpha_deg": 1.5}}
    stored.update(kw)
    return {"stored": stored}


def test_stored_btt_missile_uses_seed_003_values_with_provenance(seeded: Any, client: TestClient) -> None:
    r = client.post("/api/v1/analysis/modes", json=_stored())
    assert r.status_code == 200, r.text
    body = r.json()
    used = {u["name"]: u for u in body["derivatives_used"]}
    assert used["Cm_q"]["value"] == pytest.approx(-264.9)  # AEDC missile sensitivity Table 1a, α 1.5° exactly stored
    assert used["Cm_q"]["source"] == "seed003-btt-datcom" and used["Cm_q"]["kind"] == "estimated"
    assert [p["alpha_deg"] for p in used["Cm_q"]["points"]] == [1.5]
    assert used["Cm_alpha"]["source"] == "illustrative-btt-static"
    assert "CL_u" in body["assumed_zero"]
    names = sorted(m["name"] for m in body["modes"])
    assert names == ["dutch_roll", "phugoid", "roll", "short_period", "spiral"]
    assert body["trim"]["V"] == pytest.approx(0.8 * 328.58, rel=1e-3)  # ISA 3048 m
    assert body["trim"]["rho"] == pytest.approx(0.9046, rel=1e-3)


def test_stored_interpolates_between_stored_alphas(seeded: Any, client: TestClient) -> None:
    r = client.post("/api/v1/analysis/modes", json=_stored(motion={"alpha_deg": 3.0}))
    assert r.status_code == 200, r.text
    used = {u["name"]: u for u in r.json()["derivatives_used"]}
    # M 0.8 has α 1.5 (10,000 ft 1 g, Cm_q −264.9) and 4.4 (40,000 ft 1 g) in Table 1: linear between them
    pts = used["Cm_q"]["points"]
    assert sorted(p["alpha_deg"] for p in pts) == [1.5, 4.4]
    v = {p["alpha_deg"]: p["value"] for p in pts}
    t = (3.0 - 1.5) / (4.4 - 1.5)
    assert used["Cm_q"]["value"] == pytest.approx(v[1.5] * (1 - t) + v[4.4] * t)
    assert sum(p["weight"] for p in pts) == pytest.approx(1.0)


def test_stored_trim_alpha_solved_from_stored_cl(seeded: Any, client: TestClient) -> None:
    r = client.post("/api/v1/analysis/modes", json=_stored(motion={}))
    assert r.status_code == 200, r.text
    alpha = r.json()["trim"]["alpha_deg"]
    trim = r.json()["trim"]
    cl_required = cases.BTT_MASS["mass"] * 9.80665 / (0.5 * trim["rho"] * trim["V"] ** 2 * cases.BTT_REF["S"])
    assert alpha == pytest.approx(math.degrees(cl_required / 23.6), rel=1e-6)  # CL = 23.6 α stored
    assert alpha == pytest.approx(1.5, abs=0.05)


def test_stored_outside_the_data_and_unknowns(seeded: Any, client: TestClient) -> None:
    r = client.post("/api/v1/analysis/modes", json=_stored(condition={"mach": 5.0, "altitude": 3048.0}))
    err = assert_envelope(r, 422)
    assert "mach" in err["message"].lower()
    assert_envelope(client.post("/api/v1/analysis/modes", json=_stored(configuration="no-such")), 404)
    assert_envelope(client.post("/api/v1/analysis/modes", json=_stored(mass_case="nope")), 404)
    assert_envelope(client.post("/api/v1/analysis/modes", json=_stored(sources=["nope"])), 404)


def test_python_function_gives_the_same_answer(client: TestClient) -> None:
    from app.analysis.service import modes

    direct = modes(navion_inline_nd())
    over_http = client.post("/api/v1/analysis/modes", json=navion_inline_nd()).json()
    assert [m.wn for m in direct.modes] == [m["wn"] for m in over_http["modes"]]
