"""The rotary derivatives (app/aerodynamics/rotary.py) against what Digital DATCOM printed: its DUMP DYN
intermediate quantities of the Navion (tests/aerodynamics/data/datcom-runs/rotary, README there) and example 5
(tests/formats/data/real/datcom/ex5.out), its dynamic-derivative tables, and closed-form limits."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from app.aerodynamics import estimate
from app.aerodynamics.rotary import (
    FinArm,
    WingGeometry,
    WingPolar,
    fin_rotary,
    side_force_per_lift,
    suction_factor,
    yaw_per_lift,
    yaw_roll_per_lift,
)
from app.configurations.deck import parse_deck
from tests.helpers.datcom_dump import dump as latstat_dump
from tests.helpers.kept_runs import dump_blocks, estimate_run, printed_dynamic

RUNS = Path(__file__).parent / "data" / "datcom-runs" / "rotary"
REAL = Path(__file__).parents[1] / "formats" / "data" / "real" / "datcom"
LATSTAT = Path(__file__).parent / "data" / "datcom-runs" / "latstat"


def dyn(text: str) -> dict[int, float]:
    """The last DUMP DYN block of a DATCOM print: DYN(i) by i."""
    out: dict[int, float] = {}
    for i, v in re.findall(r"DYN\(\s*(\d+)\)=\s*([-+0-9.E]+)", text):
        out[int(i)] = float(v)
    return out


def test_the_navions_chart_readings_are_datcoms() -> None:
    """The estimate of the Navion reads 7.1.2.2-24, 7.1.2.1-9A/B/C, 7.1.2.3-12, 7.1.3.3-6/-7 and the dihedral
    factor of 7.1.2.1 to what the program's DUMP DYN printed (its own geometry through our planform), within 1 %."""
    text = (RUNS / "navion_dyn.out").read_text()
    d = dyn(text)
    case = parse_deck((RUNS / "navion_dyn.inp").read_text()).cases[0]
    e = estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca})
    for part, index in (("Clp_dihedral_factor", 68), ("dClp_drag/CL2_wing", 69), ("CYp/CL_wing", 180),
                        ("Cnp/CL_wing", 46), ("dCnp/twist_wing", 95), ("Cnr/CL2_wing", 182),
                        ("Cnr/CD0_wing", 183)):
        assert e.parts[part][0] == pytest.approx(d[index], rel=0.01), part


def test_the_navions_roll_rate_side_force_against_datcom() -> None:
    """C_Yp of the Navion (the wing's K (C_Yp/C_L) C_L and dihedral term, the fin's 2 (z_s − z)/b (C_Yβ)_V) within
    5 % of DATCOM's printed table at every α of the linear range below 8° (7 % at 8°)."""
    text = (RUNS / "navion_dyn.out").read_text()
    case = parse_deck((RUNS / "navion_dyn.inp").read_text()).cases[0]
    e = estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca})
    printed = printed_dynamic(text, -4)  # the last five: CLP CYP CNP CNR CLR
    for a, ours in zip(e.alphas_deg, e.values["CY_p"][0], strict=True):
        # K from the wing's own 4.1.5.2 drag polar, as SUBRYW takes it (with the lattice's ideal induced drag: 6 %
        # beyond DATCOM's at 8°)
        assert ours == pytest.approx(printed[a], rel=0.05), a


def test_example_5s_side_force_per_lift_and_yaw_per_lift() -> None:
    """Example 5 (A = 3.98, Λ_c/4 = 45°, exposed taper 0.331, M = 0.6): (C_Yp/C_L)_M and (C_np/C_L) at M = 0 and
    0.6 as its DUMP DYN printed them (DYN 180, 92, 46), x̄ from its DYN(21) = dC_m/dC_L and exposed MAC."""
    d = dyn((REAL / "ex5.out").read_text())
    assert side_force_per_lift(3.984, 45.0, 0.331, 0.6) == pytest.approx(d[180], rel=0.005)
    exposed_root = 1.16 - (1.16 - 0.346) * 0.21 / 1.5
    taper = 0.346 / exposed_root
    mac = 2.0 / 3.0 * exposed_root * (1 + taper + taper ** 2) / (1 + taper)
    xbar = -d[21] * 0.822 / mac
    assert yaw_per_lift(3.984, math.radians(45.0), xbar, 0.0) == pytest.approx(d[92], rel=0.005)
    assert yaw_per_lift(3.984, math.radians(45.0), xbar, 0.6) == pytest.approx(d[46], rel=0.005)


