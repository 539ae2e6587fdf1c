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

from app.dynamics.load_factor import LoadPerAlpha
from app.dynamics.modes import Mode

CLASSES = ("I", "II", "II-L", "II-C", "III", "IV")
CATEGORIES = ("A", "B", "C")


@dataclass(frozen=True)
class Band:
    """One level's bound on one quantity: met when ``lo <= value <= hi`` (None = unbounded). ``quantity`` None is
    the requirement's own quantity. A level with no band in a requirement has no bound there (met)."""

    level: int
    lo: float | None
    hi: float | None
    quantity: str | None = None


@dataclass(frozen=True)
class Requirement:
    paragraph: str
    quantity: str
    mode: str
    classes: tuple[str, ...]
    categories: tuple[str, ...]
    bands: tuple[Band, ...]
    unit: str = ""
    note: str = ""  # what the row does not carry, said in every verdict it gives
    lowest: int = 3  # the worst level whose boundary the row carries: beyond it no level is given (not Level 3)


def _b(level: int, lo: float | None, hi: float | None, quantity: str | None = None) -> Band:
    return Band(level, lo, hi, quantity)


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
    # 3.2.1.2: Level 1 ζ ≥ 0.04, Level 2 ζ ≥ 0, Level 3 T2 ≥ 55 s (one requirement: a stable phugoid is Level 1)
    Requirement("3.2.1.2", "zeta", "phugoid", _ALL, CATEGORIES, (_b(1, 0.04, None), _b(2, 0.0, None),
                                                                  _b(3, 55.0, None, "t_double"))),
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
    # 3.2.2.1.1 Figures 1-3: short-period frequency, lines of constant CAP = ω_n²/(n/α) [1/(g·s²)] and ω_n minima
    # [rad/s]. Category A (Figure 1): repository UASLab/OpenFlightAnalysis, Utilities/HandlingQualities/
    # ShortTermPitch/ShortPeriodCrit.m, commit 78f21d90084d4038a0ab809c3a24d46332c5bad1 (C. Regan; its Level 3
    # line is the CAP 0.16 line without the ω_n floor).
    Requirement("3.2.2.1.1 (Figure 1)", "cap", "short_period", _ALL, ("A",),
                (_b(1, 0.28, 3.6), _b(1, 1.0, None, "wn"), _b(2, 0.16, 10.0), _b(2, 0.6, None, "wn"), _b(3, 0.16, None)),
                "1/(g·s²)"),
    # Category B (Figure 2, no ω_n minima): the same repository's CapCrit.m (Category B CAP bounds) and
    # cfsengineering/CEASIOMpy, ceasiompy/StabilityDynamic/func/func_dynamic.py, commit
    # 399611149151db7fd707b83dbca8e38fb7d6c0f7, cap_rating; neither gives a Level 3 CAP line.
    Requirement("3.2.2.1.1 (Figure 2)", "cap", "short_period", _ALL, ("B",), (_b(1, 0.085, 3.6), _b(2, 0.038, 10.0)),
                "1/(g·s²)", "no Level 3 boundary carried for Category B", lowest=2),
    # Category C (Figure 3): CEASIOMpy (as above), short_period_frequency_rating, CAP lines 0.16-3.6 and 0.096-10;
    # its class-dependent ω_n minima mix ω_n and ω_n² and are not carried, nor is a Level 3 line.
    Requirement("3.2.2.1.1 (Figure 3)", "cap", "short_period", _ALL, ("C",), (_b(1, 0.16, 3.6), _b(2, 0.096, 10.0)),
                "1/(g·s²)", "no ω_n minimum or Level 3 boundary carried for Category C", lowest=2),
)


@dataclass(frozen=True)
class Verdict:
    """``level`` is the best level met (1-3), or None when even Level 3 is not met; ``passed`` means Level 1 is
    met (or, for a rule without levels, the rule is). ``sentence`` says it as a reviewer reads it."""

    criterion: str
    paragraph: str
    mode: str
    quantity: str
    value: float | None
    level: int | None
    passed: bool
    limits: str
    sentence: str = ""
    n_alpha: float | None = None  # [g/rad], the short-period frequency requirement's n/α
    judged: bool = True  # False: the requirement could not be judged (the sentence says why); ``passed`` is False


OSCILLATORY = ("short_period", "phugoid", "dutch_roll")
SYMBOLS = {"zeta": "ζ", "wn": "ω_n", "zeta_wn": "ζω_n", "time_constant": "τ_R", "t_double": "T2", "cap": "CAP"}
UNITS = {"zeta": "", "wn": " rad/s", "zeta_wn": " rad/s", "time_constant": " s", "t_double": " s",
         "cap": " 1/(g·s²)"}
