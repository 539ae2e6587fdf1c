"""Double-delta planforms (TYPE=2; app/aerodynamics/planform.py ``double_delta_lift``, drag.py ``double_delta_drag``):
the lift of 4.1.3.3's double-delta method and the drag due to lift Digital DATCOM takes for one, against what the
program printed: the DUMP A and DUMP WING of the generated deck wing-body-09
(tests/aerodynamics/data/datcom-runs/planform/wing-body-09-dump.out, README there), example 2's EXPOSED DOUBLE DELTA
WING, and the kept prints of the generated wing and wing-body decks."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from app.aerodynamics import methods as m
from app.aerodynamics.estimate import estimate
from app.aerodynamics.planform import double_delta_lift
from app.aerodynamics.wing_drag import double_delta_drag
from app.units import FT, RAD_TO_DEG
from tests.helpers.datcom import cases, printed
from tests.helpers.kept_runs import deck_wing, dump_blocks, estimate_run, printed_column

RUNS = Path(__file__).parent / "data" / "datcom-runs"


DUMP = RUNS / "planform" / "wing-body-09-dump.out"


def test_the_double_deltas_inboard_panel_is_datcoms() -> None:
    """What the method takes of the planform, as WTGEOM's DUMP A prints it for wing-body-09's exposed wing: the
    inboard panel's exposed span A(23), its aspect ratio A(5) = 4 A(23)/(c_r + c_b), its tan Λ_LE A(62), the body
    side's chord A(10), the exposed area A(3) and aspect ratio A(7)."""
    a = dump_blocks(DUMP, "A")[0]
    wing, _ = deck_wing(RUNS / "planform" / "wing-body-09-dump.inp")
    e = wing.exposed()
    assert wing.planform_type == 2 and e.crank is not None
    got = {23: e.crank.y / FT, 5: 4.0 * e.crank.y / (e.root_chord + e.crank.chord), 62: e.panel_tan_sweeps(0.0)[0],
           10: e.root_chord / FT, 3: e.area / FT ** 2, 7: e.aspect}
    for index, value in got.items():
        assert value == pytest.approx(a[index], rel=2e-5), index


@pytest.mark.parametrize(("block", "mach"), [(0, 0.13), (1, 0.4)])
def test_the_double_delta_lift_is_datcoms(block: int, mach: float) -> None:
    """4.1.3.3's double-delta lift (LIFTCF): the exposed wing's C_L at each α of wing-body-09's schedule (−2…8°,
    the wing at α + ALIW = α + 1°) from DATCOM's own 4.1.3.2 slope WING(101), against WING(21)…WING(31) to 1e-4
    (figure 4.1.3.3-56's solid curves at β tan Λ_LE,i = 1.45, odd in α); and the estimate's 4.1.3.2 slope of the
    exposed panels against WING(101) within 0.5 %."""
    wing_dump = dump_blocks(DUMP, "WING")[block]
    wing, namelists = deck_wing(RUNS / "planform" / "wing-body-09-dump.inp")
    schedule = np.array(namelists["FLTCON"]["ALSCHD"])  # type: ignore[arg-type]
    slope = wing_dump[101] * RAD_TO_DEG  # [1/rad] on SREF
    lift = double_delta_lift(wing.exposed(), m.prandtl_glauert_beta(mach), slope, np.radians(schedule + 1.0))
    for j, cl in enumerate(lift):
        assert cl == pytest.approx(wing_dump[21 + j], rel=1e-4, abs=1e-7), schedule[j]
    ours = estimate_run(RUNS / "planform" / "wing-body-09-dump.inp").parts["CLa_W_exposed"][block]
    assert ours == pytest.approx(slope, rel=0.005)


