from __future__ import annotations

import math

from fastapi.testclient import TestClient
from sqlalchemy import Engine

from tests.helpers.api import assert_envelope, count_values

GOOD = {"configuration": "saccon", "source": "seed001-saccon-fluent", "coefficient": "Cm_q", "mach": 0.147,
        "alpha_deg": 5.0, "beta_deg": 0.0, "value": -1.5}


def test_list_filters_paging_total(client: TestClient, seeded: Engine) -> None:
    r = client.get("/api/v1/derivatives", params={"configuration": "btt-missile", "coefficient": "Cm_q",
                                                  "mach": 0.8, "limit": 4})
    page = r.json()
    assert r.status_code == 200 and page["total"] == 6 and len(page["items"]) == 4
    # AEDC missile sensitivity Table 1a/1b: Cm_q at M 0.8 sorted by alpha
    rest = client.get("/api/v1/derivatives", params={"configuration": "btt-missile", "coefficient": "Cm_q",
                                                     "mach": 0.8, "limit": 4, "offset": 4}).json()["items"]
    alphas = [i["alpha_deg"] for i in page["items"] + rest]
    assert alphas == sorted(alphas) == [1.5, 4.4, 5.8, 9.8, 15.1, 24.7]
    one = client.get("/api/v1/derivatives", params={"configuration": "btt-missile", "coefficient": "Cm_q",
                                                    "alpha_deg": 24.7}).json()["items"][0]
    assert one["value"] == -330.5 and one["source"] == "seed003-btt-datcom" and one["axes"] == "stability"
    sac = client.get("/api/v1/derivatives", params={"coefficient": "Cm_q+Cm_alphadot", "k": 0.0903}).json()
    assert sorted(i["value"] for i in sac["items"]) == [-1.2, -1.13]
    assert client.get("/api/v1/derivatives", params={"single_vehicle": "false"}).json()["total"] == 0


def test_write_and_read_back(client: TestClient, seeded: Engine) -> None:
    r = client.post("/api/v1/derivatives", json={"values": [GOOD, {**GOOD, "alpha_deg": 10.0, "units": "per_deg",
                                                                   "value": -0.02}]})
    assert r.status_code == 201, r.text
    batch = r.json()["batch"]
    items = client.get("/api/v1/derivatives", params={"batch": batch}).json()["items"]
    assert items[0]["value"] == -1.5
    assert math.isclose(items[1]["value"], -0.02 * 180 / math.pi)


def test_every_bad_write_is_a_4xx_naming_field_and_value(client: TestClient, seeded: Engine) -> None:
    before = count_values(seeded)
    cases = [
        ({"coefficient": "Cm_qq"}, 422, "coefficient", "Cm_qq"),
        ({"alpha_deg": 181.0}, 422, "alpha_deg", 181.0),
        ({"alpha_deg": -190.0}, 422, "alpha_deg", -190.0),
        ({"configuration": "no-such-config"}, 422, "configuration", "no-such-config"),
        ({"source": "no-such-source"}, 422, "source", "no-such-source"),
    ]
    for change, status, field, value in cases:
        # a good row first: nothing may be partially written
        err = assert_envelope(client.post("/api/v1/derivatives", json={"values": [GOOD, {**GOOD, **change}]}), status)
        d = err["details"][0]
        assert field in (d.get("field") or d.get("column") or ""), (change, err)
        assert d["value"] == value, (change, err)
    for raw in (b"NaN", b"Infinity", b"-Infinity"):
        body = b'{"values": [{"configuration": "saccon", "source": "seed001-saccon-fluent", "coefficient": "Cm_q",' \
               b' "mach": 0.147, "alpha_deg": 5, "beta_deg": 0, "value": ' + raw + b"}]}"
        err = assert_envelope(client.post("/api/v1/derivatives", content=body,
                                          headers={"content-type": "application/json"}), 422)
        assert err["details"][0]["field"] == "values.0.value", err
    dup = assert_envelope(client.post("/api/v1/derivatives", json={"values": [GOOD, {**GOOD, "value": -2.0}]}), 422)
    assert dup["details"][0]["line"] == 2 and "duplicate" in dup["details"][0]["message"]
    assert count_values(seeded) == before


def test_coefficients_registry(client: TestClient) -> None:
    names = {c["name"]: c for c in client.get("/api/v1/coefficients").json()}
    assert names["Cm_p"]["family"] == "cross_coupling" and names["Cm_p"]["coupling"] == "cross_coupling"
    comb = client.get("/api/v1/coefficients/Cn_r-Cn_betadot*cos(alpha)").json()
    assert comb["measured_by"] == "yaw/yaw" and comb["parts"][1] == {"name": "Cn_betadot", "sign": -1, "factor": "cos"}
    fam = client.get("/api/v1/coefficients", params={"family": "cross"}).json()
    assert {c["name"] for c in fam} == {"Cl_r", "Cn_p"}
    err = assert_envelope(client.get("/api/v1/coefficients/cm_q"), 404)
    assert "Cm_q" in err["message"]
