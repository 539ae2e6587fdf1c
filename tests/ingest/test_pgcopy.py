"""Binary COPY data built with numpy: one row checked byte by byte against the format, and thousands read back by
the PostgreSQL server itself, every value bit for bit."""

from __future__ import annotations

import math
from datetime import UTC, datetime

import numpy as np
import pyarrow as pa
import pytest
from sqlalchemy import Engine, text

from app.ingest import pgcopy
from tests.helpers.db import PG_URL


def _postgres(engine: Engine) -> Engine:
    if engine.dialect.name != "postgresql":
        pytest.skip("binary COPY is PostgreSQL's")
    return engine


def test_layout_of_one_row_by_hand() -> None:
    """One row against the format as the PostgreSQL docs spell it, byte by byte."""
    data = pgcopy.encode(pa.table({"a": pa.array([7], pa.int64()), "s": ["Cm_q"], "x": pa.array([None], pa.float64()),
                                   "y": [0.5]}), {"a": "int4", "s": "text", "x": "float8", "y": "float8"})
    row = (4).to_bytes(2, "big") + (4).to_bytes(4, "big") + (7).to_bytes(4, "big") + (4).to_bytes(4, "big") + b"Cm_q" \
        + (-1).to_bytes(4, "big", signed=True) + (8).to_bytes(4, "big") + bytes.fromhex("3fe0000000000000")
    assert data == b"PGCOPY\n\xff\r\n\x00" + bytes(8) + row + b"\xff\xff"
    with pytest.raises(ValueError, match="NULL"):
        pgcopy.encode(pa.table({"s": pa.array(["a", None])}), {"s": "text"})


@pytest.mark.skipif(not PG_URL, reason="STABDB_TEST_POSTGRES_URL not set")
def test_every_value_null_and_string_length_round_trips(engine: Engine) -> None:
    eng = _postgres(engine)
    rng = np.random.default_rng(3)
    n = 5000
    special = [0.0, -0.0, 5e-324, -1.7976931348623157e308, 0.1, 1 / 3, math.pi * 1e-300]
    floats = np.concatenate([special, rng.standard_normal(n - len(special)) * 10.0 ** rng.integers(-30, 30, n - len(special))])
    maybe = pa.array(floats[::-1].copy(), mask=rng.random(n) < 0.3)
    names = ["CL", "Cm_q", "Cl_alphadot", "Cn_beta", "Cé_δ", ""]  # lengths 0-11 bytes, non-ASCII too
    table = pa.table({
        "line": pa.array(np.arange(n, dtype=np.int64) + 2**40),
        "ident": pa.array(rng.integers(-2**31, 2**31 - 1, n)),
        "name": pa.array([names[i % len(names)] for i in range(n)]),
        "x": pa.array(floats),
        "y": maybe,
        "stamp": pa.array(np.full(n, pgcopy.timestamptz(datetime(2026, 12, 14, 2, 3, 4, 567891, tzinfo=UTC)))),
    })
    kinds = {"line": "int8", "ident": "int4", "name": "text", "x": "float8", "y": "float8", "stamp": "int8"}
    data = pgcopy.encode(table, kinds)
    with eng.connect() as conn:
        conn.execute(text("CREATE TEMPORARY TABLE copy_check (line BIGINT, ident INTEGER, name VARCHAR(64), "
                          "x DOUBLE PRECISION, y DOUBLE PRECISION, stamp TIMESTAMPTZ)"))
        raw = conn.connection.driver_connection
        with raw.cursor() as cur, cur.copy("COPY copy_check (line, ident, name, x, y, stamp) FROM STDIN (FORMAT binary)") as cp:
            cp.write(data)
        rows = conn.execute(text("SELECT line, ident, name, x, y, stamp FROM copy_check ORDER BY line")).all()
        conn.rollback()
    assert len(rows) == n
    ys = maybe.to_pylist()
    for i, r in enumerate(rows):
        assert r.line == 2**40 + i and r.ident == int(table["ident"][i].as_py()) and r.name == names[i % len(names)]
        assert r.x.hex() == float(floats[i]).hex()  # bit for bit, -0.0 and subnormals included
        assert (r.y is None) if ys[i] is None else r.y.hex() == ys[i].hex()
        assert r.stamp == datetime(2026, 12, 14, 2, 3, 4, 567891, tzinfo=UTC)
