"""Estimates on request (docs/estimation.md, "Estimates on request"): a DATCOM deck, or a stored configuration's
geometry and flight conditions, through the DATCOM methods (``app.aerodynamics.estimate``) into an ``estimated``
source, stored through the one ingest path like an import (``app.formats.common.store``). A dry run answers the
tables and stores nothing."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from sqlalchemy.orm import Session

from app.aerodynamics import DIM_METRES, Estimate, Refused, estimate
from app.atmosphere import isa
from app.configurations.deck import Case, Deck, DeckError, parse_deck
from app.configurations.geometry import from_deck_case, latest
from app.configurations.schemas import DatcomGeometry
from app.configurations.service import configuration_ref
from app.errors import Invalid, NotFound
from app.estimates import digital_datcom
from app.formats import datcom_echo
from app.formats.common import (
    REF_TOLERANCE,
    ConfigSpec,
    ImportOptions,
    ImportResult,
    SourceSpec,
    rejected,
    slug_ends,
    slugify,
    store,
)
from app.formats.import_datcom import datcom_batch

FORMAT = "estimate"


@dataclass
class EstimateResult(ImportResult):
    """An import's result (the values stored as any import stores them) with the estimate's tables."""

    estimate: Estimate | None = None

    @classmethod
    def of(cls, res: ImportResult, e: Estimate | None) -> EstimateResult:
        return cls(res.format, res.report, res.configurations, res.sources, res.notes, e)

    def as_dict(self) -> dict[str, Any]:
        d = super().as_dict()
        e = self.estimate
        d["estimate"] = None if e is None else {
            "configuration": e.configuration, "mach": list(e.machs), "alpha_deg": list(e.alphas_deg),
            "values": {k: [list(a) for a in v] for k, v in e.values.items()},
            "sections": {k: list(v) for k, v in e.sections.items()},
            "parts": {k: list(v) for k, v in e.parts.items()}, "notes": list(e.notes)}
        return d


def _refusal(file_name: str, sha: str, exc: Refused | DeckError) -> EstimateResult:
    if isinstance(exc, DeckError):
        res = rejected(FORMAT, file_name, sha, exc.line, exc.message, f"column {exc.column}")
    else:
        res = rejected(FORMAT, file_name, sha, None, str(exc), f"${exc.namelist}" + (f" {exc.variable}" if
                                                                                   exc.variable else ""))
    return EstimateResult.of(res, None)


def _rows(e: Estimate, configuration: str, source: str) -> list[dict[str, Any]]:
    return [{"configuration": configuration, "source": source, "coefficient": name, "mach": mach, "alpha_deg": alpha,
             "beta_deg": 0.0, "value": values[i][j], "units": "per_rad", "axes": "stability"}
            for name, values in e.values.items() for i, mach in enumerate(e.machs)
            for j, alpha in enumerate(e.alphas_deg)]


def _source(e: Estimate, slug: str, what: str) -> SourceSpec:
    sections = sorted({s for secs in e.sections.values() for s in secs}, key=lambda s: [int(p) for p in s.split(".")])
    return SourceSpec(slug=slug, kind="estimated", name=f"StabDB DATCOM-method estimate: {what}"[:200],
                      facility="StabDB estimate (USAF DATCOM methods)",
                      method=f"USAF DATCOM {', '.join(sections)}"[:200], citation="USAF Stability and Control DATCOM "
                      "(1978 revision); docs/estimation.md", notes="; ".join(e.notes))


def _store(e: Estimate, config: ConfigSpec, file_name: str, sha: str, opts: ImportOptions, created_by: str,
           what: str) -> EstimateResult:
    """Store the estimate's values into ``config`` (created, or checked against its reference dimensions) as the
    source ``opts.source`` (default: named after ``what``), through the import path."""
    sslug = opts.source or slug_ends(f"estimate-{slugify(what)}", limit=54)
    rows = _rows(e, config.slug, sslug)
    res = store(FORMAT, file_name, sha, rows, list(range(1, len(rows) + 1)), [config], [_source(e, sslug, what)],
                opts, list(e.notes), created_by)
    return EstimateResult.of(res, e)


OUTPUT_WITHOUT_ECHO = ("a Digital DATCOM output without its input echo (\"LIST OF ALL INPUT CARDS\"): store "
                       "DATCOM's own tables with `stabdb import datcom FILE` (POST /api/v1/import/datcom), or give "
                       "the input deck to estimate")
FROM_ECHO = ("the deck was rebuilt from the Digital DATCOM output's input echo; DATCOM's own tables in that file are "
             "stored with `stabdb import datcom FILE`")


def estimate_deck(data: bytes, file_name: str, opts: ImportOptions, created_by: str = "",
                  case_number: int | None = None, engine: str = "stabdb", datcom: Path | None = None,
                  timeout_s: float = 30.0) -> EstimateResult:
    """Estimate one case of a Digital DATCOM input deck (``case_number``, 1-based; needed when the deck has
    several) and store it: into ``opts.configuration`` when named (its reference dimensions must agree), else a
    new configuration with the deck's geometry. ``engine``: ``stabdb`` (our DATCOM methods), ``digital-datcom``
    (the program ``datcom`` run on the deck, its print file read as ``stabdb import datcom`` reads it) or ``both``
    (the two, as two estimated sources of the one configuration, in one batch).

    The steps: the deck read (``_read_deck``), its case chosen (``_case``), our estimate (``_ours``), and the
    program's run beside it (``_with_program``)."""
    if engine not in digital_datcom.ENGINES:
        raise Invalid.at("engine", engine, f"one of {', '.join(digital_datcom.ENGINES)}")
    exe = digital_datcom.executable(datcom) if engine != "stabdb" else None  # refused before any work
    sha = hashlib.sha256(data).hexdigest()
    read = _read_deck(data, file_name, sha)
    if isinstance(read, EstimateResult):
        return read
    text, echoed, deck = read
    n, case = _case(deck, case_number)
    what = case.caseid or file_name
    cslug = opts.configuration or slug_ends(slugify(what), limit=60)
    e: Estimate | None = None
    spec: ConfigSpec | None = None
    rows: list[dict[str, Any]] = []
    sources: list[SourceSpec] = []
    notes: list[str] = []
    if engine != "digital-datcom":
        try:
            e, spec = _ours(case, file_name, cslug, what, echoed is not None)
        except Refused as exc:
            return _refusal(file_name, sha, exc)
        sslug = opts.source or slug_ends(f"estimate-{slugify(what)}", limit=54)
        rows, sources, notes = _rows(e, cslug, sslug), [_source(e, sslug, what)], list(e.notes)
    if exe is None:
        assert spec is not None
        res = store(FORMAT, file_name, sha, rows, list(range(1, len(rows) + 1)), [spec], sources, opts, notes,
                    created_by)
        return EstimateResult.of(res, e)
    if len(deck.cases) > 1 and sum((c.caseid or "").strip() == (case.caseid or "").strip() for c in deck.cases) > 1:
        raise Invalid.at("case", n, "Digital DATCOM's print file tells the cases apart by their CASEID titles, and "
                         "this case's title is not its own: give each case of the deck its own CASEID card")
    return _with_program(exe, text, timeout_s, file_name, sha, engine, opts, created_by, case, cslug, what, e, spec,
                         rows, sources, notes)


