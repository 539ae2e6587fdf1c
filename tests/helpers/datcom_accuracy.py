"""The estimate against Digital DATCOM as its oracle, shared by tests/aerodynamics/test_accuracy.py and
bench/estimate_accuracy.py: every deck kept with DATCOM's print (the generated families of
tests/aerodynamics/data/datcom-runs, and the public print files of tests/formats/data/real/datcom as the family
"public") is estimated with ``app.aerodynamics.estimate`` and each derivative compared with the table DATCOM
printed for the case's complete configuration, at each printed α of −2…8° and each Mach ≤ 0.6.

The error of one point: relative, (ours − DATCOM)/|DATCOM|, for the derivatives and C_D; the difference for C_L and
C_m (they pass through zero in that range); for C_Yp and C_np the smaller of the relative error and 0.30 × |Δ| /
(0.01 per rad), so that the goal "30 % or 0.01 per rad" reads as 0.30 either way. A case the estimate refuses, and a
derivative DATCOM printed but the estimate does not give, count as misses (an infinite error, with the reason).
A point where DATCOM prints zero (|value| < 1e-9) has no relative error and is left out. C_D, C_L and C_m are
compared with the interval their rounded print stands for (``PRINTED_HALF_UNIT``).
"""

from __future__ import annotations

import gzip
import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

from app.aerodynamics import DIM_METRES, MAX_MACH, Estimate, Refused, estimate
from app.configurations.deck import Case, parse_deck
from app.estimates.service import deck_reynolds, isa_reynolds
from app.formats import datcom
from app.formats.datcom_echo import deck_from_output
from app.units import RAD_TO_DEG

ROOT = Path(__file__).resolve().parents[2]
RUNS = ROOT / "tests" / "aerodynamics" / "data" / "datcom-runs"
PUBLIC = ROOT / "tests" / "formats" / "data" / "real" / "datcom"
CEILINGS = RUNS / "ceilings.json"
FAMILIES = ("wing", "body", "wing-body", "wing-body-tail", "canard")
PUBLIC_FAMILY = "public"
ALPHA_RANGE = (-2.0, 8.0)  # [deg] the printed α compared

# our name → DATCOM's column
COLUMNS = {"CL_alpha": "CLA", "Cm_alpha": "CMA", "CL_q": "CLQ", "Cm_q": "CMQ", "CL_alphadot": "CLAD",
           "Cm_alphadot": "CMAD", "CY_beta": "CYB", "Cn_beta": "CNB", "Cl_beta": "CLB", "Cl_p": "CLP",
           "Cn_r": "CNR", "Cl_r": "CLR", "CY_p": "CYP", "Cn_p": "CNP", "CL": "CL", "Cm": "CM", "CD": "CD"}
