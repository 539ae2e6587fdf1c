"""Canard configurations (app/aerodynamics/canard.py, DATCOM's convention: the canard $WGPLNF, the main wing
$HTPLNF behind it): the canard vortices' interference on the main wing against what Digital DATCOM printed for the
user's manual example 4 at Mach 0.6 (its PART output: tests/aerodynamics/data/datcom-runs/planform/ex4-canard-part.out,
README there) and the configuration's lift against the printed tables of ex4.out and canard.out."""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from app.aerodynamics.canard import canard_vortex, vortex_interference
from app.aerodynamics.estimate import estimate
from app.aerodynamics.reader import NamelistReader
from app.configurations.deck import parse_deck
from app.formats import datcom
from app.units import RAD_TO_DEG
from tests.helpers.datcom import cases, printed
from tests.helpers.datcom_accuracy import _reynolds

RUN = Path(__file__).parent / "data" / "datcom-runs" / "planform" / "ex4-canard-part.out"
_PART = re.compile(r"([A-Z][A-Z/-]*\([A-Z]\))=\s*(-?[\d.]+E[+-]\d+)")


def _part() -> tuple[dict[str, float], float, float]:
    """The interference line values, IV-W(H) and the effective dε/dα at α = 0 as the run printed them."""
    lines = RUN.read_text().splitlines()
    values = {k: float(v) for line in lines if "K-" in line for k, v in _PART.findall(line)}
    iv = next(float(ln.split()[2]) for ln in lines if re.match(r"\s+0\.000\s+0\.0000E\+00\s+-", ln))
    at = next(i for i, ln in enumerate(lines) if "CANARD EFFECTIVE DOWNWASH" in ln)
    deps = float(lines[at + 2].split()[2])
    return values, iv, deps


def _ex4() -> tuple[object, NamelistReader]:
    case = parse_deck(RUN.with_suffix(".inp").read_text()).cases[0]
    return case, NamelistReader(case.namelists, case.dim)


def test_canard_vortex_on_the_main_wing_is_datcoms() -> None:
    """Example 4 at Mach 0.6: the interference factor of the canard's vortices on the main wing (figure 4.4.1-71's
    vortex station, the vortex height from the geometry, the strip-theory factor) as DATCOM printed it (IV-W(H)
    −2.017), and with the slopes and body factors DATCOM printed (CLA-W(B)/K-W(B), CLA-H(B)/K-H(B)) the main wing's
    effective downwash it printed (0.1487)."""
    values, iv, deps = _part()
    _, rd = _ex4()
    canard, wing = rd.panel("WGPLNF", "XW", "ZW"), rd.panel("HTPLNF", "XH", "ZH")
    s_ref = rd.number("OPTINS", "SREF") * rd.scale ** 2
    k_c, k_w = values["K-W(B)"], values["K-H(B)"] + values["K-B(H)"]
    v = canard_vortex(canard, wing, 0.6, values["CLA-W(B)"] / values["K-W(B)"] * RAD_TO_DEG, k_c,
                      values["CLA-H(B)"] / values["K-H(B)"] * RAD_TO_DEG, k_w, 1.0, s_ref, 0.0, 0.0)
    assert v.interference == pytest.approx(iv, rel=0.002)
    assert v.downwash == pytest.approx(deps, rel=0.005)
    assert v.lift_increment < 0.0 and canard.body_semiwidth < v.span_station < canard.semispan


def test_interference_factor_limits() -> None:
    """Closed-form limits of the strip-theory factor: a vortex far above the panel induces nothing, one in the panel's
    plane inboard of its tip a downwash (i < 0), one below the plane what one as far above does, and one farther
    away less."""
    s, r, lam = 10.0, 1.0, 0.4
    assert abs(vortex_interference(1e4, 5.0, s, r, lam)) < 1e-5
    assert vortex_interference(0.0, 5.0, s, r, lam) < 0.0
    assert vortex_interference(0.7, 5.0, s, r, lam) == pytest.approx(vortex_interference(-0.7, 5.0, s, r, lam))
    assert abs(vortex_interference(2.0, 5.0, s, r, lam)) < abs(vortex_interference(0.5, 5.0, s, r, lam))


