"""A body alone's lift and moment along α: slender-body theory with DATCOM 4.2.1.2's viscous cross-flow behind x₀
(app.aerodynamics.body_lift, app.aerodynamics.body_tail), and a cambered body's by 4.2.1.2's camber and planform
terms (app.aerodynamics.cambered_body), against what Digital DATCOM printed for the generated bodies kept in
tests/aerodynamics/data/datcom-runs/body (their README gives the provenance) and example 1's cambered body, and the
cross-flow's integrals against closed forms."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from app.aerodynamics import methods as m
from app.aerodynamics.body_lift import body_slender, crossflow, crossflow_drag, crossflow_eta, crossflow_integrals
from app.aerodynamics.buildup import reference
from app.aerodynamics.cambered_body import deck_camber
from app.aerodynamics.cambered_body import lift_drag as cambered_lift_drag
from app.aerodynamics.estimate import estimate
from app.aerodynamics.planform import Body
from app.aerodynamics.reader import NamelistReader
from app.configurations.deck import parse_deck
from app.formats import datcom
from app.formats.datcom_echo import deck_from_output
from app.units import RAD_TO_DEG
from tests.helpers import datcom_accuracy as acc
from tests.helpers.datcom import cases, printed
from tests.helpers.datcom_accuracy import RUNS
from tests.helpers.kept_runs import dump_blocks, estimate_run


def test_the_cross_flow_charts_at_their_tabulated_points() -> None:
    """Figure 4.2.1.2-35A's η (0.66 at l/d = 8, 0.76 at 20) and 35B's c_dc (1.2 up to a cross-flow Mach number of
    0.2, 1.5 at 0.6), as BODYRT's DATA statements give them; η continued beyond the chart along its parabola."""
    assert crossflow_eta(8.0) == pytest.approx(0.66)
    assert crossflow_eta(20.0) == pytest.approx(0.76)
    assert crossflow_eta(30.0) > 0.79
    assert crossflow_drag(0.6, math.radians(8.0)) == pytest.approx(1.2)
    assert crossflow_drag(0.6, math.pi / 2) == pytest.approx(1.5)


def test_the_cross_flow_integrals_of_a_boat_tail_behind_x0() -> None:
    """A nose cone, a cylinder and a conical boat tail to half the radius: dS/dx is the most negative at x₁ = 7, so
    x₀ = 0.378 l + 0.527 x₁ falls inside the boat tail, and the station at 7 moves to x₀ with its own radius, as
    Digital DATCOM takes it: ∫ r dx and ∫ r (x − x_m) dx are those of the frustum from (x₀, 0.75) to (8, 0.5)."""
    body = Body(x=(0.0, 2.0, 6.0, 7.0, 8.0), r=(0.0, 1.0, 1.0, 0.75, 0.5))
    x0 = 0.378 * 8.0 + 0.527 * 7.0
    area, moment = crossflow_integrals(body, 3.0)
    h = 8.0 - x0
    assert area == pytest.approx(0.5 * h * (0.75 + 0.5))
    assert moment == pytest.approx(h / 6.0 * (0.75 * (2 * x0 + 8.0) + 0.5 * (x0 + 2 * 8.0)) - 3.0 * area)
    dcn, dcm = crossflow(body, 0.3, np.radians([-4.0, 0.0, 4.0]), 2.0, 8.0, 3.0)
    eta = crossflow_eta(body.fineness)
    assert dcn[2] == pytest.approx(2.0 * eta * 1.2 * math.sin(math.radians(4.0)) ** 2 * area / 2.0)
    assert dcn[0] == pytest.approx(-dcn[2]) and dcn[1] == 0.0
    assert dcm[2] == pytest.approx(-dcn[2] * moment / (area * 8.0))


@pytest.mark.parametrize("name", ["body-01", "body-05", "body-11", "body-14", "body-18", "body-22"])
def test_a_body_alones_slopes_along_alpha_against_datcom(name: str) -> None:
    """C_Lα at every printed α of −2…8° and every Mach within 2 % (the slope grows by up to 35 % over that range on
    these bodies), C_mα within 2 % (its linear term 4.2.2.1's with the program's numerical ∫ x dS/dx: with the
    outline's exact one it was up to 3.3 % off here, 6.4 % on body-06), and C_Yβ = −C_Lα, C_nβ = −C_mα c̄/b, C_lβ
    and C_lr nil, as DATCOM prints them; the linear slopes alone missed C_Lα by up to 27 % (body-18 at 8°)."""
    e = estimate_run(RUNS / "body" / f"{name}.inp")
    checked = 0
    for block in datcom.parse((RUNS / "body" / f"{name}.out").read_text()).blocks:
        if block.table.kind != "static":
            continue
        per = RAD_TO_DEG if block.table.per == "deg" else 1.0
        i = next(k for k, m in enumerate(e.machs) if abs(m - block.condition.mach) < 5e-4)
        cols = block.table.columns
        for j, alpha in enumerate(block.table.alpha_deg):
            if not -2.0 <= alpha <= 8.0:
                continue
            k = e.alphas_deg.index(alpha)
            assert e.values["CL_alpha"][i][k] == pytest.approx(cols["CLA"][j] * per, rel=0.02), alpha
            assert e.values["Cm_alpha"][i][k] == pytest.approx(cols["CMA"][j] * per, rel=0.02), alpha
            assert e.values["CY_beta"][i][k] == pytest.approx(-e.values["CL_alpha"][i][k])
            assert e.values["Cn_beta"][i][k] == pytest.approx(-e.values["Cm_alpha"][i][k] * e.c_ref / e.b_ref)
            assert e.values["Cl_beta"][i][k] == 0.0
            checked += 1
    assert checked >= 6
    assert all(v == 0.0 for row in e.values["Cl_r"] for v in row)
    assert e.sections["CL_alpha"] == ("4.2.1.1", "4.2.1.2")