COEFFICIENTS = frozenset({"CD", "CL", "Cm"})  # not per degree in DATCOM's print
# DATCOM prints its coefficients in fixed point: C_D and C_L to 0.001, C_m to 0.0001 (F8.3, F9.4; its derivatives in
# E format to four digits). A printed C_D of 0.005 stands for any value in [0.0045, 0.0055): a point's error is its
# distance to that interval, not to its middle, which at C_D = 0.005 alone would be up to 10 %.
PRINTED_HALF_UNIT = {"CD": 0.0005, "CL": 0.0005, "Cm": 0.00005}
# Digital DATCOM adds a powered configuration's power increments (4.6) to its printed C_D, C_L, C_m, C_N and C_A
# only (HEADR, datcom.f lines 11654-11662): the C_Lα and C_mα it prints beside them are the power-off slopes. The
# estimate's own slopes are those of its powered C_L and C_m; these two are compared with the estimate of the same
# deck without its power namelists.
POWER_OFF_SLOPES = frozenset({"CL_alpha", "Cm_alpha"})
POWER_NAMELISTS = frozenset({"JETPWR", "PROPWR"})
ABSOLUTE = frozenset({"CL", "Cm"})  # compared by their difference
EITHER = frozenset({"CY_p", "Cn_p"})  # 30 % or 0.01 per rad
EITHER_FLOOR = 0.01  # [1/rad]
DIVERGED = {"CL": 2.0, "CD": 1.0}  # a print beyond these below α = 8° has run away (``_diverged``)
# A deck whose $FLTCON NALPHA exceeds the angles its ALSCHD gives leaves the program's last α unset (10⁻³⁰, its NDM
# row). TBFUNX then reads each table at every α > 0 as beyond that "last" α, along the parabola through its last
# three entries (datcom.f lines 39108-39150): example 1's cambered body prints that parabola's slope as its C_Lα
# at 2°, 4°, 8° and 20°, to the last digit, and its table's own slope with NALPHA 10
# (tests/aerodynamics/test_body_alone.py). Those slopes at α > 0 are no reference and are not compared: C_Lα and
# C_mα, and a body alone's C_Yβ and C_nβ, which it prints as −C_Lα and −(c̄/b) C_mα (``_unset_alpha``).
UNSET_ALPHA_SLOPES = frozenset({"CL_alpha", "Cm_alpha"})
UNSET_ALPHA_BODY_SLOPES = frozenset({"CY_beta", "Cn_beta"})
GOAL = {"CL_alpha": 0.05, "Cm_alpha": 0.05, "CL_q": 0.05, "Cm_q": 0.05, "CL_alphadot": 0.10, "Cm_alphadot": 0.10,
        "CY_beta": 0.10, "Cn_beta": 0.10, "Cl_beta": 0.10, "Cl_p": 0.10, "Cn_r": 0.10, "Cl_r": 0.10, "CY_p": 0.30,
        "Cn_p": 0.30, "CL": 0.02, "Cm": 0.02, "CD": 0.10}


@dataclass(frozen=True)
class Point:
    """One (derivative, Mach, α) of one case: DATCOM's value [1/rad, or the coefficient], ours (None: a miss) and
    the error (signed; ±inf for a miss)."""

    name: str
    mach: float
    alpha_deg: float
    datcom: float
    ours: float | None
    error: float


@dataclass(frozen=True)
class CaseResult:
    """One case of one deck: what it was estimated as, or why it was refused (``refused``) or not compared at
    all (``skipped``: DATCOM's experimental data, or nothing printed to compare); its points; ``misses`` names
    what DATCOM printed but the estimate did not give."""

    family: str
    label: str
    configuration: str
    machs: tuple[float, ...]
    points: tuple[Point, ...]
    refused: str | None = None
    skipped: str | None = None
    misses: tuple[str, ...] = ()


@dataclass(frozen=True)
class Stat:
    """The distribution of |error| of one derivative over a family's points: count, median, 90th percentile
    (nearest rank), how many points are within the goal; and, for a view of the methods alone, the worst of the
    points estimated and the case it is in (a miss where none is), the misses (refused or not estimated) and the
    90th percentile of the points estimated."""

    n: int
    median: float
    p90: float
    worst: float
    worst_label: str
    within: int
    misses: int
    p90_estimated: float | None


def read_text(path: Path) -> str:
    """A print file, plain or gzipped (``.out.gz``)."""
    return gzip.decompress(path.read_bytes()).decode() if path.suffix == ".gz" else path.read_text()


def run_files(family: str) -> list[tuple[Path, Path]]:
    """(deck, print) of every kept run of ``family``."""
    out = []
    for p in sorted((RUNS / family).glob("*.out*")):
        stem = p.name.split(".out")[0]
        out.append((p.with_name(stem + ".inp"), p))
    return out


def _reynolds(case: Case, machs: tuple[float, ...]) -> tuple[float, ...] | None:
    """The Reynolds number per metre at each of ``machs``: the deck's RNNUB (None here: the estimate reads it), or,
    as DATCOM does with LOOP=1 and one altitude per Mach number, the ISA's at each Mach number's own altitude;
    otherwise the service's rule (the ISA at ALT(1))."""
    fl = case.namelists.get("FLTCON", {})
    alts, deck_machs = fl.get("ALT"), fl.get("MACH")
    alts = alts if isinstance(alts, tuple) else (alts,)
    deck_machs = deck_machs if isinstance(deck_machs, tuple) else (deck_machs,)
    if (fl.get("RNNUB") is None and fl.get("LOOP") in (None, 1.0) and len(alts) == len(deck_machs) > 1
            and all(isinstance(a, float) for a in alts)):
        pairs = {m: a for m, a in zip(deck_machs, alts, strict=True)}
        return tuple(isa_reynolds(float(pairs[m]) * DIM_METRES[case.dim], (m,))[0]  # type: ignore[arg-type]
                     for m in machs)
    return deck_reynolds(case, machs or None)[0]


