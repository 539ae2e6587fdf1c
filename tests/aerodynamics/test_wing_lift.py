"""The wing-lift methods against Digital DATCOM's printed output (tests/aerodynamics/data/datcom-runs/lift, its
README) and their closed-form limits."""

from __future__ import annotations

import math
import re
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from app.aerodynamics.charts import chart
from app.aerodynamics.drag import chord_reynolds
from app.aerodynamics.estimate import estimate
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.result import Estimate
from app.aerodynamics.section_reader import section_slopes
from app.aerodynamics.section_shapes import STATIONS, SectionShape, section_shape
from app.aerodynamics.sections import (
    WEBER_POINTS,
    section_lift_slope,
    thickness,
    viscous_correction,
    weber_lift_slope,
)
from app.aerodynamics.wing_drag import span_efficiency, suction_parameter, suction_slopes
from app.aerodynamics.wing_lift import local_slope, naca_max_lift, wing_lift, wing_stall
from app.configurations.deck import parse_deck
from app.formats import datcom

RUNS = Path(__file__).parent / "data" / "datcom-runs" / "lift"
EXPOSED_MAC_FT = 2.0 * 5.0 * (1.0 + 0.5 + 0.25) / (3.0 * 1.5)  # the decks' wing: root 5 ft, taper 0.5


def _section_runs() -> list[tuple[str, str, float, float, float]]:
    out = []
    for deck in sorted(RUNS.glob("section_*.inp")):
        text, printed = deck.read_text(), deck.with_suffix(".out").read_text()
        designation = re.search(r"NACA-W-(\w)-(\S+)", text)
        mach = re.search(r" MACH=([\d.]+)", text)
        rnnub = re.search(r"RNNUB=([\dE.]+)", text)
        slope = re.search(r"MACH= *[\d.]+ LIFT-CURVE-SLOPE = +([\d.]+) /DEG", printed)
        assert designation and mach and slope, deck.name
        # without RNNUB (an altitude given) DATCOM's section method takes a chord Reynolds number of 10⁶
        chord_reynolds = float(rnnub.group(1)) * EXPOSED_MAC_FT if rnnub else 1.0e6
        out.append((designation.group(1), designation.group(2), float(mach.group(1)), chord_reynolds,
                    float(slope.group(1))))
    return out


SECTION_RUNS = _section_runs()


def test_the_runs_cover_each_series() -> None:
    assert len(SECTION_RUNS) == 22
    assert {s for s, *_ in SECTION_RUNS} == {"4", "5", "6"}
    assert sum("-" in d for s, d, *_ in SECTION_RUNS if s == "4") == 4  # the modified four-digit ones


@pytest.mark.parametrize(("series", "designation", "mach", "reynolds", "printed"), SECTION_RUNS,
                         ids=[f"{d}-M{m:g}" for _, d, m, _, _ in SECTION_RUNS])
def test_section_slope_as_datcom_prints_it(series: str, designation: str, mach: float, reynolds: float,
                                           printed: float) -> None:
    """4.1.1.2: within 0.3 % of the slope DATCOM printed (Re on the exposed MAC: RNNUB per ft times 3.8889 ft)."""
    slope = section_lift_slope(designation, mach, reynolds, series)
    assert slope is not None
    assert math.radians(slope) == pytest.approx(printed, rel=3e-3)


def test_zero_thickness_is_thin_airfoil_theory() -> None:
    """A flat plate: thin-airfoil theory's 2π, as Weber's N-point sum gives it (its loading 4α√((1 − x)/x) summed
    over ν = 1 … N − 1 is 2πα (N − 1)/N, the leading-edge point left out), and 2π/β (Prandtl-Glauert) at Mach 0.5
    within 1 %."""
    plate = SectionShape(np.zeros_like(STATIONS), np.zeros_like(STATIONS), 0.0)
    quadrature = (WEBER_POINTS - 1) / WEBER_POINTS
    assert weber_lift_slope(plate, 0.0)[0] == pytest.approx(2.0 * math.pi * quadrature, rel=1e-3)
    assert weber_lift_slope(plate, 0.5)[0] == pytest.approx(2.0 * math.pi * quadrature / math.sqrt(0.75), rel=1e-2)
    assert weber_lift_slope(plate, 0.0)[1] == pytest.approx(0.0, abs=1e-9)


