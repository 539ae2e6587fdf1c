"""What every import shares: the specs of what a file creates, the options, the result, slugs, and the one
door to the store (``store``: the ingestion path, one transaction for configuration, source, batch and values).

An import parses the whole file first (a malformed file is refused with its line number before anything is
touched), then writes through the ingestion path in one transaction: the configuration and source it
creates or reuses, the batch and every value commit together or not at all.
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from datetime import date
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError
from sqlalchemy import Connection, select

from app.configurations.geometry import add_geometry
from app.configurations.models import Configuration
from app.configurations.schemas import ConfigurationIn, DatcomGeometry
from app.configurations.service import add_configuration
from app.errors import Conflict, Invalid
from app.ingest.options import IngestOptions
from app.ingest.report import IngestReport
from app.ingest.service import ingest_rows
from app.sources.schemas import SourceIn
from app.sources.service import add_source, source_exists
from app.units import LENGTH_UNITS

__all__ = ["LENGTH_UNITS", "REF_TOLERANCE", "ConfigSpec", "ImportOptions", "ImportResult", "SourceSpec", "rejected",
           "slug_ends", "slugify", "store"]

M = TypeVar("M", bound=BaseModel)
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
    geometry: DatcomGeometry | None = None  # kept as a new geometry version (docs/estimation.md)
    geometry_origin: str = ""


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
    axes: str | None = None  # DAVE-ML: the axes of outputs whose file declares none (body | stability)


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


def rejected(fmt: str, file_name: str, sha: str, line: int | None, message: str, column: str | None = None,
              value: Any = None) -> ImportResult:
    where = f"line {line}: " if line else ""
    rep = IngestReport(status="rejected", file_name=file_name, sha256=sha, shape=fmt, error_count=1,
                       errors=[{"line": line, "column": column, "value": value, "message": message}],
                       message=f"{where}{message}; nothing was written")
    return ImportResult(fmt, rep, [], [])


def _validated(schema: type[M], what: str, values: dict[str, Any]) -> M:
    """The file's description of a configuration or source as the API would take it, or a 422 naming the field."""
    try:
        return schema.model_validate(values)
    except ValidationError as exc:
        e = exc.errors()[0]
        name = ".".join(str(p) for p in e["loc"])
        raise Invalid.at(f"{what}.{name}", e.get("input"), f"the file's {name}: {e['msg']}") from exc


def _ensure(conn: Connection, configs: Sequence[ConfigSpec], sources: Sequence[SourceSpec]) -> None:
    """Create what does not exist (through the configuration and source services, in this transaction); a
    reused configuration must have the file's reference dimensions."""
    for c in configs:
        row = conn.execute(select(Configuration.id, Configuration.s_ref, Configuration.b_ref, Configuration.c_ref)
                           .where(Configuration.slug == c.slug)).first()
        if row is None:
            if c.s_ref is None or c.b_ref is None or c.c_ref is None:
                raise Invalid.at("configuration", c.slug, "unknown configuration, and the file gives no complete "
                                 "reference geometry (S, b, c̄) to create it from: create it first or name one")
            cid = add_configuration(conn, _validated(ConfigurationIn, "configuration", dict(
                slug=c.slug, name=c.name[:200], vehicle_kind=c.vehicle_kind, description=c.description,
                s_ref=c.s_ref, b_ref=c.b_ref, c_ref=c.c_ref, mrp_x=c.mrp[0], mrp_y=c.mrp[1], mrp_z=c.mrp[2],
                mrp_datum=c.mrp_datum[:200])))
            if c.geometry is not None:
                add_geometry(conn, cid, c.geometry, c.geometry_origin)
            continue
        for label, have, want in (("s_ref", row.s_ref, c.s_ref), ("b_ref", row.b_ref, c.b_ref),
                                  ("c_ref", row.c_ref, c.c_ref)):
            if want is not None and abs(have - want) > REF_TOLERANCE * abs(have):
                raise Conflict(f"configuration {c.slug!r} has {label} = {have:.6g}, the file's values are referred to "
                               f"{want:.6g}: coefficients with different references cannot share a configuration",
                               [{"field": label, "value": want, "message": f"stored {have:.6g}"}])
        if c.geometry is not None:  # an existing configuration: a new version only when the file's geometry differs
            add_geometry(conn, row.id, c.geometry, c.geometry_origin, only_if_changed=True)
    for s in sources:
        if not source_exists(conn, s.slug):
            add_source(conn, _validated(SourceIn, "source", dict(
                slug=s.slug, kind=s.kind, name=s.name[:200], facility=s.facility[:200], method=s.method[:200],
                citation=s.citation, notes=s.notes, date=date.today().isoformat(), default_reynolds=s.reynolds)))