def _read_deck(data: bytes, file_name: str, sha: str) -> tuple[str, str | None, Deck] | EstimateResult:
    """The deck's text, the deck rebuilt from a print file's input echo (or None: the file is a deck) and the deck
    parsed; or the refusal to answer."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        return EstimateResult.of(rejected(FORMAT, file_name, sha, None, f"the deck is not UTF-8 text ({exc.reason})"),
                                 None)
    echoed = None
    if datcom_echo.is_output(text):  # a print file (for006.dat): its input echo is the deck it was made from
        echoed = datcom_echo.deck_from_output(text)
        if echoed is None:
            return EstimateResult.of(rejected(FORMAT, file_name, sha, None, OUTPUT_WITHOUT_ECHO), None)
        text = echoed
    try:
        deck = parse_deck(text)
    except DeckError as exc:
        return _refusal(file_name, sha, exc)
    if not deck.cases:
        return EstimateResult.of(rejected(FORMAT, file_name, sha, None, "the deck holds no case"), None)
    return text, echoed, deck


def _case(deck: Deck, case_number: int | None) -> tuple[int, Case]:
    """The deck's case to estimate and its 1-based number (refused naming ``case``)."""
    if case_number is None and len(deck.cases) > 1:
        raise Invalid.at("case", None, f"the deck holds {len(deck.cases)} cases: name the one to estimate (1-"
                         f"{len(deck.cases)})")
    n = case_number or 1
    if not 1 <= n <= len(deck.cases):
        raise Invalid.at("case", n, f"the deck holds {len(deck.cases)} case(s)")
    return n, deck.cases[n - 1]


