"""Exports of a configuration and source whose names could break XML: `--`, `<`, `&`, `]]>`, quotes, a control
character. Each export is read by two real XML parsers (defusedxml, lxml) and the DAVE-ML one by the product's
importer, on both engines."""

from __future__ import annotations

import math

import pytest
from defusedxml import ElementTree as DET
from fastapi.testclient import TestClient
from hypothesis import given
from hypothesis import strategies as st
from lxml import etree
from sqlalchemy import Engine

from app.formats import daveml, xmltext
from tests.helpers.api import values_of

CFG_NAME = 'Model A -- rev 2 <b>x</b> & "q" \'s\' ]]> <!-- end -->-'
SRC_NAME = "Tunnel -- <a href=\"https://example.invalid/x\">&amp;</a> ]]>\x07 --"
SRC = {"slug": "hostile-src", "kind": "measured", "name": SRC_NAME, "facility": "T-- <&>", "method": "]]> --",
       "citation": "A & B -- \"1999\""}
CFG = {"slug": "hostile", "name": CFG_NAME, "vehicle_kind": "aircraft", "s_ref": 17.1, "b_ref": 10.2, "c_ref": 1.7,
       "description": "-- <x> &"}
VALUES = {("Cm_q", a, b): -12.0 - a / 10 + b for a in (0.0, 4.0, 8.0) for b in (0.0, 2.0)} | {
    ("CL", a, 0.0): 0.1 + 0.08 * a for a in (0.0, 4.0, 8.0)}


def _store(client: TestClient) -> None:
    assert client.post("/api/v1/configurations", json=CFG).status_code == 201
    assert client.post("/api/v1/sources", json=SRC).status_code == 201
    csv = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n" + "".join(
        f"hostile,hostile-src,{c},0.2,{a},{b},{v}\n" for (c, a, b), v in VALUES.items())
    r = client.post("/api/v1/ingest", files={"file": ("t.csv", csv.encode())})
    assert r.status_code == 201, r.text


def _export(client: TestClient, fmt: str) -> bytes:
    r = client.get(f"/api/v1/export/{fmt}", params={"configuration": "hostile", "source": "hostile-src"})
    assert r.status_code == 200, r.text
    return r.content


def _comments(data: bytes) -> list[str]:
    root = etree.fromstring(data, etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False))
    return [str(c.text) for c in root.itersiblings(preceding=True) if isinstance(c, etree._Comment)] + \
        [str(c.text) for c in root.iter(etree.Comment)]


def test_jsbsim_export_of_hostile_names_parses_and_keeps_them(client: TestClient, engine: Engine) -> None:
    _store(client)
    data = _export(client, "jsbsim")
    root = DET.fromstring(data)  # raises on anything not well-formed
    lx = etree.fromstring(data, etree.XMLParser(resolve_entities=False, no_network=True))
    assert root.tag == lx.tag == "aerodynamics"
    title = lx.get("name")
    assert CFG_NAME in title and SRC_NAME.replace("\x07", "\ufffd") in title  # literal, control char replaced
    assert root.get("name") == title
    comments = _comments(data)
    assert comments and any("β ≠ 0" in c for c in comments)  # the note on the β ≠ 0 values left out
    assert not any("rev 2" in c or "Tunnel" in c for c in comments)  # no user text inside a comment
    tables = {fn.get("name"): fn for fn in lx.iter("function")}
    pairs = [ln.split() for ln in tables["aero/coefficient/Cm_q"].find(".//tableData").text.strip().splitlines()]
    got = {round(math.degrees(float(a)), 6): float(v) for a, v in pairs}
    assert got == {a: pytest.approx(VALUES[("Cm_q", a, 0.0)], rel=1e-7) for a in (0.0, 4.0, 8.0)}


def test_daveml_export_of_hostile_names_parses_and_imports_back(client: TestClient, engine: Engine) -> None:
    _store(client)
    data = _export(client, "daveml")
    DET.fromstring(data, forbid_dtd=False)
    lx = etree.fromstring(data, etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False))
    ns = {"d": daveml.NS}
    header = lx.find("d:fileHeader", ns)
    assert header is not None and CFG_NAME in header.get("name", "") and SRC_NAME[:8] in header.get("name", "")
    prov = lx.find(".//d:provenance/d:description", ns)
    assert prov is not None and "A & B -- \"1999\"" in (prov.text or "") and "]]> --" in (prov.text or "")
    assert not any("rev 2" in c or "Tunnel" in c for c in _comments(data))
    model = daveml.parse(data)  # the product's own reader
    assert {f.name for f in model.functions} == {"Cm_q", "CL"}
    r = client.post("/api/v1/import/daveml", files={"file": ("back.dml", data)},
                    data={"configuration": "hostile", "source": "hostile-back"})
    assert r.status_code == 201, r.text
    assert values_of(engine, "hostile-back") == pytest.approx({(c, 0.2, a, b): v for (c, a, b), v in VALUES.items()})


@given(st.text())
def test_any_text_is_well_formed_as_element_attribute_and_comment(s: str) -> None:
    """XML 1.0 §2.2, §2.4, §2.5: whatever a user typed, the escaped forms parse, and element text and attributes
    read back as typed (characters XML cannot carry read back as U+FFFD)."""
    doc = f"<r a={xmltext.attr(s)}><!--{xmltext.comment(s)}-->{xmltext.text(s)}</r>".encode()
    root = DET.fromstring(doc)
    want = "".join(ch if xmltext.allowed(ch) == ch else "\ufffd" for ch in s)
    assert root.text == (want or None) and root.get("a") == want
    assert "--" not in xmltext.comment(s) and not xmltext.comment(s).endswith("-")
