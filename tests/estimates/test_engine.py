"""Digital DATCOM as an estimate's engine (``--engine digital-datcom | both``, the route's ``engine`` form field), on
both engines: the program's print file stored as its own estimated source through the one ingest path, beside our
estimate; refused naming STABDB_DATCOM/--datcom without the program; a program that hangs is stopped at the time
limit (504). The runs of the real program need /work/shared/digital-datcom/datcom (skipped without it); their
reference is a print file of the same deck that run-datcom wrote, kept as test data (tests/estimates/data/README.md).
The estimate route's form fields are read strictly (booleans true/false, unknown fields refused)."""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from tests.helpers.api import assert_envelope, count_values
from tests.helpers.cli import run_cli
from tests.helpers.decks import FIN, ex3
from tests.helpers.settings import settings_from

DATCOM = Path("/work/shared/digital-datcom/datcom")
NEEDS_DATCOM = pytest.mark.skipif(not DATCOM.is_file(), reason=f"no Digital DATCOM executable at {DATCOM} (the "
                                  "engine's runs of the real program are checked only where it is)")
DATA = Path(__file__).parent / "data"
DECK = (DATA / "ex3-wbt.inp").read_text()


def _post(client: TestClient, deck: str, **form: str) -> object:
    return client.post("/api/v1/estimate/datcom", files={"file": ("ex3-wbt.inp", deck.encode())}, data=form)


def test_the_kept_deck_is_the_test_deck() -> None:
    assert ex3(extra=FIN) == DECK


