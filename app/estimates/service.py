"""Estimates on request (docs/estimation.md, "Estimates on request"): a DATCOM deck, or a stored configuration's
geometry and flight conditions, through the DATCOM methods (``app.estimation.estimate``) into an ``estimated``
source, stored through the one ingest path like an import (``app.formats.common.store``). A dry run answers the
tables and stores nothing."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from sqlalchemy.orm import Session

from app.configurations.geometry import from_deck_case, latest
from app.configurations.schemas import DatcomGeometry
from app.configurations.service import configuration_ref
from app.errors import Invalid, NotFound
from app.estimation.deck import Case, DeckError, parse_deck
from app.estimation.estimate import DIM_METRES, Estimate, Refused, estimate
from app.formats.common import ConfigSpec, ImportOptions, ImportResult, SourceSpec, rejected, slug_ends, slugify, store

FORMAT = "estimate"


@dataclass(frozen=True)
class EstimateResult:
    result: ImportResult
    estimate: Estimate | None

    def as_dict(self) -> dict[str, Any]:
        d = self.result.as_dict()
        e = self.estimate
        d["estimate"] = None if e is None else {
            "configuration": e.configuration, "mach": list(e.machs), "alpha_deg": list(e.alphas_deg),
            "values": {k: list(v) for k, v in e.values.items()}, "sections": {k: list(v) for k, v in e.sections.items()},
            "parts": {k: list(v) for k, v in e.parts.items()}, "notes": list(e.notes)}
        return d

    @property
    def ok(self) -> bool:
        return self.result.ok


def _refusal(file_name: str, sha: str, exc: Refused | DeckError) -> EstimateResult:
    if isinstance(exc, DeckError):
        res = rejected(FORMAT, file_name, sha, exc.line, exc.message, f"column {exc.column}")
    else:
        res = rejected(FORMAT, file_name, sha, None, str(exc), f"${exc.namelist}" + (f" {exc.variable}" if
                                                                                   exc.variable else ""))
    return EstimateResult(res, None)


def _rows(e: Estimate, configuration: str, source: str) -> list[dict[str, Any]]:
    return [{"configuration": configuration, "source": source, "coefficient": name, "mach": mach, "alpha_deg": alpha,
             "beta_deg": 0.0, "value": values[i], "units": "per_rad", "axes": "stability"}
            for name, values in e.values.items() for i, mach in enumerate(e.machs) for alpha in e.alphas_deg]


def _source(e: Estimate, slug: str, what: str) -> SourceSpec:
    sections = sorted({s for secs in e.sections.values() for s in secs}, key=lambda s: [int(p) for p in s.split(".")])
    return SourceSpec(slug=slug, kind="estimated", name=f"StabDB DATCOM-method estimate: {what}"[:200],
                      facility="StabDB estimate (USAF DATCOM methods)",
                      method=f"USAF DATCOM {', '.join(sections)}"[:200], citation="USAF Stability and Control DATCOM "
                      "(1978 revision); docs/estimation.md", notes="; ".join(e.notes))


def _reference(e_case: Case | DatcomGeometry, e: Estimate) -> tuple[float | None, float | None, float | None]:
    """(S, b, c̄) [m², m, m] of the estimate's reference: OPTINS where given, else the wing's (DATCOM's defaults)."""
    nl = e_case.namelists
    dim = e_case.dim
    k = DIM_METRES[dim]
    opt = nl.get("OPTINS", {})
    wing = nl.get("WGPLNF", {})

    def first(v: Any) -> float | None:
        v = v[0] if isinstance(v, (tuple, list)) else v
        return None if v is None or isinstance(v, bool) else float(v)

    cr, ct, s = (first(wing.get(n)) for n in ("CHRDR", "CHRDTP", "SSPN"))
    area = (cr + ct) * s if cr and ct is not None and s else None
    lam = ct / cr if cr and ct is not None else None
    mac = 2 / 3 * cr * (1 + lam + lam * lam) / (1 + lam) if cr and lam is not None else None
    sref = first(opt.get("SREF")) or area
    cbar = first(opt.get("CBARR")) or mac
    bref = first(opt.get("BLREF")) or (2 * s if s else None)
    return (None if sref is None else sref * k * k, None if bref is None else bref * k, None if cbar is None else cbar * k)


def _store(e: Estimate, geom: Case | DatcomGeometry, file_name: str, sha: str, configuration: str | None,
           source: str | None, new_config: ConfigSpec | None, opts: ImportOptions, created_by: str,
           what: str) -> EstimateResult:
    cslug = configuration or (new_config.slug if new_config else "")
    sslug = source or slug_ends(f"estimate-{slugify(what)}", limit=54)
    s_ref, b_ref, c_ref = _reference(geom, e)
    configs = [new_config or ConfigSpec(slug=cslug, name=cslug, s_ref=s_ref, b_ref=b_ref, c_ref=c_ref)]
    rows = _rows(e, cslug, sslug)
    res = store(FORMAT, file_name, sha, rows, list(range(1, len(rows) + 1)), configs, [_source(e, sslug, what)],
                opts, list(e.notes), created_by)
    return EstimateResult(res, e)


def estimate_deck(data: bytes, file_name: str, opts: ImportOptions, created_by: str = "",
                  case_number: int | None = None) -> EstimateResult:
    """Estimate one case of a Digital DATCOM input deck (``case_number``, 1-based; needed when the deck has
    several) and store it: into ``opts.configuration`` when named (its reference dimensions must agree), else a
    new configuration with the deck's geometry."""
    sha = hashlib.sha256(data).hexdigest()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        return EstimateResult(rejected(FORMAT, file_name, sha, None, f"the deck is not UTF-8 text ({exc.reason})"), None)
    try:
        deck = parse_deck(text)
    except DeckError as exc:
        return _refusal(file_name, sha, exc)
    if not deck.cases:
        return EstimateResult(rejected(FORMAT, file_name, sha, None, "the deck holds no case"), None)
    if case_number is None and len(deck.cases) > 1:
        raise Invalid.at("case", None, f"the deck holds {len(deck.cases)} cases: name the one to estimate (1-"
                         f"{len(deck.cases)})")
    n = case_number or 1
    if not 1 <= n <= len(deck.cases):
        raise Invalid.at("case", n, f"the deck holds {len(deck.cases)} case(s)")
    case = deck.cases[n - 1]
    try:
        e = estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca})
    except Refused as exc:
        return _refusal(file_name, sha, exc)
    what = case.caseid or file_name
    s_ref, b_ref, c_ref = _reference(case, e)
    k = DIM_METRES[case.dim]
    syn: Mapping[str, Any] = case.namelists.get("SYNTHS", {})
    xcg, zcg = (float(v) * k if isinstance(v, (int, float)) and not isinstance(v, bool) else 0.0
                for v in (syn.get("XCG"), syn.get("ZCG")))
    # a new configuration is created with the deck's geometry; a named existing one gets it as a new version
    # when it differs, and must have the same reference dimensions
    spec = ConfigSpec(slug=opts.configuration or slug_ends(slugify(what), limit=60), name=what[:200], s_ref=s_ref,
                      b_ref=b_ref, c_ref=c_ref, mrp=(xcg, 0.0, zcg),
                      mrp_datum="DATCOM body-axis origin (X aft from the nose datum, Z up)",
                      description=f"created by a DATCOM-method estimate of {file_name}",
                      geometry=from_deck_case(case), geometry_origin=f"estimate of {file_name}")
    return _store(e, case, file_name, sha, spec.slug, opts.source, spec, opts, created_by, what)


