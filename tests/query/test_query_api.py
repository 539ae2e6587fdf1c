"""Curves, compare, conversions and data-quality endpoints on both engines, against independent references."""

from __future__ import annotations

import csv
import io
import math
from typing import Any

import pytest
from fastapi.testclient import TestClient

from tests.helpers.api import assert_envelope

D = math.pi / 180


def _write(client: TestClient, rows: list[dict[str, Any]]) -> None:
    base = {"configuration": "saccon", "source": "seed001-saccon-fluent", "beta_deg": 0.0, "axes": "stability"}
    r = client.post("/api/v1/derivatives", json={"values": [{**base, **row} for row in rows]})
    assert r.status_code == 201, r.text


def test_curve_of_seed_003_table_1(seeded: Any, client: TestClient) -> None:
    r = client.get("/api/v1/curves", params={"configuration": "btt-missile", "coefficient": "Cm_q", "mach": 0.8})
    assert r.status_code == 200, r.text
    (series,) = r.json()["series"]
    assert series["source"] == "seed003-btt-datcom" and series["kind"] == "estimated"
    pts = series["points"]
    assert [p["alpha_deg"] for p in pts] == [1.5, 4.4, 5.8, 9.8, 15.1, 24.7]
    assert pts[0]["value"] == -264.9 and all(p["batch"] >= 1 for p in pts)
    two = client.get("/api/v1/curves", params=[("configuration", "btt-missile"), ("coefficient", "Cm_q"),
                                               ("coefficient", "Cn_r"), ("mach", 0.8)]).json()
    assert sorted(s["coefficient"] for s in two["series"]) == ["Cm_q", "Cn_r"]
    deg = client.get("/api/v1/curves", params={"configuration": "btt-missile", "coefficient": "Cm_q", "mach": 0.8,
                                               "units": "per_deg"}).json()
    assert deg["series"][0]["points"][0]["value"] == pytest.approx(-264.9 * D)
    assert deg["series"][0]["units"] == "per_deg"
    text = client.get("/api/v1/curves", params={"configuration": "btt-missile", "coefficient": "Cm_q", "mach": 0.8,
                                                "format": "csv"})
    assert text.headers["content-type"].startswith("text/csv")
    rows = list(csv.DictReader(io.StringIO(text.text)))
    assert len(rows) == 6 and float(rows[0]["value"]) == -264.9 and rows[0]["source"] == "seed003-btt-datcom"


def test_curve_against_mach_and_errors(seeded: Any, client: TestClient) -> None:
    _write(client, [{"coefficient": "CY_beta", "mach": m, "alpha_deg": 5.0, "value": -0.5 - m} for m in (0.2, 0.4, 0.6)])
    r = client.get("/api/v1/curves", params={"configuration": "saccon", "coefficient": "CY_beta", "x": "mach", "alpha_deg": 5})
    pts = r.json()["series"][0]["points"]
    assert [p["mach"] for p in pts] == [0.2, 0.4, 0.6] and r.json()["x"] == "mach"
    err = assert_envelope(client.get("/api/v1/curves", params={"configuration": "saccon", "coefficient": "CY_beta",
                                                               "x": "mach"}), 422)
    assert err["details"][0]["field"] == "alpha_deg"
    assert_envelope(client.get("/api/v1/curves", params={"configuration": "saccon", "coefficient": "Cy_beta", "mach": 0.2}), 422)
    assert_envelope(client.get("/api/v1/curves", params={"configuration": "nope", "coefficient": "CY_beta", "mach": 0.2}), 404)


def test_curve_axis_transform_matches_an_independent_rotation(seeded: Any, client: TestClient) -> None:
    a = 12.0
    stab = {"Cl_p": -0.4, "Cl_r": 0.12, "Cn_p": -0.05, "Cn_r": -0.15}
    _write(client, [{"coefficient": k, "mach": 0.3, "alpha_deg": a, "value": v} for k, v in stab.items()])
    r = client.get("/api/v1/curves", params=[("configuration", "saccon"), ("coefficient", "Cl_p"), ("coefficient", "Cn_r"),
                                             ("mach", 0.3), ("axes", "body")])
    got = {s["coefficient"]: s["points"][0]["value"] for s in r.json()["series"]}
    # body rates: p_s = p cos α + r sin α; body moments l = l_s cos α − n_s sin α (rotation matrices, numerically)
    c, s = math.cos(a * D), math.sin(a * D)
    T = [[c, s], [-s, c]]
    Ds = [[stab["Cl_p"], stab["Cl_r"]], [stab["Cn_p"], stab["Cn_r"]]]
    Db = [[sum(T[k][i] * Ds[k][m] * T[m][j] for k in range(2) for m in range(2)) for j in range(2)] for i in range(2)]
    assert got["Cl_p"] == pytest.approx(Db[0][0]) and got["Cn_r"] == pytest.approx(Db[1][1])


