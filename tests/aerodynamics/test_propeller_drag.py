"""The drag's change with propeller power (app/aerodynamics/propeller_drag.py, 4.6.4) against Digital DATCOM's POWER
array (DUMP POWR: C_D 1…20) of the kept Seneca II runs in tests/aerodynamics/data/datcom-runs/power (README there),
on the program's own inputs: the wing's C_L WING(21…) and slope WING(101), and its D array (DUMP D): the flat-plate
skin friction D(10)-D(12) and the drag due to lift D(36…), as CDRAG computes them (K_W(B) and the twist terms), and
the estimate's own on the untwisted and the twisted Seneca II."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from app.aerodynamics.charts import chart
from app.aerodynamics.estimate_layout import layout
from app.aerodynamics.power import slopes
from app.aerodynamics.propeller import Wing, propeller_increment, read_propeller
from app.aerodynamics.propeller_drag import DragInputs, drag_change
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.section_reader import section_moment
from app.configurations.deck import parse_deck
from tests.helpers.kept_runs import dump_blocks, estimate_run

RUNS = Path(__file__).parent / "data" / "datcom-runs" / "power"
DEG = math.pi / 180.0


def _on_datcoms_inputs(name: str, k: int):  # type: ignore[no-untyped-def]
    """The propellers' increment of deck ``name`` at its ``k``-th Mach on DATCOM's wing (WING, D), its POWR there and
    the α schedule."""
    case = parse_deck((RUNS / f"{name}.inp").read_text()).cases[0]
    rd = NamelistReader(case.namelists, case.dim)
    naca = {c.surface: c.designation for c in case.naca}
    machs, schedule = rd.array("FLTCON", "MACH"), rd.array("FLTCON", "ALSCHD")
    assert machs is not None and schedule is not None
    cfg = layout(rd, tuple(machs), naca)
    path, n = RUNS / f"{name}.out", len(schedule)
    w, d = dump_blocks(path, "WING")[k], dump_blocks(path, "D")[k]
    wing = Wing(cfg.wing, cfg.zero_w, math.radians(3.7), w[101] / DEG, tuple(w[21 + j] for j in range(n)),
                section_moment(rd, "WGSCHR", "W", naca), 0.0, tuple(d[36 + j] for j in range(n)),
                (d[10] + d[11], d[12]))
    return propeller_increment(read_propeller(rd), wing, None, cfg.ref, schedule), dump_blocks(path, "POWR")[k], schedule


@pytest.mark.parametrize("name", ["sen_thrust", "sen_t05", "sen_t30_i2", "sen_t20_mach", "sen_t10_yp4"])
def test_the_drag_change_on_datcoms_inputs_is_datcoms(name: str) -> None:
    """T_c' 0.09-0.56, the propellers outboard and inboard of the break (YP 6 and 4 ft), Mach 0.1-0.4: DATCOM's ΔC_D
    at every α −8…20° to 2.5e-6 (its printed digits), the spike where the twisted wing's lift is near zero (0.13 at
    T_c = 0.1, 0.52 at 0.3, α = −6°: C_L,W = −0.009 and C_DL = 2e-4) included."""
    for k in range(len(dump_blocks(RUNS / f"{name}.out", "POWR"))):
        inc, d, schedule = _on_datcoms_inputs(name, k)
        assert "CD" not in inc.withheld and "4.6.4" in inc.sections
        for j, a in enumerate(schedule):
            assert inc.cd[j] == pytest.approx(d[1 + j], abs=2.5e-6), (k, a)
        assert inc.cd[schedule.index(-6.0)] > 10.0 * inc.cd[schedule.index(-4.0)]


def test_at_zero_thrust_the_drag_change_is_datcoms_and_small() -> None:
    """The public Seneca II (THSTCP = 0): only the propellers' normal force and the wing's averaged downwash remain,
    DATCOM's ΔC_D within 2e-4 over α −8…12° (−1.1e-4 at 8°), the term's to 1e-8."""
    inc, d, schedule = _on_datcoms_inputs("sen_on", 0)
    for j, a in enumerate(schedule):
        assert inc.cd[j] == pytest.approx(d[1 + j], abs=1e-8), a
        if a <= 12.0:
            assert abs(d[1 + j]) <= 2e-4, a


def test_without_the_wings_lift_the_ratio_is_nil() -> None:
    """R = 0 where C_L,W = 0 (line 24996): ΔC_D = ΔC_D0,s − C_DL; with no thrust, downwash or normal force, and
    C_L,WW = C_L,W, R = 1 and ΔC_D = ΔC_D0,s = 8 T_c' C_f S_i/(π S)."""
    one = np.array([0.0])
    common = dict(engines=2.0, thrust=0.0, radius=1.0, normal_force=0.0, downwash=0.0, alpha_thrust=one,
                  alpha_p=one, aspect=8.0, semispan=5.0, lift_q=one, lift_drag=np.array([0.01]), s_ref=20.0,
                  friction_area=0.5)
    assert drag_change(DragInputs(t_c=0.2, wing_lift=one, **common))[0] == pytest.approx(  # type: ignore[arg-type]
        8.0 * 0.2 * 0.5 / (math.pi * 20.0) - 0.01)
    assert drag_change(DragInputs(t_c=0.2, wing_lift=np.array([0.3]), **common))[0] == pytest.approx(  # type: ignore[arg-type]
        8.0 * 0.2 * 0.5 / (math.pi * 20.0))