def test_thickness_raises_the_inviscid_slope() -> None:
    """Potential flow: a thicker symmetrical section lifts more per radian (about 2π(1 + 0.77 t/c))."""
    thin, thick = (weber_lift_slope(s, 0.0)[0] for s in (section_shape("0006"), section_shape("0018")))
    assert 2.0 * math.pi < thin < thick
    assert thick / thin == pytest.approx(1.0 + 0.77 * 0.12, abs=0.04)


def test_viscous_correction_follows_its_chart() -> None:
    """The closed form against figure 4.1.1.2-8A's table (the chart's own points, within 3 %) and its floor."""
    chart = Path(__file__).parent.parent.parent / "app" / "aerodynamics" / "charts" / "4.1.1.2-8A_cla_ratio.csv"
    rows = [line.split(",") for line in chart.read_text().splitlines() if line and not line.startswith("#")][1:]
    for log_re, tan_half, ratio in ((float(a), float(b), float(c)) for a, b, c in rows):
        assert viscous_correction(tan_half, 10.0 ** log_re) == pytest.approx(ratio, rel=0.03)
    assert viscous_correction(0.5, 3e5) == pytest.approx(0.6896)


def test_the_deck_reynolds_number_reaches_the_section() -> None:
    """Through the reader: the deck's RNNUB on the exposed MAC, 10⁶ when the deck gives an altitude instead."""
    for name, printed in (("section_02", 0.11089), ("section_17", 0.09705)):
        case = parse_deck((RUNS / f"{name}.inp").read_text()).cases[0]
        rd = NamelistReader(case.namelists, case.dim)
        wing = rd.panel("WGPLNF", "XW", "ZW")
        machs = (float(rd.number("FLTCON", "MACH")),)
        naca = {c.surface: c.designation for c in case.naca}
        (slope,) = section_slopes(rd, "WGSCHR", machs, "W", naca, chord_reynolds(rd, machs, wing))
        assert math.radians(slope) == pytest.approx(printed, rel=3e-3)


def test_modified_four_digit_section_as_datcom_defines_it() -> None:
    """CORD4M's 0012-25 (the B-737's section) as DATCOM's PART print lists it (section_19): its half thickness at
    0.1 %, 1 %, 10 %, 30 %, 50 % (its maximum), 80 % and 98 % of the chord and its leading-edge radius; and the
    maximum-thickness station X/10 that the thickness ratio and station read."""
    shape = section_shape("0012-25")
    assert shape is not None
    text = (RUNS / "section_19.out").read_text()
    printed = {float(x): float(y) for x, y in re.findall(r"^ +([\d.]+) +([\d.]+) +[\d.]+ +-[\d.]+ ", text, re.M)}
    for x in (0.001, 0.01, 0.1, 0.3, 0.5, 0.8, 0.98):
        assert float(np.interp(x, STATIONS, shape.half_thickness)) == pytest.approx(printed[x], abs=6e-6)
    radius = re.search(r"LEADING EDGE RADIUS = +([\d.]+)", text)
    assert radius and shape.le_radius == pytest.approx(float(radius.group(1)), abs=6e-6)
    assert thickness("0012-25") == (0.12, 0.5) and thickness("2412-34") == (0.12, 0.4)


def test_unread_designations() -> None:
    assert section_shape("0012-27") is None  # a modified four-digit section of no trailing-edge slope in CORD4M
    assert section_lift_slope("12", 0.2, 1e6) is None


# --- the wing's lift to its maximum (4.1.1.4, 4.1.3.4, 4.1.3.3) --------------------------------------------------

def _dump(name: str) -> tuple[str, dict[str, dict[int, float]]]:
    text = (RUNS / f"{name}.out").read_text()
    arrays: dict[str, dict[int, float]] = {"A": {}, "B": {}}
    for array, index, value in re.findall(r"\b([AB])\(\s*(\d+)\)=\s*(\S+)", text):
        arrays[array][int(index)] = float(value)
    return text, arrays