def test_compare_flags_differences_and_a_degree_mixup(seeded: Any, client: TestClient) -> None:
    alphas = (0.0, 5.0, 10.0)
    _write(client, [{"coefficient": "Cm_q", "mach": 0.3, "alpha_deg": x, "value": -10.0 - x, "uncertainty": 0.5} for x in alphas])
    _write(client, [{"coefficient": "Cm_q", "mach": 0.3, "alpha_deg": x, "value": -10.2 - x + (2.0 if x == 10 else 0.0),
                     "uncertainty": 0.5, "source": "seed001-saccon-dnw-nwb"} for x in alphas])
    r = client.get("/api/v1/compare", params=[("configuration", "saccon"), ("coefficient", "Cm_q"), ("mach", 0.3),
                                              ("source", "seed001-saccon-fluent"), ("source", "seed001-saccon-dnw-nwb")])
    assert r.status_code == 200, r.text
    body = r.json()
    assert [p["x"] for p in body["points"]] == list(alphas)
    assert body["points"][0]["difference"] == pytest.approx(-0.2)
    assert body["points"][0]["combined_uncertainty"] == pytest.approx(math.hypot(0.5, 0.5))
    assert [p["exceeds"] for p in body["points"]] == [False, False, True] and body["exceeding"] == 1
    assert not body["unit_suspect"]
    _write(client, [{"coefficient": "Cn_beta", "mach": 0.3, "alpha_deg": x, "value": 0.002 * (1 + x)} for x in alphas])
    _write(client, [{"coefficient": "Cn_beta", "mach": 0.3, "alpha_deg": x, "value": 0.002 * (1 + x) * 57.3,
                     "source": "seed001-saccon-dnw-nwb"} for x in alphas])
    sus = client.get("/api/v1/compare", params=[("configuration", "saccon"), ("coefficient", "Cn_beta"), ("mach", 0.3),
                                                ("source", "seed001-saccon-fluent"), ("source", "seed001-saccon-dnw-nwb")])
    assert sus.json()["unit_suspect"] and sus.json()["ratio_median"] == pytest.approx(57.3)
    assert_envelope(client.get("/api/v1/compare", params={"configuration": "saccon", "coefficient": "Cm_q", "mach": 0.3}), 422)


def test_convert_axes_units_combined(client: TestClient) -> None:
    r = client.post("/api/v1/convert/axes", json={"alpha_deg": 20, "from": "stability", "to": "body",
                                                  "derivatives": {"Cl_beta": -0.1, "Cn_beta": 0.08}})
    c, s = math.cos(20 * D), math.sin(20 * D)
    out = r.json()["derivatives"]
    assert out["Cl_beta"] == pytest.approx(-0.1 * c - 0.08 * s) and out["Cn_beta"] == pytest.approx(-0.1 * s + 0.08 * c)
    u = client.post("/api/v1/convert/units", json={"from": "per_rad", "to": "per_deg", "derivatives": {"Cm_q": -12.0, "CL": 0.5}})
    assert u.json()["derivatives"] == {"Cm_q": pytest.approx(-12.0 * D), "CL": 0.5}
    comb = client.post("/api/v1/convert/combined", json={"alpha_deg": 30, "derivatives": {
        "Cn_r": -0.3, "Cn_betadot": 0.1, "Cm_q+Cm_alphadot": -20.0, "Cm_q": -14.0}}).json()["derivatives"]
    assert comb["Cn_r-Cn_betadot*cos(alpha)"] == pytest.approx(-0.3 - 0.1 * math.cos(30 * D))
    assert comb["Cm_alphadot"] == pytest.approx(-6.0)
    assert_envelope(client.post("/api/v1/convert/axes", json={"alpha_deg": 5, "from": "body", "to": "stability",
                                                              "derivatives": {"Cm_q+Cm_alphadot": 1.0}}), 422)


