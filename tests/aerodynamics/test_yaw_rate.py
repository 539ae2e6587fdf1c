"""The wing's yaw damping C_nr (7.1.3.3, app/aerodynamics/rotary.py), and the x̄ C_np shares with it, against
Digital DATCOM's own intermediate quantities: its DUMP DYN and DUMP WING of four generated decks
(tests/aerodynamics/data/datcom-runs/rotary, README there), the charts' readings DYN(181) (the transfer value of
figure 7.1.3.3-6), DYN(182) C_nr/C_L², DYN(183) C_nr/C_D0 and DYN(46) (C_np/C_L)_M, and the wing's drag polar
WING(1…20), WING(21…40) at C_L and its C_D0 DYN(94), that SUBRYW takes."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from app.aerodynamics import estimate
from app.aerodynamics.drag import lifting_surface_factor
from app.aerodynamics.result import Estimate
from app.configurations.deck import parse_deck
from app.estimates.service import deck_reynolds

RUNS = Path(__file__).parent / "data" / "datcom-runs" / "rotary"


def first_dump(text: str, name: str) -> dict[int, float]:
    """The first DUMP block of array ``name`` in a print (the first Mach number's): its elements by index."""
    out: dict[int, float] = {}
    for i, v in re.findall(rf"\b{name}\(\s*(\d+)\)=\s*([-+0-9.E]+)", text):
        if int(i) in out:
            break
        out[int(i)] = float(v)
    return out


def _run(stem: str) -> tuple[dict[int, float], dict[int, float], Estimate]:
    """The deck's first Mach: DATCOM's DYN and WING arrays, and the estimate's answer there."""
    text = (RUNS / f"{stem}_dyn.out").read_text()
    case = parse_deck((RUNS / f"{stem}_dyn.inp").read_text()).cases[0]
    machs = case.namelists["FLTCON"]["MACH"]
    first = machs[0] if isinstance(machs, tuple) else machs
    assert isinstance(first, float)
    mach = (first,)
    e = estimate(case.namelists, case.dim, machs=mach, naca={c.surface: c.designation for c in case.naca},
                 reynolds_per_m=deck_reynolds(case, mach)[0])
    return first_dump(text, "DYN"), first_dump(text, "WING"), e


@pytest.mark.parametrize("stem", ["wing-09", "wing-body-05", "wing-body-06", "wing-body-18"])
def test_the_yaw_damping_charts_are_read_where_datcom_reads_them(stem: str) -> None:
    """7.1.3.3's charts at DATCOM's x̄ (the moment centre ahead of the aerodynamic centre at M = 0, CMALPO's) and
    sweep, with its extrapolation, within 0.5 % of the printed readings: a wing swept forward (wing-09, Λ_c/4 =
    −6°: the transfer chart's sweep continued quadratically below 0°), a straight-tapered wing of high aspect ratio
    on a body (wing-body-05: x̄ from the theoretical wing's quarter-MAC), a cranked wing on a body (wing-body-06:
    the inboard panel's sweep, 59.4° where the equivalent wing's is 42.4°) and an unswept one (wing-body-18)."""
    dyn, _, e = _run(stem)
    for part, index in (("Cnr_transfer_wing", 181), ("Cnr/CL2_wing", 182), ("Cnr/CD0_wing", 183)):
        assert e.parts[part][0] == pytest.approx(dyn[index], rel=0.005, abs=2e-5), part


@pytest.mark.parametrize("stem", ["wing-09", "wing-body-05", "wing-body-06", "wing-body-18", "wing-08", "wing-01"])
def test_the_roll_rate_terms_are_read_where_datcom_reads_them(stem: str) -> None:
    """SUBRYW's roll-rate readings within 0.3 % of the printed DUMP DYN: (C_lp)_Γ=0 (DYN 176) and (ΔC_lp/C_L²)_drag
    (DYN 69) at the quarter-chord sweep A(64), a cranked or double-delta wing's inboard panel's (wing-body-06's
    59.4°, the double-delta wing-08's 70.9°, where their equivalent wings' are 42.4° and 56.7°); (C_Yp/C_L)_M (DYN
    180) there, figure 7.1.2.1-9C held at its U = 4.53 above it as the program's flags hold it (wing-08's U is
    4.86: extrapolated, 8.6 % over); and (C_np/C_L)_M
    (DYN 46) at the same x̄ as 7.1.3.3's charts, its one XBOCB from DYN(21) (on wing-body-06 the quarter-MAC's x̄
    put the C_np up to 61 % off the print)."""
    dyn, _, e = _run(stem)
    for part, index in (("Clp_wing_zero_lift", 176), ("dClp_drag/CL2_wing", 69), ("CYp/CL_wing", 180),
                        ("Cnp/CL_wing", 46)):
        assert e.parts[part][0] == pytest.approx(dyn[index], rel=0.003), part


@pytest.mark.parametrize("stem", ["wing-body-05", "wing-body-18"])
def test_the_polar_takes_the_panels_lift_in_the_bodys_presence(stem: str) -> None:
    """On a body the wing's drag polar SUBRYW takes (CDRAG's 4.1.5.2) has the panels' C_L and lift slope times
    K_W(B): its drag due to lift (C_D − C_D0)/C_L², on S, within 1.5 % of DATCOM's WING arrays at every α of the
    schedule where C_L is not small."""
    dyn, wing, e = _run(stem)
    ours = e.parts["dCD/CL2_wing_polar"][0]
    checked = 0
    for j in range(20):
        cl, cd = wing.get(21 + j), wing.get(1 + j)
        if cl is None or cd is None or abs(cl) < 0.1 or abs(cl) > 1e20:
            continue
        assert ours == pytest.approx((cd - dyn[94]) / cl ** 2, rel=0.015), j
        checked += 1
    assert checked >= 3


@pytest.mark.parametrize("stem", ["wing-09", "wing-body-05", "wing-body-06", "wing-body-18"])
def test_the_polar_takes_the_wings_zero_lift_drag_as_cdrag_computes_it(stem: str) -> None:
    """The polar's C_D0 is 4.1.5.1's with the lifting-surface correlation factor R_LS of figure 4.1.5.1-28B (the
    cranked wing-body-06 panel by panel, its inboard panel on the dashed curves): within 6 % of DATCOM's DYN(94)
    on a NACA 23009 at Mach 0.52 (wing-09), within 1 % on the others; R_LS = 1 is 9-17 % short on the three
    straight-tapered wings."""
    dyn, _, e = _run(stem)
    assert e.parts["CD0_wing_polar"][0] == pytest.approx(dyn[94], rel=0.06 if stem == "wing-09" else 0.01)


def test_the_lifting_surface_correlation_factor_reads_figure_28b() -> None:
    """R_LS at the figure's points (unswept at Mach 0.25: 1.07; cos Λ = 0.5 at Mach 0.6: 0.88; the dashed curves'
    0.925 at cos Λ = 0.45 and Mach 0.25), the Mach number held below 0.25 and above 0.9."""
    assert lifting_surface_factor(0.25, 0.0) == pytest.approx(1.07)
    assert lifting_surface_factor(0.6, 3.0 ** 0.5) == pytest.approx(0.88)
    assert lifting_surface_factor(0.1, 0.0) == pytest.approx(1.07)
    assert lifting_surface_factor(0.95, 0.0) == pytest.approx(1.36)
    assert lifting_surface_factor(0.25, (1.0 / 0.45 ** 2 - 1.0) ** 0.5, dashed=True) == pytest.approx(0.925)


@pytest.mark.parametrize(("stem", "within"), [("wing-01", 0.0005), ("wing-body-06", 0.0025)])
def test_a_cranked_wings_roll_rate_derivatives_are_the_programs(stem: str, within: float) -> None:
    """A cranked wing's C_lp, C_Yp and C_np along LIFTCF's bending lift, from its chord plane's zero α (−ALIW: wing-01's
    C_Yp and C_np are nil at −2°, as printed), with the inboard panel's sweep, CDRAG's cranked polar in K and the
    program's x̄: within 0.0005/rad of the print at every α on wing-01 (alone; its break at 0.2° of the chord plane)
    and 0.0025/rad on wing-body-06 (on a body, dihedral 7.2°; its C_Yp is 0.02/rad at 4…8°)."""
    from tests.helpers.kept_runs import printed_dynamic

    _, _, e = _run(stem)
    text = (RUNS / f"{stem}_dyn.out").read_text()
    for name, column in (("Cl_p", -5), ("CY_p", -4), ("Cn_p", -3)):
        printed = printed_dynamic(text, column)
        for a, ours in zip(e.alphas_deg, e.values[name][0], strict=True):
            assert ours == pytest.approx(printed[a], abs=within), (name, a)
