"""MATLAB files read back with scipy.io: every stored value at its grid point, NaN where nothing is stored."""

from __future__ import annotations

import io
import itertools
import math
from typing import Any

import numpy as np
import scipy.io
from fastapi.testclient import TestClient
from sqlalchemy import Engine, select
from sqlalchemy.orm import Session

from app.configurations.schemas import ConfigurationIn
from app.configurations.service import add_configuration
from app.derivatives.models import IN_SERIES, DerivativeValue, ValueSeries
from app.ingest.options import IngestOptions
from app.ingest.service import ingest_rows
from app.sources.models import Source
from app.sources.schemas import SourceIn
from app.sources.service import add_source
from tests.helpers.api import assert_envelope


def _load(content: bytes) -> dict[str, Any]:
    return scipy.io.loadmat(io.BytesIO(content), squeeze_me=True, struct_as_record=False, chars_as_strings=True)


def _stored(engine: Engine, configuration: str, source: str) -> list[Any]:
    from app.configurations.models import Configuration

    with Session(engine) as db:
        return list(db.execute(select(DerivativeValue).join(ValueSeries, IN_SERIES).join(
            Configuration, Configuration.id == ValueSeries.configuration_id).join(Source, Source.id == ValueSeries.source_id)
            .where(Configuration.slug == configuration, Source.slug == source)).scalars())


def test_every_stored_value_is_at_its_grid_point(seeded: Engine, client: TestClient) -> None:
    r = client.get("/api/v1/export/mat", params={"configuration": "btt-missile", "source": "seed003-btt-datcom"})
    assert r.status_code == 200 and r.headers["content-type"] == "application/x-matlab-data"
    assert 'filename="btt-missile-seed003-btt-datcom.mat"' in r.headers["content-disposition"]
    mat = _load(r.content)
    rows = _stored(seeded, "btt-missile", "seed003-btt-datcom")
    assert mat["stabdb"].configuration == "btt-missile" and mat["stabdb"].source_kind == "estimated"
    by: dict[str, list[Any]] = {}
    for row in rows:
        by.setdefault(row.coefficient, []).append(row)
    assert sorted(np.atleast_1d(mat["stabdb"].coefficients).tolist()) == sorted(by)
    for name, rs in by.items():
        t = mat[name]
        dims = [str(d) for d in np.atleast_1d(t.dims)]
        values = np.atleast_1d(t.values) if len(dims) <= 1 else t.values
        assert int(t.stored) == len(rs) and int(np.count_nonzero(~np.isnan(values))) == len(rs), name
        for d in dims:  # breakpoints ascending
            bp = np.atleast_1d(getattr(t, d))
            assert np.all(np.diff(bp) > 0), (name, d)
        for row in rs:
            at = tuple(int(np.flatnonzero(np.atleast_1d(getattr(t, d)) == getattr(row, d))[0]) for d in dims)
            assert values[at] == row.value, (name, at)


def test_single_vehicle_and_formation_values_are_two_tables(engine: Engine, client: TestClient) -> None:
    with engine.begin() as conn:
        add_configuration(conn, ConfigurationIn(slug="pair", name="pair", vehicle_kind="flying_wing", s_ref=0.77,
                                                b_ref=1.53, c_ref=0.48))
        add_source(conn, SourceIn(slug="cfd", kind="cfd", name="CFD"))
    rows = [{"configuration": "pair", "source": "cfd", "coefficient": "Cm_q", "mach": m, "alpha_deg": a,
             "beta_deg": 0.0, "value": -1.0 - m - a / 100, "uncertainty": None if a else 0.05}
            for m, a in itertools.product((0.15, 0.3), (0.0, 5.0, 10.0)) if (m, a) != (0.3, 10.0)]
    rows += [{"configuration": "pair", "source": "cfd", "coefficient": "Cm_q", "mach": 0.15, "alpha_deg": a,
              "beta_deg": 0.0, "offset_x": x, "offset_y": 1.0, "offset_z": 0.0, "value": -1.2 + x / 10 + a / 50}
             for x, a in itertools.product((-1.0, 0.0, 2.0), (0.0, 5.0))]
    assert ingest_rows(rows, "pair.json", IngestOptions()).status == "committed"
    mat = _load(client.get("/api/v1/export/mat", params={"configuration": "pair", "source": "cfd"}).content)
    single, formation = mat["Cm_q"], mat["Cm_q_formation"]
    assert [str(d) for d in single.dims] == ["mach", "alpha_deg"] and single.values.shape == (2, 3)
    assert math.isnan(single.values[1, 2])  # (0.3, 10) was never stored: NaN, not a number
    assert single.values[1, 1] == -1.0 - 0.3 - 0.05 and single.uncertainty[0, 0] == 0.05
    assert math.isnan(single.uncertainty[0, 1])  # none stated
    assert [str(d) for d in formation.dims] == ["alpha_deg", "offset_x"] and formation.values.shape == (2, 3)
    assert formation.values[1, 2] == -1.2 + 0.2 + 0.1
    assert formation.fixed.mach == 0.15 and formation.fixed.offset_y == 1.0 and formation.fixed.offset_z == 0.0


def test_a_curve_as_a_mat_file_holds_the_json_answer(seeded: Engine, client: TestClient) -> None:
    q = {"configuration": "btt-missile", "coefficient": ["Cm_q", "Cn_r"], "mach": 0.8}
    js = client.get("/api/v1/curves", params=q).json()
    r = client.get("/api/v1/curves", params={**q, "format": "mat"})
    assert r.status_code == 200 and r.headers["content-type"] == "application/x-matlab-data"
    mat = _load(r.content)
    cells = np.atleast_1d(mat["series"])
    assert len(cells) == len(js["series"]) > 0
    for cell, s in zip(cells, js["series"], strict=True):
        assert cell.coefficient == s["coefficient"] and cell.source == s["source"] and cell.x_name == "alpha_deg"
        assert np.atleast_1d(cell.x).tolist() == [p["alpha_deg"] for p in s["points"]]
        assert np.atleast_1d(cell.value).tolist() == [p["value"] for p in s["points"]]
        unc = np.atleast_1d(cell.uncertainty)
        assert [None if math.isnan(u) else u for u in unc.tolist()] == [p["uncertainty"] for p in s["points"]]
    assert_envelope(client.get("/api/v1/export/mat", params={"configuration": "btt-missile", "source": "nope"}), 404)
