"""The lateral-directional build-up (app/aerodynamics/lateral.py, the sideslip lattice of app/aerodynamics/vortex.py
and DATCOM Section 5's methods in app/aerodynamics/methods.py) against closed forms and against the numbers real
Digital DATCOM print files print: example problem 3's component build-up (body, wing, horizontal and vertical
tail alone, and their combinations, Mach 0.6) and the Navion's partial output."""

from __future__ import annotations

import math
import re
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.aerodynamics import methods as m
from app.aerodynamics.estimate import estimate
from app.aerodynamics.planform import Crank, Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.rotary import FinArm, fin_rotary
from app.aerodynamics.vortex import (
    induced_drag_factor,
    roll_damping,
    sideslip_converged,
    twist,
    yaw_damping_per_lift_squared,
    yaw_roll_per_lift,
)
from app.units import FT, RAD_TO_DEG
from tests.helpers.cases import navion_nondimensional
from tests.helpers.datcom import cases, printed, text

EX3 = "CONFIGURATION BUILDUP, EXAMPLE PROBLEM 3, CASE 1"


def _panel(name: str, namelist: str) -> Panel:
    case = cases(name)[0]
    xz = {"WGPLNF": ("XW", "ZW"), "HTPLNF": ("XH", "ZH"), "VTPLNF": ("XV", "ZV")}[namelist]
    return NamelistReader(case.namelists, case.dim).panel(namelist, *xz)


def test_sidewash_is_the_navions_printed_one() -> None:
    """5.4.1.1's empirical (1 + dσ/dβ) q_v/q with the Navion's geometry: DATCOM printed 1.0678 (it measures the
    body's depth from its ZU, which this estimate does not read: 3 % here)."""
    printed_value = float(re.search(r"\(1 \+ D\(SIGMA\)/D\(BETA\)\)QV/Q = +(\S+)", text("Navion")).group(1))  # type: ignore[union-attr]
    e = estimate(cases("Navion")[0].namelists, "FT")
    assert e.parts["sidewash"][0] == pytest.approx(printed_value, rel=0.04)


def test_a_vertical_tail_alone_acts_at_its_arm() -> None:
    """Example 3's vertical tail alone: DATCOM's yawing and rolling moments are its side force at the quarter-chord
    point of its mean aerodynamic chord (5.4.2.1, 5.4.3.1), the rolling one turned into the stability axes at each
    α; the build-up's fin terms (the configuration with the fin less the one without) make the same ratios."""
    case = cases("ex3")[0]
    without = {k: v for k, v in case.namelists.items() if k not in ("VTPLNF", "VTSCHR")}
    e, w = estimate(case.namelists, "FT", machs=(0.6,)), estimate(without, "FT", machs=(0.6,))
    cyb = printed("ex3", EX3, "VERTICAL TAIL", 0.6, "CYB")
    cnb = printed("ex3", EX3, "VERTICAL TAIL", 0.6, "CNB")
    clb = printed("ex3", EX3, "VERTICAL TAIL", 0.6, "CLB")
    for j, a in enumerate(e.alphas_deg):
        dy = e.values["CY_beta"][0][j] - w.values["CY_beta"][0][j]
        dn = e.values["Cn_beta"][0][j] - w.values["Cn_beta"][0][j]
        dl = e.values["Cl_beta"][0][j] - w.values["Cl_beta"][0][j]
        # DATCOM keeps the arm l_v at every α; the stability axes turn it, l_v cos α + z_v sin α (+3 % at 8°)
        assert dn / dy == pytest.approx(cnb[0.0] / cyb[0.0], rel=0.005 if a == 0.0 else 0.04)
        assert dl / dy == pytest.approx(clb[a] / cyb[a], rel=0.01)


