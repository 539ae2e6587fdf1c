"""``POST /api/v1/estimate/datcom`` and ``stabdb estimate`` on both engines: a deck or a stored geometry in, an
estimated source out through the one ingest path; dry runs, refusals and bad requests."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine, text

from tests.helpers.api import assert_envelope, count_values
from tests.helpers.cli import run_cli
from tests.helpers.decks import FIN, ex3

CASEID = "EXAMPLE 3 WING-BODY-TAIL"


def _post(client: TestClient, deck: str, name: str = "ex3.dcm", **form: str) -> object:
    return client.post("/api/v1/estimate/datcom", files={"file": (name, deck.encode())}, data=form)


def test_a_deck_becomes_a_configuration_with_its_geometry_and_an_estimated_source(client: TestClient,
                                                                                   engine: Engine) -> None:
    r = _post(client, ex3())
    assert r.status_code == 201, r.text  # type: ignore[attr-defined]
    body = r.json()  # type: ignore[attr-defined]
    assert body["status"] == "committed" and body["format"] == "estimate"
    est = body["estimate"]
    assert est["configuration"] == "WING-BODY-HORIZONTAL TAIL" and est["mach"] == [0.6]
    assert est["alpha_deg"] == [-2.0, 0.0, 2.0, 4.0]  # 12° is outside the linear range
    # fourteen derivatives (the longitudinal six, C_Yβ, C_nβ, C_lβ and the rotary five: C_lp, C_Yp, C_np, C_nr, C_lr),
    # C_D, C_Dα, C_L and C_m at four α
    assert body["inserted"] == 18 * 4
    cl_beta = est["values"]["Cl_beta"][0]
    assert len(cl_beta) == 4 and cl_beta[3] < cl_beta[2] < cl_beta[1]  # it varies with α: with the swept wing's lift
    curve = client.get("/api/v1/curves", params={"configuration": body["configuration"], "coefficient": "Cl_beta",
                                                "mach": 0.6}).json()
    (series,) = [s for s in curve["series"] if s["source"] == body["source"]]
    assert [p["value"] for p in series["points"]] == pytest.approx(cl_beta)
    assert "4.1.3.2" in est["sections"]["CL_alpha"] and est["sections"]["Cm_q"][-1] == "7.4.1.3"  # the tail last
    cfg, src = body["configuration"], body["source"]
    assert cfg == "example-3-wing-body-tail" and src == "estimate-example-3-wing-body-tail"
    source = client.get(f"/api/v1/sources/{src}").json()
    assert source["kind"] == "estimated" and "USAF DATCOM 4.1.3.2" in source["method"]
    assert "$WGPLNF DHDADI not given: 0 assumed" in source["notes"]  # every default assumed is kept with the values
    geometry = client.get(f"/api/v1/configurations/{cfg}/geometry").json()
    assert geometry["version"] == 1 and geometry["document"]["namelists"]["WGPLNF"]["SSPN"] == 1.5
    config = client.get(f"/api/v1/configurations/{cfg}").json()
    assert config["s_ref"] == pytest.approx(2.25 * 0.3048 ** 2) and config["c_ref"] == pytest.approx(0.822 * 0.3048)
    # the values land as a normal batch: the curves serve them under the canonical names, per radian
    curve = client.get("/api/v1/curves", params={"configuration": cfg, "coefficient": "CL_alpha", "mach": 0.6}).json()
    (series,) = [s for s in curve["series"] if s["source"] == src]
    assert [p["alpha_deg"] for p in series["points"]] == [-2.0, 0.0, 2.0, 4.0]
    assert series["points"][0]["value"] == pytest.approx(est["values"]["CL_alpha"][0][0])
    again = _post(client, ex3())
    assert again.status_code == 200 and again.json()["status"] == "already_ingested"  # type: ignore[attr-defined]


def test_a_dry_run_answers_the_tables_and_stores_nothing(client: TestClient, engine: Engine) -> None:
    before = count_values(engine)
    r = _post(client, ex3(), dry_run="true")
    assert r.status_code == 200, r.text  # type: ignore[attr-defined]
    body = r.json()  # type: ignore[attr-defined]
    assert body["status"] == "dry_run" and body["estimate"]["values"]["CL_alpha"][0][0] > 0
    assert count_values(engine) == before
    with engine.connect() as c:
        assert c.execute(text("SELECT count(*) FROM configuration WHERE slug = 'example-3-wing-body-tail'")).scalar_one() == 0


def test_a_deck_outside_the_methods_is_refused_naming_namelist_and_variable(client: TestClient, engine: Engine) -> None:
    before = count_values(engine)
    err = assert_envelope(_post(client, ex3(("MACH(1)=0.6", "MACH(1)=1.4"))), 422)
    assert err["details"][0]["column"] == "$FLTCON MACH(1)" and "Mach 1.4" in err["message"]
    bad = assert_envelope(_post(client, ex3(("SSPN=1.5,", "SSPN=1.5 SSPNE=,"))), 422)
    assert bad["details"][0]["column"].startswith("column ") and bad["message"].startswith("line ")
    assert count_values(engine) == before


def test_bad_requests_name_the_field(client: TestClient) -> None:
    two = ex3() + "NEXT CASE\n" + ex3()
    err = assert_envelope(_post(client, two), 422)
    assert err["details"][0]["field"] == "case"
    assert _post(client, two, case="2").status_code == 201  # type: ignore[attr-defined]
    assert assert_envelope(_post(client, ex3(), case="x"), 422)["details"][0]["field"] == "case"
    assert assert_envelope(_post(client, ex3(), dry_run="maybe"), 422)["details"][0]["field"] == "dry_run"
    assert assert_envelope(_post(client, ex3(), colour="red"), 422)["details"][0]["field"] == "colour"
    assert assert_envelope(client.post("/api/v1/estimate/datcom", content=b"x", headers={"content-type": "text/plain"}),
                           422)["details"][0]["field"] == "content-type"
    big = assert_envelope(_post(client, ex3() + ("*" + " " * 78 + "\n") * 4000), 413)  # 320 kB of comment cards
    assert "256 KiB" in big["message"]
    r = client.post("/api/v1/estimate/datcom", json={"configuration": "nope", "conditions": {"mach": [0.3]}})
    assert any("alpha_deg" in str(e.get("field")) for e in assert_envelope(r, 422)["details"])
    r = client.post("/api/v1/estimate/datcom", json={"configuration": "nope",
                                                    "conditions": {"mach": [0.3], "alpha_deg": [0.0]}})
    assert r.status_code == 404


def test_a_stored_geometry_is_estimated_at_the_conditions_given(client: TestClient, engine: Engine) -> None:
    assert _post(client, ex3(), dry_run="false").status_code == 201  # type: ignore[attr-defined]
    r = client.post("/api/v1/estimate/datcom", json={
        "configuration": "example-3-wing-body-tail", "source": "ex3-estimate-m02",
        "conditions": {"mach": [0.2, 0.4], "alpha_deg": [0.0, 5.0]}})
    assert r.status_code == 201, r.text
    body = r.json()
    assert body["source"] == "ex3-estimate-m02" and body["estimate"]["mach"] == [0.2, 0.4]
    # the fourteen derivatives, C_L and C_m, no C_D: the stored geometry holds no flight condition's Reynolds number
    assert body["inserted"] == 16 * 2 * 2
    assert any("RNNUB" in n for n in body["estimate"]["notes"]) and "CD" not in body["estimate"]["values"]
    refused = client.post("/api/v1/estimate/datcom", json={
        "configuration": "example-3-wing-body-tail", "conditions": {"mach": [0.95], "alpha_deg": [0.0]}})
    assert assert_envelope(refused, 422)["details"][0]["column"] == "$FLTCON MACH(1)"
    # a configuration without a geometry has nothing to estimate from
    assert client.post("/api/v1/configurations", json={"slug": "bare", "name": "bare", "vehicle_kind": "aircraft",
                                                       "s_ref": 1.0, "b_ref": 1.0, "c_ref": 1.0}).status_code == 201
    none = client.post("/api/v1/estimate/datcom", json={"configuration": "bare",
                                                        "conditions": {"mach": [0.2], "alpha_deg": [0.0]}})
    assert none.status_code == 404


def test_estimate_needs_a_writer(anonymous: TestClient) -> None:
    assert anonymous.post("/api/v1/estimate/datcom", files={"file": ("d", ex3().encode())}).status_code in (401, 403)


def test_the_cli(engine: Engine, tmp_path: Path) -> None:
    deck = tmp_path / "ex3.dcm"
    deck.write_text(ex3())
    dry = run_cli(engine, "estimate", str(deck), "--dry-run", "--json")
    assert dry.returncode == 0, dry.stderr
    report = json.loads(dry.stdout)
    assert report["status"] == "dry_run" and report["configuration"] == "example-3-wing-body-tail"
    assert report["estimate"]["values"]["Cm_q"][0][0] < 0
    ok = run_cli(engine, "estimate", str(deck), "--configuration", "ex3", "--source", "ex3-datcom-est", "--json")
    assert ok.returncode == 0, ok.stdout + ok.stderr
    assert json.loads(ok.stdout)["source"] == "ex3-datcom-est"
    refused = tmp_path / "super.dcm"
    refused.write_text(ex3(("MACH(1)=0.6", "MACH(1)=1.4")))
    rej = run_cli(engine, "estimate", str(refused))
    assert rej.returncode == 1 and "$FLTCON MACH(1)" in rej.stdout + rej.stderr
    two = tmp_path / "two.dcm"
    two.write_text(ex3() + "NEXT CASE\n" + ex3())
    assert run_cli(engine, "estimate", str(two)).returncode == 2


def _estimated_with_measured(client: TestClient, deck: str, source: str, values: dict[str, float]) -> str:
    """Example 3 stored from ``deck`` (its geometry and its estimate) with a mass case and a measured source
    ``source`` holding ``values`` at Mach 0.2 and 0.4, α 0 and 4°; the configuration's slug."""
    assert _post(client, deck, dry_run="false").status_code == 201  # type: ignore[attr-defined]
    cfg = "example-3-wing-body-tail"  # the deck's CASEID
    assert client.put(f"/api/v1/configurations/{cfg}/mass-cases/nominal", json={
        "name": "nominal", "mass": 12.0, "ix": 0.4, "iy": 0.6, "iz": 0.9}).status_code == 200
    assert client.post("/api/v1/sources", json={"slug": source, "kind": "measured",
                                                "name": "balance data (test)"}).status_code == 201
    csv = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n" + "".join(
        f"{cfg},{source},{k},{m},{a},0,{v}\n" for k, v in values.items() for m in (0.2, 0.4) for a in (0, 4))
    assert client.post("/api/v1/ingest", files={"file": ("t.csv", csv.encode())}).status_code == 201
    return cfg


