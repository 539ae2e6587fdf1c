"""Real DAVE-ML (S-119) models (tests/formats/data/real/daveml, provenance in its README).

The evaluator is checked against the files' own checkData; the imports against numbers printed in the files
(the test names the line or table); both engines for everything that writes.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine, text

from app.formats import daveml, daveml_eval

REAL = Path(__file__).parent / "data" / "real" / "daveml"
FT = 0.3048
PER_DEG = 180.0 / math.pi


def _model(name: str) -> daveml.Model:
    return daveml.parse((REAL / name).read_bytes())


def _import(client: TestClient, name: str, **form: str) -> dict:  # type: ignore[type-arg]
    r = client.post("/api/v1/import/daveml", files={"file": (name, (REAL / name).read_bytes())}, data=form)
    assert r.status_code in (200, 201, 422), r.text
    body = r.json()
    return body["error"]["report"] if r.status_code == 422 else body  # type: ignore[no-any-return]


def _rows(engine: Engine, config: str, coef: str) -> dict[tuple[float, float, float], tuple[float, str, float | None]]:
    with engine.connect() as c:
        rows = c.execute(text(
            "SELECT v.mach, v.alpha_deg, v.beta_deg, v.value, v.axes, v.uncertainty FROM derivative_value v "
            "JOIN configuration c ON c.id = v.configuration_id WHERE c.slug = :c AND v.coefficient = :k"),
            {"c": config, "k": coef}).all()
    return {(r.mach, r.alpha_deg, r.beta_deg): (r.value, r.axes, r.uncertainty) for r in rows}


@pytest.mark.parametrize(("name", "shots"), [
    ("F16_aero.dml", 16), ("alpha_beta_to_alphaT_phi.dml", 17), ("atmos_76.dml", 42), ("ceil_floor_min_max.dml", 1),
    ("comparison_functions.dml", 5), ("fiveD_table.dml", 9), ("limited_variableDef.dml", 5),
    ("switch_logic.dml", 14), ("tables.dml", 6), ("trig_functions.dml", 3), ("unary_and_binary_minus.dml", 4),
])
def test_every_check_case_of_the_standard_examples_passes_through_the_evaluator(name: str, shots: int) -> None:
    results = daveml_eval.run_checks(_model(name))
    assert len(results) == shots
    assert all(r.passed and r.compared > 0 for r in results), [r for r in results if not r.passed]


def test_a_check_case_that_disagrees_with_mathml_is_reported_not_bent() -> None:
    """basic_functions.dml line 348 expects quotient(6, 5) = 1.2; MathML's quotient is the integer part (1)."""
    results = {r.case: r for r in daveml_eval.run_checks(_model("basic_functions.dml"))}
    bad = results["greater than zero"]
    assert not bad.passed and bad.line == 348 and "output quotient: model 1, file 1.2" in bad.worst
    assert results["less than zero"].passed and results["zero"].passed


def test_f16_check_cases_fail_when_a_table_value_is_changed() -> None:
    """The F-16 shots do exercise the tables: change one Cm_q breakpoint value and the pitch-rate shots fail."""
    data = (REAL / "F16_aero.dml").read_bytes().replace(b"-7.21, -5.40, -5.23, -5.26", b"-7.21, -5.40, -5.23, -9.26")
    failed = {r.case for r in daveml_eval.run_checks(daveml.parse(data)) if not r.passed}
    assert "Positive pitch rate" in failed and "Nominal" not in failed