SAME_REFERENCE = 1e-6  # relative: a file's S, b and c̄ that name a stored configuration without being told


def _file_under_a_match(spec: ConfigSpec, rows: list[dict[str, Any]],
                        notes: list[str]) -> tuple[list[ConfigSpec], list[dict[str, Any]], list[str]]:
    """A file that names no configuration and would make a new one: filed under the one stored configuration with
    the same reference geometry (S, b, c̄ to 1e-6) when exactly one has it, preferring one whose name shares a word
    with the file's when several do; otherwise made new, and the notes say which and how to file it elsewhere."""
    from app.db import get_engine

    refs = (spec.s_ref, spec.b_ref, spec.c_ref)
    with get_engine().connect() as conn:
        if conn.execute(select(Configuration.id).where(Configuration.slug == spec.slug)).first() is not None:
            return [spec], rows, notes  # the name the file gives is stored: _ensure checks its references
        stored = conn.execute(select(Configuration.slug, Configuration.name, Configuration.s_ref, Configuration.b_ref,
                                     Configuration.c_ref)).all()
    same = [r for r in stored if None not in refs and all(
        abs(have - want) <= SAME_REFERENCE * abs(have) for have, want in zip((r.s_ref, r.b_ref, r.c_ref), refs,
                                                                              strict=True))]
    words = {w for w in re.split(r"[^a-z0-9]+", spec.name.lower()) if len(w) > 2}
    named = [r for r in same if words & set(re.split(r"[^a-z0-9]+", f"{r.name} {r.slug}".lower()))]
    pick = same if len(same) == 1 else named if len(named) == 1 else []
    if not pick:
        also = f" ({', '.join(repr(r.slug) for r in same)} have its S, b and c̄)" if same else ""
        return [spec], rows, [*notes, f"made the configuration {spec.slug!r}{also}; to file the values under another, "
                              "roll this batch back and import again with --configuration SLUG (configuration=SLUG)"]
    slug = pick[0].slug
    moved = [{**r, "configuration": slug} if r.get("configuration") == spec.slug else r for r in rows]
    return [replace(spec, slug=slug)], moved, [*notes, f"filed under the stored configuration {slug!r}: it has the "
                                               "file's S, b and c̄; give --configuration SLUG to file it elsewhere"]


def store(fmt: str, file_name: str, sha: str, rows: list[dict[str, Any]], lines: list[int],
           configs: list[ConfigSpec], sources: list[SourceSpec], opts: ImportOptions, notes: list[str],
           created_by: str, mach_independent: tuple[str, ...] = ()) -> ImportResult:
    if not rows:
        return rejected(fmt, file_name, sha, None, "the file holds no value that maps to a canonical coefficient"
                         + (f" ({'; '.join(notes)})" if notes else ""))
    if opts.configuration is None and len(configs) == 1:
        configs, rows, notes = _file_under_a_match(configs[0], rows, notes)
    iopts = IngestOptions(on_conflict=opts.on_conflict, dry_run=opts.dry_run, mach_independent=mach_independent)
    # Idempotency key: the file and where it goes (the same file into another configuration is another write).
    sha = hashlib.sha256(f"{sha}|{configs[0].slug}|{','.join(s.slug for s in sources)}".encode()).hexdigest()

    def prepare(conn: Connection) -> None:
        _ensure(conn, configs, sources)

    report = ingest_rows(rows, file_name, iopts, created_by=created_by, kind=fmt, sha256=sha, lines=lines,
                         prepare=prepare)
    return ImportResult(fmt, report, [c.slug for c in configs], [s.slug for s in sources], notes)


