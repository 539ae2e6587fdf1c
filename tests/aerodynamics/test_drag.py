"""The drag polar and the zero-lift angle (app/aerodynamics/drag.py, app/aerodynamics/sections.py and the induced drag
of app/aerodynamics/vortex.py) against closed forms and the component drags real Digital DATCOM print files print
(their BASIC BODY and BASIC PLANFORM PROPERTIES tables)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from app.aerodynamics import drag
from app.aerodynamics.estimate import estimate
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.sections import series_of, thickness, zero_lift_angle, zero_lift_moment
from app.aerodynamics.vortex import induced_drag_factor
from app.units import FT
from tests.helpers.datcom import body_drag, cases, planform_drag, printed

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
    """C_D of the Navion (a cambered wing: its zero lift by thin-airfoil theory) within 10 % of what DATCOM
    printed at α up to 4°, and of example 3 at α up to 2°; above, DATCOM's drag due to lift grows faster than the
    potential flow's (the leading-edge suction a thin swept wing loses), and this estimate is short of it."""
    for name, case, mach, top in (("Navion", "TOTAL: NAVlON WITH ELEVATORS AND NO FLAPS OR AILERON DEFLECTIONS",
                                   0.158, 4.0),
                                  ("ex3", "CONFIGURATION BUILDUP, EXAMPLE PROBLEM 3, CASE 1", 0.6, 2.0)):
        c = cases(name)[0]
        e = estimate(c.namelists, "FT", machs=(mach,), naca={x.surface: x.designation for x in c.naca})
        table = printed(name, case, "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL", mach, "CD")
        for j, a in enumerate(e.alphas_deg):
            if a <= top:
                assert e.values["CD"][0][j] == pytest.approx(table[a], rel=0.10), (name, a)
        assert e.values["CD"][0][-1] < table[e.alphas_deg[-1]]
        assert e.sections["CD"] == ("4.1.5.1", "4.1.5.2", "4.2.3.1")
    nl = {k: v for k, v in cases("Navion")[0].namelists.items()}
    nl["FLTCON"] = {k: v for k, v in nl["FLTCON"].items() if k != "RNNUB"}
    without = estimate(nl, "FT")
    assert "CD" not in without.values and any("RNNUB" in n for n in without.notes)


def test_a_mach_number_the_deck_does_not_give_scales_its_reynolds_number_and_says_so() -> None:
    c = cases("Navion")[0]
    e = estimate(c.namelists, "FT", machs=(0.3,), naca={x.surface: x.designation for x in c.naca})
    assert "CD" in e.values
    assert any("RNNUB scaled from Mach 0.158" in n for n in e.notes)


def test_an_a_modified_six_series_section_is_read_for_its_thickness() -> None:
    """The A-modified six-series sections of the generated wing-08 and wing-14 (NACA 65A006, 64A010): the
    thickness DATCOM prints for them ("MAXIMUM AIRFOIL THICKNESS = 0.06000 / 0.10000 FRACTION CHORD"), its maximum
    aft of 0.3 of the chord (4.1.5.1's L = 1.2)."""
    for name, designation in (("wing-08", "65A006"), ("wing-14", "64A010")):
        text = (Path(__file__).parent / "data" / "datcom-runs" / "wing" / f"{name}.out").read_text()
        printed = float(text.split("MAXIMUM AIRFOIL THICKNESS =")[1].split()[0])
        t_over_c, x_t = thickness(designation) or (0.0, 0.0)
        assert t_over_c == pytest.approx(printed, abs=1e-9) and x_t >= 0.3