def test_the_drag_charts_are_datcoms() -> None:
    """Figures 4.6.4-13A and -13B: the DATA points (PRPWEF lines 24573-24585)."""
    assert chart("4.6.4-13A_propeller_drag_factor")(0.0) == 4.0
    assert chart("4.6.4-13A_propeller_drag_factor")(5.0) == pytest.approx(2.84)
    assert chart("4.6.4-13B_average_downwash")(0.3, 10.0) == pytest.approx(0.81)
    assert chart("4.6.4-13B_average_downwash")(0.5, 0.0) == pytest.approx(1.0)


def test_the_estimates_drag_change_on_an_untwisted_wing_is_datcoms() -> None:
    """The Seneca II untwisted (TWISTA = 0, T_c' = 0.19): the estimate's own wing drag due to lift (4.1.5.2 with
    K_W(B), CDRAG's without twist terms) and C_f in the term, its power-on less power-off C_D against DATCOM's POWR
    within 1.3 % (+4.7e-4 at 8°: the estimate's exposed panels' lift, 1.5-2 % above DATCOM's), and C_D_alpha's against
    the slope of DATCOM's increment along its schedule (as the program takes the increments' slopes, TBFUNX:
    ``power.slopes``) within 3 %."""
    on, off = estimate_run(RUNS / "sen_t10_flat.inp"), estimate_run(RUNS / "sen_flat_off.inp")
    (d,) = dump_blocks(RUNS / "sen_t10_flat.out", "POWR")
    schedule = (-8.0, -6.0, -4.0, -2.0, 0.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 14.0, 16.0, 18.0,
                20.0)
    along = slopes(schedule, [d[1 + k] for k in range(len(schedule))])
    for j, a in enumerate(on.alphas_deg):
        k = schedule.index(a)
        assert on.values["CD"][0][j] - off.values["CD"][0][j] == pytest.approx(d[1 + k], rel=0.013, abs=2e-5), a
        ours = on.values["CD_alpha"][0][j] - off.values["CD_alpha"][0][j]
        assert ours * DEG == pytest.approx(along[k] * DEG, rel=0.03, abs=2e-5), a
    assert "4.6.4" in on.sections["CD"] and "4.6.4" in on.sections["CD_alpha"] and "4.6.4" not in on.sections["CL"]
    assert any("and in CD, CD_alpha the drag's change (4.6.4" in n for n in on.notes)


@pytest.mark.parametrize("name", ["sen_thrust", "sen_t30_i2"])
def test_the_estimates_drag_change_on_a_twisted_wing_is_datcoms(name: str) -> None:
    """The Seneca II as DATCOM has it (TWISTA = −3°, T_c' = 0.19 and 0.56): the estimate's own wing drag due to lift,
    now with 4.1.5.2's twist terms (figures 4.1.5.2-42, -48) as CDRAG's D(36…) has them, in the term; its power-on
    less power-off C_D against DATCOM's POWR within 1.5 % at every α −8…8° but −6°, where the twisted wing's lift is
    near zero and the term spikes (0.13 and 0.52), within 3 % (2.5 %: the estimate's lift there); C_D_alpha's against
    the slope of DATCOM's increment within 3 %."""
    on, off = estimate_run(RUNS / f"{name}.inp"), estimate_run(RUNS / "sen_off.inp")
    d = dump_blocks(RUNS / f"{name}.out", "POWR")[0]
    schedule = (-8.0, -6.0, -4.0, -2.0, 0.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 14.0, 16.0, 18.0,
                20.0)
    along = slopes(schedule, [d[1 + k] for k in range(len(schedule))])
    for j, a in enumerate(on.alphas_deg):
        k = schedule.index(a)
        ours = on.values["CD"][0][j] - off.values["CD"][0][j]
        assert ours == pytest.approx(d[1 + k], rel=0.03 if a == -6.0 else 0.015, abs=2e-5), a
        slope = on.values["CD_alpha"][0][j] - off.values["CD_alpha"][0][j]
        assert slope == pytest.approx(along[k], rel=0.03, abs=2e-5 / DEG), a
    assert on.values["CD"][0][on.alphas_deg.index(-6.0)] - off.values["CD"][0][on.alphas_deg.index(-6.0)] > 0.1
    assert "4.6.4" in on.sections["CD"] and not any("TWISTA: the propellers' drag change" in n for n in on.notes)
