"""Flying-qualities verdicts: MIL-F-8785C levels and Delta damping 1953's one-cycle-to-half-amplitude rule.

One data table, one row per requirement, each citing its paragraph of MIL-F-8785C (5 Nov 1980), so a
corrected number is a one-line change. The numbers are those of docs/conventions.md, Flying-qualities
thresholds, which says they were transcribed from secondary sources and must be verified against the
specification; the spiral Level 2 time to double is 8 s here (as MIL-F-8785C Table VIII is reprinted in
Cook, *Flight Dynamics Principles*), where another transcription has 12 s.
Applied to piloted-airplane classes I-IV; for a missile the verdicts are a reference only.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from app.dynamics.modes import Mode

CLASSES = ("I", "II", "II-L", "II-C", "III", "IV")
CATEGORIES = ("A", "B", "C")


@dataclass(frozen=True)
class Band:
    """Level thresholds: a value passes a level when ``lo <= value <= hi`` (None = unbounded)."""

    level: int
    lo: float | None
    hi: float | None


@dataclass(frozen=True)
class Requirement:
    paragraph: str
    quantity: str
    mode: str
    classes: tuple[str, ...]
    categories: tuple[str, ...]
    bands: tuple[Band, ...]
    unit: str = ""


def _b(level: int, lo: float | None, hi: float | None) -> Band:
    return Band(level, lo, hi)


_ALL = CLASSES
_I_IV = ("I", "IV")
_II_III = ("II", "II-L", "II-C", "III")
_I_IIC_IV = ("I", "II-C", "IV")
_IIL_III = ("II", "II-L", "III")

REQUIREMENTS: tuple[Requirement, ...] = (
    Requirement("3.2.2.1.2 (Table IV)", "zeta", "short_period", _ALL, ("A", "C"),
                (_b(1, 0.35, 1.30), _b(2, 0.25, 2.00), _b(3, 0.15, None))),
    Requirement("3.2.2.1.2 (Table IV)", "zeta", "short_period", _ALL, ("B",),
                (_b(1, 0.30, 2.00), _b(2, 0.20, 2.00), _b(3, 0.15, None))),
    Requirement("3.2.1.2", "zeta", "phugoid", _ALL, CATEGORIES, (_b(1, 0.04, None), _b(2, 0.0, None))),
    Requirement("3.2.1.2", "t_double", "phugoid", _ALL, CATEGORIES, (_b(3, 55.0, None),), "s"),
    # 3.3.1.1 Table VI: dutch roll minimum ζ, ζω_n [rad/s], ω_n [rad/s]
    Requirement("3.3.1.1 (Table VI)", "zeta", "dutch_roll", _I_IV, ("A",), (_b(1, 0.19, None), _b(2, 0.02, None), _b(3, 0.0, None))),
    Requirement("3.3.1.1 (Table VI)", "zeta_wn", "dutch_roll", _I_IV, ("A",), (_b(1, 0.35, None), _b(2, 0.05, None)), "rad/s"),
    Requirement("3.3.1.1 (Table VI)", "wn", "dutch_roll", _I_IV, ("A",), (_b(1, 1.0, None), _b(2, 0.4, None), _b(3, 0.4, None)), "rad/s"),
    Requirement("3.3.1.1 (Table VI)", "zeta", "dutch_roll", _II_III, ("A",), (_b(1, 0.19, None), _b(2, 0.02, None), _b(3, 0.0, None))),
    Requirement("3.3.1.1 (Table VI)", "zeta_wn", "dutch_roll", _II_III, ("A",), (_b(1, 0.35, None), _b(2, 0.05, None)), "rad/s"),
    Requirement("3.3.1.1 (Table VI)", "wn", "dutch_roll", _II_III, ("A",), (_b(1, 0.4, None), _b(2, 0.4, None), _b(3, 0.4, None)), "rad/s"),
    Requirement("3.3.1.1 (Table VI)", "zeta", "dutch_roll", _ALL, ("B",), (_b(1, 0.08, None), _b(2, 0.02, None), _b(3, 0.0, None))),
    Requirement("3.3.1.1 (Table VI)", "zeta_wn", "dutch_roll", _ALL, ("B",), (_b(1, 0.15, None), _b(2, 0.05, None)), "rad/s"),
    Requirement("3.3.1.1 (Table VI)", "wn", "dutch_roll", _ALL, ("B",), (_b(1, 0.4, None), _b(2, 0.4, None), _b(3, 0.4, None)), "rad/s"),
    Requirement("3.3.1.1 (Table VI)", "zeta", "dutch_roll", _I_IIC_IV, ("C",), (_b(1, 0.08, None), _b(2, 0.02, None), _b(3, 0.0, None))),
    Requirement("3.3.1.1 (Table VI)", "zeta_wn", "dutch_roll", _I_IIC_IV, ("C",), (_b(1, 0.15, None), _b(2, 0.05, None)), "rad/s"),
    Requirement("3.3.1.1 (Table VI)", "wn", "dutch_roll", _I_IIC_IV, ("C",), (_b(1, 1.0, None), _b(2, 0.4, None), _b(3, 0.4, None)), "rad/s"),
    Requirement("3.3.1.1 (Table VI)", "zeta", "dutch_roll", _IIL_III, ("C",), (_b(1, 0.08, None), _b(2, 0.02, None), _b(3, 0.0, None))),
    Requirement("3.3.1.1 (Table VI)", "zeta_wn", "dutch_roll", _IIL_III, ("C",), (_b(1, 0.15, None), _b(2, 0.05, None)), "rad/s"),
    Requirement("3.3.1.1 (Table VI)", "wn", "dutch_roll", _IIL_III, ("C",), (_b(1, 0.4, None), _b(2, 0.4, None), _b(3, 0.4, None)), "rad/s"),
    # 3.3.1.2 Table VII: maximum roll-mode time constant [s]
    Requirement("3.3.1.2 (Table VII)", "time_constant", "roll", _I_IV, ("A",), (_b(1, None, 1.0), _b(2, None, 1.4), _b(3, None, 10.0)), "s"),
    Requirement("3.3.1.2 (Table VII)", "time_constant", "roll", _II_III, ("A",), (_b(1, None, 1.4), _b(2, None, 3.0), _b(3, None, 10.0)), "s"),
    Requirement("3.3.1.2 (Table VII)", "time_constant", "roll", _ALL, ("B",), (_b(1, None, 1.4), _b(2, None, 3.0), _b(3, None, 10.0)), "s"),
    Requirement("3.3.1.2 (Table VII)", "time_constant", "roll", _I_IIC_IV, ("C",), (_b(1, None, 1.0), _b(2, None, 1.4), _b(3, None, 10.0)), "s"),
    Requirement("3.3.1.2 (Table VII)", "time_constant", "roll", _IIL_III, ("C",), (_b(1, None, 1.4), _b(2, None, 3.0), _b(3, None, 10.0)), "s"),
    # 3.3.1.3 Table VIII: minimum spiral time to double [s] (a stable spiral passes every level)
    Requirement("3.3.1.3 (Table VIII)", "t_double", "spiral", _I_IV, ("A",), (_b(1, 12.0, None), _b(2, 8.0, None), _b(3, 4.0, None)), "s"),
    Requirement("3.3.1.3 (Table VIII)", "t_double", "spiral", _I_IV, ("B", "C"), (_b(1, 20.0, None), _b(2, 8.0, None), _b(3, 4.0, None)), "s"),
    Requirement("3.3.1.3 (Table VIII)", "t_double", "spiral", _II_III, CATEGORIES, (_b(1, 20.0, None), _b(2, 8.0, None), _b(3, 4.0, None)), "s"),
)


@dataclass(frozen=True)
class Verdict:
    """``level`` is the best level met (1-3), or None when even Level 3 is not met; ``passed`` means the
    best level the row defines is met (Level 1, or Level 3 for the phugoid's time-to-double floor)."""

    criterion: str
    paragraph: str
    mode: str
    quantity: str
    value: float | None
    level: int | None
    passed: bool
    limits: str


def _quantity(mode: Mode, quantity: str) -> float | None:
    if quantity == "zeta":
        return mode.zeta
    if quantity == "wn":
        return mode.wn
    if quantity == "zeta_wn":
        return mode.zeta * mode.wn
    if quantity == "time_constant":
        return mode.time_constant if mode.stable else math.inf
    if quantity == "t_double":
        return mode.t_double if mode.t_double is not None else math.inf
    raise ValueError(quantity)


def _limits(bands: Sequence[Band], unit: str) -> str:
    parts = []
    for band in bands:
        lo = "" if band.lo is None else f"{band.lo:g} ≤ "
        hi = "" if band.hi is None else f" ≤ {band.hi:g}"
        parts.append(f"L{band.level}: {lo}x{hi}{(' ' + unit) if unit else ''}")
    return "; ".join(parts)


def mil_f_8785c(modes: Sequence[Mode], vehicle_class: str, category: str) -> list[Verdict]:
    """MIL-F-8785C verdicts for every named mode present; class I-IV (II-L / II-C), category A-C."""
    if vehicle_class not in CLASSES:
        raise ValueError(f"class must be one of {', '.join(CLASSES)}")
    if category not in CATEGORIES:
        raise ValueError(f"category must be one of {', '.join(CATEGORIES)}")
    out: list[Verdict] = []
    for req in REQUIREMENTS:
        if vehicle_class not in req.classes or category not in req.categories:
            continue
        for mode in modes:
            if mode.name != req.mode:
                continue
            value = _quantity(mode, req.quantity)
            level = None
            if value is not None:
                for band in sorted(req.bands, key=lambda b: b.level):
                    if (band.lo is None or value >= band.lo) and (band.hi is None or value <= band.hi):
                        level = band.level
                        break
            best = min(b.level for b in req.bands)
            shown = None if value is None or math.isinf(value) else float(value)
            out.append(Verdict(f"MIL-F-8785C {req.mode} {req.quantity}", req.paragraph, mode.name, req.quantity, shown,
                               level, level is not None and level == best, _limits(req.bands, req.unit)))
    return out


def one_cycle_to_half(modes: Sequence[Mode]) -> list[Verdict]:
    """Delta damping 1953 §8: an oscillation should damp to half amplitude within one cycle (C½ ≤ 1)."""
    out = []
    for mode in modes:
        if not mode.oscillatory:
            continue
        c = mode.cycles_to_half
        ok = c is not None and c <= 1.0
        out.append(Verdict("Delta damping 1953 one cycle to half amplitude", "Delta damping 1953 §8", mode.name, "cycles_to_half", c, None, ok,
                           "C½ ≤ 1 (unstable or undamped: fails)"))
    return out
