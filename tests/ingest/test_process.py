"""Uploads are ingested in a separate process (app.ingest.process): the same report and the same errors as in
the web worker, on both engines; with STABDB_INGEST_PROCESSES=0 in the worker itself."""

from __future__ import annotations

import hashlib
import os
import time
from collections.abc import AsyncIterator
from pathlib import Path

import anyio
import pytest
from sqlalchemy import Engine

from app.config import get_settings
from app.errors import Invalid, TooLarge
from app.ingest import process
from app.ingest.options import IngestOptions
from tests.helpers.api import count_values
from tests.helpers.server import spool_files

HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"


def _csv(path: Path, n: int) -> Path:
    path.write_text(HEAD + "".join(f"saccon,seed001-saccon-fluent,Cm_de,0.5,{a},0,{a / 100}\n" for a in range(n)))
    return path


def test_an_upload_is_ingested_in_another_process(seeded: Engine, tmp_path: Path) -> None:
    before = count_values(seeded)
    report = process.ingest_path(_csv(tmp_path / "a.csv", 50), "a.csv", IngestOptions(), created_by="tests")
    assert report.status == "committed" and report.inserted == 50, report.message
    assert count_values(seeded) == before + 50
    assert process.POOL.running is not None
    pids = set(process.POOL.pids())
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
        assert process.POOL.wait_started(60)  # every process past its start, where it lowers its priority
        assert process.POOL.running is not None
        deadline = time.monotonic() + 60
        while not process.POOL.pids() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert process.POOL.pids()
    assert process.POOL.running is None


async def _pieces(data: bytes, piece: int = 4096) -> AsyncIterator[bytes]:
    for i in range(0, len(data), piece):
        await anyio.sleep(0)
        yield data[i:i + piece]


def _body(seeded: Engine, data: bytes, name: str, opts: IngestOptions | None = None) -> object:
    return anyio.run(process.ingest_body, _pieces(data), name, opts or IngestOptions(), "tests")


@pytest.mark.parametrize("processes", ["2", "0"])
def test_a_body_is_ingested_as_it_arrives_in_the_pool_or_here(seeded: Engine, tmp_path: Path, processes: str,
                                                              monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("STABDB_INGEST_PROCESSES", processes)
    monkeypatch.setenv("STABDB_SPOOL_DIR", str(tmp_path))
    get_settings.cache_clear()
    try:
        before = count_values(seeded)
        data = _csv(tmp_path / "d.csv", 150).read_bytes()
        report = _body(seeded, data, "d.csv")
        assert report.status == "committed" and report.inserted == 150, report.message  # type: ignore[attr-defined]
        assert report.sha256 == hashlib.sha256(data).hexdigest()  # type: ignore[attr-defined]
        assert count_values(seeded) == before + 150
        assert _body(seeded, data, "d.csv").status == "already_ingested"  # type: ignore[attr-defined]
        with pytest.raises(Invalid):  # an invalid option, before the body is read
            _body(seeded, data, "d.csv", IngestOptions(units="per_furlong"))
        assert spool_files(tmp_path) == ["d.csv"]  # the test's own file, nothing spooled
    finally:
        get_settings.cache_clear()


@pytest.mark.parametrize("processes", ["2", "0"])
def test_a_body_over_the_limit_is_413_and_rolled_back(seeded: Engine, tmp_path: Path, processes: str,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    """The ingest process has read and written part of the body when the limit is passed: all of it goes."""
    monkeypatch.setenv("STABDB_INGEST_PROCESSES", processes)
    monkeypatch.setenv("STABDB_SPOOL_DIR", str(tmp_path))
    monkeypatch.setenv("STABDB_MAX_UPLOAD_MB", "0.5")
    get_settings.cache_clear()
    try:
        before = count_values(seeded)
        data = (HEAD + "".join(f"saccon,seed001-saccon-fluent,Cm_de,{0.6 + a // 8000 / 100},{a % 100},"
                               f"{a // 100 % 80},0.1\n" for a in range(20_000))).encode()
        assert len(data) > 512 * 1024
        with pytest.raises(TooLarge):
            _body(seeded, data, "big.csv")
        assert count_values(seeded) == before
        assert spool_files(tmp_path) == []
    finally:
        get_settings.cache_clear()


def test_the_ingest_processes_run_at_a_lower_priority(seeded: Engine, tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    """STABDB_INGEST_NICE lowers the ingest processes' CPU priority; on PostgreSQL with
    STABDB_INGEST_NICE_BACKEND the server process running the COPY is reniced too."""
    from sqlalchemy import text

    monkeypatch.setenv("STABDB_INGEST_NICE", "7")
    monkeypatch.setenv("STABDB_INGEST_NICE_BACKEND", "true")
    process.shutdown()  # a new pool: its processes read the settings as they start
    try:
        report = process.ingest_path(_csv(tmp_path / "n.csv", 20), "n.csv", IngestOptions(), created_by="tests")
        assert report.status == "committed"
        assert process.POOL.running is not None
        mine = os.getpriority(os.PRIO_PROCESS, 0)
        deadline = time.monotonic() + 60  # a process still starting has not reached its nice(2) yet
        while (seen := {os.getpriority(os.PRIO_PROCESS, pid) for pid in process.POOL.pids()}) != {min(mine + 7, 19)} \
                and time.monotonic() < deadline:
            time.sleep(0.1)
        assert seen == {min(mine + 7, 19)}
        if seeded.dialect.name == "postgresql":
            with seeded.connect() as conn:
                pids = conn.execute(text("SELECT pid FROM pg_stat_activity WHERE datname = current_database() "
                                         "AND backend_type = 'client backend'")).scalars().all()
            assert 7 in {os.getpriority(os.PRIO_PROCESS, pid) for pid in pids}
    finally:
        process.shutdown()
