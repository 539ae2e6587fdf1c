"""Curves, source comparison, conversions and data-quality checks straight from the store."""

from __future__ import annotations

import csv
import io
import math
import statistics
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from sqlalchemy import func, select
from sqlalchemy.orm import Session

from app import registry, versioning
from app.configurations.service import configuration_ref
from app.derivatives.lookup import all_sources as lookup_sources
from app.derivatives.models import IN_SERIES, DerivativeValue, ValueSeries, absent, filter_column, present
from app.dynamics.axes import body_to_stability, split_name, stability_to_body
from app.dynamics.mrp import transfer
from app.errors import Invalid, NotFound
from app.query.schemas import (
    CompareOut,
    ComparePoint,
    ConvertAxesIn,
    ConvertCombinedIn,
    ConvertMrpIn,
    ConvertOut,
    ConvertUnitsIn,
    CurvePoint,
    CurvesOut,
    IndexEntry,
    IndexOut,
    QualityOut,
    Series,
    SourceEntry,
    SymmetryFinding,
    UnitSuspect,
)
from app.registry import Coupling, Family
from app.sources.models import Source

DEG = math.pi / 180.0
PER_DEG_RATIO = 180.0 / math.pi  # 57.2958: Orlik-Rückemann reports exactly such a lost factor
_INDEX = ("mach", "alpha_deg", "beta_deg", "offset_x", "offset_y", "offset_z", "k", "amplitude_deg", "delta_deg", "reynolds")


def _known(name: str, field: str = "coefficient") -> registry.Coefficient:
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


def _partners(name: str) -> set[str]:
    """Names a body↔stability rotation of ``name`` needs at the same index (docs/conventions.md, Non-dimensional derivatives)."""
    coef, var = split_name(name)
    rows = {"Cl", "Cn"} if coef in ("Cl", "Cn") else {coef}
    cols: set[str | None] = {"p", "r"} if var in ("p", "r") else {var}
    return {r if v is None else f"{r}_{v}" for r in rows for v in cols}


def _fetch_curves(db: Session, q: CurveQuery, names: set[str]) -> tuple[Any, list[Any], dict[int, Source]]:
    config = configuration_ref(db, q.configuration)
    all_sources = {s.id: s for s in lookup_sources(db)}
    dv, vs, col = DerivativeValue, ValueSeries, filter_column
    stmt = select(dv).join(vs, IN_SERIES).where(vs.configuration_id == config.id,
                                                            vs.coefficient.in_(sorted(names)))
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
        stmt = stmt.where(col(dim) == val)
    for comp, val in zip(("offset_x", "offset_y", "offset_z"), q.offset, strict=True):
        if comp == q.x:
            stmt = stmt.where(present(col(comp)))
        elif val is None:
            if q.x.startswith("offset_"):
                raise Invalid.at(comp, None, f"required when x = {q.x} (the other offset components are held fixed)")
            stmt = stmt.where(absent(col(comp)))
        else:
            stmt = stmt.where(col(comp) == val)
    rows = list(db.scalars(stmt.order_by(dv.source_id, dv.coefficient, getattr(dv, q.x), dv.id)))
    return config, rows, all_sources


def curves(db: Session, q: CurveQuery) -> CurvesOut:
    """One series per (source, coefficient) with every stored point of the curve, in the units and axes asked."""
    for name in q.coefficients:
        c = _known(name)
        if q.axes != "stored" and c.family == Family.combined:
            raise Invalid.at("axes", q.axes, f"{name} is a combined form; rotate its parts instead")
    names = set(q.coefficients)
    if q.axes != "stored":
        for name in q.coefficients:
            names |= _partners(name)
    config, rows, sources = _fetch_curves(db, q, names)
    per_deg = registry.angle_unit_names() if q.units == "per_deg" else frozenset()
    groups: dict[tuple[Any, ...], dict[str, DerivativeValue]] = defaultdict(dict)
    stored_axes: dict[tuple[int, str], set[str]] = defaultdict(set)
    for r in rows:
        groups[(r.source_id, *(getattr(r, f) for f in _INDEX))][r.coefficient] = r
        stored_axes[(r.source_id, r.coefficient)].add(r.axes)
    series: dict[tuple[int, str], list[CurvePoint]] = defaultdict(list)
    for key, by_name in groups.items():
        for name in q.coefficients:
            if name not in by_name:
                continue
            row = by_name[name]
            value, unc, note = row.value, row.uncertainty, None
            if q.axes != "stored" and row.axes != q.axes:
                closure = {n: by_name[n].value for n in _partners(name) if n in by_name}
                missing = sorted(_partners(name) - set(closure))
                rot = (stability_to_body if q.axes == "body" else body_to_stability)(closure, row.alpha_deg * DEG)
                value = rot.get(name, 0.0)
                unc = None if len(closure) > 1 else unc
                note = f"rotated from {row.axes} axes at α = {row.alpha_deg:g}°" + (
                    f"; {', '.join(missing)} not stored, taken as zero" if missing else "")
            if name in per_deg:
                value *= DEG
                unc = None if unc is None else unc * DEG
            pt = {f: getattr(row, f) for f in _INDEX}
            series[(key[0], name)].append(CurvePoint(value=value, uncertainty=unc, batch=row.batch_id, note=note, **pt))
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
    return CurvesOut(configuration=config.slug, x=q.x, fixed=fixed, series=out)  # type: ignore[arg-type]


