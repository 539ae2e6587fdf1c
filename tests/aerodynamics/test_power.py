"""Jet power's increments (app/aerodynamics/power.py) against Digital DATCOM's: its POWER array (DUMP POWR: C_L
21…40, C_m 41…60, CLA 101…120 and CMA 121…140 per degree, at each α of the schedule) of the kept runs in
tests/aerodynamics/data/datcom-runs/power (README there), and the estimate with and without $JETPWR."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from app.aerodynamics import estimate
from app.aerodynamics.charts import chart
from app.aerodynamics.estimate_layout import layout
from app.aerodynamics.power import jet_power, upwash_gradient
from app.aerodynamics.propeller import Wing, propeller_power
from app.aerodynamics.reader import NamelistReader
from app.configurations.deck import parse_deck
from tests.helpers.kept_runs import dump_blocks, estimate_run, printed_column

RUNS = Path(__file__).parent / "data" / "datcom-runs" / "power"
DEG = math.pi / 180.0


def _increment(deck: Path | str):  # type: ignore[no-untyped-def]
    """The inlet and thrust terms of a deck (its path or text), without the tail's."""
    case = parse_deck(deck.read_text() if isinstance(deck, Path) else deck).cases[0]
    rd = NamelistReader(case.namelists, case.dim)
    cfg = layout(rd, (0.2,), {c.surface: c.designation for c in case.naca})
    schedule = rd.array("FLTCON", "ALSCHD")
    assert schedule is not None
    inc = jet_power(rd, cfg.wing, cfg.zero_w, None, cfg.ref, schedule, (0.2,))
    return (None if inc is None else inc[0]), schedule, rd.notes


def _datcom(name: str) -> dict[int, float]:
    (block,) = dump_blocks(RUNS / f"{name}.out", "POWR")
    return block


# The B-737's wing is symmetric and untwisted (α0 = 0 as DATCOM's); the Citation's NACA 23014 twisted −3° has a
# zero-lift angle of DATCOM's within 0.1°, which the large upwash gradient ahead of it (its inlets sit behind the
# quarter chord: x̄ < 0, the chart continued) turns into 5e-4 of C_L.
@pytest.mark.parametrize(("name", "tol"), [("b737_notail", 2e-6), ("b737_thrust_notail", 2e-6),
                                           ("cit_notail", 5e-4), ("cit_thrust_notail", 5e-4)])
def test_inlet_and_thrust_terms_are_datcoms_without_a_tail(name: str, tol: float) -> None:
    inc, schedule, _ = _increment(RUNS / f"{name}.inp")
    assert inc is not None
    d = _datcom(name)
    for j, _a in enumerate(schedule):
        assert inc.cl[j] == pytest.approx(d[21 + j], abs=tol)
        assert inc.cm[j] == pytest.approx(d[41 + j], abs=tol)
        assert inc.cl_alpha[j] * DEG == pytest.approx(d[101 + j], abs=tol / 4.0, rel=0.03)
        assert inc.cm_alpha[j] * DEG == pytest.approx(d[121 + j], abs=tol / 4.0, rel=0.03)


def test_the_thrust_terms_are_the_difference_the_thrust_makes() -> None:
    """DATCOM's ΔC_L,T = N C_T sin(α + i_T) and ΔC_m,T = −N C_T z̄/c̄: the runs with C_T = 0.08 less the one with
    C_T = 0 and the same i_T differ by exactly these (closed form, B-737 geometry: z̄ = cos i_T (z_e − z_cg) +
    sin i_T (x_e − x_cg), JEVLOC −5.2, JEALOC 58.0, XCG 41.3, ZCG 0, c̄ 14.3 ft)."""
    with_thrust, schedule, _ = _increment(RUNS / "b737_thrust_notail.inp")
    without, _, _ = _increment((RUNS / "b737_thrust_notail.inp").read_text().replace("THSTCJ=0.08", "THSTCJ=0.0"))
    assert with_thrust is not None and without is not None
    i_t = 3.0 * DEG
    z_bar = math.cos(i_t) * (-5.2 - 0.0) + math.sin(i_t) * (58.0 - 41.3)
    for j, a in enumerate(schedule):
        assert with_thrust.cl[j] - without.cl[j] == pytest.approx(2 * 0.08 * math.sin(a * DEG + i_t), abs=1e-12)
        assert with_thrust.cm[j] - without.cm[j] == pytest.approx(-2 * 0.08 * z_bar / 14.3, abs=1e-12)