def test_a_stored_modal_analysis_fills_what_the_store_lacks_from_the_geometry_on_request(client: TestClient) -> None:
    """fill_missing: "estimate": the longitudinal derivatives no chosen source holds are estimated from the
    configuration's geometry and listed as estimated; without it the same request is refused naming them."""
    values = {"CL_alpha": 3.9, "CY_beta": -0.35, "Cn_beta": 0.08, "Cl_beta": -0.06, "Cl_p": -0.4, "Cn_r": -0.12}
    cfg = _estimated_with_measured(client, ex3(("XCG=2.60", "XCG=2.30")), "ex3-tunnel", values)
    stored = {"configuration": cfg, "condition": {"mach": 0.3, "altitude": 0.0}, "motion": {"alpha_deg": 2.0},
              "sources": ["ex3-tunnel"]}
    refused = assert_envelope(client.post("/api/v1/analysis/modes", json={"stored": stored}), 422)
    assert "Cm_alpha" in [d["value"] for d in refused["details"]]
    r = client.post("/api/v1/analysis/modes", json={"stored": {**stored, "fill_missing": "estimate"}})
    assert r.status_code == 200, r.text
    used = {u["name"]: u for u in r.json()["derivatives_used"]}
    assert used["CL_alpha"]["kind"] == "measured" and used["CL_alpha"]["value"] == pytest.approx(3.9)
    for name in ("Cm_alpha", "Cm_q", "CL_q", "Cm_alphadot"):
        assert used[name]["kind"] == "estimated" and used[name]["source"] is None
        assert used[name]["note"].startswith("estimated from geometry v1 by the DATCOM methods")
    est = client.post("/api/v1/estimate/datcom", json={"configuration": cfg, "dry_run": True,
                                                      "conditions": {"mach": [0.3], "alpha_deg": [2.0],
                                                                     "altitude_m": 0.0}}).json()  # as the analysis's
    assert used["Cm_q"]["value"] == pytest.approx(est["estimate"]["values"]["Cm_q"][0][0])
    assert any(w.startswith("fill_missing: ") for w in r.json()["warnings"])
    high = client.post("/api/v1/analysis/modes", json={"stored": {**stored, "fill_missing": "estimate",
                                                                  "condition": {"mach": 0.9, "altitude": 0.0}}})
    assert assert_envelope(high, 422)["details"][0]["field"] == "stored.fill_missing"


