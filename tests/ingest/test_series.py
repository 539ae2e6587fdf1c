"""Series (migration 0006): how an ingest groups values into α-sweeps and keeps value_series in step with them.

The grouping is checked against plain Python tuples of the twelve fields (hypothesis); the store behaviour on
both engines: new α in a stored series reuse it, a rollback takes away only the series it emptied, a dry run and
a rejected file leave value_series as it was; on PostgreSQL a series another transaction creates while an ingest
runs ends up shared, not doubled."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import pyarrow as pa
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sqlalchemy import Engine, text

from app.derivatives.models import SERIES_KEY
from app.ingest.options import IngestOptions
from app.ingest.report import IngestReport
from app.ingest.series import group_series
from app.ingest.service import ingest_file, rollback_batch

HEAD = "configuration,source,coefficient,mach,alpha_deg,beta_deg,offset_x,offset_y,offset_z,k,value\n"
FLOATS = {"mach": [0.3, 0.7], "beta_deg": [-5.0, 0.0, -0.0, 5.0], "offset_x": [None, 0.0, 1.5],
          "offset_y": [None, 0.0], "offset_z": [None, 0.0], "delta_deg": [None, 10.0], "k": [None, 0.05],
          "amplitude_deg": [None], "reynolds": [None, 1.6e6]}


@st.composite
def _chunks(draw: st.DrawFn) -> list[dict[str, object]]:
    n = draw(st.integers(1, 60))
    rows = []
    for _ in range(n):
        row: dict[str, object] = {"configuration_id": draw(st.sampled_from([1, 2])), "source_id": draw(st.sampled_from([1, 3])),
                                  "coefficient": draw(st.sampled_from(["Cm_q", "Cl_p", "CL"]))}
        row.update({c: draw(st.sampled_from(v)) for c, v in FLOATS.items()})
        rows.append(row)
    return rows


@given(_chunks())
@settings(max_examples=200, deadline=None)
def test_rows_share_a_series_exactly_when_their_twelve_fields_are_equal(rows: list[dict[str, object]]) -> None:
    types = {"configuration_id": pa.int64(), "source_id": pa.int64(), "coefficient": pa.string()}
    table = pa.table({c: pa.array([r[c] for r in rows], types.get(c, pa.float64())) for c in SERIES_KEY})
    keys, inverse = group_series(table)
    assert len(inverse) == len(rows)
    assert len(set(keys)) == len(keys)  # each series once (0.0 and -0.0 are one value, as in the unique key)
    for row, i in zip(rows, inverse, strict=True):
        assert keys[i] == tuple(row[c] for c in SERIES_KEY)


def _csv(path: Path, rows: list[tuple[str, float, float, str]]) -> Path:
    """Rows of (coefficient, Mach, α, offset 'x;y;z' or '') for the seeded saccon configuration."""
    lines = [f"saccon,seed001-saccon-fluent,{c},{m},{a},0,{(off or ',,').replace(';', ',')},,{a / 10}\n"
             for c, m, a, off in rows]
    path.write_text(HEAD + "".join(lines))
    return path


def _ingest(path: Path, engine: Engine, **kw: object) -> IngestReport:
    with path.open("rb") as fh:
        return ingest_file(fh, path.name, IngestOptions(**kw), engine=engine)  # type: ignore[arg-type]


def _series(engine: Engine) -> dict[tuple[object, ...], int]:
    with engine.connect() as c:
        return {tuple(r[1:]): int(r[0]) for r in c.execute(text(
            "SELECT s.id, s.coefficient, s.mach, s.offset_x FROM value_series s JOIN configuration c "
            "ON c.id = s.configuration_id WHERE c.slug = 'saccon' AND s.coefficient IN ('Cm_de', 'Cn_dr')"))}


def _series_of_values(engine: Engine, batch: int) -> set[int]:
    with engine.connect() as c:
        return {int(i) for i in c.execute(text("SELECT DISTINCT series_id FROM derivative_value WHERE batch_id = :b"),
                                          {"b": batch}).scalars()}


def test_new_alphas_join_their_stored_series_and_rollback_takes_only_what_it_emptied(seeded: Engine,
                                                                                       tmp_path: Path) -> None:
    a = _ingest(_csv(tmp_path / "a.csv", [(c, 0.3, al, "") for c in ("Cm_de", "Cn_dr") for al in (0.0, 2.0)]), seeded)
    assert a.status == "committed", a.message
    first = _series(seeded)
    assert set(first) == {("Cm_de", 0.3, None), ("Cn_dr", 0.3, None)}
    # b: two more α of Cm_de's stored sweep, a sweep in formation (offset 1.5, 0, 0) and one at another Mach
    b = _ingest(_csv(tmp_path / "b.csv", [("Cm_de", 0.3, 4.0, ""), ("Cm_de", 0.3, 6.0, ""),
                                          ("Cm_de", 0.3, 0.0, "1.5;0;0"), ("Cn_dr", 0.7, 0.0, "")]), seeded)
    assert b.status == "committed", b.message
    both = _series(seeded)
    assert len(both) == 4 and {k: both[k] for k in first} == first  # the stored series kept their ids
    assert both[("Cm_de", 0.3, None)] in _series_of_values(seeded, b.batch)  # type: ignore[arg-type]
    with seeded.connect() as c:
        assert c.execute(text("SELECT count(*) FROM derivative_value WHERE series_id = :s"),
                         {"s": both[("Cm_de", 0.3, None)]}).scalar_one() == 4
    rollback_batch(b.batch, engine=seeded)  # type: ignore[arg-type]
    assert _series(seeded) == first  # b's two new series went with their values, the shared one stayed
    rollback_batch(a.batch, engine=seeded)  # type: ignore[arg-type]
    assert _series(seeded) == {}
    c2 = _ingest(_csv(tmp_path / "c.csv", [("Cm_de", 0.3, 0.0, "")]), seeded)
    assert c2.status == "committed"
    assert _series(seeded)[("Cm_de", 0.3, None)] > max(both.values())  # a removed series' id is never reused


@pytest.mark.parametrize("case", ["dry_run", "rejected", "replace"])
def test_series_follow_the_transaction(seeded: Engine, tmp_path: Path, case: str) -> None:
    """A dry run and a rejected file add no series; replace and skip (the staging path) create the new ones."""
    rows = [("Cm_de", 0.3, 0.0, ""), ("Cn_dr", 0.5, 1.0, "")]
    path = _csv(tmp_path / "f.csv", rows)
    if case == "rejected":
        path.write_text(path.read_text() + "saccon,seed001-saccon-fluent,Cm_de,0.3,9,0,,,,,oops\n")
    rep = _ingest(path, seeded, dry_run=case == "dry_run", on_conflict="replace" if case == "replace" else "reject")
    assert rep.status == {"dry_run": "dry_run", "rejected": "rejected", "replace": "committed"}[case], rep.message
    assert len(_series(seeded)) == (2 if case == "replace" else 0)
    if case == "replace":  # and again under replace: the same series, no new ones
        again = _series(seeded)
        same = _ingest(path, seeded, on_conflict="replace")  # identical values: unchanged, not replaced
        assert (same.replaced, same.skipped) == (0, 2)
        assert _series(seeded) == again


def test_a_series_created_meanwhile_by_another_transaction_is_shared(seeded: Engine, tmp_path: Path) -> None:
    if seeded.dialect.name != "postgresql":
        pytest.skip("SQLite serialises writers: no other transaction can create a series meanwhile")
    path = _csv(tmp_path / "f.csv", [("Cm_de", 0.3, al, "") for al in (0.0, 2.0, 4.0)])
    other = seeded.connect()
    tx = other.begin()
    sid = other.execute(text(
        "INSERT INTO value_series (configuration_id, source_id, coefficient, mach, beta_deg) SELECT c.id, s.id, "
        "'Cm_de', 0.3, 0 FROM configuration c, source s WHERE c.slug = 'saccon' AND s.slug = 'seed001-saccon-fluent' "
        "RETURNING id")).scalar_one()
    reports: list[IngestReport] = []
    runner = threading.Thread(target=lambda: reports.append(_ingest(path, seeded)))
    runner.start()
    time.sleep(1.0)  # the ingest is now waiting on the series key for this transaction to end
    assert not reports, "the ingest should wait for the transaction that created the same series"
    tx.commit()
    other.close()
    runner.join(60)
    assert reports and reports[0].status == "committed", reports and reports[0].message
    assert _series(seeded) == {("Cm_de", 0.3, None): sid}
    assert _series_of_values(seeded, reports[0].batch) == {sid}  # type: ignore[arg-type]


def test_each_stored_value_reads_back_as_its_file_row_and_agrees_with_its_series(seeded: Engine,
                                                                                 tmp_path: Path) -> None:
    """The direct write takes a value's series fields from its series row (SQLite: a join inside the INSERT) and
    binds only what is the value's own. Every field of every row is read back against the file, in a chunk
    where axes vary, uncertainty is partly empty and every optional index field is used somewhere."""
    head = ("configuration,source,coefficient,mach,alpha_deg,beta_deg,offset_x,offset_y,offset_z,delta_deg,k,"
            "amplitude_deg,reynolds,axes,value,uncertainty\n")
    rows = []
    for i in range(203):  # 6 full 32-row statements and 11 left over
        off = ("", "", "") if i % 3 else (str(1.5 + i % 2), "0", "-0.25")
        extra = (str(10.0 * (i % 2)) if i % 5 == 0 else "", "0.05" if i % 7 == 0 else "", "2" if i % 11 == 0 else "",
                 "1600000" if i % 13 == 0 else "")
        rows.append(("saccon", "seed001-saccon-fluent", ("Cm_de", "Cn_dr", "Cl_p")[i % 3], str(0.3 + 0.1 * (i % 4)),
                     str(i * 0.5 - 40), str(-5.0 * (i % 2)), *off, *extra, ("body", "stability")[i % 4 == 1],
                     repr(0.001 * i - 0.07), "" if i % 2 else repr(0.001 + i * 1e-5)))
    path = tmp_path / "mixed.csv"
    path.write_text(head + "".join(",".join(r) + "\n" for r in rows))
    rep = _ingest(path, seeded)
    assert rep.status == "committed" and rep.inserted == len(rows), rep.message
    fields = ("coefficient", "mach", "alpha_deg", "beta_deg", "offset_x", "offset_y", "offset_z", "delta_deg", "k",
              "amplitude_deg", "reynolds", "axes", "value", "uncertainty")
    with seeded.connect() as c:
        got = c.execute(text(f"SELECT {', '.join('d.' + f for f in fields)} FROM derivative_value d "
                             "WHERE d.batch_id = :b ORDER BY d.id"), {"b": rep.batch}).all()
        wrong = c.execute(text("SELECT count(*) FROM derivative_value d JOIN value_series s ON s.id = d.series_id "
                               "WHERE d.batch_id = :b AND NOT (" + " AND ".join(
                                   f"d.{f} IS NOT DISTINCT FROM s.{f}" if seeded.dialect.name == "postgresql"
                                   else f"d.{f} IS s.{f}" for f in (*SERIES_KEY,)) + ")"),
                          {"b": rep.batch}).scalar_one()
    assert wrong == 0
    want = sorted((r[2], *[float(x) if x else None for x in r[3:13]], r[13], float(r[14]),
                   float(r[15]) if r[15] else None) for r in rows)
    assert sorted(tuple(g) for g in got) == want