@pytest.mark.parametrize(("name", "missing"), [("b737_on", "JEVELO"), ("b737_thrust", "JEVELO"),
                                               ("cit_on", "JEANGL")])
def test_without_the_jets_inputs_the_wakes_downwash_is_left_out(name: str, missing: str) -> None:
    """The public decks give no jet velocity (nor the Citation's its exit angle): DATCOM then runs its wake term on
    its unset values (the B-737's: 5.2e-4 of C_L, 1.5e-3 of C_m; the Citation's none), which the estimate leaves
    out, naming the input; the estimate's power-on less power-off is DATCOM's increment but for that term and the
    power-off tail's own error."""
    on, off = estimate_run(RUNS / f"{name}.inp"), estimate_run(RUNS / f"{name.split('_')[0]}_off.inp")
    assert any(n.endswith(f"left out: $JETPWR {missing} not given") for n in on.notes)
    inc, schedule, _ = _increment(RUNS / f"{name}.inp")
    d = _datcom(name)
    tol = 5e-4 if name.startswith("cit") else 2e-6
    for j, a in enumerate(on.alphas_deg):
        k = schedule.index(a)
        assert on.values["CL"][0][j] - off.values["CL"][0][j] == pytest.approx(inc.cl[k], abs=1e-12)
        assert abs(inc.cl[k] - d[21 + k]) <= 5.3e-4 + tol
        assert abs(inc.cm[k] - d[41 + k]) <= 1.6e-3 + tol


@pytest.mark.parametrize(("name", "kind"), [("b737_wake", "near"), ("b737_wake_far", "far"),
                                            ("b737_wake_super", "supersonic"), ("cit_wake", "near")])
def test_the_jet_wakes_downwash_at_the_tail_is_datcoms(name: str, kind: str) -> None:
    """Decks with the jet's velocity, temperatures, exit angle (and the supersonic jet's pressures): a subsonic
    jet 11 exit radii ahead of the tail (figure 4.6.1-30 at V_j'/V between its parts A and B), one 20 radii ahead
    (figure 4.6.1-31, with thrust), a supersonic one (figures 4.6.1-32A, -32B). DATCOM's wake term is its run with
    the tail less the one without; the estimate's, its power-on less power-off less the inlet and thrust terms.
    They agree within 8 % (the tail's slope and q_H/q are the estimate's own: 6 % below DATCOM's on the B-737)."""
    on, off = estimate_run(RUNS / f"{name}.inp"), estimate_run(RUNS / f"{name.split('_')[0]}_off.inp")
    assert any(n.startswith("the jet wake's downwash at the horizontal tail at Mach") for n in on.notes), kind
    base, schedule, _ = _increment(RUNS / f"{name}.inp")
    d, bare = _datcom(name), _datcom(f"{name}_notail")
    for j, a in enumerate(on.alphas_deg):
        k = schedule.index(a)
        for key, at in (("CL", 21), ("Cm", 41)):
            ours = on.values[key][0][j] - off.values[key][0][j] - (base.cl if key == "CL" else base.cm)[k]
            assert ours == pytest.approx(d[at + k] - bare[at + k], rel=0.08), (key, a)


def test_a_supersonic_jet_without_its_pressure_leaves_the_wake_out_naming_it() -> None:
    text = (RUNS / "b737_wake_super.inp").read_text().replace(", JETOTP=5000.0", "")
    case = parse_deck(text).cases[0]
    e = estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca})
    assert "CL" in e.values
    assert any(n.endswith("left out: $JETPWR JETOTP not given (a supersonic jet)") for n in e.notes)


