"""What an ingest reads (app/ingest/chunks.py): rows handed over in memory reach the validator as typed columns,
checked and stored as the same text in a CSV would be; a file is opened once and read again from its first row."""

from __future__ import annotations

import io

import numpy as np
import pyarrow as pa
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sqlalchemy import Engine, text

from app.ingest.cells import ErrorCollector, to_float
from app.ingest.chunks import CsvSource, ParquetSource, rows_table
from app.ingest.options import IngestOptions
from app.ingest.service import ingest_file, ingest_rows

NUMBERS = st.one_of(st.none(), st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True),
                    st.integers(min_value=-(2 ** 53), max_value=2 ** 53))
ODD = st.one_of(st.booleans(), st.text(max_size=8), st.integers(min_value=2 ** 53 + 1, max_value=2 ** 70),
                st.floats(width=32).map(np.float32), st.floats().map(np.float64))


def _as_text(values: list[object]) -> pa.Array:
    """The cells a CSV written from these values would hold (what the ingest of rows made of them before)."""
    return pa.array(["" if v is None else repr(v) if isinstance(v, float) else str(v) for v in values], pa.string())


def _checked(col: pa.Array) -> tuple[bytes, list[bool], list[bool], list[tuple[object, ...]]]:
    errors = ErrorCollector()
    vals, null, empty = to_float(col, np.arange(1, len(col) + 1), "value", errors)
    # every NaN one NaN: a NaN is refused whatever its payload bits (the text "nan" has none), never stored
    vals = np.where(np.isnan(vals), np.nan, vals)
    return vals.tobytes(), null.tolist(), empty.tolist(), [(e["line"], e["message"], repr(e["value"]))
                                                           for e in errors.items]


@settings(max_examples=300, deadline=None)
@given(st.lists(NUMBERS, max_size=20), st.lists(ODD, max_size=2), st.randoms())
def test_typed_cells_parse_as_their_text_does(numbers: list[object], odd: list[object], rnd: object) -> None:
    """Bit for bit the same floats, nulls and errors as the text of the same values, plain numbers or not."""
    values = numbers + odd
    rnd.shuffle(values)  # type: ignore[attr-defined]
    typed = rows_table([{"value": v} for v in values]).column("value").combine_chunks()
    assert _checked(typed) == _checked(_as_text(values))
    if not odd:  # plain numbers: no text in between
        assert typed.type == pa.float64()


def test_the_text_columns_stay_text() -> None:
    t = rows_table([{"configuration": "c", "coefficient": "Cm_q", "mach": 1, "axes": None}])
    assert t.column("configuration").to_pylist() == ["c"] and t.column("axes").to_pylist() == [""]
    assert t.column("mach").type == pa.float64() and t.column("mach").to_pylist() == [1.0]


ROW = {"configuration": "navion", "source": "datcom-navion", "coefficient": "Cm_q", "mach": 0.37, "alpha_deg": 1.0,
       "beta_deg": 0.0, "value": -12.5}


def test_rows_that_are_no_numbers_are_refused_as_a_file_s_cells(seeded: Engine) -> None:
    """A bool or a string where a number goes is checked as a CSV cell of that text is."""
    rows = [dict(ROW, alpha_deg=True), dict(ROW, alpha_deg=2.0, mach="0.x"), dict(ROW, alpha_deg=3.0, value="1e13")]
    report = ingest_rows(rows, "odd", IngestOptions())
    assert report.status == "rejected"
    assert [(e["line"], e["column"], e["value"], e["message"]) for e in report.errors] == [
        (1, "alpha_deg", "True", "not a number"), (2, "mach", "0.x", "not a number"),
        (3, "value", 1e13, "10000000000000.0 outside the allowed range [-1e+12, 1e+12]")]


def test_rows_are_stored_as_given(seeded: Engine) -> None:
    values = [-12.5, 0.1 + 0.2, 5e-324, 1 / 3, -1e12]
    rows = [dict(ROW, alpha_deg=float(i), value=v, uncertainty=None if i % 2 else abs(v)) for i, v in
            enumerate(values)]
    assert ingest_rows(rows, "exact", IngestOptions()).status == "committed"
    with seeded.connect() as conn:
        got = conn.execute(text("SELECT v.value, v.uncertainty FROM derivative_value v JOIN ingest_batch b ON "
                                "b.id = v.batch_id WHERE b.file_name = 'exact' ORDER BY v.alpha_deg")).all()
    assert [r.value.hex() for r in got] == [v.hex() for v in values]
    assert [r.uncertainty for r in got] == [None if i % 2 else abs(v) for i, v in enumerate(values)]


CSV = b"# units = per_deg\nconfiguration,source,coefficient,mach,alpha_deg,beta_deg,value\n" + b"".join(
    b"navion,datcom-navion,Cm_q,0.37,%d,0,%d.5\n" % (i, i) for i in range(50))


def test_a_csv_source_reads_its_rows_again_not_its_header() -> None:
    buf = bytearray(CSV)
    fh = io.BytesIO(buf)
    source = CsvSource(fh, 16)
    assert source.columns[-1] == "value" and source.directives == {"units": "per_deg"} and source.header_line == 2
    first = [(c.table, c.lines.tolist()) for c in source.chunks()]
    start = CSV.index(b"configuration")
    end = CSV.index(b"\n", start)
    fh.seek(start)
    fh.write(b"x" * (end - start))  # a header read again would now find one column named x...x
    again = [(c.table, c.lines.tolist()) for c in source.chunks()]
    assert len(first) > 1 and len(again) == len(first)
    assert all(t.equals(u) and a == b for (t, a), (u, b) in zip(first, again, strict=True))
    assert sum(len(lines) for _, lines in again) == 50 and again[0][1][0] == 3


def test_a_parquet_source_reads_its_row_groups_again() -> None:
    import pyarrow.parquet as pq

    buf = io.BytesIO()
    pq.write_table(pa.table({"configuration": ["navion"] * 5, "value": [float(i) for i in range(5)]}), buf,
                   row_group_size=2)
    source = ParquetSource(buf, 2)
    once = [c.table.column("value").to_pylist() for c in source.chunks()]
    assert once == [c.table.column("value").to_pylist() for c in source.chunks()] == [[0.0, 1.0], [2.0, 3.0], [4.0]]


@pytest.mark.parametrize("on_conflict", ["reject", "replace"])
def test_a_refused_csv_is_checked_again_from_its_first_row(seeded: Engine, on_conflict: str) -> None:
    """A direct write that meets an error is redone on the staging table: the rewound stream gives every row."""
    bad = CSV.replace(b"Cm_q,0.37,40,0,40.5", b"Cm_q,0.37,40,0,x")
    report = ingest_file(io.BytesIO(bad), "bad.csv", IngestOptions(on_conflict=on_conflict))  # type: ignore[arg-type]
    assert report.status == "rejected" and report.rows_total == 50
    assert [(e["line"], e["column"], e["value"], e["message"]) for e in report.errors] == [
        (43, "value", "x", "not a number")]
