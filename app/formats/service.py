"""Import (DATCOM, DAVE-ML, AVL) and export (DAVE-ML, JSBSim) use cases.

An import parses the whole file first (a malformed file is refused with its line number before anything is
touched), then writes through the ingestion path in one transaction: the configuration and source it
creates or reuses, the batch and every value commit together or not at all.
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from datetime import date
from typing import Any

from sqlalchemy import Connection, insert, select
from sqlalchemy.orm import Session

from app import registry
from app.configurations.models import Configuration
from app.derivatives.models import IN_SERIES, DerivativeValue, ValueSeries
from app.errors import Conflict, Invalid, NotFound
from app.formats import avl, datcom, daveml, jsbsim, names
from app.formats.errors import FormatError
from app.ingest.service import IngestReport, ingest_rows
from app.ingest.validate import IngestOptions
from app.sources.models import Source

REF_TOLERANCE = 0.005  # relative: reference dimensions of a reused configuration must agree this well


@dataclass(frozen=True)
class ConfigSpec:
    slug: str
    name: str
    s_ref: float | None  # [m^2]; None: the file gives none (the configuration must exist)
    b_ref: float | None
    c_ref: float | None
    mrp: tuple[float | None, float | None, float | None] = (None, None, None)
    mrp_datum: str = ""
    vehicle_kind: str = "aircraft"
    description: str = ""


@dataclass(frozen=True)
class SourceSpec:
    slug: str
    kind: str
    name: str
    facility: str = ""
    method: str = ""
    citation: str = ""
    notes: str = ""
    reynolds: float | None = None


@dataclass
class ImportResult:
    format: str
    report: IngestReport
    configurations: list[str]
    sources: list[str]
    notes: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        d = self.report.as_dict()
        d.update(format=self.format, configuration=self.configurations[0] if self.configurations else None,
                 source=self.sources[0] if self.sources else None, configurations=self.configurations,
                 sources=self.sources, notes=self.notes)
        return d

    @property
    def ok(self) -> bool:
        return self.report.ok


@dataclass(frozen=True)
class ImportOptions:
    configuration: str | None = None
    source: str | None = None
    on_conflict: str = "reject"
    dry_run: bool = False
    kind: str | None = None  # source kind override (AVL: "estimated" instead of "cfd")
    length_unit: str = "m"  # AVL geometry is unit-free: the unit its Sref/Cref/Bref are in


def slugify(text: str, fallback: str = "import", limit: int = 40) -> str:
    """Lower-case, hyphenated, cut at a word boundary to at most ``limit`` characters."""
    s = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-") or fallback
    if len(s) > limit:
        cut = s[:limit + 1].rfind("-")
        s = s[:cut] if cut > limit // 2 else s[:limit]
    return s.strip("-")


def slug_ends(text: str, fallback: str = "import", limit: int = 64) -> str:
    """A slug that keeps both ends of a long title (``datcom-includes-body-and-…-prob-3-case-2``): case titles
    that differ only at the end (``…, CASE 1`` / ``…, CASE 2``) keep their difference."""
    s = slugify(text, fallback, limit=10_000)
    if len(s) <= limit:
        return s
    head = slugify(s, fallback, limit=limit // 2)
    tail = s[-(limit - len(head) - 1):]
    if s[-len(tail) - 1] != "-" and "-" in tail:  # start the tail at a word
        tail = tail.split("-", 1)[1]
    return f"{head}-{tail.lstrip('-')}"


def _rejected(fmt: str, file_name: str, sha: str, line: int | None, message: str, column: str | None = None,
              value: Any = None) -> ImportResult:
    where = f"line {line}: " if line else ""
    rep = IngestReport(status="rejected", file_name=file_name, sha256=sha, shape=fmt, error_count=1,
                       errors=[{"line": line, "column": column, "value": value, "message": message}],
                       message=f"{where}{message}; nothing was written")
    return ImportResult(fmt, rep, [], [])


def _ensure(conn: Connection, configs: Sequence[ConfigSpec], sources: Sequence[SourceSpec]) -> None:
    """Create what does not exist; a reused configuration must have the file's reference dimensions."""
    for c in configs:
        row = conn.execute(select(Configuration.s_ref, Configuration.b_ref, Configuration.c_ref)
                           .where(Configuration.slug == c.slug)).first()
        if row is None:
            if c.s_ref is None or c.b_ref is None or c.c_ref is None:
                raise Invalid.at("configuration", c.slug, "unknown configuration, and the file gives no complete "
                                 "reference geometry (S, b, c̄) to create it from: create it first or name one")
            conn.execute(insert(Configuration).values(
                slug=c.slug, name=c.name[:200], vehicle_kind=c.vehicle_kind, description=c.description,
                s_ref=c.s_ref, b_ref=c.b_ref, c_ref=c.c_ref, mrp_x=c.mrp[0], mrp_y=c.mrp[1], mrp_z=c.mrp[2],
                mrp_datum=c.mrp_datum[:200]))
            continue
        for label, have, want in (("s_ref", row.s_ref, c.s_ref), ("b_ref", row.b_ref, c.b_ref),
                                  ("c_ref", row.c_ref, c.c_ref)):
            if want is not None and abs(have - want) > REF_TOLERANCE * abs(have):
                raise Conflict(f"configuration {c.slug!r} has {label} = {have:.6g}, the file's values are referred to "
                               f"{want:.6g}: coefficients with different references cannot share a configuration",
                               [{"field": label, "value": want, "message": f"stored {have:.6g}"}])
    for s in sources:
        if conn.execute(select(Source.id).where(Source.slug == s.slug)).first() is None:
            conn.execute(insert(Source).values(
                slug=s.slug, kind=s.kind, name=s.name[:200], facility=s.facility[:200], method=s.method[:200],
                citation=s.citation, notes=s.notes, date=date.today().isoformat(), default_reynolds=s.reynolds))


