"""DATCOM 4.4.1's downwash and wake dynamic pressure at the horizontal tail (app/aerodynamics/downwash.py) against
what Digital DATCOM printed in its dumps (tests/aerodynamics/data/datcom-runs/pitch/README.md): given the wing's
geometry and C_L table as the program holds them (its A, B, WING and WB arrays), the method reproduces the ε,
dε/dα and q_H/q it prints (DWSH(1…60)) and its vortex heights and spans (FACT(62…), FACT(82…))."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import pytest

from app.aerodynamics import DIM_METRES, estimate, estimate_longitudinal
from app.aerodynamics.downwash import Downwash, TailPlace, WakeWing, downwash, separates_at_leading_edge, table_value
from app.aerodynamics.pitch import wake_geometry
from app.aerodynamics.reader import NamelistReader
from app.configurations.deck import Case, parse_deck
from app.estimates.service import deck_reynolds
from tests.helpers.datcom_accuracy import RUNS, compare_print, read_text

DATA = Path(__file__).parent / "data" / "datcom-runs" / "pitch"
FT = DIM_METRES["FT"]


def _arrays(name: str) -> dict[str, dict[int, float]]:
    out: dict[str, dict[int, float]] = {}
    for array, index, value in re.findall(r"\b([A-Z]+)\(\s*(\d+)\)=\s*([-0-9.E+]+)", (DATA / name).read_text()):
        out.setdefault(array, {}).setdefault(int(index), float(value))
    return out


def _run(name: str, deck: dict[str, float], tail_semispan: float) -> tuple[dict[str, dict[int, float]], Downwash]:
    """The method on the program's own inputs: the exposed wing's A(3), A(7), A(16), A(27), the sweep A(40), tan Λ_LE
    A(62), α0 A(126), α_CLmax A(127), l₂ A(24), h_H A(12), x_LE,mac A(195), K_W(B) WB(2), C_D0 B(46), the schedule
    B(23…) and C_L table WING(21…); the deck's theoretical chords, semispan, dihedral and Δy."""
    v = _arrays(name)
    a, b = v["A"], v["B"]
    alphas = tuple(b[i] for i in range(23, 43) if b[i] != 1e-30)  # the schedule; 1E-30 marks an unused slot
    cl = tuple(v["WING"][21 + i] for i in range(len(alphas)))
    sweep = math.radians(a[40])
    wing = WakeWing(aspect=a[7], taper=a[27], area=a[3], mac=a[16], taper_theoretical=deck["ct"] / deck["cr"],
                    semispan=deck["s"], root_chord=deck["cr"], tip_chord=deck["ct"], sweep_c4=sweep, tan_le=a[62],
                    dihedral=math.radians(deck["dihedral"]), k_wb=v["WB"][2], x_le_mac=a[195],
                    leading_edge_separation=separates_at_leading_edge(sweep, deck["delta_y"]))
    got = downwash(wing, TailPlace(a[12], a[24], tail_semispan), deck["sref"], alphas, cl, a[126], a[127], b[46])
    return v, got


