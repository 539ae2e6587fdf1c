"""Curves straight from the store: one series per (source, coefficient) along α, Mach, β or an offset, in the units
and axes asked (rotated at each point's α: docs/conventions.md, Non-dimensional derivatives)."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from sqlalchemy import literal, or_, select
from sqlalchemy.orm import Session

from app import read_cache, registry
from app.configurations.service import configuration_ref
from app.derivatives.lookup import all_sources as lookup_sources
from app.derivatives.models import (
    CONDITION_FIELDS,
    DerivativeValue,
    ValueSeries,
    absent,
    absent_or,
    filter_column,
    present,
)
from app.dynamics.axes import body_to_stability, split_name, stability_to_body
from app.errors import Invalid, NotFound
from app.query import files
from app.query.schemas import CurvePoint, CurvesOut, NearMiss, Series
from app.registry import Family
from app.sources.models import Source
from app.units import DEG


def known(name: str, field: str = "coefficient") -> registry.Coefficient:
    c = registry.get(name)
    if c is None:
        hint = registry.suggest(name)
        raise Invalid.at(field, name, "not a canonical name" + (f"; did you mean {hint!r}?" if hint else ""))
    return c


@dataclass(frozen=True)
class CurveQuery:
    configuration: str
    coefficients: tuple[str, ...]
    mach: float | None
    beta_deg: float
    alpha_deg: float | None
    offset: tuple[float | None, float | None, float | None]
    sources: tuple[str, ...] | None
    x: str = "alpha_deg"
    units: str = "per_rad"
    axes: str = "stored"
    delta_deg: float | None = None  # control deflection [deg]; None: the clean configuration (δ absent or 0)


def _partners(name: str) -> set[str]:
    """Names a body↔stability rotation of ``name`` needs at the same index (docs/conventions.md, Non-dimensional derivatives)."""
    coef, var = split_name(name)
    rows = {"Cl", "Cn"} if coef in ("Cl", "Cn") else {coef}
    cols: set[str | None] = {"p", "r"} if var in ("p", "r") else {var}
    return {r if v is None else f"{r}_{v}" for r in rows for v in cols}


# what a curve point needs, read as plain columns in this order: loading ORM objects for 41 rows and reading their
# attributes cost more than the query itself (docs/benchmarks.md, Session 10, "Curves as plain columns")
_POINT_COLUMNS = ("source_id", "coefficient", "axes", "value", "uncertainty", "batch_id", *CONDITION_FIELDS)
_N_HEAD = 6
# the tables' own columns, not the ORM attributes: a cached statement built from annotated attributes is matched
# to its compiled form column by column on every call (~0.4 ms for this select)
_DV, _VS = DerivativeValue.__table__.c, ValueSeries.__table__.c
# the last column: the series holds at every Mach (migration 0010)
_SELECT_POINTS = select(*(_DV[c] for c in _POINT_COLUMNS), _VS.mach_independent).join_from(
    DerivativeValue.__table__, ValueSeries.__table__, _DV.series_id == _VS.id)


def _fetch_curves(db: Session, q: CurveQuery, names: set[str]) -> tuple[Any, Sequence[Any], dict[int, Source]]:
    """The stored points of the curves asked: rows of ``_POINT_COLUMNS``, ordered by source, coefficient and x."""
    config = configuration_ref(db, q.configuration)
    all_sources = {s.id: s for s in lookup_sources(db)}
    dv, vs, col = _DV, _VS, filter_column
    stmt = _SELECT_POINTS.where(vs.configuration_id == config.id, vs.coefficient.in_(sorted(names)))
    if q.sources:
        by_slug = {s.slug: s for s in all_sources.values()}
        missing = [s for s in q.sources if s not in by_slug]
        if missing:
            raise NotFound(f"unknown source '{missing[0]}'",
                           [{"field": "source", "value": missing[0], "message": "no such source"}])
        stmt = stmt.where(vs.source_id.in_([by_slug[s].id for s in q.sources]))
    fixed = {"mach": q.mach, "beta_deg": q.beta_deg, "alpha_deg": q.alpha_deg}
    for dim, val in fixed.items():
        if dim == q.x:
            continue
        if val is None:
            raise Invalid.at(dim, None, f"required when x = {q.x}")
        # a Mach-independent table answers at every Mach
        stmt = stmt.where(or_(col(dim) == val, _VS.mach_independent) if dim == "mach" else col(dim) == val)
    delta = col("delta_deg")
    stmt = stmt.where(absent_or(delta, literal(0.0)) if q.delta_deg is None else delta == q.delta_deg)
    for comp, val in zip(("offset_x", "offset_y", "offset_z"), q.offset, strict=True):
        if comp == q.x:
            stmt = stmt.where(present(col(comp)))
        elif val is None:
            if q.x.startswith("offset_"):
                raise Invalid.at(comp, None, f"required when x = {q.x} (the other offset components are held fixed)")
            stmt = stmt.where(absent(col(comp)))
        else:
            stmt = stmt.where(col(comp) == val)
    # through the Core connection: the ORM's execution context costs ~0.3 ms a call and maps nothing here
    rows = db.connection().execute(stmt.order_by(dv.source_id, dv.coefficient, col(q.x), dv.id)).all()
    return config, rows, all_sources


def curves(db: Session, q: CurveQuery) -> CurvesOut:
    """One series per (source, coefficient) with every stored point of the curve, in the units and axes asked."""
    for name in q.coefficients:
        c = known(name)
        if q.axes != "stored" and c.family == Family.combined:
            raise Invalid.at("axes", q.axes, f"{name} is a combined form; rotate its parts instead")
    names = set(q.coefficients)
    if q.axes != "stored":
        for name in q.coefficients:
            names |= _partners(name)
    config, rows, sources = _fetch_curves(db, q, names)
    per_deg = registry.angle_unit_names() if q.units == "per_deg" else frozenset()
    # (source, condition) -> coefficient -> (axes, value, uncertainty, batch): the rows of one index point
    groups: dict[tuple[Any, ...], dict[str, tuple[Any, ...]]] = defaultdict(dict)
    stored_axes: dict[tuple[int, str], set[str]] = defaultdict(set)
    mach_at = _N_HEAD + CONDITION_FIELDS.index("mach")
    for r in rows:
        cond_of = list(r[_N_HEAD:-1])
        if r[-1] and q.x != "mach":  # Mach-independent: the point stands at the Mach asked, not at its key's 0
            cond_of[mach_at - _N_HEAD] = q.mach
        groups[(r[0], *cond_of)][r[1]] = r[2:_N_HEAD]
        stored_axes[(r[0], r[1])].add(r[2])
    alpha_at = CONDITION_FIELDS.index("alpha_deg")
    series: dict[tuple[int, str], list[CurvePoint]] = defaultdict(list)
    for key, by_name in groups.items():
        cond = dict(zip(CONDITION_FIELDS, key[1:], strict=True))
        for name in q.coefficients:
            if name not in by_name:
                continue
            axes, value, unc, batch = by_name[name]
            note = None
            if q.axes != "stored" and axes != q.axes:
                alpha = key[1 + alpha_at]
                closure = {n: by_name[n][1] for n in _partners(name) if n in by_name}
                missing = sorted(_partners(name) - set(closure))
                rot = (stability_to_body if q.axes == "body" else body_to_stability)(closure, alpha * DEG)
                value = rot.get(name, 0.0)
                unc = None if len(closure) > 1 else unc
                note = f"rotated from {axes} axes at α = {alpha:g}°" + (
                    f"; {', '.join(missing)} not stored, taken as zero" if missing else "")
            if name in per_deg:
                value *= DEG
                unc = None if unc is None else unc * DEG
            series[(key[0], name)].append(CurvePoint(value=value, uncertainty=unc, batch=batch, note=note, **cond))
    out = []
    for (sid, name), pts in sorted(series.items(), key=lambda kv: (sources[kv[0][0]].slug, kv[0][1])):
        src = sources[sid]
        pts.sort(key=lambda p: getattr(p, q.x))
        c = registry.REGISTRY[name]
        units = "absolute" if c.family == Family.absolute else (q.units if name in registry.angle_unit_names() else "per_unit")
        kinds = stored_axes[(sid, name)]
        axes = q.axes if q.axes != "stored" else (next(iter(kinds)) if len(kinds) == 1 else "mixed")
        out.append(Series(source=src.slug, kind=src.kind, coefficient=name, axes=axes, units=units, points=pts))
    fixed = {"mach": q.mach, "beta_deg": q.beta_deg, "alpha_deg": q.alpha_deg,
             "offset_x": q.offset[0], "offset_y": q.offset[1], "offset_z": q.offset[2]}
    fixed.pop(q.x, None)
    if q.x == "alpha_deg":
        fixed.pop("alpha_deg", None)
    near = _near_misses(db, config.id, names, sources, fixed, q.sources) if not out else []
    return CurvesOut(configuration=config.slug, x=q.x, fixed=fixed, series=out, nearest=near)  # type: ignore[arg-type]


def _near_misses(db: Session, config_id: int, names: set[str], sources: dict[int, Source],
                 fixed: dict[str, float | None], only: tuple[str, ...] | None) -> list[NearMiss]:
    """For an empty curve: per source of these coefficients, each fixed index value it does not store and the (at
    most 3) stored values nearest to it. One grouped query per index field; only run when nothing matched."""
    vs, dv = _VS, _DV
    wanted = {s.id for s in sources.values() if only is None or s.slug in only}
    out: list[NearMiss] = []
    for field, asked in fixed.items():
        cols = dv if field == "alpha_deg" else vs  # α is a value's index, the others its series'
        stmt = (select(cols.source_id, cols[field]).distinct()
                .where(cols.configuration_id == config_id, cols.coefficient.in_(sorted(names)),
                       cols.source_id.in_(wanted)))
        if field == "mach":
            stmt = stmt.where(vs.mach_independent.is_(False))  # a Mach-independent table is no near miss
        by_source: dict[int, list[float]] = defaultdict(list)
        for sid, value in db.connection().execute(stmt):
            if value is not None:
                by_source[sid].append(float(value))
        for sid, values in sorted(by_source.items(), key=lambda kv: sources[kv[0]].slug):
            if asked is not None and asked in values:
                continue
            key = (lambda v: abs(v - asked)) if asked is not None else abs  # noqa: B023 (used at once)
            out.append(NearMiss(source=sources[sid].slug, field=field, asked=asked,
                                stored=sorted(values, key=key)[:3]))
    return out


def curves_cached(db: Session, q: CurveQuery, fmt: str) -> bytes:
    """The curves answer serialised as ``fmt`` (json, csv, parquet or mat: MATLAB v5), from the per-process cache
    while the store version is unchanged."""
    def compute() -> bytes:
        result = curves(db, q)
        return files.encode(result, fmt)

    return read_cache.cached(db, ("curves", q, fmt), compute)
