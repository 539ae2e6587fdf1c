"""Cranked and double-delta planforms (app/aerodynamics/planform.py, reader.py): the geometry Digital DATCOM's planform
routine computes for them (WTGEOM) and the lift-curve slope of 4.1.3.2 on it, against what the program printed: its
DUMP A of the user's manual example 2 (tests/aerodynamics/data/datcom-runs/planform/ex2-dump.out, README there),
the BASIC PLANFORM PROPERTIES of the ASW-20's and B-737's PART output, and example 2's CLA."""

from __future__ import annotations

import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from app.aerodynamics.estimate import estimate
from app.aerodynamics.planform import Crank, Panel
from app.aerodynamics.reader import NamelistReader, Refused
from app.configurations.deck import parse_deck
from app.units import FT
from tests.helpers.datcom import cases, printed, text
from tests.helpers.decks import ex3

RUNS = Path(__file__).parent / "data" / "datcom-runs" / "planform"
_A = re.compile(r"A\(\s*(\d+)\)=\s*(-?[\d.]+E[+-]\d+)")


def _dumps(name: str) -> list[dict[int, float]]:
    """Each DUMP A block of a print file: index → value."""
    blocks: list[dict[int, float]] = []
    current: dict[int, float] = {}
    for line in (RUNS / name).read_text().splitlines():
        found = _A.findall(line)
        if found:
            current.update({int(i): float(v) for i, v in found})
        elif current:
            blocks.append(current)
            current = {}
    return blocks


def _ex2(case: int) -> Panel:
    c = cases("ex2")[case]
    return NamelistReader(c.namelists, c.dim).panel("WGPLNF", "XW", "ZW")


def test_cranked_wing_geometry_is_datcoms() -> None:
    """Example 2's cranked wing (TYPE=3: inboard 75.1°, outboard 55° leading edges): its area A(3), aspect ratio A(7),
    taper A(118), MAC A(16) and its station A(31), the equivalent sweeps (cos Λ of the panels area-weighted: tan Λ
    of the leading edge A(38), quarter chord A(44), half chord A(50)) and the quarter-MAC's x from the apex A(161)
    as the program's DUMP A prints them."""
    a = next(d for d in _dumps("ex2-dump.out") if d[1] == pytest.approx(3.0))
    wing = _ex2(1)
    assert wing.planform_type == 3 and wing.crank is not None
    for value, index in ((wing.area / FT ** 2, 3), (wing.aspect, 7), (wing.taper, 118), (wing.mac / FT, 16),
                         (wing.y_mac / FT, 31), (wing.tan_sweep(0.0), 38), (wing.tan_sweep(0.25), 44),
                         (wing.tan_sweep(0.5), 50), ((wing.x_quarter_mac() - wing.x_apex) / FT, 161)):
        assert value == pytest.approx(a[index], rel=2e-5), index
    inboard, outboard = wing.panel_tan_sweeps(0.5)
    assert inboard == pytest.approx(a[74], rel=2e-5) and outboard == pytest.approx(a[98], rel=2e-5)


@pytest.mark.parametrize(("name", "theoretical", "exposed"), [
    # area [ft²], taper, aspect ratio, quarter-chord sweep [deg], MAC [ft], X(MAC) [ft], Y(MAC) [ft], as printed
    ("ASW-20", (111.9, 0.431, 21.75, 0.0, 2.36, 7.96, 10.9), (106.2, 0.437, 21.11, 0.0, 2.33, None, 11.5)),
    ("B-737", (1107.0, 0.202, 7.949, 27.06, 14.1, 43.6, 17.7), (812.8, 0.255, 7.874, 27.06, 11.4, None, 22.9)),
])
def test_broken_wings_have_the_planform_datcom_printed(name: str, theoretical: tuple[float | None, ...],
                                                        exposed: tuple[float | None, ...]) -> None:
    """TYPE=1 wings with a break (the ASW-20's, whose chord line is straight; the B-737's, whose root chord has no
    straight-tapered equivalent): theoretical and exposed planforms as their PART output's BASIC PLANFORM
    PROPERTIES print them, to the printed digits. (The exposed X(MAC) is left out: the program prints 45.5 ft for the
    B-737's, the exposed panels' quarter-MAC is at 46.4 ft.)"""
    assert "BASIC PLANFORM PROPERTIES" in text(name)
    wing = NamelistReader(cases(name)[0].namelists, "FT").panel("WGPLNF", "XW", "ZW")
    for panel, expected, y_from in ((wing, theoretical, 0.0), (wing.exposed(), exposed, wing.body_semiwidth)):
        got = (panel.area / FT ** 2, panel.taper, panel.aspect, math.degrees(math.atan(panel.tan_sweep(0.25))),
               panel.mac / FT, panel.x_quarter_mac() / FT, (panel.y_mac + y_from) / FT)
        for g, e, what in zip(got, expected, ("area", "taper", "A", "sweep", "mac", "x", "y"), strict=True):
            if e is not None:
                assert g == pytest.approx(e, rel=0.006, abs=0.006), (what, g, e)