def curves_csv(result: CurvesOut) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    cols = [result.x, "value", "uncertainty", "batch", *[f for f in _INDEX if f != result.x], "note"]
    w.writerow(["configuration", "coefficient", "source", "kind", "axes", "units", *cols])
    for s in result.series:
        for p in s.points:
            d = p.model_dump()
            w.writerow([result.configuration, s.coefficient, s.source, s.kind, s.axes, s.units,
                        *["" if d.get(c) is None else d.get(c) for c in cols]])
    return buf.getvalue()


def curves_cached(db: Session, q: CurveQuery, fmt: str) -> tuple[bytes, str]:
    """The serialised curves answer, from the per-process cache while the store version is unchanged."""
    def compute() -> tuple[bytes, str]:
        result = curves(db, q)
        if fmt == "csv":
            return curves_csv(result).encode(), "text/csv; charset=utf-8"
        return result.model_dump_json().encode(), "application/json"

    return versioning.cached(db, ("curves", q, fmt), compute)


def compare(db: Session, q: CurveQuery) -> CompareOut:
    """The same coefficient from two or more sources on the x values they all hold."""
    if not q.sources or len(q.sources) < 2:
        raise Invalid.at("sources", q.sources, "give at least two source slugs")
    if len(q.coefficients) != 1:
        raise Invalid.at("coefficient", list(q.coefficients), "compare takes exactly one coefficient")
    res = curves(db, q)
    by_source: dict[str, dict[float, list[CurvePoint]]] = {s: {} for s in q.sources}
    for ser in res.series:
        for p in ser.points:
            by_source[ser.source].setdefault(round(float(getattr(p, q.x)), 9), []).append(p)
    common = sorted(set.intersection(*(set(v) for v in by_source.values()))) if by_source else []
    points = []
    ratios = []
    first, last = q.sources[0], q.sources[-1]
    for x in common:
        vals = {src: statistics.fmean(p.value for p in by_source[src][x]) for src in q.sources}
        uncs: dict[str, float | None] = {}
        for src in q.sources:
            us = [p.uncertainty for p in by_source[src][x]]
            uncs[src] = None if any(u is None for u in us) else statistics.fmean(u for u in us if u is not None)
        diff = vals[last] - vals[first]
        ua, ub = uncs[first], uncs[last]
        comb = None if ua is None or ub is None else math.hypot(ua, ub)
        points.append(ComparePoint(x=x, values=vals, uncertainties=uncs, difference=diff, combined_uncertainty=comb,
                                   exceeds=None if comb is None else abs(diff) > comb))
        if vals[first] != 0.0:
            ratios.append(abs(vals[last] / vals[first]))
    med = statistics.median(ratios) if ratios else None
    return CompareOut(configuration=res.configuration, coefficient=q.coefficients[0], x=q.x, sources=list(q.sources),  # type: ignore[arg-type]
                      points=points, max_abs_difference=max((abs(p.difference) for p in points), default=None),
                      exceeding=sum(1 for p in points if p.exceeds), ratio_median=med,
                      unit_suspect=med is not None and _near_degree_ratio(med))


def _near_degree_ratio(r: float, tol: float = 0.1) -> bool:
    return abs(r / PER_DEG_RATIO - 1.0) < tol or abs(r * PER_DEG_RATIO - 1.0) < tol


# ---- conversions -----------------------------------------------------------------------------------------

