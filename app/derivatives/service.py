"""Reading stored values; writing goes through app.ingest (one path for every write)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from sqlalchemy import Select, func, select
from sqlalchemy.orm import Session

from app import registry
from app.configurations.models import Configuration
from app.configurations.service import configuration_ref
from app.derivatives.lookup import Condition, points_used, resolve_sources, single_value
from app.derivatives.models import CONDITION_FIELDS, IN_SERIES, DerivativeValue, ValueSeries, absent, filter_column, present
from app.derivatives.schemas import CoefficientOut, DerivativeOut, DerivativePage, InterpolatedOut, PartOut, PointUsed
from app.errors import Invalid, NotFound
from app.sources.models import Source


@dataclass
class DerivativeFilter:
    configuration: str | None = None
    source: str | None = None
    coefficient: str | None = None
    mach: float | None = None
    alpha_deg: float | None = None
    beta_deg: float | None = None
    alpha_min: float | None = None
    alpha_max: float | None = None
    offset_x: float | None = None
    offset_y: float | None = None
    offset_z: float | None = None
    single_vehicle: bool | None = None
    delta_deg: float | None = None
    k: float | None = None
    amplitude_deg: float | None = None
    reynolds: float | None = None
    axes: str | None = None
    batch: int | None = None


def _apply(stmt: Select[Any], f: DerivativeFilter) -> Select[Any]:
    dv, vs, col = DerivativeValue, ValueSeries, filter_column
    if f.configuration is not None:
        stmt = stmt.where(Configuration.slug == f.configuration)
    if f.source is not None:
        stmt = stmt.where(Source.slug == f.source)
    if f.coefficient is not None:
        stmt = stmt.where(vs.coefficient == f.coefficient)
    for name in (*CONDITION_FIELDS, "axes"):
        val = getattr(f, name)
        if val is not None:
            stmt = stmt.where(col(name) == val)
    if f.alpha_min is not None:
        stmt = stmt.where(dv.alpha_deg >= f.alpha_min)
    if f.alpha_max is not None:
        stmt = stmt.where(dv.alpha_deg <= f.alpha_max)
    if f.single_vehicle is True:
        stmt = stmt.where(absent(vs.offset_x), absent(vs.offset_y), absent(vs.offset_z))
    elif f.single_vehicle is False:
        stmt = stmt.where(present(vs.offset_x) | present(vs.offset_y) | present(vs.offset_z))
    if f.batch is not None:
        stmt = stmt.where(dv.batch_id == f.batch)
    return stmt


def list_derivatives(db: Session, f: DerivativeFilter, limit: int, offset: int) -> DerivativePage:
    dv = DerivativeValue
    vs = ValueSeries
    base = select(dv).join(vs, IN_SERIES).join(Configuration, Configuration.id == vs.configuration_id).join(
        Source, Source.id == vs.source_id)
    base = _apply(base, f)
    total = db.scalar(select(func.count()).select_from(base.order_by(None).subquery())) or 0
    rows = db.execute(
        base.with_only_columns(dv, Configuration.slug, Source.slug, Source.kind)
        .order_by(Configuration.slug, dv.coefficient, dv.mach, dv.beta_deg, Source.slug, dv.alpha_deg, dv.id)
        .limit(limit).offset(offset)
    ).all()
    items = [
        DerivativeOut(
            id=v.id, configuration=cslug, source=sslug, source_kind=skind, coefficient=v.coefficient,
            mach=v.mach, alpha_deg=v.alpha_deg, beta_deg=v.beta_deg, offset_x=v.offset_x, offset_y=v.offset_y,
            offset_z=v.offset_z, delta_deg=v.delta_deg, k=v.k, amplitude_deg=v.amplitude_deg, reynolds=v.reynolds,
            axes=v.axes, value=v.value, uncertainty=v.uncertainty, batch=v.batch_id,
        )
        for v, cslug, sslug, skind in rows
    ]
    return DerivativePage(total=total, limit=limit, offset=offset, items=items)


def page_parquet(page: DerivativePage) -> bytes:
    """A page of stored values as a Parquet file: one row per value, the JSON items' fields as typed columns;
    total, limit and offset in the file's key-value metadata."""
    import io

    import pyarrow as pa
    import pyarrow.parquet as pq

    fields = list(DerivativeOut.model_fields)
    text = {"configuration", "source", "source_kind", "coefficient", "axes"}
    ints = {"id", "batch"}
    items = [i.model_dump() for i in page.items]
    table = pa.table({f: pa.array([i[f] for i in items], pa.string() if f in text else pa.int64() if f in ints
                                  else pa.float64()) for f in fields})
    table = table.replace_schema_metadata({"total": str(page.total), "limit": str(page.limit),
                                           "offset": str(page.offset)})
    buf = io.BytesIO()
    pq.write_table(table, buf)
    return buf.getvalue()


