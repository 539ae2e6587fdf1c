"""Overdamped pairs and verdict sentences through the API (both engines), the HTML report and the command line: an overdamped
short period as its quadratic, and verdicts as sentences a reviewer reads."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from app.dynamics.model import LONGITUDINAL
from tests.helpers import cases
from tests.helpers.cli import run_cli

SEEDED_NAVION = {"stored": {"configuration": "navion", "condition": {"mach": 0.158, "altitude": 0.0},
                            "motion": {"alpha_deg": 0.6}, "allow_missing": True},
                 "criteria": {"vehicle_class": "I", "category": "B"}}


def _nelson(mq_factor: float) -> dict[str, Any]:
    dim = dict(cases.NAVION_DIM_US, primed=False)
    dim["Mq"] *= mq_factor
    return {"inline": {"units": "us", "mass": {"mass": cases.NAVION_MASS["mass"] / cases.SLUG, "Ix": 1048, "Iy": 3000,
                                               "Iz": 3530, "Ixz": 0},
                       "condition": {"V": 176, "rho": 0.002377}, "motion": {"alpha_deg": 0}, "dimensional": dim},
            "criteria": {"vehicle_class": "I", "category": "B"}}


def _quadratic(state_matrix: list[list[float]]) -> tuple[float, float, list[float]]:
    """ω_n and ζ of the two real longitudinal roots of the answer's own state matrix, computed here."""
    a = np.array(state_matrix)[np.ix_(list(LONGITUDINAL), list(LONGITUDINAL))]
    real = sorted((z.real for z in np.linalg.eigvals(a) if abs(z.imag) < 1e-9), key=lambda x: x)
    assert len(real) == 2
    wn = math.sqrt(real[0] * real[1])
    return wn, -(real[0] + real[1]) / (2 * wn), real


@pytest.mark.parametrize(("factor", "level"), [(6.0, 1), (30.0, 3)])
def test_an_overdamped_short_period_is_one_mode(client: TestClient, factor: float, level: int) -> None:
    r = client.post("/api/v1/analysis/modes", json=_nelson(factor))
    assert r.status_code == 200, r.text
    body = r.json()
    wn, zeta, real = _quadratic(body["state_matrix"])
    (sp,) = [m for m in body["modes"] if m["name"] == "short_period"]
    assert sp["overdamped"] and sp["wn"] == pytest.approx(wn, rel=1e-9) and sp["zeta"] == pytest.approx(zeta, rel=1e-9)
    assert [x["re"] for x in sp["roots"]] == pytest.approx(real, rel=1e-9)  # fast first
    assert [x["time_constant"] for x in sp["roots"]] == pytest.approx([-1 / x for x in real], rel=1e-9)
    (v,) = [v for v in body["criteria"] if v["mode"] == "short_period" and v["quantity"] == "zeta"]
    # MIL-F-8785C 3.2.2.1.2 Table IV, Category B: Level 1 0.30-2.00, Level 3 ≥ 0.15
    assert v["value"] == pytest.approx(zeta) and v["level"] == level and v["sentence"].startswith(f"Level {level}: ζ ")
    assert f"{zeta:.2f}" in v["sentence"] and v["sentence"].endswith("3.2.2.1.2 (Table IV)")


def test_the_seeded_navion_verdicts_are_sentences(seeded: Any, client: TestClient) -> None:
    r = client.post("/api/v1/analysis/modes", json=SEEDED_NAVION)
    assert r.status_code == 200, r.text
    body = r.json()
    phugoid = [v for v in body["criteria"] if v["mode"] == "phugoid" and v["criterion"].startswith("MIL")]
    (p,) = phugoid  # one requirement (3.2.1.2), no second 'phugoid t_double' verdict
    (mode,) = [m for m in body["modes"] if m["name"] == "phugoid"]
    assert mode["stable"] and mode["zeta"] >= 0.04 and p["level"] == 1 and p["value"] == pytest.approx(mode["zeta"])
    assert p["sentence"] == f"Level 1: ζ {mode['zeta']:#.3g} ≥ 0.04, 3.2.1.2"
    assert all(v["sentence"] and not (v["value"] is None and v["level"] == 3) for v in body["criteria"])
    html = client.post("/api/v1/analysis/report", json={"stored": SEEDED_NAVION["stored"],
                                                        "criteria": SEEDED_NAVION["criteria"]}).text
    assert p["sentence"] in html and "cycles_to_half" not in html and "t_double" not in html


def test_the_cli_prints_the_quadratic_and_the_sentences(engine: Engine, tmp_path: Any) -> None:
    req = tmp_path / "navion.json"
    req.write_text(json.dumps(_nelson(30.0)), encoding="utf-8")
    ran = run_cli(engine, "modes", "--inline", str(req))
    assert ran.returncode == 0, ran.stderr
    assert "short_period overdamped" in ran.stdout and "2.80" in ran.stdout  # ζ of the quadratic, not 1.000
    assert "Level 3: ζ 2.80 ≥ 0.15 (Level 2 needs 0.20 ≤ ζ ≤ 2.00), 3.2.2.1.2 (Table IV)" in ran.stdout
    assert "t_double" not in ran.stdout and "cycles_to_half" not in ran.stdout
