"""The static lateral derivatives' chart methods (app/aerodynamics/lateral_static.py) against the intermediate
numbers Digital DATCOM printed with DUMP CASE (tests/aerodynamics/data/datcom-runs/latstat, README there), and
the chart look-up's closed-form behaviour."""

from __future__ import annotations

import functools
import math
import re
from pathlib import Path

import numpy as np
import pytest

from app.aerodynamics import estimate
from app.aerodynamics import methods as m
from app.aerodynamics.body_lift import station_slopes
from app.aerodynamics.charts import chart
from app.aerodynamics.estimate_lateral import tail_alone_lift
from app.aerodynamics.estimate_layout import layout
from app.aerodynamics.lateral_static import wing_body_side_force_factor, wing_yaw_mach_factor
from app.aerodynamics.reader import NamelistReader
from app.configurations.deck import parse_deck
from app.estimates.service import deck_reynolds
from app.units import FT
from tests.helpers import datcom_accuracy as acc
from tests.helpers.datcom_dump import dump

RUNS = Path(__file__).parent / "data" / "datcom-runs" / "latstat"
DECKS = ("ex3_case1_dump", "citation_total_dump", "navion_total_dump")  # (and citation_tail_dump, below)
# and wing-body-tail-20 with DUMP CASE: a horizontal tail at −2° of incidence, its ZH turned by it for 22B
FIN_DECKS = (*DECKS, "wbt20_dump")
DEG = 180.0 / math.pi


@functools.cache
def parts(name: str) -> tuple[dict[str, float], dict[str, tuple[float, ...]]]:
    """The estimate's parts at its one Mach, and its CY_beta, Cn_beta, Cl_beta at each α."""
    case = parse_deck((RUNS / f"{name}.inp").read_text()).cases[0]
    reynolds, _ = deck_reynolds(case, None)
    e = estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca},
                 reynolds_per_m=reynolds)
    return ({k: v[0] for k, v in e.parts.items() if v},
            {k: e.values[k][0] for k in ("CY_beta", "Cn_beta", "Cl_beta") if k in e.values})


def close(ours: float, datcom: float, rel: float) -> bool:
    return abs(ours - datcom) <= rel * abs(datcom)


@pytest.mark.parametrize("name", FIN_DECKS)
def test_fin_charts_as_datcom(name: str) -> None:
    """5.3.1.1's end-plate charts, k_v and 5.4.1.1's sidewash as SUBLAT's STB(116...121), C_Lα,v STB(5), and the
    tail's C_Yβ VT(141) [1/deg]."""
    p, d = parts(name)[0], dump(name)
    assert close(p["Av(B)/Av"], d["STB", 120], 0.002)
    assert close(p["Av(HB)/Av(B)"], d["STB", 121], 0.002)
    assert close(p["K_H_fin"], d["STB", 119], 0.002)
    assert close(p["Av_eff"], d["STB", 116], 0.002)
    assert close(p["k_v"], d["STB", 118], 1e-6)
    assert close(p["sidewash"], d["STB", 117], 0.002)
    # the section slope is ours (4.1.1.2 from the NACA designation or CLALPA), so C_Lα,v within 3 %
    assert close(p["CLa_V"], d["STB", 5], 0.03)
    assert close(p["CYb_V"], d["VT", 141] * DEG, 0.03)


@pytest.mark.parametrize("name", DECKS)
def test_wing_body_side_force_and_body_yaw_as_datcom(name: str) -> None:
    """5.2.1.1's K_i (STB(57)) and 5.2.3.1's K_N (STB(15)) and the body's C_nβ (BW(161))."""
    p, d = parts(name)[0], dump(name)
    assert close(p["K_i"], d["STB", 57], 0.002)
    assert close(p["K_N"], d["STB", 15], 0.01)
    assert close(p["Cnb_body"], d["BW", 161] * DEG, 0.015)