@pytest.mark.parametrize("deck", ["b737", "cit"])
def test_the_estimate_adds_the_increment_to_the_power_off_coefficients(deck: str) -> None:
    """Power on less power off of the estimate: DATCOM's printed difference to within its jet-wake term and the
    print's rounding (C_L 3 decimals, C_m 4); the drag polar the same."""
    on, off = estimate_run(RUNS / f"{deck}_on.inp"), estimate_run(RUNS / f"{deck}_off.inp")
    p_on, p_off = (printed_column(RUNS / f"{deck}_{k}.out", "CL") for k in ("on", "off"))
    m_on, m_off = (printed_column(RUNS / f"{deck}_{k}.out", "CM") for k in ("on", "off"))
    mach = on.machs[0]
    for j, a in enumerate(on.alphas_deg):
        assert on.values["CL"][0][j] - off.values["CL"][0][j] == pytest.approx(
            p_on[(mach, a)] - p_off[(mach, a)], abs=1.6e-3)
        assert on.values["Cm"][0][j] - off.values["Cm"][0][j] == pytest.approx(
            m_on[(mach, a)] - m_off[(mach, a)], abs=1.8e-3)
        assert on.values["CD"][0][j] == off.values["CD"][0][j]
    assert "4.6.1" in on.sections["CL_alpha"] and "4.6.1" not in off.sections["CL_alpha"]


def test_a_missing_inlet_input_withholds_what_jet_power_changes() -> None:
    case = parse_deck((RUNS / "b737_on.inp").read_text()).cases[0]
    namelists = {k: dict(v) for k, v in case.namelists.items()}
    del namelists["JETPWR"]["JINLTA"]
    e = estimate(namelists, case.dim, naca={c.surface: c.designation for c in case.naca})
    assert not {"CL", "Cm", "CL_alpha", "Cm_alpha"} & set(e.values) and "CD" in e.values
    assert any("$JETPWR JINLTA" in n for n in e.notes)


def test_the_propellers_normal_force_and_wing_term_are_datcoms_without_a_tail() -> None:
    """The Seneca II (twin propellers, THSTCP = 0, BAPR75 unset: figure 4.6.1-25A continued to 0°, a slightly
    negative (C_Nα)_p) without its tail: the normal force and the wing's lift lost to the propellers' downwash
    (figure 4.6.1-27, the exposed panels' slope WING(101)) with their moments, DATCOM's to its printed digits."""
    case = parse_deck((RUNS / "sen_notail.inp").read_text()).cases[0]
    rd = NamelistReader(case.namelists, case.dim)
    cfg = layout(rd, (0.2418852,), {c.surface: c.designation for c in case.naca})
    schedule = rd.array("FLTCON", "ALSCHD")
    assert schedule is not None
    slope = estimate_run(RUNS / "sen_notail.inp").parts["CLa_W_exposed"][0]
    inc = propeller_power(rd, Wing(cfg.wing, cfg.zero_w, math.radians(3.7), slope), None, cfg.ref, schedule)
    assert inc is not None
    assert any("BAPR75 not given" in n for n in rd.notes) and any("is left out" in n for n in rd.notes)
    d = _datcom("sen_notail")
    for j, _a in enumerate(schedule):
        assert inc.cl[j] == pytest.approx(d[21 + j], abs=3e-6)
        assert inc.cm[j] == pytest.approx(d[41 + j], abs=3e-6)
        assert inc.cl_alpha[j] * DEG == pytest.approx(d[101 + j], abs=4e-6)
        assert inc.cm_alpha[j] * DEG == pytest.approx(d[121 + j], abs=4e-6)


