"""A kept Digital DATCOM run (a deck beside its print, tests/aerodynamics/data/datcom-runs) as the method tests read
it: the deck's estimate at its own Mach numbers, each at its own altitude's Reynolds number as the accuracy
comparison takes them (``datcom_accuracy``), a printed column by (Mach, α), the wing's planform, and the DUMP
blocks of one array."""

from __future__ import annotations

import math
import re
from pathlib import Path

from app.aerodynamics import estimate
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.result import Estimate
from app.configurations.deck import parse_deck
from app.formats import datcom
from app.units import RAD_TO_DEG
from tests.helpers.datcom_accuracy import _reynolds

_ARRAY = re.compile(r"\b(A|C|D|BD|DYN|WING|WB|WBT|DWSH|POWR|BODY|BW|BWH|BWHV)\(\s*(\d+)\)=\s*(-?[\d.]+E[+-]\d+)")


def estimate_run(path: Path) -> Estimate:
    """The estimate of the deck ``path`` (its .inp) at its Mach numbers."""
    case = parse_deck(path.read_text()).cases[0]
    raw = case.namelists["FLTCON"]["MACH"]
    machs = tuple(float(x) for x in (raw if isinstance(raw, tuple) else (raw,)))  # type: ignore[arg-type]
    return estimate(case.namelists, case.dim, machs=machs, naca={c.surface: c.designation for c in case.naca},
                    reynolds_per_m=_reynolds(case, machs))


def printed_column(path: Path, column: str) -> dict[tuple[float, float], float]:
    """(Mach, α) → the printed ``column`` of the print ``path`` (a derivative per radian)."""
    out = {}
    for b in datcom.parse(path.read_text()).blocks:
        per = RAD_TO_DEG if b.table.per == "deg" and column not in ("CL", "CD", "CM") else 1.0
        for a, v in zip(b.table.alpha_deg, b.table.columns.get(column, ()), strict=False):
            if v is not None:
                out[(round(b.condition.mach, 4), a)] = v * per
    return out


def deck_wing(path: Path) -> tuple[Panel, dict[str, object]]:
    """The wing's planform of the deck ``path`` and the deck's namelists."""
    case = parse_deck(path.read_text()).cases[0]
    return NamelistReader(case.namelists, case.dim).panel("WGPLNF", "XW", "ZW"), case.namelists


def dump_blocks(path: Path, array: str) -> list[dict[int, float]]:
    """Each DUMP block of ``array`` (A, C, D, BD, DYN, WING, WB, WBT, DWSH, POWR; of the IOM arrays BODY, BW, BWH,
    BWHV) in the print ``path``, in order: index → value."""
    blocks: list[dict[int, float]] = []
    current: dict[int, float] = {}
    for line in path.read_text().splitlines():
        found = [(int(i), float(v)) for name, i, v in _ARRAY.findall(line) if name == array]
        if found:
            current.update(found)
        elif current:
            blocks.append(current)
            current = {}
    return blocks


def printed_dynamic(text: str, column: int) -> dict[float, float]:
    """One column of the first DYNAMIC DERIVATIVES table of a print, by α [deg], per radian; ``column`` counted
    from the end of each row (CLP CYP CNP CNR CLR are the last five)."""
    unit, table = text.split("DYNAMIC DERIVATIVES (PER ")[1].split(")", 1)
    per = 180.0 / math.pi if unit == "DEGREE" else 1.0
    out = {}
    for line in table.split("\n1")[0].splitlines():
        cells = line.split()
        if len(cells) >= 6 and re.fullmatch(r"-?\d*\.\d+", cells[0]):
            out[float(cells[0])] = float(cells[column]) * per
    return out