def test_convert_mrp_matches_the_textbook_relation(client: TestClient) -> None:
    d = {"CL_alpha": 4.5, "CL_q": 5.0, "Cm_alpha": -0.6, "Cm_q": -12.0, "CY_beta": -0.6, "CY_r": 0.3, "Cn_beta": 0.1,
         "Cn_r": -0.15, "Cl_beta": -0.08, "Cl_r": 0.1, "CY_p": -0.05, "Cl_p": -0.45, "Cn_p": -0.03}
    coefs = {"CL": 0.4, "CD": 0.04}
    dx, b, c = 0.3, 10.0, 1.5
    r = client.post("/api/v1/convert/mrp", json={"dx": dx, "dz": 0.0, "b": b, "c": c, "derivatives": d, "coefficients": coefs})
    assert r.status_code == 200, r.text
    out = r.json()["derivatives"]
    xc, xb = dx / c, dx / b
    CZa, CZq = -d["CL_alpha"] - coefs["CD"], -d["CL_q"]  # stability axes: C_Z = −C_L, ∂C_Z/∂α = −C_Lα − C_D
    assert out["Cm_alpha"] == pytest.approx(d["Cm_alpha"] + xc * CZa)
    assert out["Cm_q"] == pytest.approx(d["Cm_q"] + 2 * xc * d["Cm_alpha"] + xc * CZq + 2 * xc**2 * CZa)
    # textbook C_Lq + 2(Δx/c̄)C_Lα, plus the C_D0 term it usually drops (lift is referred to the new point's velocity)
    assert out["CL_q"] == pytest.approx(d["CL_q"] + 2 * xc * (d["CL_alpha"] + coefs["CD"]))
    assert out["Cn_beta"] == pytest.approx(d["Cn_beta"] - xb * d["CY_beta"])
    assert out["Cn_r"] == pytest.approx(d["Cn_r"] - 2 * xb * d["Cn_beta"] - xb * d["CY_r"] + 2 * xb**2 * d["CY_beta"])
    back = client.post("/api/v1/convert/mrp", json={"dx": -dx, "dz": 0.0, "b": b, "c": c, "derivatives": out,
                                                    "coefficients": coefs}).json()["derivatives"]
    for k, v in d.items():
        assert back[k] == pytest.approx(v, abs=1e-12), k


def test_quality_flags_a_broken_symmetry_and_per_degree_data(seeded: Any, client: TestClient) -> None:
    rows = []
    for a in (0.0, 10.0, 20.0):
        for b in (-5.0, 5.0):
            rows.append({"coefficient": "Cm_q", "mach": 0.3, "alpha_deg": a, "beta_deg": b, "value": -10.0 - 0.01 * a})  # even
            rows.append({"coefficient": "Cl_q", "mach": 0.3, "alpha_deg": a, "beta_deg": b, "value": 0.02 * b})  # odd
            broken = 0.3 if (a == 10.0 and b > 0) else -0.3
            rows.append({"coefficient": "Cn_r", "mach": 0.3, "alpha_deg": a, "beta_deg": b, "value": broken})  # sign flip
    _write(client, rows)
    _write(client, [{"coefficient": "Cm_q", "mach": 0.3, "alpha_deg": a, "beta_deg": 5.0, "value": (-10.0 - 0.01 * a) / 57.3,
                     "source": "seed001-saccon-dnw-nwb"} for a in (0.0, 10.0, 20.0)])
    r = client.get("/api/v1/quality", params={"configuration": "saccon"})
    assert r.status_code == 200, r.text
    body = r.json()
    sym = {(f["source"], f["coefficient"]): f for f in body["symmetry"]}
    assert not sym[("seed001-saccon-fluent", "Cm_q")]["flagged"] and sym[("seed001-saccon-fluent", "Cm_q")]["parity"] == "even"
    assert not sym[("seed001-saccon-fluent", "Cl_q")]["flagged"] and sym[("seed001-saccon-fluent", "Cl_q")]["parity"] == "odd"
    bad = sym[("seed001-saccon-fluent", "Cn_r")]
    assert bad["flagged"] and bad["worst_alpha_deg"] == 10.0 and bad["max_violation"] == pytest.approx(0.6)
    flagged = [s for s in body["unit_suspects"] if s["flagged"]]
    assert [(s["coefficient"], s["median_ratio"]) for s in flagged] == [("Cm_q", pytest.approx(1 / 57.3))]


def test_index_lists_what_is_stored(seeded: Any, client: TestClient) -> None:
    r = client.get("/api/v1/index", params={"configuration": "btt-missile"})
    assert r.status_code == 200, r.text
    body = r.json()
    names = {c["name"]: c["count"] for c in body["coefficients"]}
    assert names["Cm_q"] == 18 and body["machs"] == [0.8, 1.1, 3.5] and body["betas"] == [0.0]
    assert body["offsets"] == [[None, None, None]]
    assert {s["slug"] for s in body["sources"]} == {"seed003-btt-datcom", "illustrative-btt-static"}
    only = client.get("/api/v1/index", params={"configuration": "btt-missile", "coefficient": "CL_alpha"}).json()
    assert only["machs"] == [0.8] and [c["name"] for c in only["coefficients"]] == ["CL_alpha"]
    assert_envelope(client.get("/api/v1/index", params={"configuration": "nope"}), 404)
