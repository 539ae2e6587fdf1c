"""A wing alone's C_nβ and C_Yβ as Digital DATCOM prints them (5.1.3.1 and 5.1.1.1 as SUBLAT codes them, datcom.f
lines 28830-28871; the estimate's app/aerodynamics/lateral.py): C_L² (C_nβ/C_L²) along the wing's own C_L, with
|tan Λ_c/4| and |sin Λ_c/4| and x̄ = C_m/C_N/CBARR at each α; C_Yβ on C_L,0 C_L, C_L,0 the wing's lift at Mach 0
(CLMCH0); against the printed C_nβ and C_Yβ of the kept prints."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.aerodynamics.estimate import estimate
from app.configurations.deck import parse_deck
from app.formats import datcom
from app.units import RAD_TO_DEG
from tests.helpers.datcom import cases, printed
from tests.helpers.datcom_accuracy import _reynolds

RUNS = Path(__file__).parent / "data" / "datcom-runs" / "wing"


def _printed_cnb(path: Path, column: str = "CNB") -> dict[tuple[float, float], float]:
    out = {}
    for b in datcom.parse(path.read_text()).blocks:
        for a, v in zip(b.table.alpha_deg, b.table.columns.get(column, ()), strict=False):
            if v is not None:
                out[(round(b.condition.mach, 4), a)] = v * RAD_TO_DEG
    return out


@pytest.mark.parametrize(("name", "rel"), [("wing-07", 0.01), ("wing-01", 0.03), ("wing-04", 0.01)])
def test_a_generated_wing_alones_yawing_moment_is_datcoms(name: str, rel: float) -> None:
    """wing-07 (its quarter chord swept forward 5.5°, taken as swept back), wing-01 (cranked) and wing-04 (double
    delta), along their own C_L: C_nβ within 1-3 % at each printed Mach and α of 0…8°."""
    case = parse_deck((RUNS / f"{name}.inp").read_text()).cases[0]
    raw = case.namelists["FLTCON"]["MACH"]
    machs = tuple(float(x) for x in (raw if isinstance(raw, tuple) else (raw,)))  # type: ignore[arg-type]
    e = estimate(case.namelists, case.dim, machs=machs, naca={c.surface: c.designation for c in case.naca},
                 reynolds_per_m=_reynolds(case, machs))
    for (mach, alpha), value in _printed_cnb(RUNS / f"{name}.out").items():
        if 0.0 <= alpha <= 8.0 and abs(value) > 1e-4:
            ours = e.values["Cn_beta"][e.machs.index(mach)][e.alphas_deg.index(alpha)]
            assert ours == pytest.approx(value, rel=rel), (mach, alpha)


@pytest.mark.parametrize("index", [1, 2])
def test_example_2s_cranked_and_double_delta_wings_yaw_as_printed(index: int) -> None:
    """Example 2's exposed cranked and double-delta wings at Mach 0.6 (CBARR 2.46 ft, so that the program's x̄ =
    C_m/C_N/CBARR is well under its C_m/C_N): C_nβ within 2 % at each α of −4…8°."""
    c = cases("ex2")[index]
    e = estimate(c.namelists, c.dim, machs=(0.6,))
    cnb = printed("ex2", c.caseid or "", "WING ALONE", 0.6, "CNB")
    for alpha in (-4.0, 2.0, 4.0, 8.0):
        assert e.values["Cn_beta"][0][e.alphas_deg.index(alpha)] == pytest.approx(cnb[alpha], rel=0.02), alpha


@pytest.mark.parametrize("name", ["wing-01", "wing-04", "wing-16", "wing-17", "wing-20"])
def test_a_cranked_or_double_delta_wing_alones_side_force_is_datcoms(name: str) -> None:
    """5.1.1.1's C_Yβ of the generated cranked and double-delta wings alone, K_M (6 tan Λ sin Λ/(πA (A + 4 cos Λ)))
    C_L,0 C_L with C_L,0 their planform lift at β = 1 on the first Mach number's section slope (wing-16's second
    Mach number, 0.59, included): within 0.5 % at each printed Mach and α of 0…8°."""
    case = parse_deck((RUNS / f"{name}.inp").read_text()).cases[0]
    raw = case.namelists["FLTCON"]["MACH"]
    machs = tuple(float(x) for x in (raw if isinstance(raw, tuple) else (raw,)))  # type: ignore[arg-type]
    e = estimate(case.namelists, case.dim, machs=machs, naca={c.surface: c.designation for c in case.naca},
                 reynolds_per_m=_reynolds(case, machs))
    for (mach, alpha), value in _printed_cnb(RUNS / f"{name}.out", "CYB").items():
        if 0.0 <= alpha <= 8.0 and abs(value) > 5e-4:
            ours = e.values["CY_beta"][e.machs.index(mach)][e.alphas_deg.index(alpha)]
            assert ours == pytest.approx(value, rel=0.005), (mach, alpha)