def point_error(name: str, ours: float, theirs: float) -> float | None:
    """The signed error of one point (see the module), None where DATCOM's value is zero."""
    gap = ours - theirs
    if name in PRINTED_HALF_UNIT:  # the distance to the interval DATCOM's rounded print stands for
        gap = math.copysign(max(0.0, abs(gap) - PRINTED_HALF_UNIT[name]), gap)
    if name in ABSOLUTE:
        return gap
    if abs(theirs) < 1e-9:
        return None
    rel = gap / abs(theirs)
    if name in EITHER:
        scaled = GOAL[name] * (ours - theirs) / EITHER_FLOOR
        return rel if abs(rel) <= abs(scaled) else scaled
    return rel


def _diverged(blocks: list[datcom.Block]) -> str | None:
    """Why DATCOM's print of a case is no reference, when it is not: in any of its blocks (a component's too,
    whose numbers the complete configuration's are built from), a C_L beyond ``DIVERGED["CL"]`` or a C_D beyond
    ``DIVERGED["CD"]`` at an α of −2…8° and a subsonic Mach number, which nothing reaches in attached flow (the
    program's iterations have run away: wing-14 prints C_D = 10 at α = −2°)."""
    for b in blocks:
        if b.condition.mach > MAX_MACH + 5e-4:
            continue
        for name, limit in DIVERGED.items():
            for a, v in zip(b.table.alpha_deg, b.table.columns.get(name, ()), strict=False):
                if v is not None and ALPHA_RANGE[0] <= a <= ALPHA_RANGE[1] and abs(v) > limit:
                    return (f"DATCOM's print diverged: {name} = {v:.3g} at α = {a:g}°, Mach {b.condition.mach:g} "
                            f"(beyond {limit:g}: no reference)")
    return None


def _altitudes(case: Case, printed: list[datcom.Block]) -> tuple[float | None, ...]:
    """The flight conditions to estimate ``printed`` at, by altitude [m]: one estimate (None) unless the deck gives
    no RNNUB and prints one Mach number at several altitudes ($FLTCON LOOP=2 or 3: ex2's second case runs Mach
    0.6 at 0 and 90 000 ft), where each printed altitude is a condition of its own, its Reynolds number the ISA's
    there as DATCOM computes it."""
    if case.namelists.get("FLTCON", {}).get("RNNUB") is not None:
        return (None,)
    alts = [b.condition.altitude for b in printed]
    per_mach: dict[float, set[float | None]] = {}
    for b in printed:
        per_mach.setdefault(round(b.condition.mach, 4), set()).add(b.condition.altitude)
    if any(a is None for a in alts) or all(len(v) == 1 for v in per_mach.values()):
        return (None,)
    return tuple(sorted({a for a in alts if a is not None}))


def _points(want: list[tuple[str, float, float, float]], e: Estimate,
            unpowered: Estimate | None = None) -> tuple[list[Point], set[str]]:
    """DATCOM's points (name, Mach, α, value) set against the estimate ``e``: the points and the misses; a powered
    case's printed slopes against ``unpowered`` (``POWER_OFF_SLOPES``)."""
    points, misses = [], set()
    for name, mach, a, v in want:
        src = unpowered if unpowered is not None and name in POWER_OFF_SLOPES else e
        at = [i for i, m in enumerate(e.machs) if abs(m - mach) < 5e-4]
        if name not in src.values or not at or a not in src.alphas_deg:
            misses.add(name)
            points.append(Point(name, mach, a, v, None, math.inf))
            continue
        ours = src.values[name][at[0]][src.alphas_deg.index(a)]
        err = point_error(name, ours, v)
        if err is not None:
            points.append(Point(name, mach, a, v, ours, err))
    return points, misses


