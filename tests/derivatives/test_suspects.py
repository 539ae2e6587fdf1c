"""Suspect values (app/derivatives/suspects.py): flagged at ingest, kept with the batch, named by every analysis
that uses one, silenced by a writer's review. On SQLite and PostgreSQL, through the API and the CLI."""

from __future__ import annotations

import json
import math
from typing import Any

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from app.units import RAD_TO_DEG
from tests.helpers.api import assert_envelope
from tests.helpers.cli import run_cli
from tests.helpers.suspects import DATCOM_ALPHAS, MEASURED, NAVION_MODEL, PER_DEGREE_CN_BETA, dutch_roll_wn, per_degree_csv


def _key(client: TestClient, role: str, name: str) -> dict[str, str]:
    from app.auth.service import create_key
    from app.db import session_factory

    with session_factory()() as db:
        _, key = create_key(db, role, name)
    return {"Authorization": f"Bearer {key}"}


def _upload(client: TestClient, body: bytes, **form: Any) -> dict[str, Any]:
    r = client.post("/api/v1/ingest", files={"file": ("cn_beta.csv", body, "text/csv")}, data=form)
    assert r.status_code in (200, 201), r.text
    return r.json()  # type: ignore[no-any-return]


def _suspect_warnings(body: dict[str, Any]) -> list[str]:
    return [w for w in body["warnings"] if w.startswith("suspect value used")]


def test_per_degree_cn_beta_is_flagged_warned_of_everywhere_and_silenced_by_review(
        seeded: Engine, client: TestClient) -> None:
    """The per-degree C_nβ reproduced: without the flag the dutch roll's ω_n drops with no word; now the ingest
    report lists the series, every analysis names Cn_beta, the source and the reason, and a review silences it."""
    assert client.post("/api/v1/sources", json=MEASURED).status_code == 201
    before = client.post("/api/v1/analysis/modes", json={"stored": NAVION_MODEL}).json()
    assert _suspect_warnings(before) == []
    datcom = next(u for u in before["derivatives_used"] if u["name"] == "Cn_beta")
    assert datcom["source"] == "datcom-navion"

    report = _upload(client, per_degree_csv())
    assert report["status"] == "committed" and "1 suspect series" in report["message"]
    [entry] = report["suspects"]
    assert entry["coefficient"] == "Cn_beta" and entry["source"] == MEASURED["slug"]
    assert entry["configuration"] == "navion" and entry["batch"] == report["batch"] and entry["id"] >= 1
    assert entry["check"] == "per_degree_vs_source" and entry["other_source"] == "datcom-navion"
    assert entry["points"] == len(DATCOM_ALPHAS) and entry["typical"] == pytest.approx(PER_DEGREE_CN_BETA)
    # the ratio is the DATCOM value over the upload, on the common α (DATCOM prints one C_nβ for every α)
    assert entry["ratio"] == pytest.approx(datcom["value"] / PER_DEGREE_CN_BETA, rel=1e-6)
    assert "per degree" in entry["reason"] and "datcom-navion" in entry["reason"]
    print("ingest report suspect entry:", json.dumps(entry))

    # /compare says the same of the pair (its per-degree band and the ingest's are one function)
    cmp = client.get("/api/v1/compare", params=[("configuration", "navion"), ("coefficient", "Cn_beta"),
                                                ("mach", 0.158), ("source", MEASURED["slug"]),
                                                ("source", "datcom-navion")]).json()
    assert cmp["unit_suspect"] and cmp["ratio_median"] == pytest.approx(entry["ratio"])

    after = client.post("/api/v1/analysis/modes", json={"stored": NAVION_MODEL}).json()
    used = next(u for u in after["derivatives_used"] if u["name"] == "Cn_beta")
    assert used["source"] == MEASURED["slug"]  # measured outranks the estimate
    [warning] = _suspect_warnings(after)
    assert "Cn_beta" in warning and MEASURED["slug"] in warning and entry["reason"] in warning
    assert f"/suspects/{entry['id']}/review" in warning
    wn_without, wn_with = dutch_roll_wn(before), dutch_roll_wn(after)
    print(f"dutch roll ω_n: {wn_without:.3f} rad/s with DATCOM's C_nβ, {wn_with:.3f} with the suspect one")
    # a 42-times smaller C_nβ leaves the dutch roll a fraction of its frequency (ω_n² ~ N_β to first order)
    assert wn_with < 0.5 * wn_without

    # every study on the same model says so too, and the HTML report shows it in its warnings block
    studies: dict[str, dict[str, Any]] = {
        "root-locus": {"stored": NAVION_MODEL, "derivative": "Cn_beta", "steps": 11},
        "sensitivity": {"stored": NAVION_MODEL},
        "uncertainty": {"stored": NAVION_MODEL, "samples": 20, "uncertainties": {"Cn_beta": 0.0005}},
        "response": {"stored": NAVION_MODEL, "input": {"control": "dr"}, "duration": 1.0},
    }
    for path, body in studies.items():
        r = client.post(f"/api/v1/analysis/{path}", json=body)
        assert r.status_code == 200, (path, r.text)
        assert _suspect_warnings(r.json()) == [warning], path
    html = client.post("/api/v1/analysis/report", json={"stored": NAVION_MODEL})
    assert html.status_code == 200
    block = html.text.split("id='suspects'", 1)[1].split("</div>", 1)[0]
    assert "Cn_beta" in block and MEASURED["slug"] in block and "looks per degree" in block

    listed = client.get("/api/v1/derivatives/suspects", params={"configuration": "navion"}).json()
    assert [f["id"] for f in listed] == [entry["id"]] and listed[0]["reviewed_at"] is None
    assert client.get("/api/v1/derivatives/suspects", params={"configuration": "saccon"}).json() == []
    assert_envelope(client.get("/api/v1/derivatives/suspects", params={"configuration": "nowhere"}), 404)

    # a review needs a writer key, names the key and its time, and silences every analysis
    assert_envelope(client.post(f"/api/v1/derivatives/suspects/{entry['id']}/review",
                                headers=_key(client, "reader", "a reader")), 403)
    assert_envelope(client.post("/api/v1/derivatives/suspects/999999/review"), 404)
    r = client.post(f"/api/v1/derivatives/suspects/{entry['id']}/review", headers=_key(client, "writer", "tunnel team"))
    assert r.status_code == 200, r.text
    reviewed = r.json()
    assert "tunnel team" in reviewed["reviewed_by"] and reviewed["reviewed_at"] is not None
    again = client.post(f"/api/v1/derivatives/suspects/{entry['id']}/review").json()  # the first review stays
    assert (again["reviewed_by"], again["reviewed_at"]) == (reviewed["reviewed_by"], reviewed["reviewed_at"])
    silenced = client.post("/api/v1/analysis/modes", json={"stored": NAVION_MODEL}).json()
    assert _suspect_warnings(silenced) == [] and dutch_roll_wn(silenced) == pytest.approx(wn_with)
    assert client.get("/api/v1/derivatives/suspects", params={"configuration": "navion", "reviewed": False}).json() == []
    assert [f["id"] for f in client.get("/api/v1/derivatives/suspects",
                                        params={"configuration": "navion", "reviewed": True}).json()] == [entry["id"]]


