"""GET /api/v1/values/interpolate on both engines: hand-computed values, precedence, out-of-range errors."""

from __future__ import annotations

from typing import Any

import pytest
from fastapi.testclient import TestClient

from tests.helpers.api import assert_envelope

URL = "/api/v1/values/interpolate"


def _write(client: TestClient, source: str, rows: list[tuple[float, float, float, float]], coef: str = "Cn_beta") -> None:
    values = [{"configuration": "saccon", "source": source, "coefficient": coef, "mach": m, "alpha_deg": a,
               "beta_deg": b, "value": v, "uncertainty": 0.01} for m, a, b, v in rows]
    r = client.post("/api/v1/derivatives", json={"values": values})
    assert r.status_code == 201, r.text


def _grid(f: Any) -> list[tuple[float, float, float, float]]:
    return [(m, a, b, f(m, a, b)) for m in (0.2, 0.6) for a in (0.0, 10.0, 20.0) for b in (0.0, 5.0)]


def test_interpolation_against_hand_computed_values(seeded: Any, client: TestClient) -> None:
    _write(client, "seed001-saccon-fluent", _grid(lambda m, a, b: 0.1 + m + 0.01 * a - 0.002 * b))
    r = client.get(URL, params={"configuration": "saccon", "coefficient": "Cn_beta", "mach": 0.5, "alpha_deg": 13.3,
                                "beta_deg": 2.0})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["value"] == pytest.approx(0.1 + 0.5 + 0.133 - 0.004)
    assert body["source"] == "seed001-saccon-fluent" and body["kind"] == "cfd"
    assert len(body["points_used"]) == 8
    assert sum(p["weight"] for p in body["points_used"]) == pytest.approx(1.0)
    # an exactly stored point uses that point alone
    one = client.get(URL, params={"configuration": "saccon", "coefficient": "Cn_beta", "mach": 0.6, "alpha_deg": 10,
                                  "beta_deg": 5}).json()
    assert [p["value"] for p in one["points_used"]] == [pytest.approx(0.1 + 0.6 + 0.1 - 0.01)]


def test_source_precedence_and_out_of_range(seeded: Any, client: TestClient) -> None:
    _write(client, "seed001-saccon-fluent", _grid(lambda m, a, b: 1.0))
    _write(client, "seed001-saccon-dnw-nwb", [(0.2, 0.0, 0.0, 2.0), (0.2, 10.0, 0.0, 2.0)])
    q = {"configuration": "saccon", "coefficient": "Cn_beta", "mach": 0.2, "alpha_deg": 5.0, "beta_deg": 0.0}
    assert client.get(URL, params=q).json()["source"] == "seed001-saccon-dnw-nwb"  # measured first by default
    r = client.get(URL, params={**q, "alpha_deg": 15.0}).json()  # outside the tunnel data: CFD covers it
    assert r["source"] == "seed001-saccon-fluent" and any("alpha_deg" in s for s in r["skipped_sources"])
    r = client.get(URL, params={**q, "sources": "seed001-saccon-fluent,seed001-saccon-dnw-nwb"}).json()
    assert r["source"] == "seed001-saccon-fluent"
    err = assert_envelope(client.get(URL, params={**q, "alpha_deg": 30.0}), 422)
    assert "alpha_deg" in err["message"]
    msgs = " ".join(d["message"] for d in err["details"])  # every source says what it covers
    assert "seed001-saccon-dnw-nwb: alpha_deg = 30.0 is outside the stored data (0.0 to 10.0)" in msgs
    assert "seed001-saccon-fluent: alpha_deg = 30.0 is outside the stored data (0.0 to 20.0)" in msgs
    err = assert_envelope(client.get(URL, params={**q, "mach": 0.9}), 422)
    assert "mach" in err["message"] and "0.6" in err["message"]
    near = client.get(URL, params={**q, "mach": 0.9, "extrapolate": "nearest"}).json()
    assert near["value"] == 2.0 and near["extrapolated"] == ["mach"]  # clamped, still the first source
    assert_envelope(client.get(URL, params={**q, "coefficient": "Cn_bta"}), 422)
    assert_envelope(client.get(URL, params={**q, "configuration": "nope"}), 404)
    assert_envelope(client.get(URL, params={**q, "coefficient": "Cl_p"}), 404)
    assert_envelope(client.get(URL, params={**q, "offset_x": 3.0}), 422)
