"""Import a Digital DATCOM print file (app.formats.datcom reads it; docs/formats.md says what is stored)."""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from typing import Any

from app.configurations.deck import Case, DeckError, parse_deck
from app.configurations.geometry import from_deck_case
from app.errors import Invalid
from app.formats import datcom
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
from app.formats.datcom_echo import deck_from_output
from app.formats.errors import FormatError


@dataclass(frozen=True)
class Batch:
    """What an import of a print file stores: its rows (with their lines), configurations and sources."""

    sha: str
    version: str  # the program's version line (e.g. "REV. JAN 96")
    rows: list[dict[str, Any]]
    lines: list[int]
    configs: list[ConfigSpec]
    sources: list[SourceSpec]
    notes: list[str]


def import_datcom(data: bytes, file_name: str, opts: ImportOptions, created_by: str = "") -> ImportResult:
    b = datcom_batch(data, file_name, opts)
    if isinstance(b, ImportResult):
        return b
    return store("datcom", file_name, b.sha, b.rows, b.lines, b.configs, b.sources, opts, b.notes, created_by)


def datcom_batch(data: bytes, file_name: str, opts: ImportOptions, case: str | None = None) -> Batch | ImportResult:
    """A print file read into what its import stores (or the rejected result): every case, or only the case with
    the CASEID title ``case`` (an estimate's Digital DATCOM engine, docs/estimation.md)."""
    sha = hashlib.sha256(data).hexdigest()
    try:
        text = datcom.decode(data)
        parsed = datcom.parse(text)
        values, notes = datcom.values(parsed)
    except FormatError as exc:
        return rejected("datcom", file_name, sha, exc.line, exc.message, exc.column, exc.value)
    if case is not None:
        values = [v for v in values if v.case.strip() == case.strip()]
    cases = list(dict.fromkeys(v.case for v in values))
    deck_cases = _echoed_cases(text, notes)
    grouped = _configurations(parsed, cases, file_name, sha)
    if isinstance(grouped, ImportResult):
        return grouped
    groups, first = grouped
    if opts.configuration and len(groups) > 1:
        raise Invalid.at("configuration", opts.configuration, f"the file holds {len(groups)} configurations "
                         f"(cases {'; '.join(' + '.join(g) for g in groups.values())}); one configuration slug "
                         "cannot name them all: omit it to get one configuration per geometry")
    configs: list[ConfigSpec] = []
    sources: list[SourceSpec] = []
    slugs = _Slugs()
    stem = slugify(file_name.rsplit(".", 1)[0])
    for group in groups.values():
        lead = first[group[0]]
        cslug = opts.configuration or slugs.unique(slug_ends(group[0], stem))
        config = _configuration(lead, group, cslug, file_name, sha, opts, deck_cases, notes)
        if isinstance(config, ImportResult):
            return config
        configs.append(config)
        for c in group:
            _case_sources(parsed, c, lead.condition, cslug, len(cases) == 1, file_name, opts, notes, slugs, sources)
    rows, lines = [], []
    for v in values:
        cslug, sslug = slugs.of[(v.case, v.altitude)]
        rows.append({"configuration": cslug, "source": sslug, "coefficient": v.coefficient, "mach": v.mach,
                     "alpha_deg": v.alpha_deg, "beta_deg": 0.0, "value": v.value,
                     "units": "per_deg" if v.per == "deg" else "per_rad", "axes": v.axes, "reynolds": v.reynolds})
        lines.append(v.line)
    return Batch(sha, parsed.version, rows, lines, configs, sources, notes)


def _configurations(parsed: datcom.DatcomFile, cases: list[str], file_name: str,
                    sha: str) -> tuple[dict[tuple[Any, ...], list[str]], dict[str, datcom.Block]] | ImportResult:
    """The cases grouped by configuration, and the block of each case with the most components (or the rejected
    result when a case changes its reference dimensions between blocks).

    A configuration is its geometry: the reference dimensions, the components and the geometry cards of
    the input echo. Cases that share them are one configuration with several conditions (one source per
    case); cases that do not are separate configurations, each with its own slug (docs/formats.md)."""
    groups: dict[tuple[Any, ...], list[str]] = {}
    first: dict[str, datcom.Block] = {}
    for case in cases:
        blocks = [b for b in parsed.blocks if b.case == case]
        ref = blocks[0].condition
        for b in blocks[1:]:
            c = b.condition
            if any((x is not None and y is not None and abs(x - y) > REF_TOLERANCE * abs(x)) or (x is None) != (y is None)
                   for x, y in ((ref.s_ref, c.s_ref), (ref.b_ref, c.b_ref), (ref.c_ref, c.c_ref))):
                return rejected("datcom", file_name, sha, c.line, f"case {case!r} changes its reference dimensions "
                                 f"between blocks (line {ref.line} and line {c.line})")
        full = max(blocks, key=lambda b: b.components)
        first[case] = full
        key = (full.configuration, full.geometry, *(None if x is None else float(f"{x:.4g}") for x in
                                                    (ref.s_ref, ref.c_ref, ref.b_ref, ref.mrp_x, ref.mrp_z)))
        groups.setdefault(key, []).append(case)
    return groups, first