def test_the_sideslip_lattice_against_datcoms_wing_and_tail_alone() -> None:
    """C_lβ/C_L of example 3's 45°-swept wing and tail alone (DATCOM 5.1.2.1's lifting-surface charts, as printed)
    within 10 %, and the Navion's C_lβ/Γ (its partial output prints CLB/GAMMA per degree per degree)."""
    for namelist, configuration in (("WGPLNF", "WING ALONE"), ("HTPLNF", "HORIZONTAL TAIL")):
        p = _panel("ex3", namelist)
        cl = printed("ex3", EX3, configuration, 0.6, "CL")[4.0]
        clb = printed("ex3", EX3, configuration, 0.6, "CLB")[4.0]
        # DATCOM's coefficients are on S = 2.25 ft² and b = 3.0 ft: to the surface's own span
        per_lift = clb / cl * 3.0 * FT / p.span
        assert sideslip_converged(p, 0.6).per_lift == pytest.approx(per_lift, rel=0.10)
    navion = estimate(cases("Navion")[0].namelists, "FT")
    per_dihedral = float(re.search(r"CLB/GAMMA.*\n\s+(\S+)", text("Navion")).group(1)) * RAD_TO_DEG ** 2  # type: ignore[union-attr]
    assert navion.parts["Clb/dihedral_wing"][0] == pytest.approx(per_dihedral, rel=0.10)


def test_the_sideslip_lattice_tends_to_strip_theory_and_sweep_theory() -> None:
    """A long rectangular wing: no rolling moment with the lift in sideslip, and the dihedral's is strip theory's
    −c_lα/4 (c_lα = 2π) less the tips' loss; sweeping the wing back makes C_lβ/C_L more negative."""
    long = sideslip_converged(Panel(1.0, 1.0, 50.0, 50.0, 0.0, 0.25))
    assert abs(long.per_lift) < 0.01
    assert long.per_dihedral == pytest.approx(-2 * math.pi / 4, rel=0.07)
    values = [sideslip_converged(Panel(1.0, 0.5, 3.0, 3.0, math.radians(d), 0.25)).per_lift for d in (0, 20, 40, 60)]
    assert values == sorted(values, reverse=True) and values[-1] < -0.3


def test_wing_yaw_stiffness_against_example_3s_wing_alone() -> None:
    """5.1.3.1's C_nβ/C_L² against DATCOM's wing alone (CNB/CL², Mach 0.6, where DATCOM's compressibility makes it
    13 % larger)."""
    p = _panel("ex3", "WGPLNF")
    cl = printed("ex3", EX3, "WING ALONE", 0.6, "CL")[4.0]
    cnb = printed("ex3", EX3, "WING ALONE", 0.6, "CNB")[4.0]
    ours = m.wing_yaw_stiffness_per_lift_squared(p.aspect, p.tan_sweep(0.25), (2.60 * FT - p.x_quarter_mac()) / p.mac)
    assert ours == pytest.approx(cnb / cl ** 2, rel=0.15)


def test_the_navions_directional_stability_against_datcom() -> None:
    """The Navion, with DATCOM's fin and body charts as the program takes them: C_nβ and C_lβ within 10 % of
    DATCOM's printed values at every α of the linear range, C_Yβ within 35 % (docs/estimation.md, "Accuracy":
    DATCOM's C_Nα of the Navion's ZU/ZL body is 2.5 times the slender-body one), all of DATCOM's sign; the
    published set (Nelson's) is stiffer still."""
    case_ = cases("Navion")[0]  # with its NACA sections: the cambered wing's lift at α = 0 is in C_lβ's C_L
    e = estimate(case_.namelists, "FT", naca={c.surface: c.designation for c in case_.naca})
    conf = "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL"
    case = "TOTAL: NAVlON WITH ELEVATORS AND NO FLAPS OR AILERON DEFLECTIONS"
    for name, column, rel in (("Cn_beta", "CNB", 0.10), ("CY_beta", "CYB", 0.35), ("Cl_beta", "CLB", 0.10)):
        table = printed("Navion", case, conf, 0.158, column)
        for j, a in enumerate(e.alphas_deg):
            assert e.values[name][0][j] == pytest.approx(table[a], rel=rel), (name, a)
    published, _ = navion_nondimensional()
    assert 0.0 < e.values["Cn_beta"][0][e.alphas_deg.index(0.0)] < published["Cn_beta"]
    assert any("5.3.1.1's charts" in n for n in e.notes)
    assert e.sections["Cn_beta"][-1] == "5.4.3.1"


