"""The Python client against a real server process on each engine: its frames and arrays hold the API's numbers,
its writes go through the server's validation, its errors carry the server's envelope; and the example notebook
(docs/notebook.py) runs top to bottom."""

from __future__ import annotations

import math
import os
import runpy
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pandas as pd
import pytest

from app.client import Client, Modes, StabDBError
from app.config import REPO_ROOT
from tests.helpers.server import Server, serve_param
from tests.helpers.suspects import DATCOM_ALPHAS, MEASURED, PER_DEGREE_CN_BETA

STORED = {"configuration": "btt-missile", "condition": {"mach": 0.8, "altitude": 3048},
          "motion": {"alpha_deg": 1.5, "load_factor": 1}}


@pytest.fixture(scope="module", params=["sqlite", "postgres"])
def server(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Server]:
    with serve_param(request, tmp_path_factory, "client") as s:
        yield s


@pytest.fixture
def db(server: Server) -> Iterator[Client]:
    with Client(server.base, key=server.key) as c:
        yield c


def test_curves_and_tables_hold_the_apis_numbers(server: Server, db: Client) -> None:
    df = db.curves("btt-missile", "Cm_q", mach=0.8)
    js = httpx.get(f"{server.base}/api/v1/curves", params={"configuration": "btt-missile", "coefficient": "Cm_q",
                                                           "mach": 0.8}).json()
    assert {"alpha_deg", "value", "uncertainty", "source", "kind", "batch"} <= set(df.columns)
    want = [(s["source"], p["alpha_deg"], p["value"]) for s in js["series"] for p in s["points"]]
    assert list(zip(df["source"], df["alpha_deg"], df["value"], strict=True)) == want and len(want) > 3
    arr = db.table("btt-missile", "Cm_q", "seed003-btt-datcom")
    listing = db.derivatives(configuration="btt-missile", coefficient="Cm_q", source="seed003-btt-datcom")
    assert set(arr.dims) <= {"mach", "alpha_deg", "beta_deg"} and "mach" in arr.dims and "alpha_deg" in arr.dims
    assert int(np.count_nonzero(~np.isnan(arr.values))) == len(listing) == arr.attrs["stored_values"]
    for row in listing.itertuples():
        at = {d: getattr(row, d) for d in arr.dims}
        assert float(arr.sel(at).item()) == row.value
    assert arr.attrs["source_kind"] == "estimated" and arr.name == "Cm_q"


def test_modes_loci_clouds_and_responses(db: Client) -> None:
    m = db.modes({"stored": STORED})
    assert isinstance(m, Modes) and set(m.table["mode"]) == {x["name"] for x in m.raw["modes"]}
    assert "<table" in m._repr_html_() and "short_period" in m._repr_html_()
    loc = db.root_locus({"stored": STORED, "derivative": "Cm_q", "steps": 41})
    assert set(loc["derivative"]) == {"Cm_q"} and loc.groupby("branch").size().eq(41).all()
    assert "loci" in loc.attrs and loc.attrs["loci"][0]["derivative"] == "Cm_q"
    cloud = db.uncertainty({"stored": STORED, "samples": 200, "uncertainties": {"Cm_q": 30.0}, "cloud_points": 20})
    assert cloud.groupby("mode").size().eq(20).all() and np.isfinite(cloud["re"]).all()
    resp = db.response({"stored": STORED, "input": {"control": "de", "width": 0.2}, "duration": 1.0, "dt": 0.01})
    assert resp.index.name == "t" and len(resp) == 101 and resp["q"].abs().max() > 0
    assert math.isclose(resp["de"].iloc[0], math.radians(1.0))


def test_ingest_a_dataframe_and_roll_it_back_and_errors_carry_the_envelope(db: Client) -> None:
    frame = pd.DataFrame({"configuration": "btt-missile", "source": "seed003-btt-datcom", "coefficient": "Cm_de",
                          "mach": 0.8, "alpha_deg": [30.0, 32.0], "beta_deg": 0.0, "value": [-3.25, -3.5]})
    report = db.ingest(frame)
    assert report["status"] == "committed" and report["inserted"] == 2
    got = db.derivatives(configuration="btt-missile", coefficient="Cm_de", alpha_min=30.0)
    assert sorted(got["value"]) == [-3.5, -3.25]
    assert db.rollback(report["batch"])["status"] == "rolled_back"
    assert db.derivatives(configuration="btt-missile", coefficient="Cm_de", alpha_min=30.0).empty
    bad = frame.assign(mach=[0.8, -1.0])
    with pytest.raises(StabDBError) as err:
        db.ingest(bad)
    assert err.value.status == 422 and [(d["line"], d["column"]) for d in err.value.details] == [(2, "mach")]
    with pytest.raises(StabDBError) as err:
        db.curves("no-such-configuration", "Cm_q", mach=0.8)
    assert err.value.status == 404 and err.value.code == "not_found"


def test_suspects_are_listed_and_reviewed(db: Client) -> None:
    db.create_source(MEASURED)
    report = db.write_values([{"configuration": "navion", "source": MEASURED["slug"], "coefficient": "Cn_beta",
                               "mach": 0.158, "alpha_deg": a, "beta_deg": 0.0, "value": PER_DEGREE_CN_BETA}
                              for a in DATCOM_ALPHAS])
    [flag] = report["suspects"]
    listed = db.suspects("navion", reviewed=False)
    assert list(listed["id"]) == [flag["id"]] and list(listed["coefficient"]) == ["Cn_beta"]
    assert db.review_suspect(flag["id"])["reviewed_at"] is not None
    assert db.suspects("navion", reviewed=False).empty
    assert db.rollback(report["batch"])["status"] == "rolled_back"


def test_the_example_notebook_runs_top_to_bottom(server: Server, tmp_path: Path) -> None:
    os.environ["STABDB_URL"], os.environ["STABDB_KEY"] = server.base, server.key
    try:
        ns: dict[str, Any] = runpy.run_path(str(REPO_ROOT / "docs" / "notebook.py"), run_name="__main__")
    finally:
        os.environ.pop("STABDB_URL")
        os.environ.pop("STABDB_KEY")
    assert isinstance(ns["modes"], Modes) and not ns["curve"].empty


def test_keys_and_conversions(server: Server) -> None:
    with Client(server.base, key=server.admin) as admin:
        made = admin.create_key("reader", "notebook")
        assert made["key"].startswith("sdb_") and made["role"] == "reader"
        assert "notebook" in set(admin.keys()["name"])
        assert admin.revoke_key(made["id"])["revoked_at"] is not None
        out = admin.convert("units", {"derivatives": {"Cm_q": -5.0}, "from": "per_rad", "to": "per_deg"})
        assert math.isclose(out["derivatives"]["Cm_q"], -5.0 * math.pi / 180)
    with Client(server.base, key=server.key) as writer, pytest.raises(StabDBError) as err:
        writer.keys()
    assert err.value.status == 403


def test_the_client_knows_the_servers_condition_fields_in_its_order() -> None:
    """The client cannot import the server, so its copy of the condition fields is pinned here."""
    from app.client import client
    from app.derivatives.models import CONDITION_FIELDS

    assert client.CONDITION_FIELDS == CONDITION_FIELDS
    assert set(client.UNITS) == set(CONDITION_FIELDS)
