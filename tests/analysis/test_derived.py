"""Derivatives from stored coefficient tables and Mach-independent tables (docs/conventions.md, Derivatives from
coefficient tables; Mach-independent tables), through the API and the CLI, on both engines.

The seeded NASA F-16 (seed_data/real/F16_aero.dml) is checked against an independent linearisation of the same
DAVE-ML model (tests/helpers/f16_linear.py); the slope rule against closed forms on quadratic tables.
"""

from __future__ import annotations

import itertools
import json
import math
from typing import Any

import pytest
from fastapi.testclient import TestClient
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from sqlalchemy import Engine

from app.analysis.derived import stencil
from tests.helpers.cli import run_cli
from tests.helpers.f16_linear import F16, Vehicle

F16_AT = {"configuration": "f-16", "condition": {"mach": 0.3, "altitude": 3000.0}, "motion": {"load_factor": 1}}
RAD = 180.0 / math.pi


def _reference(client: TestClient) -> F16:
    mc = client.get("/api/v1/configurations/f-16").json()["mass_cases"][0]
    return F16(Vehicle(mc["mass"], mc["ix"], mc["iy"], mc["iz"], mc["ixz"]), 0.3, 3000.0)


def _eigenvalues(modes: list[dict[str, Any]]) -> list[complex]:
    out: list[complex] = []
    for m in modes:
        lam = complex(m["eigenvalue"]["re"], m["eigenvalue"]["im"])
        out += [lam, lam.conjugate()] if lam.imag != 0.0 else [lam]
    return out


def _assert_modes_match(body: dict[str, Any], ref: F16) -> None:
    ours = _eigenvalues(body["modes"])
    theirs = list(ref.eigenvalues())
    assert len(ours) == len(theirs) == 8
    for lam in theirs:  # each of the reference's eigenvalues, within 1 % of its modulus
        near = min(ours, key=lambda z: abs(z - lam))
        assert abs(near - lam) <= 0.01 * abs(lam), (lam, near)
        ours.remove(near)


def test_f16_modes_at_mach_0_3_match_an_independent_linearisation_of_its_dml(seeded: Engine,
                                                                            client: TestClient) -> None:
    r = client.post("/api/v1/analysis/modes", json={"stored": F16_AT})
    assert r.status_code == 200, r.text
    body = r.json()
    ref = _reference(client)
    _assert_modes_match(body, ref)
    assert body["trim"]["alpha_deg"] == pytest.approx(ref.alpha, rel=1e-3)
    trim_note = next(w for w in body["warnings"] if w.startswith("trim α"))
    delta = float(trim_note.split("δ = ")[1].split(" deg")[0])
    assert delta == pytest.approx(ref.de, abs=5e-3)  # [deg]: C_m = 0 at the trim elevator
    used = {u["name"]: u for u in body["derivatives_used"]}
    for name in ("CL_alpha", "CD_alpha", "Cm_alpha", "CY_beta", "Cl_beta", "Cn_beta", "CL_q", "CD_q"):
        assert used[name]["kind"] == "derived" and used[name]["note"].startswith("derived:"), used[name]
        assert used[name]["points"] and all(p["mach"] is None for p in used[name]["points"])  # Mach-independent
    for name in ("CL_alpha", "CD_alpha", "Cm_alpha", "CY_beta"):  # shared by the axes: Σ weight × stored value
        pts = used[name]["points"]
        assert used[name]["value"] == pytest.approx(math.fsum(p["weight"] * p["value"] for p in pts), rel=1e-12)
    assert not any("extrapolated" in (u["note"] or "") for u in body["derivatives_used"])
    assert not any("nearest" in w for w in body["warnings"])