def _ours(case: Case, file_name: str, cslug: str, what: str, from_echo: bool) -> tuple[Estimate, ConfigSpec]:
    """Our DATCOM-method estimate of the case (may raise ``Refused``) and the configuration it goes into: a new
    one is created with the deck's geometry; a named existing one gets it as a new version when it differs, and
    must have the same reference dimensions."""
    reynolds, note = deck_reynolds(case)
    e = _with_note(estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca},
                            reynolds_per_m=reynolds), note)
    if from_echo:
        e = replace(e, notes=(*e.notes, FROM_ECHO))
    x_cg, z_cg = e.moment_centre
    spec = ConfigSpec(slug=cslug, name=what[:200], s_ref=e.s_ref, b_ref=e.b_ref, c_ref=e.c_ref,
                      mrp=(x_cg, 0.0, z_cg), mrp_datum="DATCOM body-axis origin (X aft from the nose datum, Z up)",
                      description=f"created by a DATCOM-method estimate of {file_name}",
                      geometry=from_deck_case(case), geometry_origin=f"estimate of {file_name}")
    return e, spec


def _with_program(exe: Path, text: str, timeout_s: float, file_name: str, sha: str, engine: str, opts: ImportOptions,
                  created_by: str, case: Case, cslug: str, what: str, e: Estimate | None, spec: ConfigSpec | None,
                  rows: list[dict[str, Any]], sources: list[SourceSpec], notes: list[str]) -> EstimateResult:
    """Digital DATCOM run on the deck, its print file read as ``stabdb import datcom`` reads it, and stored as its
    own estimated source beside ours (``rows``, ``sources``, ``notes``: empty for ``engine`` digital-datcom), in
    one batch."""
    default = f"digital-datcom-{slugify(what)}"
    dslug = (opts.source if engine == "digital-datcom" else f"{opts.source}-digital-datcom") if opts.source else default
    ran = digital_datcom.run(exe, text, timeout_s)
    batch = datcom_batch(ran.output, f"{file_name} (Digital DATCOM run)", replace(
        opts, configuration=cslug, source=slug_ends(dslug, limit=54)), case.caseid or "")
    if isinstance(batch, ImportResult):  # the program's print file could not be read: said as the importer says it
        return EstimateResult.of(batch, e)
    run_notes = [f"Digital DATCOM {batch.version or '(no version line)'}: the executable {ran.executable} (sha256 "
                 f"{ran.executable_sha256[:16]}) ran on the deck (sha256 {sha[:16]}) in {ran.seconds:.2f} s; its print "
                 "file is read as `stabdb import datcom` reads it", *batch.notes]
    program = [replace(s, name=f"Digital DATCOM run: {what}"[:200], citation=file_name, notes="; ".join(run_notes),
                       method=f"Digital DATCOM {batch.version} ({ran.executable}, sha256 {ran.executable_sha256[:16]}) "
                              f"on deck sha256 {sha[:16]}"[:200]) for s in batch.sources]
    if spec is None:
        configs = batch.configs
    else:
        configs = [spec]  # the program's rows go into our configuration: the same deck, the same references
        theirs = batch.configs[0] if batch.configs else None
        if theirs is not None and any(a is not None and b is not None and abs(a - b) > REF_TOLERANCE * abs(a) for a, b
                                      in ((spec.s_ref, theirs.s_ref), (spec.c_ref, theirs.c_ref), (spec.b_ref,
                                                                                                     theirs.b_ref))):
            run_notes.append(f"Digital DATCOM printed other reference dimensions (S {theirs.s_ref}, c {theirs.c_ref}, "
                             f"b {theirs.b_ref} in m) than the estimate read (S {spec.s_ref}, c {spec.c_ref}, b "
                             f"{spec.b_ref})")
    lines = list(range(1, len(rows) + 1)) + batch.lines
    res = store(FORMAT, file_name, hashlib.sha256(f"{sha}|{engine}".encode()).hexdigest(), rows + batch.rows, lines,
                configs, sources + program, opts, notes + run_notes, created_by)
    return EstimateResult.of(res, e)


def isa_reynolds(altitude_m: float, machs: tuple[float, ...]) -> tuple[float, ...]:
    """The Reynolds number per metre [1/m] at each Mach number in the ISA at ``altitude_m`` [m] (ambiance):
    ρ a M / μ. What an estimate takes when the deck gives no $FLTCON RNNUB (DATCOM computes it from its standard
    atmosphere the same way)."""
    rho, a, mu = isa(altitude_m)
    return tuple(rho * a * m / mu for m in machs)