def test_example_5s_yaw_damping_takes_the_wings_own_drag_polar() -> None:
    """Example 5's wing-body: 7.1.3.3's profile term (C_nr/C_D0)(C_D − C_L²/(πA)) takes the wing's own drag polar
    (4.1.5.2's C_L²/(π A e), as SUBRYW takes WING(1...)), whose drag due to lift exceeds the ideal one, not the
    lattice's near-ideal induced drag: C_nr within 17 % of the printed table over −2…8° (with the lattice's: 76 %
    short at 8°), and C_Yp (through the suction's K) within its goal, 30 % or 0.01/rad (with the lattice's: +112 %)."""
    from app.estimates.service import deck_reynolds
    from app.formats.datcom_echo import deck_from_output

    text = (REAL / "ex5.out").read_text()
    case = parse_deck(deck_from_output(text) or "").cases[0]
    e = estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca},
                 reynolds_per_m=deck_reynolds(case, None)[0])
    cn_r, cy_p = printed_dynamic(text, -2), printed_dynamic(text, -4)
    for a, ours_n, ours_y in zip(e.alphas_deg, e.values["Cn_r"][0], e.values["CY_p"][0], strict=True):
        assert ours_n == pytest.approx(cn_r[a], rel=0.17), a
        assert abs(ours_y - cy_p[a]) <= max(0.3 * abs(cy_p[a]), 0.01), a


def test_a_ventral_fins_rotary_terms_as_the_program_codes_them() -> None:
    """The Citation's ventral fin with the program's own arms and side-force slopes (STB(11), STB(12), VT(141) of the
    vertical tail, STBH(11), STBH(12), VF(141) of the ventral fin; its DUMP CASE run under latstat): its C_Yp, C_np,
    C_lp, C_nr, C_lr at α = −16° and −8° are VF(301...), VF(321...), VF(281...), VF(341...), VF(361...) [1/deg]:
    C_Yp with (2 z_s − z), C_lp and C_nr with the vertical tail's C_Yβ."""
    d, deg = latstat_dump("citation_total_dump"), 180.0 / math.pi
    v = FinArm(d["VT", 141] * deg, d["STB", 11], d["STB", 12])
    f = FinArm(d["VF", 141] * deg, d["STBH", 11], d["STBH", 12], ventral=True)
    alpha = (math.radians(-16.0), math.radians(-8.0))
    both, alone = fin_rotary((v, f), alpha, 51.7), fin_rotary((v,), alpha, 51.7)
    for name, first in (("CY_p", 301), ("Cn_p", 321), ("Cl_p", 281), ("Cn_r", 341), ("Cl_r", 361)):
        ventral = both[name] - alone[name]
        for j in range(2):
            assert ventral[j] == pytest.approx(d["VF", first + j] * deg, rel=1e-3), (name, j)


def test_the_suction_factor_closed_form() -> None:
    """K = 1 where C_L = 0; with a linear C_L = a(α − α0) and C_D − C_D0 = k C_L², at small α K tends to
    (1 − k a)/(1 − a/(πA)); full suction (k = 1/(πA)) gives K = 1 and no suction (C_D − C_D0 = C_L tan α) K = 0."""
    alpha = np.radians(np.linspace(-1.0, 1.0, 11))
    a, aspect = 4.5, 6.0
    cl = a * alpha
    for k in (1.0 / (math.pi * aspect), 0.08):
        kay = suction_factor(alpha, cl, k * cl ** 2, 0.0, aspect)
        assert kay[5] == 1.0
        assert kay[4] == pytest.approx((1 - k * a) / (1 - a / (math.pi * aspect)), rel=1e-3)
    assert suction_factor(alpha, cl, cl * np.tan(alpha), 0.0, aspect)[3] == pytest.approx(0.0, abs=1e-9)


