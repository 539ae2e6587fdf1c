"""Access control on both engines: keys, roles, open-local development mode, keyed reads, the CLI."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine, text

from app.auth.service import create_key
from app.config import get_settings
from app.db import session_factory
from tests.helpers.api import assert_envelope
from tests.helpers.cli import run_cli

CFG = {"slug": "k-test", "name": "k", "vehicle_kind": "aircraft", "s_ref": 1.0, "b_ref": 1.0, "c_ref": 1.0}
CSV = b"configuration,source,coefficient,mach,alpha_deg,beta_deg,value\nk-test,k-src,Cm_q,0.2,0,0,-3\n"


def _key(role: str, name: str = "") -> str:
    with session_factory()() as db:
        return create_key(db, role, name)[1]


def _app_client(key: str | None = None, host: str = "testclient") -> TestClient:
    from app.main import create_app

    headers = {"Authorization": f"Bearer {key}"} if key else None
    return TestClient(create_app(), raise_server_exceptions=False, headers=headers, client=(host, 50000))


@pytest.fixture
def settings_env(monkeypatch: pytest.MonkeyPatch) -> Iterator[pytest.MonkeyPatch]:
    yield monkeypatch
    get_settings.cache_clear()


def test_writes_need_a_writer_key_and_batches_record_it(anonymous: TestClient, engine: Engine) -> None:
    err = assert_envelope(anonymous.post("/api/v1/configurations", json=CFG), 401)
    assert "writer key" in err["message"] and err["details"][0]["field"] == "Authorization"
    reader = _app_client(_key("reader"))
    assert_envelope(reader.post("/api/v1/configurations", json=CFG), 403)
    assert reader.get("/api/v1/configurations").status_code == 200  # reads are open by default
    writer = _app_client(_key("writer", "tunnel team"))
    assert writer.post("/api/v1/configurations", json=CFG).status_code == 201
    assert writer.post("/api/v1/sources", json={"slug": "k-src", "kind": "measured", "name": "s"}).status_code == 201
    r = writer.post("/api/v1/ingest", files={"file": ("k.csv", CSV)})
    assert r.status_code == 201
    batch = writer.get(f"/api/v1/ingest/{r.json()['batch']}").json()
    assert "tunnel team" in batch["created_by"] and batch["created_by"].startswith("key ")
    for method, url in [("POST", "/api/v1/ingest"), ("DELETE", f"/api/v1/ingest/{r.json()['batch']}"),
                        ("POST", "/api/v1/import/datcom"), ("POST", "/api/v1/derivatives"),
                        ("PATCH", "/api/v1/sources/k-src"), ("PATCH", "/api/v1/configurations/k-test"),
                        ("PUT", "/api/v1/configurations/k-test/mass-cases/m")]:
        assert_envelope(anonymous.request(method, url, json={}), 401)
    # reduction: computing is open, storing is a write
    body = {"configuration": "k-test", "primary_axis": "pitch", "alpha0_deg": "0", "mach": "0.2", "velocity": "50",
            "store": "true", "source": "k-src"}
    csvr = "time,theta,Cm\n" + "".join(f"{i / 100},{0.01 * (i % 7)},{0.001 * (i % 5)}\n" for i in range(100))
    assert_envelope(anonymous.post("/api/v1/reduction/oscillation", data=body, files={"file": ("r.csv", csvr.encode())}), 401)


def test_revoked_and_bad_keys_are_401(engine: Engine) -> None:
    key = _key("admin")
    admin = _app_client(key)
    created = admin.post("/api/v1/keys", json={"role": "writer", "name": "ci"})
    assert created.status_code == 201
    new = created.json()
    assert new["key"].startswith("sdb_") and new["prefix"] == new["key"][:12]
    listed = admin.get("/api/v1/keys").json()
    assert all("key" not in k and "key_hash" not in k for k in listed) and len(listed) == 2
    w = _app_client(new["key"])
    assert w.post("/api/v1/configurations", json=CFG).status_code == 201
    assert_envelope(w.get("/api/v1/keys"), 403)  # key management needs admin
    assert admin.delete(f"/api/v1/keys/{new['id']}").json()["revoked_at"]
    assert_envelope(w.post("/api/v1/configurations", json={**CFG, "slug": "k2"}), 401)
    assert_envelope(_app_client("sdb_not-a-key").post("/api/v1/configurations", json=CFG), 401)
    bad_scheme = TestClient(w.app, raise_server_exceptions=False, headers={"Authorization": "Basic abc"})
    assert_envelope(bad_scheme.post("/api/v1/configurations", json=CFG), 401)
    with engine.connect() as c:  # only hashes are stored
        hashes = c.execute(text("SELECT key_hash FROM api_key")).scalars().all()
    assert new["key"] not in hashes and all(len(h) == 64 for h in hashes)


def test_open_local_allows_keyless_writes_from_loopback_only(engine: Engine, settings_env: pytest.MonkeyPatch) -> None:
    settings_env.setenv("STABDB_WRITE_AUTH", "open-local")
    get_settings.cache_clear()
    local = _app_client(host="127.0.0.1")
    assert local.post("/api/v1/configurations", json=CFG).status_code == 201
    assert _app_client(host="::1").post("/api/v1/configurations", json={**CFG, "slug": "k6"}).status_code == 201
    remote = _app_client(host="192.168.1.20")
    assert_envelope(remote.post("/api/v1/configurations", json={**CFG, "slug": "k3"}), 401)


def test_keyed_reads(engine: Engine, settings_env: pytest.MonkeyPatch) -> None:
    settings_env.setenv("STABDB_READ_AUTH", "required")
    get_settings.cache_clear()
    anon = _app_client()
    assert_envelope(anon.get("/api/v1/configurations"), 401)
    assert_envelope(anon.post("/api/v1/analysis/modes", json={}), 401)
    assert anon.get("/healthz").status_code == 200
    assert _app_client(_key("reader")).get("/api/v1/configurations").status_code == 200


_cli = run_cli  # the stabdb command, in process


def test_cli_keys_create_prints_the_key_last_and_it_works(engine: Engine) -> None:
    r = _cli(engine, "keys", "create", "--role", "writer", "--name", "rig")
    assert r.returncode == 0, r.stderr
    key = r.stdout.strip().splitlines()[-1]
    assert key.startswith("sdb_") and " " not in key
    assert _app_client(key).post("/api/v1/configurations", json=CFG).status_code == 201
    assert _cli(engine, "keys", "create", "--role", "root").returncode == 2
    lst = _cli(engine, "keys", "list")
    assert "rig" in lst.stdout and key not in lst.stdout
    assert _cli(engine, "keys", "revoke", "999").returncode == 1


def test_serve_refuses_open_writes_on_a_public_address(engine: Engine) -> None:
    r = _cli(engine, "serve", "--host", "0.0.0.0", "--port", "1", STABDB_WRITE_AUTH="open-local")
    assert r.returncode == 2 and "refusing" in r.stderr


def test_the_first_admin_key_is_made_once_and_a_given_key_must_be_one_of_ours(engine: Engine) -> None:
    from app.auth.service import bootstrap_admin, principal_for, revoke_key
    from app.errors import Conflict, Invalid

    given = "sdb_" + "Z9-_" * 10
    with session_factory()() as db:
        with pytest.raises(Invalid, match="sdb_ followed by"):
            bootstrap_admin(db, "sdb_short")
        made = bootstrap_admin(db, given)
        assert made is not None and made[1] == given and made[0].role == "admin"
        assert bootstrap_admin(db, None) is None and bootstrap_admin(db, given) is None  # one exists: nothing
        p = principal_for(db, f"Bearer {given}")
        assert p is not None and p.role == "admin"
        with pytest.raises(Conflict):
            create_key(db, "writer", "again", given)  # one key, one row
        revoke_key(db, made[0].id)
        fresh = bootstrap_admin(db, None)  # no admin key works any more: a new one
        assert fresh is not None and fresh[1].startswith("sdb_") and fresh[1] != given


@pytest.mark.parametrize("scheme", ["bearer", "BEARER", "bEaReR", "Bearer "])
def test_the_scheme_name_is_case_insensitive(engine: Engine, scheme: str) -> None:
    """RFC 7235 §2.1 (the scheme is a case-insensitive token, then one or more spaces) and RFC 6750 §2.1."""
    key = _key("writer")
    client = TestClient(_app_client().app, raise_server_exceptions=False,
                        headers={"Authorization": f"{scheme} {key}"})
    r = client.post("/api/v1/configurations", json=CFG)
    assert r.status_code == 201, r.text
    assert_envelope(TestClient(client.app, raise_server_exceptions=False,
                               headers={"Authorization": f"{scheme.strip()}{key}"}).post("/api/v1/configurations", json=CFG), 401)