def estimate_stored(db: Session, slug: str, mach: list[float], alpha_deg: list[float], opts: ImportOptions,
                    created_by: str = "") -> EstimateResult:
    """Estimate a stored configuration from its latest geometry at the given conditions, and store it there."""
    ref = configuration_ref(db, slug)
    have = latest(db, ref.id)
    if have is None:
        raise NotFound(f"configuration {slug!r} has no geometry to estimate from",
                       [{"field": "configuration", "value": slug, "message": "no geometry stored"}])
    version, doc = have
    geom = DatcomGeometry.model_validate(doc)
    namelists = {k: {n: tuple(v) if isinstance(v, list) else v for n, v in vs.items()} for k, vs in geom.namelists.items()}
    body = json.dumps({"geometry": doc, "mach": mach, "alpha_deg": alpha_deg}, sort_keys=True).encode()
    sha = hashlib.sha256(body).hexdigest()
    file_name = f"{slug} geometry v{version}"
    try:
        e = estimate(namelists, geom.dim, machs=tuple(mach), alphas_deg=tuple(alpha_deg),
                     naca={c.surface: c.designation for c in geom.naca})
    except Refused as exc:
        return _refusal(file_name, sha, exc)
    return _store(e, geom, file_name, sha, slug, opts.source, None,
                  ImportOptions(configuration=slug, source=opts.source, on_conflict=opts.on_conflict,
                                dry_run=opts.dry_run), created_by, f"{slug} geometry v{version}")


def estimate_for_analysis(db: Session, configuration_id: int, slug: str, mach: float,
                          alpha_deg: float) -> tuple[Estimate, int]:
    """The estimate of a stored configuration at one condition, for a modal analysis to fill what the store lacks
    (``fill_missing: "estimate"``); nothing is stored. Raises ``Invalid`` on ``stored.fill_missing`` when the
    configuration has no geometry or the methods refuse it there."""
    have = latest(db, configuration_id)
    if have is None:
        raise Invalid.at("stored.fill_missing", "estimate", f"configuration {slug!r} has no geometry to estimate "
                         "from: add one (PUT /api/v1/configurations/{slug}/geometry) or leave fill_missing out")
    version, doc = have
    geom = DatcomGeometry.model_validate(doc)
    namelists = {k: {n: tuple(v) if isinstance(v, list) else v for n, v in vs.items()} for k, vs in geom.namelists.items()}
    try:
        e = estimate(namelists, geom.dim, machs=(mach,), alphas_deg=(alpha_deg,),
                     naca={c.surface: c.designation for c in geom.naca})
    except Refused as exc:
        raise Invalid.at("stored.fill_missing", "estimate", f"the DATCOM methods cannot estimate {slug!r} here: "
                         f"{exc}") from exc
    return e, version