@pytest.mark.parametrize("name", DECKS)
def test_wing_roll_charts_as_datcom(name: str) -> None:
    """5.1.2.1's chart values (STB(66...71)) and 5.2.2.1's K_f (STB(8)) and increments (STB(13), STB(14)),
    per degree in the dump, per radian in the estimate."""
    p, d = parts(name)[0], dump(name)
    assert close(p["Clb/CL_sweep_wing"], d["STB", 68] * DEG, 0.002)
    assert close(p["K_M_sweep_wing"], d["STB", 71], 0.002)
    assert close(p["Clb/CL_aspect_wing"], d["STB", 70] * DEG, 0.002)
    assert close(p["K_f_wing"], d["STB", 8], 0.002)
    assert close(p["Clb/dihedral_wing"], d["STB", 67] * DEG ** 2, 0.002)
    assert close(p["K_M_dihedral_wing"], d["STB", 66], 0.002)
    assert close(p["dClb/twist_wing"], d["STB", 69] * DEG ** 2, 0.002)


@pytest.mark.parametrize("name", (*FIN_DECKS, "citation_tail_dump"))
def test_a_horizontal_tails_side_force_and_yawing_moment_as_datcom(name: str) -> None:
    """The horizontal tail's C_Yβ (5.1.1.1) and C_nβ (5.1.3.1) as a wing alone's at the case's first α, as SUBLAT's
    second pass gives HT(141) and HT(161) [1/deg]: on the tail alone's lift there (HT(21)) over its lift at Mach 0
    (CLMCH0's B(3)), and 5.1.3.1's x̄ (here from the tail's quarter-MAC, not the program's C_m/C_N: within 2 %).
    The configuration's C_Yβ and C_nβ, BWHV(141), BWHV(161), add them there: within 0.2 % (the Citation's first α
    is −16°, outside the estimate's ±8°; its HT(161) is 2.7 % of its C_nβ, wing-body-tail-20's 12 %)."""
    (p, lat), d = parts(name), dump(name)
    assert close(p["CYb_H"], d["HT", 141] * DEG, 0.002)
    assert close(p["Cnb_H"], d["HT", 161] * DEG, 0.02)
    assert close(lat["CY_beta"][0], d["BWHV", 141] * DEG, 0.002)
    assert close(lat["Cn_beta"][0], d["BWHV", 161] * DEG, 0.002)


@pytest.mark.parametrize("name", ("citation_total_dump", "wbt20_dump", "wbt20_fin_down_dump"))
def test_a_vertical_panels_arm_and_height_are_the_programs(name: str) -> None:
    """The vertical tail's arm and height in its C_lβ and rotary terms, STB(11), STB(12) [ft]: ZV + ȳ standing up,
    −(ZV + ȳ) hanging down (VERTUP=.FALSE., wing-body-tail-20 with ZV 0.3 ft: −2.31 ft, where the deck's
    geometry, ZV − ȳ, puts −1.71 ft)."""
    p, d = parts(name)[0], dump(name)
    assert close(p["l_V"] / FT, d["STB", 11], 1e-5)
    assert close(p["z_V"] / FT, d["STB", 12], 1e-5)


def test_ventral_fin_as_datcom() -> None:
    """The Citation's ventral fin as SUBLAT's second pass takes it (STBH(116...118), its C_Yβ VF(141)): the charts
    without an end plate, the horizontal tail's sidewash, swept as the program sweeps it (the vertical tail's
    SAVSI); its arm and height STBH(11), STBH(12) [ft], the height −(ZVF + ȳ) − ZCG where the deck's ZVF = 7.4 ft
    would put the fin's MAC above the body's axis."""
    p, d = parts("citation_total_dump")[0], dump("citation_total_dump")
    assert close(p["Av_eff_VF"], d["STBH", 116], 0.002)
    assert close(p["sidewash_VF"], d["STBH", 117], 0.002)
    assert close(p["k_VF"], d["STBH", 118], 1e-6)
    assert close(p["CYb_VF"], d["VF", 141] * DEG, 0.002)  # 6.1 % short with the deck's 80° of sweep
    assert close(p["l_VF"] / FT, d["STBH", 11], 1e-5)
    assert close(p["z_VF"] / FT, d["STBH", 12], 1e-5)