def _store(fmt: str, file_name: str, sha: str, rows: list[dict[str, Any]], lines: list[int],
           configs: list[ConfigSpec], sources: list[SourceSpec], opts: ImportOptions, notes: list[str],
           created_by: str) -> ImportResult:
    if not rows:
        return _rejected(fmt, file_name, sha, None, "the file holds no value that maps to a canonical coefficient"
                         + (f" ({'; '.join(notes)})" if notes else ""))
    iopts = IngestOptions(on_conflict=opts.on_conflict, dry_run=opts.dry_run)
    # Idempotency key: the file and where it goes (the same file into another configuration is another write).
    sha = hashlib.sha256(f"{sha}|{configs[0].slug}|{','.join(s.slug for s in sources)}".encode()).hexdigest()

    def prepare(conn: Connection) -> None:
        _ensure(conn, configs, sources)

    report = ingest_rows(rows, file_name, iopts, created_by=created_by, kind=fmt, sha256=sha, lines=lines,
                         prepare=prepare)
    return ImportResult(fmt, report, [c.slug for c in configs], [s.slug for s in sources], notes)


# ---------------------------------------------------------------- DATCOM

def import_datcom(data: bytes, file_name: str, opts: ImportOptions, created_by: str = "") -> ImportResult:
    sha = hashlib.sha256(data).hexdigest()
    try:
        parsed = datcom.parse(datcom.decode(data))
        values, notes = datcom.values(parsed)
    except FormatError as exc:
        return _rejected("datcom", file_name, sha, exc.line, exc.message, exc.column, exc.value)
    cases = list(dict.fromkeys(v.case for v in values))
    # A configuration is its geometry: the reference dimensions, the components and the geometry cards of
    # the input echo. Cases that share them are one configuration with several conditions (one source per
    # case); cases that do not are separate configurations, each with its own slug (docs/formats.md).
    groups: dict[tuple[Any, ...], list[str]] = {}
    first: dict[str, datcom.Block] = {}
    for case in cases:
        blocks = [b for b in parsed.blocks if b.case == case]
        ref = blocks[0].condition
        for b in blocks[1:]:
            c = b.condition
            if any((x is not None and y is not None and abs(x - y) > REF_TOLERANCE * abs(x)) or (x is None) != (y is None)
                   for x, y in ((ref.s_ref, c.s_ref), (ref.b_ref, c.b_ref), (ref.c_ref, c.c_ref))):
                return _rejected("datcom", file_name, sha, c.line, f"case {case!r} changes its reference dimensions "
                                 f"between blocks (line {ref.line} and line {c.line})")
        full = max(blocks, key=lambda b: b.components)
        first[case] = full
        key = (full.configuration, full.geometry, *(None if x is None else float(f"{x:.4g}") for x in
                                                    (ref.s_ref, ref.c_ref, ref.b_ref, ref.mrp_x, ref.mrp_z)))
        groups.setdefault(key, []).append(case)
    if opts.configuration and len(groups) > 1:
        raise Invalid.at("configuration", opts.configuration, f"the file holds {len(groups)} configurations "
                         f"(cases {'; '.join(' + '.join(g) for g in groups.values())}); one configuration slug "
                         "cannot name them all: omit it to get one configuration per geometry")
    configs: list[ConfigSpec] = []
    sources: list[SourceSpec] = []
    slug_of: dict[tuple[str, float | None], tuple[str, str]] = {}
    used: set[str] = set()

    def unique(slug: str) -> str:
        out, n = slug, 1
        while out in used:
            n += 1
            out = f"{slug[:58].rstrip('-')}-dup{n}"
        used.add(out)
        return out

    stem = slugify(file_name.rsplit(".", 1)[0])
    for group in groups.values():
        lead = first[group[0]]
        ref = lead.condition
        cslug = opts.configuration or unique(slug_ends(group[0], stem))
        if ref.b_ref is None and opts.configuration is None:
            return _rejected("datcom", file_name, sha, ref.line, f"case {group[0]!r} prints no lateral reference "
                             "length (LAT. NA), and a new configuration needs S, b and c̄: name an existing "
                             "configuration with the same S and c̄ (--configuration) to import its values. Its "
                             "rolling- and yawing-moment coefficients are not stored either way", "LAT.", "NA")
        configs.append(ConfigSpec(
            slug=cslug, name=" / ".join(group) or file_name, s_ref=ref.s_ref, b_ref=ref.b_ref, c_ref=ref.c_ref,
            mrp=(ref.mrp_x, 0.0 if ref.mrp_x is not None else None, ref.mrp_z),
            mrp_datum="DATCOM body-axis origin (X aft from the nose datum, Z up, as DATCOM's input)",
            description=f"created by importing {file_name} (Digital DATCOM, {lead.configuration} configuration"
                        f"{'; cases ' + '; '.join(group) if len(group) > 1 else ''})"))
        for case in group:
            blocks = [b for b in parsed.blocks if b.case == case]
            by_mach: dict[float, set[float | None]] = {}
            for b in blocks:
                by_mach.setdefault(b.condition.mach, set()).add(b.condition.altitude)
            several = any(len(a) > 1 for a in by_mach.values())
            base = opts.source if opts.source and len(cases) == 1 else \
                unique(slug_ends(f"datcom-{case or cslug}", limit=54)) if not opts.source else \
                unique(slug_ends(f"{opts.source}-{case}", limit=54))
            for alt in sorted({b.condition.altitude for b in blocks}, key=lambda a: -1.0 if a is None else a):
                sslug = base if not several else unique(f"{base}-alt-{0 if alt is None else round(alt)}m")
                slug_of[(case, alt)] = (cslug, sslug)
                if any(src.slug == sslug for src in sources):
                    continue
                res = [b.condition.reynolds_per_m for b in blocks if b.condition.altitude == alt]
                sources.append(SourceSpec(
                    slug=sslug, kind="estimated", name=f"Digital DATCOM: {case or file_name}"
                    + (f" at {alt:.0f} m" if several and alt is not None else ""),
                    facility=f"USAF Digital DATCOM {parsed.version}".strip(), method="DATCOM handbook methods",
                    citation=file_name, notes="; ".join(notes),
                    reynolds=None if res[0] is None else res[0] * ref.c_ref))
    rows, lines = [], []
    for v in values:
        cslug, sslug = slug_of[(v.case, v.altitude)]
        rows.append({"configuration": cslug, "source": sslug, "coefficient": v.coefficient, "mach": v.mach,
                     "alpha_deg": v.alpha_deg, "beta_deg": 0.0, "value": v.value,
                     "units": "per_deg" if v.per == "deg" else "per_rad", "axes": v.axes, "reynolds": v.reynolds})
        lines.append(v.line)
    return _store("datcom", file_name, sha, rows, lines, configs, sources, opts, notes, created_by)


