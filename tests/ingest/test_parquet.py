"""Parquet in and out. In, through the same door as CSV: known by its magic bytes, long or wide shape, the same validation (a
bad cell is refused naming its row, column and value; nothing is written), the same values stored as from CSV."""

from __future__ import annotations

import io
import math
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine, text

from tests.helpers.api import assert_envelope, count_values
from tests.helpers.cli import run_cli

LONG = {"configuration": ["saccon"] * 4, "source": ["seed001-saccon-fluent"] * 4,
        "coefficient": ["Cm_q", "Cm_q", "Cl_p", "Cl_p"], "mach": [0.55, 0.55, 0.55, 0.55],
        "alpha_deg": [0.0, 7.5, 0.0, 7.5], "beta_deg": [0.0] * 4, "value": [-1.1 / 3, 0.1 + 0.2, -0.25, 1e-7],
        "uncertainty": [0.01, None, None, 0.002]}


def _parquet(columns: dict[str, list[object]], row_group_size: int | None = None) -> bytes:
    buf = io.BytesIO()
    pq.write_table(pa.table(columns), buf, row_group_size=row_group_size)
    return buf.getvalue()


def _stored(engine: Engine, coefficient: str) -> list[tuple[float, float, float | None]]:
    with engine.connect() as c:
        return [tuple(r) for r in c.execute(text(  # type: ignore[misc]
            "SELECT alpha_deg, value, uncertainty FROM derivative_value WHERE coefficient = :c AND mach = 0.55 "
            "ORDER BY alpha_deg"), {"c": coefficient})]


def test_a_long_parquet_file_stores_exactly_its_numbers(seeded: Engine, client: TestClient) -> None:
    r = client.post("/api/v1/ingest", files={"file": ("cfd.parquet", _parquet(LONG, row_group_size=3))})
    assert r.status_code == 201, r.text
    assert r.json()["shape"] == "long" and r.json()["inserted"] == 4
    assert _stored(seeded, "Cm_q") == [(0.0, -1.1 / 3, 0.01), (7.5, 0.1 + 0.2, None)]  # bit for bit, not via %g
    assert _stored(seeded, "Cl_p") == [(0.0, -0.25, None), (7.5, 1e-7, 0.002)]
    with seeded.connect() as c:
        assert c.execute(text("SELECT kind FROM ingest_batch ORDER BY id DESC LIMIT 1")).scalar_one() == "parquet"
    again = client.post("/api/v1/ingest", files={"file": ("cfd.parquet", _parquet(LONG, row_group_size=3))})
    assert again.status_code == 200 and again.json()["status"] == "already_ingested"


def test_a_wide_parquet_file_with_the_configuration_given(seeded: Engine, client: TestClient) -> None:
    wide = {"mach": [0.55, 0.55], "alpha_deg": [0.0, 7.5], "beta_deg": [0.0, 0.0], "Cm_q": [-1.5, None],
            "Cn_beta": [0.1, 0.12]}
    r = client.post("/api/v1/ingest", files={"file": ("wide.parquet", _parquet(wide))},
                    data={"configuration": "saccon", "source": "seed001-saccon-fluent"})
    assert r.status_code == 201, r.text
    assert r.json()["shape"] == "wide" and r.json()["inserted"] == 3  # the empty Cm_q cell is no value
    assert _stored(seeded, "Cm_q") == [(0.0, -1.5, None)]


def test_a_bad_cell_is_refused_by_row_column_and_value(seeded: Engine, client: TestClient) -> None:
    before = count_values(seeded)
    bad = {**LONG, "mach": [0.55, 0.55, -1.0, 0.55]}
    body = assert_envelope(client.post("/api/v1/ingest", files={"file": ("bad.parquet", _parquet(bad))}), 422)
    errors = body["details"]
    assert [(e["line"], e["column"], e["value"]) for e in errors] == [(3, "mach", -1.0)]
    nan = {**LONG, "value": [math.nan, 1.0, 1.0, 1.0]}
    body = assert_envelope(client.post("/api/v1/ingest", files={"file": ("nan.parquet", _parquet(nan))}), 422)
    assert [(e["line"], e["column"]) for e in body["details"]] == [(1, "value")]
    broken = assert_envelope(client.post("/api/v1/ingest", files={"file": ("x.parquet", b"PAR1" + b"\0" * 64)}), 422)
    assert "not a readable Parquet file" in broken["message"]
    assert count_values(seeded) == before  # nothing written by any of them