def test_example_1s_cambered_body_against_datcom() -> None:
    """Example 1's cambered body alone (ZU/ZL, METHOD 1): 4.2.1.2's camber and planform terms (BODOPT) give its C_L
    and C_m at every printed α of −6…20° within the print's rounding (zero lift at α0 = −1.5°, the vortex term from
    α_v = 15.9°), C_Lα and C_mα at −2° and 0° within 0.5 % and C_Yβ = −C_Lα there; the straight body of its
    cross-sections missed C_Lα by 22 %. DATCOM's slopes at α > 0 are not compared: the deck says NALPHA = 11 with ten
    angles, and the program's table slope reads its eleventh, unset (10⁻³⁰), as the schedule's last."""
    case = next(c for c in cases("ex1") if "CASE 2" in (c.caseid or ""))
    e = estimate(case.namelists, "FT", machs=(0.6,), alphas_deg=(-6.0, -4.0, -2.0, 0.0, 2.0, 4.0, 8.0, 12.0, 16.0,
                                                                   20.0))
    title = (case.caseid or "").strip()
    cl, cm = (printed("ex1", title, "DATCOM BODY ALONE", 0.6, k) for k in ("CL", "CM"))
    assert e.alphas_deg == (-6.0, -4.0, -2.0, 0.0, 2.0, 4.0, 8.0)  # the estimate's linear range
    for j, a in enumerate(e.alphas_deg):
        assert e.values["CL"][0][j] == pytest.approx(cl[a], abs=6e-4), a
        assert e.values["Cm"][0][j] == pytest.approx(cm[a], abs=6e-5), a
    cla, cma = (printed("ex1", title, "DATCOM BODY ALONE", 0.6, k) for k in ("CLA", "CMA"))
    for a in (-2.0, 0.0):
        j = e.alphas_deg.index(a)
        assert e.values["CL_alpha"][0][j] == pytest.approx(cla[a], rel=0.005), a
        assert e.values["Cm_alpha"][0][j] == pytest.approx(cma[a], rel=0.005), a
        assert e.values["CY_beta"][0][j] == pytest.approx(-e.values["CL_alpha"][0][j])
    assert e.sections["CL_alpha"] == ("4.2.1.2",)
    assert any("zero lift at α0 = -1.50°" in n for n in e.notes)
    assert not any("its camber is not used" in n for n in e.notes)


def test_a_cambered_bodys_drag_due_to_lift_against_its_dump() -> None:
    """The B-737's cambered body (ZU/ZL): its 4.2.1.2 normal force times sin(α − α0), which Digital DATCOM's
    wing-body adds to its drag, against BODOPT's BD(215...) at every α of the schedule (−16…24°; the deck kept with
    its print in datcom-runs/drag, README there)."""
    path = RUNS / "drag" / "b737_dump.out"
    case = parse_deck(path.with_suffix(".inp").read_text()).cases[0]
    rd = NamelistReader(case.namelists, case.dim)
    body, ref = rd.body(), reference(rd, rd.panel("WGPLNF", "XW", "ZW"))
    assert body is not None
    camber = deck_camber(rd, body, ref.x_cg, ref.s_ref, ref.c_ref)
    assert camber is not None
    schedule = (-16, -8, -6, -4, -2, 0, 2, 4, 8, 9, 10, 12, 14, 16, 18, 19, 20, 21, 22, 24)
    bd = dump_blocks(path, "BD")[0]
    got = cambered_lift_drag(camber, np.radians(schedule), ref.s_ref)
    assert got == pytest.approx([bd[214 + k] for k in range(1, 21)], rel=2e-3, abs=2e-7)