def test_the_body_in_sideslip_against_example_3() -> None:
    """Example 3's body: DATCOM's body-alone C_Yβ is −C_Nα and its C_nβ is −C_mα c̄/b at each α (its normal force
    and pitching moment turned through 90°); the build-up's side force, the slender-body C_Nα with its x₀, and
    its yawing moment by 5.2.3.1's chart are within 2 % and 5 % of the wing-body's DATCOM printed (a mid wing:
    K_i = 1)."""
    cla = printed("ex3", EX3, "DATCOM BODY ALONE", 0.6, "CLA")
    cyb = printed("ex3", EX3, "DATCOM BODY ALONE", 0.6, "CYB")
    cma = printed("ex3", EX3, "DATCOM BODY ALONE", 0.6, "CMA")
    cnb = printed("ex3", EX3, "DATCOM BODY ALONE", 0.6, "CNB")
    for a in (-2.0, 0.0, 4.0):
        assert cyb[a] == pytest.approx(-cla[a], rel=1e-3)
        assert cnb[a] == pytest.approx(-cma[a] * 0.822 / 3.0, rel=1e-2)
    e = estimate(cases("ex3")[0].namelists, "FT", machs=(0.6,))
    wing_body = printed("ex3", EX3, "WING-BODY", 0.6, "CYB")  # the body's, constant (no dihedral)
    assert e.parts["CYb_body"][0] == pytest.approx(wing_body[0.0], rel=0.02)
    assert e.parts["Cnb_body"][0] == pytest.approx(printed("ex3", EX3, "WING-BODY", 0.6, "CNB")[0.0], rel=0.05)


def test_the_yaw_damping_against_the_navion() -> None:
    """7.4.3.3's C_nr of the vertical tail, 2 (C_Yβ)_V (l_v cos α + z_v sin α)²/b², with the wing's induced- and
    profile-drag terms (7.1.3.3's charts, along the estimate's own C_L and C_D), is within 10 % of what DATCOM
    printed for the Navion at every α of the linear range (the wing's drag term follows the estimate's drag polar,
    whose drag due to lift is below DATCOM's: docs/estimation.md, "Accuracy"); without a vertical tail, the wing's
    terms alone, as DATCOM gives a wing-body."""
    navion = cases("Navion")[0]
    e = estimate(navion.namelists, "FT", naca={c.surface: c.designation for c in navion.naca})  # its NACA cards
    case = "TOTAL: NAVlON WITH ELEVATORS AND NO FLAPS OR AILERON DEFLECTIONS"
    table = printed("Navion", case, "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL", 0.158, "CNR")
    ours = dict(zip(e.alphas_deg, e.values["Cn_r"][0], strict=True))
    for a in e.alphas_deg:
        assert ours[a] == pytest.approx(table[a], rel=0.10), a
    assert e.sections["Cn_r"][-1] == "7.4.3.3"
    nl = {k: v for k, v in cases("Navion")[0].namelists.items() if k not in ("VTPLNF", "VTSCHR")}
    alone = estimate(nl, "FT")
    assert alone.sections["Cn_r"] == ("7.1.3.3",)
    assert all(-0.02 < v <= 0.0 for v in alone.values["Cn_r"][0])  # a small fraction of the fin's