def test_the_tails_dynamic_pressure_is_datcoms() -> None:
    """With the tail, DATCOM's zero-thrust propellers take a tenth off its dynamic pressure (figure 4.6.3-16 at
    T_c' = 0: Δq_H/q = −0.1), C_L,H ΔC_L,H its moment arm: the estimate's power-on less power-off C_L, C_m and
    slopes against DATCOM's POWR. The increment is a tenth of the tail's lift, so it carries the power-off tail
    lift's own difference from the program's, which grows with α (to 5.4e-4 of C_m at 8°): 2e-4 of C_L and
    6e-4 of C_m. The drag's change (4.6.4: the averaged downwash and the normal force on the twisted wing's drag due
    to lift, with 4.1.5.2's twist terms) within 2e-6 of DATCOM's (≤ 1.1e-4)."""
    on, off = estimate_run(RUNS / "sen_on.inp"), estimate_run(RUNS / "sen_off.inp")
    d = _datcom("sen_on")
    schedule = (-8.0, -6.0, -4.0, -2.0, 0.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0)
    for j, a in enumerate(on.alphas_deg):
        k = schedule.index(a)
        for name, at, tol in (("CL", 21, 2e-4), ("Cm", 41, 6e-4), ("CL_alpha", 101, 1e-4 / DEG),
                              ("Cm_alpha", 121, 2e-4 / DEG)):
            scale = DEG if name.endswith("alpha") else 1.0
            assert (on.values[name][0][j] - off.values[name][0][j]) * scale == pytest.approx(
                d[at + k], abs=tol * scale), (name, a)
        assert on.values["CD"][0][j] - off.values["CD"][0][j] == pytest.approx(d[1 + k], abs=2e-6), a
    assert "4.6.3" in on.sections["Cm"] and "4.6.4" in on.sections["CD"]


def test_the_propeller_charts_are_datcoms() -> None:
    """Figure 4.6.1-25A's DATA points (PRPWEF lines 24497-24502), figure 4.6.3-16 at zero thrust."""
    cna = chart("4.6.1-25A_CNa_propeller")
    assert cna(3.0, 25.0) == pytest.approx(0.160) and cna(6.0, 60.0) == pytest.approx(0.5)
    assert chart("4.6.3-16A_slipstream_parameter")(0.6, 0.0) == 0.0
    assert chart("4.6.3-16B_dynamic_pressure")(0.7, 0.0) == pytest.approx(-0.1)
    assert chart("4.6.3-16B_dynamic_pressure")(0.7, 20.0) == pytest.approx(1.31)


def test_the_upwash_chart_is_figure_4_4_1_73() -> None:
    """The DATA statement's points (JETPWE lines 16243-16247), and its parabola beyond x̄ = 0.25."""
    assert upwash_gradient(6.0, 0.5) == pytest.approx(0.52)
    assert upwash_gradient(12.0, 2.0) == pytest.approx(0.14)
    assert upwash_gradient(7.5, 0.25) == pytest.approx(0.5 * (1.18 + 1.30))
    assert upwash_gradient(4.0, 0.1) > 1.08


def test_jet_and_propeller_power_together_are_withheld() -> None:
    """Digital DATCOM applies the namelist it read last (on storage both share): with both, not estimated."""
    case = parse_deck((RUNS / "b737_on.inp").read_text()).cases[0]
    namelists = {**case.namelists, "PROPWR": {"NENGSP": 2.0, "THSTCP": 0.0, "PRPRAD": 3.0}}
    e = estimate(namelists, case.dim, naca={c.surface: c.designation for c in case.naca})
    assert not {"CL", "Cm", "CL_alpha", "Cm_alpha"} & set(e.values)
    assert any(n.startswith("$JETPWR with $PROPWR") for n in e.notes)


def test_a_single_propellers_wing_terms_are_datcoms_without_a_tail() -> None:
    """One propeller on the nose at zero thrust: its normal force and the exposed wing's lift lost to its downwash
    across the body (figure 4.6.1-27 at the exposed strip's aspect ratio), DATCOM's DUMP POWR to its printed digits."""
    on, off = estimate_run(RUNS / "sen1_t00_notail.inp"), estimate_run(RUNS / "sen_notail_off.inp")
    d = _datcom("sen1_t00_notail")
    schedule = (-8.0, -6.0, -4.0, -2.0, 0.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0)
    for j, a in enumerate(on.alphas_deg):
        k = schedule.index(a)
        for name, at in (("CL", 21), ("Cm", 41), ("CL_alpha", 101), ("Cm_alpha", 121)):
            scale = DEG if name.endswith("alpha") else 1.0
            assert (on.values[name][0][j] - off.values[name][0][j]) * scale == pytest.approx(d[at + k], abs=2e-6)
    assert any("the wing's lift lost to their downwash" in n for n in on.notes)
