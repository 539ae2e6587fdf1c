"""`stabdb export --all` and `stabdb restore`: a lossless round trip on each engine and across them."""

from __future__ import annotations

import io
import json
from collections.abc import Iterator
from pathlib import Path

import pytest
from alembic import command
from sqlalchemy import Engine, inspect, text

from app import revisions
from app.backup import dump, restore
from app.db import make_engine
from app.errors import AppError
from app.formats.service import ImportOptions, import_datcom
from app.ingest.options import IngestOptions
from app.ingest.service import ingest_file, rollback_batch
from app.models import metadata
from tests.helpers.db import PG_URL, ScratchStores, alembic_config, create_pg_database, drop_pg_database
from tests.helpers.revisions import (
    REPLACED,
    answers,
    content_of,
    engine_for,
    fill,
    navion_values,
    replacement,
    snapshot,
)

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


# --- dumps across schema revisions (tests/data/dumps/README.md says how the earlier releases' dumps were made) ---

DUMPS = Path(__file__).parent / "data" / "dumps"
EARLIER_DUMPS = {"0003": DUMPS / "stabdb-0003.jsonl", "0008": DUMPS / "stabdb-0008.jsonl"}


@pytest.fixture(scope="module")
def scratch(tmp_path_factory: pytest.TempPathFactory) -> Iterator[ScratchStores]:
    stores = ScratchStores(tmp_path_factory.mktemp("rv"))
    yield stores
    stores.close()


def _store_at(kind: str, scratch: ScratchStores, revision: str) -> Engine:
    """An empty store at ``revision`` (on PostgreSQL it empties the last one: dispose that first)."""
    if kind == "postgres" and not PG_URL:
        pytest.skip("STABDB_TEST_POSTGRES_URL not set")
    url = scratch.fresh(kind)
    command.upgrade(alembic_config(url), revision)
    return engine_for(url)


@pytest.mark.parametrize("revision", sorted(EARLIER_DUMPS))
@pytest.mark.parametrize("kind", ["sqlite", "postgres"])
def test_a_dump_an_earlier_release_wrote_is_upgraded_on_restore(kind: str, revision: str,
                                                                scratch: ScratchStores) -> None:
    """The dump the StabDB of revision 0003 (or 0008) wrote, restored into a store at head: the store holds every
    row the same data written the head way holds (values and history, batches, keys, geometry), its keys
    authenticate and a rollback puts the replaced value back. Before 0004 derivative_value came after source in a
    dump, an order the head models' would have refused."""
    head_way = _store_at(kind, scratch, "head")
    with head_way.begin() as c:
        fill(c, revisions.head(), content_of(revision))
    expected = snapshot(head_way)
    head_way.dispose()
    restored = _store_at(kind, scratch, "head")
    with EARLIER_DUMPS[revision].open(encoding="utf-8") as fh:
        done = restore(restored, fh)
    assert (done.dump_revision, done.revision) == (revision, revisions.head())
    assert snapshot(restored) == expected
    got = answers(restored, content_of(revision))
    restored.dispose()
    assert got["revoked"] == (401, "unauthorized")
    assert got["curve"][0] == (0.0, replacement()) and got["after"][0] == (0.0, navion_values()[REPLACED])


@pytest.mark.parametrize("kind", ["sqlite", "postgres"])
def test_this_exporter_on_an_earlier_store_writes_what_that_release_wrote(kind: str, scratch: ScratchStores) -> None:
    """A store not yet upgraded (0003) dumps with this StabDB: the revision, the rows the 0003 release's exporter
    wrote, in an order that store's foreign keys accept; restored into a store at head, it is upgraded as well."""
    old = _store_at(kind, scratch, "0003")
    with old.begin() as c:
        fill(c, "0003", "0003")
    ours = _dump(old)
    old.dispose()
    theirs = EARLIER_DUMPS["0003"].read_text(encoding="utf-8").splitlines()
    assert json.loads(ours[0])["revision"] == "0003"

    def rows(lines: list[str]) -> list[str]:  # the models' column order is not that release's
        return sorted(json.dumps(json.loads(line), sort_keys=True) for line in lines[1:])

    assert rows(ours) == rows(theirs)
    tables = json.loads(ours[0])["tables"]
    assert tables.index("derivative_value") > max(tables.index("source"), tables.index("ingest_batch"))
    new = _store_at(kind, scratch, "head")
    assert restore(new, io.StringIO("\n".join(ours))).dump_revision == "0003"
    assert json.loads(_dump(new)[-1])["end"]["value_series"] == 16
    new.dispose()


def test_restore_refuses_a_later_or_unknown_revision_naming_both(scratch: ScratchStores) -> None:
    """A dump from a later revision than the store's, or one this StabDB does not know, is refused with both
    revisions named, and nothing is written; an earlier one refused on the way in (truncated) leaves the store at
    its own revision, every table there; the CLI says when it upgraded a dump (to the store's 0008, not head)."""
    import os
    import subprocess
    import sys

    head = _store_at("sqlite", scratch, "head")
    with head.begin() as c:
        fill(c, revisions.head(), "0009")
    lines = _dump(head)
    older = _store_at("sqlite", scratch, "0008")
    with pytest.raises(AppError, match=f"revision {revisions.head()}, later than this store's 0008: upgrade the store"):
        restore(older, io.StringIO("\n".join(lines)))
    unknown = json.dumps({**json.loads(lines[0]), "revision": "0099_future"})
    empty = _store_at("sqlite", scratch, "head")
    with pytest.raises(AppError, match=f"revision 0099_future, which this StabDB does not know .*store is at "
                                       f"{revisions.head()}"):
        restore(empty, io.StringIO("\n".join([unknown, *lines[1:]])))
    row = json.loads(lines[1])
    bogus = json.dumps({"t": row["t"], "r": {**row["r"], "bogus": 1}})
    with pytest.raises(AppError, match=f"line 2: table {row['t']} has no column 'bogus' at schema revision"):
        restore(empty, io.StringIO("\n".join([lines[0], bogus, *lines[2:]])))
    cut = EARLIER_DUMPS["0003"].read_text(encoding="utf-8").splitlines()[:-1]  # taken down to 0003, then refused
    with pytest.raises(AppError, match="truncated"):
        restore(empty, io.StringIO("\n".join(cut)))
    with older.connect() as c, empty.connect() as e:
        assert c.execute(text("SELECT count(*) FROM derivative_value")).scalar_one() == 0
        assert e.execute(text("SELECT count(*) FROM derivative_value")).scalar_one() == 0
        assert revisions.current(e) == revisions.head()  # the migrations down and up went with the rest
        assert set(inspect(e).get_table_names()) == {*metadata.tables, "alembic_version"}
    r = subprocess.run([sys.executable, "-m", "app.cli_entry", "restore", str(EARLIER_DUMPS["0003"])],
                       env={**os.environ, "STABDB_DATABASE_URL": str(older.url)}, capture_output=True, text=True,
                       timeout=120, check=False)
    assert r.returncode == 0 and "the dump was of schema revision 0003, upgraded to 0008" in " ".join(r.stderr.split())
    older.dispose()
    head.dispose()
    empty.dispose()