@pytest.mark.parametrize("name", ("citation_total_dump", "navion_total_dump"))
def test_a_body_with_upper_and_lower_lines_takes_its_planform_slope(name: str) -> None:
    """A body given by ZU/ZL: its C_Yβ is −K_p S_p/S (4.2.1.2's planform method, routine BODOPT's BODY(101), per
    degree in the dump), and the wing-body's K_i times it plus the dihedral term is BW(141)."""
    p, d = parts(name)[0], dump(name)
    assert close(p["CYb_body"], -d["BODY", 101] * DEG, 1e-4)
    assert close(p["CYb_WB"], d["BW", 141] * DEG, 1e-4)


def test_horizontal_tail_side_force_as_datcom() -> None:
    """The Citation's horizontal tail (9.2° of dihedral) as a surface alone, 5.1.1.1 as SUBLAT takes it, at the
    first α of the schedule: HT(141) = BWH(141) − BW(141), and the complete aircraft's C_Yβ BWHV(141) [1/deg]."""
    p, lat = parts("citation_tail_dump")
    d = dump("citation_tail_dump")
    assert close(p["CYb_H"], (d["BWH", 141] - d["BW", 141]) * DEG, 0.01)
    assert close(lat["CY_beta"][0], d["BWHV", 141] * DEG, 0.015)


def test_a_wing_alones_side_force_takes_its_lift_at_mach_zero_as_the_program_does() -> None:
    """Example 2's straight wing (ALPHAI 0.123°, CLI 0.127, CLALPA 0.1335/deg, CLAMO 0.105/deg, ALIW 2°, Mach 0.6):
    5.1.1.1's C_L,0 is the program's lift at Mach 0 (CLMCH0), from the zero lift α_i − c_li/CLAMO, −1.0865° (its
    DUMP A(126), beside A(134) −0.8283° at Mach 0.6), on CLAMO's section slope. The wing's C_Yβ is then within
    2 % of the print at every α of −2…8° (it was −19 % at −2°, where C_L is 0.022, with the Mach number's zero
    lift and section slope)."""
    from app.aerodynamics.section_reader import mach_zero_lift_shift, zero_lift
    from app.formats.datcom_echo import deck_from_output

    text = (Path(__file__).parents[1] / "formats" / "data" / "real" / "datcom" / "ex2.out").read_text()
    dumped: dict[int, float] = {}
    for k, v in re.findall(r"A\(\s*(\d+)\)=\s*(\S+)", text):  # the first case's DUMP A: the straight wing
        dumped.setdefault(int(k), float(v))
    case = next(c for c in parse_deck(deck_from_output(text) or "").cases if "STRAIGHT" in (c.caseid or ""))
    rd = NamelistReader(case.namelists, case.dim)
    slope = math.degrees(0.1335)  # CLALPA [1/rad]
    section = zero_lift(rd, "WGSCHR", "W", slope, {}, "ALIW") + math.radians(2.0)
    assert math.degrees(section) == pytest.approx(dumped[134], abs=1e-4)
    assert math.degrees(section + mach_zero_lift_shift(rd, "WGSCHR", slope)) == pytest.approx(dumped[126], abs=1e-4)
    straight = next(r for r in acc.compare_print("public", "ex2", text) if "STRAIGHT" in r.label)
    side_force = [p for p in straight.points if p.name == "CY_beta"]
    assert len(side_force) == 5 and all(abs(p.error) <= 0.02 for p in side_force), side_force


def test_cranked_wing_alone_as_datcom() -> None:
    """A cranked wing alone (generated wing-01): C_lβ/C_L of its two panels' charts weighted by their lift, as SUBLAT
    sums them, (STB(127) + STB(126))/STB(58) [1/deg], and the inboard and outboard panels' own values."""
    p, d = parts("wing01_cranked_dump")[0], dump("wing01_cranked_dump")
    assert close(p["Clb/CL_wing"], (d["STB", 127] + d["STB", 126]) / d["STB", 58] * DEG, 1e-4)
    assert close(p["Clb/CL_inboard_wing"], (d["STB", 132] * d["STB", 134] + d["STB", 133]) * DEG, 1e-4)
    assert close(p["Clb/CL_outboard_wing"], (d["STB", 128] * d["STB", 130] + d["STB", 129]) * DEG, 1e-4)


