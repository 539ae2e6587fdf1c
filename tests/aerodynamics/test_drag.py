"""The drag polar and the zero-lift angle (app/aerodynamics/drag.py, app/aerodynamics/sections.py and the induced drag
of app/aerodynamics/vortex.py) against closed forms and the component drags real Digital DATCOM print files print
(their BASIC BODY and BASIC PLANFORM PROPERTIES tables)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from app.aerodynamics import drag, wing_body_drag, wing_drag
from app.aerodynamics import methods as m
from app.aerodynamics.charts import LINEAR, QUADRATIC, chart
from app.aerodynamics.estimate import estimate
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.sections import series_of, thickness, thickness_station, zero_lift_angle, zero_lift_moment
from app.aerodynamics.vortex import induced_drag_factor
from app.aerodynamics.wing_drag import lift_drag
from app.configurations.deck import parse_deck
from app.units import FT
from tests.helpers import datcom_accuracy as acc
from tests.helpers.datcom import body_drag, cases, planform_drag, printed
from tests.helpers.kept_runs import deck_wing, dump_blocks, estimate_run

# Reynolds number per foot and Mach number of each file's first case, as its $FLTCON gives them
FLIGHT = {"Navion": (1.07e6, 0.158), "ex3": (4.26e6, 0.6)}
SECTION = {"Navion": {"WGPLNF": (0.18, 0.4), "HTPLNF": (0.12, 0.4)}, "ex3": {"WGPLNF": (0.06, 0.4), "HTPLNF": (0.06, 0.4)}}
NAMES = {"WGPLNF": ("WING", "XW", "ZW"), "HTPLNF": ("HORIZONTAL TAIL", "XH", "ZH")}


def test_thin_airfoil_zero_lift_angles() -> None:
    """NACA 2412: −2.077° (thin-airfoil theory's classic value); symmetric sections zero; the a = 1.0 six-series
    mean line −c_li/(2π); a designation not read gives nothing rather than a guess."""
    assert math.degrees(zero_lift_angle("2412") or 0.0) == pytest.approx(-2.077, abs=0.005)
    assert zero_lift_angle("0012") == pytest.approx(0.0, abs=1e-12)
    assert zero_lift_angle("0012-25") == pytest.approx(0.0, abs=1e-12)
    assert zero_lift_angle("643-618") == pytest.approx(-0.6 / (2 * math.pi), rel=1e-12)
    assert -0.03 < (zero_lift_angle("23012") or 0.0) < -0.015  # the 230 line: about −1.1°
    assert zero_lift_angle("23112") is None and zero_lift_angle("X12") is None
    assert (series_of("643-618"), series_of("23014"), series_of("2412")) == ("6", "5", "4")
    assert thickness("643-618") == (0.18, 0.4) and thickness("23014") == (0.14, 0.3)


def test_the_thickness_of_modified_six_series_sections() -> None:
    """The A-modified six-series sections (NACA 64A010, 65A006) and a 63-series one: the last two digits the thickness,
    its station aft of 0.3 of the chord (0.40 on the 64 and 65 series, 0.35 on the 63, Abbott and von Doenhoff's
    tables), so that 4.1.5.1's form factor takes L = 1.2 on them."""
    assert thickness("64A010") == (0.10, 0.40) and thickness("65A006") == (0.06, 0.40)
    assert thickness("631-012") == (0.12, 0.35) and thickness("64-010") == (0.10, 0.40)
    # the one station the lift methods read too (4.1.1.4's and 4.1.3.4's c_lmax, the tail's lift along α)
    assert thickness_station("63A210") == 0.35 and thickness_station("65A004") == 0.40
    assert thickness_station(None) is None and thickness_station("X12") is None


def test_thin_airfoil_zero_lift_moments() -> None:
    """c_m,c/4 = (π/4)(A₂ − A₁): NACA 2412 −0.053 (thin-airfoil theory's classic value, Anderson's and Abbott and
    von Doenhoff's), symmetric sections none, the uniform-load line −c_li/4 (its load centred at mid-chord); the
    230 line's small moment, nose down."""
    assert zero_lift_moment("2412") == pytest.approx(-0.053, abs=0.0005)
    assert zero_lift_moment("0012") == pytest.approx(0.0, abs=1e-12)
    assert zero_lift_moment("643-618") == pytest.approx(-0.15, rel=1e-12)
    assert -0.02 < (zero_lift_moment("23012") or 0.0) < -0.005
    assert zero_lift_moment("23112") is None and zero_lift_moment("X12") is None


@pytest.mark.parametrize("name", ["Navion", "ex3"])
def test_surface_drag_against_datcoms_planform_table(name: str) -> None:
    """Each exposed surface's skin friction and zero-lift drag (4.1.5.1) against DATCOM's printed ones: within
    1.5 % and 8 % at Mach 0.16 (the Navion), 5 % and 6 % at Mach 0.6 (example 3), where this module's
    compressibility factor is weaker than DATCOM's chart."""
    re_ft, mach = FLIGHT[name]
    case = cases(name)[0]
    rd = NamelistReader(case.namelists, case.dim)
    s_ref = float(case.namelists["OPTINS"]["SREF"]) * FT ** 2  # type: ignore[arg-type]
    table = planform_drag(name)
    for namelist, (t_c, x_t) in SECTION[name].items():
        surface, xn, zn = NAMES[namelist]
        exposed = rd.panel(namelist, xn, zn).exposed()
        cf = drag.skin_friction(re_ft / FT * exposed.mac, mach)
        cd0, printed_cf = table[surface]
        assert cf == pytest.approx(printed_cf, rel=0.015 if name == "Navion" else 0.05), surface
        assert drag.surface_zero_lift_drag(cf, t_c, x_t, exposed.area, s_ref) == pytest.approx(
            cd0, rel=0.08 if name == "Navion" else 0.06), surface


def test_body_drag_against_example_3() -> None:
    """Example 3's body (4.2.3.1): its friction drag within 8 % (the skin friction's compressibility, above), its
    pressure drag exactly 60/(l/d)³ + 0.0025 l/d times the friction as DATCOM prints them, its base drag within
    10 %, and its wetted area from the perimeters within 1 %."""
    body = NamelistReader(cases("ex3")[0].namelists, "FT").body()
    assert body is not None
    printed_body = body_drag("ex3")
    s_ref = 2.25 * FT ** 2
    assert body.wetted_area / FT ** 2 == pytest.approx(printed_body["wetted"], rel=0.01)
    cf = drag.skin_friction(4.26e6 / FT * body.length, 0.6)
    friction, pressure, base = drag.body_zero_lift_drag(cf, body.fineness, body.wetted_area, body.max_area,
                                                        body.area_at(body.x[-1]), s_ref)
    assert friction == pytest.approx(printed_body["friction"], rel=0.08)
    assert pressure / friction == pytest.approx(printed_body["pressure"] / printed_body["friction"], rel=0.01)
    assert base == pytest.approx(printed_body["base"], rel=0.10)


def test_the_lattice_induced_drag_is_nearly_elliptic_on_a_tapered_wing() -> None:
    """C_Di/C_L² of a straight wing of taper 0.5: Oswald's e within 1 % of 1 at A = 4 and 8 (lifting-line theory
    puts its δ below 0.02), and falling with the aspect ratio as 1/(πA e)."""
    for aspect in (4.0, 8.0):
        s = aspect * 0.375
        k = induced_drag_factor(Panel(1.0, 0.5, s, s, 0.0, 0.25))
        assert 1.0 / (math.pi * aspect * k) == pytest.approx(1.0, abs=0.01)


def test_the_drag_polar_against_datcom() -> None:
    """C_D of the Navion (a cambered wing: its zero lift by thin-airfoil theory) and of example 3 within 3 % of what
    DATCOM printed at every α of −2…8° (its three decimals are ±0.0005: ±3 % of 0.017), each surface's C_D0 with
    its R_LS as CDRAG's (with R_LS = 1 both were 0-3 % short)."""
    for name, case, mach in (("Navion", "TOTAL: NAVlON WITH ELEVATORS AND NO FLAPS OR AILERON DEFLECTIONS", 0.158),
                             ("ex3", "CONFIGURATION BUILDUP, EXAMPLE PROBLEM 3, CASE 1", 0.6)):
        c = cases(name)[0]
        e = estimate(c.namelists, "FT", machs=(mach,), naca={x.surface: x.designation for x in c.naca})
        table = printed(name, case, "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL", mach, "CD")
        for j, a in enumerate(e.alphas_deg):
            assert e.values["CD"][0][j] == pytest.approx(table[a], rel=0.03), (name, a)
        assert e.sections["CD"] == ("4.1.5.1", "4.1.5.2", "4.2.3.1", "4.3.3.1") + (("4.3.3.2",) if name == "ex3" else ()) \
            + ("4.5.3.1",)
    nl = {k: v for k, v in cases("Navion")[0].namelists.items()}
    nl["FLTCON"] = {k: v for k, v in nl["FLTCON"].items() if k != "RNNUB"}
    without = estimate(nl, "FT")
    assert "CD" not in without.values and any("RNNUB" in n for n in without.notes)


def test_a_mach_number_the_deck_does_not_give_scales_its_reynolds_number_and_says_so() -> None:
    c = cases("Navion")[0]
    e = estimate(c.namelists, "FT", machs=(0.3,), naca={x.surface: x.designation for x in c.naca})
    assert "CD" in e.values
    assert any("RNNUB scaled from Mach 0.158" in n for n in e.notes)


def test_the_wing_body_interference_factor_against_datcoms_dump() -> None:
    """R_WB of figure 4.3.3.1-37 as WBDRAG reads it: 1.07163 for the generated wing-body-04 at Mach 0.22 on a body
    Reynolds number of 1.69111·10⁷ (DATCOM's DUMP WB: WB(18), WB(19)), below the chart's lowest Mach along the
    parabola through its first three; at a tabulated point the table's value."""
    r_wb = chart("4.3.3.1-37_R_WB")
    assert r_wb(0.22, 1.69111e7, below=(QUADRATIC, QUADRATIC), above=(QUADRATIC, LINEAR)) == pytest.approx(
        1.07163, abs=2e-5)
    assert r_wb(0.6, 1.0e7) == pytest.approx(0.9965)


def test_the_drag_due_to_lift_on_a_body_scales_the_lift_by_k_w_b() -> None:
    """4.1.5.2 as CDRAG takes a surface on a body: C_D,L = (K C_Le)²/(π A_e e) S/S_e with e from the slope K C_Lα,e;
    with K = 1 the wing's own 1/(π A_e e) S/S_e, with the suction parameter's e of the closed form."""
    panel = Panel(2.0, 1.0, 4.0, 4.0, 0.0, 0.25)
    e = panel.exposed()
    own = lift_drag(panel, 2 * math.pi, 0.3, 3.0e6, 0.01, 1.0, 10.0)
    on_body = lift_drag(panel, 2 * math.pi, 0.3, 3.0e6, 0.01, 1.2, 10.0)
    assert own.suction is not None and own.efficiency is not None and on_body.efficiency is not None
    slope = m.lift_curve_slope(e.aspect, 0.3, 2 * math.pi, e.tan_sweep(0.5))
    assert own.efficiency == pytest.approx(wing_drag.span_efficiency(slope, e.aspect, own.suction))
    assert on_body.efficiency == pytest.approx(wing_drag.span_efficiency(1.2 * slope, e.aspect, own.suction))
    assert own.factor == pytest.approx(10.0 / (math.pi * e.aspect * own.efficiency * e.area))
    assert on_body.factor == pytest.approx(1.44 * own.factor * own.efficiency / on_body.efficiency)


@pytest.mark.parametrize(("family", "deck", "within"), [("canard", "canard-19", 0.12), ("canard", "canard-07", 0.05),
                                                          ("wing-body-tail", "wing-body-tail-17", 0.03)])
def test_the_tails_polar_against_datcom(family: str, deck: str, within: float) -> None:
    """The configuration's C_D with the horizontal surface's own polar (4.5.3.1 as WBTAIL adds it) against what DATCOM
    printed for generated decks kept with its print: the canard configuration whose main wing carries most of the
    lift (−62 % at α = 8° with its C_D0 alone), one whose main wing's camber (α0,H = −3.6°) puts its reading below
    the α schedule, on the table's line carried on (+30 % at α = −2° read as a parabola), and a wing-body-tail, at
    every printed α of −2…8°, within ``within`` of DATCOM's value and half its last printed digit (C_D is printed to
    three decimals: 0.013 is 0.0125…0.0135, ±4 % of itself)."""
    inp = acc.RUNS / family / f"{deck}.inp"
    (result,) = acc.compare_print(family, deck, acc.read_text(inp.with_suffix(".out")), inp.read_text())
    points = [p for p in result.points if p.name == "CD"]
    assert points and all(p.ours is not None and abs(p.ours - p.datcom) <= within * abs(p.datcom) + 0.0005
                          for p in points), [(p.alpha_deg, p.error) for p in points]


def test_a_double_deltas_rotary_polar_takes_its_lift_curves_zero() -> None:
    """The suction factor K of C_Yp and C_np from the wing's polar, on a double delta with an incidence (generated
    wing-body-tail-13, ALIW = 1°): its lift along α is zero at α = −ALIW, not at its section's zero lift, and K taken
    from that zero keeps C_Yp within 30 % and C_np within 0.01 per rad of what DATCOM printed at every α of −2…8° (with
    the section's zero lift, C_Yp was +430 % at α = −2°, where K divided nearly zero by nearly zero)."""
    inp = acc.RUNS / "wing-body-tail" / "wing-body-tail-13.inp"
    (result,) = acc.compare_print("wing-body-tail", "wing-body-tail-13", acc.read_text(inp.with_suffix(".out")),
                                  inp.read_text())
    for name in ("CY_p", "Cn_p"):
        points = [p for p in result.points if p.name == name]
        assert points and all(abs(p.error) <= 0.30 for p in points), (name, [(p.alpha_deg, p.error) for p in points])


def test_the_wing_body_regression_against_example_5s_dump() -> None:
    """4.3.3.2's wing-body drag due to lift by the regression Digital DATCOM takes for example 5's thin straight
    wing on its body: l_N = 4.66 and l_A = 3.775 body diameters as WBCD forms them, and C_D,L at α = ±2°, 4°, 8° as
    its DUMP BW prints them less BW at α = 0 (0.0015658, 0.0093825, 0.052990), symmetric about α = 0; outside the data's
    range (t/c 0.12) the build-up stands."""
    c = cases("ex5")[0]
    rd = NamelistReader(c.namelists, c.dim)
    wing, body = rd.panel("WGPLNF", "XW", "ZW"), rd.body()
    assert body is not None
    nose = wing_body_drag.nose_length(body, rd.number("BODY", "BLN", length=True))
    assert wing_body_drag.body_lengths(wing, body, nose) == pytest.approx((4.66, 3.775), abs=0.001)
    section = wing_body_drag.Section(0.06, 0.0025, 0.0, 0.0, 0.0)
    terms = wing_body_drag.regression_terms(wing, body, section, nose, 4.26e6 / FT, 0.0)
    assert terms is not None
    got = wing_body_drag.regression_drag(terms, np.radians([-2.0, 2.0, 4.0, 8.0]))
    assert got == pytest.approx([0.0015658, 0.0015658, 0.0093825, 0.052990], abs=2e-7)
    assert wing_body_drag.regression_terms(wing, body, section._replace(t_over_c=0.12), nose, 4.26e6 / FT, 0.0) is None
    e = estimate(c.namelists, c.dim, machs=(0.6,))
    table = printed("ex5", "BODY-WING DAMPING DERIVATIVES, EXAMPLE PROBLEM 5, CASE 1", "WING-BODY", 0.6, "CD")
    for j, a in enumerate(e.alphas_deg):
        assert e.values["CD"][0][j] == pytest.approx(table[a], rel=0.07), a


def test_the_skin_friction_is_held_at_the_roughness_cut_off() -> None:
    """4.1.5.1's cut-off Reynolds number (l/k)^1.0482 10^c(M) of the default roughness 0.16·10⁻³ in: the B-737 deck's
    RNNUB of 2.01·10⁷ per foot puts its wing's exposed MAC (11.4 ft) at 2.3·10⁸, above the cut-off 6.5·10⁷, where
    DATCOM's printed friction coefficient, 0.223·10⁻², is (within 1.5 %; 0.189·10⁻² at the full Reynolds number)."""
    cutoff = drag.roughness_cutoff(11.4 * FT, 1.6e-4 * 0.0254, 0.2)
    assert cutoff == pytest.approx(6.52e7, rel=0.01)
    assert drag.skin_friction(min(2.0121e7 * 11.4, cutoff), 0.2) == pytest.approx(0.223e-2, rel=0.015)
    assert drag.deck_roughness(NamelistReader({}, "FT")) == pytest.approx(1.6e-4 * 0.0254)
    assert drag.deck_roughness(NamelistReader({"OPTINS": {"ROUGFC": 0.05}}, "M")) == pytest.approx(0.05 * 0.01)


def test_an_a_modified_six_series_section_is_read_for_its_thickness() -> None:
    """The A-modified six-series sections of the generated wing-08 and wing-14 (NACA 65A006, 64A010): the
    thickness DATCOM prints for them ("MAXIMUM AIRFOIL THICKNESS = 0.06000 / 0.10000 FRACTION CHORD"), its maximum
    aft of 0.3 of the chord (4.1.5.1's L = 1.2)."""
    for name, designation in (("wing-08", "65A006"), ("wing-14", "64A010")):
        text = (Path(__file__).parent / "data" / "datcom-runs" / "wing" / f"{name}.out").read_text()
        printed = float(text.split("MAXIMUM AIRFOIL THICKNESS =")[1].split()[0])
        t_over_c, x_t = thickness(designation) or (0.0, 0.0)
        assert t_over_c == pytest.approx(printed, abs=1e-9) and x_t >= 0.3


B737_DUMP = acc.RUNS / "drag" / "b737_dump.out"  # the B-737 with BUILD and DUMP cards (drag/README.md)
B737_SCHEDULE = (-16, -8, -6, -4, -2, 0, 2, 4, 8, 9, 10, 12, 14, 16, 18, 19, 20, 21, 22, 24)


def test_a_modified_four_digit_sections_radius_sets_the_suction() -> None:
    """The B-737's wing (NACA 0012-25, its leading-edge radius 0.00176 by the section's radius index,
    ``section_shapes``): 4.1.5.2's suction parameter R and span efficiency e as CDRAG dumps them (D(29) = 0.936788,
    D(30) = 0.870160), where without the radius the lattice's induced drag stood in (C_D,L/C_L² 0.060 on S against
    DATCOM's 0.095)."""
    e = estimate_run(B737_DUMP.with_suffix(".inp"))
    d = dump_blocks(B737_DUMP, "D")[0]
    assert e.parts["R_suction_W"][0] == pytest.approx(d[29], rel=1e-5)
    assert e.parts["e_W"][0] == pytest.approx(d[30], rel=5e-3)
    assert e.parts["CDL/CLe2_W"][0] == pytest.approx(0.0947, abs=5e-4)


def test_the_b737s_build_up_against_its_dump() -> None:
    """The complete B-737's C_D at α of −8…8° within 3 % of the program's full-precision BWHV(1...) (its print, 0.013,
    has three decimals): the wing's polar with its section's suction and the cambered body's own drag due to lift,
    C_N sin(α − α0), which puts the polar's least drag at α ≈ 0 rather than at the wing's zero lift."""
    e = estimate_run(B737_DUMP.with_suffix(".inp"))
    total = dump_blocks(B737_DUMP, "BWHV")[0]
    for j, a in enumerate(e.alphas_deg):
        assert e.values["CD"][0][j] == pytest.approx(total[B737_SCHEDULE.index(int(a)) + 1], rel=0.03), a
    assert any("cambered body's drag due to lift" in n for n in e.notes)


def test_the_tails_polar_takes_its_incidence() -> None:
    """The generated wing-body-tail-28 (ALIH = −2°, a NACA 0010 tail) at Mach 0.37: the horizontal tail's part of the
    C_D, BWH(1...) − BW(1...) of the program's full-precision arrays, within 0.0007 at every α of −6…8° (the deck
    kept with BUILD and DUMP cards in datcom-runs/drag). WBTAIL reads the tail alone's table, nil at α = 2° there,
    at α − ε, so the tail's lift behind the downwash carries the incidence: 0.00007 at α = 4°, where its lift tilted
    by ε all but cancels its own drag; without the incidence it was 0.0014."""
    path = acc.RUNS / "drag" / "wbt28_dump.out"
    schedule = (-6, -4, -2, 0, 2, 4, 8, 12, 16)
    case = parse_deck(path.with_suffix(".inp").read_text()).cases[0]
    naca = {c.surface: c.designation for c in case.naca}
    bw, bwh = dump_blocks(path, "BW")[0], dump_blocks(path, "BWH")[0]

    def cd(drop: tuple[str, ...]) -> tuple[float, ...]:
        nl = {k: v for k, v in case.namelists.items() if k not in drop}
        e = estimate(nl, case.dim, machs=(0.37,), naca={s: d for s, d in naca.items() if f"{s}TPLNF" not in drop},
                     reynolds_per_m=acc._reynolds(case, (0.37, 0.57))[:1])
        assert e.alphas_deg == (-6.0, -4.0, -2.0, 0.0, 2.0, 4.0, 8.0)
        return e.values["CD"][0]

    with_tail, without = cd(("VTPLNF",)), cd(("VTPLNF", "HTPLNF"))
    for j, a in enumerate((-6, -4, -2, 0, 2, 4, 8)):
        k = schedule.index(a) + 1
        assert with_tail[j] - without[j] == pytest.approx(bwh[k] - bw[k], abs=7e-4), a


def test_a_canard_configurations_main_wing_drags_along_its_own_lift_curve() -> None:
    """The generated canard-06 (its main wing, DATCOM's horizontal tail, of exposed aspect ratio 4 and 42° sweep): the
    configuration's C_D within 1 % of the program's full-precision BWH(1...) at every α of −4…8° at Mach 0.45 and 0.6
    (the deck kept with DUMP IOM in datcom-runs/pitch). WBTAIL reads the main wing alone's polar, whose lift
    HT(21...) is 4.1.3.3's curve (0.2816 at α = 8°, 2.02 per rad): on the linear slope (1.80) the C_D was 11 % short
    there."""
    path = acc.RUNS / "pitch" / "canard06_dump.out"
    schedule = (-4, -2, 0, 2, 4, 6, 8, 10, 12)
    e = estimate_run(path.with_suffix(".inp"))
    for i, block in enumerate(dump_blocks(path, "BWH")):
        for j, a in enumerate(e.alphas_deg):
            assert e.values["CD"][i][j] == pytest.approx(block[schedule.index(int(a)) + 1], rel=0.01), (e.machs[i], a)


TWISTED = ("twist_wing", "twist_swept", "twist_forward")  # drag/README.md: twisted wings with DUMP D, WING


def _twisted(name: str) -> tuple[Panel, list[float], list[dict[int, float]], list[dict[int, float]]]:
    """The deck ``name``'s wing, its Mach numbers, and CDRAG's D and the WING arrays DATCOM dumped at each."""
    panel, namelists = deck_wing(acc.RUNS / "drag" / f"{name}.inp")
    raw = namelists["FLTCON"]["MACH"]
    machs = [float(x) for x in (raw if isinstance(raw, tuple) else (raw,))]  # type: ignore[union-attr]
    out = acc.RUNS / "drag" / f"{name}.out"
    d = [b for b in dump_blocks(out, "D") if abs(b.get(33, 0.0)) > 1e-20]
    return panel, machs, d, dump_blocks(out, "WING")


@pytest.mark.parametrize("name", TWISTED)
def test_the_twist_charts_are_read_as_cdrag_reads_them(name: str) -> None:
    """v of figure 4.1.5.2-42 and β w of -48 (CDRAG's D(33), D(32) at β A, D(31)) on three twisted wings: A = 5.9
    unswept (Mach 0.14, 0.48), A = 6 with Λ_c/4 = 40° (Mach 0.3, 0.55: the sweep argument between the curves) and
    A = 16 swept forward 12° (Mach 0.4: the sweep argument below 0° and β A = 14.7 beyond the charts, along the
    parabolas): within 1e-3 of the program's (GLOOK snaps an argument within 0.1 % of a tabulated value to it, as
    λ = 0.30016 of the swept wing to 0.3, 1e-3 of its v; the charts' lookups interpolate)."""
    panel, machs, d, _ = _twisted(name)
    assert len(d) == len(machs)
    for k, mach in enumerate(machs):
        beta = math.sqrt(1.0 - mach * mach)
        v, w = wing_drag.twist_factors(panel.exposed(), mach)
        assert beta * panel.exposed().aspect == pytest.approx(d[k][31], rel=1e-5)
        assert v == pytest.approx(d[k][33], rel=1e-3, abs=1e-8), mach
        assert beta * w == pytest.approx(d[k][32], rel=1e-3), mach


@pytest.mark.parametrize("name", TWISTED)
def test_a_twisted_wings_drag_due_to_lift_is_cdrags(name: str) -> None:
    """The estimate's 4.1.5.2 polar of a twisted wing alone, C_D,L = C_L²/(π A e) + C_L θ c_lα v + (θ c_lα)² w (its
    parts CDL/CLe2_W, CDL_twist_linear_W, CDL_twist_zero_W), on DATCOM's own lift WING(21...): CDRAG's D(36...) within
    5e-4 relative at every α and Mach (the estimate's e within 5e-4 of D(30)); without the twist terms it is 32-91 %
    off near zero lift."""
    _, machs, d, wing = _twisted(name)
    e = estimate_run(acc.RUNS / "drag" / f"{name}.inp")
    for k in range(len(machs)):
        f, linear, zero = (e.parts[p][k] for p in ("CDL/CLe2_W", "CDL_twist_linear_W", "CDL_twist_zero_W"))
        assert linear != 0.0 and zero > 0.0
        for j in range(len(e.alphas_deg)):
            cl = wing[k][21 + j]
            assert f * cl * cl + linear * cl + zero == pytest.approx(d[k][36 + j], rel=5e-4), (k, j)
        assert max(abs(f * wing[k][21 + j] ** 2 / d[k][36 + j] - 1.0) for j in range(len(e.alphas_deg))) > 0.3
    assert any("with its linear twist's terms" in n for n in e.notes)


@pytest.mark.parametrize(("path", "within"), [(acc.RUNS / "power" / "sen_on", 0.006),
                                              (acc.RUNS / "drag" / "cit_dump", 0.006)])
def test_a_twisted_wings_drag_due_to_lift_on_a_body_is_cdrags(path: Path, within: float) -> None:
    """On a body (the Seneca II, θ = −3°, v = 0.0024; the Citation II, θ = −3°, v = −0.00085): the lift in the
    linear term times K_W(B) as in the first (CDRAG lines 3463-3472, 3538-3545), the estimate's polar on DATCOM's own
    lift WING(21...) within 0.6 % of D(36...) at every α (the estimate's K_W(B) and e, 2e-4 from D(30))."""
    e = estimate_run(path.with_suffix(".inp"))
    d = next(b for b in dump_blocks(path.with_suffix(".out"), "D") if abs(b.get(33, 0.0)) > 1e-20)
    wing = dump_blocks(path.with_suffix(".out"), "WING")[0]
    f, linear, zero = (e.parts[p][0] for p in ("CDL/CLe2_W", "CDL_twist_linear_W", "CDL_twist_zero_W"))
    for j in range(20):
        cl = wing[21 + j]
        assert f * cl * cl + linear * cl + zero == pytest.approx(d[36 + j], rel=within), j


def test_the_citations_wing_body_drag_with_its_twist_against_its_dump() -> None:
    """The Citation II's wing-body (θ = −3°; Citation_simple's deck with BUILD, DUMP IOM, D): its C_D at α −8…8° within
    1.5 % of the program's full-precision BW(1...) (the print's 0.025 at 4° has three decimals): the twist terms add
    3.4e-4 at 4°, where the estimate's lift is 1 % above DATCOM's and its C_D0 1.3e-4."""
    path = acc.RUNS / "drag" / "cit_dump"
    case = parse_deck(path.with_suffix(".inp").read_text()).cases[0]
    namelists = {k: v for k, v in case.namelists.items() if k not in ("HTPLNF", "VTPLNF", "VFPLNF", "JETPWR")}
    e = estimate(namelists, case.dim, machs=(0.4,), naca={c.surface: c.designation for c in case.naca if c.surface == "W"},
                 reynolds_per_m=acc._reynolds(case, (0.4,)))
    bw = dump_blocks(path.with_suffix(".out"), "BW")[0]
    schedule = (-16, -8, -6, -4, -2, 0, 2, 4, 8, 9, 10, 12, 14, 16, 18, 19, 20, 21, 22, 24)
    for j, a in enumerate(e.alphas_deg):
        assert e.values["CD"][0][j] == pytest.approx(bw[schedule.index(int(a)) + 1], rel=0.015), a


def test_without_twist_the_drag_due_to_lift_is_the_untwisted_one() -> None:
    """θ = 0 gives today's polar exactly (no linear or constant term, the same factor); with θ the terms are the
    closed form K C_Le θ 2π v + (θ 2π)² w S_e/S on S_ref, on and off a body; ``twist_drag`` is nil at θ = 0."""
    panel = Panel(2.0, 1.0, 4.0, 4.0, 0.3, 0.25)
    for k in (1.0, 1.2):
        flat = lift_drag(panel, 2 * math.pi, 0.3, 3.0e6, 0.01, k, 10.0)
        assert lift_drag(panel, 2 * math.pi, 0.3, 3.0e6, 0.01, k, 10.0, 0.0) == flat
        assert flat.linear == 0.0 and flat.constant == 0.0
        cl = np.array([-0.2, 0.0, 0.5])
        assert np.array_equal(flat.at(cl), flat.factor * cl ** 2)
        twisted = lift_drag(panel, 2 * math.pi, 0.3, 3.0e6, 0.01, k, 10.0, math.radians(-3.0))
        v, w = wing_drag.twist_factors(panel.exposed(), 0.3)
        t = 2 * math.pi * math.radians(-3.0)
        assert twisted.factor == flat.factor
        assert twisted.at(cl) == pytest.approx(flat.at(cl) + k * t * v * cl + t * t * w * panel.exposed().area / 10.0)
        assert twisted.slope(cl, np.ones(3)) == pytest.approx(2 * flat.factor * cl + k * t * v)
    assert np.array_equal(wing_drag.twist_drag([0.1, 0.4], 0.0, 0.002, 0.001), np.zeros(2))


def test_the_untwisted_twist_wing_keeps_its_polar() -> None:
    """The twist_wing deck with TWISTA = 0: no twist parts, and the factor 1/(π A e) S/S_e as with its twist."""
    path = acc.RUNS / "drag" / "twist_wing.inp"
    case = parse_deck(path.read_text().replace("TWISTA=-1.823", "TWISTA=0.0")).cases[0]
    flat = estimate(case.namelists, case.dim, machs=(0.14, 0.48), naca={c.surface: c.designation for c in case.naca},
                    reynolds_per_m=acc._reynolds(case, (0.14, 0.48)))
    twisted = estimate_run(path)
    assert "CDL_twist_linear_W" not in flat.parts
    assert flat.parts["CDL/CLe2_W"] == twisted.parts["CDL/CLe2_W"]