def _coef_out(c: registry.Coefficient) -> CoefficientOut:
    return CoefficientOut(
        name=c.name, family=c.family.value, coupling=c.coupling.value, definition=c.definition,
        coefficient=c.coefficient, variable=c.variable, per_degree_converts=c.angle_units,
        parts=[PartOut(name=p.name, sign=p.sign, factor=p.factor) for p in c.parts], measured_by=c.measured_by,
    )


def list_coefficients(family: registry.Family | None = None) -> list[CoefficientOut]:
    return [_coef_out(c) for c in registry.REGISTRY.values() if family is None or c.family.value == family]


def get_coefficient(name: str) -> CoefficientOut:
    c = registry.get(registry.as_canonical(name))
    if c is None:
        hint = registry.suggest(name)
        raise NotFound(f"unknown coefficient {name!r}" + (f"; did you mean {hint!r}?" if hint else ""),
                       [{"field": "name", "value": name, "message": "not a canonical name"}])
    return _coef_out(c)


def interpolate_value(db: Session, configuration: str, coefficient: str, cond: Condition, sources: list[str] | None,
                      nearest: bool) -> InterpolatedOut:
    """One coefficient at an arbitrary condition, first source in the precedence that covers it (a field spelling
    such as DATCOM's CMA is read as its canonical name)."""
    coefficient = registry.as_canonical(coefficient)
    if registry.get(coefficient) is None:
        hint = registry.suggest(coefficient)
        raise Invalid(f"unknown coefficient '{coefficient}'" + (f"; did you mean '{hint}'?" if hint else ""),
                      [{"field": "coefficient", "value": coefficient, "message": "not a canonical name"}])
    config = configuration_ref(db, configuration)
    srcs = resolve_sources(db, sources)
    f, res = single_value(db, config.id, coefficient, srcs, cond, nearest)
    pts = [PointUsed.model_validate(p) for p in points_used(f)]
    skipped = [f"{slug}: {msg}" for slug, msg in res.not_covered.get(coefficient, []) if slug != f.source.slug]
    return InterpolatedOut(configuration=config.slug, coefficient=coefficient, value=f.result.value,
                           uncertainty=f.result.uncertainty, source=f.source.slug, kind=f.source.kind, axes=f.axes,
                           points_used=pts, extrapolated=list(f.result.extrapolated), skipped_sources=skipped)


def interpolate_cached(db: Session, configuration: str, coefficient: str, cond: Condition, sources: list[str] | None,
                       nearest: bool) -> bytes:
    """The serialised interpolation answer, from the per-process cache while the store version is unchanged
    (errors are not cached: they are raised each time)."""
    from app import read_cache

    key = ("interpolate", configuration, coefficient, cond, tuple(sources) if sources else None, nearest)
    return read_cache.cached(db, key, lambda: interpolate_value(db, configuration, coefficient, cond, sources,
                                                                nearest).model_dump_json().encode())

