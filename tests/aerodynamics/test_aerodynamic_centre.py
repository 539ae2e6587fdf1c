"""Where a surface's lift acts (app/aerodynamics/aerodynamic_centre.py, wing_moment.py, sections.section_centre)
against what Digital DATCOM printed in its dumps (tests/aerodynamics/data/datcom-runs/pitch/README.md): the section's
x_ac and c_m0 (routine SLOPE), the exposed panels' x_ac/c_r of 4.1.4.2 (CMALPH's C(6)), the carry-over's x'_ac/c_re
of 4.3.2.2 (WBCM's WB(14)), 4.1.4.3's indices and centre of pressure (C(22), C(37), C(40), the print's C_m) and
4.1.3.4's low-aspect-ratio α_CLmax (B(43))."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from app.aerodynamics import aerodynamic_centre as ac
from app.aerodynamics import wing_moment as wm
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.sections import section_centre
from app.configurations.deck import parse_deck

DATA = Path(__file__).parent / "data" / "datcom-runs" / "pitch"


def _dump(name: str) -> tuple[str, Panel]:
    """The dump's print and the wing of its deck."""
    case = parse_deck((DATA / f"{name}.inp").read_text()).cases[0]
    return (DATA / f"{name}.out").read_text(), NamelistReader(case.namelists, case.dim).panel("WGPLNF", "XW", "ZW")


def _value(text: str, label: str) -> float:
    """The first value the print gives ``label`` (e.g. ``C(  6)``, ``WB( 14)``, ``XAC``)."""
    match = re.search(re.escape(label) + r"\s*=\s*([-+0-9.E]+)", text)
    assert match is not None, label
    return float(match.group(1))


def test_the_section_centre_and_zero_lift_moment_are_datcoms() -> None:
    """NACA 24012 at Mach 0.31 (wing-02): XAC = 0.25828 and, at Mach 0, c_m0 = −0.01596 as printed; the Reynolds
    number 10⁶ as the section routine takes it without one."""
    text, _ = _dump("wing02_dump")
    at_mach = section_centre("24012", 0.31, 1.0e6)
    at_zero = section_centre("24012", 0.0, 1.0e6)
    assert at_mach is not None and at_zero is not None
    assert at_mach[0] == pytest.approx(_value(text, "XAC"), abs=2e-4)
    assert at_zero[1] == pytest.approx(_value(text, "ZERO LIFT PITCHING MOMENT COEFFICIENT"), abs=1e-4)
    assert section_centre("X-1", 0.3, 1.0e6) is None  # a designation the section reader does not know


def test_a_high_aspect_ratio_wing_takes_its_quarter_mac_moved_by_the_section() -> None:
    """wing-02 (A = 8.3, straight-tapered): x_ac/c_r = C(6) = (quarter-MAC + (XAC − ¼) c̄)/c_r."""
    text, wing = _dump("wing02_dump")
    e = wing.exposed()
    assert ac.high_aspect(e)
    x = ac.panels_centre(wing, 0.31, 6.0, _value(text, "XAC"))
    assert (x - e.x_apex) / e.root_chord == pytest.approx(_value(text, "C(  6)"), abs=2e-5)
    assert ac.panels_centre(wing, 0.31, 6.0) == pytest.approx(e.x_quarter_mac())


def test_a_cranked_wing_and_its_carry_over_are_placed_by_the_charts() -> None:
    """wing-body-07 (cranked, 52°/35° leading edges): figure 4.1.4.2-26 per panel, weighted by their lift, gives
    C(6) (the panels' C(18), C(19) to 10⁻⁵); figures 4.3.2.2-35/-36B give WB(14) at βA ≥ 4."""
    text, wing = _dump("wingbody07_dump")
    e = wing.exposed()
    x = ac.panels_centre(wing, 0.3, math.radians(1.0) ** -1 * _value(text, "A(131)"))
    assert (x - e.x_apex) / e.root_chord == pytest.approx(_value(text, "C(  6)"), abs=2e-5)
    assert (ac.carryover_centre(wing, 0.3) - e.x_apex) / e.root_chord == pytest.approx(_value(text, "WB( 14)"),
                                                                                        abs=2e-6)