# ---------------------------------------------------------------- DAVE-ML

_REF_VARS = {"s_ref": ("referencewingarea", "sref", "swing"), "b_ref": ("referencewingspan", "bref", "bwing"),
             "c_ref": ("referencewingchord", "cbar", "cref", "cbarw")}
_LENGTH_UNITS = {"m": 1.0, "ft": 0.3048, "in": 0.0254, "cm": 0.01, "mm": 0.001}


def _ref_from(model: daveml.Model) -> dict[str, float | None]:
    out: dict[str, float | None] = dict.fromkeys(_REF_VARS)
    for v in model.variables.values():
        key = next((k for k, ids in _REF_VARS.items() if v.var_id.lower() in ids or v.name.lower() in ids), None)
        if key is None or v.initial is None:
            continue
        unit = v.units.lower().rstrip("2").replace("^", "").replace("sq", "")
        factor = _LENGTH_UNITS.get(unit)
        if factor is None:
            continue
        out[key] = v.initial * (factor ** 2 if key == "s_ref" else factor)
    return out


def import_daveml(data: bytes, file_name: str, opts: ImportOptions, created_by: str = "") -> ImportResult:
    sha = hashlib.sha256(data).hexdigest()
    try:
        model = daveml.parse(data)
    except FormatError as exc:
        return _rejected("daveml", file_name, sha, exc.line, exc.message, exc.column, exc.value)
    notes: list[str] = []
    ref = _ref_from(model)
    title = model.name or file_name
    cslug = opts.configuration or slugify(title)
    sslug = opts.source or slugify(f"daveml-{title}")
    rows: list[dict[str, Any]] = []
    lines: list[int] = []
    for fn in model.functions:
        out_var = model.variables.get(fn.output)
        name = names.canonical(fn.output, out_var.name if out_var else "", fn.name)
        if name is None:
            notes.append(f"function {fn.name!r} ({fn.output}) not stored: no canonical coefficient name")
            continue
        dims: list[tuple[str, float]] = []
        for vid in fn.inputs:
            var = model.variables.get(vid)
            if var is None:
                return _rejected("daveml", file_name, sha, fn.line, f"function {fn.name!r} refers to undefined "
                                 f"variable {vid!r}", "varID", vid)
            dim = names.independent(vid, var.name, var.units)
            if dim is None:
                return _rejected("daveml", file_name, sha, fn.line, f"function {fn.name!r} depends on {vid!r} "
                                 f"({var.name}), which is not α, β or Mach: the store cannot index it", "varID", vid)
            dims.append(dim)
        units = "per_deg" if out_var is not None and names.per_degree(out_var.units) else "per_rad"
        for p, v, s in zip(fn.points, fn.values, fn.sigma, strict=True):
            row: dict[str, Any] = {"configuration": cslug, "source": sslug, "coefficient": name, "mach": 0.0,
                                   "alpha_deg": 0.0, "beta_deg": 0.0, "value": v, "units": units, "axes": "body"}
            for (axis_name, factor), x in zip(dims, p, strict=True):
                row[axis_name] = x * factor
            if s is not None:
                row["uncertainty"] = s
            rows.append(row)
            lines.append(fn.line)
    consts = [f"{v.var_id} = {v.initial}" for v in model.variables.values()
              if v.initial is not None and names.canonical(v.var_id, v.name) is not None]
    if consts:
        notes.append("constant outputs not stored (no table over α, β or Mach): " + ", ".join(consts))
    if model.check_cases:
        notes.append(f"{model.check_cases} checkData static shot(s) in the file (not stored)")
    configs = [ConfigSpec(slug=cslug, name=title, s_ref=ref["s_ref"], b_ref=ref["b_ref"], c_ref=ref["c_ref"],
                          description=f"created by importing {file_name} (DAVE-ML)")]
    sources = [SourceSpec(slug=sslug, kind=opts.kind or "estimated", name=f"DAVE-ML: {title}",
                          facility=model.author, method="DAVE-ML model", citation=file_name,
                          notes=model.description[:2000])]
    return _store("daveml", file_name, sha, rows, lines, configs, sources, opts, notes, created_by)


