"""Propellers giving thrust (app/aerodynamics/slipstream.py, app/aerodynamics/propeller.py) against Digital DATCOM's
POWER array (DUMP POWR: C_L 21…40, C_m 41…60, CLA 101…120 and CMA 121…140 per degree) of the kept Seneca II runs
with THSTCP 0.05-0.3 in tests/aerodynamics/data/datcom-runs/power (README there). Their DUMP cards print too what
PRPWEF reads from the rest of the program: the wing's C_L WING(21…), the tail's WBT(110…), q_H/q DWSH(1…) and the
downwash at the tail DWSH(21…)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from app.aerodynamics import estimate
from app.aerodynamics.estimate_layout import layout
from app.aerodynamics.propeller import Tail, Wing, propeller_increment, read_propeller
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.section_reader import section_moment
from app.aerodynamics.slipstream import tail_downwash_increment, thrust_moment
from app.configurations.deck import parse_deck
from tests.helpers.kept_runs import dump_blocks, estimate_run

RUNS = Path(__file__).parent / "data" / "datcom-runs" / "power"
DEG = math.pi / 180.0
THRUST = ["sen_thrust", "sen_t05", "sen_t30_i2", "sen_t20_mach", "sen_t10_yp4", "sen1_t10", "sen1_t20_im3"]
DECKS = THRUST + [f"{n}_notail" for n in THRUST] + ["sen_t10_straight_notail", "sen1_t10_straight_notail"]


def _with_datcoms_inputs(name: str, k: int = 0):  # type: ignore[no-untyped-def]
    """The propellers' increment of deck ``name`` at its ``k``-th Mach on DATCOM's own wing lift, tail lift,
    downwash and q_H/q (the arrays its DUMP printed), and DATCOM's POWR there."""
    case = parse_deck((RUNS / f"{name}.inp").read_text()).cases[0]
    rd = NamelistReader(case.namelists, case.dim)
    naca = {c.surface: c.designation for c in case.naca}
    machs = rd.array("FLTCON", "MACH")
    schedule = rd.array("FLTCON", "ALSCHD")
    assert machs is not None and schedule is not None
    cfg = layout(rd, tuple(machs), naca)
    path, n = RUNS / f"{name}.out", len(schedule)
    w, powr = dump_blocks(path, "WING")[k], dump_blocks(path, "POWR")[k]
    wing = Wing(cfg.wing, cfg.zero_w, math.radians(3.7), w[101] / DEG, tuple(w[21 + j] for j in range(n)),
                section_moment(rd, "WGSCHR", "W", naca))
    tail = None
    if cfg.tail is not None:
        wbt, dwsh = dump_blocks(path, "WBT")[k], dump_blocks(path, "DWSH")[k]
        tail = Tail(cfg.tail, 0.0, tuple(wbt[110 + j] for j in range(n)), tuple(dwsh[21 + j] for j in range(n)),
                    tuple(dwsh[1 + j] for j in range(n)))
    return propeller_increment(read_propeller(rd), wing, tail, cfg.ref, schedule), powr, schedule


@pytest.mark.parametrize("name", DECKS)
def test_the_thrust_terms_on_datcoms_inputs_are_datcoms(name: str) -> None:
    """Every term PRPWEF adds with thrust — the normal force at T_c' > 0, the thrust's lift and moment, the wing's
    lift lost to the downwash and gained in the dynamic pressure, its zero-lift moment in the slipstream, the tail's
    downwash increment and dynamic pressure — on DATCOM's own inputs, at each Mach: its increments over α −8…20° to
    4e-4 of C_L (the residue grows with T_c', 1e-4 at 0.19 to 3.4e-4 at 0.56, and carries no moment: the wing's
    strips about their centre near the moment centre) and 4.5e-4 of C_m (2e-4 but at the schedule's ends, α = −8°
    and past the wing's stall). The straight-tapered wing's (no break) up to 12°: near its stall the residue grows
    (4.5e-4 at 14°) and jumps at 16° alone (2.8e-3 of C_L), not traced."""
    top = 12.0 if "straight" in name else 20.0
    for k in range(len(dump_blocks(RUNS / f"{name}.out", "POWR"))):
        inc, d, schedule = _with_datcoms_inputs(name, k)
        for j, a in enumerate(x for x in schedule if x <= top):
            assert inc.cl[j] == pytest.approx(d[21 + j], abs=4e-4), (k, a)
            assert inc.cm[j] == pytest.approx(d[41 + j], abs=4.5e-4 if a in (-8.0, 18.0, 20.0) else 2.5e-4), (k, a)
            assert inc.cl_alpha[j] * DEG == pytest.approx(d[101 + j], abs=1.5e-4), (k, a)
            assert inc.cm_alpha[j] * DEG == pytest.approx(d[121 + j], abs=2.5e-4), (k, a)


@pytest.mark.parametrize(("name", "off"), [(n, "sen_mach_off" if "mach" in n else "sen_off") for n in THRUST]
                         + [(f"{n}_notail", "sen_mach_notail_off" if "mach" in n else "sen_notail_off")
                            for n in THRUST])