@dataclass
class _Slugs:
    """The slugs one import hands out (configurations and sources alike, each once), and the (configuration,
    source) of each (case, altitude)."""

    used: set[str] = field(default_factory=set)
    of: dict[tuple[str, float | None], tuple[str, str]] = field(default_factory=dict)

    def unique(self, slug: str) -> str:
        out, n = slug, 1
        while out in self.used:
            n += 1
            out = f"{slug[:58].rstrip('-')}-dup{n}"
        self.used.add(out)
        return out


def _configuration(lead: datcom.Block, group: list[str], cslug: str, file_name: str, sha: str, opts: ImportOptions,
                   deck_cases: dict[str, Case], notes: list[str]) -> ConfigSpec | ImportResult:
    """The configuration of a group of cases, from its lead block and the echoed deck's geometry (a case the echo
    lacks is noted); rejected when it prints no lateral reference length and no configuration is named."""
    ref = lead.condition
    if ref.b_ref is None and opts.configuration is None:
        return rejected("datcom", file_name, sha, ref.line, f"case {group[0]!r} prints no lateral reference "
                        "length (LAT. NA), and a new configuration needs S, b and c̄: name an existing "
                        "configuration with the same S and c̄ (--configuration) to import its values. Its "
                        "rolling- and yawing-moment coefficients are not stored either way", "LAT.", "NA")
    echoed = deck_cases.get((group[0] or "").strip())
    if deck_cases and echoed is None:
        notes.append(f"case {group[0]!r} is not in the echoed input deck: its geometry is not kept")
    return ConfigSpec(
        geometry=None if echoed is None else from_deck_case(echoed),
        geometry_origin=f"import of {file_name} (Digital DATCOM), case {group[0]!r}",
        slug=cslug, name=" / ".join(group) or file_name, s_ref=ref.s_ref, b_ref=ref.b_ref, c_ref=ref.c_ref,
        mrp=(ref.mrp_x, 0.0 if ref.mrp_x is not None else None, ref.mrp_z),
        mrp_datum="DATCOM body-axis origin (X aft from the nose datum, Z up, as DATCOM's input)",
        description=f"created by importing {file_name} (Digital DATCOM, {lead.configuration} configuration"
                    f"{'; cases ' + '; '.join(group) if len(group) > 1 else ''})")


def _case_sources(parsed: datcom.DatcomFile, case: str, ref: datcom.Condition, cslug: str, one_case: bool,
                  file_name: str, opts: ImportOptions, notes: list[str], slugs: _Slugs,
                  sources: list[SourceSpec]) -> None:
    """The sources of one case, added to ``sources`` (each slug once): one, or one per altitude when a Mach number
    is printed at several; every (case, altitude) gets its slugs in ``slugs.of``."""
    blocks = [b for b in parsed.blocks if b.case == case]
    by_mach: dict[float, set[float | None]] = {}
    for b in blocks:
        by_mach.setdefault(b.condition.mach, set()).add(b.condition.altitude)
    several = any(len(a) > 1 for a in by_mach.values())
    base = opts.source if opts.source and one_case else \
        slugs.unique(slug_ends(f"datcom-{case or cslug}", limit=54)) if not opts.source else \
        slugs.unique(slug_ends(f"{opts.source}-{case}", limit=54))
    for alt in sorted({b.condition.altitude for b in blocks}, key=lambda a: -1.0 if a is None else a):
        sslug = base if not several else slugs.unique(f"{base}-alt-{0 if alt is None else round(alt)}m")
        slugs.of[(case, alt)] = (cslug, sslug)
        if any(src.slug == sslug for src in sources):
            continue
        res = [b.condition.reynolds_per_m for b in blocks if b.condition.altitude == alt]
        sources.append(SourceSpec(
            slug=sslug, kind="estimated", name=f"Digital DATCOM: {case or file_name}"
            + (f" at {alt:.0f} m" if several and alt is not None else ""),
            facility=f"USAF Digital DATCOM {parsed.version}".strip(), method="DATCOM handbook methods",
            citation=file_name, notes="; ".join(notes),
            reynolds=None if res[0] is None else res[0] * ref.c_ref))


def _echoed_cases(text: str, notes: list[str]) -> dict[str, Case]:
    """The cases of the input deck the print file echoes, by CASEID title (the first of a title wins): their
    geometry goes with the configuration (docs/estimation.md). An echo that cannot be read costs the geometry only,
    and the notes say so."""
    echoed = deck_from_output(text)
    if echoed is None:
        notes.append("the print file echoes no input deck: no geometry is kept")
        return {}
    try:
        deck = parse_deck(echoed)
    except DeckError as exc:
        notes.append(f"the echoed input deck could not be read ({exc}): no geometry is kept")
        return {}
    out: dict[str, Case] = {}
    for case in deck.cases:
        out.setdefault((case.caseid or "").strip(), case)
    return out