def _wanted(printed: list[datcom.Block]) -> list[tuple[float | None, str, float, float, float]]:
    """DATCOM's points of ``printed``: (altitude [m], name, Mach, α [deg], value per rad or the coefficient)."""
    want = []
    for b in printed:
        for name, column in COLUMNS.items():
            if column not in b.table.columns:
                continue
            per = RAD_TO_DEG if b.table.per == "deg" and name not in COEFFICIENTS else 1.0
            for a, v in zip(b.table.alpha_deg, b.table.columns[column], strict=False):
                if v is not None and ALPHA_RANGE[0] <= a <= ALPHA_RANGE[1]:
                    want.append((b.condition.altitude, name, b.condition.mach, a, v * per))
    return want


def unset_alpha(case: Case, configuration: str, name: str, alpha_deg: float) -> bool:
    """Whether DATCOM's printed ``name`` at ``alpha_deg`` is the parabola of an unset last α (``UNSET_ALPHA_SLOPES``):
    the case's NALPHA exceeds its ALSCHD, α > 0, and ``name`` a slope the program reads off its table there."""
    fltcon = case.namelists.get("FLTCON", {})
    count, alphas = fltcon.get("NALPHA"), fltcon.get("ALSCHD")
    given = len(alphas) if isinstance(alphas, tuple) else int(alphas is not None)
    if not isinstance(count, float) or round(count) <= given or alpha_deg <= 0.0:
        return False
    return name in UNSET_ALPHA_SLOPES or (configuration.endswith("BODY ALONE") and name in UNSET_ALPHA_BODY_SLOPES)


def _unpowered(case: Case, machs: tuple[float, ...], rn: tuple[float, ...] | None) -> Estimate | None:
    """The estimate of a powered case ($JETPWR, $PROPWR) without its power namelists, for the slopes DATCOM prints
    power-off (``POWER_OFF_SLOPES``); None for a case without power."""
    if not POWER_NAMELISTS & set(case.namelists):
        return None
    namelists = {k: v for k, v in case.namelists.items() if k not in POWER_NAMELISTS}
    return estimate(namelists, case.dim, machs=machs or None, naca={c.surface: c.designation for c in case.naca},
                    reynolds_per_m=rn)


def compare_case(family: str, label: str, case: Case, blocks: list[datcom.Block]) -> CaseResult:
    """Estimate one case and compare it with DATCOM's blocks of that case: one estimate for them all, or one per
    printed altitude where the deck runs a Mach number at several (``_altitudes``)."""
    if any(k.startswith("EXPR") for k in case.namelists):
        return CaseResult(family, label, "-", (), (), skipped="DATCOM substituted experimental data ($EXPR)")
    top = max(b.components for b in blocks)
    printed = [b for b in blocks if b.components == top and b.condition.mach <= MAX_MACH + 5e-4]
    want = [w for w in _wanted(printed) if not unset_alpha(case, printed[0].configuration if printed else "", w[1],
                                                           w[3])]
    if not want:
        return CaseResult(family, label, "-", (), (), skipped="nothing printed at Mach ≤ 0.6 and α of −2…8°")
    if (wild := _diverged(blocks)) is not None:
        return CaseResult(family, label, "-", (), (), skipped=wild)
    machs_raw = case.namelists.get("FLTCON", {}).get("MACH")
    machs_all = machs_raw if isinstance(machs_raw, tuple) else (machs_raw,)
    machs = tuple(float(m) for m in machs_all if isinstance(m, float) and m <= MAX_MACH)
    points: list[Point] = []
    misses: set[str] = set()
    for alt in _altitudes(case, printed):
        mine = [(n, m, a, v) for at, n, m, a, v in want if alt is None or at == alt]
        rn = _reynolds(case, machs) if alt is None else isa_reynolds(alt, machs)
        try:
            e = estimate(case.namelists, case.dim, machs=machs or None,
                         naca={c.surface: c.designation for c in case.naca}, reynolds_per_m=rn)
        except Refused as exc:
            miss = tuple(Point(n, m, a, v, None, math.inf) for _, n, m, a, v in want)
            return CaseResult(family, label, "-", machs, miss, refused=str(exc))
        got, missed = _points(mine, e, _unpowered(case, machs, rn))
        points += got
        misses |= missed
    return CaseResult(family, label, e.configuration, e.machs, tuple(points), misses=tuple(sorted(misses)))