def test_a_double_delta_wing_alone_lifts_and_drags_as_datcom_prints() -> None:
    """Example 2's EXPOSED DOUBLE DELTA WING at Mach 0.6 (ALIW = 2°): C_L at each printed α of −6…8° to the printed
    digits and C_Lα within 0.5 % (the local slope of that curve; at −6° 4.1.3.2's own, as DATCOM prints it); the
    curve odd about the wing's zero angle (α = −2°)."""
    c = cases("ex2")[2]
    e = estimate(c.namelists, c.dim, machs=(0.6,))
    label, config = c.caseid or "", "WING ALONE"
    cl, cla = printed("ex2", label, config, 0.6, "CL"), printed("ex2", label, config, 0.6, "CLA")
    for alpha in (-6.0, -4.0, -2.0, 0.0, 2.0, 4.0, 8.0):
        j = e.alphas_deg.index(alpha)
        assert e.values["CL"][0][j] == pytest.approx(cl[alpha], abs=6e-4), alpha
        assert e.values["CL_alpha"][0][j] == pytest.approx(cla[alpha], rel=0.005), alpha
    assert e.values["CL"][0][e.alphas_deg.index(-6.0)] == pytest.approx(-e.values["CL"][0][e.alphas_deg.index(2.0)])


def test_a_generated_double_delta_wing_is_datcoms() -> None:
    """The generated wing-04 (NACA 23018, ALIW = 2°: the section's zero lift is not used, the lift is nil at
    α = −2°) at Mach 0.27 and 0.3: C_L to the printed digits and C_Lα within 0.5 % at each α of −2…8°, and C_D
    = C_D0 + 0.95 C_L tan(α + 2°) within 5 % or the print's last digit (its C_D0 with R_LS, CDRAG's D(20) =
    0.0075126 at Mach 0.27, is printed 0.008)."""
    path = RUNS / "wing" / "wing-04"
    e = estimate_run(path.with_suffix(".inp"))
    out = path.with_suffix(".out")
    for column, name, tol in (("CL", "CL", {"abs": 6e-4}), ("CLA", "CL_alpha", {"rel": 0.005}),
                              ("CD", "CD", {"rel": 0.05, "abs": 5e-4})):
        for (mach, alpha), value in printed_column(out, column).items():
            if -2.0 <= alpha <= 8.0:
                ours = e.values[name][e.machs.index(mach)][e.alphas_deg.index(alpha)]
                assert ours == pytest.approx(value, **tol), (column, mach, alpha)


def test_the_double_delta_drag_due_to_lift_is_datcoms_form() -> None:
    """CDRAG's drag due to lift of a double delta, 0.95 C_L tan α: nil at zero angle, even in α with an odd C_L."""
    alphas = np.radians([-4.0, 0.0, 4.0])
    lift = np.array([-0.2, 0.0, 0.2])
    drag = double_delta_drag(lift, alphas)
    assert drag[1] == 0.0 and drag[0] == pytest.approx(drag[2])
    assert drag[2] == pytest.approx(0.95 * 0.2 * math.tan(math.radians(4.0)))


def test_a_double_delta_on_a_body_lifts_as_datcom_prints() -> None:
    """The generated wing-body-10 (its print keeps DUMP WB): the wing-body's C_L within 0.003 and C_Lα within 2 % at
    each α of −6…8° at Mach 0.23 and 0.51 (K_W(B) + K_B(W) times the exposed wing's double-delta lift with the body
    alone's, the slope at every α, the first too, that of the wing-body's C_L table as WBAERO takes it); at the
    first α, whose one-sided slope sets 0.5 % less K_W(B) + K_B(W) (slender-body theory's 1.295 against the
    program's table's 1.301, figures 4.3.1.2-10A/B in WBLIFT) against the difference of its α's lift to the next two's,
    within 3.5 %."""
    path = RUNS / "wing-body" / "wing-body-10"
    e = estimate_run(path.with_suffix(".inp"))
    out = path.with_suffix(".out")
    for column, name in (("CL", "CL"), ("CLA", "CL_alpha")):
        for (mach, alpha), value in printed_column(out, column).items():
            if -6.0 <= alpha <= 8.0:
                tol = {"abs": 0.003} if name == "CL" else {"rel": 0.035 if alpha == -6.0 else 0.02}
                ours = e.values[name][e.machs.index(mach)][e.alphas_deg.index(alpha)]
                assert ours == pytest.approx(value, **tol), (column, mach, alpha)