def test_cranked_lift_curve_slope_is_datcoms() -> None:
    """4.1.3.2 on example 2's exposed cranked wing at Mach 0.6: the Helmbold slope of the equivalent planform (its
    aspect ratio and half-chord sweep) times figure 4.1.3.2-52's ratio at βA (1.219 at βA = 1.31), its CLA as printed
    over −6°…2°. (The double delta, TYPE=2: tests/aerodynamics/test_planform_double_delta.py.)"""
    c = cases("ex2")[1]
    e = estimate(c.namelists, c.dim, machs=(0.6,))
    table = printed("ex2", c.caseid or "", "WING ALONE", 0.6, "CLA")
    for alpha in (-6.0, -4.0, -2.0, 0.0, 2.0):
        j = e.alphas_deg.index(alpha)
        assert e.values["CL_alpha"][0][j] == pytest.approx(table[alpha], rel=0.003), alpha


def test_a_crank_on_the_straight_wings_own_edges_changes_nothing() -> None:
    """The closed-form limit: a break placed on a straight-tapered wing's own leading and trailing edges leaves its
    area, aspect ratio, MAC and its station, every chord line's sweep, the quarter-MAC and the exposed panel (cut
    inboard or outboard of the break) as they are."""
    straight = Panel(2.0, 0.6, 5.0, 4.2, math.radians(35.0), 0.0, x_apex=1.0)
    for at in (0.3 * straight.semispan, 0.6 * straight.semispan):
        ys, les, chords = straight.outline()
        cranked = replace(straight, crank=Crank(at, float(np.interp(at, ys, les)), float(np.interp(at, ys, chords)),
                                                les[-1], chords[-1]))
        for a, b in ((straight, cranked), (straight.exposed(), cranked.exposed())):
            for f in (lambda p: p.area, lambda p: p.aspect, lambda p: p.mac, lambda p: p.y_mac,
                      lambda p: p.x_quarter_mac(), lambda p: p.taper, lambda p: p.x_apex, lambda p: p.root_chord,
                      *(lambda p, n=n: p.tan_sweep(n) for n in (0.0, 0.25, 0.5, 1.0))):
                assert f(b) == pytest.approx(f(a), rel=1e-9, abs=1e-12)


def test_b737_is_estimated_with_datcoms_roll_damping() -> None:
    """The B-737 (a break whose root chord has no straight-tapered equivalent) is estimated, not refused: every value
    finite, and its C_lp (the lattice on the true outline) within 10 % of what DATCOM printed."""
    c = cases("B-737")[0]
    e = estimate(c.namelists, c.dim, machs=(0.2,))
    assert all(math.isfinite(x) for t in e.values.values() for row in t for x in row)
    clp = printed("B-737", c.caseid or "", "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL", 0.2, "CLP")
    for j, alpha in enumerate(e.alphas_deg):
        if alpha in clp:
            assert e.values["Cl_p"][0][j] == pytest.approx(clp[alpha], rel=0.10), alpha


@pytest.mark.parametrize(("change", "variable"), [
    (("TYPE=1.0$\n $WGSCHR", "TYPE=4.0$\n $WGSCHR"), "TYPE"),  # curved planforms: not implemented
    (("TYPE=1.0$\n $WGSCHR", "TYPE=3.0$\n $WGSCHR"), "SSPNOP"),  # a cranked wing needs its outboard panel
    (("SSPN=1.5,", "SSPN=1.5, SSPNOP=1.4, CHRDBP=0.5,"), "SSPNOP"),  # a break inside the body
])
def test_planforms_outside_the_methods_are_refused(change: tuple[str, str], variable: str) -> None:
    c = parse_deck(ex3(change)).cases[0]
    with pytest.raises(Refused) as err:
        estimate(c.namelists, c.dim)
    assert (err.value.namelist, err.value.variable) == ("WGPLNF", variable)