def test_f16_stores_its_alpha_tables_in_body_axes_and_lists_what_it_cannot_index(
        client: TestClient, engine: Engine) -> None:
    body = _import(client, "F16_aero.dml")
    assert body["status"] == "committed", body
    cfg = body["configuration"]
    geo = client.get(f"/api/v1/configurations/{cfg}").json()
    # lines 368-382: cbar 11.32 ft, bspan 30 ft, sref 300 ft²
    assert geo["s_ref"] == pytest.approx(300 * FT**2) and geo["b_ref"] == pytest.approx(30 * FT)
    assert geo["c_ref"] == pytest.approx(11.32 * FT)
    cmq = _rows(engine, cfg, "Cm_q")  # Cmq_table: -7.21 at α = -10, -6.00 at α = 45 (per rad)
    assert cmq[(0.0, -10.0, 0.0)][0] == pytest.approx(-7.21) and cmq[(0.0, 45.0, 0.0)][0] == pytest.approx(-6.00)
    clp = _rows(engine, cfg, "Cl_p")  # Clp table -0.360 at α = -10; feeds aeroBodyMomentCoefficient_Roll
    assert clp[(0.0, -10.0, 0.0)] == (pytest.approx(-0.360), "body", None)
    cl_da = _rows(engine, cfg, "Cl_da")  # dlda: units _deg, -.041 at β = -30, α = -10
    assert cl_da[(0.0, -10.0, -30.0)][0] == pytest.approx(-0.041 * PER_DEG)
    notes = " ".join(body["notes"])
    assert "all 16 checkData static shot(s) pass" in notes
    assert "cn1: the varID/name spells Cn" in notes  # named "Cn", described as rolling moment: not taken
    # the standard outputs' static parts (body rates 0; airspeed checked not to matter); δe is the δ index
    assert "cx (CX) at 60 point(s) over alpha × el, its static part (q, vt held" in notes
    with engine.connect() as c:
        cx = {(r.delta_deg, r.alpha_deg): r.value for r in c.execute(text(
            "SELECT v.delta_deg, v.alpha_deg, v.value FROM derivative_value v WHERE v.coefficient = 'CX'"))}
    assert cx[(0.0, -10.0)] == pytest.approx(-0.022) and cx[(-24.0, 45.0)] == pytest.approx(0.166)  # CX_table
    cl = _rows(engine, cfg, "Cl")  # Cl0 = ±|Cl0| by the sign of β (Cl0_table at β = 5, α = -10: -.001)
    assert cl[(0.0, -10.0, 5.0)][0] == pytest.approx(-0.001) and cl[(0.0, -10.0, -5.0)][0] == pytest.approx(0.001)


def test_total_angle_of_attack_is_never_alpha_and_the_build_up_is_sampled(client: TestClient, engine: Engine) -> None:
    """twostage_aero.dml: CD is a table over alphaT = (α² + β²)^½ (lines 266-285); CL a table over α."""
    body = _import(client, "twostage_aero.dml")
    assert body["status"] == "committed", body
    cfg = body["configuration"]
    geo = client.get(f"/api/v1/configurations/{cfg}").json()
    assert (geo["s_ref"], geo["b_ref"], geo["c_ref"]) == (7.0, 3.0, 3.0)  # referenceArea, lateral/longitudinal
    cl = _rows(engine, cfg, "CL")
    assert cl[(0.0, 4.0, 0.0)] == (0.49, "stability", None) and cl[(0.0, -10.0, 0.0)][0] == -1.6
    cd = _rows(engine, cfg, "CD")
    alpha_t = math.hypot(2.0, 2.0)  # CD table: 0.23 at 2°, 0.25 at 4°
    assert cd[(0.0, 2.0, 2.0)][0] == pytest.approx(0.23 + (alpha_t - 2.0) / 2.0 * (0.25 - 0.23))
    assert cd[(0.0, 6.0, 0.0)][0] == pytest.approx(0.31)
    assert (0.0, 10.0, 10.0) not in cd  # alphaT 14.1° is outside the table (extrapolate="neither")
    assert any("sampled" in n and "totalCoefficientOfDrag" in n for n in body["notes"])
    assert _rows(engine, cfg, "Cn")[(0.0, 0.0, 20.0)][1] == "body"  # aeroBodyMomentCoefficient_Yaw


@pytest.mark.parametrize(("name", "sigma_at_0"), [
    ("uncertain_1D_table.dml", 0.10 * 5.2 / 3),  # multiplicative, normal, numSigmas 3, bound 0.10 at α = 0
    ("uncertain_variable_table.dml", 0.10 * 5.2 / math.sqrt(3)),  # percentage 10, uniform: half-width/√3
])
def test_an_uncertain_cm_is_cm_with_its_one_sigma(client: TestClient, engine: Engine, name: str,
                                                  sigma_at_0: float) -> None:
    """varID Cm_u, function "Uncertain Cm" / "Nominal Cm", description "… uncertainty …": Cm, never the speed
    derivative Cm_u. The files give no reference geometry, so a configuration is named."""
    cfg = {"slug": "wing", "name": "Wing", "vehicle_kind": "aircraft", "s_ref": 10.0, "b_ref": 8.0, "c_ref": 1.25}
    assert client.post("/api/v1/configurations", json=cfg).status_code == 201
    body = _import(client, name, configuration="wing")
    assert body["status"] == "committed", body
    cm = _rows(engine, "wing", "Cm")
    assert cm[(0.0, 0.0, 0.0)][0] == 5.2 and cm[(0.0, 0.0, 0.0)][2] == pytest.approx(sigma_at_0)
    assert _rows(engine, "wing", "Cm_u") == {}


