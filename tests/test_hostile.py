"""Hostile and bad input: numbers that would blow up a solve, archive and XML bombs, path tricks, huge fields.

Each must get a 4xx in the error envelope, before any solve or write, and never a 500.
"""

from __future__ import annotations

import io
import json
import zipfile
from typing import Any

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine

from app.config import get_settings
from tests.helpers.api import assert_envelope, count_values
from tests.helpers.models import navion_inline_nd


def _modes(client: TestClient, body: dict[str, Any] | str) -> Any:
    content = body if isinstance(body, str) else json.dumps(body)
    return client.post("/api/v1/analysis/modes", content=content, headers={"content-type": "application/json"})


@pytest.mark.parametrize("mutate", [
    lambda b: b["inline"]["mass"].update(mass=0.0),
    lambda b: b["inline"]["mass"].update(Ix=1.0, Iz=1.0, Ixz=2.0),  # Ix·Iz < Ixz²: not an inertia tensor
    lambda b: b["inline"]["condition"].update(V=0.0),
    lambda b: b["inline"]["reference"].update(S=0.0),
    lambda b: b["inline"]["mass"].update(mass=True),
])
def test_numbers_that_would_break_the_solve_are_422(client: TestClient, mutate: Any) -> None:
    body = navion_inline_nd()
    mutate(body)
    assert_envelope(_modes(client, body), 422)


def test_nan_literal_is_422(client: TestClient) -> None:
    text = json.dumps(navion_inline_nd()).replace('"Cm_q": ', '"Cm_q": NaN, "x_": ', 1)
    err = assert_envelope(_modes(client, text), 422)
    assert err["details"]


def _zip(members: dict[str, bytes]) -> bytes:
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for n, data in members.items():
            z.writestr(n, data)
    return buf.getvalue()


FORM = {"configuration": "saccon", "primary_axis": "pitch", "alpha0_deg": "0", "mach": "0.147", "velocity": "50"}


def test_zip_bomb_is_413(seeded: Engine, client: TestClient, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("STABDB_MAX_UNZIPPED_MB", "1")
    get_settings.cache_clear()
    try:
        bomb = _zip({"run.csv": b"time,theta,Cm\n" + b"0" * (40 * 1024 * 1024)})
        assert len(bomb) < 1024 * 1024  # small on the wire, 40 MB unpacked
        r = client.post("/api/v1/reduction/oscillation", data=FORM, files={"file": ("runs.zip", bomb)})
        assert_envelope(r, 413)
    finally:
        get_settings.cache_clear()


@pytest.mark.parametrize("name, data, what", [
    ("../../etc/evil.csv", b"time,theta,Cm\n0,0,0\n", "climb"),
    ("/abs.csv", b"time,theta,Cm\n0,0,0\n", "absolute"),
    ("latin1.csv", "time,theta,Cm\n0,0,0 \xe9\n".encode("latin-1"), "UTF-8"),
])
def test_zip_member_tricks_are_422(seeded: Engine, client: TestClient, name: str, data: bytes, what: str) -> None:
    r = client.post("/api/v1/reduction/oscillation", data=FORM, files={"file": ("runs.zip", _zip({name: data}))})
    err = assert_envelope(r, 422)
    assert what in err["message"] or what in json.dumps(err)


def test_huge_csv_field_is_rejected_not_a_crash(seeded: Engine, client: TestClient) -> None:
    before = count_values(seeded)
    big = ("configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"
           f"saccon,seed001-saccon-fluent,Cm_q,0.2,0,0,{'9' * 3_000_000}\n").encode()
    r = client.post("/api/v1/ingest", files={"file": ("big.csv", big)})
    assert 400 <= r.status_code < 500, r.text[:300]
    assert_envelope(r, r.status_code)
    assert count_values(seeded) == before


def test_deeply_nested_xml_is_a_clean_refusal(client: TestClient) -> None:
    deep = b"<DAVEfunc>" + b"<a>" * 50_000 + b"</a>" * 50_000 + b"</DAVEfunc>"
    r = client.post("/api/v1/import/daveml", files={"file": ("deep.dml", deep)}, data={"configuration": "x"})
    assert r.status_code == 422
    assert_envelope(r, 422)


def test_upload_file_name_is_only_a_label(seeded: Engine, client: TestClient) -> None:
    csv = b"configuration,source,coefficient,mach,alpha_deg,beta_deg,value\nsaccon,seed001-saccon-fluent,Cm_q,0.31,0,0,-1\n"
    r = client.post("/api/v1/ingest", files={"file": ("../../../../tmp/x.csv", csv)})
    assert r.status_code == 201 and r.json()["file_name"] == "../../../../tmp/x.csv"  # stored as text, never a path