def test_f16_slopes_over_alpha_and_the_elevator_are_those_of_its_own_dml(seeded: Engine, client: TestClient) -> None:
    """C_mα, C_mδe and C_Lδe at the trim point from the DAVE-ML file directly (its evaluator, a small central
    difference in α or δe): the stored tables' interval slopes are the same numbers."""
    ref = _reference(client)
    body = client.post("/api/v1/analysis/modes", json={"stored": F16_AT}).json()
    used = {u["name"]: u for u in body["derivatives_used"]}
    h = 1e-4

    def cm(a: float) -> float:
        return ref.coefficients(ref.V, a, 0.0, 0.0, 0.0, 0.0, ref.de)["cm"]

    direct = (cm(ref.alpha + h) - cm(ref.alpha - h)) / (2 * h) * RAD
    assert used["Cm_alpha"]["value"] == pytest.approx(direct, rel=5e-3)

    def at_de(de: float) -> dict[str, float]:  # over the elevator: C_m, and the lift C_X, C_Z give at α
        c = ref.coefficients(ref.V, ref.alpha, 0.0, 0.0, 0.0, 0.0, de)
        a = math.radians(ref.alpha)
        return {"Cm": c["cm"], "CL": -c["cz"] * math.cos(a) + c["cx"] * math.sin(a)}

    hi, lo = at_de(ref.de + h), at_de(ref.de - h)
    for name, coef in (("Cm_de", "Cm"), ("CL_de", "CL")):
        assert used[name]["kind"] == "derived"
        assert used[name]["value"] == pytest.approx((hi[coef] - lo[coef]) / (2 * h) * RAD, rel=5e-3), name


def test_f16_modes_from_the_cli(seeded: Engine) -> None:
    res = run_cli(seeded, "modes", "--configuration", "f-16", "--mach", "0.3", "--altitude", "3000", "--json")
    assert res.returncode == 0, res.stderr
    body = json.loads(res.stdout)
    from app.configurations.service import configuration_view
    from app.db import session_factory

    with session_factory()() as db:
        mc = configuration_view(db, "f-16").mass_cases[0]
    _assert_modes_match(body, F16(Vehicle(mc.mass, mc.ix, mc.iy, mc.iz, mc.ixz), 0.3, 3000.0))


@pytest.mark.parametrize("mach", [0.05, 0.3, 0.9])
def test_a_mach_independent_table_answers_at_any_mach_without_extrapolation(seeded: Engine, client: TestClient,
                                                                            mach: float) -> None:
    got = client.get("/api/v1/values/interpolate", params={"configuration": "f-16", "coefficient": "Cm_q", "mach": mach,
                                                   "alpha_deg": 5.0})
    assert got.status_code == 200, got.text
    body = got.json()
    assert body["value"] == pytest.approx(-5.26)  # Cmq_table at α = 5 (F16_aero.dml, Cmq_fn: -7.21, -5.40, …)
    assert body["extrapolated"] == []
    curves = client.get("/api/v1/curves", params={"configuration": "f-16", "coefficient": "Cm_q", "mach": mach}).json()
    (series,) = curves["series"]
    assert len(series["points"]) == 12 and {p["mach"] for p in series["points"]} == {mach}


def test_curves_of_a_table_over_the_elevator_are_the_clean_one_unless_a_deflection_is_asked(
        seeded: Engine, client: TestClient) -> None:
    """F16_aero.dml CX_table (DE1 × ALPHA1): at δe = 0, α = −10 … 45: −.022 … .138; at δe = −12: −.048 … .167."""
    def cx(**q: float) -> list[float]:
        got = client.get("/api/v1/curves", params={"configuration": "f-16", "coefficient": "CX", "mach": 0.4, **q})
        assert got.status_code == 200, got.text
        (series,) = got.json()["series"]
        return [p["value"] for p in series["points"]]

    clean, down = cx(), cx(delta_deg=-12.0)
    assert len(clean) == len(down) == 12
    assert (clean[0], clean[-1]) == (pytest.approx(-0.022), pytest.approx(0.138))
    assert (down[0], down[-1]) == (pytest.approx(-0.048), pytest.approx(0.167))
    res = run_cli(seeded, "interp", "f-16", "Cm_q", "--mach", "0.7", "--alpha", "5")
    assert res.returncode == 0 and "any" in res.stdout  # the stored point of a Mach-independent table


def _cfg(client: TestClient, slug: str) -> None:
    cfg = {"slug": slug, "name": slug, "vehicle_kind": "aircraft", "s_ref": 16.0, "b_ref": 10.0, "c_ref": 1.6,
           "mass_cases": [{"name": "m", "mass": 1000.0, "ix": 1500.0, "iy": 3000.0, "iz": 4000.0, "ixz": 0.0}]}
    assert client.post("/api/v1/configurations", json=cfg).status_code == 201
    src = {"slug": f"{slug}-src", "kind": "measured", "name": "tables"}
    assert client.post("/api/v1/sources", json=src).status_code == 201


def _ingest(client: TestClient, text: str) -> dict[str, Any]:
    r = client.post("/api/v1/ingest", files={"file": ("t.csv", text.encode())})
    assert r.status_code == 201, r.text
    return r.json()  # type: ignore[no-any-return]


