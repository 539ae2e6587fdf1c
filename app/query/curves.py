"""Curves straight from the store: one series per (source, coefficient) along α, Mach, β or an offset, in the units
and axes asked (rotated at each point's α: docs/conventions.md, Non-dimensional derivatives)."""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from operator import itemgetter
from typing import Any

import pydantic_core
from sqlalchemy import bindparam, literal, or_, select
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
from app.query.schemas import CurvePoint, CurvesOut, NearMiss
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
# attributes cost more than the query itself (docs/benchmarks_history.md, Session 10,
# "Curves as plain columns")
_POINT_COLUMNS = ("source_id", "coefficient", "axes", "value", "uncertainty", "batch_id", *CONDITION_FIELDS)
_N_HEAD = 6
# the tables' own columns, not the ORM attributes: a cached statement built from annotated attributes is matched
# to its compiled form column by column on every call (docs/benchmarks_history.md, Session 10, "Curves as plain columns")
_DV, _VS = DerivativeValue.__table__.c, ValueSeries.__table__.c
# the last column: the series holds at every Mach (migration 0010)
_SELECT_POINTS = select(*(_DV[c] for c in _POINT_COLUMNS), _VS.mach_independent).join_from(
    DerivativeValue.__table__, ValueSeries.__table__, _DV.series_id == _VS.id)


# one statement per shape of query (the x variable, which fields are fixed, filtered or absent), its values bound
# at execution: building the WHERE clause and its cache key anew cost more than running it
# (docs/benchmarks_history.md, Session 18, "Per-request overhead")
_STATEMENTS: dict[tuple[Any, ...], Any] = {}


def _statement(shape: tuple[Any, ...]) -> Any:
    stmt = _STATEMENTS.get(shape)
    if stmt is not None:
        return stmt
    x, by_source, fixed_dims, clean, offsets = shape
    dv, vs, col = _DV, _VS, filter_column
    stmt = _SELECT_POINTS.where(vs.configuration_id == bindparam("config_id"),
                                vs.coefficient.in_(bindparam("names", expanding=True)))
    if by_source:
        stmt = stmt.where(vs.source_id.in_(bindparam("source_ids", expanding=True)))
    for dim in fixed_dims:
        # a Mach-independent table answers at every Mach
        stmt = stmt.where(or_(col(dim) == bindparam(dim), _VS.mach_independent) if dim == "mach"
                          else col(dim) == bindparam(dim))
    delta = col("delta_deg")
    stmt = stmt.where(absent_or(delta, literal(0.0)) if clean else delta == bindparam("delta_deg"))
    for comp, how in zip(("offset_x", "offset_y", "offset_z"), offsets, strict=True):
        stmt = stmt.where(present(col(comp)) if how == "x" else absent(col(comp)) if how == "absent"
                          else col(comp) == bindparam(comp))
    stmt = stmt.order_by(dv.source_id, dv.coefficient, col(x), dv.id)
    _STATEMENTS[shape] = stmt
    return stmt


# a point's condition fields in the order CurvePoint declares them (extras after), as its serialisation orders them
_COND_ORDER = (*(f for f in CurvePoint.model_fields if f in CONDITION_FIELDS),
               *(f for f in CONDITION_FIELDS if f not in CurvePoint.model_fields))
_cond_values = itemgetter(*(1 + CONDITION_FIELDS.index(f) for f in _COND_ORDER))  # from a (source, *condition) key
_POINT_KEYS = ("value", "uncertainty", "batch", *_COND_ORDER, "note")


def _fetch_curves(db: Session, q: CurveQuery, names: set[str]) -> tuple[Any, Sequence[Any], dict[int, Source]]:
    """The stored points of the curves asked: rows of ``_POINT_COLUMNS``, ordered by source, coefficient and x."""
    config = configuration_ref(db, q.configuration)
    all_sources = {s.id: s for s in lookup_sources(db)}
    params: dict[str, Any] = {"config_id": config.id, "names": sorted(names)}
    if q.sources:
        by_slug = {s.slug: s for s in all_sources.values()}
        missing = [s for s in q.sources if s not in by_slug]
        if missing:
            raise NotFound(f"unknown source '{missing[0]}'",
                           [{"field": "source", "value": missing[0], "message": "no such source"}])
        params["source_ids"] = [by_slug[s].id for s in q.sources]
    fixed = {"mach": q.mach, "beta_deg": q.beta_deg, "alpha_deg": q.alpha_deg}
    for dim, val in fixed.items():
        if dim == q.x:
            continue
        if val is None:
            raise Invalid.at(dim, None, f"required when x = {q.x}")
        params[dim] = val
    if q.delta_deg is not None:
        params["delta_deg"] = q.delta_deg
    offsets = []
    for comp, val in zip(("offset_x", "offset_y", "offset_z"), q.offset, strict=True):
        if comp == q.x:
            offsets.append("x")
        elif val is None:
            if q.x.startswith("offset_"):
                raise Invalid.at(comp, None, f"required when x = {q.x} (the other offset components are held fixed)")
            offsets.append("absent")
        else:
            offsets.append("value")
            params[comp] = val
    shape = (q.x, bool(q.sources), tuple(d for d in fixed if d != q.x), q.delta_deg is None, tuple(offsets))
    # through the Core connection: the ORM's execution context costs time on every call and maps nothing here
    rows = db.connection().execute(_statement(shape), params).all()
    return config, rows, all_sources