def _plain(values: dict[str, float], field: str = "derivatives") -> None:
    for name in values:
        try:
            split_name(name)
        except ValueError as exc:
            raise Invalid.at(f"{field}.{name}", name,
                             "not a plain canonical name (combined forms: use /convert/combined)") from exc


def convert_axes(body: ConvertAxesIn) -> ConvertOut:
    _plain(body.derivatives)
    if body.from_axes == body.to_axes:
        return ConvertOut(derivatives=dict(body.derivatives))
    fn = stability_to_body if body.to_axes == "body" else body_to_stability
    out = fn(body.derivatives, body.alpha_deg * DEG)
    notes = [f"rotated {body.from_axes} → {body.to_axes} at α0 = {body.alpha_deg:g}°; absent partners taken as zero"]
    return ConvertOut(derivatives=out, notes=notes)


def convert_units(body: ConvertUnitsIn) -> ConvertOut:
    angle = registry.angle_unit_names()
    factor = 1.0 if body.from_units == body.to_units else (DEG if body.to_units == "per_deg" else 1.0 / DEG)
    out, notes = {}, []
    for name, v in body.derivatives.items():
        _known(name, f"derivatives.{name}")
        out[name] = v * factor if name in angle else v
        if name not in angle:
            notes.append(f"{name} is not per angle: unchanged")
    return ConvertOut(derivatives=out, notes=notes)


def convert_mrp(body: ConvertMrpIn) -> ConvertOut:
    _plain(body.derivatives)
    frame_alpha = 0.0 if body.axes == "stability" else body.alpha_deg * DEG
    out = transfer(body.derivatives, body.dx, body.dz, body.b, body.c, body.coefficients, frame_alpha)
    return ConvertOut(derivatives=out, notes=["moment reference moved by (dx, dz) = "
                                              f"({body.dx:g}, {body.dz:g}) m; speed (u) and q̇ terms of the shift neglected"])


def convert_combined(body: ConvertCombinedIn) -> ConvertOut:
    """Form every combined value whose parts are all given; split a combination whose other parts are given."""
    a = body.alpha_deg * DEG
    have = dict(body.derivatives)
    for name in have:
        _known(name, f"derivatives.{name}")
    out: dict[str, float] = {}
    notes: list[str] = []
    for c in registry.REGISTRY.values():
        if not c.parts:
            continue
        formed = registry.form_combined(c, have, a, body.k)
        if formed is not None:
            out[c.name] = formed
            notes.append(f"formed {c.name}")
        elif c.name in have:
            split = registry.split_combined(c, have[c.name], have, a, body.k)
            if split is not None:
                out[split[0]] = split[1]
                notes.append(f"split {split[0]} from {c.name}")
    return ConvertOut(derivatives=out, notes=notes)


# ---- data quality ------------------------------------------------------------------------------------------

def parity(c: registry.Coefficient) -> str:
    """Orlik-Rückemann Fig. 9: longitudinal-only and lateral-only derivatives are even in β, cross-coupling odd;
    absolute lateral coefficients (C_Y, C_l, C_n) are odd, absolute longitudinal ones even."""
    if c.family == Family.absolute:
        return "even" if c.coupling == Coupling.longitudinal else "odd"
    return "odd" if c.coupling == Coupling.cross_coupling else "even"


