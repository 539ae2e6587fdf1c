"""The store's lookup reads only what it interpolates, and answers exactly as interpolating over everything stored.

A formation grid with holes (Mach × β × offset x/y/z × α, some α-sweeps missing, sweeps of different α ranges) is
written through the ingest on both engines. The reference is the pure interpolation over *every* stored point of the
coefficient and source, read with a plain SELECT: the lookup, which reads only the bracketing points, must give the
same value from the same points, or refuse (naming a dimension the condition is outside); and it reads no row
it does not use.
"""

from __future__ import annotations

import itertools
import math
import os
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sqlalchemy import Engine, event, select
from sqlalchemy.orm import Session

from app.configurations.schemas import ConfigurationIn
from app.configurations.service import add_configuration
from app.derivatives.lookup import Condition, lookup, resolve_sources
from app.derivatives.models import IN_SERIES, DerivativeValue, ValueSeries
from app.dynamics.interpolate import OutOfRange, Point, interpolate
from app.ingest.options import IngestOptions
from app.ingest.service import ingest_rows
from app.sources.schemas import SourceIn
from app.sources.service import add_source

MACHS, BETAS = (0.3, 0.6, 0.9), (-4.0, 0.0, 4.0)
OX, OY, OZ = (-2.0, 0.0, 3.0), (1.0, 2.0), (0.0, 0.5)
COEFS = ("Cm_q", "Cl_p")


def _value(coef: str, m: float, b: float, x: float, y: float, z: float, a: float) -> float:
    return (1.0 if coef == "Cm_q" else -0.4) * (1 + m * m) + 0.03 * b + 0.1 * x * y - z * a / 7 + math.sin(a / 5)


def _grid(holes: bool = True) -> list[dict[str, Any]]:
    rows = []
    for n, (coef, m, b, x, y, z) in enumerate(itertools.product(COEFS, MACHS, BETAS, OX, OY, OZ)):
        if holes and n % 7 == 3:
            continue  # a missing sweep: the grid is not full
        alphas = (-4.0, 0.0, 4.0, 8.0, 12.0) if n % 5 else (0.0, 6.0, 10.0)  # sweeps of different breakpoints
        rows += [{"configuration": "wing-pair", "source": "formation-cfd", "coefficient": coef, "mach": m,
                  "alpha_deg": a, "beta_deg": b, "offset_x": x, "offset_y": y, "offset_z": z,
                  "value": _value(coef, m, b, x, y, z, a), "uncertainty": 0.01} for a in alphas]
    return rows


def _store(engine: Engine, rows: list[dict[str, Any]]) -> Engine:
    with engine.begin() as conn:
        add_configuration(conn, ConfigurationIn(slug="wing-pair", name="two flying wings", vehicle_kind="flying_wing",
                                                s_ref=0.77, b_ref=1.53, c_ref=0.48))
        add_source(conn, SourceIn(slug="formation-cfd", kind="cfd", name="formation CFD"))
    report = ingest_rows(rows, "formation.json", IngestOptions())
    assert report.status == "committed", report.message
    return engine


@pytest.fixture
def formation(engine: Engine) -> Engine:
    return _store(engine, _grid())


@pytest.fixture
def full_formation(engine: Engine) -> Engine:
    return _store(engine, _grid(holes=False))


def _everything(db: Session, coef: str) -> list[Point]:
    """Every stored point of the coefficient: the reference's input."""
    dv, vs = DerivativeValue, ValueSeries
    rows = db.execute(select(vs.mach, vs.beta_deg, vs.offset_x, vs.offset_y, vs.offset_z, dv.alpha_deg, dv.value,
                             dv.uncertainty, dv.id).join_from(vs, dv, IN_SERIES).where(vs.coefficient == coef)).all()
    return [Point(tuple(r[:6]), r.value, r.uncertainty, {"id": r.id}) for r in rows]


conditions = st.tuples(st.floats(0.2, 1.0), st.floats(-5.0, 5.0), st.sampled_from([*OX, -1.0, 1.5, 3.5]),
                       st.sampled_from([*OY, 1.25, 0.5]), st.sampled_from([*OZ, 0.2]),
                       st.one_of(st.sampled_from([-4.0, 0.0, 6.0, 12.0]), st.floats(-6.0, 14.0)), st.booleans())


@settings(max_examples=int(os.environ.get("LOOKUP_EXAMPLES", "40")), deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(conditions)
def test_the_lookup_answers_as_interpolating_over_everything_stored(formation: Engine, c: tuple[Any, ...]) -> None:
    m, b, x, y, z, a, nearest = c
    with Session(formation) as db:
        cfg = db.scalar(select(ValueSeries.configuration_id).limit(1))
        assert cfg is not None
        res = lookup(db, cfg, list(COEFS), resolve_sources(db, None), Condition(m, a, b, (x, y, z)), nearest)
        for coef in COEFS:
            try:
                want = interpolate(_everything(db, coef), (m, b, x, y, z, a), nearest=nearest)
            except OutOfRange:
                # refused as well, for a true reason: the first dimension it finds uncovered (the reference,
                # depth first, may meet another uncovered one first)
                [(slug, why)] = res.not_covered[coef]
                assert coef not in res.found and slug == "formation-cfd" and " is outside the stored data (" in why
                dim = why.split(" = ")[0]
                assert dim in ("mach", "beta_deg", "offset_x", "offset_y", "offset_z", "alpha_deg"), why
                continue
            got = res.found[coef].result
            assert math.isclose(got.value, want.value, rel_tol=1e-12, abs_tol=1e-12), coef
            assert got.extrapolated == want.extrapolated
            assert sorted(p.ref["id"] for p, _ in got.used) == sorted(p.ref["id"] for p, _ in want.used)  # type: ignore[index]
        # only the points it used were read: the bracketing α of the bracketing sweeps, nothing else
        used = sum(len(f.result.used) for f in res.found.values())
        assert res.rows_read == used or res.not_covered


def test_a_formation_lookup_reads_its_few_points_in_one_query(full_formation: Engine) -> None:
    """Off-grid in every dimension: 2 Mach × 2 β × 2 × 2 × 2 offsets = 32 sweeps, 2 α each, for each coefficient;
    with the sweep catalogue cached, every coefficient's points come in one query."""
    with Session(full_formation) as db:
        cfg = db.scalar(select(ValueSeries.configuration_id).limit(1))
        assert cfg is not None
        sources = resolve_sources(db, None)
        lookup(db, cfg, list(COEFS), sources, Condition(0.45, 1.0, 1.5, (-1.0, 1.25, 0.2)))  # warms the catalogue
        statements: list[str] = []

        def count(*args: Any) -> None:
            statements.append(args[2])

        event.listen(full_formation, "before_cursor_execute", count)
        try:
            with Session(full_formation) as fresh:  # a new connection, which the listener sees
                res = lookup(fresh, cfg, list(COEFS), sources, Condition(0.5, 2.0, -1.0, (1.5, 1.5, 0.2)))
        finally:
            event.remove(full_formation, "before_cursor_execute", count)
    value_queries = [q for q in statements if "derivative_value" in q]
    assert len(value_queries) == 1, statements
    stored = len(_grid(holes=False))
    for coef in COEFS:
        assert len(res.found[coef].result.used) == 64  # 32 sweeps × 2 α: off-grid everywhere
    assert res.rows_read == sum(len(f.result.used) for f in res.found.values()) == 128 < stored
