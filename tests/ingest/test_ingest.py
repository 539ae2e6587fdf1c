"""CSV ingestion on real files: shapes, encodings, units, errors, conflict policies, rollback."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from fastapi.testclient import TestClient
from sqlalchemy import Engine, text

from app.ingest.options import IngestOptions
from app.ingest.service import ingest_file, rollback_batch
from tests.helpers.api import assert_envelope, count_values

HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value,uncertainty\n"
ROWS = [f"saccon,seed001-saccon-fluent,Cm_q,0.147,{a},0,{-1.0 - a / 100},0.05\n" for a in range(0, 25, 5)]


def _write(tmp_path: Path, name: str, content: str | bytes) -> Path:
    p = tmp_path / name
    p.write_bytes(content.encode() if isinstance(content, str) else content)
    return p


def _ingest(path: Path, **kw: object) -> object:
    with path.open("rb") as fh:
        return ingest_file(fh, path.name, IngestOptions(**kw))  # type: ignore[arg-type]


def _values(engine: Engine, coef: str = "Cm_q") -> list[tuple[float, float]]:
    with engine.connect() as conn:
        return [tuple(r) for r in conn.execute(text(
            "SELECT alpha_deg, value FROM derivative_value WHERE coefficient = :c AND configuration_id = "
        "(SELECT id FROM configuration WHERE slug = 'saccon') ORDER BY alpha_deg"), {"c": coef})]


def test_long_file_with_bom_crlf_semicolons_comments(seeded: Engine, tmp_path: Path) -> None:
    body = "# a comment before the header\r\n" + HEAD.replace(",", ";").replace("\n", "\r\n")
    for i, r in enumerate(ROWS):
        body += r.replace(",", ";").replace("\n", "\r\n")
        if i == 1:
            body += "# a comment between rows\r\n\r\n"
    rep = _ingest(_write(tmp_path, "bom.csv", b"\xef\xbb\xbf" + body.encode()))
    assert rep.status == "committed" and rep.inserted == 5, rep.message  # type: ignore[attr-defined]
    assert _values(seeded) == [(float(a), -1.0 - a / 100) for a in range(0, 25, 5)]


def test_per_degree_units_converted_once(seeded: Engine, tmp_path: Path) -> None:
    body = HEAD.replace(",uncertainty", ",uncertainty,units") + \
        "saccon,seed001-saccon-fluent,Cm_alpha,0.147,4,0,-0.01,0.001,per_deg\n" \
        "saccon,seed001-saccon-fluent,CL,0.147,4,0,0.3,,per_deg\n"
    assert _ingest(_write(tmp_path, "deg.csv", body)).status == "committed"  # type: ignore[attr-defined]
    with seeded.connect() as conn:
        rows = dict(conn.execute(text("SELECT coefficient, value FROM derivative_value WHERE mach = 0.147 "
                                      "AND alpha_deg = 4")).all())
        unc = conn.execute(text("SELECT uncertainty FROM derivative_value "
                                "WHERE coefficient = 'Cm_alpha' AND mach = 0.147")).scalar()
    assert math.isclose(rows["Cm_alpha"], -0.01 * 180 / math.pi)
    assert math.isclose(unc, 0.001 * 180 / math.pi)
    assert rows["CL"] == 0.3  # an absolute coefficient has no per-degree form


def test_file_wide_directives_and_radian_angles(seeded: Engine, tmp_path: Path) -> None:
    body = "# units = per_deg\n# angle_units = rad\n# axes = stability\n" \
           "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n" \
           f"saccon,seed001-saccon-fluent,Cn_beta,0.2,{math.radians(10)},{math.radians(-5)},0.002\n"
    assert _ingest(_write(tmp_path, "rad.csv", body)).status == "committed"  # type: ignore[attr-defined]
    with seeded.connect() as conn:
        a, b, v, axes = conn.execute(text("SELECT alpha_deg, beta_deg, value, axes FROM derivative_value "
                                          "WHERE coefficient = 'Cn_beta' AND mach = 0.2")).one()
    assert (a, b, axes) == (10.0, -5.0, "stability") and math.isclose(v, 0.002 * 180 / math.pi)


def test_wide_shape(seeded: Engine, tmp_path: Path) -> None:
    body = "mach,alpha_deg,beta_deg,CL_alpha,Cm_q,Cn_beta\n0.3,0,0,4.5,-10,0.1\n0.3,5,0,4.4,,0.12\n"
    rep = _ingest(_write(tmp_path, "wide.csv", body), configuration="saccon", source="seed001-saccon-fluent")
    assert rep.status == "committed" and rep.shape == "wide" and rep.inserted == 5  # type: ignore[attr-defined]
    assert _values(seeded, "CL_alpha") == [(0.0, 4.5), (5.0, 4.4)]
    missing = _ingest(_write(tmp_path, "wide2.csv", body))
    assert missing.status == "rejected"  # type: ignore[attr-defined]
    assert {e["column"] for e in missing.errors} == {"configuration", "source"}  # type: ignore[attr-defined]


@pytest.mark.parametrize(("bad", "column", "fragment"), [
    ("saccon,seed001-saccon-fluent,Cm_q,0.147,30,0,NaN,0.05", "value", "not a finite"),
    ("saccon,seed001-saccon-fluent,Cm_q,0.147,30,0,abc,0.05", "value", "not a number"),
    ("saccon,seed001-saccon-fluent,Cm_qq,0.147,30,0,-1,0.05", "coefficient", "did you mean 'Cm_q'"),
    ("saccon,seed001-saccon-fluent,Cm_q,0.147,190,0,-1,0.05", "alpha_deg", "outside"),
    ("saccon,seed001-saccon-fluent,Cm_q,-0.1,30,0,-1,0.05", "mach", "outside"),
    ("saccon,seed001-saccon-fluent,Cm_q,0.147,30,,-1,0.05", "beta_deg", "missing"),
    ("saccon,seed001-saccon-fluent,Cm_q,0.147,30,0,inf,0.05", "value", "not a finite"),
    ("nowhere,seed001-saccon-fluent,Cm_q,0.147,30,0,-1,0.05", "configuration", "no configuration"),
    ("saccon,seed001-saccon-fluent,Cm_q,0.147,0,0,-3,0.05", "coefficient", "duplicate index"),
])
def test_bad_cell_rejects_whole_file_with_line_and_column(seeded: Engine, tmp_path: Path, bad: str, column: str,
                                                          fragment: str) -> None:
    before = count_values(seeded)
    rep = _ingest(_write(tmp_path, "bad.csv", HEAD + "".join(ROWS) + bad + "\n"))
    assert rep.status == "rejected" and rep.error_count == 1, rep.errors  # type: ignore[attr-defined]
    err = rep.errors[0]  # type: ignore[attr-defined]
    assert (err["line"], err["column"]) == (7, column) and fragment in err["message"], err
    assert count_values(seeded) == before
    dry = _ingest(_write(tmp_path, "bad.csv", HEAD + "".join(ROWS) + bad + "\n"), dry_run=True)
    assert [(e["line"], e["column"], e["message"]) for e in dry.errors] == [  # type: ignore[attr-defined]
        (e["line"], e["column"], e["message"]) for e in rep.errors]  # type: ignore[attr-defined]


def test_errors_are_capped_but_counted(seeded: Engine, tmp_path: Path) -> None:
    rows = "".join(f"saccon,seed001-saccon-fluent,Cm_q,0.147,{i / 100},0,x,\n" for i in range(1500))
    rep = _ingest(_write(tmp_path, "many.csv", HEAD + rows))
    assert rep.error_count == 1500 and len(rep.errors) == 1000  # type: ignore[attr-defined]
    assert rep.errors[-1]["line"] == 1001  # type: ignore[attr-defined]


def test_conflict_policies_and_rollback_restores(seeded: Engine, tmp_path: Path) -> None:
    first = _ingest(_write(tmp_path, "a.csv", HEAD + "".join(ROWS)))
    assert first.status == "committed"  # type: ignore[attr-defined]
    again = _ingest(_write(tmp_path, "a.csv", HEAD + "".join(ROWS)))
    assert again.status == "already_ingested" and again.batch == first.batch  # type: ignore[attr-defined]
    changed = HEAD + "".join(r.replace(",0.05", ",0.07") for r in ROWS[:2]) + \
        "saccon,seed001-saccon-fluent,Cm_q,0.147,40,0,-9,0.1\n"
    rej = _ingest(_write(tmp_path, "b.csv", changed))
    assert rej.status == "rejected" and [e["line"] for e in rej.errors] == [2, 3]  # type: ignore[attr-defined]
    dry = _ingest(_write(tmp_path, "b.csv", changed), on_conflict="replace", dry_run=True)
    assert (dry.status, dry.inserted, dry.replaced) == ("dry_run", 1, 2)  # type: ignore[attr-defined]
    skip = _ingest(_write(tmp_path, "b.csv", changed), on_conflict="skip")
    assert (skip.inserted, skip.replaced, skip.skipped) == (1, 0, 2)  # type: ignore[attr-defined]
    rollback_batch(skip.batch)  # type: ignore[attr-defined]
    old = _values(seeded)
    rep = _ingest(_write(tmp_path, "b.csv", changed.replace("-1.0,", "-7.0,")), on_conflict="replace")
    assert (rep.inserted, rep.replaced, rep.skipped) == (1, 2, 0)  # type: ignore[attr-defined]
    assert _values(seeded)[0] == (0.0, -7.0)
    with seeded.connect() as conn:
        hist = conn.execute(text("SELECT value, batch_id, reason FROM value_history WHERE replaced_by_batch_id = :b "
                                 "ORDER BY alpha_deg"), {"b": rep.batch}).all()  # type: ignore[attr-defined]
    assert [tuple(h) for h in hist] == [(-1.0, first.batch, "replaced"), (-1.05, first.batch, "replaced")]  # type: ignore[attr-defined]
    with pytest.raises(Exception, match="since replaced by batch"):
        rollback_batch(first.batch)  # type: ignore[attr-defined]
    res = rollback_batch(rep.batch)  # type: ignore[attr-defined]
    assert (res["restored"], res["removed"]) == (2, 1)
    assert _values(seeded) == old
    res = rollback_batch(first.batch)  # type: ignore[attr-defined]
    assert _values(seeded) == []
    with seeded.connect() as conn:
        kept = conn.execute(text("SELECT count(*) FROM value_history")).scalar_one()
    assert kept >= 5 + 3 + 1  # nothing lost: every removed value is in the history


def test_http_ingest_dry_run_commit_get_delete(client: TestClient, seeded: Engine, tmp_path: Path) -> None:
    data = (HEAD + "".join(ROWS)).encode()
    r = client.post("/api/v1/ingest", files={"file": ("x.csv", data)}, data={"dry_run": "true"})
    assert r.status_code == 200 and r.json()["status"] == "dry_run" and r.json()["inserted"] == 5
    # 366 from the papers + 182 illustrative + the real aircraft (Navion 167, Seneca II 196, F-16 1812)
    assert count_values(seeded) == 548 + 167 + 196 + 1812
    r = client.post("/api/v1/ingest", files={"file": ("x.csv", data)})
    assert r.status_code == 201, r.text
    batch = r.json()["batch"]
    assert client.get(f"/api/v1/ingest/{batch}").json()["rows_inserted"] == 5
    assert client.get("/api/v1/ingest").json()[0]["id"] == batch
    assert client.delete(f"/api/v1/ingest/{batch}").json()["removed"] == 5
    assert client.get(f"/api/v1/ingest/{batch}").json()["status"] == "rolled_back"
    assert_envelope(client.delete(f"/api/v1/ingest/{batch}"), 409)
    bad = client.post("/api/v1/ingest", files={"file": ("y.csv", data + b"saccon,seed001-saccon-fluent,Cm_q,0.147,9,0,zz,\n")})
    err = assert_envelope(bad, 422)
    assert err["details"][0] == {"line": 7, "column": "value", "value": "zz", "message": "not a number"}


def test_upload_over_the_limit_is_413(engine: Engine, monkeypatch: pytest.MonkeyPatch) -> None:
    from app.config import get_settings
    from app.main import create_app

    monkeypatch.setenv("STABDB_MAX_UPLOAD_MB", "0.5")
    get_settings.cache_clear()
    try:
        from app.auth.service import create_key
        from app.db import session_factory

        with session_factory()() as db:
            _, key = create_key(db, "writer")
        small = TestClient(create_app(), raise_server_exceptions=False, headers={"Authorization": f"Bearer {key}"})
        big = HEAD.encode() + b"x" * (2 * 1024 * 1024)
        assert_envelope(small.post("/api/v1/ingest", files={"file": ("big.csv", big)}), 413)
        # within the middleware's 1 MiB multipart allowance: the router's own byte count stops it
        err = assert_envelope(small.post("/api/v1/ingest", files={"file": ("big.csv", HEAD.encode() + b"y" * 700_000)}),
                              413)
        assert "STABDB_MAX_UPLOAD_MB" in err["message"]
        assert count_values(engine) == 0
    finally:
        get_settings.cache_clear()


def test_wide_shape_bad_cell_names_its_coefficient_column(seeded: Engine, tmp_path: Path) -> None:
    body = "mach,alpha_deg,beta_deg,CL_alpha,Cm_q\n0.3,0,0,4.5,-10\n0.3,5,0,inf,abc\n"
    rep = _ingest(_write(tmp_path, "wide_bad.csv", body), configuration="saccon", source="seed001-saccon-fluent")
    assert rep.status == "rejected"  # type: ignore[attr-defined]
    got = [(e["line"], e["column"], e["message"]) for e in rep.errors]  # type: ignore[attr-defined]
    assert got == [(3, "CL_alpha", "inf is not a finite number"), (3, "Cm_q", "not a number")], got


def test_a_large_batch_refreshes_the_planner_statistics(seeded: Engine, tmp_path: Path) -> None:
    """PostgreSQL: after a batch of ANALYZE_AFTER_ROWS or more, the table's statistics describe it (reltuples
    is what ANALYZE sets); a small batch leaves that to autovacuum."""
    from app.ingest.service import ANALYZE_AFTER_ROWS

    if seeded.dialect.name != "postgresql":
        pytest.skip("SQLite keeps no planner statistics unless asked")

    def estimate_and_count() -> tuple[float, int]:
        with seeded.connect() as conn:
            return (float(conn.execute(text("SELECT reltuples FROM pg_class WHERE relname = 'derivative_value'")).scalar_one()),
                    int(conn.execute(text("SELECT count(*) FROM derivative_value")).scalar_one()))

    with seeded.begin() as conn:
        conn.execute(text("ANALYZE derivative_value"))  # a known starting point: the seeded rows
    small = _write(tmp_path, "small.csv", HEAD + "".join(
        f"saccon,seed001-saccon-fluent,Cl_p,0.5,{a / 10},0,-0.4,0.01\n" for a in range(100)))
    assert _ingest(small).status == "committed"  # type: ignore[attr-defined]
    before, count = estimate_and_count()
    assert before < count - 50  # not re-analysed for 100 rows
    mach = [0.31 + i / 1000 for i in range(ANALYZE_AFTER_ROWS // 300 + 1)]
    big = _write(tmp_path, "big.csv", HEAD + "".join(
        f"saccon,seed001-saccon-fluent,Cn_r,{m:.3f},{a / 10},0,-0.1,0.01\n" for m in mach for a in range(300)))
    report = _ingest(big)
    assert report.status == "committed" and report.inserted >= ANALYZE_AFTER_ROWS  # type: ignore[attr-defined]
    after, count = estimate_and_count()
    # ANALYZE samples 3,000 rows (service.ANALYZE_STATISTICS_TARGET), so the row count is an estimate (seen 6.7 %
    # off on 53,000 rows, of pages filled unevenly by the seed and the big batch): within 10 % here, where the
    # 100-row batch left it 50,000 (95 %) short
    assert abs(after - count) <= 0.10 * count


def test_replace_with_identical_values_changes_and_records_nothing(seeded: Engine, tmp_path: Path) -> None:
    """The same values sent again under replace (another file name, so not 'already ingested') are unchanged,
    not replaced: no history row, the stored rows keep their batch; one changed value is the only replacement."""
    first = _ingest(_write(tmp_path, "a.csv", HEAD + "".join(ROWS)))
    same = _ingest(_write(tmp_path, "a-again.csv", "# sent again\n" + HEAD + "".join(ROWS)), on_conflict="replace")
    assert (same.inserted, same.replaced, same.skipped) == (0, 0, len(ROWS))  # type: ignore[attr-defined]
    one = HEAD + "".join(ROWS[:-1]) + ROWS[-1].replace(",0.05", ",0.06")
    rep = _ingest(_write(tmp_path, "a-one.csv", one), on_conflict="replace")
    assert (rep.inserted, rep.replaced, rep.skipped) == (0, 1, len(ROWS) - 1)  # type: ignore[attr-defined]
    with seeded.connect() as conn:
        hist = conn.execute(text("SELECT replaced_by_batch_id, count(*) FROM value_history GROUP BY 1")).all()
        batches = conn.execute(text("SELECT batch_id, count(*) FROM derivative_value WHERE coefficient = 'Cm_q' AND "
                                    "configuration_id = (SELECT id FROM configuration WHERE slug = 'saccon') "
                                    "GROUP BY 1 ORDER BY 1")).all()
    assert [tuple(h) for h in hist] == [(rep.batch, 1)]  # type: ignore[attr-defined]
    assert [tuple(b) for b in batches] == [(first.batch, len(ROWS) - 1), (rep.batch, 1)]  # type: ignore[attr-defined]


def test_long_lines_cut_chunks_by_bytes(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Chunks are cut at CHUNK_BYTES as well as at chunk_rows, so a file of 60 KB lines cannot make a chunk of
    16,384 × 60 KB = 1 GB: with a 1 MiB cut, no chunk holds more than 1 MiB of lines (17 of them)."""
    from app.ingest import reader

    monkeypatch.setattr(reader, "CHUNK_BYTES", 1024 * 1024)
    long = "x" * (60 * 1024)
    body = "configuration,source,coefficient,mach,alpha_deg,beta_deg,value\n" + "".join(
        f"saccon,{long},Cm_q,0.2,{i},0,-1\n" for i in range(300))
    path = _write(tmp_path, "long.csv", body)
    with path.open("rb") as fh:
        chunks = list(reader.CsvStream(fh, chunk_rows=16384))
    sizes = [c.table.num_rows for c in chunks]
    assert sum(sizes) == 300 and max(sizes) <= 1024 * 1024 // (60 * 1024) + 1, sizes
    assert [int(c.lines[0]) for c in chunks][:2] == [2, 2 + sizes[0]]  # physical line numbers survive the cut


@pytest.mark.parametrize("blank", ["\n", "\r\n", "   \n"])
def test_blank_lines_between_rows_keep_every_line_number(seeded: Engine, tmp_path: Path, blank: str) -> None:
    """An empty line (LF, CRLF or blanks) inside a chunk is dropped and the rows after it keep their lines."""
    body = HEAD + ROWS[0] + blank + ROWS[1] + ROWS[2].replace("-1.1", "nope")
    rep = _ingest(_write(tmp_path, "blank.csv", body))
    assert rep.status == "rejected" and [e["line"] for e in rep.errors] == [5], rep.errors  # type: ignore[attr-defined]


def test_a_number_cell_longer_than_100_characters_is_refused_unparsed(seeded: Engine, tmp_path: Path) -> None:
    body = HEAD + ROWS[0] + ROWS[1].replace("-1.05", "1" + "0" * 150) + ROWS[2].replace("-1.1", "-1." + "1" * 90)
    rep = _ingest(_write(tmp_path, "long.csv", body))
    assert rep.status == "rejected" and rep.error_count == 1  # type: ignore[attr-defined]
    err = rep.errors[0]  # type: ignore[attr-defined]
    assert err["line"] == 3 and err["column"] == "value" and "longer than 100 characters" in err["message"]