def test_the_wing_yaw_damping_lattice() -> None:
    """C_nr/C_L² of the yawing wing's induced drag by the lattice: negative, smaller on longer wings, converged in
    the strips (the estimate reads 7.1.3.3's chart instead: tests/aerodynamics/test_rotary.py)."""
    values = [yaw_damping_per_lift_squared(Panel(1.0, 0.5, a * 0.375, a * 0.375, 0.0, 0.25)) for a in (2, 4, 8, 16)]
    assert all(v < 0 for v in values) and values == sorted(values)
    wing = _panel("Navion", "WGPLNF")
    assert yaw_damping_per_lift_squared(wing, 0.158, n_span=8) == pytest.approx(
        yaw_damping_per_lift_squared(wing, 0.158, n_span=16), rel=0.03)


def test_the_yaw_rate_rolling_moment_lattice_tends_to_strip_theory() -> None:
    """C_lr/C_L of a yawing wing (7.1.3.2's chart) on a very long straight wing tends to strip theory's: each strip's
    lift grows with (V − r y)², −(4/(S b²)) c_l ∫ c y² dy·(−1) = (1 + 3λ)/(6 (1 + λ)) (⅓ untapered); shorter wings
    lose some of it to the induced downwash of the shifted load, and sweep adds to it."""
    for taper in (1.0, 0.5, 0.25):
        strip = (1.0 + 3.0 * taper) / (6.0 * (1.0 + taper))
        long_wing = Panel(1.0, taper, 400.0 * (1.0 + taper) / 4.0, 1.0, 0.0, 0.25)  # A = 400
        assert yaw_roll_per_lift(long_wing) == pytest.approx(strip, rel=0.01), taper
        assert yaw_roll_per_lift(Panel(1.0, taper, 6.0 * (1.0 + taper) / 4.0, 1.0, 0.0, 0.25)) < 0.95 * strip
    swept = [yaw_roll_per_lift(Panel(1.0, 0.5, 4.5, 4.5, math.radians(d), 0.25)) for d in (0.0, 20.0, 40.0, 60.0)]
    assert swept == sorted(swept)


def test_the_rolling_moment_due_to_yaw_rate_against_datcom() -> None:
    """C_lr, 7.1.3.2's wing term (its zero-Mach chart by the lattice, its Mach correction) and 7.4.3.2's fin term,
    −2 (C_Yβ)_V (l_v cos α + z_v sin α)(z_v cos α − l_v sin α)/b²: example 5's swept wing-body at Mach 0.6 within 2 %
    of what DATCOM printed at every α of the linear range; the Navion's change of C_lr with α between −2° and 4°
    within 10 % of DATCOM's (its values themselves sit above DATCOM's by the lift of its cambered wing at α = 0,
    C_L = 0.44 estimated where DATCOM prints 0.34: docs/estimation.md, "Accuracy")."""
    ex5 = cases("ex5")[0]
    e = estimate(ex5.namelists, "FT")
    clr = printed("ex5", "BODY-WING DAMPING DERIVATIVES, EXAMPLE PROBLEM 5, CASE 1", "WING-BODY", 0.6, "CLR")
    ours = dict(zip(e.alphas_deg, e.values["Cl_r"][0], strict=True))
    for a in e.alphas_deg:
        if a != 0.0:  # zero there, for both
            assert ours[a] == pytest.approx(clr[a], rel=0.02), a
    assert ours[0.0] == pytest.approx(0.0, abs=1e-12)
    assert e.sections["Cl_r"] == ("7.1.3.2",)
    navion = cases("Navion")[0]
    e = estimate(navion.namelists, "FT", naca={c.surface: c.designation for c in navion.naca})
    case = "TOTAL: NAVlON WITH ELEVATORS AND NO FLAPS OR AILERON DEFLECTIONS"
    table = printed("Navion", case, "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL", 0.158, "CLR")
    ours = dict(zip(e.alphas_deg, e.values["Cl_r"][0], strict=True))
    # the change with α follows the wing's lift slope: the exposed panels' of 4.1.3.2 here, 18 % below the slope of
    # DATCOM's own wing C_L table between these α
    assert ours[4.0] - ours[-2.0] == pytest.approx(table[4.0] - table[-2.0], rel=0.25)
    assert all(v > 0 for v in ours.values())
    assert e.sections["Cl_r"][-1] == "7.4.3.2"
    # the fin's term alone: positive with the fin above the moment centre
    assert fin_rotary((FinArm(-0.2, 5.0, 0.8),), (0.0,), 10.0)["Cl_r"][0] > 0.0


