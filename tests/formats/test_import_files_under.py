"""An import that names no configuration: filed under the stored one with the file's reference geometry (the
seed's Seneca II from the same DATCOM output), else made new with a note saying which and how to file it elsewhere.
Both engines, the API and the CLI."""

from __future__ import annotations

import json
from typing import Any

from fastapi.testclient import TestClient

from app.config import REPO_ROOT
from tests.helpers.cli import run_cli

OUT = REPO_ROOT / "tests/formats/data/real/datcom"


def test_an_output_of_a_stored_aircraft_is_filed_under_it(seeded: Any, client: TestClient) -> None:
    r = client.post("/api/v1/import/datcom", files={"file": ("SenecaII.out", (OUT / "SenecaII.out").read_bytes())},
                    data={"dry_run": "true"})
    assert r.status_code == 200, r.text
    body = r.json()
    assert body["configurations"] == ["seneca-ii"]
    assert any("filed under the stored configuration 'seneca-ii'" in n for n in body["notes"])
    assert not any(c["slug"] == "total-aircraft" for c in client.get("/api/v1/configurations").json())


def test_a_new_aircraft_is_made_and_the_note_says_how_to_file_it_elsewhere(seeded: Any) -> None:
    ran = run_cli(seeded, "import", "datcom", str(OUT / "ASW-20.out"), "--json")
    assert ran.returncode == 0, ran.stderr
    report = json.loads(ran.stdout)
    [made] = report["configurations"]
    assert any(f"made the configuration {made!r}" in n and "--configuration SLUG" in n for n in report["notes"])
    again = run_cli(seeded, "import", "datcom", str(OUT / "ASW-20.out"), "--source", "asw-again", "--json")
    assert json.loads(again.stdout)["configurations"] == [made]  # its own name is stored now: reused as it is


def test_a_named_configuration_is_used_as_named(seeded: Any, client: TestClient) -> None:
    r = client.post("/api/v1/import/datcom", files={"file": ("SenecaII.out", (OUT / "SenecaII.out").read_bytes())},
                    data={"dry_run": "true", "configuration": "seneca-copy"})
    assert r.json()["configurations"] == ["seneca-copy"]
    assert not any("filed under" in n for n in r.json()["notes"])
