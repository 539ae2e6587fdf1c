"""The repository's docs/ served at /guide/ for the dashboard's header link: a document by name, never a path."""

from __future__ import annotations

from fastapi.testclient import TestClient

from app.main import app
from tests.helpers.api import assert_envelope


def test_a_document_is_served_as_text_and_nothing_else_is() -> None:
    client = TestClient(app, raise_server_exceptions=False)
    r = client.get("/guide/tutorial.md")
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/plain")
    assert r.text.startswith("# Tutorial: from a fresh clone to a design review")
    assert client.get("/guide/conventions.md").status_code == 200
    for name in ("missing.md", "..%2FREADME.md", "notebook.py", "%2Fetc%2Fpasswd"):
        assert_envelope(client.get(f"/guide/{name}"), 404)
    assert client.get("/guide/../README.md").status_code == 404