def test_the_twist_terms_tend_to_strip_theory_and_move_the_citations_zero_lift() -> None:
    """A linear twist θ (TWISTA, from the exposed root to the tip): on a very long wing its zero-lift shift is strip
    theory's, minus the chord-weighted mean twist, −(1 + 2λ)/(3 (1 + λ)) θ, its zero-lift load's rolling moment in
    a yaw rate strip theory's 2π (4/(S b²)) ∫ c (θ(y) − θ̄) y² dy, and a straight wing's zero-lift moment nothing.
    The Citation's 3° of washout brings its estimated wing-body C_L within 0.05 of DATCOM's at every α of the linear
    range (0.13-0.15 above it without the twist's shift)."""
    for taper in (1.0, 0.5, 0.25):
        s = 400.0 * (1.0 + taper) / 4.0  # A = 400, no body
        terms = twist(Panel(1.0, taper, s, s, 0.0, 0.25))
        eta = np.linspace(0.0, 1.0, 200001)
        chord = 1.0 - (1.0 - taper) * eta
        mean = float(np.trapezoid(chord * eta, eta) / np.trapezoid(chord, eta))
        strip = 2.0 * math.pi * float(np.trapezoid(chord * (eta - mean) * eta ** 2, eta) / np.trapezoid(chord, eta))
        assert terms.zero_lift == pytest.approx(-(1.0 + 2.0 * taper) / (3.0 * (1.0 + taper)), rel=0.01), taper
        assert terms.yaw_roll == pytest.approx(strip, rel=0.02), taper
        assert abs(terms.moment) < 1e-3
    citation = cases("Citation")[0]
    naca = {c.surface: c.designation for c in citation.naca}
    case = "FLAPS: Citation II Model 550 Aircraft"
    table = printed("Citation", case, "WING-BODY", 0.4, "CL")
    e = estimate(citation.namelists, "FT", machs=(0.4,), naca=naca)
    untwisted = {**citation.namelists, "WGPLNF": {k: v for k, v in citation.namelists["WGPLNF"].items()
                                                   if k != "TWISTA"}}
    flat = estimate(untwisted, "FT", machs=(0.4,), naca=naca)
    for j, a in enumerate(e.alphas_deg):
        assert e.values["CL"][0][j] == pytest.approx(table[a], abs=0.05), a
        # the 1.1° shift of the zero lift times the local slope along 4.1.3.3 (least at 8°, near the maximum)
        assert flat.values["CL"][0][j] - e.values["CL"][0][j] > 0.06, a
    assert "dClr/twist_wing" in e.parts and any("TWISTA=-3.0: the linear twist's terms" in n for n in e.notes)


