"""Cranked planforms (TYPE=3; app/aerodynamics/planform.py ``cranked_lift``, drag.py ``cranked_suction``,
``cranked_span_efficiency``, ``cranked_drag_increment``): 4.1.3.3's lift and 4.1.5.2's drag due to lift of a cranked
wing as Digital DATCOM computes them, against what the program printed: the DUMP CASE of the generated deck wing-01
(tests/aerodynamics/data/datcom-runs/latstat/wing01_cranked_dump.out, README there), the kept prints of the
generated wing and wing-body decks, and wing-14's print, whose C_L the program builds on its break angle of figure
4.1.3.3-57 carried far past the figure."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from app.aerodynamics import methods as m
from app.aerodynamics.planform import Panel, cranked_break, cranked_lift, cranked_methods_apply
from app.aerodynamics.section_shapes import section_shape
from app.aerodynamics.wing_drag import cranked_drag_increment, cranked_span_efficiency, cranked_suction
from app.units import FT, RAD_TO_DEG
from tests.helpers.kept_runs import deck_wing, dump_blocks, estimate_run, printed_column

RUNS = Path(__file__).parent / "data" / "datcom-runs"
DUMP = RUNS / "latstat" / "wing01_cranked_dump.out"


def test_the_break_is_figure_57_carried_along_its_parabola() -> None:
    """Figure 4.1.3.3-57 at cot Λ_LE,i: on the figure (wing-20, Λ_LE,i = 47.78°: 5.76°) and beyond it as TBFUNX
    continues it, along the parabola through its last three points (wing-01, 32.03°: 0.22°; wing-14, 12.67°: −73°);
    an inboard panel not swept back has none."""
    breaks = {name: cranked_break(deck_wing(RUNS / "wing" / f"{name}.inp")[0].exposed())
              for name in ("wing-01", "wing-14", "wing-20")}
    cot = 1.0 / math.tan(math.radians(47.78))
    assert breaks["wing-20"] == pytest.approx(5.8 + (cot - 0.9) / 0.1 * (5.3 - 5.8), rel=1e-9)
    t = 1.0 / math.tan(math.radians(32.03)) - 1.0
    parabola = 5.3 + t * (5.3 - 5.8) / 0.1 + t * (t + 0.1) * (5.3 - 2 * 5.8 + 6.2) / (2 * 0.01)
    assert breaks["wing-01"] == pytest.approx(parabola, rel=1e-6)
    assert breaks["wing-01"] == pytest.approx(0.2176, abs=1e-3)
    assert breaks["wing-14"] < -70.0
    straight = Panel(2.0, 1.0, 5.0, 5.0, 0.0, 0.0)
    with pytest.raises(ValueError):
        cranked_break(straight)


def test_the_cranked_lift_is_datcoms() -> None:
    """4.1.3.3's cranked-wing lift (LIFTCF): wing-01's C_L at each α of −2…8° (the wing at α + ALIW = α + 2°; the
    section's zero lift not used) from DATCOM's own 4.1.3.2 slope WING(101), against WING(21)…WING(31) to 1e-4 at
    each of its three Mach numbers: straight to the break at 0.22°, then figure 4.1.3.3-56's curve."""
    wing, namelists = deck_wing(DUMP.with_suffix(".inp"))
    schedule = np.array(namelists["FLTCON"]["ALSCHD"])  # type: ignore[arg-type]
    for block, mach in zip(dump_blocks(DUMP, "WING"), (0.29, 0.34, 0.48), strict=True):
        lift = cranked_lift(wing.exposed(), m.prandtl_glauert_beta(mach), block[101] * RAD_TO_DEG,
                            np.radians(schedule + 2.0))
        for j, cl in enumerate(lift):
            assert cl == pytest.approx(block[21 + j], rel=1e-4, abs=1e-7), (mach, schedule[j])


def test_the_program_builds_wing_14s_lift_on_its_negative_break() -> None:
    """wing-14's printed C_L of 8.684 at α = −2° (the wing at zero angle, a symmetric section) is the method's own
    number: the straight line to the break at −73° and figure 4.1.3.3-56's curve continued down to it, from the
    printed first C_Lα (DATCOM prints 4.1.3.2's slope there). The estimate does not take it: it keeps the
    straight-tapered equivalent's linear lift (nil at zero angle), noted."""
    path = RUNS / "wing" / "wing-14"
    wing, _ = deck_wing(path.with_suffix(".inp"))
    assert not cranked_methods_apply(wing)
    cla, cl = printed_column(path.with_suffix(".out"), "CLA"), printed_column(path.with_suffix(".out"), "CL")
    alphas = sorted(a for (_, a) in cl)
    lift = cranked_lift(wing.exposed(), m.prandtl_glauert_beta(0.42), cla[(0.42, -2.0)], np.radians(np.array(alphas)
                                                                                                      + 2.0))
    for a, ours in zip(alphas, lift, strict=True):
        assert ours == pytest.approx(cl[(0.42, a)], abs=2e-3), a
    e = estimate_run(path.with_suffix(".inp"))
    assert abs(e.values["CL"][0][e.alphas_deg.index(-2.0)]) < 1e-9
    assert any("break at -73°" in n for n in e.notes)


def test_the_cranked_drag_due_to_lift_is_datcoms() -> None:
    """4.1.5.2 as CDRAG takes a cranked wing: wing-01's drag due to lift WING(j) − WING(1) (its C_L is nil at the
    first α) at each α and Mach to 2e-6, from its C_L WING(21...) and slope WING(101): C_L²/(π A e) with e of R',
    the two panels' suction parameters (each at its own MAC's leading-edge Reynolds number, A(129) per foot), and
    figure 4.1.5.2-54's increment; A(7) the aspect ratio."""
    wing, _ = deck_wing(DUMP.with_suffix(".inp"))
    e = wing.exposed()
    radius = section_shape("23018").le_radius  # type: ignore[union-attr]
    for a, block, mach in zip(dump_blocks(DUMP, "A")[::2], dump_blocks(DUMP, "WING"), (0.29, 0.34, 0.48), strict=False):
        assert e.aspect == pytest.approx(a[7], rel=2e-5)
        suction = cranked_suction(e, mach, a[129] / FT, (radius, radius))
        efficiency = cranked_span_efficiency(block[101] * RAD_TO_DEG * a[4] * FT ** 2 / e.area * 129.5 / a[4],
                                             e.aspect, suction)
        lift = np.array([block[21 + j] for j in range(11)]) * 129.5 * FT ** 2 / e.area
        drag = (lift ** 2 / (math.pi * e.aspect * efficiency) + cranked_drag_increment(lift, e.aspect)) \
            * e.area / (129.5 * FT ** 2)
        for j in range(11):
            assert drag[j] == pytest.approx(block[1 + j] - block[1], abs=2e-6), (mach, j)


@pytest.mark.parametrize("name", ["wing-01", "wing-20"])
def test_a_generated_cranked_wing_is_datcoms(name: str) -> None:
    """The generated cranked wings alone at each printed Mach and α of −2…8°: C_L within 0.001 (printed to three
    digits), C_Lα and C_lβ within 0.5 % (the local slope of the cranked lift, DATCOM's first point its 4.1.3.2
    slope), C_lp within 2 % (its lift-slope ratio from the C_L table, SUBRYW's), C_lr within 1 %, the drag due to
    lift (C_D over its value at zero lift, α = −2°) within 5 % or 0.001 (C_D printed to three digits; the C_D0 is
    the house's skin friction, 5-14 % under the program's here)."""
    path = RUNS / "wing" / name
    e = estimate_run(path.with_suffix(".inp"))
    out = path.with_suffix(".out")
    for column, key, tol in (("CL", "CL", {"abs": 1e-3}), ("CLA", "CL_alpha", {"rel": 0.005}),
                             ("CLB", "Cl_beta", {"rel": 0.005}), ("CLP", "Cl_p", {"rel": 0.02}),
                             ("CLR", "Cl_r", {"rel": 0.01})):
        for (mach, alpha), value in printed_column(out, column).items():
            if -2.0 <= alpha <= 8.0 and abs(value) > 1e-9:
                ours = e.values[key][e.machs.index(mach)][e.alphas_deg.index(alpha)]
                assert ours == pytest.approx(value, **tol), (column, mach, alpha)
    drag = printed_column(out, "CD")
    for (mach, alpha), value in drag.items():  # the drag due to lift: over the C_D at α = −2° (zero lift)
        if -2.0 <= alpha <= 8.0:
            row = e.values["CD"][e.machs.index(mach)]
            ours = row[e.alphas_deg.index(alpha)] - row[e.alphas_deg.index(-2.0)]
            assert ours == pytest.approx(value - drag[(mach, -2.0)], rel=0.05, abs=1e-3), (mach, alpha)


def test_a_cranked_wing_on_a_body_lifts_and_rolls_as_datcom_prints() -> None:
    """The generated wing-body-06 (inboard panel swept 64.67°, 7.2° of dihedral): C_L within 0.032 (an offset of
    0.015-0.03 that is there at zero lift already: a body or carry-over term not found) and C_lp within
    5 % at each α of −2…8° and Mach (the rotary derivatives on the inboard panel's quarter-chord sweep, 59.4°, as
    SUBRYW takes WTGEOM's A(64), and on the cranked wing's polar over the α schedule)."""
    path = RUNS / "wing-body" / "wing-body-06"
    e = estimate_run(path.with_suffix(".inp"))
    out = path.with_suffix(".out")
    for column, key, tol in (("CL", "CL", {"abs": 0.032}), ("CLP", "Cl_p", {"rel": 0.05})):
        for (mach, alpha), value in printed_column(out, column).items():
            if -2.0 <= alpha <= 8.0:
                ours = e.values[key][e.machs.index(mach)][e.alphas_deg.index(alpha)]
                assert ours == pytest.approx(value, **tol), (column, mach, alpha)
