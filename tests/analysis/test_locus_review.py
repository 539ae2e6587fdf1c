"""The seeded Navion's static-stability boundary in a C_mα sweep, whatever the number of steps, through
the API (both engines) and the command line."""

from __future__ import annotations

import json
from typing import Any

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from tests.helpers.cli import run_cli

NAVION = {"configuration": "navion", "condition": {"mach": 0.158, "altitude": 0.0}, "motion": {"alpha_deg": 0.6},
          "allow_missing": True}
RANGE = (-2.0, 0.5)
SCALE = max(abs(RANGE[0]), abs(RANGE[1]))


@pytest.mark.parametrize("steps", [57, 101, 201, 401, 1000])
def test_the_navion_static_boundary_is_found_at_every_step_count(seeded: Any, client: TestClient, steps: int) -> None:
    """With Mu = 0 the longitudinal quartic's constant term is proportional to C_mα, so a real root passes through
    zero at C_mα = 0 exactly (Nelson 1998 §4.3, the static-stability boundary); the sweep must name it once."""
    r = client.post("/api/v1/analysis/root-locus",
                    json={"stored": NAVION, "derivative": "Cm_alpha", "range": list(RANGE), "steps": steps})
    assert r.status_code == 200, r.text
    body = r.json()
    at_zero = [c for c in body["neutral"] if abs(c["value"]) <= 1e-9 * SCALE]
    assert len(at_zero) == 1, body["neutral"]
    (c,) = at_zero
    assert c["direction"] == "destabilising" and abs(c["re"]) < 1e-9 and c["im"] == 0
    ends = [max(p["re"] for b in body["branches"] for p in b["points"] if p["value"] == RANGE[1])]
    assert ends[0] > 0  # the sweep does end unstable: something must have crossed


def test_the_cli_locus_names_the_neutral_point(seeded: Engine, tmp_path: Any) -> None:
    req = tmp_path / "navion.json"
    req.write_text(json.dumps({"stored": NAVION}), encoding="utf-8")
    for steps in ("57", "1000"):
        ran = run_cli(seeded, "locus", "Cm_alpha", "--request", str(req), "--lo", "-2", "--hi", "0.5", "--steps", steps)
        assert ran.returncode == 0, ran.stderr
        assert "destabilising at Cm_alpha = " in ran.stdout and "no mode changes stability" not in ran.stdout
        ran = run_cli(seeded, "locus", "Cm_alpha", "--request", str(req), "--lo", "-2", "--hi", "0.5", "--steps", steps,
                      "--json")
        values = [c["value"] for c in json.loads(ran.stdout)["neutral"]]
        assert sum(abs(v) <= 1e-9 * SCALE for v in values) == 1