CASES = {
    # deck's $WGPLNF (CHRDR, CHRDTP, SSPN, DHDADI), $OPTINS SREF, the section's Δy (the Navion's NACA 64-618:
    # none given, far above every threshold), the tail's SSPN
    "navion_dump.out": ({"cr": 7.29, "ct": 3.73, "s": 16.70, "dihedral": 8.5, "sref": 184.0, "delta_y": 99.0}, 6.59),
    "ex3_dump.out": ({"cr": 1.16, "ct": 0.346, "s": 1.5, "dihedral": 0.0, "sref": 2.25, "delta_y": 1.3}, 0.67),
    # a tail wider than the vortex pair above α' = 4° (b_H/b_v to 2.1, 4.4.1-68B's parabola beyond its 1.5, ε 0 at
    # 10°) and the wing's α_CLmax 4.1° (A(127): its $WGSCHR gives no CLMAXL)
    "wbt22_dump.out": ({"cr": 3.399, "ct": 3.244, "s": 9.605, "dihedral": 0.0, "sref": 63.81, "delta_y": 2.43}, 4.0485),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_downwash_and_dynamic_pressure_against_datcom(name: str) -> None:
    deck, tail_semispan = CASES[name]
    v, got = _run(name, deck, tail_semispan)
    dwsh = v["DWSH"]
    tol = 5e-4 if name.startswith("wbt22") else 1e-4  # its ε bending at 6°…10°: the slopes' 4th digit
    for i, alpha in enumerate(got.alphas_deg):
        assert got.epsilon_deg[i] == pytest.approx(dwsh[21 + i], rel=1e-4, abs=1e-4), alpha
        assert got.gradient[i] == pytest.approx(dwsh[41 + i], rel=tol, abs=tol), alpha
        assert got.q_ratio[i] == pytest.approx(dwsh[1 + i], rel=1e-5), alpha
    if name.startswith("navion"):  # trailing-edge separation: the vortex's height and span as FACT holds them
        for i in range(len(got.alphas_deg)):
            assert got.vortex_distance[i] == pytest.approx(v["FACT"][62 + i], abs=1e-4)
            assert got.vortex_span[i] == pytest.approx(v["FACT"][82 + i], rel=1e-5)


def test_the_navion_tail_sits_above_the_wake_and_ex3s_in_it() -> None:
    """The program's q_H/q: 1 on the Navion in the linear range (its tail well above the wake), below 1 on
    example 3 at small α (its tail in the wing's plane)."""
    nav = _run("navion_dump.out", *CASES["navion_dump.out"])[1]
    ex3 = _run("ex3_dump.out", *CASES["ex3_dump.out"])[1]
    assert all(q == 1.0 for q in nav.q_ratio[:6])
    assert min(ex3.q_ratio[:3]) < 0.95


def test_table_slope_is_the_parabolas() -> None:
    """TBFUNX's reading of a table: on a parabola, its slope exactly; at the ends, the chord's slope."""
    xs, ys = (-2.0, 0.0, 1.0, 4.0), tuple(3.0 * x * x - x + 2.0 for x in (-2.0, 0.0, 1.0, 4.0))
    for x in (-1.0, 0.0, 0.5, 2.0):
        assert table_value(x, xs, ys)[1] == pytest.approx(6.0 * x - 1.0)
    assert table_value(-2.0, xs, ys)[1] == pytest.approx((ys[1] - ys[0]) / 2.0)
    assert table_value(4.0, xs, ys)[1] == pytest.approx((ys[3] - ys[2]) / 3.0)


def test_a_two_angle_schedule_gives_one_slope_over_it() -> None:
    """With two angles of attack the program's table reading takes the chord between them for both: ε grows
    with α, and dε/dα is the same at both, the chord's."""
    deck, tail_semispan = CASES["navion_dump.out"]
    v = _arrays("navion_dump.out")
    a = v["A"]
    wing = WakeWing(aspect=a[7], taper=a[27], area=a[3], mac=a[16], taper_theoretical=deck["ct"] / deck["cr"],
                    semispan=deck["s"], root_chord=deck["cr"], tip_chord=deck["ct"], sweep_c4=math.radians(a[40]),
                    tan_le=a[62], dihedral=math.radians(deck["dihedral"]), k_wb=v["WB"][2])
    got = downwash(wing, TailPlace(a[12], a[24], tail_semispan), deck["sref"], (0.0, 4.0), (0.30, 0.58), a[126])
    assert got.epsilon_deg[1] > got.epsilon_deg[0] > 0.0
    assert got.gradient[0] == got.gradient[1] == pytest.approx((got.epsilon_deg[1] - got.epsilon_deg[0]) / 4.0)
    assert got.q_ratio == (1.0, 1.0)  # no C_D0 given: no wake loss


def _deck_case(name: str) -> Case:
    return parse_deck((DATA / name).read_text()).cases[0]


def test_the_tail_is_placed_in_the_wing_chord_plane_as_the_program_places_it() -> None:
    """Generated deck wing-body-tail-25 (ALIW 1°, ALIH −2°, the tail a few inches above the wing's root chord):
    l₂ and h_H measured in the wing's chord plane, from its root chord's trailing edge to the quarter chord of the
    tail's exposed mean aerodynamic chord with the tail at its incidence, are DATCOM's A(24) and A(12); without
    the incidences h_H would be −0.11 ft against the program's 0.41 ft."""
    v = _arrays("wbt25_dump.out")
    case = _deck_case("wbt25_dump.inp")
    rd = NamelistReader(case.namelists, case.dim)
    wing, tail = rd.panel("WGPLNF", "XW", "ZW"), rd.panel("HTPLNF", "XH", "ZH")
    place = wake_geometry(wing, tail, 0.0, 1.0, None, (math.radians(1.0), math.radians(-2.0)))[1]
    assert place.l2 / FT == pytest.approx(v["A"][24], rel=2e-4)
    assert place.height / FT == pytest.approx(v["A"][12], rel=2e-3)
    flat = wake_geometry(wing, tail, 0.0, 1.0, None)[1]
    assert flat.height / FT == pytest.approx(-0.114, abs=1e-3)


def test_the_estimates_downwash_is_the_programs_on_wing_body_tail_25(monkeypatch: pytest.MonkeyPatch) -> None:
    """The estimate's downwash at the tail of deck wing-body-tail-25 (from its own wing lift along α) against what
    the program printed: DWASH works at the wing's chord-plane angle α + i_W (its B(23…)), and the NACA card's
    Δy of the 0006 section (1.56 % chord, below 4.4.1-68A's threshold at 41° of sweep) makes the flow separate at
    the leading edge, the vortex's drop taken from the mean aerodynamic chord's leading edge (FACT(62…)). ε within
    0.02°, dε/dα 1 %, q_H/q 0.002, the vortex's distance below the tail 0.01 ft."""
    v = _arrays("wbt25_dump.out")
    got: list[Downwash] = []

    def spy(*args: Any, **kwargs: Any) -> Downwash:
        got.append(downwash(*args, **kwargs))
        return got[-1]

    monkeypatch.setattr(estimate_longitudinal, "downwash", spy)
    case = _deck_case("wbt25_dump.inp")
    estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca},
             reynolds_per_m=deck_reynolds(case, None)[0])
    flow, dwsh = got[0], v["DWSH"]
    assert flow.alphas_deg == pytest.approx(tuple(v["B"][23 + i] for i in range(10)))  # α + i_W
    for i in range(6):  # α of −2…8°, where the estimate is compared (above it our wing's C_L departs more)
        assert flow.epsilon_deg[i] == pytest.approx(dwsh[21 + i], abs=0.02)
        assert flow.gradient[i] == pytest.approx(dwsh[41 + i], rel=0.01)
        assert flow.q_ratio[i] == pytest.approx(dwsh[1 + i], abs=2e-3)  # our wing C_D0 1.7 % below B(46)
        assert flow.vortex_distance[i] / FT == pytest.approx(v["FACT"][62 + i], abs=0.01)