@pytest.mark.parametrize(("name", "line", "words"), [
    ("uncertain_correl_variables.dml", 46, "dataTable holds 9 values"),  # 9 numbers for 8 breakpoints
    ("twoD_ungridded.dml", 163, "wrong element"),  # griddedTableRef to an ungriddedTableDef's utID
    ("basic_functions.dml", 348, "greater than zero"),
])
def test_files_in_error_are_refused_at_their_line(client: TestClient, engine: Engine, name: str, line: int,
                                                  words: str) -> None:
    body = _import(client, name)
    assert body["status"] == "rejected" and body["errors"][0]["line"] == line and words in body["message"]
    with engine.connect() as c:
        assert c.execute(text("SELECT count(*) FROM configuration")).scalar_one() == 0


@pytest.mark.parametrize(("name", "words"), [
    ("brick_aero.dml", "bodyAngularRate_Roll"),  # damping constants times body rates: nothing over α
    ("aero_cm.dml", "CLM_sym"),  # an output no canonical name fits, over Mach and total α
])
def test_models_the_store_cannot_index_are_refused_with_the_reason(client: TestClient, name: str, words: str) -> None:
    body = _import(client, name)
    assert body["status"] == "rejected" and words in body["message"]


def test_round_trip_keeps_values_names_and_axes(client: TestClient, engine: Engine) -> None:
    """DATCOM (stability axes, CN/CA body) → DAVE-ML export → import: every value, name and axis comes back."""
    datcom = Path(__file__).parent / "data" / "Navion_excerpt.out"
    r = client.post("/api/v1/import/datcom", files={"file": ("nav.out", datcom.read_bytes())},
                    data={"configuration": "nav", "source": "nav-datcom"})
    assert r.status_code == 201, r.text
    xml = client.get("/api/v1/export/daveml", params={"configuration": "nav", "source": "nav-datcom"}).content
    assert b'axisSystem="stability"' in xml and b'axisSystem="body"' in xml
    back = client.post("/api/v1/import/daveml", files={"file": ("nav.dml", xml)},
                       data={"configuration": "nav", "source": "nav-back"})
    assert back.status_code == 201, back.text
    with engine.connect() as c:
        rows = c.execute(text("SELECT s.slug, v.coefficient, v.mach, v.alpha_deg, v.beta_deg, v.value, v.axes "
                              "FROM derivative_value v JOIN source s ON s.id = v.source_id")).all()
    a = {(r.coefficient, r.mach, r.alpha_deg, r.beta_deg): (r.value, r.axes) for r in rows if r.slug == "nav-datcom"}
    b = {(r.coefficient, r.mach, r.alpha_deg, r.beta_deg): (r.value, r.axes) for r in rows if r.slug == "nav-back"}
    assert a == b and len(a) == 167
    assert {ax for _, ax in a.values()} == {"stability", "body"}


@pytest.mark.parametrize(("name", "coef", "point", "value"), [
    ("simple_aero.dml", "CL", (0.0, 4.0, 0.0), None),  # independentVarPts/dependentVarPts over alpha
    ("simplest_aero.dml", "CL", (0.0, 4.0, 0.0), None),
    ("twoD_table.dml", "CL", None, None),  # over Mach and alpha
    ("uncertain_variable_asym.dml", "Cm", (0.0, 0.0, 0.0), 5.2),
])
def test_tables_without_reference_geometry_import_into_a_named_configuration(
        client: TestClient, engine: Engine, name: str, coef: str, point: tuple[float, float, float] | None,
        value: float | None) -> None:
    cfg = {"slug": "wing", "name": "Wing", "vehicle_kind": "aircraft", "s_ref": 10.0, "b_ref": 8.0, "c_ref": 1.25}
    assert client.post("/api/v1/configurations", json=cfg).status_code == 201
    model = _model(name)
    body = _import(client, name, configuration="wing")
    assert body["status"] == "committed", body
    stored = _rows(engine, "wing", coef)
    fn = model.functions[0]
    assert len(stored) == len(fn.values)
    if point is not None:
        assert point in stored
    if value is not None:
        assert stored[point][0] == value  # type: ignore[index]