def compare_print(family: str, label: str, text: str, deck: str | None = None) -> list[CaseResult]:
    """Every case of one print file (its deck from ``deck``, else rebuilt from the print's echo)."""
    try:
        parsed = datcom.parse(text)
    except datcom.DatcomError as exc:
        return [CaseResult(family, label, "-", (), (), skipped=f"not read: {exc.message}")]
    source = deck if deck is not None else deck_from_output(text) or ""
    out = []
    for case in parse_deck(source).cases:
        title = (case.caseid or "").strip()
        blocks = [b for b in parsed.blocks if (b.case or "").strip() == title]
        if blocks:
            out.append(compare_case(family, f"{label}: {title[:40]}" if family == PUBLIC_FAMILY else label, case,
                                    blocks))
    return out


def family_results(family: str) -> list[CaseResult]:
    if family == PUBLIC_FAMILY:
        return [r for p in sorted(PUBLIC.glob("*.out")) for r in compare_print(family, p.stem, p.read_text())]
    return [r for inp, out in run_files(family)
            for r in compare_print(family, inp.stem, read_text(out), inp.read_text())]


def all_results(families: Iterable[str] = (*FAMILIES, PUBLIC_FAMILY)) -> dict[str, list[CaseResult]]:
    return {f: family_results(f) for f in families}


def p90(values: list[float]) -> float:
    """The nearest-rank 90th percentile of ``values`` (an infinite value, a miss, counts as the largest)."""
    s = sorted(values)
    return s[max(0, math.ceil(0.9 * len(s)) - 1)]


