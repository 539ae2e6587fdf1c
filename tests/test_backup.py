"""`stabdb export --all` and `stabdb restore`: a lossless round trip on each engine and across them."""

from __future__ import annotations

import io
import json
from pathlib import Path

import pytest
from alembic import command
from sqlalchemy import Engine, text

from app.backup import dump, restore
from app.db import make_engine
from app.errors import AppError
from app.formats.service import ImportOptions, import_datcom
from app.ingest.options import IngestOptions
from app.ingest.service import ingest_file, rollback_batch
from tests.helpers.db import PG_URL, alembic_config, create_pg_database, drop_pg_database

DATA = Path(__file__).parent / "formats" / "data"


def _fill(engine: Engine, tmp_path: Path) -> None:
    """Seed data, an import, a replacement (value history) and a rollback: every table has rows."""
    from app.auth.service import create_key
    from app.config import REPO_ROOT
    from app.db import session_factory
    from app.seed import load_seed

    assert all(r.ok for r in load_seed(REPO_ROOT / "seed_data"))
    assert import_datcom((DATA / "Navion_excerpt.out").read_bytes(), "Navion.out", ImportOptions(), "t").ok
    csv = tmp_path / "r.csv"
    csv.write_text("configuration,source,coefficient,mach,alpha_deg,beta_deg,value,uncertainty\n"
                   "saccon,seed001-saccon-fluent,Cm_q,0.147,0,0,-1.2345678901234567,0.1\n")
    with csv.open("rb") as fh:
        rep = ingest_file(fh, "r.csv", IngestOptions(on_conflict="replace"))
    assert rep.ok
    csv.write_text("configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"
                   "saccon,seed001-saccon-fluent,Cn_r,0.147,1.5,0,0.1\n")
    with csv.open("rb") as fh:
        extra = ingest_file(fh, "x.csv", IngestOptions())
    rollback_batch(extra.batch)  # type: ignore[arg-type]
    with session_factory()() as db:
        create_key(db, "writer", "backup test")


def _dump(engine: Engine) -> list[str]:
    buf = io.StringIO()
    dump(engine, buf)
    return buf.getvalue().splitlines()


def _fresh(kind: str, tmp_path: Path, name: str) -> tuple[Engine, str]:
    url = f"sqlite:///{tmp_path / name}.sqlite3" if kind == "sqlite" else create_pg_database("stabdb_rs")
    command.upgrade(alembic_config(url), "head")
    return make_engine(url), url


@pytest.mark.parametrize("target", ["sqlite", "postgres"])
def test_round_trip_is_lossless(engine: Engine, tmp_path: Path, target: str) -> None:
    if target == "postgres" and not PG_URL:
        pytest.skip("STABDB_TEST_POSTGRES_URL not set")
    _fill(engine, tmp_path)
    before = _dump(engine)
    counts = json.loads(before[-1])["end"]
    assert all(counts[t] > 0 for t in ("configuration", "source", "ingest_batch", "derivative_value",
                                       "value_history", "mass_case", "api_key")), counts
    other, url = _fresh(target, tmp_path, "restored")
    try:
        restore(other, io.StringIO("\n".join(before) + "\n"))
        after = _dump(other)
        assert after == before  # every row of every table, ids, floats bit for bit, timestamps
        with other.begin() as c:  # sequences moved past the restored ids: new rows get new ids
            top = c.execute(text("SELECT max(id) FROM source")).scalar_one()
            c.execute(text("INSERT INTO source (slug, kind, name, facility, method, citation, date, notes, created_at) "
                           "VALUES ('new-src', 'cfd', 'n', '', '', '', '', '', CURRENT_TIMESTAMP)"))
            new = c.execute(text("SELECT id FROM source WHERE slug = 'new-src'")).scalar_one()
        assert new > top
    finally:
        other.dispose()
        if target == "postgres":
            drop_pg_database(url)


def test_restore_refuses_a_non_empty_store_and_a_damaged_dump(engine: Engine, tmp_path: Path) -> None:
    _fill(engine, tmp_path)
    lines = _dump(engine)
    with pytest.raises(AppError, match="empty store"):
        restore(engine, io.StringIO("\n".join(lines)))
    other, _ = _fresh("sqlite", tmp_path, "empty")
    try:
        with pytest.raises(AppError, match="truncated"):
            restore(other, io.StringIO("\n".join(lines[: len(lines) // 2])))
        with pytest.raises(AppError, match="not JSON"):
            restore(other, io.StringIO("\n".join([*lines[:3], "{oops", *lines[3:]])))
        with pytest.raises(AppError, match="not a StabDB dump"):
            restore(other, io.StringIO('{"hello": 1}\n'))
        with other.connect() as c:  # nothing of the refused restores was written
            assert c.execute(text("SELECT count(*) FROM derivative_value")).scalar_one() == 0
    finally:
        other.dispose()


def test_cli_export_all_and_restore(engine: Engine, tmp_path: Path) -> None:
    import os
    import subprocess
    import sys

    _fill(engine, tmp_path)
    env = {**os.environ, "STABDB_DATABASE_URL": engine.url.render_as_string(hide_password=False)}
    out = tmp_path / "all.jsonl"
    r = subprocess.run([sys.executable, "-m", "app.cli_entry", "export", "--all", "-o", str(out)], env=env,
                       capture_output=True, text=True, timeout=120, check=False)
    assert r.returncode == 0, r.stderr
    other, url = _fresh("sqlite", tmp_path, "cli")
    other.dispose()
    r2 = subprocess.run([sys.executable, "-m", "app.cli_entry", "restore", str(out)], capture_output=True, text=True,
                        env={**env, "STABDB_DATABASE_URL": url}, timeout=120, check=False)
    assert r2.returncode == 0, r2.stderr
    r3 = subprocess.run([sys.executable, "-m", "app.cli_entry", "restore", str(out)], capture_output=True, text=True,
                        env={**env, "STABDB_DATABASE_URL": url}, timeout=120, check=False)
    assert r3.returncode == 1 and "empty store" in r3.stderr