def deck_reynolds(case: Case, machs: tuple[float, ...] | None = None) -> tuple[tuple[float, ...] | None, str | None]:
    """A deck without RNNUB but with an altitude: the Reynolds numbers per metre at its Mach numbers (or
    ``machs``) in the ISA at its first altitude, and the note that says so; otherwise nothing (the deck's own
    RNNUB, or no CD)."""
    fltcon: Mapping[str, object] = case.namelists.get("FLTCON", {})
    raw_alt, raw_machs = fltcon.get("ALT"), fltcon.get("MACH")
    alts = raw_alt if isinstance(raw_alt, tuple) else (raw_alt,)
    deck_machs = tuple(m for m in (raw_machs if isinstance(raw_machs, tuple) else (raw_machs,)) if isinstance(m, float))
    if fltcon.get("RNNUB") is not None or not isinstance(alts[0], float) or not deck_machs:
        return None, None
    metres = alts[0] * DIM_METRES[case.dim]
    note = (f"$FLTCON RNNUB not given: the Reynolds number from the ISA at ALT(1) = {alts[0]:g} ({metres:.0f} m)"
            + (", the first of the deck's altitudes" if len(alts) > 1 else ""))
    return isa_reynolds(metres, deck_machs if machs is None else machs), note


def _with_note(e: Estimate, note: str | None) -> Estimate:
    return e if note is None or "CD" not in e.values else replace(e, notes=(*e.notes, note))


def _stored_geometry(db: Session, configuration_id: int) -> tuple[int, dict[str, object], DatcomGeometry] | None:
    """The configuration's latest geometry: its version, the stored document and the document validated."""
    have = latest(db, configuration_id)
    if have is None:
        return None
    version, doc = have
    return version, doc, DatcomGeometry.model_validate(doc)


def _estimate_geometry(geom: DatcomGeometry, machs: tuple[float, ...], alphas_deg: tuple[float, ...],
                       altitude_m: float | None = None) -> Estimate:
    """The DATCOM-method estimate of a geometry document at the given conditions (may raise ``Refused``); with
    ``altitude_m`` [m], its drag too (the Reynolds number from the ISA there)."""
    namelists = {k: {n: tuple(v) if isinstance(v, list) else v for n, v in vs.items()} for k, vs in geom.namelists.items()}
    reynolds = isa_reynolds(altitude_m, machs) if altitude_m is not None else None
    e = estimate(namelists, geom.dim, machs=machs, alphas_deg=alphas_deg,
                 naca={c.surface: c.designation for c in geom.naca}, reynolds_per_m=reynolds)
    return _with_note(e, None if altitude_m is None else f"the Reynolds number from the ISA at {altitude_m:g} m")


def estimate_stored(db: Session, slug: str, mach: list[float], alpha_deg: list[float], opts: ImportOptions,
                    created_by: str = "", altitude_m: float | None = None) -> EstimateResult:
    """Estimate a stored configuration from its latest geometry at the given conditions, and store it there."""
    stored = _stored_geometry(db, configuration_ref(db, slug).id)
    if stored is None:
        raise NotFound(f"configuration {slug!r} has no geometry to estimate from",
                       [{"field": "configuration", "value": slug, "message": "no geometry stored"}])
    version, doc, geom = stored
    sha = hashlib.sha256(json.dumps({"geometry": doc, "mach": mach, "alpha_deg": alpha_deg, "altitude_m": altitude_m},
                                    sort_keys=True).encode()).hexdigest()
    file_name = f"{slug} geometry v{version}"
    try:
        e = _estimate_geometry(geom, tuple(mach), tuple(alpha_deg), altitude_m)
    except Refused as exc:
        return _refusal(file_name, sha, exc)
    config = ConfigSpec(slug=slug, name=slug, s_ref=e.s_ref, b_ref=e.b_ref, c_ref=e.c_ref)  # checked, not created
    return _store(e, config, file_name, sha, opts, created_by, file_name)


def estimate_for_analysis(db: Session, configuration_id: int, slug: str, mach: float, alpha_deg: float,
                          altitude_m: float | None = None) -> tuple[Estimate, int]:
    """The estimate of a stored configuration at one condition, for a modal analysis to fill what the store lacks
    (``fill_missing: "estimate"``); nothing is stored. Raises ``Invalid`` on ``stored.fill_missing`` when the
    configuration has no geometry or the methods refuse it there."""
    stored = _stored_geometry(db, configuration_id)
    if stored is None:
        raise Invalid.at("stored.fill_missing", "estimate", f"configuration {slug!r} has no geometry to estimate "
                         "from: add one (PUT /api/v1/configurations/{slug}/geometry) or leave fill_missing out")
    version, _, geom = stored
    try:
        e = _estimate_geometry(geom, (mach,), (alpha_deg,), altitude_m)
    except Refused as exc:
        raise Invalid.at("stored.fill_missing", "estimate", f"the DATCOM methods cannot estimate {slug!r} here: "
                         f"{exc}") from exc
    return e, version
