"""Real Digital DATCOM print files (tests/formats/data/real/datcom, provenance in its README), on both engines.

Every expected number below was read off the file itself (the line is named), not from the reader's output.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine, text

REAL = Path(__file__).parent / "data" / "real" / "datcom"
PER_DEG = 180.0 / math.pi
FT = 0.3048
# Files that hold derivative tables: every one must import.
TABLES = ["ex1.out", "ex2.out", "ex3.out", "ex4.out", "ex5.out", "ex6.out", "ex7.out", "ex8.out",
          "ASW-20.out", "B-737.out", "Citation.out", "Citation_simple.out", "Navion.out", "SenecaII.out", "canard.out"]


def _import(client: TestClient, name: str, **form: str) -> dict:  # type: ignore[type-arg]
    r = client.post("/api/v1/import/datcom", files={"file": (name, (REAL / name).read_bytes())}, data=form)
    assert r.status_code in (200, 201, 422), r.text
    body = r.json()
    return body["error"]["report"] if r.status_code == 422 else body  # type: ignore[no-any-return]


def _value(engine: Engine, config: str, coef: str, mach: float, alpha: float) -> list[float]:
    with engine.connect() as c:
        return [float(v) for v in c.execute(text(
            "SELECT v.value FROM derivative_value v JOIN configuration c ON c.id = v.configuration_id "
            "WHERE c.slug = :c AND v.coefficient = :k AND abs(v.mach - :m) < 1e-9 AND abs(v.alpha_deg - :a) < 1e-9"),
            {"c": config, "k": coef, "m": mach, "a": alpha}).scalars()]


@pytest.mark.parametrize("name", TABLES)
def test_every_file_with_derivative_tables_imports(client: TestClient, name: str) -> None:
    body = _import(client, name)
    assert body["status"] == "committed", body
    assert body["inserted"] > 0 and len(set(body["configurations"])) == len(body["configurations"])
    assert len(set(body["sources"])) == len(body["sources"])


def test_overflow_cells_and_undefined_alpha_rows_are_no_value_and_listed(client: TestClient, engine: Engine) -> None:
    body = _import(client, "ex1.out")
    notes = " ".join(body["notes"])
    assert "line 436 XCP" in notes  # ex1.out line 436: α = 0, XCP printed ******
    assert "line 443" in notes  # ex1.out line 443: the row printed with NDM under ALPHA (NALPHA 11, 10 angles given)
    cfg = "approximate-axisymmetric-body-solution-example-problem-1-case-1"
    assert _value(engine, cfg, "CD", 0.6, 20.0) == [pytest.approx(0.044)]  # line 442
    with engine.connect() as c:  # 10 printed angles of attack, not 11
        n = c.execute(text("SELECT count(DISTINCT alpha_deg) FROM derivative_value v JOIN configuration c "
                           "ON c.id = v.configuration_id WHERE c.slug = :c"), {"c": cfg}).scalar_one()
    assert n == 10


def test_cases_with_the_same_geometry_share_one_configuration(client: TestClient, engine: Engine) -> None:
    """ex1 case 3 reruns case 2's saved cambered body at other Mach numbers: one configuration, two sources.
    Case 4 adds BODY DS=0.0: a different body, its own configuration."""
    body = _import(client, "ex1.out")
    assert body["configurations"] == ["approximate-axisymmetric-body-solution-example-problem-1-case-1",
                                      "asymmetric-cambered-body-solution-example-problem-1-case-2",
                                      "hypersonic-body-solution-example-problem-1-case-4"]
    with engine.connect() as c:
        rows = c.execute(text(
            "SELECT DISTINCT s.slug, v.mach FROM derivative_value v JOIN configuration c ON c.id = v.configuration_id "
            "JOIN source s ON s.id = v.source_id WHERE c.slug = 'asymmetric-cambered-body-solution-example-problem-1-case-2' "
            "ORDER BY v.mach")).all()
    assert {r.mach for r in rows} == {0.6, 0.9, 1.4, 2.5} and len({r.slug for r in rows}) == 2


def test_titles_sharing_a_prefix_get_their_own_configurations_and_units(client: TestClient, engine: Engine) -> None:
    """ex4: case 1 in feet at Mach 0.6, case 2 (DIM M, other input cards) in metres at Mach 2.0."""
    body = _import(client, "ex4.out")
    assert body["configurations"] == ["body-plus-wing-plus-canard-example-problem-4-case-1",
                                      "body-plus-wing-plus-canard-example-problem-4-case-2"]
    one = client.get("/api/v1/configurations/body-plus-wing-plus-canard-example-problem-4-case-1").json()
    two = client.get("/api/v1/configurations/body-plus-wing-plus-canard-example-problem-4-case-2").json()
    assert one["s_ref"] == pytest.approx(694.2 * FT**2) and one["c_ref"] == pytest.approx(18.07 * FT)  # line 195
    # line 311: "M  M/SEC  N/ M**2  DEG K  1/ M  M**2  M ..."; line 312: S = 64.493, LONG 5.508, LAT 13.911
    assert two["s_ref"] == pytest.approx(64.493) and two["c_ref"] == pytest.approx(5.508)
    assert two["b_ref"] == pytest.approx(13.911) and two["mrp_x"] == pytest.approx(12.180)
    cfg = "body-plus-wing-plus-canard-example-problem-4-case-2"
    assert _value(engine, cfg, "Cm_alpha", 2.0, 0.0) == [pytest.approx(-2.029e-02 * PER_DEG)]  # line 316
    assert _value(engine, cfg, "Cl_beta", 2.0, 5.0) == [pytest.approx(-1.563e-06 * PER_DEG)]  # line 317
    # CYB is printed once (line 316) and carried; XCP ****** (line 316) is listed, never a number
    assert _value(engine, cfg, "CY_beta", 2.0, 15.0) == [pytest.approx(-2.266e-04 * PER_DEG)]
    assert "line 316 XCP" in " ".join(body["notes"])


def test_a_value_printed_in_one_row_only_is_stored_at_that_alpha_alone(client: TestClient, engine: Engine) -> None:
    """ex2 case 1 at Mach 0.9 (lines 203-213): CD, CLA and CMA are printed at α = -6 only (NDM or blank below)."""
    _import(client, "ex2.out")
    cfg = "straight-tapered-exposed-wing-solution-example-problem-2-case-1"
    assert _value(engine, cfg, "CD", 0.9, -6.0) == [pytest.approx(0.004)]
    assert _value(engine, cfg, "CL_alpha", 0.9, -6.0) == [pytest.approx(2.645e-02 * PER_DEG)]
    for alpha in (-4.0, 0.0, 24.0):
        assert _value(engine, cfg, "CD", 0.9, alpha) == [] and _value(engine, cfg, "CL_alpha", 0.9, alpha) == []
    assert _value(engine, cfg, "CL", 0.9, -6.0) == []  # NDM


@pytest.mark.parametrize(("name", "config", "mach", "alpha", "coef", "value", "s_ft2"), [
    # B-737.out lines 402/406 (per radian): S 1329.9 ft², CMA -2.541, CNB 1.786E-01 printed once
    ("B-737.out", "total-total-boeing-b-737", 0.2, -16.0, "Cm_alpha", -2.541, 1329.9),
    ("B-737.out", "total-total-boeing-b-737", 0.2, -4.0, "Cn_beta", 1.786e-01, 1329.9),
    # Citation_simple.out line 497 (per degree)
    ("Citation_simple.out", "total-total-citation-ii-model-550-aircraft-simple", None, -16.0, "Cm_alpha",
     -2.429e-02 * PER_DEG, None),
    # ASW-20.out line 381 (per radian): CMA is positive in the file and stays so
    ("ASW-20.out", "total-total-asw-20-sailplane", None, -2.0, "Cm_alpha", 8.846e-01, None),
])
def test_complete_aircraft_spot_values(client: TestClient, engine: Engine, name: str, config: str,
                                       mach: float | None, alpha: float, coef: str, value: float,
                                       s_ft2: float | None) -> None:
    body = _import(client, name)
    assert config in body["configurations"]
    with engine.connect() as c:
        got = c.execute(text(
            "SELECT v.value FROM derivative_value v JOIN configuration c ON c.id = v.configuration_id WHERE "
            "c.slug = :c AND v.coefficient = :k AND abs(v.alpha_deg - :a) < 1e-9 ORDER BY v.mach LIMIT 1"),
            {"c": config, "k": coef, "a": alpha}).scalar_one()
    assert got == pytest.approx(value, rel=1e-9)
    if s_ft2 is not None:
        assert client.get(f"/api/v1/configurations/{config}").json()["s_ref"] == pytest.approx(s_ft2 * FT**2)


@pytest.mark.parametrize(("name", "line", "words"), [
    ("ex10.out", 1, "SPECIAL CONTROL METHODS"),  # transverse-jet sizing: no α table
    ("ex11.out", 1, "AERODYNAMIC CONTROL EFFECTIVENESS AT HYPERSONIC SPEEDS"),  # flap increments per δ
    ("ex9.out", 66, "LAT. NA"),  # lifting body: no lateral reference length for a new configuration
])
def test_refusals_name_the_line_and_the_reason(client: TestClient, engine: Engine, name: str, line: int,
                                               words: str) -> None:
    body = _import(client, name)
    assert body["status"] == "rejected" and body["errors"][0]["line"] == line and words in body["message"]
    with engine.connect() as c:
        assert c.execute(text("SELECT count(*) FROM configuration")).scalar_one() == 0


def test_lifting_body_imports_into_a_named_configuration_without_its_lateral_moments(
        client: TestClient, engine: Engine) -> None:
    """ex9.out line 66: S 0.989 ft², LONG 1.915 ft, LAT NA. Into a configuration with that S and c̄ the
    longitudinal values and CY_beta go in; Cl_beta and Cn_beta (referred to an unprinted span) do not."""
    cfg = {"slug": "lifting-body", "name": "Lifting body", "vehicle_kind": "aircraft", "s_ref": 0.989 * FT**2,
           "b_ref": 1.03 * FT, "c_ref": 1.915 * FT}
    assert client.post("/api/v1/configurations", json=cfg).status_code == 201
    body = _import(client, "ex9.out", configuration="lifting-body")
    assert body["status"] == "committed", body
    assert _value(engine, "lifting-body", "Cm_alpha", 0.26, 10.0) == [pytest.approx(4.181e-03 * PER_DEG)]  # line 72
    assert _value(engine, "lifting-body", "CY_beta", 0.26, 10.0) == [pytest.approx(-5.526e-03 * PER_DEG)]
    assert _value(engine, "lifting-body", "Cl_beta", 0.26, 10.0) == []
    assert any("LAT. NA" in n for n in body["notes"])