@pytest.mark.parametrize("name", ["ex4", "canard"])
def test_canard_configurations_are_estimated_with_datcoms_lift(name: str) -> None:
    """Example 4's canard configuration (ex4.out, and canard.out's copy of it) is estimated, not refused: its C_Lα
    within 7 % and C_L within 0.02 of the printed tables at Mach 0.6 over the printed α of the linear range (its
    C_Lα the local slope of C_L over DATCOM's 5° steps, the main wing's lift bending towards its low-aspect-ratio
    maximum by 10°: 3.32 against 3.54 per rad at 5°)."""
    case = cases(name)[-1] if name == "canard" else cases(name)[0]
    e = estimate(case.namelists, case.dim, machs=(0.6,), naca={c.surface: c.designation for c in case.naca})
    assert e.configuration == "WING-BODY-HORIZONTAL TAIL"
    assert any("a canard configuration" in n for n in e.notes)
    cla = printed(name, case.caseid or "", "WING-BODY-HORIZONTAL TAIL", 0.6, "CLA")
    cl = printed(name, case.caseid or "", "WING-BODY-HORIZONTAL TAIL", 0.6, "CL")
    assert cla and cl
    for j, alpha in enumerate(e.alphas_deg):
        if alpha in cla:
            assert e.values["CL_alpha"][0][j] == pytest.approx(cla[alpha], rel=0.07), alpha
            assert e.values["CL"][0][j] == pytest.approx(cl[alpha], abs=0.02), alpha
            assert all(math.isfinite(x) for t in e.values.values() for x in t[0])


def test_canard_roll_damping_takes_the_main_wing_in_full() -> None:
    """7.4.2.1's ½ on the horizontal surface's roll damping holds where b_W/b_H ≥ 1.5 (datcom.f line 12368); a
    canard's main wing counts in full: example 4's C_lp within 5 % of the CLP its DAMP run printed (−4.600E-03/deg),
    the canard's own term as its PART output prints it (CLP(GAMMA=CL=0) = −0.1777)."""
    case, _ = _ex4()
    e = estimate(case.namelists, case.dim, machs=(0.6,), naca={c.surface: c.designation for c in case.naca})
    blocks = [b for b in datcom.parse(RUN.read_text()).blocks if "CLP" in b.table.columns]
    assert blocks
    table = blocks[0].table
    per = RAD_TO_DEG if table.per == "deg" else 1.0
    clp = {a: v * per for a, v in zip(table.alpha_deg, table.columns["CLP"], strict=False) if v is not None}
    assert e.parts["Clp_wing_zero_lift"][0] == pytest.approx(-0.1777, rel=0.05)
    # DATCOM's C_lp moves 6 % between α = 0 and 5° with the local slope of its nonlinear lift (7.1.2.1's
    # C_Lα(α)/C_Lα(α0)); the estimate's lift is linear there, so its C_lp holds: within 7 % at each α, 5 % on average
    ours = [e.values["Cl_p"][0][j] for j in range(len(e.alphas_deg))]
    for alpha, v in zip(e.alphas_deg, ours, strict=True):
        assert v == pytest.approx(clp[alpha], rel=0.07), alpha
    assert sum(ours) == pytest.approx(sum(clp[a] for a in e.alphas_deg), rel=0.05)


KEPT = Path(__file__).parent / "data" / "datcom-runs"