# quadratic tables: C(x) = c0 + c1·x + c2·x² over x in degrees
CM = (0.05, -0.012, -0.0004)
CX = (-0.03, 0.001, 0.00015)
CZ = (-0.2, -0.08, 0.0002)
CY = (0.0, -0.015, 0.0003)


def _q(c: tuple[float, float, float], x: float) -> float:
    return c[0] + c[1] * x + c[2] * x * x


def _dq(c: tuple[float, float, float], x: float) -> float:  # [per deg]
    return c[1] + 2 * c[2] * x


def _lin(c: tuple[float, float, float], x: float) -> float:
    """The quadratic tabulated every 5° and interpolated linearly, as the store does."""
    lo = 5 * math.floor(x / 5)
    t = (x - lo) / 5
    return (1 - t) * _q(c, lo) + t * _q(c, lo + 5)


def _tables(slug: str, mach_line: str = "") -> str:
    lines = [mach_line, "configuration,source,coefficient,mach,alpha_deg,beta_deg,value,axes"]
    for a in range(-10, 21, 5):
        for name, c in (("Cm", CM), ("CX", CX), ("CZ", CZ)):
            lines.append(f"{slug},{slug}-src,{name},0.2,{a},0,{_q(c, a)!r},body")
        for b in (-10, -5, 0, 5, 10):
            lines.append(f"{slug},{slug}-src,CY,0.2,{a},{b},{_q(CY, b)!r},body")
        for name, v in (("Cm_q", -12.0), ("Cl_p", -0.45), ("Cn_r", -0.1), ("Cl_beta", -0.08), ("Cn_beta", 0.1)):
            lines.append(f"{slug},{slug}-src,{name},0.2,{a},0,{v},stability")
    return "\n".join(line for line in lines if line) + "\n"


def _used(client: TestClient, slug: str, alpha: float, mach: float = 0.2) -> dict[str, dict[str, Any]]:
    r = client.post("/api/v1/analysis/modes", json={"stored": {
        "configuration": slug, "condition": {"mach": mach, "altitude": 1000.0}, "motion": {"alpha_deg": alpha},
        "allow_missing": True}})
    assert r.status_code == 200, r.text
    return {u["name"]: u for u in r.json()["derivatives_used"]}


@pytest.mark.parametrize(("alpha", "at"), [
    (2.5, 2.5),  # an interval's midpoint: its slope is the quadratic's derivative there, exactly
    (5.0, 5.0),  # a breakpoint: the centred difference is exact for a quadratic
    (1.0, 2.5),  # elsewhere in [0, 5]: the interval's slope, C'(midpoint) = C'(α) + (2.5 − α)·C''
])
def test_slopes_of_quadratic_tables_follow_the_stated_stencil(seeded: Engine, client: TestClient, alpha: float,
                                                              at: float) -> None:
    _cfg(client, "quad")
    _ingest(client, _tables("quad"))
    used = _used(client, "quad", alpha)
    assert used["Cm_alpha"]["kind"] == "derived"
    assert used["Cm_alpha"]["value"] == pytest.approx(_dq(CM, at) * RAD, rel=1e-9)
    # lift and drag from C_X, C_Z at α with the rotation (C_L = −C_Z cos α + C_X sin α)
    a = math.radians(alpha)
    cx, cz = _lin(CX, alpha), _lin(CZ, alpha)  # the tables as the store interpolates them
    cxa, cza = _dq(CX, at) * RAD, _dq(CZ, at) * RAD
    assert used["CL_alpha"]["value"] == pytest.approx(-cza * math.cos(a) + cxa * math.sin(a) + cz * math.sin(a)
                                                      + cx * math.cos(a), rel=1e-9)
    assert used["CD_alpha"]["value"] == pytest.approx(-cxa * math.cos(a) - cza * math.sin(a) + cx * math.sin(a)
                                                      - cz * math.cos(a), rel=1e-9)
    assert used["CY_beta"]["value"] == pytest.approx(_dq(CY, 0.0) * RAD, rel=1e-9)  # β = 0 a breakpoint: centred
    assert used["Cm_q"]["kind"] == "measured"  # stored as such: taken as stored