def test_the_value_given_per_degree_is_not_flagged_and_a_replacement_ends_the_warning(
        seeded: Engine, client: TestClient) -> None:
    """The same number with its units line is converted (0.0012 × 57.3 = 0.069 per rad, 1.36 × DATCOM's) and
    raises nothing; replacing the suspect values with those ends the warning, and rolling the flagged batch back
    takes its flag out of the listing."""
    assert client.post("/api/v1/sources", json=MEASURED).status_code == 201
    flagged = _upload(client, per_degree_csv())
    assert len(flagged["suspects"]) == 1
    fixed = _upload(client, b"# units = per_deg\n" + per_degree_csv(), on_conflict="replace")
    assert fixed["status"] == "committed" and fixed["replaced"] == len(DATCOM_ALPHAS) and fixed["suspects"] == []
    body = client.post("/api/v1/analysis/modes", json={"stored": NAVION_MODEL}).json()
    used = next(u for u in body["derivatives_used"] if u["name"] == "Cn_beta")
    assert used["value"] == pytest.approx(PER_DEGREE_CN_BETA * RAD_TO_DEG, rel=1e-3)
    assert _suspect_warnings(body) == []  # the flagged batch's values are no longer used
    listed = client.get("/api/v1/derivatives/suspects", params={"configuration": "navion"})
    assert listed.json() == []  # nor listed: nothing of that batch stands in the sweep
    assert client.delete(f"/api/v1/ingest/{fixed['batch']}").status_code == 200
    back = client.post("/api/v1/analysis/modes", json={"stored": NAVION_MODEL}).json()
    assert len(_suspect_warnings(back)) == 1  # the suspect values are back, and so is the warning
    again = client.get("/api/v1/derivatives/suspects", params={"configuration": "navion"}).json()
    assert [f["batch"] for f in again] == [flagged["batch"]]
    assert client.delete(f"/api/v1/ingest/{flagged['batch']}").status_code == 200
    assert client.get("/api/v1/derivatives/suspects", params={"configuration": "navion"}).json() == []