def curves(db: Session, q: CurveQuery) -> CurvesOut:
    """One series per (source, coefficient) with every stored point of the curve, in the units and axes asked."""
    return CurvesOut.model_validate(_curves_data(db, q))


def _curves_data(db: Session, q: CurveQuery) -> dict[str, Any]:
    """``curves``' answer as plain data in the shape and field order of ``CurvesOut``: the JSON answer is
    serialised from it directly, without building a model per point first (docs/benchmarks_history.md, Session 18)."""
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
    # (source, condition) -> coefficient -> its row: the rows of one index point (a later row of a key wins)
    groups: dict[tuple[Any, ...], dict[str, Any]] = {}
    stored_axes: dict[tuple[int, str], set[str]] = defaultdict(set)
    mach_at = 1 + CONDITION_FIELDS.index("mach")
    at_mach = q.x != "mach"
    for r in rows:
        key = r[:1] + r[_N_HEAD:-1]
        if r[-1] and at_mach:  # Mach-independent: the point stands at the Mach asked, not at its key's 0
            key = (*key[:mach_at], q.mach, *key[mach_at + 1:])
        by_name = groups.get(key)
        if by_name is None:
            groups[key] = by_name = {}
        by_name[r[1]] = r
        stored_axes[(r[0], r[1])].add(r[2])
    alpha_at = 1 + CONDITION_FIELDS.index("alpha_deg")
    # plain dicts, validated once as a whole at the end: one pydantic call instead of one per point and series
    series: dict[tuple[int, str], list[dict[str, Any]]] = defaultdict(list)
    for key, by_name in groups.items():
        cond = _cond_values(key)
        for name in q.coefficients:
            r = by_name.get(name)
            if r is None:
                continue
            axes, value, unc, batch = r[2:_N_HEAD]
            note = None
            if q.axes != "stored" and axes != q.axes:
                alpha = key[alpha_at]
                closure = {n: by_name[n][3] for n in _partners(name) if n in by_name}
                missing = sorted(_partners(name) - set(closure))
                rot = (stability_to_body if q.axes == "body" else body_to_stability)(closure, alpha * DEG)
                value = rot.get(name, 0.0)
                unc = None if len(closure) > 1 else unc
                note = f"rotated from {axes} axes at α = {alpha:g}°" + (
                    f"; {', '.join(missing)} not stored, taken as zero" if missing else "")
            if name in per_deg:
                value *= DEG
                unc = None if unc is None else unc * DEG
            series[(key[0], name)].append(dict(zip(_POINT_KEYS, (value, unc, batch, *cond, note), strict=True)))
    out = []
    for (sid, name), pts in sorted(series.items(), key=lambda kv: (sources[kv[0][0]].slug, kv[0][1])):
        src = sources[sid]
        pts.sort(key=itemgetter(q.x))
        c = registry.REGISTRY[name]
        units = "absolute" if c.family == Family.absolute else (q.units if name in registry.angle_unit_names() else "per_unit")
        kinds = stored_axes[(sid, name)]
        axes = q.axes if q.axes != "stored" else (next(iter(kinds)) if len(kinds) == 1 else "mixed")
        out.append({"source": src.slug, "kind": src.kind, "coefficient": name, "axes": axes, "units": units,
                    "points": pts})
    fixed = {"mach": q.mach, "beta_deg": q.beta_deg, "alpha_deg": q.alpha_deg,
             "offset_x": q.offset[0], "offset_y": q.offset[1], "offset_z": q.offset[2]}
    fixed.pop(q.x, None)
    if q.x == "alpha_deg":
        fixed.pop("alpha_deg", None)
    near = _near_misses(db, config.id, names, sources, fixed, q.sources) if not out else []
    return {"configuration": config.slug, "x": q.x, "fixed": fixed, "series": out, "nearest": near}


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
        if fmt == "json":  # the same bytes as CurvesOut's model_dump_json (tests/query/test_curves_json.py)
            return pydantic_core.to_json(_curves_data(db, q), inf_nan_mode="null")
        return files.encode(curves(db, q), fmt)

    return read_cache.cached(db, ("curves", q, fmt), compute)