def test_the_yaw_rate_rolling_moments_mach_correction() -> None:
    """7.1.3.2's (C_lr/C_L)_M is its zero-Mach nomograph's times the compressibility factor [1 + A(1 − B²)/(2B(AB +
    2 cos Λ)) + (AB + 2 cos Λ)/(AB + 4 cos Λ) tan²Λ/8]/[1 + (A + 2 cos Λ)/(A + 4 cos Λ) tan²Λ/8], B = √(1 − M²
    cos² Λ): the ratio of Mach 0.6's to Mach 0's is that closed form, above 1."""
    aspect, c = 6.0, 0.8
    t2, b = (1 - c * c) / (c * c), math.sqrt(1 - 0.36 * c * c)
    factor = (1 + aspect * (1 - b * b) / (2 * b * (aspect * b + 2 * c)) + (aspect * b + 2 * c) / (aspect * b + 4 * c)
              * t2 / 8) / (1 + (aspect + 2 * c) / (aspect + 4 * c) * t2 / 8)
    ratio = yaw_roll_per_lift(aspect, 0.5, math.acos(c), 0.6) / yaw_roll_per_lift(aspect, 0.5, math.acos(c), 0.0)
    assert factor > 1.0
    assert ratio == pytest.approx(factor, rel=1e-12)


def test_the_fins_rotary_terms() -> None:
    """At α = 0 the fin's C_Yp, C_np and C_lp vanish (z_s = z) and C_nr = 2 l² (C_Yβ)_V/b², C_lr = −2 l z
    (C_Yβ)_V/b²; rotating the arm through α turns them as the stability axes do."""
    f = fin_rotary((FinArm(-0.2, 5.0, 1.0),), (0.0, 0.1), 10.0)
    assert f["CY_p"][0] == 0.0 and f["Cn_p"][0] == 0.0 and f["Cl_p"][0] == 0.0
    assert f["Cn_r"][0] == pytest.approx(2 * 25 * -0.2 / 100)
    assert f["Cl_r"][0] == pytest.approx(-2 * 5 * 1 * -0.2 / 100)
    z_s = 1.0 * math.cos(0.1) - 5.0 * math.sin(0.1)
    assert f["CY_p"][1] == pytest.approx(2 * (z_s - 1.0) / 10 * -0.2)


def test_one_angle_of_attack_gives_what_a_schedule_gives_there() -> None:
    """The slopes along α (K, C_Lα(α)) are there for a schedule of one α (a modal analysis asks for one): the
    Navion's rotary derivatives at α = 2° alone are its schedule's at 2°."""
    case = parse_deck((RUNS / "navion_dyn.inp").read_text()).cases[0]
    one = estimate(case.namelists, case.dim, alphas_deg=(2.0,))
    many = estimate(case.namelists, case.dim)
    for name in ("Cl_p", "CY_p", "Cn_p", "Cn_r", "Cl_r"):
        assert math.isfinite(one.values[name][0][0]), name
        assert one.values[name][0][0] == pytest.approx(many.values[name][0][many.alphas_deg.index(2.0)], rel=1e-9)


def _tail_roll_against_dump(name: str, machs: tuple[float, float], clp_rel: float, lift_abs: float) -> None:
    """A kept run with DUMP HT of a canard configuration (its main wing DATCOM's horizontal tail): the estimate's
    C_lp within ``clp_rel`` of the print at every α of the first Mach, and ``tail_alone_lift`` within ``lift_abs`` of
    the program's HT(21...) there (on S)."""
    from app.aerodynamics.estimate_lateral import tail_alone_lift
    from app.aerodynamics.estimate_layout import layout
    from app.aerodynamics.reader import NamelistReader
    from tests.helpers.datcom_accuracy import _reynolds

    case = parse_deck((RUNS / f"{name}.inp").read_text()).cases[0]
    naca = {c.surface: c.designation for c in case.naca}
    e = estimate(case.namelists, case.dim, machs=machs, naca=naca, reynolds_per_m=_reynolds(case, machs))
    text = (RUNS / f"{name}.out").read_text()
    printed = printed_dynamic(text, -5)
    for a, ours in zip(e.alphas_deg, e.values["Cl_p"][0], strict=True):
        assert ours == pytest.approx(printed[a], rel=clp_rel), a
    rd = NamelistReader(case.namelists, case.dim)
    lift = tail_alone_lift(rd, layout(rd, machs, naca), 0, machs[0], naca, tuple(math.radians(a) for a in range(-2, 9)))
    assert lift is not None
    ht: dict[int, float] = {}  # the first Mach's block
    for i, v in re.findall(r"\bHT\(\s*(\d+)\)=\s*([-+0-9.E]+)", text):
        ht.setdefault(int(i), float(v))
    for j, value in enumerate(lift):
        assert value == pytest.approx(ht[21 + j], abs=lift_abs), j