def test_cranked_wing_on_a_body_as_datcom() -> None:
    """A cranked wing on a body (generated wing-body-06, 7.2° of dihedral): K_f on the panels' sweep terms plus their
    aspect-ratio terms, unweighted, and no dihedral term; the wing-body's C_lβ BW(181) from the program's own C_L
    BW(21) through it and 5.2.2.1's increments STB(13), STB(14) [1/deg]."""
    p, d = parts("wingbody06_cranked_dump")[0], dump("wingbody06_cranked_dump")
    on_body = d["STB", 8] * (d["STB", 132] * d["STB", 134] + d["STB", 128] * d["STB", 130]) + d["STB", 133] \
        + d["STB", 129]
    assert close(p["Clb/CL_wing"], on_body * DEG, 1e-4)
    assert close(d["BW", 21] * on_body + d["STB", 13] + d["STB", 14], d["BW", 181], 1e-3)  # the program's own sum
    assert close(p["dClb_dihedral_body"] + p["dClb_wing_height"], (d["STB", 13] + d["STB", 14]) * DEG, 0.01)


def test_a_dihedral_break_takes_figure_31_as_datcom() -> None:
    """The ASW-20's wing (SSPNDD: 3° of dihedral inboard and outboard of the break at 63 % of the semispan): 5.1.2.1's
    figure 31 in place of 29 and 30A, read at the inboard panel's span station STB(2) and at the tip (STB(64),
    STB(65)), its dihedral term (κ/β) [Γ_i F(η) + Γ_o (F(1) − F(η))] with the program's κ = STB(7) [1/deg of β],
    and the complete aircraft's C_lβ BWHV(181...) [1/deg]."""
    p, lat = parts("asw20_total_dump")
    d = dump("asw20_total_dump")
    assert close(p["eta_dihedral_break_wing"], d["STB", 2], 1e-4)
    assert close(p["F31_inboard_wing"], d["STB", 64], 0.002)
    assert close(p["F31_tip_wing"], d["STB", 65], 0.002)
    beta, dihedral = math.sqrt(1.0 - 0.1 ** 2), math.radians(3.0)
    term = d["STB", 7] / beta * (dihedral * d["STB", 64] + dihedral * (d["STB", 65] - d["STB", 64]))
    assert close(p["Clb_dihedral_break_wing"], term * DEG, 0.01)  # the section slope ours, 0.5 % from the program's
    for j, ours in enumerate(lat["Cl_beta"]):
        assert close(ours, d["BWHV", 181 + j] * DEG, 0.02), j


def test_a_straight_wing_with_a_break_reads_the_charts_at_its_inboard_panels_sweep() -> None:
    """The Seneca II's wing (TYPE 1, its trailing edge broken at 24 % of the semispan): figures 27, 28A, 29 and 30A
    read at the inboard panel's half-chord sweep A(70) = 14.3° (its equivalent planform's is 5.9°) and the twist
    term at its quarter-chord sweep, as SUBLAT does (STB(68), STB(71), STB(67), STB(66), STB(69)); K_f at the
    equivalent planform's (STB(8))."""
    p, d = parts("senecaii_total_dump")[0], dump("senecaii_total_dump")
    assert close(p["Clb/CL_sweep_wing"], d["STB", 68] * DEG, 0.002)
    assert close(p["K_M_sweep_wing"], d["STB", 71], 0.002)
    assert close(p["Clb/dihedral_wing"], d["STB", 67] * DEG ** 2, 0.002)
    assert close(p["K_M_dihedral_wing"], d["STB", 66], 0.002)
    assert close(p["dClb/twist_wing"], d["STB", 69] * DEG ** 2, 0.002)
    assert close(p["K_f_wing"], d["STB", 8], 0.002)


