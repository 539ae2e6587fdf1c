"""POST /api/v1/reduction/oscillation on both engines: preview, store as one batch, zip of runs, refused runs."""

from __future__ import annotations

import io
import math
import zipfile
from typing import Any

import pytest
from fastapi.testclient import TestClient

from tests.helpers.api import assert_envelope
from tests.helpers.oscillation import PARTS, run_csv

URL = "/api/v1/reduction/oscillation"


def _form(**kw: Any) -> dict[str, str]:
    base = {"configuration": "saccon", "primary_axis": "yaw", "alpha0_deg": "20", "mach": "0.147", "reduced_frequency": "0.06"}
    base.update({k: str(v).lower() if isinstance(v, bool) else str(v) for k, v in kw.items()})
    return base


def test_preview_and_units(seeded: Any, client: TestClient) -> None:
    r = client.post(URL, files={"file": ("run.csv", run_csv("yaw", 20.0), "text/csv")}, data=_form())
    assert r.status_code == 200, r.text
    body = r.json()
    got = {d["name"]: d for d in body["derivatives"]}
    c = math.cos(math.radians(20))
    assert got["Cm_r-Cm_betadot*cos(alpha)"]["value"] == pytest.approx(PARTS["Cm_r"] - PARTS["Cm_betadot"] * c, rel=1e-6)
    assert got["-Cm_beta*cos(alpha)"]["kind"] == "in_phase"
    assert body["fit"]["cycles"] == 6 and body["fit"]["reduced_frequency"] == 0.06
    assert set(body["loops"]["Cn"]) == {"angle_deg", "value", "fit"}
    rad = client.post(URL, files={"file": ("run.csv", run_csv("yaw", 20.0, degrees=False), "text/csv")},
                      data=_form(angle_units="rad")).json()
    for d in rad["derivatives"]:
        assert d["value"] == pytest.approx(got[d["name"]]["value"], rel=1e-9)


def test_store_writes_one_batch_with_k_and_amplitude(seeded: Any, client: TestClient) -> None:
    r = client.post(URL, files={"file": ("run.csv", run_csv("pitch", 0.0), "text/csv")},
                    data=_form(primary_axis="pitch", alpha0_deg=0, store=True, source="seed001-saccon-fluent", reynolds=1.64e6))
    assert r.status_code == 200, r.text
    stored = r.json()["stored"]
    assert stored["status"] == "committed" and stored["inserted"] == 6
    rows = client.get("/api/v1/derivatives", params={"configuration": "saccon", "batch": stored["batch"]}).json()["items"]
    assert {row["coefficient"] for row in rows} >= {"Cm_q+Cm_alphadot", "Cl_q+Cl_alphadot"}
    assert all(row["k"] == pytest.approx(0.06) and row["amplitude_deg"] == pytest.approx(1.0) and row["reynolds"] == 1.64e6
               for row in rows)
    assert_envelope(client.post(URL, files={"file": ("run.csv", run_csv("pitch", 0.0), "text/csv")},
                                data=_form(primary_axis="pitch", alpha0_deg=0, store=True)), 422)  # no source


def test_zip_of_runs_gives_a_curve(seeded: Any, client: TestClient) -> None:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as z:
        for a in (0, 10, 20, 30):
            z.writestr(f"yaw_{a:02d}.csv", run_csv("yaw", float(a), extra=f"# alpha0_deg = {a}"))
    r = client.post(URL, files={"file": ("runs.zip", buf.getvalue(), "application/zip")},
                    data=_form(store=True, source="seed001-saccon-fluent"))
    assert r.status_code == 200, r.text
    runs = r.json()["runs"]
    assert [x["alpha0_deg"] for x in runs] == [0, 10, 20, 30]
    curve = client.get("/api/v1/curves", params={"configuration": "saccon", "coefficient": "Cn_r-Cn_betadot*cos(alpha)",
                                                 "mach": 0.147}).json()
    pts = curve["series"][0]["points"]
    assert [p["alpha_deg"] for p in pts] == [0, 10, 20, 30]
    for p in pts:
        assert p["value"] == pytest.approx(PARTS["Cn_r"] - PARTS["Cn_betadot"] * math.cos(math.radians(p["alpha_deg"])), rel=1e-6)


@pytest.mark.parametrize(
    ("body", "form", "needle"),
    [
        (lambda: run_csv("yaw", 20.0, drop=130), {}, "not a whole number"),
        (lambda: run_csv("yaw", 20.0).replace(b"psi", b"theta", 1), {}, "missing column 'psi'"),
        (lambda: run_csv("yaw", 20.0), {"frequency_hz": 4.0}, "wrong frequency"),
        (lambda: b"time,psi,Cn\n" + b"".join(f"{i / 100},1.0,0.1\n".encode() for i in range(300)), {}, "constant"),
        (lambda: run_csv("yaw", 20.0).replace(b",Cl\n", b",Cq\n", 1), {}, "unknown column"),
        (lambda: run_csv("yaw", 20.0), {"reduced_frequency": ""}, "velocity"),
    ],
)
def test_refused_runs_get_a_clear_4xx(seeded: Any, client: TestClient, body: Any, form: dict[str, Any], needle: str) -> None:
    data = _form(**form)
    if form.get("reduced_frequency") == "":
        data.pop("reduced_frequency")
    r = client.post(URL, files={"file": ("run.csv", body(), "text/csv")}, data=data)
    err = assert_envelope(r, 422)
    assert needle in err["message"], err["message"]
