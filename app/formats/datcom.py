"""USAF Digital DATCOM print output (``for006.dat`` / ``*.out``): a parser for the tables as printed.

Pure: text in, frozen dataclasses out (no database). What the parser relies on, and the traps it handles:

- Column 1 is Fortran carriage control ('1' new page, '0' double space, '+' overprint, ' ' single space);
  it is stripped before anything else, and a table's data rows are the ' ' lines after its header.
- Columns are identified by position: every number is given to the header column whose centre is nearest
  to its own (the fields are fixed-width and right-aligned under the names), never by splitting and counting.
  A blank cell therefore stays blank instead of shifting the row left.
- Only CYB, CNB, CLQ and CMQ, which DATCOM prints once in the first α row because its methods give them
  independent of α, are carried to every α of their table (``CARRIED_COLUMNS``). Any other column printed
  in some rows only is stored at those α alone: a blank cell is "no value" (docs/formats.md, rules per column).
- ``NA`` (method not applicable), ``NDM`` (no DATCOM method) and ``******`` (a number too wide for its print
  field) are "no value": never zero. A row with NDM under ALPHA is left out and listed.
- A case's configuration is its geometry: reference dimensions, components and the geometry cards of its
  input echo (``datcom_echo.echoes``), so cases with titles in common are never merged unless their geometry is one.
- ``DERIVATIVE (PER DEGREE)`` / ``(PER RADIAN)`` in each table's header says the units of its derivatives.
- Dimensions are converted with the units line of the flight-condition header (FT, IN, M, CM).
- A file without DATCOM's ``END OF JOB`` line is truncated; a table cut short by the end of the file, a
  row with a cell that is not a number, and undecodable bytes are errors with their line number.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field

from app.formats.datcom_echo import echoes
from app.formats.errors import FormatError, listed
from app.units import CM, FT, INCH

_LENGTH = {"FT": FT, "IN": INCH, "M": 1.0, "CM": CM}
_MISSING = {"NA", "NDM"}
_OVERFLOW = re.compile(r"^\*+$")  # DATCOM's mark for a number too wide for its print field
# Columns DATCOM prints once per table, in the first α row, because its method makes them independent of α
# (AFFDL-TR-79-3032 Vol. I, the description of the printed output; docs/formats.md "Rules per column").
# Nothing else is carried down a table.
CARRIED_COLUMNS = frozenset({"CYB", "CNB", "CLQ", "CMQ"})
_NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([EeDd][-+]?\d+)?$")
_CONFIG_SEP = re.compile(r"\s*-\s*")

# DATCOM column → (canonical name, axes); None: printed but not a stored coefficient (XCP is a position).
STATIC_COLUMNS: dict[str, tuple[str, str] | None] = {
    "CD": ("CD", "stability"), "CL": ("CL", "stability"), "CM": ("Cm", "stability"),
    "CN": ("CN", "body"), "CA": ("CA", "body"), "XCP": None,
    "CLA": ("CL_alpha", "stability"), "CMA": ("Cm_alpha", "stability"), "CYB": ("CY_beta", "stability"),
    "CNB": ("Cn_beta", "stability"), "CLB": ("Cl_beta", "stability"),
}
DYNAMIC_COLUMNS: dict[str, tuple[str, str] | None] = {
    "CLQ": ("CL_q", "stability"), "CMQ": ("Cm_q", "stability"), "CLAD": ("CL_alphadot", "stability"),
    "CMAD": ("Cm_alphadot", "stability"), "CLP": ("Cl_p", "stability"), "CYP": ("CY_p", "stability"),
    "CNP": ("Cn_p", "stability"), "CNR": ("Cn_r", "stability"), "CLR": ("Cl_r", "stability"),
}


class DatcomError(FormatError):
    """A file that cannot be read as DATCOM output; ``line`` is 1-based."""


@dataclass(frozen=True)
class Condition:
    """One flight condition and the reference dimensions printed with it. SI."""

    mach: float
    altitude: float | None  # [m]
    velocity: float | None  # [m/s]
    reynolds_per_m: float | None  # [1/m]
    s_ref: float  # [m^2]
    c_ref: float  # [m] longitudinal reference length
    b_ref: float | None  # [m] lateral reference length; None where DATCOM prints NA (a lifting body without BLREF)
    mrp_x: float | None  # [m] moment reference centre, horizontal
    mrp_z: float | None  # [m] vertical
    line: int


@dataclass(frozen=True)
class Table:
    """One printed table: α rows [deg] × DATCOM columns; None where the file prints no value."""

    kind: str  # "static" | "dynamic"
    per: str  # "deg" | "rad"
    alpha_deg: tuple[float, ...]
    columns: dict[str, tuple[float | None, ...]]
    lines: tuple[int, ...]  # file line of each α row
    carried: tuple[str, ...]  # columns printed in the first row only, carried to every α
    overflow: tuple[tuple[int, str], ...] = ()  # (line, column) of each ``******`` cell
    dropped: tuple[int, ...] = ()  # lines of rows without an angle of attack (NDM under ALPHA)


@dataclass(frozen=True)
class Block:
    case: str  # the CASEID title printed above the flight conditions
    configuration: str  # e.g. "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL"
    condition: Condition
    table: Table
    line: int
    geometry: str = ""  # the geometry cards of the case's input echo (DIM and GEOMETRY_NAMELISTS), normalised

    @property
    def components(self) -> int:
        return len([c for c in _CONFIG_SEP.split(self.configuration) if c])


@dataclass(frozen=True)
class DatcomFile:
    version: str
    blocks: tuple[Block, ...]
    skipped: tuple[str, ...] = field(default_factory=tuple)


def decode(data: bytes) -> str:
    """DATCOM output is ASCII text; anything else is refused with the line of the first bad byte."""
    if b"\x00" in data[:4096]:
        raise DatcomError(1, "the file holds NUL bytes: not a text print file (UTF-16 or binary?)")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise DatcomError(line, f"byte 0x{data[exc.start]:02x} is not UTF-8/ASCII text") from exc


def _num(tok: str, line: int, column: str) -> float | None:
    if tok in _MISSING or _OVERFLOW.match(tok):
        return None
    if not _NUMBER.match(tok):
        raise DatcomError(line, f"cell {tok!r} under {column} is not a number, NA or NDM", column, tok)
    v = float(tok.replace("D", "E").replace("d", "e"))
    if not math.isfinite(v):
        raise DatcomError(line, f"cell {tok!r} under {column} is not finite", column, tok)
    return v


def _spans(text: str) -> list[tuple[int, int, str]]:
    return [(m.start(), m.end(), m.group()) for m in re.finditer(r"\S+", text)]


def _assign(row: str, anchors: list[tuple[float, str]], line: int) -> dict[str, str]:
    """Give each token of ``row`` to the anchor (header centre, name) nearest its own centre."""
    out: dict[str, str] = {}
    for a, b, tok in _spans(row):
        centre = (a + b - 1) / 2
        name = min(anchors, key=lambda an: abs(an[0] - centre))[1]
        if name in out:
            raise DatcomError(line, f"two cells ({out[name]!r}, {tok!r}) fall under column {name}: "
                                    "the row does not line up with its header", name, tok)
        out[name] = tok
    return out


class _Lines:
    def __init__(self, text: str):
        raw = text.splitlines()
        self.cc = [ln[:1] or " " for ln in raw]
        self.body = [ln[1:] for ln in raw]
        self.n = len(raw)

    def find(self, start: int, pred: Callable[[str], bool], limit: int = 40) -> int | None:
        for i in range(start, min(self.n, start + limit)):
            if pred(self.body[i]):
                return i
        return None


def _header_condition(ls: _Lines, i_fc: int) -> Condition:
    """Read the flight-condition block whose ``FLIGHT CONDITIONS`` title is at index i_fc."""
    names, units_i = ls.body[i_fc + 1], i_fc + 3
    units = _spans(ls.body[units_i])
    merged: list[tuple[int, int, str]] = []
    for a, b, tok in units:  # "DEG R" / "DEG K", "N/ M**2", "1/ M" are one unit each
        if merged and ((merged[-1][2] == "DEG" and tok in ("R", "K")) or merged[-1][2].endswith("/")):
            merged[-1] = (merged[-1][0], b, merged[-1][2] + ("" if merged[-1][2].endswith("/") else " ") + tok)
        else:
            merged.append((a, b, tok))
    mach_at = names.find("MACH")
    if mach_at < 0 or len(merged) != 10:
        raise DatcomError(units_i + 1, "flight-condition header not as DATCOM prints it "
                                       f"(expected MACH and 10 unit columns, found {len(merged)})")
    fields = ["MACH", "ALT", "V", "P", "T", "RE", "S", "LONG", "LAT", "HORIZ", "VERT"]
    anchors = [(mach_at + 1.5, "MACH")] + [((a + b - 1) / 2, f) for (a, b, _), f in zip(merged, fields[1:], strict=True)]
    unit_of = dict(zip(fields[1:], (u for _, _, u in merged), strict=True))
    data_i = next((j for j in range(units_i + 1, min(ls.n, units_i + 4)) if ls.body[j].strip()), None)
    if data_i is None:
        raise DatcomError(units_i + 1, "flight-condition header without its data line")
    cells = _assign(ls.body[data_i], anchors, data_i + 1)
    vals = {k: _num(v, data_i + 1, k) for k, v in cells.items()}

    def length(key: str, power: int = 1) -> float | None:
        v = vals.get(key)
        unit = unit_of[key].split("**")[0].split("/")[0]
        if v is None:
            return None
        if unit not in _LENGTH:
            raise DatcomError(units_i + 1, f"unknown length unit {unit_of[key]!r} for {key}", key, unit_of[key])
        return v * _LENGTH[unit] ** power

    mach = vals.get("MACH")
    if mach is None:
        raise DatcomError(data_i + 1, "flight condition without a Mach number", "MACH")
    s_ref, c_ref, b_ref = length("S", 2), length("LONG"), length("LAT")
    for key, dim_val in (("REF. AREA", s_ref), ("LONG.", c_ref), ("LAT.", b_ref)):
        if (dim_val is None and key != "LAT.") or (dim_val is not None and dim_val <= 0):
            raise DatcomError(data_i + 1, f"reference dimension {key} missing or not positive", key)
    re_unit = unit_of["RE"].split("/")[-1]
    re_per = vals.get("RE")
    v_unit = unit_of["V"].split("/")[0]
    vel = vals.get("V")
    return Condition(
        mach=mach, altitude=length("ALT"),
        velocity=None if vel is None else vel * _LENGTH.get(v_unit, math.nan),
        reynolds_per_m=None if re_per is None or re_unit not in _LENGTH else re_per / _LENGTH[re_unit],
        s_ref=s_ref, c_ref=c_ref, b_ref=b_ref, mrp_x=length("HORIZ"), mrp_z=length("VERT"),  # type: ignore[arg-type]
        line=data_i + 1,
    )


def _table(ls: _Lines, start: int, kind: str, known: dict[str, tuple[str, str] | None]) -> tuple[Table, int]:
    """The table whose units line (``... (PER DEGREE) ...``) is at or after index ``start``."""
    i_per = ls.find(start, lambda b: "(PER DEGREE)" in b or "(PER RADIAN)" in b, 8)
    if i_per is None:
        raise DatcomError(start + 1, f"{kind} table without its DERIVATIVE (PER DEGREE|RADIAN) line")
    per = "deg" if "(PER DEGREE)" in ls.body[i_per] else "rad"
    i_head = ls.find(i_per + 1, lambda b: b.split()[:1] == ["ALPHA"], 4)
    if i_head is None:
        raise DatcomError(i_per + 2, f"{kind} table without its ALPHA column header")
    heads = _spans(ls.body[i_head])
    names = [t for _, _, t in heads]
    unknown = [n for n in names[1:] if n not in known]
    if unknown:
        raise DatcomError(i_head + 1, f"unknown {kind}-table column(s) {', '.join(unknown)}", unknown[0])
    anchors = [((a + b - 1) / 2, t) for a, b, t in heads]
    alphas: list[float] = []
    rows: list[dict[str, str]] = []
    lines: list[int] = []
    dropped: list[int] = []
    i = i_head + 1
    while i < ls.n and not ls.body[i].strip():
        i += 1
    while i < ls.n and ls.cc[i] == " " and ls.body[i].strip() and not ls.body[i].startswith("Return to main"):
        cells = _assign(ls.body[i], anchors, i + 1)
        a = _num(cells["ALPHA"], i + 1, "ALPHA") if "ALPHA" in cells else None
        if a is None:
            if cells.get("ALPHA") not in _MISSING:
                raise DatcomError(i + 1, "table row without an angle of attack under ALPHA", "ALPHA")
            dropped.append(i + 1)  # DATCOM prints NDM for an α the input schedule does not define
        else:
            alphas.append(a)
            rows.append(cells)
            lines.append(i + 1)
        i += 1
    if i >= ls.n:
        raise DatcomError(ls.n, f"the file ends inside the {kind} table that starts at line {i_head + 1}: truncated")
    if not rows:
        raise DatcomError(i + 1, f"{kind} table at line {i_head + 1} has no rows")
    columns: dict[str, tuple[float | None, ...]] = {}
    carried: list[str] = []
    overflow: list[tuple[int, str]] = []
    for name in names[1:]:
        vals = [_num(r[name], ln, name) if name in r else None for r, ln in zip(rows, lines, strict=True)]
        overflow.extend((ln, name) for r, ln in zip(rows, lines, strict=True) if _OVERFLOW.match(r.get(name, "")))
        printed = [name in r for r in rows]
        if name in CARRIED_COLUMNS and len(rows) > 1 and printed[0] and not any(printed[1:]):
            vals = [vals[0]] * len(rows)  # printed once: independent of α in DATCOM's method
            carried.append(name)
        columns[name] = tuple(vals)
    return Table(kind, per, tuple(alphas), columns, tuple(lines), tuple(carried), tuple(sorted(overflow)),
                 tuple(dropped)), i


def parse(text: str) -> DatcomFile:
    ls = _Lines(text)
    if not any("DIGITAL DATCOM" in b or "DATCOM" in b for b in ls.body[:200]):
        raise DatcomError(1, "no DATCOM banner in the first 200 lines: not Digital DATCOM output")
    version = next((m.group(1).strip() for b in ls.body[:200] if (m := re.search(r"PROGRAM (REV\.[^D]*)", b))), "")
    if not any("END OF JOB" in b for b in ls.body[-50:]):
        raise DatcomError(ls.n, "the file ends without DATCOM's END OF JOB line: truncated")
    blocks: list[Block] = []
    skipped: list[str] = []
    found = echoes(ls.cc, ls.body)
    i = 0
    while i < ls.n:
        if "AUTOMATED STABILITY AND CONTROL METHODS" not in ls.body[i] or i + 1 >= ls.n:
            i += 1
            continue
        title = ls.body[i + 1].strip()
        if "VERSION OF DATCOM" in title and i + 2 < ls.n:  # the hypersonic pages print the banner on two lines
            title = ls.body[i + 2].strip()
        kind = "static" if title.startswith("CHARACTERISTICS AT ANGLE OF ATTACK") else \
            "dynamic" if title == "DYNAMIC DERIVATIVES" else None
        if kind is None:
            if title and title not in skipped and "SECTION DEFINITION" not in title:
                skipped.append(title)
            i += 1
            continue
        i_fc = ls.find(i + 2, lambda b: "FLIGHT CONDITIONS" in b, 10)
        if i_fc is None:
            raise DatcomError(i + 2, f"{title} page without its FLIGHT CONDITIONS header")
        labels = [ls.body[j].strip() for j in range(i + 2, i_fc) if ls.body[j].strip()]
        config = next((lb for lb in labels if lb.endswith("CONFIGURATION")), "")
        rest = [lb for lb in labels if lb != config and not lb.startswith("PROPELLER POWER")
                and not lb.startswith("JET POWER") and not lb.startswith("GROUND EFFECT")]
        cond = _header_condition(ls, i_fc)
        table, i_end = _table(ls, cond.line, kind, STATIC_COLUMNS if kind == "static" else DYNAMIC_COLUMNS)
        geometry = next((g for at, g in reversed(found) if at < i), "")
        blocks.append(Block(case=rest[-1] if rest else "", configuration=config.removesuffix("CONFIGURATION").strip(),
                            condition=cond, table=table, line=i + 1, geometry=geometry))
        i = i_end
    if not blocks:
        held = f" (it holds: {'; '.join(skipped)})" if skipped else ""
        raise DatcomError(1, "no CHARACTERISTICS AT ANGLE OF ATTACK or DYNAMIC DERIVATIVES table in the file"
                             f"{held}: nothing the store can index by α")
    return DatcomFile(version=version, blocks=tuple(blocks), skipped=tuple(skipped))


@dataclass(frozen=True)
class Value:
    """One value to store: a canonical name at (Mach, α) with the units the file prints it in."""

    case: str
    configuration: str
    altitude: float | None
    coefficient: str
    mach: float
    alpha_deg: float
    value: float
    per: str  # "deg" | "rad"
    axes: str
    reynolds: float | None
    line: int


def values(f: DatcomFile) -> tuple[list[Value], list[str]]:
    """Every stored value of the complete configuration of each case; notes on what was left out.

    With the PART option DATCOM prints body alone, wing alone, wing-body … before the complete vehicle;
    only the configuration with the most components is taken for each case (the others are listed).
    """
    notes: list[str] = []
    best: dict[str, int] = {}
    for b in f.blocks:
        best[b.case] = max(best.get(b.case, 0), b.components)
    partial = sorted({f"{b.case or '(untitled)'}: {b.configuration}" for b in f.blocks
                      if b.components < best[b.case]})
    if partial:
        notes.append("partial (component build-up) outputs not stored: " + "; ".join(partial))
    if f.skipped:
        notes.append("tables not imported: " + "; ".join(f.skipped))
    out: list[Value] = []
    overflow = [f"line {ln} {col}" for b in f.blocks for ln, col in b.table.overflow]
    if overflow:
        notes.append("****** (a number wider than DATCOM's print field) is no value: " + listed(overflow))
    dropped = [f"line {ln}" for b in f.blocks for ln in b.table.dropped]
    if dropped:
        notes.append("rows without an angle of attack (NDM under ALPHA: the input's α schedule is shorter than "
                     "NALPHA) not stored: " + listed(dropped))
    no_span = sorted({f"line {b.condition.line}" for b in f.blocks if b.condition.b_ref is None})
    if no_span:
        notes.append("no lateral reference length printed (LAT. NA) at " + listed(no_span) + ": rolling- and "
                     "yawing-moment coefficients there are not stored (their reference length is unknown)")
    for b in f.blocks:
        if b.components < best[b.case]:
            continue
        known = STATIC_COLUMNS if b.table.kind == "static" else DYNAMIC_COLUMNS
        re_c = None if b.condition.reynolds_per_m is None else b.condition.reynolds_per_m * b.condition.c_ref
        for col, vals in b.table.columns.items():
            target = known[col]
            if target is None:
                continue
            name, axes = target
            if b.condition.b_ref is None and name.startswith(("Cl_", "Cn_")):
                continue
            for a, v, ln in zip(b.table.alpha_deg, vals, b.table.lines, strict=True):
                if v is not None:
                    out.append(Value(b.case, b.configuration, b.condition.altitude, name, b.condition.mach, a, v,
                                     b.table.per, axes, re_c, ln))
    if "XCP" in {c for b in f.blocks for c in b.table.columns}:
        notes.append("XCP (centre of pressure) is a position, not a coefficient: not stored")
    return out, notes