def test_example_3_totals_as_datcom() -> None:
    """Example 3 (wing, body, fin on the body with the horizontal tail at its root): C_Yβ and C_nβ the sums DATCOM
    printed (BW + VT), the same at every α."""
    p, lat = parts("ex3_case1_dump")
    d = dump("ex3_case1_dump")
    assert close(lat["CY_beta"][0], (d["BW", 141] + d["VT", 141]) * DEG, 0.01)
    assert close(lat["Cn_beta"][0], (d["BW", 161] + d["VT", 161]) * DEG, 0.01)
    assert len(set(lat["Cn_beta"])) == 1  # DATCOM's C_nβ has the body-axis arm at every α
    assert p["K_i"] == pytest.approx(1.0)  # a mid wing


def test_body_slopes_as_datcom() -> None:
    """dS/dx at example 3's body stations (figure 4.2.1.1-20's x₁) as the program prints −dS/dx, BD(175...)."""
    deck = (RUNS / "ex3_case1_dump.inp").read_text()

    def values(name: str) -> np.ndarray:
        hit = re.search(name + r"\(1\)=([-0-9.,\s]+?)(?:,\s*[A-Z]|\$)", deck)
        assert hit is not None
        return np.array([float(v) for v in hit.group(1).replace("\n", " ").split(",") if v.strip()])

    x, area = values(r"\bX"), values(r"\bS")
    d = dump("ex3_case1_dump")
    printed = np.array([d["BD", 175 + k] for k in range(len(x))])
    assert np.allclose(-station_slopes(x, area), printed, rtol=1e-4, atol=1e-7)


@pytest.mark.parametrize(("name", "rel"), (("wing-06", 0.02), ("wing-11", 0.25)))
def test_a_wing_alones_side_force_as_datcom_printed(name: str, rel: float) -> None:
    """A wing alone's C_Yβ at each α (5.1.1.1 as SUBLAT codes it, with its Mach factor on the dihedral's term too)
    against the generated decks' printed tables: wing-06's 7.6° of dihedral within 2 %; wing-11's, no dihedral and
    23° of sweep, its C_L² term alone, within 25 % (it goes with the square of the estimate's lift)."""
    runs = acc.RUNS / "wing"
    [result] = acc.compare_print("wing", name, (runs / f"{name}.out").read_text(), (runs / f"{name}.inp").read_text())
    points = [p for p in result.points if p.name == "CY_beta"]
    assert len(points) >= 6
    assert all(abs(p.error) <= rel for p in points), [(p.alpha_deg, p.datcom, p.ours) for p in points]


def test_the_navions_rolling_moment_in_sideslip_as_datcom_printed() -> None:
    """The Navion's C_lβ over −2…8°: the wing-body's along its 4.1.3.3 lift (SUBLAT's BW(21...)), the fin's arm in
    the stability axes, and the horizontal tail's with the tail alone's lift (HT(181...), no downwash), within 1 % of
    the printed table (with the tail's lift behind the downwash and the wing's straight one: −1…+7 %)."""
    [result] = acc.compare_print("public", "Navion", (acc.PUBLIC / "Navion.out").read_text())
    points = [p for p in result.points if p.name == "Cl_beta"]
    assert len(points) >= 5
    assert all(abs(p.error) <= 0.01 for p in points), [(p.alpha_deg, p.datcom, p.ours) for p in points]


def test_k_i_is_two_straight_lines() -> None:
    """K_i continues its two lines beyond the body (the Citation's wing above the top of its body)."""
    assert wing_body_side_force_factor(0.0, 2.0) == 1.0
    assert wing_body_side_force_factor(1.0, 2.0) == pytest.approx(1.49)
    assert wing_body_side_force_factor(-1.0, 2.0) == pytest.approx(1.85)
    assert wing_body_side_force_factor(-1.5, 2.0) == pytest.approx(1.0 + 0.85 * 1.5)


