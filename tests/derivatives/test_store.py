"""The store's guarantees: uniqueness over the full index, and a curve read as one series and one range scan."""

from __future__ import annotations

import pytest
from sqlalchemy import Engine, insert, select, text
from sqlalchemy.exc import IntegrityError

from app.configurations.models import Configuration
from app.derivatives.models import (
    CONDITION_FIELDS,
    INDEX_FIELDS,
    OPTIONAL_INDEX,
    SERIES_KEY,
    DerivativeValue,
    IngestBatch,
    ValueSeries,
    absent,
)
from app.sources.models import Source
from tests.helpers.api import insert_values


def _setup(engine: Engine) -> tuple[int, int, int]:
    with engine.begin() as conn:
        cid = conn.execute(insert(Configuration).values(
            slug="c", name="c", vehicle_kind="aircraft", description="", s_ref=1, b_ref=1, c_ref=1, mrp_datum="",
            created_at=text("CURRENT_TIMESTAMP"), updated_at=text("CURRENT_TIMESTAMP")).returning(Configuration.id)).scalar_one()
        sid = conn.execute(insert(Source).values(
            slug="s", kind="measured", name="s", facility="", method="", citation="", date="", notes="",
            created_at=text("CURRENT_TIMESTAMP")).returning(Source.id)).scalar_one()
        bid = conn.execute(insert(IngestBatch).values(
            file_name="f", sha256="0" * 64, kind="csv", status="committed", on_conflict="reject", rows_total=0,
            rows_inserted=0, rows_replaced=0, rows_skipped=0, created_by="", notes="",
            created_at=text("CURRENT_TIMESTAMP")).returning(IngestBatch.id)).scalar_one()
    return cid, sid, bid


def _row(cid: int, sid: int, bid: int, **kw: object) -> dict[str, object]:
    row: dict[str, object] = dict(configuration_id=cid, source_id=sid, coefficient="Cm_q", mach=0.7, alpha_deg=10.0,
                                  beta_deg=0.0, axes="body", value=-5.0, batch_id=bid)
    row.update(kw)
    return row


def test_same_full_index_twice_is_refused_even_with_nulls(engine: Engine) -> None:
    cid, sid, bid = _setup(engine)
    with engine.begin() as conn:
        insert_values(conn, [_row(cid, sid, bid)])
    with pytest.raises(IntegrityError), engine.begin() as conn:
        insert_values(conn, [_row(cid, sid, bid, value=-6.0)])


def test_values_differing_in_any_index_field_coexist(engine: Engine) -> None:
    cid, sid, bid = _setup(engine)
    variants = [{}, {"offset_x": 3.0}, {"offset_y": 1.5}, {"offset_z": 0.1}, {"delta_deg": 0.0}, {"k": 0.09},
                {"amplitude_deg": 1.0}, {"reynolds": 1.6e6}, {"alpha_deg": 11.0}, {"beta_deg": 5.0}, {"mach": 0.25},
                {"coefficient": "Cm_alpha"}]
    with engine.begin() as conn:
        insert_values(conn, [_row(cid, sid, bid, **v) for v in variants])
        assert conn.execute(text("SELECT count(*) FROM derivative_value")).scalar_one() == len(variants)


def _curve_sql(engine: Engine) -> str:
    """A curve as the query API reads it: the series by its key, then its values in α order."""
    dv, vs = DerivativeValue, ValueSeries
    stmt = (select(dv.alpha_deg, dv.value).join_from(vs, dv, dv.series_id == vs.id).where(
        vs.configuration_id == 1, vs.coefficient == "Cm_q", vs.mach == 0.7, vs.beta_deg == 5.0,
        absent(vs.offset_x), absent(vs.offset_y), absent(vs.offset_z))
        .order_by(vs.source_id, dv.alpha_deg))
    return str(stmt.compile(engine, compile_kwargs={"literal_binds": True}))


def test_curve_query_is_one_series_lookup_and_one_range_scan(engine: Engine) -> None:
    cid, sid, bid = _setup(engine)
    rows = [_row(cid, sid, bid, coefficient=c, mach=m, beta_deg=b, alpha_deg=float(a))
            for c in ("Cm_q", "Cn_r", "Cl_p") for m in (0.25, 0.7) for b in (-5.0, 0.0, 5.0) for a in range(0, 41)]
    with engine.begin() as conn:
        insert_values(conn, rows)
        assert conn.execute(text("SELECT count(*) FROM value_series")).scalar_one() == 3 * 2 * 3
        if engine.dialect.name == "postgresql":
            conn.exec_driver_sql("ANALYZE derivative_value, value_series")
    sql = _curve_sql(engine).replace("configuration_id = 1", f"configuration_id = {cid}")
    with engine.connect() as conn:
        if engine.dialect.name == "sqlite":
            plan = " | ".join(r[-1] for r in conn.exec_driver_sql("EXPLAIN QUERY PLAN " + sql))
            assert "USING INDEX uq_value_series_key" in plan, plan
            assert "USING INDEX uq_derivative_value_point" in plan, plan
            # rows come out in source order; only the α order within each series is sorted ("RIGHT PART")
            assert "TEMP B-TREE FOR ORDER BY" not in plan, plan
            assert "SCAN" not in plan.replace("SEARCH", ""), plan
        else:
            # With so few rows PostgreSQL may prefer a bitmap or sequential scan; with those off it must still
            # find the series by its key and read its values from the (series, α) index
            conn.exec_driver_sql("SET enable_seqscan = off")
            conn.exec_driver_sql("SET enable_bitmapscan = off")
            plan = "\n".join(r[0] for r in conn.exec_driver_sql("EXPLAIN " + sql))
            assert "uq_value_series_key" in plan, plan
            assert "uq_derivative_value_point" in plan, plan
            assert "Seq Scan" not in plan, plan
            cond = next(line for line in plan.splitlines() if "Index Cond" in line and "coefficient" in line)
            for col in ("configuration_id", "coefficient", "mach", "beta_deg", "offset_x", "offset_y", "offset_z"):
                assert col in cond, (col, cond)
        got = conn.exec_driver_sql(sql).all()
    assert [a for a, _ in got] == [float(a) for a in range(41)]


def test_the_index_field_lists_are_the_models_columns() -> None:
    """The one list of index fields every reader and writer uses is the value table's key: a series is every index
    field but α, each a column of both tables, nullable exactly when optional."""
    values, series = DerivativeValue.__table__.columns, ValueSeries.__table__.columns
    assert set(INDEX_FIELDS) == set(SERIES_KEY) | {"alpha_deg"} and len(set(INDEX_FIELDS)) == len(INDEX_FIELDS)
    assert set(CONDITION_FIELDS) == set(INDEX_FIELDS) - {"configuration_id", "source_id", "coefficient"}
    for name in INDEX_FIELDS:
        assert values[name].nullable is (name in OPTIONAL_INDEX), name
    for name in SERIES_KEY:
        assert series[name].nullable is (name in OPTIONAL_INDEX), name
