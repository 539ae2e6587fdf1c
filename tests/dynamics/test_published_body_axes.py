"""A published body-axis data set reproduced: the Boeing 747 of NASA CR-2144, flight condition 9.

Heffley & Jewell print the 747's dimensional derivatives in the body axis system at α0 = 4.6° (Tables IX-4 and
IX-8, L and N primed) and the bare-airframe modes they give (Tables IX-5 and IX-9). The numbers are read from
``data/real/cr2144_b747_fc9.json`` (provenance in the README beside it). Every ω_n, ζ and root must come out
within 1 % through the public API with ``"axes": "body"``; read as stability-axis numbers (what the service did
before it honoured the axes) the dutch roll damping is wrong by a factor of three, which the last test pins.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient

from app.analysis.service import modes

DATA = json.loads((Path(__file__).parent / "data" / "real" / "cr2144_b747_fc9.json").read_text())
G_US = 32.174  # ft/s², the value CR-2144's own arithmetic uses


def _request(axes: str, zwdot: float | None = None) -> dict[str, Any]:
    fc = DATA["table_IX_3_p229"]
    dim: dict[str, Any] = {**DATA["table_IX_4_p230_body"], **DATA["table_IX_8_p234_body_primed"], "primed": True}
    if zwdot is not None:
        dim["Zwdot"] = zwdot
    return {"inline": {
        "units": "us", "axes": axes,
        "mass": {"mass": fc["W_lb"] / G_US, "Ix": fc["Ix"], "Iy": fc["Iy"], "Iz": fc["Iz"], "Ixz": fc["Ixz"]},
        "condition": {"V": fc["VTo_ft_s"], "rho": 2 * fc["Q_lb_ft2"] / fc["VTo_ft_s"] ** 2},
        "motion": {"alpha_deg": fc["alpha_deg"], "gamma_deg": fc["gamma_deg"]},
        "dimensional": dim,
    }}


def _figures(out: dict[str, Any]) -> dict[str, float]:
    by = {m["name"]: m for m in out["modes"]}
    return {"short_period_wn": by["short_period"]["wn"], "short_period_zeta": by["short_period"]["zeta"],
            "phugoid_wn": by["phugoid"]["wn"], "phugoid_zeta": by["phugoid"]["zeta"],
            "dutch_roll_wn": by["dutch_roll"]["wn"], "dutch_roll_zeta": by["dutch_roll"]["zeta"],
            "roll_inv_T": -by["roll"]["eigenvalue"]["re"], "spiral_inv_T": -by["spiral"]["eigenvalue"]["re"]}


PUBLISHED = {**DATA["table_IX_5_p231_longitudinal_denominator"], **DATA["table_IX_9_p235_lateral_denominator"]}


@pytest.mark.parametrize("zwdot", [None, DATA["table_IX_4_Zwdot_alternative_reading"]])
def test_cr2144_747_body_axis_modes_within_one_percent(zwdot: float | None) -> None:
    got = _figures(modes(_request("body", zwdot)).model_dump())
    for key, published in PUBLISHED.items():
        assert got[key] == pytest.approx(published, rel=0.01), (key, got[key], published)


def test_over_http_the_answer_says_which_axes_it_used(client: TestClient) -> None:
    r = client.post("/api/v1/analysis/modes", json=_request("body"))
    assert r.status_code == 200, r.text
    out = r.json()
    assert out["state_axes"] == "body"
    used = {d["name"]: d for d in out["derivatives_used"]}
    assert used["Zw"]["given_axes"] == "body" and used["Zw"]["model_axes"] == "body"
    assert out["trim"]["theta_deg"] == pytest.approx(4.6)  # level flight: Θ0 = α0 in body axes
    for key, published in PUBLISHED.items():
        assert _figures(out)[key] == pytest.approx(published, rel=0.01), key


def test_the_same_numbers_read_as_stability_axes_are_far_off() -> None:
    """What a service that ignored 'axes' would answer: an unstable dutch roll (ζ = −0.034 against the published
    +0.0349), a roll root 22 % fast and a phugoid ζ of 0.005 against 0.0489. The API must not be able to produce
    this from a body-axis request, and this test shows the check above is not blind to the axes."""
    got = _figures(modes(_request("stability")).model_dump())
    assert got["dutch_roll_zeta"] < 0 < PUBLISHED["dutch_roll_zeta"]
    assert abs(got["roll_inv_T"] / PUBLISHED["roll_inv_T"] - 1) > 0.15
    assert abs(got["phugoid_zeta"] / PUBLISHED["phugoid_zeta"] - 1) > 0.5


def test_the_747_cruise_short_period_frequency_from_the_published_derivatives() -> None:
    """MIL-F-8785C 3.2.2.1.1 on published inputs: CR-2144's body-axis X_u, X_w, Z_u, Z_w rotated to stability
    axes at α0 = 4.6° give Z_w = −0.313 1/s, so n/α = −V·Z_w/g = 7.53 g/rad; with the published ω_sp 0.964 rad/s
    CAP = 0.123 1/(g·s²). Cruise is Category B (Figure 2, Level 1 0.085-3.6); the same aircraft would miss even
    Level 3 of Category A (below the CAP 0.16 line). No published verdict was found to compare with: the level is
    the figure's, the inputs are the report's."""
    d, fc = DATA["table_IX_4_p230_body"], DATA["table_IX_3_p229"]
    a = math.radians(fc["alpha_deg"])
    r = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])  # stability → body in the x-z plane
    zw = float((r.T @ np.array([[d["Xu"], d["Xw"]], [d["Zu"], d["Zw"]]]) @ r)[1, 1])
    n_alpha = -fc["VTo_ft_s"] * zw / G_US
    assert n_alpha == pytest.approx(7.53, abs=0.01)
    req = _request("body")
    by_category = {}
    for category in ("B", "A"):
        req["criteria"] = {"vehicle_class": "III", "category": category}
        out = modes(req).model_dump()
        (v,) = [v for v in out["criteria"] if v["quantity"] == "cap"]
        assert v["n_alpha"] == pytest.approx(n_alpha, rel=1e-3)  # g: 9.80665 m/s² here, 32.174 ft/s² in the report
        wn = PUBLISHED["short_period_wn"]
        assert v["value"] == pytest.approx(wn**2 / n_alpha, rel=0.02)  # the model's ω_sp within 1 % of the report's
        by_category[category] = v
    assert by_category["B"]["level"] == 1 and "rotated from body axes at α0 = 4.6 deg" in by_category["B"]["sentence"]
    assert by_category["A"]["level"] is None and by_category["A"]["sentence"].startswith("No level: CAP 0.12")