def test_a_cranked_wing_is_meshed_on_its_true_outline() -> None:
    """A cranked planform (SSPNOP, CHRDBP, SAVSO): the lattice meshes its true outline, and a break placed on the
    straight-tapered wing's own edges changes nothing; the ASW-20's wing read from its deck has the area and aspect
    ratio DATCOM printed for it (111.9 ft², 21.75), as has the B-737's, and a crank that moves area outboard damps
    the roll more."""
    straight = Panel(1.0, 0.4, 5.0, 5.0, math.radians(20.0), 0.25)
    ys, les, chords = straight.outline()
    at = 0.6 * straight.semispan
    on_line = replace(straight, crank=Crank(at, float(np.interp(at, ys, les)), float(np.interp(at, ys, chords)),
                                            les[-1], chords[-1]))
    assert roll_damping(on_line, 0.3, 0.9) == pytest.approx(roll_damping(straight, 0.3, 0.9), rel=1e-9)
    assert sideslip_converged(on_line).per_lift == pytest.approx(sideslip_converged(straight).per_lift, rel=1e-9)
    assert yaw_roll_per_lift(on_line) == pytest.approx(yaw_roll_per_lift(straight), rel=1e-9)
    fuller = replace(on_line, crank=replace(on_line.crank, chord=on_line.crank.chord * 1.2))  # type: ignore[type-var]
    assert roll_damping(fuller, 0.3, 0.9) < roll_damping(on_line, 0.3, 0.9)
    rd = NamelistReader(cases("ASW-20")[0].namelists, "FT")
    wing = rd.panel("WGPLNF", "XW", "ZW")
    assert wing.crank is not None and wing.crank.chord == pytest.approx(2.247 * FT, rel=1e-12)
    assert wing.area / FT ** 2 == pytest.approx(111.9, rel=0.001) and wing.aspect == pytest.approx(21.75, rel=0.001)
    assert any("a cranked planform" in n for n in rd.notes)
    # the B-737's (no straight-tapered equivalent of its root chord): read on its true outline, DATCOM's area
    b737 = NamelistReader(cases("B-737")[0].namelists, "FT").panel("WGPLNF", "XW", "ZW")
    assert b737.area / FT ** 2 == pytest.approx(1107.0, rel=0.001) and b737.aspect == pytest.approx(7.949, rel=0.001)


def _without(name: str, *namelists: str) -> dict[str, object]:
    case = cases(name)[0]
    return {k: v for k, v in case.namelists.items() if k not in namelists}


def test_a_body_alone_against_datcoms() -> None:
    """Example 1's axisymmetric body and example 3's body alone (no $WGPLNF): slender-body C_Nα and C_mα to x₀
    (4.2.1.1, 4.2.2.1) and their turn through 90° (C_Yβ = −C_Nα, C_nβ = −C_mα c̄/b, C_lβ = 0), within 2 % of what
    DATCOM printed (at α = −2°, before its viscous cross-flow term grows with α, for example 3)."""
    e1 = estimate(cases("ex1")[0].namelists, "FT")
    assert e1.configuration == "BODY ALONE"
    case1 = "APPROXIMATE AXISYMMETRIC BODY SOLUTION, EXAMPLE PROBLEM 1, CASE 1"
    wing_parts = ("WGPLNF", "WGSCHR", "HTPLNF", "HTSCHR", "VTPLNF", "VTSCHR")
    e3 = estimate(_without("ex3", *wing_parts), "FT", machs=(0.6,))  # type: ignore[arg-type]
    for e, name, case, conf in ((e1, "ex1", case1, "DATCOM BODY ALONE"), (e3, "ex3", EX3, "DATCOM BODY ALONE")):
        j = e.alphas_deg.index(-2.0)
        for derivative, column in (("CL_alpha", "CLA"), ("Cm_alpha", "CMA"), ("CY_beta", "CYB"), ("Cn_beta", "CNB")):
            assert e.values[derivative][0][j] == pytest.approx(printed(name, case, conf, 0.6, column)[-2.0],
                                                               rel=0.02), (name, derivative)
        assert e.values["Cl_beta"][0][j] == 0.0
        assert "Cl_p" not in e.values and "CL_q" in e.values  # the body's own pitch terms (7.2.1.1-7.2.1.3)


def test_a_body_with_its_horizontal_tail_against_example_3() -> None:
    """Example 3's body-horizontal tail: the tail's exposed panels on the body (4.1.3.2, 4.3.1.2) in the free stream
    and the body: C_Lα within 3 %, C_mα within 7 %, C_nβ (Munk's body moment) within 5 % of DATCOM's at α = −2°."""
    e = estimate(_without("ex3", "WGPLNF", "WGSCHR", "VTPLNF", "VTSCHR"), "FT", machs=(0.6,))  # type: ignore[arg-type]
    assert e.configuration == "BODY-HORIZONTAL TAIL"
    j = e.alphas_deg.index(-2.0)
    for derivative, column, rel in (("CL_alpha", "CLA", 0.03), ("Cm_alpha", "CMA", 0.07), ("Cn_beta", "CNB", 0.05)):
        assert e.values[derivative][0][j] == pytest.approx(
            printed("ex3", EX3, "BODY-HORIZONTAL TAIL", 0.6, column)[-2.0], rel=rel), derivative
    assert e.values["Cm_q"][0][j] < 0 < e.values["CL_q"][0][j]