def test_trim_alpha_from_body_axis_tables_meets_the_required_lift(seeded: Engine, client: TestClient) -> None:
    _cfg(client, "quad")
    _ingest(client, _tables("quad"))
    r = client.post("/api/v1/analysis/modes", json={"stored": {
        "configuration": "quad", "condition": {"mach": 0.2, "altitude": 1000.0}, "motion": {"load_factor": 1},
        "allow_missing": True}})
    assert r.status_code == 200, r.text
    body = r.json()
    alpha = body["trim"]["alpha_deg"]
    a = math.radians(alpha)
    # piecewise-linear C_X, C_Z between the stored α, turned to lift at α: equal to the weight's C_L
    cl = -_lin(CZ, alpha) * math.cos(a) + _lin(CX, alpha) * math.sin(a)
    rho, v = body["trim"]["rho"], body["trim"]["V"]
    assert cl == pytest.approx(1000.0 * 9.80665 / (0.5 * rho * v * v * 16.0), rel=1e-8)
    assert any(w.startswith("trim α") and "stored tables of quad-src" in w for w in body["warnings"])


def test_a_csv_that_says_mach_independent_holds_at_every_mach(seeded: Engine, client: TestClient) -> None:
    _cfg(client, "quad")
    _ingest(client, _tables("quad", "# mach = independent").replace(",0.2,", ",0,"))
    used = _used(client, "quad", 2.5, mach=0.6)
    assert used["Cm_alpha"]["value"] == pytest.approx(_dq(CM, 2.5) * RAD, rel=1e-9)
    assert used["Cm_q"]["note"] is None and used["Cm_q"]["points"][0]["mach"] is None
    r = client.post("/api/v1/ingest", files={"file": ("m.csv", _tables("quad", "# mach = independent").encode())})
    assert r.status_code == 422 and "mach 0" in r.text  # at Mach 0.2: refused, not silently a Mach-0.2 condition
    _cfg(client, "quad2")  # without the directive: Mach 0 is a condition, and Mach 0.6 is outside it
    _ingest(client, _tables("quad2").replace(",0.2,", ",0,"))
    r = client.post("/api/v1/analysis/modes", json={"stored": {
        "configuration": "quad2", "condition": {"mach": 0.6, "altitude": 1000.0}, "motion": {"alpha_deg": 2.5},
        "allow_missing": True}})
    assert r.status_code == 422 and "mach" in r.text.lower()


def test_seed_f16_stays_idempotent_with_its_flags(engine: Engine) -> None:
    from sqlalchemy import text

    assert run_cli(engine, "seed").returncode == 0
    with engine.connect() as c:
        before = c.execute(text("SELECT count(*), sum(CASE WHEN mach_independent THEN 1 ELSE 0 END) "
                                "FROM value_series")).one()
    assert run_cli(engine, "seed").returncode == 0
    with engine.connect() as c:
        after = c.execute(text("SELECT count(*), sum(CASE WHEN mach_independent THEN 1 ELSE 0 END) "
                               "FROM value_series")).one()
    assert tuple(before) == tuple(after) and after[1] > 0





@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(-40.0, 40.0, allow_nan=False), min_size=3, max_size=12, unique=True),
       st.floats(0.0, 1.0), st.floats(-2.0, 2.0), st.floats(-0.1, 0.1))
def test_the_stencil_brackets_the_reference_and_is_exact_for_quadratics_at_its_centre(
        xs: list[float], u: float, c1: float, c2: float) -> None:
    """For any breakpoints and reference x inside them, the two breakpoints picked hold x (or are its neighbours
    on a breakpoint), and the difference quotient of a quadratic over them is its derivative at their midpoint
    (C(b) − C(a))/(b − a) = c1 + c2·(a + b), a closed form."""
    xs = sorted(xs)
    assume(min(b - a for a, b in itertools.pairwise(xs)) >= 1e-3)
    x = xs[0] + u * (xs[-1] - xs[0])
    lo, hi = stencil(xs, x, "alpha_deg")
    assert lo in xs and hi in xs and lo < hi
    assert lo - 1e-9 <= x <= hi + 1e-9  # x = xs[0] + u·(xs[-1] − xs[0]) can round past the last breakpoint
    inner = [v for v in xs if lo < v < hi]
    assert inner == [] or (len(inner) == 1 and abs(inner[0] - x) <= 1e-9)

    def c(v: float) -> float:
        return c1 * v + c2 * v * v

    assert (c(hi) - c(lo)) / (hi - lo) == pytest.approx(c1 + c2 * (lo + hi), rel=1e-9, abs=1e-9)