LEVELS = (1, 2, 3)


def _quantity(mode: Mode, quantity: str, n_alpha: float | None = None) -> float | None:
    """The mode's value of ``quantity``; None where it has none (ζ and ω_n of an oscillatory mode that is one real
    root, or two of opposite sign: no damped quadratic). A stable mode's T2 and an unstable one's τ are ∞.
    CAP = ω_n²/(n/α) [1/(g·s²)] (MIL-F-8785C §3.2.2.1.1) needs ``n_alpha`` [g/rad]."""
    if quantity in ("zeta", "wn", "zeta_wn", "cap") and mode.name in OSCILLATORY and mode.aperiodic and not mode.overdamped:
        return None
    if quantity == "cap":
        return None if n_alpha is None else mode.wn**2 / n_alpha
    if quantity == "zeta":
        return mode.zeta
    if quantity == "wn":
        return mode.wn
    if quantity == "zeta_wn":
        return mode.zeta * mode.wn
    if quantity == "time_constant":
        return mode.time_constant if mode.stable and mode.time_constant is not None else math.inf
    if quantity == "t_double":
        return mode.t_double if mode.t_double is not None else math.inf
    raise ValueError(quantity)


def _meets(band: Band, value: float | None) -> bool:
    return value is not None and (band.lo is None or value >= band.lo) and (band.hi is None or value <= band.hi)


def _num(x: float, bound: float | None = None) -> str:
    """x to 3 significant figures, or more where that would print a bound it is not equal to."""
    text = f"{x:.0f}" if abs(x) >= 100 else f"{x:#.3g}".rstrip(".")
    if bound is not None and x != bound and float(text) == bound:
        text = f"{x:.6g}"
    return text


def _lim(x: float, q: str) -> str:
    """A bound as the specification's tables print it: damping ratios to two decimals, the rest as typed."""
    return f"{x:.2f}" if q == "zeta" else f"{x:g}"


def _bound_text(band: Band, q: str) -> str:
    sym, unit = SYMBOLS[q], UNITS[q]
    if band.lo is not None and band.hi is not None:
        return f"{_lim(band.lo, q)} ≤ {sym} ≤ {_lim(band.hi, q)}{unit}"
    if band.lo is not None:
        return f"{sym} ≥ {_lim(band.lo, q)}{unit}"
    assert band.hi is not None
    return f"{sym} ≤ {_lim(band.hi, q)}{unit}"


def _why(band: Band, q: str, value: float | None, mode: Mode, met: bool) -> str:
    """One band against the mode's value: 'ζ 0.21 ≥ 0.08', 'ζ 2.81 > 2', 'spiral stable (no T2)'."""
    sym, unit = SYMBOLS[q], UNITS[q]
    label = mode.name.replace("_", " ")
    if value is None:
        return f"{label} is not a damped oscillation ({sym} undefined: real roots of opposite sign)"
    if math.isinf(value):
        return f"{label} stable (no {sym})" if q == "t_double" else f"{label} unstable (no {sym})"
    if met:
        if band.lo is not None and band.hi is not None:
            return f"{sym} {_num(value)} within {_lim(band.lo, q)}-{_lim(band.hi, q)}{unit}"
        bound = band.lo if band.lo is not None else band.hi
        assert bound is not None
        return f"{sym} {_num(value, bound)}{unit} {'≥' if band.lo is not None else '≤'} {_lim(bound, q)}{unit}"
    if band.lo is not None and value < band.lo:
        return f"{sym} {_num(value, band.lo)}{unit} < {_lim(band.lo, q)}{unit}"
    assert band.hi is not None
    return f"{sym} {_num(value, band.hi)}{unit} > {_lim(band.hi, q)}{unit}"