def test_without_the_program_the_engine_is_refused_naming_the_setting(client: TestClient, engine: Engine,
                                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("STABDB_DATCOM", raising=False)
    with settings_from(monkeypatch):
        for which in ("digital-datcom", "both"):
            err = assert_envelope(_post(client, DECK, engine=which), 422)
            assert "STABDB_DATCOM" in err["message"] and err["details"][0]["field"] == "engine"
    ran = run_cli(engine, "estimate", str(DATA / "ex3-wbt.inp"), "--engine", "digital-datcom")
    assert ran.returncode == 2 and "STABDB_DATCOM" in ran.stderr and "--datcom" in ran.stderr
    assert count_values(engine) == 0


def test_an_executable_that_is_not_there_is_refused(client: TestClient, engine: Engine, tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    gone = tmp_path / "no-datcom"
    with settings_from(monkeypatch, STABDB_DATCOM=str(gone)):
        err = assert_envelope(_post(client, DECK, engine="digital-datcom"), 422)
    assert "not an executable file" in err["message"] and "no-datcom" in err["message"]
    assert str(tmp_path) not in err["message"]  # the server's paths are not told to a client
    ran = run_cli(engine, "estimate", str(DATA / "ex3-wbt.inp"), "--engine", "both", "--datcom", str(gone))
    assert ran.returncode == 2 and "not an executable file" in ran.stdout + ran.stderr
    # the API never takes the program from the client: a form field naming one is an unknown field
    err = assert_envelope(_post(client, DECK, engine="digital-datcom", datcom=str(DATCOM)), 422)
    assert err["details"][0]["field"] == "datcom"
    assert count_values(engine) == 0


def test_a_program_that_hangs_is_stopped_at_the_time_limit(client: TestClient, engine: Engine, tmp_path: Path,
                                                           monkeypatch: pytest.MonkeyPatch) -> None:
    """A stand-in that never answers (it and a child of its own sleep): 504 after the limit, the program and its
    child killed, the scratch directory removed, nothing stored."""
    pids = tmp_path / "pids"
    hang = tmp_path / "hang"
    hang.write_text(f"#!/bin/sh\nsleep 60 &\necho $$ $! > {pids}\nwait\n")
    hang.chmod(0o755)
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    with settings_from(monkeypatch, STABDB_DATCOM=str(hang), STABDB_DATCOM_TIMEOUT_S="0.5"):
        t0 = time.perf_counter()
        err = assert_envelope(_post(client, DECK, engine="digital-datcom"), 504)
        took = time.perf_counter() - t0
    assert err["code"] == "timeout" and "0.5 s" in err["message"] and "STABDB_DATCOM_TIMEOUT_S" in err["message"]
    assert 0.5 <= took < 10
    for pid in map(int, pids.read_text().split()):
        assert _gone(pid), pid
    assert list(scratch.iterdir()) == []
    assert count_values(engine) == 0
    ran = run_cli(engine, "estimate", str(DATA / "ex3-wbt.inp"), "--engine", "digital-datcom", "--datcom", str(hang),
                  "--json", STABDB_DATCOM_TIMEOUT_S="0.5")
    assert ran.returncode == 1 and "did not finish within 0.5 s" in json.loads(ran.stdout)["message"]


def _gone(pid: int) -> bool:
    """No such process, or one killed whose parent has not reaped it yet (a zombie: an orphan waits for init)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    stat = Path(f"/proc/{pid}/stat")
    return stat.is_file() and stat.read_text().rsplit(")", 1)[1].split()[0] in ("Z", "X")


def test_the_form_is_read_strictly(client: TestClient, engine: Engine) -> None:
    err = assert_envelope(_post(client, DECK, dry_run="yes"), 422)
    assert "dry_run" in json.dumps(err["details"])
    err = assert_envelope(_post(client, DECK, engine="fortran"), 422)
    assert "engine" in json.dumps(err["details"])
    err = assert_envelope(_post(client, DECK, dry_rn="true"), 422)
    assert err["details"][0]["field"] == "dry_rn" and "dry_run" in err["message"]  # named, with the nearest name
    ok = _post(client, DECK, dry_run="true", case="", source="")
    assert ok.status_code == 200 and ok.json()["status"] == "dry_run"  # type: ignore[attr-defined]
    err = assert_envelope(client.post("/api/v1/estimate/datcom", json={
        "configuration": "x", "conditions": {"mach": [0.2], "alpha_deg": [0.0]}, "engine": "digital-datcom"}), 422)
    assert "multipart" in err["message"]


@NEEDS_DATCOM
def test_both_engines_store_two_estimated_sources_of_one_configuration(client: TestClient, engine: Engine,
                                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    """The program's source holds what its print file says: the same values as the import of the print file
    run-datcom wrote for this deck (kept as test data); ours beside it; the compare route gives their
    differences."""
    ref = client.post("/api/v1/import/datcom", files={"file": ("ex3-wbt.out", (DATA / "ex3-wbt.out").read_bytes())},
                      data={"configuration": "ref-run", "source": "ref-run"})
    with settings_from(monkeypatch, STABDB_DATCOM=str(DATCOM)):
        r = _post(client, DECK, engine="both")
    # the reference import made its configuration first: the engine's run files under a new one of its own name
    assert ref.status_code == 201, ref.text
    assert r.status_code == 201, r.text  # type: ignore[attr-defined]
    body = r.json()  # type: ignore[attr-defined]
    cfg = body["configuration"]
    ours, theirs = body["sources"]
    assert (ours, theirs) == ("estimate-example-3-wing-body-tail", "digital-datcom-example-3-wing-body-tail")
    assert body["estimate"]["values"]["CL_alpha"]  # our tables are answered as before
    source = client.get(f"/api/v1/sources/{theirs}").json()
    assert source["kind"] == "estimated" and "REV. JAN 96" in source["method"] and "datcom" in source["method"]
    assert "deck sha256" in source["method"] and "ran on the deck" in source["notes"]
    for coef in ("CL", "Cm", "CL_alpha", "Cn_beta"):
        got = client.get("/api/v1/curves", params={"configuration": cfg, "coefficient": coef, "mach": 0.6,
                                                   "source": theirs}).json()["series"]
        want = client.get("/api/v1/curves", params={"configuration": "ref-run", "coefficient": coef, "mach": 0.6,
                                                    "source": "ref-run"}).json()["series"]
        assert len(got) == len(want) == 1, coef
        assert [(p["alpha_deg"], p["value"]) for p in got[0]["points"]] == [
            (p["alpha_deg"], p["value"]) for p in want[0]["points"]], coef
    cmp = client.get("/api/v1/compare", params={"configuration": cfg, "coefficient": "CL_alpha", "mach": 0.6,
                                                "source": [theirs, ours]})
    assert cmp.status_code == 200, cmp.text
    points = cmp.json()["points"]
    assert [p["x"] for p in points] == [-2.0, 0.0, 2.0, 4.0]  # the α both hold (ours stops at the linear range)
    with settings_from(monkeypatch, STABDB_DATCOM=str(DATCOM)):  # the program's values again: every one is stored
        again = _post(client, DECK, engine="digital-datcom", source=theirs, on_conflict="skip")
    assert again.status_code == 201 and again.json()["skipped"] > 0  # type: ignore[attr-defined]


@NEEDS_DATCOM
def test_the_cli_runs_the_program_on_a_print_files_deck(engine: Engine) -> None:
    """A print file in: its input echo is the deck the program runs on; a dry run stores nothing."""
    ran = run_cli(engine, "estimate", str(DATA / "ex3-wbt.out"), "--engine", "digital-datcom", "--datcom",
                  str(DATCOM), "--dry-run", "--json")
    assert ran.returncode == 0, ran.stdout + ran.stderr
    report = json.loads(ran.stdout)
    assert report["status"] == "dry_run" and report["sources"] == ["digital-datcom-example-3-wing-body-tail"]
    assert report["estimate"] is None and report["rows_total"] > 0
    assert count_values(engine) == 0