def test_a_canards_main_wing_damps_roll_along_its_own_lift() -> None:
    """canard-13's main wing (DATCOM's horizontal tail, A = 6.9): SUBHYW's C_lp follows the tail's own lift along
    α, its exposed panels' by 4.1.3.3, whose slope grows 17 % over −2…8°, with (ΔC_lp/C_L²)_drag C_L² and −C_D0/8.
    ``tail_alone_lift`` (the tail's C_lβ lift too) gives the program's HT(21...) (its DUMP HT, on S) within 0.002 at
    every α, and the configuration's C_lp is within 2.5 % of the print at each α (at zero lift alone it was 13 %
    short at 8°)."""
    _tail_roll_against_dump("canard13_ht_dump", (0.13, 0.23), clp_rel=0.025, lift_abs=0.002)


def _dyn_blocks(text: str) -> list[dict[int, float]]:
    """Every DUMP DYN block of a print, one a Mach number in the deck's order: DYN(i) by i."""
    blocks: list[dict[int, float]] = []
    for i, v in re.findall(r"DYN\(\s*(\d+)\)=\s*([-+0-9.E]+)", text):
        if int(i) == 1:
            blocks.append({})
        blocks[-1][int(i)] = float(v)
    return blocks


def _recorded_wing_polars(monkeypatch: pytest.MonkeyPatch) -> list[tuple[WingGeometry, WingPolar]]:
    """The (geometry, polar) each estimate hands the wing's rotary derivatives, recorded as it calls the real
    ``rotary.wing_rotary`` (nothing replaced), one per Mach number."""
    from app.aerodynamics import rotary

    seen: list[tuple[WingGeometry, WingPolar]] = []
    original = rotary.wing_rotary

    def record(g: WingGeometry, polar: WingPolar, *rest: float) -> rotary.Rotary:
        seen.append((g, polar))
        return original(g, polar, *rest)

    monkeypatch.setattr("app.aerodynamics.estimate_lateral.wing_rotary", record)
    return seen


def test_the_suction_factor_takes_the_programs_drag_polar(monkeypatch: pytest.MonkeyPatch) -> None:
    """K of 7.1.2.1 and 7.1.2.3 from the polar CDRAG gives SUBRYW, on a body its lift (and lift slope, in 4.1.5.2's
    e) times K_W(B) (lines 3463-3472), a cranked wing's by its cranked branch: within 0.01 of DUMP DYN(156...) at
    every α of example 5 (0.47; with the wing's own polar 0.57), the Navion (0.81; with its own 0.89) and the
    cranked wing-body-06 (0.35 to 0.67)."""
    from app.aerodynamics import rotary
    from app.estimates.service import deck_reynolds
    from app.formats.datcom_echo import deck_from_output

    seen = _recorded_wing_polars(monkeypatch)
    ex5 = (REAL / "ex5.out").read_text()
    for text, deck in ((ex5, deck_from_output(ex5) or ""),
                       ((RUNS / "navion_dyn.out").read_text(), (RUNS / "navion_dyn.inp").read_text()),
                       ((RUNS / "wing-body-06_dyn.out").read_text(), (RUNS / "wing-body-06_dyn.inp").read_text())):
        case = parse_deck(deck).cases[0]
        seen.clear()
        e = estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca},
                     reynolds_per_m=deck_reynolds(case, None)[0])
        g, polar = seen[0]
        alpha = np.array(polar.alpha)
        k = rotary.suction_factor(alpha, np.array(polar.cl), np.array(polar.cd), polar.alpha_zero, g.wing.aspect,
                                  polar.cd0 or 0.0, polar.table)
        d = _dyn_blocks(text)[0]
        for j, a in enumerate(e.alphas_deg):
            assert k[int(np.argmin(np.abs(alpha - math.radians(a))))] == pytest.approx(d[156 + j], abs=0.01), a