def test_a_configuration_with_only_its_geometry_gets_a_whole_modal_analysis(client: TestClient) -> None:
    """Every decisive derivative of a stored modal analysis (docs/conventions.md) comes from the geometry when no
    chosen source holds it: with a vertical tail the estimate gives the lateral statics, C_nr, C_lr, C_Yp and C_np too,
    each listed as estimated, and the lateral modes come out."""
    cfg = _estimated_with_measured(client, ex3(("XCG=2.60", "XCG=2.30"), extra=FIN), "ex3-one-value",
                                   {"CL_alpha": 3.9})
    stored = {"configuration": cfg, "condition": {"mach": 0.3, "altitude": 0.0}, "motion": {"alpha_deg": 2.0},
              "sources": ["ex3-one-value"], "fill_missing": "estimate"}
    r = client.post("/api/v1/analysis/modes", json={"stored": stored})
    assert r.status_code == 200, r.text
    used = {u["name"]: u for u in r.json()["derivatives_used"]}
    for name in ("CY_beta", "Cn_beta", "Cl_beta", "Cl_p", "Cn_r", "Cl_r", "CY_p", "Cn_p", "Cm_alpha", "Cm_q"):
        assert used[name]["kind"] == "estimated", name
    assert used["Cn_beta"]["value"] > 0 and used["Cn_r"]["value"] < 0 and used["Cl_beta"]["value"] < 0
    assert used["Cl_r"]["value"] > 0  # the lift's, at α = 2°, and the fin's above the moment centre
    modes = {m["name"]: m for m in r.json()["modes"]}
    assert "dutch_roll" in modes, sorted(modes)  # an oscillatory lateral mode from the estimated derivatives
    assert modes["dutch_roll"]["warnings"] == []