def test_asymmetric_uniform_bounds_keep_the_one_sigma_of_the_interval(client: TestClient, engine: Engine) -> None:
    """uncertain_variable_asym.dml: additive uniform bounds 0.50 and 0.00, an interval 0.5 wide: σ = 0.5/√12."""
    cfg = {"slug": "wing", "name": "Wing", "vehicle_kind": "aircraft", "s_ref": 10.0, "b_ref": 8.0, "c_ref": 1.25}
    assert client.post("/api/v1/configurations", json=cfg).status_code == 201
    body = _import(client, "uncertain_variable_asym.dml", configuration="wing")
    assert _rows(engine, "wing", "Cm")[(0.0, 10.0, 0.0)][2] == pytest.approx(0.5 / math.sqrt(12))
    assert any("asymmetric" in n for n in body["notes"])


def test_correlated_uncertainty_keeps_each_sigma_and_names_the_correlation(client: TestClient,
                                                                          engine: Engine) -> None:
    """uncertain_correl_variables.dml with its ninth CL value (line 46) removed, so that the table fits its
    eight breakpoints: CL 20 % multiplicative at 3σ, Cm 30 % at 3σ, correlated."""
    data = (REAL / "uncertain_correl_variables.dml").read_bytes().replace(b"0.5, 0.45, 0.30 </dataTable>",
                                                                          b"0.5, 0.45 </dataTable>")
    cfg = {"slug": "wing", "name": "Wing", "vehicle_kind": "aircraft", "s_ref": 10.0, "b_ref": 8.0, "c_ref": 1.25}
    assert client.post("/api/v1/configurations", json=cfg).status_code == 201
    r = client.post("/api/v1/import/daveml", files={"file": ("c.dml", data)}, data={"configuration": "wing"})
    assert r.status_code == 201, r.text
    assert _rows(engine, "wing", "CL")[(0.0, 10.0, 0.0)] == (0.2, "stability", pytest.approx(0.20 * 0.2 / 3))
    assert _rows(engine, "wing", "Cm")[(0.0, 10.0, 0.0)][2] == pytest.approx(0.30 * 3.1 / 3)
    notes = " ".join(r.json()["notes"])
    assert "correlated uncertainty" in notes and "CL_u" in notes and "Cm_u" in notes


def test_absolute_uniform_bounds_are_the_range_of_the_value() -> None:
    """uncertain_variable.dml: CDo = 0.005 may take any value in [0.001, 0.010] (S-119's own example):
    σ = 0.009/√12, not a half-width around the nominal; bounds that do not bracket it are an error."""
    var = _model("uncertain_variable.dml").variables["CDo"]
    assert var.uncertainty is not None
    assert daveml.sigma(var.uncertainty, [0.005], 1) == [pytest.approx(0.009 / math.sqrt(12))]
    with pytest.raises(daveml.DaveError, match="do not bracket"):
        daveml.sigma(var.uncertainty, [0.02], 1)


def test_a_table_without_a_mach_input_says_where_it_is_stored(client: TestClient, engine: Engine) -> None:
    """The F-16 tables are over α (and β, δe) only: stored once as Mach-independent (migration 0010; the mach
    column keeps 0 as the key's placeholder), and the notes say so."""
    body = _import(client, "F16_aero.dml")
    assert any(n.startswith("Mach-independent (no table of theirs has Mach as an input): CX, CX_q")
               for n in body["notes"]), body["notes"]
    assert not any("stored at Mach = 0" in n for n in body["notes"])
    with engine.connect() as c:
        assert c.execute(text("SELECT DISTINCT mach FROM derivative_value")).scalars().all() == [0.0]
        flags = c.execute(text("SELECT DISTINCT mach_independent FROM value_series")).scalars().all()
    assert [bool(f) for f in flags] == [True]