def stats(results: Iterable[CaseResult]) -> dict[str, Stat]:
    by: dict[str, list[tuple[float, str]]] = {}
    for r in results:
        for pt in r.points:
            by.setdefault(pt.name, []).append((pt.error, r.label))
    out = {}
    for name in COLUMNS:
        if name not in by:
            continue
        errs = by[name]
        mags = [abs(x) for x, _ in errs]
        estimated = [t for t in errs if not math.isinf(t[0])]
        worst = max(estimated or errs, key=lambda t: abs(t[0]))
        finite = [m for m in mags if not math.isinf(m)]
        out[name] = Stat(len(errs), sorted(mags)[(len(mags) - 1) // 2], p90(mags), worst[0], worst[1],
                         sum(1 for m in mags if m <= GOAL[name] + 1e-12), len(mags) - len(finite),
                         p90(finite) if finite else None)
    return out


def _fmt(name: str, v: float, signed: bool = False) -> str:
    if math.isinf(v):
        return "miss"
    if name in ABSOLUTE:
        return f"{v:+.3f}" if signed else f"{v:.3f}"
    return f"{100 * v:+.0f} %" if signed else f"{100 * v:.0f} %"


def table(results: dict[str, list[CaseResult]]) -> Iterator[str]:
    """The markdown table: per family and derivative, the error's median, 90th percentile, worst (and its deck)
    and the count within the goal; then each family's refusals by reason."""
    yield ("| family | derivative | goal | points | median | 90th percentile | worst estimated (deck) | within goal | misses |"
           " 90th percentile of the estimated |")
    yield "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    for family, rs in results.items():
        for name, s in stats(rs).items():
            goal = f"{GOAL[name]:.2f}" if name in ABSOLUTE else f"{100 * GOAL[name]:.0f} %"
            if name in EITHER:
                goal += " or 0.01/rad"
            mark = " ✓" if s.p90 <= GOAL[name] else ""
            yield (f"| {family} | {name} | {goal} | {s.n} | {_fmt(name, s.median)} | {_fmt(name, s.p90)}{mark} | "
                   f"{_fmt(name, s.worst, True)} ({s.worst_label}) | {s.within}/{s.n} | {s.misses} | "
                   f"{'-' if s.p90_estimated is None else _fmt(name, s.p90_estimated)} |")


def refusals(results: dict[str, list[CaseResult]]) -> Iterator[str]:
    """Per family: the cases compared, refused (by reason) and not compared."""
    for family, rs in results.items():
        reasons: dict[str, list[str]] = {}
        for r in rs:
            if r.refused:
                reasons.setdefault(r.refused, []).append(r.label)
        skipped = sum(1 for r in rs if r.skipped)
        estimated = sum(1 for r in rs if not r.refused and not r.skipped)
        yield f"- **{family}**: {len(rs)} cases, {estimated} estimated, {len(rs) - estimated - skipped} refused" + (
            f", {skipped} not compared" if skipped else "") + ("." if not reasons else ":")
        for why, labels in sorted(reasons.items(), key=lambda t: -len(t[1])):
            yield f"  - {len(labels)} × {why}"
        missing: dict[str, int] = {}
        for r in rs:
            for m in r.misses:
                missing[m] = missing.get(m, 0) + 1
        if missing:
            yield "  - not estimated though DATCOM prints it: " + ", ".join(
                f"{k} ({v} cases)" for k, v in sorted(missing.items()))


def ceiling_of(name: str, value: float) -> float | None:
    """Today's 90th percentile rounded up a little (2 %, then to 0.5 % for a relative error, 0.001 for C_L or
    C_m): the ratchet's ceiling; None for a miss."""
    if math.isinf(value):
        return None
    step = 0.001 if name in ABSOLUTE else 0.005
    return round(math.ceil((value * 1.02 + step / 10) / step) * step, 3)


def ceilings(results: dict[str, list[CaseResult]]) -> dict[str, object]:
    """The ratchet of tests/aerodynamics/test_accuracy.py: per family and derivative, the ceiling of the 90th
    percentile (None while it is a miss), the floor of the points within the goal (today's less 2 %), and whether
    the goal is met today (then the test asserts it stays met)."""
    out: dict[str, object] = {}
    for family, rs in results.items():
        out[family] = {name: {"p90": ceiling_of(name, s.p90), "within": math.floor(0.98 * s.within), "points": s.n,
                              "goal_met": s.p90 <= GOAL[name]}
                       for name, s in stats(rs).items()}
    return {"about": "90th-percentile ceilings and within-goal floors of the estimate against Digital DATCOM, per "
                     "family and derivative (tests/helpers/datcom_accuracy.py); written by "
                     "`python bench/estimate_accuracy.py --ceilings`: lower them when a method improves",
            "families": out}


def case_rows(results: Iterable[CaseResult]) -> Iterator[tuple[str, str, str, str]]:
    """One row a case: label, what it was estimated as, its Mach numbers, and per derivative the smallest and
    largest error over its points with ✓ when all are within the goal (or why it was refused, not compared)."""
    for r in results:
        if r.skipped:
            yield r.label, "-", "-", f"not compared: {r.skipped}"
            continue
        if r.refused:
            yield r.label, "-", "-", f"refused: {r.refused}"
            continue
        cells = []
        for name in COLUMNS:
            errs = [p.error for p in r.points if p.name == name]
            if not errs:
                continue
            if any(math.isinf(x) for x in errs):
                cells.append(f"{name} not estimated")
                continue
            lo, hi = min(errs), max(errs)
            mark = " ✓" if all(abs(x) <= GOAL[name] for x in errs) else " ✗"
            if name in ABSOLUTE:
                cells.append(f"{name} {lo:+.3f}…{hi:+.3f}{mark}")
            else:
                cells.append(f"{name} {100 * lo:+.0f}…{100 * hi:+.0f} %{mark}")
        yield (r.label, r.configuration, ", ".join(f"{m:g}" for m in r.machs),
               "; ".join(cells) or "nothing printed to compare")
