"""The wing-body's moment along α (app/aerodynamics/estimate_moment.py) against Digital DATCOM's Navion
(tests/aerodynamics/data/datcom-runs/pitch/README.md): the wing alone's drag polar whose axial force WBCM adds at the
wing's height is CDRAG's WING(1...) (on a body its lift and slope times K_W(B)), and with it the wing-body's C_mα is
the one the build-up prints at each α."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from app.aerodynamics.estimate_drag import wing_zero_lift_drag
from app.aerodynamics.estimate_layout import layout
from app.aerodynamics.estimate_moment import wing_polar
from app.aerodynamics.reader import NamelistReader
from app.configurations.deck import parse_deck
from tests.helpers.datcom_accuracy import _reynolds
from tests.helpers.kept_runs import dump_blocks, estimate_run

DATA = Path(__file__).parent / "data" / "datcom-runs" / "pitch"


@pytest.mark.parametrize("name", ["navion_dump", "wbt11_dump", "canard06_dump"])
def test_the_wing_polar_is_cdrags_on_the_body(name: str) -> None:
    """At DATCOM's own wing C_L (WING(21...)) and α the polar gives its C_D (WING(1...)), a canard's too: C_D0 with
    R_LS (B(46)) and C_L²/(π A e) with the lift and its slope times K_W(B) (the Navion's 0.0893 C_L² on S, 0.074
    without K_W(B))."""
    case = parse_deck((DATA / f"{name}.inp").read_text()).cases[0]
    naca = {c.surface: c.designation for c in case.naca}
    mach = float(case.namelists["FLTCON"]["MACH"] if not isinstance(case.namelists["FLTCON"]["MACH"], tuple)
                 else case.namelists["FLTCON"]["MACH"][0])  # type: ignore[arg-type]
    rd = NamelistReader(case.namelists, case.dim)
    cfg = layout(rd, (mach,), naca)
    given = _reynolds(case, (mach,))  # the deck's RNNUB where it has one, else its altitude's
    per_metre = None if given is None else given[0]
    cd0 = wing_zero_lift_drag(rd, cfg, mach, naca, per_metre, correlated=True)
    assert cd0 is not None
    polar = wing_polar(rd, cfg, 0, mach, naca, per_metre, cd0[1]["CD0_W"])
    wing = dump_blocks(DATA / f"{name}.out", "WING")[0]
    alphas = np.radians(np.asarray(case.namelists["FLTCON"]["ALSCHD"], dtype=float))
    lift = np.array([wing[21 + j] for j in range(len(alphas))])
    drag = [wing[1 + j] for j in range(len(alphas))]
    assert len(drag) >= 9
    assert polar(lift, alphas).tolist() == pytest.approx(drag, rel=0.01)


def _printed_slopes(text: str, configuration: str) -> dict[float, float]:
    """α [deg] → CMA [1/rad] of the build-up's table of ``configuration`` (a print with DERIV RAD)."""
    part = text.split(f"{configuration}\n")[1].split("\n1")[0]
    rows = [line.split() for line in part.splitlines()]
    return {float(r[0]): float(r[8]) for r in rows if len(r) >= 9 and re.fullmatch(r"-?\d+\.\d", r[0])
            and r[8] != "NA"}


@pytest.mark.parametrize(("tails", "configuration", "tolerance"),
                         [(("HTPLNF", "VTPLNF"), "WING-BODY CONFIGURATION", 0.005),
                          ((), "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL CONFIGURATION", 0.015)])
def test_the_navions_moment_slope_along_alpha_as_its_build_up_prints(tmp_path: Path, tails: tuple[str, ...],
                                                                     configuration: str, tolerance: float) -> None:
    """The Navion's wing-body (its BUILD deck without the tails) and the whole configuration: C_mα at each printed α
    of −2…8° within 0.5 % of the wing-body's table (+2…+5 % with the polar's drag due to lift without K_W(B)), and
    within 1.5 % of the whole configuration's; at its first α, −2°, where WBTAIL's own sum is printed, not the local
    slope, within 0.6 % (+4.2 % with the wing-body's local slope there, +1.1 % without the tail's drag terms)."""
    text = (DATA / "navion_build.inp").read_text()
    for namelist in tails:
        text = re.sub(r"\s\$" + namelist + r".*?\$", "", text, flags=re.S)
    deck = tmp_path / "navion.inp"
    deck.write_text(text)
    e = estimate_run(deck)
    printed = _printed_slopes((DATA / "navion_build.out").read_text(), configuration)
    checked = 0
    for j, a in enumerate(e.alphas_deg):
        if -2.0 <= a <= 8.0 and a in printed:
            first = a == e.alphas_deg[0] and not tails
            assert e.values["Cm_alpha"][0][j] == pytest.approx(printed[a], rel=0.006 if first else tolerance), a
            checked += 1
    assert checked == 6 and math.isfinite(printed[-2.0])
