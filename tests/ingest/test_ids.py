"""Value ids of a bulk load: on PostgreSQL the ingest numbers its rows from blocks of the id sequence
(migration 0005, app.ingest.series.IdPool); the ids stay unique against rows the column default numbers
meanwhile, against a second ingest, through chunks larger than the pool holds, and with a sequence that
hands out one id at a time. SQLite numbers rows by rowid, checked for the same uniqueness."""

from __future__ import annotations

from datetime import UTC, datetime
from itertools import pairwise
from pathlib import Path

import pytest
from sqlalchemy import Engine, text

from app.config import get_settings
from app.ingest.options import IngestOptions
from app.ingest.service import ingest_file
from tests.helpers.api import count_values, insert_values

HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n"


def _csv(path: Path, coefficient: str, n: int, source: str = "seed001-saccon-fluent") -> Path:
    path.write_text(HEAD + "".join(f"saccon,{source},{coefficient},{3 + i // 1000 * 0.01:.2f},"
                                   f"{(i % 1000) * 0.1:.1f},0,{i}\n" for i in range(n)))
    return path


def _ingest(path: Path, engine: Engine, **kw: object) -> object:
    with path.open("rb") as fh:
        report = ingest_file(fh, path.name, IngestOptions(**kw), engine=engine)  # type: ignore[arg-type]
    assert report.status == "committed", report.message
    return report


def _default_numbered_row(engine: Engine, alpha: float) -> int:
    """One row numbered by the column default (as any single-row insert is), from its own connection."""
    with engine.begin() as c:
        cid, sid, bid = c.execute(text(
            "SELECT (SELECT id FROM configuration WHERE slug = 'saccon'), "
            "(SELECT id FROM source WHERE slug = 'seed001-saccon-fluent'), (SELECT min(id) FROM ingest_batch)")).one()
        return insert_values(c, [{"configuration_id": cid, "source_id": sid, "coefficient": "CY_r", "mach": 4.5,
                                  "alpha_deg": alpha, "beta_deg": 0.0, "axes": "body", "value": 0.0, "batch_id": bid,
                                  "updated_at": datetime.now(UTC)}])[0]


def _ids(engine: Engine, report: object) -> list[int]:
    with engine.connect() as c:
        return [int(i) for i in c.execute(text("SELECT id FROM derivative_value WHERE batch_id = :b ORDER BY id"),
                                          {"b": report.batch}).scalars()]  # type: ignore[attr-defined]


@pytest.fixture
def small_chunks(monkeypatch: pytest.MonkeyPatch) -> object:
    monkeypatch.setenv("STABDB_INGEST_CHUNK_ROWS", "1024")
    get_settings.cache_clear()
    yield
    get_settings.cache_clear()


def test_ids_are_unique_against_single_row_inserts_and_a_second_ingest(seeded: Engine, tmp_path: Path,
                                                                       small_chunks: object) -> None:
    before = count_values(seeded)
    meanwhile: list[int] = []
    others: list[object] = []
    # of another source: an ingest of the same (configuration, source) waits for the first to end (PairLocks)
    other = _csv(tmp_path / "other.csv", "Cn_q", 2500, "seed001-saccon-dnw-nwb")
    pg = seeded.dialect.name == "postgresql"

    def interleave(_rows: int) -> None:  # inside the first ingest's transaction, after each of its chunks
        meanwhile.append(_default_numbered_row(seeded, float(len(meanwhile))))
        if len(meanwhile) == 2:  # a whole second ingest, committed while the first is half-way
            others.append(_ingest(other, seeded))

    # SQLite has one writer at a time: there the other writes come after the ingest instead of during it
    with _csv(tmp_path / "a.csv", "Cm_q", 5000).open("rb") as fh:
        report = ingest_file(fh, "a.csv", IngestOptions(), engine=seeded, progress=interleave if pg else None)
    assert report.status == "committed", report.message
    if not pg:
        for _ in range(5):
            interleave(0)
    first, second = _ids(seeded, report), _ids(seeded, others[0])
    assert len(first) == 5000 and len(second) == 2500 and len(meanwhile) >= 4
    every = first + second + meanwhile
    assert len(set(every)) == len(every)
    assert count_values(seeded) == before + 5000 + 2500 + len(meanwhile)
    if pg:
        with seeded.connect() as c:
            block = int(c.execute(text("SELECT seqincrement FROM pg_sequence "
                                       "WHERE seqrelid = 'derivative_value_id_seq'::regclass")).scalar_one())
        assert block == 1024
        # numbered by the ingest from whole blocks: consecutive ids, a jump only where a block ends (with
        # nextval per row every neighbour would be a block apart)
        jumps = sum(b - a != 1 for a, b in pairwise(first))
        assert jumps <= len(first) // block + 1, jumps


def test_a_chunk_larger_than_the_pool_draws_what_it_needs(seeded: Engine, tmp_path: Path,
                                                         small_chunks: object) -> None:
    # wide form: each 1,024-row chunk carries 12,288 values, four times what the pool holds ahead of the first
    coefs = ["CL_alpha", "Cm_alpha", "Cm_q", "CL_q", "Cn_beta", "Cl_beta", "CY_beta", "Cl_p", "Cn_p", "Cl_r", "Cn_r",
             "CY_p"]
    path = tmp_path / "wide.csv"
    path.write_text("mach,alpha_deg,beta_deg," + ",".join(coefs) + "\n"
                    + "".join(f"{4 + i // 2000}.0,{(i % 2000) * 0.01:.2f},0," + ",".join(str(-j - 1) for j in range(12))
                              + "\n" for i in range(3000)))
    before = count_values(seeded)
    _ingest(path, seeded, configuration="saccon", source="seed001-saccon-fluent")
    with seeded.connect() as c:
        n, distinct = c.execute(text("SELECT count(*), count(DISTINCT id) FROM derivative_value")).one()
    assert n == distinct == before + 36000


def test_a_sequence_handing_out_single_ids_still_numbers_every_row(seeded: Engine, tmp_path: Path,
                                                                  small_chunks: object) -> None:
    if seeded.dialect.name != "postgresql":
        pytest.skip("SQLite has no sequence: rowids")
    with seeded.begin() as c:
        c.execute(text("ALTER SEQUENCE derivative_value_id_seq INCREMENT BY 1"))
    try:
        ids = _ids(seeded, _ingest(_csv(tmp_path / "one.csv", "Cl_q", 3000), seeded))
        assert len(ids) == 3000 and ids == list(range(ids[0], ids[0] + 3000))  # consecutive: one nextval each
    finally:
        with seeded.begin() as c:
            c.execute(text("ALTER SEQUENCE derivative_value_id_seq INCREMENT BY 1024"))
