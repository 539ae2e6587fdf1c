"""The short-period frequency verdict (MIL-F-8785C 3.2.2.1.1) in the modes answer, on both engines: CAP and n/α
formed from the inputs as this test forms them, for both inline forms, a stored model and a model without C_Lα."""

from __future__ import annotations

import copy
from typing import Any

import pytest
from fastapi.testclient import TestClient

from tests.helpers import cases
from tests.helpers.models import navion_inline_nd

G0 = 9.80665


def _cap_verdict(body: dict[str, Any]) -> dict[str, Any]:
    (v,) = [v for v in body["criteria"] if v["quantity"] == "cap"]
    return v


def _short_period_wn(body: dict[str, Any]) -> float:
    (sp,) = [m for m in body["modes"] if m["name"] == "short_period"]
    return float(sp["wn"])


@pytest.mark.parametrize(("category", "figure"), [("A", 1), ("B", 2), ("C", 3)])
def test_navion_non_dimensional_cap_from_q_s_cl_alpha_over_w(client: TestClient, category: str, figure: int) -> None:
    req = navion_inline_nd()
    req["criteria"] = {"vehicle_class": "I", "category": category}
    r = client.post("/api/v1/analysis/modes", json=req)
    assert r.status_code == 200, r.text
    body = r.json()
    m = req["inline"]
    n_alpha = (0.5 * m["condition"]["rho"] * m["condition"]["V"] ** 2 * m["reference"]["S"]
               * m["derivatives"]["CL_alpha"] / (m["mass"]["mass"] * G0))
    wn = _short_period_wn(body)
    v = _cap_verdict(body)
    assert v["n_alpha"] == pytest.approx(n_alpha, rel=1e-9) and v["value"] == pytest.approx(wn**2 / n_alpha, rel=1e-9)
    # ω_n 3.6 rad/s, n/α 10.9 g/rad: CAP 1.2, inside every Level 1 band (0.28/0.085/0.16 to 3.6), ω_n ≥ 1
    assert 1.0 < v["value"] < 1.4 and wn > 1.0
    assert v["level"] == 1 and v["passed"] and v["mode"] == "short_period"
    assert v["sentence"].startswith(f"Level 1: CAP {v['value']:#.3g} within ")
    assert f"n/α {n_alpha:#.3g} g/rad (q̄SC_Lα/W" in v["sentence"]
    assert v["sentence"].endswith(f"3.2.2.1.1 (Figure {figure})") and v["paragraph"] == f"3.2.2.1.1 (Figure {figure})"
    # the damping verdict of the same mode is still there, once
    assert [x["quantity"] for x in body["criteria"] if x["mode"] == "short_period" and x["criterion"].startswith("MIL")] \
        == ["zeta", "cap"]


def test_a_sluggish_short_period_by_category(client: TestClient) -> None:
    """C_mα and C_mq at 2 % of the Navion's: ω_n ≈ 0.8 rad/s at the same n/α, CAP ≈ 0.06. Figure 1 (A): below the
    CAP 0.16 line, no level; Figure 2 (B): within 0.038-10, Level 2; Figure 3 (C): below 0.096, and no Level 3
    line is carried: no level given (never a Level 3 by default), saying so."""
    req = navion_inline_nd()
    for name in ("Cm_alpha", "Cm_q", "Cm_alphadot"):
        req["inline"]["derivatives"][name] *= 0.02
    got = {}
    for category in ("A", "B", "C"):
        req["criteria"] = {"vehicle_class": "I", "category": category}
        r = client.post("/api/v1/analysis/modes", json=req)
        assert r.status_code == 200, r.text
        got[category] = _cap_verdict(r.json())
    cap = got["A"]["value"]
    assert 0.038 < cap < 0.085, cap
    assert got["A"]["level"] is None and got["A"]["sentence"].startswith("No level: CAP ")
    assert got["B"]["level"] == 2 and "(Level 1 needs 0.085 ≤ CAP ≤ 3.6 1/(g·s²))" in got["B"]["sentence"]
    assert got["C"]["level"] is None and got["C"]["sentence"].startswith("Beyond Level 2: CAP ")
    assert "no ω_n minimum or Level 3 boundary carried for Category C" in got["C"]["sentence"]
    assert got["C"]["judged"] and not got["C"]["passed"]


def test_navion_dimensional_n_alpha_is_minus_v_zw_over_g(client: TestClient) -> None:
    m = cases.NAVION_MASS
    req = {"inline": {"units": "us", "mass": {"mass": m["mass"] / cases.SLUG, "Ix": 1048, "Iy": 3000, "Iz": 3530, "Ixz": 0},
                      "condition": {"V": 176, "rho": 0.002377}, "motion": {"alpha_deg": 0},
                      "dimensional": dict(cases.NAVION_DIM_US, primed=False)},
           "criteria": {"vehicle_class": "II-L", "category": "C"}}
    r = client.post("/api/v1/analysis/modes", json=req)
    assert r.status_code == 200, r.text
    body = r.json()
    v = _cap_verdict(body)
    n_alpha = 176 * 2.02 / (G0 / cases.FT)  # −V·Z_w/g, in ft/s and ft/s²
    assert v["n_alpha"] == pytest.approx(n_alpha, rel=1e-9)
    assert v["value"] == pytest.approx(_short_period_wn(body) ** 2 / n_alpha, rel=1e-9)
    assert v["level"] == 1 and "V/(gT_θ2)" in v["sentence"] and v["sentence"].endswith("3.2.2.1.1 (Figure 3)")


def test_without_c_l_alpha_the_verdict_says_why(client: TestClient) -> None:
    req = copy.deepcopy(navion_inline_nd())
    del req["inline"]["derivatives"]["CL_alpha"]
    req["inline"]["allow_missing"] = True
    r = client.post("/api/v1/analysis/modes", json=req)
    assert r.status_code == 200, r.text
    v = _cap_verdict(r.json())
    assert v["level"] is None and not v["passed"] and not v["judged"] and v["value"] is None and v["n_alpha"] is None
    assert v["sentence"] == ("Not judged: the model has no C_Lα (nor C_Nα, C_Zα) to form n/α = q̄SC_Lα/W, "
                             "so CAP = ω_n²/(n/α) cannot be formed, 3.2.2.1.1 (Figure 2)")


def test_stored_navion_forms_n_alpha_from_the_stored_lift_slope(seeded: Any, client: TestClient) -> None:
    req = {"stored": {"configuration": "navion", "condition": {"mach": 0.158, "altitude": 0.0},
                      "motion": {"alpha_deg": 0.6}, "allow_missing": True},
           "criteria": {"vehicle_class": "I", "category": "A"}}
    r = client.post("/api/v1/analysis/modes", json=req)
    assert r.status_code == 200, r.text
    body = r.json()
    config = client.get("/api/v1/configurations/navion").json()
    (cla,) = [u["value"] for u in body["derivatives_used"] if u["name"] == "CL_alpha"]
    mass = config["mass_cases"][0]["mass"]
    n_alpha = body["trim"]["qbar"] * config["s_ref"] * cla / (mass * G0)
    v = _cap_verdict(body)
    assert v["n_alpha"] == pytest.approx(n_alpha, rel=1e-9)
    assert v["value"] == pytest.approx(_short_period_wn(body) ** 2 / n_alpha, rel=1e-9)
    assert v["sentence"].endswith("3.2.2.1.1 (Figure 1)") and v["sentence"] in client.post(
        "/api/v1/analysis/report", json=req).text