def test_parquet_and_csv_of_the_same_rows_store_the_same_values(seeded: Engine, tmp_path: Path) -> None:
    path = tmp_path / "cfd.parquet"
    path.write_bytes(_parquet(LONG))
    ran = run_cli(seeded, "ingest", str(path))
    assert ran.returncode == 0, ran.stderr
    from_parquet = _stored(seeded, "Cm_q") + _stored(seeded, "Cl_p")
    csv = tmp_path / "cfd.csv"
    cols = list(LONG)
    csv.write_text(",".join(cols) + "\n" + "".join(",".join("" if LONG[c][i] is None else repr(LONG[c][i]) if isinstance(
        LONG[c][i], float) else str(LONG[c][i]) for c in cols) + "\n" for i in range(4)))
    assert run_cli(seeded, "ingest", str(csv), "--on-conflict", "replace").returncode == 0
    assert _stored(seeded, "Cm_q") + _stored(seeded, "Cl_p") == from_parquet


def test_curves_and_value_listings_come_out_as_parquet_with_the_json_numbers(seeded: Engine, client: TestClient) -> None:
    q = {"configuration": "btt-missile", "coefficient": ["Cm_q", "Cn_r"], "mach": 0.8}
    js = client.get("/api/v1/curves", params=q).json()
    r = client.get("/api/v1/curves", params={**q, "format": "parquet"})
    assert r.status_code == 200 and r.headers["content-type"] == "application/vnd.apache.parquet"
    t = pq.read_table(io.BytesIO(r.content))
    want = [(s["coefficient"], s["source"], p["alpha_deg"], p["value"], p["uncertainty"], p["batch"])
            for s in js["series"] for p in s["points"]]
    got = list(zip(*(t.column(c).to_pylist() for c in ("coefficient", "source", "alpha_deg", "value", "uncertainty",
                                                        "batch")), strict=True))
    assert got == want and t.schema.field("value").type == pa.float64() and len(want) > 10
    page = client.get("/api/v1/derivatives", params={"configuration": "btt-missile", "limit": 50}).json()
    r = client.get("/api/v1/derivatives", params={"configuration": "btt-missile", "limit": 50, "format": "parquet"})
    assert r.status_code == 200
    t = pq.read_table(io.BytesIO(r.content))
    assert t.to_pylist() == page["items"] and t.schema.metadata[b"total"] == str(page["total"]).encode()


def test_a_row_group_too_large_is_refused_before_it_is_read(seeded: Engine, monkeypatch: pytest.MonkeyPatch) -> None:
    """A Parquet file is small on the wire and large in memory: the footer's uncompressed row-group sizes are
    checked against STABDB_PARQUET_MAX_ROW_GROUP_MB before anything is decoded (here in this process; a server's
    ingest processes read the same setting)."""
    from app.config import get_settings
    from app.errors import Invalid
    from app.ingest.options import IngestOptions
    from app.ingest.service import ingest_file

    n = 200_000  # distinct α and values: several MB of row group uncompressed
    big = {**{k: [v[0]] * n for k, v in LONG.items()}, "alpha_deg": [i * 1e-4 for i in range(n)],
           "value": [math.sin(i) for i in range(n)], "uncertainty": [abs(math.cos(i)) for i in range(n)]}
    data = _parquet(big)
    before = count_values(seeded)
    monkeypatch.setenv("STABDB_PARQUET_MAX_ROW_GROUP_MB", "1")
    get_settings.cache_clear()
    try:
        with pytest.raises(Invalid, match="STABDB_PARQUET_MAX_ROW_GROUP_MB"):
            ingest_file(io.BytesIO(data), "big.parquet", IngestOptions())
    finally:
        monkeypatch.undo()
        get_settings.cache_clear()
    assert count_values(seeded) == before