@pytest.mark.parametrize("name", ["twist_wing", "twist_swept", "twist_forward"])
def test_the_suction_factor_takes_a_twisted_wings_polar(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """A twisted wing's polar as CDRAG gives it to SUBRYW (WING(1...)), with 4.1.5.2's twist terms: K within 0.015 of
    DUMP DYN(156...) at every α and Mach of the three twisted wings of datcom-runs/drag (without the terms 0.072 off
    on the swept one at α = −2°, where its lift is near zero)."""
    from app.aerodynamics import rotary

    seen = _recorded_wing_polars(monkeypatch)
    path = RUNS.parent / "drag" / f"{name}.out"
    e = estimate_run(path.with_suffix(".inp"))
    dyn = [b for b in dump_blocks(path, "DYN") if 156 in b]
    assert len(seen) == len(dyn) == len(e.machs)
    for (g, polar), d in zip(seen, dyn, strict=True):
        alpha = np.array(polar.alpha)
        k = rotary.suction_factor(alpha, np.array(polar.cl), np.array(polar.cd), polar.alpha_zero, g.wing.aspect,
                                  polar.cd0 or 0.0, polar.table)
        for j, a in enumerate(e.alphas_deg):
            assert k[int(np.argmin(np.abs(alpha - math.radians(a))))] == pytest.approx(d[156 + j], abs=0.015), a

def test_a_low_aspect_ratio_tail_alone_lifts_along_the_low_aspect_ratio_method() -> None:
    """canard-17's main wing (DATCOM's horizontal tail, exposed A = 2.7): the tail alone's lift along 4.1.3.3's
    method for a wing of low aspect ratio (its section's station of maximum thickness and the tail's incidence given
    to 4.1.3.4, as the wing's own takes them), whose slope grows 15 % over −2…8° in the program's HT(101...): its
    HT(21...) within 0.003 at every α (the straight line was 0.03 short at 8°), and the configuration's C_lp, which
    SUBHYW takes along it, within 1 % of the print at every α (12 % with the straight line)."""
    _tail_roll_against_dump("canard17_ht_dump", (0.44, 0.57), clp_rel=0.01, lift_abs=0.003)


def test_a_broken_straight_wings_side_force_per_lift_takes_its_inboard_sweep() -> None:
    """The B-737 (TYPE 1 with a break, inboard quarter chord 29°, the equivalent planform's 27.06°): SUBRYW's
    (C_Yp/C_L)_M, DUMP DYN(180) = 0.19106, is 7.1.2.1-9's at the inboard panel's sweep (A(64)); at the equivalent
    sweep it was 0.1666, 13 % short."""
    run = Path(__file__).parent / "data" / "datcom-runs" / "pitch" / "b737_dump.inp"
    d = dyn(run.with_suffix(".out").read_text())
    assert estimate_run(run).parts["CYp/CL_wing"][0] == pytest.approx(d[180], rel=1e-3)


@pytest.mark.parametrize(("run", "sweep"), (("citation_total_dump", 32.3), ("senecaii_total_dump", 39.8),
                                            ("citation_swapped_dump", 0.0)))
def test_the_ventral_fin_is_swept_as_the_program_sweeps_it(run: str, sweep: float) -> None:
    """Digital DATCOM sweeps the ventral fin by the vertical tail's SAVSI when $VTPLNF comes first in the deck, by
    0° (the unset value) when $VFPLNF does, never by the fin's own (the Citation II's 80°, the Seneca II's 66.5°):
    its DUMP AVF(106), run under latstat, is the sweep the estimate's reader gives the fin, and the notes name the
    deck's own. With it the Citation's C_nr is within 10 % of the print at every α of −2…8° in either order (it was
    16-25 % beyond it with the deck's sweep)."""
    from app.aerodynamics.reader import NamelistReader, ventral_fin

    path = LATSTAT / f"{run}.inp"
    case = parse_deck(path.read_text()).cases[0]
    text = path.with_suffix(".out").read_text()
    assert float(re.search(r"AVF\(106\)= *(\S+)", text).group(1)) == pytest.approx(sweep, abs=1e-6)  # type: ignore[union-attr]
    rd = NamelistReader(case.namelists, case.dim)
    fin = ventral_fin(rd, True)
    assert fin is not None and math.degrees(fin.sweep) == pytest.approx(sweep, abs=1e-9)
    own = case.namelists["VFPLNF"]["SAVSI"]
    assert any(n.startswith("ventral fin's sweep") and f"SAVSI = {own:g}°" in n for n in rd.notes), rd.notes
    if run.startswith("citation"):
        e, printed = estimate_run(path), printed_dynamic(text, -2)
        for a, ours in zip(e.alphas_deg, e.values["Cn_r"][0], strict=True):
            if -2.0 <= a <= 8.0:
                assert ours == pytest.approx(printed[a], rel=0.10), a