# ---------------------------------------------------------------- AVL

def import_avl(data: bytes, file_name: str, opts: ImportOptions, created_by: str = "") -> ImportResult:
    sha = hashlib.sha256(data).hexdigest()
    if opts.length_unit not in _LENGTH_UNITS:
        raise Invalid.at("length_unit", opts.length_unit, f"one of {', '.join(_LENGTH_UNITS)}")
    if opts.kind not in (None, "cfd", "estimated"):
        raise Invalid.at("kind", opts.kind, "an AVL source is cfd (vortex lattice) or estimated")
    try:
        case = avl.parse(datcom.decode(data))
    except FormatError as exc:
        return _rejected("avl", file_name, sha, exc.line, exc.message, exc.column, exc.value)
    k = _LENGTH_UNITS[opts.length_unit]
    title = case.configuration or file_name
    cslug = opts.configuration or slugify(title)
    sslug = opts.source or slugify(f"avl-{cslug}")
    rows = [{"configuration": cslug, "source": sslug, "coefficient": e.name, "mach": case.mach,
             "alpha_deg": case.alpha_deg, "beta_deg": case.beta_deg, "value": e.value, "units": "per_rad",
             "axes": e.axes} for e in case.entries]
    configs = [ConfigSpec(slug=cslug, name=title, s_ref=case.s_ref * k * k, b_ref=case.b_ref * k, c_ref=case.c_ref * k,
                          mrp=(case.xref * k, case.yref * k, case.zref * k),
                          mrp_datum="AVL geometry origin (X aft, Y right, Z up)",
                          description=f"created by importing {file_name} (AVL)")]
    sources = [SourceSpec(slug=sslug, kind=opts.kind or "cfd", name=f"AVL: {title}, run case {case.run_case}",
                          facility="AVL", method="vortex lattice", citation=file_name, notes="; ".join(case.notes))]
    return _store("avl", file_name, sha, rows, [e.line for e in case.entries], configs, sources, opts,
                  list(case.notes), created_by)


