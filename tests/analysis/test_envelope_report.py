"""The HTML report with the envelope (POST /api/v1/analysis/report, 'envelope'): the map of every criterion, the
sentence each map comes to, and every warning of every condition (refusals, assumed zeros, suspect values, derived
slopes), on both engines."""

from __future__ import annotations

import html
import re
from typing import Any

from fastapi.testclient import TestClient

from tests.helpers.api import assert_envelope
from tests.helpers.suspects import MEASURED, NAVION_MODEL, per_degree_csv

REPORT = "/api/v1/analysis/report"
I_B = {"vehicle_class": "I", "category": "B"}
GRID = {"grid": "mach_alpha", "altitude": 609.6}


def _figures(text: str) -> int:
    return len(re.findall(r"Plotly\.newPlot\(", text))


def test_the_report_carries_the_map_the_sentences_and_every_warning(seeded: Any, client: TestClient) -> None:
    assert client.post("/api/v1/sources", json=MEASURED).status_code == 201  # a suspect value in the analysis
    r = client.post("/api/v1/ingest", files={"file": ("cn_beta.csv", per_degree_csv(), "text/csv")})
    assert r.status_code == 201, r.text
    model = {**NAVION_MODEL, "assume_zero": ["CL_u"]}
    plain = client.post(REPORT, json={"stored": model, "criteria": I_B})
    assert plain.status_code == 200 and "Flight envelope" not in plain.text
    r = client.post(REPORT, json={"stored": model, "criteria": I_B, "envelope": GRID})
    assert r.status_code == 200, r.text
    text = html.unescape(r.text)
    env = client.post("/api/v1/analysis/envelope", json={"configuration": "navion", "criteria": I_B,
                                                         "assume_zero": ["CL_u"], **GRID}).json()
    assert "Flight envelope: Mach × α at 609.6 m (ISA), 9 conditions, MIL-F-8785C class I, category B" in text
    assert _figures(r.text) == _figures(plain.text) + len(env["maps"])  # one map per criterion
    assert "level" in text and "Level 1" in text and "no verdict" in text  # the colour bar's names
    sp = next(m for m in env["maps"] if (m["mode"], m["quantity"]) == ("short_period", "zeta"))
    (sentence,) = re.findall(r"<li>(short period zeta \(3\.2\.2\.1\.2 \(Table IV\)\): [^<]*)</li>", text)
    assert "of 9 conditions; worst at Mach 0.158, α " in sentence and sp["paragraph"] in sentence
    worst = [v["sentence"] for c in env["conditions"] for v in c["verdicts"] if v["criterion"] == sp["criterion"]]
    assert any(sentence.endswith(s) for s in worst)
    warnings = text.split("<details class='envelope-warnings' open>", 1)[1]
    for c in env["conditions"]:
        for w in [*c["warnings"], *c["derived"], *(f"{m['name']}: {x}" for m in c["modes"] for x in m["warnings"])]:
            assert w in warnings, w
        if c["assumed_zero"]:
            assert f"assumed zero: {', '.join(c['assumed_zero'])}" in warnings
        if not c["analysed"]:
            assert f"not analysed: {c['error']}" in warnings
    assert "looks per degree" in warnings and "Cn_beta" in warnings  # the suspect value, at each condition
    assert "assumed zero: CL_u" in warnings
    assert "not analysed: stored: the model lacks Cm_alpha" in warnings  # α 16° and 20°
    assert "<script src=" not in r.text  # still one file that works offline


def test_derived_slopes_are_in_the_report(seeded: Any, client: TestClient) -> None:
    f16 = {"configuration": "f-16", "condition": {"mach": 0.5, "altitude": 3048.0}, "motion": {"alpha_deg": 10.0}}
    grid = {"altitude": 3048.0, "mach": [0.5], "alpha_deg": [5.0, 10.0]}
    r = client.post(REPORT, json={"stored": f16, "criteria": {"vehicle_class": "IV", "category": "A"}, "envelope": grid})
    assert r.status_code == 200, r.text
    text = html.unescape(r.text)
    head, section = text.split("Flight envelope", 1)
    assert "Note: CL_alpha derived: derived: C_X, C_Z of nasa-f16-wind-tunnel" in head  # the modes part
    assert "Mach 0.5, α 5°" in section and "CL_alpha derived: derived: C_X, C_Z" in section


def test_an_envelope_needs_a_stored_model_and_criteria(seeded: Any, client: TestClient) -> None:
    from tests.helpers.models import navion_inline_nd

    err = assert_envelope(client.post(REPORT, json={**navion_inline_nd(), "criteria": I_B, "envelope": GRID}), 422)
    assert "'envelope' needs a 'stored' model and 'criteria'" in err["message"]
    err = assert_envelope(client.post(REPORT, json={"stored": NAVION_MODEL, "envelope": GRID}), 422)
    assert "'envelope' needs" in err["message"]
    err = assert_envelope(client.post(REPORT, json={"stored": NAVION_MODEL, "criteria": I_B,
                                                    "envelope": {"grid": "mach_altitude"}}), 422)
    assert "altitudes" in err["message"]