def quality(db: Session, configuration: str, source: str | None, tolerance: float) -> QualityOut:
    config = configuration_ref(db, configuration)
    sources = {s.id: s for s in lookup_sources(db)}
    dv = DerivativeValue
    stmt = select(dv.source_id, dv.coefficient, dv.mach, dv.alpha_deg, dv.beta_deg, dv.offset_x, dv.offset_y, dv.offset_z,
                  dv.k, dv.amplitude_deg, dv.delta_deg, dv.reynolds, dv.value).join_from(
        ValueSeries, dv, IN_SERIES).where(ValueSeries.configuration_id == config.id)
    if source is not None:
        match = [s for s in sources.values() if s.slug == source]
        if not match:
            raise NotFound(f"unknown source '{source}'", [{"field": "source", "value": source, "message": "no such source"}])
        stmt = stmt.where(ValueSeries.source_id == match[0].id)
    pairs: dict[tuple[Any, ...], dict[int, float]] = defaultdict(dict)
    by_index: dict[tuple[Any, ...], dict[int, float]] = defaultdict(dict)
    for r in db.execute(stmt):
        rest = (r.offset_x, r.offset_y, r.offset_z, r.k, r.amplitude_deg, r.delta_deg, r.reynolds)
        if r.beta_deg != 0.0:
            side = 1 if r.beta_deg > 0 else -1
            pairs[(r.source_id, r.coefficient, r.mach, abs(r.beta_deg), *rest, r.alpha_deg)][side] = r.value
        by_index[(r.coefficient, r.mach, r.alpha_deg, r.beta_deg, *rest)][r.source_id] = r.value
    curves_: dict[tuple[Any, ...], list[tuple[float, float, float]]] = defaultdict(list)
    for key, sides in pairs.items():
        if len(sides) != 2:
            continue
        sid, coef, mach, beta, ox, oy, oz = key[:7]
        c = registry.get(coef)
        if c is None:
            continue
        viol = abs(sides[1] - sides[-1]) if parity(c) == "even" else abs(sides[1] + sides[-1])
        scale = max(abs(sides[1]), abs(sides[-1]))
        curves_[(sid, coef, mach, beta, ox, oy, oz)].append((key[-1], viol, scale))
    findings = []
    for (sid, coef, mach, beta, ox, oy, oz), pts in sorted(curves_.items(), key=lambda kv: (sources[kv[0][0]].slug, kv[0][1:4])):
        worst = max(pts, key=lambda p: p[1])
        scale = max(p[2] for p in pts)
        rel = worst[1] / scale if scale > 0 else 0.0
        c = registry.REGISTRY[coef]
        findings.append(SymmetryFinding(source=sources[sid].slug, coefficient=coef, parity=parity(c), mach=mach,  # type: ignore[arg-type]
                                        beta_deg=beta, offset=(ox, oy, oz), points=len(pts), max_violation=worst[1],
                                        max_relative=rel, worst_alpha_deg=worst[0], flagged=rel > tolerance))
    ratios: dict[tuple[str, int, int], list[float]] = defaultdict(list)
    for (coef, *_rest), vals in by_index.items():
        ids = sorted(vals)
        for i, a in enumerate(ids):
            for b in ids[i + 1:]:
                if vals[a] != 0.0 and vals[b] != 0.0:
                    ratios[(coef, a, b)].append(abs(vals[b] / vals[a]))
    suspects = []
    for (coef, a, b), rs in sorted(ratios.items()):
        med = statistics.median(rs)
        suspects.append(UnitSuspect(coefficient=coef, sources=(sources[a].slug, sources[b].slug), points=len(rs),
                                    median_ratio=med, flagged=_near_degree_ratio(med)))
    return QualityOut(configuration=config.slug, tolerance=tolerance, symmetry=findings,
                      unit_suspects=[s for s in suspects if s.flagged] + [s for s in suspects if not s.flagged])


def index(db: Session, configuration: str, coefficients: Sequence[str] | None) -> IndexOut:
    """Distinct index values stored for a configuration (and coefficients): counts, Mach, β, offsets, sources."""
    config = configuration_ref(db, configuration)
    dv, vs = DerivativeValue, ValueSeries
    where = [vs.configuration_id == config.id]
    if coefficients:
        where.append(vs.coefficient.in_(list(coefficients)))

    def values(*cols: Any) -> Any:  # the configuration's values, picked through their series
        return select(*cols).join_from(vs, dv, IN_SERIES).where(*where)

    coefs = db.execute(values(vs.coefficient, func.count()).group_by(vs.coefficient).order_by(vs.coefficient)).all()
    machs = [m for (m,) in db.execute(values(vs.mach).distinct().order_by(vs.mach))]
    betas = [b for (b,) in db.execute(values(vs.beta_deg).distinct().order_by(vs.beta_deg))]
    offsets = [tuple(r) for r in db.execute(values(vs.offset_x, vs.offset_y, vs.offset_z).distinct())]
    offsets.sort(key=lambda o: tuple(-1e300 if v is None else v for v in o))
    srcs = db.execute(values(Source.slug, Source.kind, Source.name, func.count()).join(Source, Source.id == vs.source_id)
                      .group_by(Source.slug, Source.kind, Source.name).order_by(Source.slug)).all()
    lo, hi = db.execute(values(func.min(dv.alpha_deg), func.max(dv.alpha_deg))).one()
    return IndexOut(configuration=config.slug, coefficients=[IndexEntry(name=c, count=n) for c, n in coefs], machs=machs,
                    betas=betas, offsets=offsets,  # type: ignore[arg-type]
                    sources=[SourceEntry(slug=s, kind=k, name=nm, count=n) for s, k, nm, n in srcs],
                    alpha_range=None if lo is None else (lo, hi))
