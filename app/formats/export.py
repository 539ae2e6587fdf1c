"""Export a configuration's values from one source as DAVE-ML or JSBSim XML."""

from __future__ import annotations

from collections.abc import Sequence
from datetime import date

from sqlalchemy import select
from sqlalchemy.orm import Session

from app import registry
from app.configurations.models import Configuration
from app.derivatives.models import IN_SERIES, DerivativeValue, ValueSeries
from app.errors import NotFound
from app.formats import daveml_export, jsbsim, xmltext
from app.sources.models import Source


def configuration_and_source(db: Session, configuration: str, source: str) -> tuple[Configuration, Source]:
    """The two rows an export is of, or a 404 naming the unknown slug."""
    cfg = db.scalar(select(Configuration).where(Configuration.slug == configuration))
    if cfg is None:
        raise NotFound(f"no configuration with slug {configuration!r}",
                       [{"field": "configuration", "value": configuration, "message": "unknown slug"}])
    src = db.scalar(select(Source).where(Source.slug == source))
    if src is None:
        raise NotFound(f"no source with slug {source!r}", [{"field": "source", "value": source, "message": "unknown slug"}])
    return cfg, src


def no_values(configuration: str, source: str) -> NotFound:
    return NotFound(f"no stored values for configuration {configuration!r} from source {source!r}",
                    [{"field": "source", "value": source, "message": "no values for this configuration"}])


def _selection(db: Session, configuration: str, source: str) -> tuple[Configuration, Source, list[DerivativeValue]]:
    cfg, src = configuration_and_source(db, configuration, source)
    rows = list(db.scalars(select(DerivativeValue).join(ValueSeries, IN_SERIES).where(
        ValueSeries.configuration_id == cfg.id, ValueSeries.source_id == src.id).order_by(
        DerivativeValue.coefficient, DerivativeValue.mach, DerivativeValue.alpha_deg, DerivativeValue.beta_deg)))
    if not rows:
        raise no_values(configuration, source)
    return cfg, src, rows


def _plain_points(rows: Sequence[DerivativeValue]) -> tuple[dict[str, list[DerivativeValue]], list[str]]:
    """Values at zero formation offset, no deflection and no reduced frequency, per coefficient."""
    by: dict[str, list[DerivativeValue]] = {}
    left = 0
    for r in rows:
        if any(x not in (None, 0.0) for x in (r.offset_x, r.offset_y, r.offset_z, r.delta_deg)):
            left += 1
            continue
        by.setdefault(r.coefficient, []).append(r)
    notes = [f"{left} value(s) at a formation offset or control deflection left out (the export indexes Mach, α, β)"] \
        if left else []
    for name, rs in list(by.items()):
        first: dict[tuple[float, float, float], DerivativeValue] = {}
        for r in rs:
            first.setdefault((r.mach, r.alpha_deg, r.beta_deg), r)
        if len(first) != len(rs):  # several reduced frequencies at one point: keep the first
            by[name] = list(first.values())
            notes.append(f"{name}: several values per (Mach, α, β) (reduced frequencies); the first of each is exported")
    return by, notes


def export_daveml(db: Session, configuration: str, source: str) -> tuple[str, list[str]]:
    cfg, src, rows = _selection(db, configuration, source)
    by, notes = _plain_points(rows)
    tables = []
    for name, all_rs in by.items():
        reg = registry.get(name)
        kinds = sorted({r.axes for r in all_rs})
        for axes in kinds:  # one function per axis system, each saying its axes (axisSystem)
            rs = [r for r in all_rs if r.axes == axes]
            tables.append(daveml_export.ExportTable(
                coefficient=name, units="1/rad" if reg is not None and reg.angle_units and reg.variable else "ND",
                points=tuple((r.mach, r.alpha_deg, r.beta_deg) for r in rs), values=tuple(r.value for r in rs),
                sigma=tuple(r.uncertainty for r in rs), axes=axes,
                var_id=daveml_export.var_id(name) + (f"_{axes}" if len(kinds) > 1 else ""),
                description=f"{name} ({axes} axes), {reg.definition if reg else ''}; StabDB batches "
                            f"{', '.join(str(b) for b in sorted({r.batch_id for r in rs}))}"))
    header = daveml_export.ExportHeader(
        name=f"{cfg.name} — {src.name}", author="StabDB export", org=src.facility or "StabDB",
        created=date.today().isoformat(),
        description=f"Configuration {cfg.slug} (S = {cfg.s_ref} m², b = {cfg.b_ref} m, c̄ = {cfg.c_ref} m), "
                    f"source {src.slug} ({src.kind}). Derivatives per radian; α and β in degrees.",
        provenance=f"{src.kind} source {src.slug}: {src.name}; facility {src.facility}; method {src.method}; "
                   f"citation {src.citation}", s_ref=cfg.s_ref, b_ref=cfg.b_ref, c_ref=cfg.c_ref)
    return daveml_export.export(header, tables), notes


def export_jsbsim(db: Session, configuration: str, source: str) -> tuple[str, list[str]]:
    cfg, src, rows = _selection(db, configuration, source)
    by, notes = _plain_points(rows)
    points: dict[tuple[float, float], dict[str, tuple[float, str]]] = {}
    for name, rs in by.items():
        for r in rs:
            if r.beta_deg != 0.0:
                continue
            points.setdefault((r.mach, r.alpha_deg), {})[name] = (r.value, r.axes)
    if any(r.beta_deg != 0.0 for rs in by.values() for r in rs):
        notes.append("values at β ≠ 0 left out: the JSBSim tables are over α and Mach at β = 0")
    tables = jsbsim.body_moment_tables(points)
    xml, more = jsbsim.aerodynamics(tables, f"{cfg.name} — {src.name} ({src.kind}, StabDB {src.slug})",
                                    s_ref=cfg.s_ref, b_ref=cfg.b_ref, c_ref=cfg.c_ref)
    return xml, notes + more


def with_notes(xml: str, notes: Sequence[str]) -> str:
    """The notes as XML comments after the declaration, each through ``xmltext.comment`` (``--`` is not allowed
    inside a comment)."""
    if not notes:
        return xml
    head, _, rest = xml.partition("\n")
    comments = "".join(f"<!-- note: {escape_comment(n)} -->\n" for n in notes)
    return f"{head}\n{comments}{rest}"


def escape_comment(text: str) -> str:
    return xmltext.comment(text)