MAXLIFT = sorted(p.stem for p in RUNS.glob("maxlift_*.inp"))


@pytest.mark.parametrize("name", MAXLIFT)
def test_section_maximum_lift_as_datcom_dumps_it(name: str) -> None:
    """4.1.1.4's c_lmax (A(132)) within 0.1 %, the section's Δy as DATCOM prints it, and 4.1.3.4-21A/B's
    C_Lmax/c_lmax (A(145)) and Δα_CLmax (A(144)) on the decks' 5° leading-edge sweep."""
    deck = (RUNS / f"{name}.inp").read_text()
    text, arrays = _dump(name)
    designation = re.search(r"NACA-W-\w-(\S+)", deck)
    rnnub = re.search(r"RNNUB=([\dE.]+)", deck)
    printed_dy = re.search(r"DELTA-Y = +([\d.]+)", text)
    assert designation and rnnub and printed_dy
    got = naca_max_lift(designation.group(1), float(rnnub.group(1)) * EXPOSED_MAC_FT)
    assert got is not None
    dy, clmax = got
    assert dy == pytest.approx(float(printed_dy.group(1)), abs=2e-4)
    assert clmax == pytest.approx(arrays["A"][132], rel=1e-3)
    assert chart("4.1.3.4-21A_CLmax_over_clmax")(dy, 5.0) == pytest.approx(arrays["A"][145], abs=1e-4)
    assert chart("4.1.3.4-21B_dalpha_CLmax")(dy, 5.0) == pytest.approx(arrays["A"][144], abs=1e-4)


@cache
def _wing_alone(name: str) -> tuple[Estimate, dict[float, tuple[float, float]]]:
    case = parse_deck((RUNS / f"{name}.inp").read_text()).cases[0]
    e = estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca})
    block = next(b for b in datcom.parse((RUNS / f"{name}.out").read_text()).blocks if "CLA" in b.table.columns)
    return e, dict(zip(block.table.alpha_deg, zip(block.table.columns["CL"], block.table.columns["CLA"],
                                                  strict=True), strict=True))


def test_wing_maximum_lift_as_datcom_dumps_it() -> None:
    """The NACA 2412 wing at Mach 0.3: C_Lmax (B(44), with 4.1.3.4-22's Mach increment) and α_CLmax (B(43))."""
    e, _ = _wing_alone("maxlift_02")
    _, arrays = _dump("maxlift_02")
    assert e.parts["CLmax_W_exposed"][0] == pytest.approx(arrays["B"][44], rel=2e-3)
    assert math.degrees(e.parts["alpha_CLmax_W"][0]) == pytest.approx(arrays["B"][43], abs=0.05)


@pytest.mark.parametrize("name", ["maxlift_02", "maxlift_06", "maxlift_09"])
def test_wing_lift_along_alpha_as_datcom_prints_it(name: str) -> None:
    """A wing alone (NACA 2412, 23012, 65-415): C_L within 0.004 of DATCOM's printed C_L at every α of −2…8°, and
    C_Lα, the local slope of that curve, within 0.5 % (rising by 10 % from −2° to 6° and falling beyond)."""
    e, printed = _wing_alone(name)
    for j, alpha in enumerate(e.alphas_deg):
        cl, cla = printed[alpha]
        assert e.values["CL"][0][j] == pytest.approx(cl, abs=4e-3), alpha
        assert math.radians(e.values["CL_alpha"][0][j]) == pytest.approx(cla, rel=5e-3), alpha
    assert any(n.startswith("CL along α: the exposed wing panels' lift by DATCOM 4.1.3.3") for n in e.notes)


def test_small_angles_are_the_linear_lift() -> None:
    """Near the zero lift the 4.1.3.3 curve is C_Lα (α − α0) (its C_N_AA term is of second order)."""
    slope, zero = 5.0, math.radians(-2.0)
    stall = wing_stall(7.0, 0.5, math.tan(math.radians(5.0)), 0.2, 3.0, 1.6, slope, zero)
    for d in (1e-3, -1e-3):
        assert float(wing_lift(stall, slope, zero, [zero + d])[0]) == pytest.approx(slope * d, rel=2e-2)
    low = wing_stall(1.5, 0.5, math.tan(math.radians(5.0)), 0.2, 3.0, 1.6, slope, zero)
    assert not low.high_aspect
    assert wing_lift(low, slope, zero, [0.1])[0] == pytest.approx(slope * (0.1 - zero))