def test_the_drag_polar_takes_the_isa_reynolds_number_without_rnnub(client: TestClient) -> None:
    """A deck with an altitude and no RNNUB (DATCOM then takes the Reynolds number from its atmosphere): the drag
    comes from the ISA's there, said in the notes; example 3's sea level at Mach 0.6 is its own RNNUB, 4.26e6/ft,
    so both decks give the same C_D. A stored geometry's estimate has a drag polar only with an altitude."""
    with_rn = _post(client, ex3(), dry_run="true").json()["estimate"]  # type: ignore[attr-defined]
    deck = ex3(("RNNUB(1)=4.26E6", "NALT=1.0, ALT(1)=0.0"))
    body = _post(client, deck, dry_run="true").json()  # type: ignore[attr-defined]
    est = body["estimate"]
    assert est["values"]["CD"][0] == pytest.approx(with_rn["values"]["CD"][0], rel=0.01)
    assert any(n.startswith("$FLTCON RNNUB not given: the Reynolds number from the ISA at ALT(1) = 0") for n in
               est["notes"])
    assert _post(client, ex3(), dry_run="false").status_code == 201  # type: ignore[attr-defined]
    r = client.post("/api/v1/estimate/datcom", json={
        "configuration": "example-3-wing-body-tail", "dry_run": True,
        "conditions": {"mach": [0.6], "alpha_deg": [0.0, 2.0], "altitude_m": 0.0}})
    assert r.status_code == 200, r.text
    stored = r.json()["estimate"]
    assert stored["values"]["CD"][0] == pytest.approx([with_rn["values"]["CD"][0][1], with_rn["values"]["CD"][0][2]],
                                                      rel=0.01)
    assert any("ISA at 0 m" in n for n in stored["notes"])