def test_the_program_moment_of_a_body_against_its_printed_linear_slopes() -> None:
    """4.2.2.1's C_mα of the body alone with Digital DATCOM's numerical ∫ x dS/dx (``body_slender`` with
    ``program_moment``) is within 1.5 % of the linear C_mα the program printed at the first α of every generated
    body (the printed first-α slope is its linear one); with the outline's exact integral, up to 6.4 % off."""
    worst = exact_worst = 0.0
    for name in [f"body-{k:02d}" for k in range(1, 25)]:
        case = parse_deck((RUNS / "body" / f"{name}.inp").read_text()).cases[0]
        rd = NamelistReader(case.namelists, case.dim)
        body = rd.body()
        assert body is not None
        ref = reference(rd, None)
        k2k1 = m.apparent_mass(body.fineness)
        block = next(b for b in datcom.parse((RUNS / "body" / f"{name}.out").read_text()).blocks
                     if b.table.kind == "static")
        printed_first = block.table.columns["CMA"][0] * (RAD_TO_DEG if block.table.per == "deg" else 1.0)
        ours = body_slender(body, k2k1, ref.s_ref, ref.c_ref, ref.x_cg, program_moment=True)[1]
        exact = body_slender(body, k2k1, ref.s_ref, ref.c_ref, ref.x_cg)[1]
        worst = max(worst, abs(ours / printed_first - 1.0))
        exact_worst = max(exact_worst, abs(exact / printed_first - 1.0))
    assert worst < 0.015 < 0.06 < exact_worst


NALPHA_RUNS = Path(__file__).parent / "data" / "datcom-runs" / "nalpha"


def test_an_unset_last_alpha_makes_the_programs_slopes_a_parabolas() -> None:
    """Example 1's cambered body with NALPHA 11 for its 10 angles (the manual's deck): the program's 11th α is unset
    (10⁻³⁰), and at every α > 0 its printed C_Lα (DUMP BODY(105...110)) is the slope of the parabola through the
    last three entries of its C_L table BODY(29...31), at 16°, 20° and that unset angle (TBFUNX's upper-end branch),
    to the last digit, not its table's slope there; with NALPHA 10 it prints its table's slopes, which the
    estimate's C_Lα, C_mα, C_Yβ and C_nβ match within 0.5 % at every α of −2…8°, and the estimate notes NALPHA."""
    text = (NALPHA_RUNS / "ex1_cambered_nalpha11.out").read_text()
    body: dict[int, float] = {}
    for k, v in re.findall(r"BODY\(\s*(\d+)\)=\s*(\S+)", text):
        body.setdefault(int(k), float(v))
    parabola = np.polyder(np.polyfit((16.0, 20.0, 1e-30), (body[29], body[30], body[31]), 2))
    for j, alpha in ((105, 2.0), (106, 4.0), (107, 8.0), (110, 20.0)):
        assert body[j] == pytest.approx(float(np.polyval(parabola, alpha)), rel=1e-4), alpha
    table_slope = (body[26] - body[24]) / 4.0  # its C_L table's central slope at 2°
    assert body[105] < 0.6 * table_slope
    case = parse_deck((NALPHA_RUNS / "ex1_cambered_nalpha11.inp").read_text()).cases[0]
    e = estimate(case.namelists, case.dim, naca={})
    assert any(n.startswith("$FLTCON NALPHA = 11 but ALSCHD gives 10 values") for n in e.notes), e.notes
    fixed = (NALPHA_RUNS / "ex1_cambered_nalpha10.out").read_text()
    result = acc.compare_print(acc.PUBLIC_FAMILY, "ex1 NALPHA 10", fixed,
                               (NALPHA_RUNS / "ex1_cambered_nalpha10.inp").read_text())[0]
    slopes = [p for p in result.points if p.name in ("CL_alpha", "Cm_alpha", "CY_beta", "Cn_beta")]
    assert len(slopes) == 4 * 5 and all(abs(p.error) <= 0.005 for p in slopes), slopes


def test_only_the_slopes_after_an_unset_alpha_are_left_out() -> None:
    """``acc.unset_alpha`` leaves out of the comparison the printed slopes at α > 0 of a case whose NALPHA exceeds
    its angles, and only those: of the public prints, example 1's (NALPHA 11 for 10 angles) at 2°, 4°, 8°; the
    NALPHA-10 run of its cambered body keeps them all, as a case whose NALPHA is smaller than its angles (the
    canard's 5 of 11) does."""
    short = parse_deck((NALPHA_RUNS / "ex1_cambered_nalpha11.inp").read_text()).cases[0]
    fixed = parse_deck((NALPHA_RUNS / "ex1_cambered_nalpha10.inp").read_text()).cases[0]
    assert acc.unset_alpha(short, "DATCOM BODY ALONE", "CL_alpha", 2.0)
    assert acc.unset_alpha(short, "DATCOM BODY ALONE", "CY_beta", 8.0)
    assert not acc.unset_alpha(short, "DATCOM BODY ALONE", "CL_alpha", 0.0)
    assert not acc.unset_alpha(short, "DATCOM BODY ALONE", "CL", 2.0)
    assert not acc.unset_alpha(short, "WING-BODY", "CY_beta", 2.0)
    assert not acc.unset_alpha(fixed, "DATCOM BODY ALONE", "CL_alpha", 2.0)
    left_out = set()
    for path in sorted(acc.PUBLIC.glob("*.out")):
        for case in parse_deck(deck_from_output(path.read_text()) or "").cases:
            if acc.unset_alpha(case, "WING", "CL_alpha", 2.0):
                left_out.add(path.stem)
    assert left_out == {"ex1"}