def _estimated_flow(name: str, monkeypatch: pytest.MonkeyPatch) -> list[tuple[tuple[Any, ...], Downwash]]:
    """The downwash calls of the estimate of the deck ``name`` (its arguments and answers)."""
    got: list[tuple[tuple[Any, ...], Downwash]] = []

    def spy(*args: Any) -> Downwash:
        got.append((args, downwash(*args)))
        return got[-1][1]

    monkeypatch.setattr(estimate_longitudinal, "downwash", spy)
    case = _deck_case(name)
    estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca},
             reynolds_per_m=deck_reynolds(case, None)[0])
    return got


@pytest.mark.parametrize("name", ["wbt22_dump", "wbt25_dump"])
def test_the_downwashs_stall_angle_is_the_programs_at_mach_zero(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """4.4.1-66's α_CLmax as DWASH takes it (A(127), from CLMCH0 at M = 0), from the wing's zero lift (A(126)):
    wing-body-tail-22's straight wing with $WGSCHR and no CLMAXL, whose unset low-speed c_lmax leaves 4.1.3.4's
    Δα_CLmax alone (2.67°); wing-body-tail-25's wing of low aspect ratio, 4.1.3.4's low-aspect-ratio angle
    (24.6°)."""
    v = _arrays(f"{name}.out")
    args = _estimated_flow(f"{name}.inp", monkeypatch)[0][0]
    alpha_zero, stall = args[5], args[6]
    assert stall - alpha_zero == pytest.approx(v["A"][127] - v["A"][126], abs=0.01)


def test_the_first_alphas_pitch_slope_takes_the_tails_own_local_slope() -> None:
    """At the schedule's first α Digital DATCOM's wing-body-tail C_mα is WBTAIL's build-up, the tail's lift slope
    there its CLAH(1): for a tail of low aspect ratio the local slope of its own lift along α at that α (8 % above
    its linear slope on wing-body-tail-25), as the 7.4.1.x terms take it. The estimate's C_mα at −2° against the
    program's print, at each of the deck's three Mach numbers: within 3 % (9 % with the linear slope)."""
    inp = RUNS / "wing-body-tail" / "wing-body-tail-25.inp"
    points = [p for r in compare_print("wing-body-tail", inp.stem, read_text(inp.with_suffix(".out")), inp.read_text())
              for p in r.points if p.name == "Cm_alpha" and p.alpha_deg == -2.0]
    assert len(points) == 3
    for p in points:
        assert abs(p.error) < 0.03, p
