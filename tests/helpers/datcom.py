"""Numbers a real Digital DATCOM print file prints, for checking the estimation methods against them: the input
deck it echoes, its tables by case and configuration, and the intermediate quantities of its PART output."""

from __future__ import annotations

import re
from pathlib import Path

from app.configurations.deck import Case, parse_deck
from app.formats import datcom
from app.formats.datcom_echo import deck_from_output
from app.units import RAD_TO_DEG

OUTPUTS = Path(__file__).parents[1] / "formats" / "data" / "real" / "datcom"
_PART = re.compile(r"([A-Z][A-Z/-]*\([A-Z]\))=\s*(-?[\d.]+E[+-]\d+)")
_SECTION = re.compile(r"^\s*(WING|HORIZONTAL TAIL|VERTICAL TAIL|VENTRAL FIN) SECTION DEFINITION")
_SLOPE = re.compile(r"MACH=\s*([\d.]+)\s+LIFT-CURVE-SLOPE =\s*([\d.]+) /DEG")


def text(name: str) -> str:
    return (OUTPUTS / f"{name}.out").read_text()


def cases(name: str) -> tuple[Case, ...]:
    deck = deck_from_output(text(name))
    assert deck is not None, name
    return parse_deck(deck).cases


COEFFICIENTS = frozenset({"CD", "CL", "CM", "CN", "CA", "XCP"})  # printed as they are, whatever DERIV says


def printed(name: str, case: str, configuration: str, mach: float, column: str) -> dict[float, float]:
    """α [deg] → the printed value of ``column`` in the block of ``case``/``configuration`` at ``mach``: a derivative
    per radian, a coefficient as it is."""
    out: dict[float, float] = {}
    for b in datcom.parse(text(name)).blocks:
        if (b.case or "").strip() != case.strip() or b.configuration != configuration or abs(b.condition.mach - mach) > 1e-6:
            continue
        per = RAD_TO_DEG if b.table.per == "deg" and column not in COEFFICIENTS else 1.0
        for a, v in zip(b.table.alpha_deg, b.table.columns.get(column, ()), strict=False):
            if v is not None:
                out[a] = v * per
    return out


def part(name: str) -> dict[str, float]:
    """The PART output's interference line values (``CLA-W(B)``, ``K-W(B)``, ... as printed, the slopes per degree)."""
    return {k: float(v) for line in text(name).splitlines() if "K-" in line for k, v in _PART.findall(line)}


def section_slopes(name: str) -> dict[str, float]:
    """Surface → the section lift-curve slope DATCOM printed at the flight Mach [1/deg] (the first of each)."""
    out: dict[str, float] = {}
    surface = None
    for line in text(name).splitlines():
        if m := _SECTION.match(line):
            surface = m.group(1)
        elif (m := _SLOPE.search(line)) and surface and surface not in out:
            out[surface] = float(m.group(2))
    return out


def planform_drag(name: str) -> dict[str, tuple[float, float]]:
    """Surface (WING, HORIZONTAL TAIL, VERTICAL TAIL) → (zero-lift drag, friction coefficient) of its exposed
    planform as the first BASIC PLANFORM PROPERTIES table prints them (where both are numbers)."""
    out: dict[str, tuple[float, float]] = {}
    surface = None
    lines = text(name).splitlines()
    for i, line in enumerate(lines):
        if m := re.match(r"^0\s+(WING|HORIZONTAL TAIL|VERTICAL TAIL)\s*$", line):
            surface = m.group(1)
        elif "TOTAL EXPOSED" in line and surface and surface not in out:
            numbers = re.findall(r"-?\d*\.\d+E[+-]\d+|-?\d*\.\d+", lines[i + 1])
            if len(numbers) >= 9:
                out[surface] = (float(numbers[-2]), float(numbers[-1]))
    return out


def body_drag(name: str) -> dict[str, float]:
    """The first BASIC BODY PROPERTIES line: wetted area, base area and the zero-lift, base, friction and pressure
    drag (those printed as numbers)."""
    lines = text(name).splitlines()
    at = next(i for i, line in enumerate(lines) if "BASIC BODY PROPERTIES" in line)
    keys = ("wetted", "xcg", "zcg", "base_area", "zero_lift", "base", "friction", "pressure")
    cells = lines[at + 3].split()
    return {k: float(v) for k, v in zip(keys, cells, strict=False) if v not in ("NA", "NDM")}
