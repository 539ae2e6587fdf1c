"""An estimate from what users have: a Digital DATCOM output (for006.dat) stands for the deck DATCOM echoed in it.
Checked against the real input deck of the same aircraft (tests/aerodynamics/data/real/SenecaII.dcm, the deck of
tests/formats/data/real/datcom/SenecaII.out). Both engines, the API and the CLI."""

from __future__ import annotations

import json

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from app.config import REPO_ROOT
from app.configurations.deck import parse_deck
from app.formats.datcom_echo import deck_from_output, is_output
from tests.helpers.api import count_values
from tests.helpers.cli import run_cli

OUTPUTS = REPO_ROOT / "tests/formats/data/real/datcom"
SENECA_OUT = OUTPUTS / "SenecaII.out"
SENECA_DECK = REPO_ROOT / "tests/aerodynamics/data/real/SenecaII.dcm"


def test_the_rebuilt_deck_is_the_real_input_deck() -> None:
    (want,) = parse_deck(SENECA_DECK.read_text()).cases
    (got,) = parse_deck(deck_from_output(SENECA_OUT.read_text()) or "").cases
    assert got.namelists == want.namelists and got.dim == want.dim
    assert [(c.surface, c.series, c.designation) for c in got.naca] == [
        (c.surface, c.series, c.designation) for c in want.naca]


@pytest.mark.parametrize("name", sorted(p.name for p in OUTPUTS.glob("*.out")))
def test_every_public_output_gives_back_a_deck_with_its_cases(name: str) -> None:
    """The number of cases is the number of input echoes the file prints; DATCOM's notes on the cards are not
    cards (Navion.out, ASW-20.out and B-737.out print them)."""
    text = (OUTPUTS / name).read_text(errors="replace")
    assert is_output(text)
    deck = parse_deck(deck_from_output(text) or "")
    echoes = text.count("LIST OF ALL INPUT CARDS FOR THIS CASE")
    empty = text.count("LIST OF ALL INPUT CARDS FOR THIS CASE.\n0\n1 END OF JOB")  # the last echo, before the end
    assert len(deck.cases) == echoes - empty >= 1
    assert not is_output(SENECA_DECK.read_text())


def test_the_api_estimates_an_output_as_its_deck(client: TestClient, engine: Engine) -> None:
    deck = client.post("/api/v1/estimate/datcom", files={"file": ("SenecaII.dcm", SENECA_DECK.read_bytes())},
                       data={"dry_run": "true"})
    out = client.post("/api/v1/estimate/datcom", files={"file": ("SenecaII.out", SENECA_OUT.read_bytes())},
                      data={"dry_run": "true"})
    assert deck.status_code == out.status_code, out.text
    if deck.json()["status"] == "rejected":  # the methods refuse the aircraft: the same refusal for both files
        assert out.json()["errors"] == deck.json()["errors"]
    else:
        assert out.json()["estimate"]["values"] == deck.json()["estimate"]["values"]
        assert any("rebuilt from the Digital DATCOM output's input echo" in n for n in out.json()["estimate"]["notes"])
    assert count_values(engine) == 0


def test_an_output_without_its_echo_says_to_import_it(engine: Engine, tmp_path: object) -> None:
    from pathlib import Path

    text = SENECA_OUT.read_text().replace("INPUT DATA CARDS", "(echo removed)")
    path = Path(str(tmp_path)) / "no-echo.out"
    path.write_text(text)
    ran = run_cli(engine, "estimate", str(path), "--dry-run", "--json")
    assert ran.returncode == 1
    report = json.loads(ran.stdout)
    assert "stabdb import datcom FILE" in json.dumps(report) and "unknown card" not in json.dumps(report)


def test_the_cli_estimates_an_output(engine: Engine) -> None:
    ran = run_cli(engine, "estimate", str(SENECA_OUT), "--dry-run", "--json")
    report = json.loads(ran.stdout)
    assert "unknown card" not in json.dumps(report)
    assert (ran.returncode, report["status"]) in ((0, "dry_run"), (1, "rejected"))
