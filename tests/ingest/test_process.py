"""Uploads are ingested in a separate process (app.ingest.process): the same report and the same errors as in
the web worker, on both engines; with STABDB_INGEST_PROCESSES=0 in the worker itself."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest
from sqlalchemy import Engine

from app.config import get_settings
from app.errors import Invalid
from app.ingest import process
from app.ingest.options import IngestOptions
from tests.helpers.api import count_values

HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"


def _csv(path: Path, n: int) -> Path:
    path.write_text(HEAD + "".join(f"saccon,seed001-saccon-fluent,Cm_de,0.5,{a},0,{a / 100}\n" for a in range(n)))
    return path


def test_an_upload_is_ingested_in_another_process(seeded: Engine, tmp_path: Path) -> None:
    before = count_values(seeded)
    report = process.ingest_path(_csv(tmp_path / "a.csv", 50), "a.csv", IngestOptions(), created_by="tests")
    assert report.status == "committed" and report.inserted == 50, report.message
    assert count_values(seeded) == before + 50
    pool = process._pool
    assert pool is not None
    pids = set(pool._processes)  # type: ignore[attr-defined]
    assert pids and os.getpid() not in pids
    again = process.ingest_path(tmp_path / "a.csv", "a.csv", IngestOptions())
    assert again.status == "already_ingested" and again.batch == report.batch


def test_an_error_in_the_ingest_process_comes_back_as_itself(seeded: Engine, tmp_path: Path) -> None:
    with pytest.raises(Invalid) as err:
        process.ingest_path(_csv(tmp_path / "b.csv", 3), "b.csv", IngestOptions(units="per_furlong"))
    assert "units must be one of" in err.value.message
    assert err.value.details == [{"field": "units", "value": "per_furlong", "message": "one of per_rad, per_deg"}]


def test_zero_processes_ingests_in_the_caller(seeded: Engine, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("STABDB_INGEST_PROCESSES", "0")
    get_settings.cache_clear()
    try:
        with pytest.raises(Invalid):
            process.ingest_path(_csv(tmp_path / "c.csv", 3), "c.csv", IngestOptions(units="per_furlong"))
        report = process.ingest_path(tmp_path / "c.csv", "c.csv", IngestOptions())
        assert report.status == "committed" and report.inserted == 3
    finally:
        get_settings.cache_clear()


def test_the_web_app_starts_an_ingest_process_and_stops_it(engine: Engine) -> None:
    from fastapi.testclient import TestClient

    from app.main import app

    process.shutdown()
    with TestClient(app) as client:  # runs the app's startup and shutdown
        assert client.get("/healthz").status_code == 200
        pool = process._pool
        assert pool is not None
        deadline = time.monotonic() + 60
        while not pool._processes and time.monotonic() < deadline:  # type: ignore[attr-defined]
            time.sleep(0.05)
        assert pool._processes  # type: ignore[attr-defined]
    assert process._pool is None