def _judge(req: Requirement, mode: Mode, n_alpha: LoadPerAlpha | None = None) -> tuple[int | None, str]:
    """The best level whose every band holds (a level without a band has no bound), and the sentence: the level,
    the value against the bound that decides it, the bound a better level needs, what the row does not carry,
    the n/α a CAP was formed with, and the paragraph."""
    na = n_alpha.value if n_alpha is not None else None
    values = {q: _quantity(mode, q, na) for q in {b.quantity or req.quantity for b in req.bands}}
    context = "".join(f"; {x}" for x in (req.note, f"n/α {_num(na)} g/rad ({n_alpha.basis})" if n_alpha and na else "")
                      if x)
    failed: list[str] = []  # why each better level is not met
    for level in LEVELS[:req.lowest]:
        bands = [b for b in req.bands if b.level == level]
        misses = [b for b in bands if not _meets(b, values[b.quantity or req.quantity])]
        if not misses:
            held = [_why(b, b.quantity or req.quantity, values[b.quantity or req.quantity], mode, True) for b in bands]
            reason = "; ".join(held) if held else f"no Level {level} bound on {SYMBOLS[req.quantity]}"
            tail = f" (Level {level - 1} needs {'; '.join(failed)})" if failed else ""
            return level, f"Level {level}: {reason}{tail}{context}, {req.paragraph}"
        failed = [_bound_text(b, b.quantity or req.quantity) for b in misses]
        last = [_why(b, b.quantity or req.quantity, values[b.quantity or req.quantity], mode, False) for b in misses]
    if req.lowest < LEVELS[-1]:  # beyond the last boundary carried: not judged further, never a Level 3 by default
        return None, (f"Beyond Level {req.lowest}: {'; '.join(last)} (Level {req.lowest} needs {'; '.join(failed)}); "
                      f"no level given{context}, {req.paragraph}")
    return None, f"No level: {'; '.join(last)} (Level 3 needs {'; '.join(failed)}){context}, {req.paragraph}"


def _limits(bands: Sequence[Band], quantity: str) -> str:
    parts = []
    for band in bands:
        q = band.quantity or quantity
        parts.append(f"L{band.level}: {_bound_text(band, q)}")
    return "; ".join(parts)


def _not_judged(req: Requirement, mode: Mode, n_alpha: LoadPerAlpha | None) -> str | None:
    """Why a CAP requirement cannot be judged on a damped short period (no n/α), or None when it can."""
    if req.quantity != "cap" or _quantity(mode, "wn") is None:
        return None
    if n_alpha is None or n_alpha.value is None:
        why = n_alpha.basis if n_alpha is not None else "no n/α was given"
        return f"Not judged: {why}, so CAP = ω_n²/(n/α) cannot be formed, {req.paragraph}"
    return None


def mil_f_8785c(modes: Sequence[Mode], vehicle_class: str, category: str,
                n_alpha: LoadPerAlpha | None = None) -> list[Verdict]:
    """MIL-F-8785C verdicts for every named mode present; class I-IV (II-L / II-C), category A-C. ``n_alpha``:
    the model's n/α [g/rad] (``app.dynamics.load_factor``) for the short-period frequency requirement
    (§3.2.2.1.1), whose verdict says why when its value is None; without it that requirement is not judged."""
    if vehicle_class not in CLASSES:
        raise ValueError(f"class must be one of {', '.join(CLASSES)}")
    if category not in CATEGORIES:
        raise ValueError(f"category must be one of {', '.join(CATEGORIES)}")
    out: list[Verdict] = []
    for req in REQUIREMENTS:
        if vehicle_class not in req.classes or category not in req.categories or (req.quantity == "cap" and
                                                                                   n_alpha is None):
            continue
        na = n_alpha.value if n_alpha is not None and req.quantity == "cap" else None
        for mode in modes:
            if mode.name != req.mode:
                continue
            value = _quantity(mode, req.quantity, na)
            refused = _not_judged(req, mode, n_alpha)
            level, sentence = (None, refused) if refused else _judge(req, mode, n_alpha if req.quantity == "cap" else None)
            shown = None if value is None or math.isinf(value) else float(value)
            out.append(Verdict(f"MIL-F-8785C {req.mode} {req.quantity}", req.paragraph, mode.name, req.quantity, shown,
                               level, level == 1, _limits(req.bands, req.quantity) + (f"; {req.note}" if req.note else ""),
                               sentence, na, refused is None))
    return out


def one_cycle_to_half(modes: Sequence[Mode]) -> list[Verdict]:
    """Delta damping 1953 §8: an oscillation should damp to half amplitude within one cycle (C½ ≤ 1)."""
    out = []
    for mode in modes:
        if not mode.oscillatory:
            continue
        c = mode.cycles_to_half
        ok = c is not None and c <= 1.0
        label = mode.name.replace("_", " ")
        if c is None:
            why = f"Fails: the {label} does not damp ({'undamped' if mode.eigenvalue.real == 0 else 'unstable'})"
        else:
            why = f"{'Passes' if ok else 'Fails'}: the {label} halves in {_num(c, 1.0)} cycles {'≤' if ok else '>'} 1"
        out.append(Verdict("Delta damping 1953 one cycle to half amplitude", "Delta damping 1953 §8", mode.name,
                           "cycles_to_half", c, None, ok, "C½ ≤ 1 (unstable or undamped: fails)",
                           f"{why}, Delta damping 1953 §8"))
    return out