def test_sign_and_physical_bound_checks_and_a_dry_run(seeded: Engine, client: TestClient) -> None:
    """Without another source to compare with: a pitch-damping sweep that is mostly positive, and a lift slope
    below any lifting vehicle's (2π per rad entered per degree), are flagged; plausible ones are not; a dry run
    lists its suspects without keeping them."""
    cfd = "seed001-saccon-fluent"
    rows = [{"configuration": "saccon", "source": cfd, "coefficient": c, "mach": 0.5, "alpha_deg": a, "beta_deg": 0.0,
             "value": v} for c, v in (("Cm_q", 8.0), ("Cl_p", -0.3), ("CL_alpha", 2 * math.pi / RAD_TO_DEG),
                                      ("Cn_r", -0.2)) for a in (0.0, 5.0, 10.0)]
    rows += [{"configuration": "saccon", "source": cfd, "coefficient": "CN_alpha", "mach": 0.5, "alpha_deg": a,
              "beta_deg": 0.0, "value": 2.5} for a in (0.0, 5.0, 10.0)]
    dry = client.post("/api/v1/derivatives", json={"values": rows, "dry_run": True}).json()
    assert dry["status"] == "dry_run"
    assert sorted((s["coefficient"], s["check"], s["id"]) for s in dry["suspects"]) == [
        ("CL_alpha", "per_degree_bounds", None), ("Cm_q", "sign", None)]
    assert client.get("/api/v1/derivatives/suspects").json() == []
    done = client.post("/api/v1/derivatives", json={"values": rows})
    assert done.status_code == 201, done.text
    got = {s["coefficient"]: s for s in done.json()["suspects"]}
    assert set(got) == {"CL_alpha", "Cm_q"}
    assert "3 of 3 values are positive" in got["Cm_q"]["reason"] and got["Cm_q"]["ratio"] is None
    assert got["CL_alpha"]["typical"] == pytest.approx(2 * math.pi / RAD_TO_DEG)
    assert "looks per degree" in got["CL_alpha"]["reason"]
    listed = client.get("/api/v1/derivatives/suspects", params={"configuration": "saccon"}).json()
    assert sorted(f["coefficient"] for f in listed) == ["CL_alpha", "Cm_q"]


def test_cli_lists_and_reviews_suspects(seeded: Engine, client: TestClient, tmp_path: Any) -> None:
    """``stabdb ingest`` prints the suspect table, ``stabdb suspects list`` the open flags, ``review`` keeps who."""
    assert client.post("/api/v1/sources", json=MEASURED).status_code == 201
    path = tmp_path / "cn_beta.csv"
    path.write_bytes(per_degree_csv())
    ran = run_cli(seeded, "ingest", str(path), "--json")
    assert ran.returncode == 0, ran.stderr
    [entry] = json.loads(ran.stdout)["suspects"]
    assert entry["coefficient"] == "Cn_beta" and entry["source"] == MEASURED["slug"]
    listed = run_cli(seeded, "suspects", "list", "--configuration", "navion", "--json")
    assert listed.returncode == 0 and [f["id"] for f in json.loads(listed.stdout)] == [entry["id"]]
    table = run_cli(seeded, "suspects", "list")
    assert "Cn_beta" in table.stdout and "navion-tunnel" in table.stdout
    assert run_cli(seeded, "suspects", "review", "999999").returncode == 1
    done = run_cli(seeded, "suspects", "review", str(entry["id"]), "--by", "alice", "--json")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["reviewed_by"] == "alice"
    assert json.loads(run_cli(seeded, "suspects", "list", "--json").stdout) == []
    assert [f["reviewed_by"] for f in json.loads(run_cli(seeded, "suspects", "list", "--all", "--json").stdout)] == ["alice"]
    modes = client.post("/api/v1/analysis/modes", json={"stored": NAVION_MODEL}).json()
    assert _suspect_warnings(modes) == []