def test_local_slope_is_exact_on_a_parabola() -> None:
    """On an uneven schedule the three-point slope of a parabola is its derivative, ends included."""
    a = np.radians([-4.0, -2.0, 0.0, 1.0, 2.0, 5.0, 8.0, 9.0])
    lift = 0.1 + 5.0 * a - 3.0 * a ** 2
    assert local_slope(a, lift) == pytest.approx(5.0 - 6.0 * a, rel=1e-9)
    assert local_slope(a, lift, first=4.0)[0] == 4.0


# --- the drag due to lift (4.1.5.2) and the leading-edge-suction slopes of 7.1.2.1/7.1.2.3's K -------------------

@pytest.mark.parametrize("name", ["maxlift_02", "maxlift_09"])
def test_drag_rise_along_alpha_as_datcom_prints_it(name: str) -> None:
    """C_D − C_D(−2°) within 0.0015 of DATCOM's at every α of −2…8° (C_L²/(π A e) along the 4.1.3.3 curve, e by
    figure 4.1.5.2-53's suction parameter); the zero-lift drag is 4.1.5.1's, measured elsewhere."""
    e, _ = _wing_alone(name)
    block = next(b for b in datcom.parse((RUNS / f"{name}.out").read_text()).blocks if "CD" in b.table.columns)
    printed = dict(zip(block.table.alpha_deg, block.table.columns["CD"], strict=True))
    ours = e.values["CD"][0]
    for j, alpha in enumerate(e.alphas_deg):
        assert ours[j] - ours[0] == pytest.approx(printed[alpha] - printed[e.alphas_deg[0]], abs=1.5e-3), alpha
    assert any("by DATCOM 4.1.5.2 on the exposed panels" in n for n in e.notes)


def test_span_efficiency_limits() -> None:
    """Full suction (R = 1): e = 1.1; none (R = 0): e = 1.1 C_Lα/(π A), the drag of the lift tilted back by α."""
    assert span_efficiency(4.5, 6.0, 1.0) == pytest.approx(1.1)
    assert span_efficiency(4.5, 6.0, 0.0) == pytest.approx(1.1 * 4.5 / (6.0 * math.pi))
    assert suction_parameter(0.0, 3.0) == 0.0
    assert suction_parameter(1e7, 3.0) == pytest.approx(0.9453)  # figure 53-B's table


def test_suction_slopes_closed_forms_and_example_5() -> None:
    """K = 1 when all the suction is kept (C_D − C_D0 = C_L²/(π A)), 0 when none is (C_D − C_D0 = C_L tan(α − α0)),
    and from the three slopes example 5's DUMP DYN prints, the K it prints (SUBRYW's formula)."""
    a = np.radians([-2.0, 0.0, 2.0, 4.0, 8.0, 12.0])
    zero, aspect = math.radians(-1.0), 4.0
    cl = 3.5 * (a - zero)
    full = suction_slopes(a, cl, 0.01 + cl ** 2 / (math.pi * aspect), 0.01, zero, aspect)
    none = suction_slopes(a, cl, 0.01 + cl * np.tan(a - zero), 0.01, zero, aspect)
    assert full.k == pytest.approx(np.ones(len(a)))
    assert none.k == pytest.approx(np.zeros(len(a)), abs=1e-9)
    rows = [ln.split(",") for ln in (RUNS / "7.1.2.3_K_ex5_dump.csv").read_text().splitlines()
            if ln and not ln.startswith("#")][1:]
    for _, tangent, drag, ideal, k, _ in rows:
        if float(tangent) != 1e-30:
            slopes = float(tangent), float(drag), float(ideal)
            assert (slopes[0] - slopes[1]) / (slopes[0] - slopes[2]) == pytest.approx(float(k), rel=1e-4)