def test_the_carry_over_centre_follows_the_ellipse_below_beta_a_four() -> None:
    """Between βA = 0 (figure 4.3.2.2-36B) and βA = 4 the program's quarter ellipse: monotonic in βA, at 4 the
    large-βA value, continuous there."""
    _, wing = _dump("wingbody07_dump")
    values = [ac.carryover_centre(wing, mach) for mach in (0.0, 0.3, 0.5, 0.6)]
    assert values[0] == pytest.approx(values[1])  # βA ≥ 4 for both: the same formula, no Mach in it
    thin = Panel(root_chord=4.0, tip_chord=2.0, semispan=3.0, semispan_exposed=2.5, sweep=math.radians(30.0),
                 sweep_chord=0.0)
    e = thin.exposed()
    assert e.aspect < 4.0  # the ellipse: βA below 4 at every Mach
    xs = [(ac.carryover_centre(thin, mach) - e.x_apex) / e.root_chord for mach in (0.0, 0.3, 0.6)]
    assert xs[0] > xs[1] > xs[2] or xs[0] < xs[1] < xs[2]


def test_the_low_aspect_ratio_centre_of_pressure_is_datcoms() -> None:
    """wing-01 (A = 4.2 ≤ 6/((C₁ + 1) cos Λ_LE)): 4.1.4.3's centroid C(22), stability index C(40) and aspect-ratio
    index C(37) as dumped; with DATCOM's x_ac (C(6)) and α_CLmax (tan: C(29)) the centre of pressure at the wing's
    10° (α = 8°, ALIW = 2°) is the printed C_m's, x_cp/c_r = x_cg/c_r − (C_m − C_m0)/(C_N c_r/c̄)."""
    text, wing = _dump("wing01_dump")
    e = wing.exposed()
    assert wm.nonlinear_range(e)
    middle = (e.x_quarter_mac() - e.x_apex + 0.25 * e.mac) / e.root_chord
    pc = wm.pressure_centre(e, _value(text, "C(  6)"), _value(text, "DELTA-Y"), math.atan(_value(text, "C( 29)")),
                            False, middle)
    assert pc.centroid == pytest.approx(_value(text, "C( 22)"), abs=1e-5)
    assert pc.stability == pytest.approx(_value(text, "C( 40)"), abs=1e-5)
    assert pc.aspect_index == pytest.approx(_value(text, "C( 37)"), abs=1e-5)
    assert pc.reference == pytest.approx(_value(text, "C( 30)"), abs=1e-4)
    rows = re.findall(r"^\s+8\.0\s+([-.0-9]+)\s+([-.0-9]+)\s+([-.0-9]+)", text, re.M)  # α = 8°: CD, CL, CM
    cl, cm = float(rows[0][1]), float(rows[0][2])
    normal = cl / math.cos(math.radians(10.0))
    x_cp = _value(text, "A(170)") - (cm - _value(text, "C(  5)")) / (normal * _value(text, "C( 48)"))
    assert float(pc.at(np.radians([10.0]))[0]) == pytest.approx(x_cp, abs=2e-3)  # the print's 3-4 digits


def test_a_low_aspect_ratio_wing_stalls_at_datcoms_angle() -> None:
    """wing-body-02's exposed wing (A = 3.88, below ARCL/((C₁ + 1) cos Λ_LE) = 4.96): α_CLmax = B(43) = 27.69°
    by figures 4.1.3.4-25A/B."""
    text, wing = _dump("wingbody02_dump")
    assert math.degrees(wm.low_aspect_alpha_max(wing.exposed(), 0.16)) == pytest.approx(_value(text, "B( 43)"),
                                                                                        abs=1e-3)