def _block(path: Path, configuration: str, mach: float, column: str) -> dict[float, float]:
    """α [deg] → ``column`` (a derivative per radian, a coefficient as it is) of ``configuration``'s block at
    ``mach`` in the print ``path``."""
    for b in datcom.parse(path.read_text()).blocks:
        if b.configuration == configuration and abs(b.condition.mach - mach) < 1e-6:
            per = RAD_TO_DEG if b.table.per == "deg" and column != "CM" else 1.0
            return {a: v * per for a, v in zip(b.table.alpha_deg, b.table.columns[column], strict=False)
                    if v is not None}
    raise AssertionError(f"no {configuration} block at Mach {mach} in {path}")


def test_the_public_canards_body_heights_stop_short_as_the_program_reads_them() -> None:
    """canard.out's deck gives its 19-station body ZU and ZL at 10 stations (left from an earlier body): Digital
    DATCOM takes the rest as nil, and its asymmetric-body routine the body so (its BUILD run,
    datcom-runs/canard-body/canard_public_build.out). The canard on that body (DATCOM's wing-body) has its C_m to
    0.0002 and C_mα to 0.5 % at α 0 and 5° (0.4703 at α 0, where the straight body of its cross-sections gave
    0.544), and the whole configuration's C_mα within 2 % of canard.out's (−0.314, −0.278: 0.242 and 0.249 before)."""
    path = KEPT / "canard-body" / "canard_public_build.inp"
    case = parse_deck(path.read_text()).cases[0]
    naca = {c.surface: c.designation for c in case.naca}
    body_canard = estimate({k: v for k, v in case.namelists.items() if k != "HTPLNF"}, case.dim, machs=(0.6,),
                           naca={k: v for k, v in naca.items() if k != "H"})
    assert body_canard.configuration == "WING-BODY"
    cm, cma = (_block(path.with_suffix(".out"), "WING-BODY", 0.6, c) for c in ("CM", "CMA"))
    for j, alpha in enumerate(body_canard.alphas_deg):
        assert body_canard.values["Cm"][0][j] == pytest.approx(cm[alpha], abs=2e-4), alpha
        assert body_canard.values["Cm_alpha"][0][j] == pytest.approx(cma[alpha], rel=0.005), alpha
    e = estimate(case.namelists, case.dim, machs=(0.6,), naca=naca)
    assert body_canard.alphas_deg == e.alphas_deg == (0.0, 5.0)  # the schedule's within the linear range
    total = printed("canard", cases("canard")[-1].caseid or "", "WING-BODY-HORIZONTAL TAIL", 0.6, "CMA")
    for j, alpha in enumerate(e.alphas_deg):
        assert e.values["Cm_alpha"][0][j] == pytest.approx(total[alpha], rel=0.02), alpha


def test_the_main_wings_zero_lift_moment_goes_with_the_canards_wake() -> None:
    """canard/canard-07: a cambered main wing (NACA 4415, its C_m0 −0.07 on S c̄) in the canard's wake, q_H/q from
    0.90 at α 0 to 0.98 at 6° (DATCOM's DWSH(1…) there). WBTAIL's moment takes the main wing's zero-lift moment at
    that q_H/q (CMOHQ, datcom.f line 48238), and the C_mα DATCOM prints, the local slope of C_m, its
    C_m0,H d(q_H/q)/dα: −0.07 per rad at 4°, a sixth of the configuration's C_mα there. The estimate's within 1.5 %
    of the printed at α −1…6° at both Mach numbers (8 to 16 % high at 2…5° with the moment at q_H/q = 1)."""
    path = KEPT / "canard" / "canard-07.inp"
    case = parse_deck(path.read_text()).cases[0]
    machs = (0.32, 0.42)
    e = estimate(case.namelists, case.dim, machs=machs, naca={c.surface: c.designation for c in case.naca},
                 reynolds_per_m=_reynolds(case, machs))
    for i, mach in enumerate(machs):
        cma = _block(path.with_suffix(".out"), "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL", mach, "CMA")
        for j, alpha in enumerate(e.alphas_deg):
            if -1.0 <= alpha <= 6.0:
                assert e.values["Cm_alpha"][i][j] == pytest.approx(cma[alpha], rel=0.015), (mach, alpha)