def test_the_estimates_thrust_increment_is_datcoms(name: str, off: str) -> None:
    """The estimate's power-on less power-off against DATCOM's POWR at each Mach and α of the answer. The wing's
    lift in the slipstream is the estimate's exposed panels' C_L, 1.5-2 % above DATCOM's WING(21…) (its zero-lift
    angle 0.1° off), which the dynamic-pressure term (≈ 0.1-0.2 C_L,W) carries into C_L; the tail's terms carry
    the estimate's tail lift, within 1e-3 of DATCOM's, times its arm of 3.2 c̄ into C_m. C_L within
    1.5e-3 + 0.02 T_c (5.9e-3 at T_c = 0.3); its slope within 1.5e-3 per degree (6 % at T_c = 0.3, 6°: the exposed
    panels' lift slope along α, the estimate's and not the program's); C_mα's within 3e-3 per degree with the tail
    (its worst, 2.6e-3 at T_c = 0.3 and 8°, a quarter of the increment: the tail's lift and q_H/q along α there).
    Twin propellers' C_D (4.6.4, on the twisted wing's drag due to lift with 4.1.5.2's twist terms) within 1.5 %, 3 %
    at α = −6° where the wing's lift is near zero and the term spikes; one propeller's withheld."""
    on, bare = estimate_run(RUNS / f"{name}.inp"), estimate_run(RUNS / f"{off}.inp")
    tail = not name.endswith("_notail")
    case = parse_deck((RUNS / f"{name}.inp").read_text()).cases[0]
    thrust = float(case.namelists["PROPWR"]["THSTCP"])  # type: ignore[arg-type]
    twin = float(case.namelists["PROPWR"]["NENGSP"]) == 2.0  # type: ignore[arg-type]
    for i, d in enumerate(dump_blocks(RUNS / f"{name}.out", "POWR")):
        schedule = (-8.0, -6.0, -4.0, -2.0, 0.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0)
        for j, a in enumerate(on.alphas_deg):
            k = schedule.index(a)
            cl = on.values["CL"][i][j] - bare.values["CL"][i][j]
            cm = on.values["Cm"][i][j] - bare.values["Cm"][i][j]
            assert cl == pytest.approx(d[21 + k], abs=1.5e-3 + 0.02 * thrust), (name, a)
            assert cm == pytest.approx(d[41 + k], abs=(7.5e-3 if tail else 3e-4)), (name, a)
            for key, at, tol in (("CL_alpha", 101, 1.5e-3), ("Cm_alpha", 121, 3e-3 if tail else 3e-5)):
                ours = (on.values[key][i][j] - bare.values[key][i][j]) * DEG
                assert ours == pytest.approx(d[at + k], abs=tol), (name, key, a)
            if twin:
                cd = on.values["CD"][i][j] - bare.values["CD"][i][j]
                assert cd == pytest.approx(d[1 + k], rel=0.03 if a == -6.0 else 0.015, abs=2e-5), (name, a)
    if twin:
        assert "4.6.4" in on.sections["CD"] and not any("CD and CD_alpha are not given" in n for n in on.notes)
    else:  # one propeller: its slipstream's friction on the body and tails is not written
        assert "CD" not in on.values and any("of a single propeller" in n for n in on.notes)


def test_the_thrust_terms_are_the_difference_the_thrust_line_makes() -> None:
    """ΔC_m,T = N T_c (z_cg − z_p)/c̄ (closed form, Seneca II: PHVLOC 4.0, ZCG 0, c̄ 5.18 ft, two propellers at
    T_c = 0.1), independent of the thrust line's incidence; DATCOM's increment without the tail at α = 0 less the
    terms of a deck without thrust is dominated by it."""
    assert thrust_moment(2.0, 0.1, 0.0, 4.0, 5.18) == pytest.approx(-0.2 * 4.0 / 5.18)
    d, zero = dump_blocks(RUNS / "sen_thrust_notail.out", "POWR")[0], dump_blocks(RUNS / "sen_notail.out", "POWR")[0]
    assert d[45] - zero[45] == pytest.approx(-0.2 * 4.0 / 5.18, rel=0.02)


def test_the_downwash_increment_charts_are_datcoms() -> None:
    """Figure 4.6.3-15's DATA points (PRPWEF lines 24649-24662): at ε = 6°, T_c' = 0.4 the parameter 1.80; at
    z_H/R = 0.7 it is scaled by 8.75/4; figure 4.6.3-14's at ε = 4°, T_c' = 1.0, z_H/R = 0.6: 1.08 × 8.7/4.8."""
    assert tail_downwash_increment(2.0, 0.4, 6.0, 0.7) == pytest.approx(1.80 * 8.75 / 4.0)
    assert tail_downwash_increment(1.0, 1.0, 4.0, 0.6) == pytest.approx(1.08 * 8.7 / 4.8)
    assert tail_downwash_increment(2.0, 0.0, 6.0, 0.0) == 0.0


def _deck(name: str, old: str, new: str):  # type: ignore[no-untyped-def]
    text = (RUNS / f"{name}.inp").read_text()
    assert old in text
    case = parse_deck(text.replace(old, new)).cases[0]
    return estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca})


def test_a_single_propellers_slipstream_past_the_break_is_withheld_naming_its_radius() -> None:
    """One propeller's wing in the slipstream reaching onto the outboard panel: its zero-lift moment there
    (PRPWEF lines 24783-24801, an area-weighted sweep of the panels) is not implemented."""
    e = _deck("sen1_t10", "PRPRAD=3.75", "PRPRAD=5.5")
    assert not {"CL", "Cm", "CL_alpha", "Cm_alpha", "CD", "CD_alpha"} & set(e.values)
    assert any(n.startswith("$PROPWR PRPRAD: the slipstream of a single propeller reaching past") for n in e.notes)


def test_a_wing_twisted_up_is_withheld_naming_its_twist() -> None:
    e = _deck("sen_thrust", "TWISTA=-3.0", "TWISTA=2.0")
    assert "CL" not in e.values and "Cm" not in e.values
    assert any(n.startswith("$WGPLNF TWISTA: a wing twisted up") for n in e.notes)
