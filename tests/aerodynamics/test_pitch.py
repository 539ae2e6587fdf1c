"""The pitch-rate terms of the wing and the body (app/aerodynamics/methods.py: wing_pitch_damping,
body_pitch_terms) against Digital DATCOM's Navion (tests/aerodynamics/data/datcom-runs/pitch/README.md): given the
quantities the program holds (its dumps), the equations give the C_mq of the wing and the C_Lq, C_mq, C_Lα̇, C_mα̇
of the body it prints in its build-up, and the wing-body's C_Lq and C_mq are 7.3.1's sums of them."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from app.aerodynamics import methods as m
from app.aerodynamics.pitch import first_alpha_wing_body_slope
from tests.helpers.kept_runs import dump_blocks

DATA = Path(__file__).parent / "data" / "datcom-runs" / "pitch"
RAD = 180.0 / math.pi
# the Navion's deck: $OPTINS SREF, CBARR; $SYNTHS XCG; $FLTCON MACH; $BODY X, S
SREF, CBAR, XCG, MACH = 184.0, 5.7, 8.03, 0.158
X = (0.0, 0.314, 0.666, 2.352, 4.077, 5.449, 6.115, 6.939, 7.644, 8.311, 9.840, 11.055, 12.505, 14.191, 17.327, 20.503,
     23.639, 27.755)
S = (3.765, 6.422, 7.433, 9.992, 12.799, 13.815, 15.802, 17.685, 18.552, 18.823, 18.384, 17.130, 14.969, 10.887, 6.881,
     3.904, 2.163, 0.125)


def _dumps() -> dict[str, dict[int, float]]:
    out: dict[str, dict[int, float]] = {}
    text = (DATA / "navion_dump.out").read_text()
    for array, index, value in re.findall(r"\b([A-Z]+)\(\s*(\d+)\)=\s*([-0-9.E+]+)", text):
        out.setdefault(array, {}).setdefault(int(index), float(value))
    return out


def _printed(configuration: str) -> list[float]:
    """The first row (α = −2°) of the build-up's DYNAMIC DERIVATIVES table of ``configuration``: CLQ, CMQ, CLAD,
    CMAD (per radian; None where it prints NDM)."""
    lines = (DATA / "navion_build.out").read_text().splitlines()
    for i, line in enumerate(lines):
        if line.strip() == configuration and "DYNAMIC DERIVATIVES" in lines[i - 1]:
            row = next(s for s in lines[i:] if s.strip().startswith("-2.00"))
            return [float(v) if v != "NDM" else math.nan for v in row.split()[1:5]]
    raise AssertionError(configuration)


def test_wing_pitch_damping_against_datcom() -> None:
    """7.1.1.2 on the exposed panels: DATCOM's A(7), Λ A(40), x̄ = −DYN(21) c̄/c̄_e, the section slope WGIN(21) β,
    referred to S and c̄ by (S_e/S)(c̄_e/c̄)² (A(3), A(16)): DYN(2) and the wing's printed C_mq."""
    v = _dumps()
    a = v["A"]
    x_bar = -v["DYN"][21] * CBAR / a[16]
    slope = v["WGIN"][21] * RAD * m.prandtl_glauert_beta(MACH)
    got = m.wing_pitch_damping(slope, a[7], math.radians(a[40]), x_bar, MACH) * a[3] / SREF * (a[16] / CBAR) ** 2
    assert got == pytest.approx(v["DYN"][2] * RAD, rel=1e-4)
    assert got == pytest.approx(_printed("WING ALONE CONFIGURATION")[1], rel=1e-3)


def test_wing_pitch_damping_mach_factor() -> None:
    """Unswept, the compressibility factor is (3/B)/3 = 1/β: the damping grows as 1/√(1 − M²) above M = 0.2, and
    is continuous there to within that factor."""
    low = m.wing_pitch_damping(6.0, 6.0, 0.0, -0.1, 0.2)
    assert m.wing_pitch_damping(6.0, 6.0, 0.0, -0.1, 0.5) == pytest.approx(low / math.sqrt(1.0 - 0.25))


def test_body_pitch_terms_against_datcom() -> None:
    """7.2.1.1-7.2.1.3 with the body's C_Lα, C_mα the program holds (BODY(101), BODY(121), per degree), its
    largest and base sections (BD(56), BD(57) before the 0.3 S_max floor) and the deck's stations: the body
    alone's printed C_Lq, C_mq, C_Lα̇, C_mα̇."""
    v = _dumps()
    volume = sum(0.5 * (X[j] - X[j - 1]) * (S[j] + S[j - 1]) for j in range(1, len(X)))
    first = sum(0.5 * (X[j] - X[j - 1]) * (S[j] * X[j] + S[j - 1] * X[j - 1]) for j in range(1, len(X)))
    got = m.body_pitch_terms(v["BODY"][101] * RAD, v["BODY"][121] * RAD, X[-1], XCG, volume, first / volume,
                             v["BD"][56], S[-1], SREF, CBAR)
    assert v["BD"][57] == pytest.approx(0.3 * v["BD"][56])  # the base (0.125 ft²) below the floor
    for ours, printed in zip(got, _printed("DATCOM BODY ALONE CONFIGURATION"), strict=True):
        assert ours == pytest.approx(printed, rel=2e-3)


def test_wing_body_pitch_terms_are_the_sums_datcom_prints() -> None:
    """7.3.1.1 and 7.3.1.3 (DNPAWB): (K_W(B) + K_B(W)) times the wing's, plus the body's (K from WB(2), WB(3))."""
    v = _dumps()
    k = v["WB"][2] + v["WB"][3]
    wing, body, wing_body = (_printed(c) for c in ("WING ALONE CONFIGURATION", "DATCOM BODY ALONE CONFIGURATION",
                                                   "WING-BODY CONFIGURATION"))
    for j in (0, 1):
        assert k * wing[j] + body[j] == pytest.approx(wing_body[j], rel=2e-3)


@pytest.mark.parametrize(("name", "c_bar"), [("navion_wbt_dump", CBAR), ("wbt16_dump", 18.81)])
def test_the_first_alphas_wing_body_share_is_wbtails(name: str, c_bar: float) -> None:
    """At the case's first α the printed C_mα of the whole configuration, BWH(121), is WBTAIL's sum of the wing-body's
    share and the tail's WBT(88): given the wing-body's C_Lα, C_mα, C_L, C_D and dC_D/dα there (BW(101), BW(121),
    BW(21), BW(1), BD(95), per degree) and the wing's height BD(70) (the Navion's z_W − z_cg; wing-body-tail-16's
    with its 2° of incidence), ``first_alpha_wing_body_slope`` is that share (0.306 per rad on the Navion, whose
    wing-body alone prints 0.3275)."""
    out = DATA / f"{name}.out"
    bw, bd, bwh, wbt = (dump_blocks(out, a)[-1] for a in ("BW", "BD", "BWH", "WBT"))
    alpha = math.radians(-2.0)  # both schedules' first
    share = first_alpha_wing_body_slope(alpha, bw[121] * RAD, bw[101] * RAD, bw[21], bw[1], bd[95] * RAD, bd[70] / c_bar)
    assert share == pytest.approx((bwh[121] - wbt[88]) * RAD, rel=1e-4)
    assert share != pytest.approx(bw[121] * RAD, rel=0.05)  # not the wing-body's own slope
