"""Imports and exports through the API and the CLI on both engines: all or nothing, provenance, round trips."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine, text

from app.formats import daveml
from tests.helpers.api import assert_envelope, count_values
from tests.helpers.cli import run_cli

DATA = Path(__file__).parent / "data"
NAVION = {"slug": "navion", "name": "Navion", "vehicle_kind": "aircraft", "s_ref": 184.0 * 0.3048**2,
          "b_ref": 33.4 * 0.3048, "c_ref": 5.7 * 0.3048}


def _post(client: TestClient, fmt: str, name: str, content: bytes | None = None, **form: str) -> object:
    data = content if content is not None else (DATA / name).read_bytes()
    return client.post(f"/api/v1/import/{fmt}", files={"file": (name, data)}, data=form)


def _counts(engine: Engine) -> tuple[int, int, int, int]:
    with engine.connect() as c:
        return tuple(int(c.execute(text(f"SELECT count(*) FROM {t}")).scalar_one())  # type: ignore[return-value]
                     for t in ("configuration", "source", "ingest_batch", "derivative_value"))


def test_datcom_import_creates_configuration_and_source_with_provenance(client: TestClient, engine: Engine) -> None:
    r = _post(client, "datcom", "SenecaII.out")
    assert r.status_code == 201, r.text  # type: ignore[attr-defined]
    body = r.json()  # type: ignore[attr-defined]
    assert body["status"] == "committed" and body["inserted"] == 196 and body["format"] == "datcom"
    assert body["configuration"] == "total-aircraft" and body["source"] == "datcom-total-aircraft"
    assert any("XCP" in n for n in body["notes"])
    cfg = client.get("/api/v1/configurations/total-aircraft").json()
    assert cfg["s_ref"] == pytest.approx(208.7 * 0.3048**2) and cfg["c_ref"] == pytest.approx(5.18 * 0.3048)
    src = client.get("/api/v1/sources/datcom-total-aircraft").json()
    assert src["kind"] == "estimated" and "DATCOM" in src["facility"] and src["citation"] == "SenecaII.out"
    with engine.connect() as c:
        v = c.execute(text("SELECT value, axes FROM derivative_value WHERE coefficient = 'Cm_alpha' AND alpha_deg = 4")).one()
        assert v.value == pytest.approx(-3.560e-02 * 180 / math.pi) and v.axes == "stability"  # per degree → per rad
        assert c.execute(text("SELECT count(*) FROM derivative_value WHERE coefficient = 'Cm_alpha'")).scalar_one() == 16
        assert c.execute(text("SELECT count(*) FROM derivative_value WHERE coefficient = 'Cn_beta'")).scalar_one() == 20
    again = _post(client, "datcom", "SenecaII.out")
    assert again.status_code == 200 and again.json()["status"] == "already_ingested"  # type: ignore[attr-defined]


def test_datcom_curve_appears_next_to_other_sources(client: TestClient, engine: Engine) -> None:
    assert client.post("/api/v1/configurations", json=NAVION).status_code == 201
    assert client.post("/api/v1/sources", json={"slug": "navion-tunnel", "kind": "measured",
                                                "name": "Navion tunnel (test)"}).status_code == 201
    csv = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n" + "".join(
        f"navion,navion-tunnel,Cm_q,0.158,{a},0,{-15.0 + a / 10}\n" for a in (0, 4, 8))
    assert client.post("/api/v1/ingest", files={"file": ("t.csv", csv.encode())}).status_code == 201
    r = _post(client, "datcom", "Navion_excerpt.out", configuration="navion", source="navion-datcom")
    assert r.status_code == 201, r.text  # type: ignore[attr-defined]
    curves = client.get("/api/v1/curves", params={"configuration": "navion", "coefficient": "Cm_q", "mach": 0.158,
                                                  "beta_deg": 0}).json()
    by = {s["source"]: s for s in curves["series"]}
    assert set(by) == {"navion-tunnel", "navion-datcom"} and by["navion-datcom"]["kind"] == "estimated"
    assert [p["value"] for p in by["navion-datcom"]["points"]] == [-14.87] * 9  # CMQ printed once, every α


def test_malformed_datcom_is_rejected_with_line_and_nothing_stored(client: TestClient, engine: Engine) -> None:
    before = _counts(engine)
    bad = (DATA / "SenecaII.out").read_text().replace("    4.0     .048     .850", "    4.0     .048     x.85", 1)
    err = assert_envelope(_post(client, "datcom", "bad.out", bad.encode()), 422)
    assert err["details"][0]["line"] == 239 and err["details"][0]["column"] == "CL"
    truncated = "\n".join((DATA / "SenecaII.out").read_text().splitlines()[:240])
    err = assert_envelope(_post(client, "datcom", "cut.out", truncated.encode()), 422)
    assert err["details"][0]["line"] == 240 and "truncated" in err["message"]
    err = assert_envelope(_post(client, "datcom", "u16.out", (DATA / "SenecaII.out").read_text().encode("utf-16")), 422)
    assert err["details"][0]["line"] == 1
    assert _counts(engine) == before


def test_rejected_write_leaves_no_configuration_or_source(client: TestClient, engine: Engine) -> None:
    """A duplicate found while writing rolls back the configuration and source the import had created."""
    fn = ('<function name="{n}"><independentVarRef varID="ALPHA"/><dependentVarRef varID="{n}"/><functionDefn>'
          '<griddedTableDef gtID="t{n}"><breakpointRefs><bpRef bpID="A"/></breakpointRefs>'
          '<dataTable>-10, -11</dataTable></griddedTableDef></functionDefn></function>')
    doc = (f'<?xml version="1.0"?><DAVEfunc xmlns="{daveml.NS}"><fileHeader name="dup model"><author name="a" org="b"/>'
           '<creationDate date="2026-01-01"/></fileHeader>'
           '<variableDef name="angleOfAttack" varID="ALPHA" units="deg"/>'
           '<variableDef name="Cmq" varID="Cmq" units="ND"/><variableDef name="Cm_q" varID="Cm_q" units="ND"/>'
           '<variableDef name="referenceWingArea" varID="SW" units="m2" initialValue="10"/>'
           '<variableDef name="referenceWingSpan" varID="BW" units="m" initialValue="8"/>'
           '<variableDef name="referenceWingChord" varID="CW" units="m" initialValue="1.25"/>'
           '<breakpointDef bpID="A"><bpVals>0, 10</bpVals></breakpointDef>'
           + fn.format(n="Cmq") + fn.format(n="Cm_q") + "</DAVEfunc>")
    before = _counts(engine)
    err = assert_envelope(_post(client, "daveml", "dup.dml", doc.encode()), 422)
    assert "duplicate" in json.dumps(err).lower()
    assert _counts(engine) == before
    assert client.get("/api/v1/configurations/dup-model").status_code == 404
    ok = _post(client, "daveml", "one.dml", doc.replace(fn.format(n="Cm_q"), "").encode())
    assert ok.status_code == 201 and client.get("/api/v1/configurations/dup-model").json()["b_ref"] == 8.0  # type: ignore[attr-defined]


def test_reference_dimension_mismatch_is_a_conflict(client: TestClient, engine: Engine) -> None:
    assert client.post("/api/v1/configurations", json={**NAVION, "s_ref": 10.0}).status_code == 201
    before = _counts(engine)
    err = assert_envelope(_post(client, "datcom", "Navion_excerpt.out", configuration="navion"), 409)
    assert "s_ref" in err["message"]
    assert _counts(engine) == before


def test_two_altitudes_become_two_sources(client: TestClient, engine: Engine) -> None:
    body = _post(client, "datcom", "canard_excerpt.out").json()  # type: ignore[attr-defined]
    assert body["status"] == "committed" and len(body["sources"]) == 2
    assert body["sources"][1].endswith("-alt-27432m") and body["inserted"] == 100


def test_daveml_round_trip_export_import_same_values(client: TestClient, engine: Engine) -> None:
    assert _post(client, "datcom", "Navion_excerpt.out", configuration="nav", source="nav-datcom").status_code == 201
    r = client.get("/api/v1/export/daveml", params={"configuration": "nav", "source": "nav-datcom"})
    assert r.status_code == 200 and r.headers["content-type"].startswith("application/xml")
    model = daveml.parse(r.content)
    assert model.check_cases > 0
    imp = _post(client, "daveml", "nav.dml", r.content, configuration="nav", source="nav-roundtrip")
    assert imp.status_code == 201, imp.text  # type: ignore[attr-defined]
    with engine.connect() as c:
        rows = c.execute(text(
            "SELECT s.slug, v.coefficient, v.mach, v.alpha_deg, v.beta_deg, v.value FROM derivative_value v "
            "JOIN source s ON s.id = v.source_id")).all()
    a = {(r.coefficient, r.mach, r.alpha_deg, r.beta_deg): r.value for r in rows if r.slug == "nav-datcom"}
    b = {(r.coefficient, r.mach, r.alpha_deg, r.beta_deg): r.value for r in rows if r.slug == "nav-roundtrip"}
    assert a == b and len(a) == 167


def test_daveml_import_with_uncertainty(client: TestClient, engine: Engine) -> None:
    assert client.post("/api/v1/configurations", json=NAVION).status_code == 201
    r = _post(client, "daveml", "uncertain_1D_table.dml", configuration="navion")
    assert r.status_code == 201 and r.json()["inserted"] == 8  # type: ignore[attr-defined]
    with engine.connect() as c:
        u = c.execute(text("SELECT uncertainty FROM derivative_value WHERE alpha_deg = 0")).scalar_one()
    assert u == pytest.approx(0.10 * 5.2 / 3)
    # no reference geometry in the file and no configuration: refused, nothing written
    before = _counts(engine)
    assert_envelope(_post(client, "daveml", "uncertain_1D_table.dml", configuration="nowhere"), 422)
    assert _counts(engine) == before


def test_avl_import_is_a_vortex_lattice_cfd_source(client: TestClient, engine: Engine) -> None:
    r = _post(client, "avl", "blackcat_st.txt", length_unit="m")
    assert r.status_code == 201, r.text  # type: ignore[attr-defined]
    body = r.json()  # type: ignore[attr-defined]
    src = client.get(f"/api/v1/sources/{body['source']}").json()
    assert src["kind"] == "cfd" and src["method"] == "vortex lattice"
    with engine.connect() as c:
        v = dict(c.execute(text("SELECT coefficient, value FROM derivative_value")).all())
    assert v["Cm_q"] == -9.370290 and v["Cm_de"] == pytest.approx(-0.012331 * 180 / math.pi)
    est = _post(client, "avl", "blackcat_st.txt", configuration=body["configuration"], source="bc-est", kind="estimated")
    assert est.status_code == 201 and client.get("/api/v1/sources/bc-est").json()["kind"] == "estimated"  # type: ignore[attr-defined]


def test_jsbsim_export(client: TestClient, engine: Engine) -> None:
    assert _post(client, "datcom", "Navion_excerpt.out", configuration="nav", source="nav-datcom").status_code == 201
    r = client.get("/api/v1/export/jsbsim", params={"configuration": "nav", "source": "nav-datcom"})
    assert r.status_code == 200
    assert "<aerodynamics name=" in r.text and 'name="aero/coefficient/Cm_q"' in r.text and "aero/ci2vel" in r.text
    assert_envelope(client.get("/api/v1/export/jsbsim", params={"configuration": "nav", "source": "nope"}), 404)


_cli = run_cli  # the stabdb command, in process


def test_cli_import_exit_codes_and_export(engine: Engine, tmp_path: Path) -> None:
    ok = _cli(engine, "import", "datcom", str(DATA / "Navion_excerpt.out"), "--configuration", "nav", "--json")
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["configuration"] == "nav"
    bad = tmp_path / "bad.out"
    bad.write_text("\n".join((DATA / "SenecaII.out").read_text().splitlines()[:240]))
    rej = _cli(engine, "import", "datcom", str(bad))
    assert rej.returncode == 1 and "line 240" in rej.stderr
    assert _cli(engine, "import", "datcom", str(bad), "--on-conflict", "maybe").returncode == 2
    dry = _cli(engine, "import", "avl", str(DATA / "blackcat_st.txt"), "--dry-run")
    assert dry.returncode == 0 and count_values(engine) == 167
    out = tmp_path / "nav.dml"
    exp = _cli(engine, "export", "daveml", "--configuration", "nav", "--source", json.loads(ok.stdout)["source"],
               "-o", str(out))
    assert exp.returncode == 0, exp.stderr
    assert len(daveml.parse(out.read_bytes()).functions) == 19


def test_jsbsim_values_read_back_from_the_xml_are_the_stored_values_in_body_axes(client: TestClient,
                                                                               engine: Engine) -> None:
    """Every exported table, read back from the XML: axis-invariant terms equal the stored values; Cl_beta is
    rotated to body axes by hand here, l_b = cos α · l_s − sin α · n_s (Etkin & Reid §4.4)."""
    import xml.etree.ElementTree as ET

    assert _post(client, "datcom", "Navion_excerpt.out", configuration="nav", source="nav-datcom").status_code == 201
    xml = client.get("/api/v1/export/jsbsim", params={"configuration": "nav", "source": "nav-datcom"}).text
    tables: dict[str, dict[float, float]] = {}
    for fn in ET.fromstring(xml).iter("function"):
        data = fn.find(".//tableData")
        if data is None or data.text is None:
            continue
        pairs = [line.split() for line in data.text.strip().splitlines()]
        tables[fn.get("name", "").rsplit("/", 1)[-1]] = {round(math.degrees(float(a)), 6): float(v) for a, v in pairs}
    with engine.connect() as c:
        stored = {(r.coefficient, r.alpha_deg): (r.value, r.axes) for r in c.execute(text(
            "SELECT coefficient, alpha_deg, value, axes FROM derivative_value"))}
    for name in ("Cm_q", "CL", "CD", "CY_beta", "CL_q", "CL_alphadot"):  # CL_alpha: in the CL table already
        assert name in tables, sorted(tables)
        for alpha, v in tables[name].items():
            assert v == pytest.approx(stored[(name, alpha)][0], rel=1e-7)
    alpha = 4.0
    a = math.radians(alpha)
    expect = math.cos(a) * stored[("Cl_beta", alpha)][0] - math.sin(a) * stored[("Cn_beta", alpha)][0]
    assert stored[("Cl_beta", alpha)][1] == "stability"
    assert tables["Cl_beta"][alpha] == pytest.approx(expect, rel=1e-7)