IMPORTERS: dict[str, Callable[[bytes, str, ImportOptions, str], ImportResult]] = {
    "datcom": import_datcom, "daveml": import_daveml, "avl": import_avl}


# ---------------------------------------------------------------- export

def _selection(db: Session, configuration: str, source: str) -> tuple[Configuration, Source, list[DerivativeValue]]:
    cfg = db.scalar(select(Configuration).where(Configuration.slug == configuration))
    if cfg is None:
        raise NotFound(f"no configuration with slug {configuration!r}",
                       [{"field": "configuration", "value": configuration, "message": "unknown slug"}])
    src = db.scalar(select(Source).where(Source.slug == source))
    if src is None:
        raise NotFound(f"no source with slug {source!r}", [{"field": "source", "value": source, "message": "unknown slug"}])
    rows = list(db.scalars(select(DerivativeValue).join(ValueSeries, IN_SERIES).where(
        ValueSeries.configuration_id == cfg.id, ValueSeries.source_id == src.id).order_by(
        DerivativeValue.coefficient, DerivativeValue.mach, DerivativeValue.alpha_deg, DerivativeValue.beta_deg)))
    if not rows:
        raise NotFound(f"no stored values for configuration {configuration!r} from source {source!r}",
                       [{"field": "source", "value": source, "message": "no values for this configuration"}])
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
    for name, rs in by.items():
        reg = registry.get(name)
        tables.append(daveml.ExportTable(
            coefficient=name, units="1/rad" if reg is not None and reg.angle_units and reg.variable else "ND",
            points=tuple((r.mach, r.alpha_deg, r.beta_deg) for r in rs), values=tuple(r.value for r in rs),
            sigma=tuple(r.uncertainty for r in rs),
            description=f"{name} ({rs[0].axes} axes), {reg.definition if reg else ''}; StabDB batches "
                        f"{', '.join(str(b) for b in sorted({r.batch_id for r in rs}))}"))
    header = daveml.ExportHeader(
        name=f"{cfg.name} — {src.name}", author="StabDB export", org=src.facility or "StabDB",
        created=date.today().isoformat(),
        description=f"Configuration {cfg.slug} (S = {cfg.s_ref} m², b = {cfg.b_ref} m, c̄ = {cfg.c_ref} m), "
                    f"source {src.slug} ({src.kind}). Derivatives per radian; α and β in degrees.",
        provenance=f"{src.kind} source {src.slug}: {src.name}; facility {src.facility}; method {src.method}; "
                   f"citation {src.citation}", s_ref=cfg.s_ref, b_ref=cfg.b_ref, c_ref=cfg.c_ref)
    return daveml.export(header, tables), notes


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
    """The notes as XML comments after the declaration (``--`` is not allowed inside a comment)."""
    if not notes:
        return xml
    head, _, rest = xml.partition("\n")
    comments = "".join(f"<!-- note: {escape_comment(n)} -->\n" for n in notes)
    return f"{head}\n{comments}{rest}"


def escape_comment(text: str) -> str:
    return text.replace("--", "- -")
