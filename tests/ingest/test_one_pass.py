"""One pass: a refused file's report lists every problem it has at once: ragged rows, bad
cells, duplicates within the file and conflicts with the store, each by line and column, up to the list's cap."""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from tests.helpers.api import assert_envelope, count_values
from tests.helpers.cli import run_cli

HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value,uncertainty\n"
PREFIX = "saccon,seed001-saccon-fluent,Cm_q"
STORED = f"{PREFIX},0.147,110,0,-3.0,0.05\n"  # ingested first: line 7 below conflicts with it
FIVE = HEAD + (
    f"{PREFIX},0.147,100,0,-1.0,0.05\n"  # 2: clean
    f"{PREFIX},0.147,101,0,-1.0\n"  # 3: ragged, 7 fields
    f"{PREFIX},0.147,102,0,abc,0.05\n"  # 4: not a number
    f"{PREFIX},-1,103,0,-1.0,0.05\n"  # 5: mach out of range
    f"{PREFIX},0.147,100,0,-1.1,0.05\n"  # 6: the point of line 2 again
    f"{PREFIX},0.147,110,0,-2.0,0.05\n"  # 7: conflicts with the stored value
)
EXPECTED = [(3, None), (4, "value"), (5, "mach"), (6, "coefficient"), (7, "value")]


def _where(errors: list[dict[str, Any]]) -> list[tuple[int | None, str | None]]:
    return [(e["line"], e["column"]) for e in errors]


def _store_one(client: TestClient) -> None:
    r = client.post("/api/v1/ingest", files={"file": ("stored.csv", (HEAD + STORED).encode())})
    assert r.status_code == 201, r.text


@pytest.mark.parametrize("dry_run", [True, False])
def test_the_api_lists_all_five_problems_of_one_csv(seeded: Engine, client: TestClient, dry_run: bool) -> None:
    _store_one(client)
    before = count_values(seeded)
    form = {"dry_run": "true"} if dry_run else {}
    err = assert_envelope(client.post("/api/v1/ingest", files={"file": ("five.csv", FIVE.encode())}, data=form), 422)
    assert _where(err["details"]) == EXPECTED
    assert err["report"]["error_count"] == 5
    messages = [e["message"] for e in err["details"]]
    assert "8" in messages[0] and "7 fields" in messages[0]
    assert messages[1] == "not a number" and "outside the allowed range" in messages[2]
    assert "same Cm_q index as line 2" in messages[3] and "conflicts with the stored" in messages[4]
    assert count_values(seeded) == before


@pytest.mark.parametrize("dry_run", [True, False])
def test_the_cli_lists_all_five_problems_of_one_csv(seeded: Engine, client: TestClient, tmp_path: Path,
                                                     dry_run: bool) -> None:
    _store_one(client)
    path = tmp_path / "five.csv"
    path.write_text(FIVE)
    res = run_cli(seeded, "ingest", str(path), "--json", *(["--dry-run"] if dry_run else []))
    assert res.returncode == 1, res.stderr
    report = json.loads(res.stdout)
    assert report["status"] == "rejected" and report["error_count"] == 5
    assert _where(report["errors"]) == EXPECTED


def test_a_clean_file_after_the_refused_one_is_written(seeded: Engine, client: TestClient) -> None:
    _store_one(client)
    assert_envelope(client.post("/api/v1/ingest", files={"file": ("five.csv", FIVE.encode())}), 422)
    fixed = HEAD + f"{PREFIX},0.147,100,0,-1.0,0.05\n{PREFIX},0.147,101,0,-1.0,0.05\n"
    r = client.post("/api/v1/ingest", files={"file": ("fixed.csv", fixed.encode())})
    assert r.status_code == 201 and r.json()["inserted"] == 2


def test_an_unknown_column_is_said_once_and_the_other_cells_still_checked(seeded: Engine, client: TestClient) -> None:
    body = HEAD.replace("\n", ",colour\n") + f"{PREFIX},0.147,120,0,zz,0.05,red\n{PREFIX},0.147,121,0,-1,0.05,\n" \
        f"{PREFIX},0.147,121,0,-1.5,0.05,blue\n"
    err = assert_envelope(client.post("/api/v1/ingest", files={"file": ("col.csv", body.encode())}), 422)
    assert _where(err["details"]) == [(1, "colour"), (2, "value"), (4, "coefficient")]
    assert "not checked" in err["details"][0]["message"]


