"""The field's own names (DATCOM's CMA, AVL's Cma, JSBSim's Cmalpha) accepted wherever a coefficient is named and
answered with the canonical name: queries, CSV headers and values, the CLI. Both engines."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from fastapi.testclient import TestClient

from tests.helpers.api import assert_envelope
from tests.helpers.cli import run_cli

NAVION = {"configuration": "navion", "mach": 0.158, "source": "datcom-navion"}


def test_curves_interpolation_and_the_registry_take_datcom_and_avl_spellings(seeded: Any, client: TestClient) -> None:
    canonical = client.get("/api/v1/curves", params={**NAVION, "coefficient": "Cm_alpha"}).json()
    for spelling in ("CMA", "Cma", "Cmalpha"):
        got = client.get("/api/v1/curves", params={**NAVION, "coefficient": spelling})
        assert got.status_code == 200, got.text
        assert [s["coefficient"] for s in got.json()["series"]] == ["Cm_alpha"]
        assert got.json()["series"] == canonical["series"]
    interp = client.get("/api/v1/values/interpolate", params={"configuration": "navion", "coefficient": "CMA",
                                                             "mach": 0.158, "alpha_deg": 2.0})
    assert interp.status_code == 200 and interp.json()["coefficient"] == "Cm_alpha"
    assert client.get("/api/v1/coefficients/CLB").json()["name"] == "Cl_beta"  # DATCOM's CLB: rolling, not lift
    index = client.get("/api/v1/index", params={"configuration": "navion", "coefficient": "CNB"}).json()
    assert [e["name"] for e in index["coefficients"]] == ["Cn_beta"]


def test_an_unknown_name_suggests_the_canonical_one_not_a_lookalike(seeded: Any, client: TestClient) -> None:
    bad = client.get("/api/v1/curves", params={**NAVION, "coefficient": "cma"})
    assert "did you mean 'Cm_alpha'" in assert_envelope(bad, 422)["message"] + str(bad.json())


def test_a_csv_headed_with_datcom_columns_stores_canonical_names(seeded: Any, client: TestClient, tmp_path: Path) -> None:
    wide = "configuration,source,mach,alpha_deg,beta_deg,CMA,CLQ\n" + "".join(
        f"saccon,seed001-saccon-fluent,0.3,{a},0,{-0.5 - a / 100},{4.0 + a / 10}\n" for a in range(3))
    rep = client.post("/api/v1/ingest", files={"file": ("datcom-heads.csv", wide.encode())})
    assert rep.status_code == 201, rep.text
    got = client.get("/api/v1/curves", params={"configuration": "saccon", "coefficient": "Cm_alpha,CL_q",
                                              "mach": 0.3, "source": "seed001-saccon-fluent"}).json()
    assert {s["coefficient"]: [p["value"] for p in s["points"]] for s in got["series"]} == {
        "Cm_alpha": [-0.5, -0.51, -0.52], "CL_q": [4.0, 4.1, 4.2]}
    long = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\nsaccon,seed001-saccon-fluent,CNB,0.3,0,0,0.1\n"
    assert client.post("/api/v1/ingest", files={"file": ("long.csv", long.encode())}).status_code == 201
    cnb = client.get("/api/v1/curves", params={"configuration": "saccon", "coefficient": "Cn_beta", "mach": 0.3,
                                              "source": "seed001-saccon-fluent"}).json()["series"]
    assert [p["value"] for s in cnb for p in s["points"]] == [0.1]


def test_two_columns_naming_one_coefficient_are_refused_naming_both(seeded: Any, client: TestClient) -> None:
    body = "configuration,source,mach,alpha_deg,beta_deg,CMA,Cm_alpha\nsaccon,seed001-saccon-fluent,0.3,0,0,-0.5,-0.5\n"
    rep = client.post("/api/v1/ingest", files={"file": ("twice.csv", body.encode())})
    assert rep.status_code == 422
    assert "'Cm_alpha' and 'CMA' both name Cm_alpha" in rep.text


def test_the_cli_curve_and_interp_take_a_datcom_head(seeded: Any) -> None:
    curve = run_cli(seeded, "curve", "navion", "CMA", "--mach", "0.158", "--csv")
    assert curve.returncode == 0, curve.stderr
    assert "Cm_alpha" in curve.stdout and "CMA" not in curve.stdout
    interp = run_cli(seeded, "interp", "navion", "CLQ", "--mach", "0.158", "--alpha", "2", "--json")
    assert interp.returncode == 0 and '"coefficient":"CL_q"' in interp.stdout


def test_a_near_miss_names_what_each_source_stores_nearest(seeded: Any, client: TestClient) -> None:
    """Curves at Mach 0.24 of the Seneca II, whose DATCOM output prints its tables at Mach .242: no series, and
    the stored Mach."""
    r = client.get("/api/v1/curves", params={"configuration": "seneca-ii", "coefficient": "CL_alpha", "mach": 0.24})
    assert r.status_code == 200 and r.json()["series"] == []
    near = r.json()["nearest"]
    assert [(n["source"], n["field"], n["asked"]) for n in near] == [("datcom-seneca-ii", "mach", 0.24)]
    assert near[0]["stored"] == [0.242]
    hit = client.get("/api/v1/curves", params={"configuration": "seneca-ii", "coefficient": "CL_alpha",
                                              "mach": near[0]["stored"][0]}).json()
    assert hit["series"] and hit["nearest"] == []
    beta = client.get("/api/v1/curves", params={"configuration": "seneca-ii", "coefficient": "CL_alpha",
                                               "mach": near[0]["stored"][0], "beta_deg": 3}).json()
    assert [(n["field"], n["stored"]) for n in beta["nearest"]] == [("beta_deg", [0.0])]


def test_the_cli_says_what_is_stored_near_a_miss(seeded: Any) -> None:
    ran = run_cli(seeded, "curve", "seneca-ii", "CLA", "--mach", "0.24")
    assert ran.returncode == 1
    assert "datcom-seneca-ii stores mach 0.242 (nearest to 0.24)" in ran.stderr