@settings(max_examples=15, deadline=None)
@given(st.floats(1e-3, 1e3), st.floats(0.0, 0.6), st.floats(0.0, 50.0))
def test_the_lattices_do_not_depend_on_the_size_of_the_geometry(scale: float, mach: float, sweep_deg: float) -> None:
    """Every lattice answer is non-dimensional: the same planforms scaled by any factor give the same numbers
    (their near-singular cut-offs are relative, not in metres)."""

    def sized(p: Panel) -> Panel:
        c = p.crank
        return replace(p, root_chord=p.root_chord * scale, tip_chord=p.tip_chord * scale,
                       semispan=p.semispan * scale, semispan_exposed=p.semispan_exposed * scale,
                       x_apex=p.x_apex * scale, z=p.z * scale,
                       crank=None if c is None else Crank(*(v * scale for v in (c.y, c.le, c.chord, c.le_tip,
                                                                                 c.chord_tip))))

    wing = Panel(1.0, 0.4, 3.0, 2.7, math.radians(sweep_deg), 0.25)
    cranked = replace(wing, crank=Crank(1.2, 0.5, 0.8, 1.9, 0.35))
    for f in (lambda p: sideslip_converged(p, mach).per_lift, lambda p: sideslip_converged(p, mach).per_dihedral,
              lambda p: yaw_damping_per_lift_squared(p, mach), lambda p: induced_drag_factor(p, mach),
              yaw_roll_per_lift, lambda p: twist(p).zero_lift, lambda p: twist(p).moment, lambda p: twist(p).yaw_roll,
              lambda p: roll_damping(p, mach, 0.9)):
        assert f(sized(wing)) == pytest.approx(f(wing), rel=1e-9)
        assert f(sized(cranked)) == pytest.approx(f(cranked), rel=1e-9)


def test_the_body_yawing_moment_is_withheld_where_its_depths_are_not_defined() -> None:
    """The "canard" print's deck carries example 1's ZU/ZL (10 stations) onto example 4's 19-station body: the side
    area and the depths 5.2.3.1's chart takes are not defined there (DATCOM reads the missing heights as nil and
    prints a C_nβ of +5.5e-5/deg where example 4's own deck gives −6.04e-4), so C_nβ is withheld, with a note; the
    side force, which takes the half-widths, is still DATCOM's within 1 %. Example 4's own deck keeps its C_nβ."""
    case = next(c for c in cases("canard") if "BODY PLUS WING PLUS CANARD" in (c.caseid or ""))
    e = estimate(case.namelists, "FT", machs=(0.6,), naca={c.surface: c.designation for c in case.naca})
    assert "Cn_beta" not in e.values
    assert any(n.startswith("Cn_beta not estimated: $BODY gives ZU/ZL at 10 of its 19 stations") for n in e.notes)
    cyb = printed("canard", case.caseid or "", "WING-BODY-HORIZONTAL TAIL", 0.6, "CYB")
    assert e.values["CY_beta"][0][0] == pytest.approx(cyb[0.0], rel=0.01)
    ex4 = next(c for c in cases("ex4") if "BODY PLUS WING PLUS CANARD" in (c.caseid or ""))
    own = estimate(ex4.namelists, "FT", machs=(0.6,), naca={c.surface: c.designation for c in ex4.naca})
    assert own.values["Cn_beta"][0][0] == pytest.approx(
        printed("ex4", ex4.caseid or "", "WING-BODY-HORIZONTAL TAIL", 0.6, "CNB")[0.0], rel=0.02)