def test_a_missing_required_column_says_the_rows_were_not_checked(seeded: Engine, client: TestClient) -> None:
    body = HEAD.replace("mach,", "") + "saccon,seed001-saccon-fluent,Cm_q,0,0,zz,0.05\n"
    err = assert_envelope(client.post("/api/v1/ingest", files={"file": ("nomach.csv", body.encode())}), 422)
    assert _where(err["details"]) == [(1, "mach")]
    assert "rows were not checked" in err["message"]


def _parquet(columns: dict[str, list[object]]) -> bytes:
    buf = io.BytesIO()
    pq.write_table(pa.table(columns), buf, row_group_size=2)  # the problems fall in different row groups
    return buf.getvalue()


@pytest.mark.parametrize("dry_run", [True, False])
def test_a_parquet_file_with_bad_cells_and_a_duplicate(seeded: Engine, client: TestClient, dry_run: bool) -> None:
    cols: dict[str, list[object]] = {
        "configuration": ["saccon"] * 5, "source": ["seed001-saccon-fluent"] * 5, "coefficient": ["Cm_q"] * 5,
        "mach": [0.3, 0.3, 0.3, 0.3, 0.3], "alpha_deg": [130.0, 131.0, 132.0, 130.0, 200.0],
        "beta_deg": [0.0] * 5, "value": [-1.0, float("inf"), -1.0, -1.2, -1.0]}
    before = count_values(seeded)
    form = {"dry_run": "true"} if dry_run else {}
    err = assert_envelope(client.post("/api/v1/ingest", files={"file": ("bad.parquet", _parquet(cols))},
                                      data=form), 422)
    assert _where(err["details"]) == [(2, "value"), (4, "coefficient"), (5, "alpha_deg")]
    assert "same Cm_q index as line 1" in err["details"][1]["message"]
    assert err["report"]["error_count"] == 3
    assert count_values(seeded) == before


@pytest.mark.parametrize("dry_run", [True, False])
def test_over_the_cap_the_first_thousand_are_listed_and_all_counted(seeded: Engine, client: TestClient,
                                                                    dry_run: bool) -> None:
    bad = "".join(f"{PREFIX},0.147,{a / 10},0,x{a},0.05\n" for a in range(1200))  # 1,200 bad cells
    dup = f"{PREFIX},0.2,1,0,-1,0.05\n" * 30  # one point 30 times: one error, "30 rows in all"
    form = {"dry_run": "true"} if dry_run else {}
    err = assert_envelope(client.post("/api/v1/ingest", files={"file": ("many.csv", (HEAD + bad + dup).encode())},
                                      data=form), 422)
    assert len(err["details"]) == 1000
    assert err["report"]["error_count"] == 1201
    assert err["details"][0] == {"line": 2, "column": "value", "value": "x0", "message": "not a number"}


def test_a_file_streamed_as_it_arrives_gets_the_same_report(seeded: Engine, client: TestClient) -> None:
    _store_one(client)  # the refused direct write re-reads the spool file on the staging table
    r = client.post("/api/v1/ingest/stream", params={"file_name": "five.csv"}, content=FIVE.encode(),
                    headers={"Content-Type": "text/csv"})
    err = assert_envelope(r, 422)
    assert _where(err["details"]) == EXPECTED and err["report"]["error_count"] == 5


def test_rows_with_too_many_or_quoted_fields_are_each_one_error(seeded: Engine, client: TestClient) -> None:
    body = HEAD + f"{PREFIX},0.147,140,0,-1,0.05,extra\n" f'{PREFIX},0.147,141,0,"-1,5"\n' \
        f'"saccon","seed001-saccon-fluent","Cm_q",0.147,142,0,-1,0.05\n' f"{PREFIX},0.147,143,0,-1,0.05,,\n"
    err = assert_envelope(client.post("/api/v1/ingest", files={"file": ("r.csv", body.encode())}), 422)
    assert _where(err["details"]) == [(2, None), (3, None), (5, None)]  # line 4's quotes keep it 8 fields
    assert [e["message"].split(",")[0] for e in err["details"]] == ["9 fields", "7 fields", "10 fields"]


def test_a_repeated_column_is_said_once_and_its_first_still_checked(seeded: Engine, client: TestClient) -> None:
    body = HEAD.replace("\n", ",mach\n") + f"{PREFIX},0.147,150,0,zz,0.05,oops\n{PREFIX},-2,151,0,-1,0.05,0.1\n"
    err = assert_envelope(client.post("/api/v1/ingest", files={"file": ("rep.csv", body.encode())}), 422)
    assert _where(err["details"]) == [(1, "mach"), (2, "value"), (3, "mach")]
    assert err["details"][0]["message"].startswith("column appears twice")
    assert err["details"][2]["value"] == -2.0  # the first mach column's cell, not the second's