def test_a_carried_chart_reads_between_its_points() -> None:
    """Figure 5.3.1.1-22C (K_H) between two of its points (the lookup's modes: tests/aerodynamics/test_charts.py)."""
    assert chart("5.3.1.1-22C_KH")(0.75) == pytest.approx((0.77 + 0.83) / 2.0)  # its points at 0.7 and 0.8


def test_wing_yaw_stiffness_as_datcom() -> None:
    """5.1.3.1's C_nβ/C_L² of example 3's wing where its x̄ term vanishes (α = 0: DATCOM's C_m/C_N taken as zero
    there), STB(77) [1/deg]; the compressibility factor is 1 at M = 0."""
    d = dump("ex3_case1_dump")
    assert m.wing_yaw_stiffness_per_lift_squared(3.98406, 1.0, 0.0) / DEG == pytest.approx(d["STB", 77], rel=1e-4)
    assert wing_yaw_mach_factor(3.98406, math.sqrt(0.5), 0.0) == pytest.approx(1.0)


@pytest.mark.parametrize("name", ("wing-body-02", "wing-body-03", "wing-body-06", "wing-body-09", "wing-body-17",
                                  "wing-body-23"))
def test_a_wing_bodys_rolling_moment_in_sideslip_along_its_lift_as_datcom_printed(name: str) -> None:
    """The wing-body's C_lβ is SUBLAT's BW(21...) (its printed C_L) times C_lβ/C_L plus the constant terms (line
    29082): against the printed table, our C_lβ over our C_L has the slope and intercept of DATCOM's printed CLB over
    its printed CL, whatever our C_L's own error (the cranked wing-body-03, -06 and -23 lift from the section's zero
    lift, DATCOM's from α = 0)."""
    deck = acc.RUNS / "wing-body" / f"{name}.inp"
    [result] = acc.compare_print("wing-body", name, acc.read_text(deck.with_suffix(".out")), deck.read_text())
    mach = result.machs[0]
    by = {(p.name, p.alpha_deg): p for p in result.points if p.mach == mach}
    alphas = sorted(a for n, a in by if n == "Cl_beta" and ("CL", a) in by)
    assert len(alphas) >= 5
    fits = []
    for side in ("datcom", "ours"):
        cl = [getattr(by["CL", a], side) for a in alphas]
        clb = [getattr(by["Cl_beta", a], side) for a in alphas]
        fits.append(np.polyfit(cl, clb, 1))
    (slope_d, icpt_d), (slope_o, icpt_o) = fits
    assert slope_o == pytest.approx(slope_d, rel=0.005)
    assert icpt_o == pytest.approx(icpt_d, abs=2e-4)


@pytest.mark.parametrize(("name", "highest"), (("navion_total_dump", 20.0), ("citation_tail_dump", 14.0),
                                               ("asw20_total_dump", 4.0), ("senecaii_total_dump", 18.0)))
def test_the_horizontal_tails_rolling_moment_takes_the_tail_alones_lift_as_datcom(name: str, highest: float) -> None:
    """The horizontal tail's C_lβ lift is the tail alone's, SUBLAT's HT(21...): its exposed panels' in the free
    stream from its zero lift (its incidence in), along 4.1.3.3 to 4.1.3.4's maximum, as DATCOM's WING(21...) of a
    wing on a body, within 0.5 % (or 2e-4) up to the α where the program's post-stall branch, not written, takes
    over."""
    case = parse_deck((RUNS / f"{name}.inp").read_text()).cases[0]
    rd = NamelistReader(case.namelists, case.dim)
    naca = {c.surface: c.designation for c in case.naca}
    machs, alphas = rd.array("FLTCON", "MACH") or (), rd.array("FLTCON", "ALSCHD") or ()
    ours = tail_alone_lift(rd, layout(rd, machs, naca), 0, machs[0], naca, tuple(math.radians(a) for a in alphas))
    assert ours is not None
    d = dump(name)
    for j, (a, x) in enumerate(zip(alphas, ours, strict=True)):
        if abs(a) <= highest:
            assert x == pytest.approx(d["HT", 21 + j], rel=0.005, abs=2e-4), a
