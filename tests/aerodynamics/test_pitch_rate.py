"""The wing's and the horizontal tail's pitch-rate terms as Digital DATCOM takes them, against its dumps of generated
decks (tests/aerodynamics/data/datcom-runs/pitch/README.md): the exposed panels' C_Lq and C_mq about the centres
and with the sweep SUBPAW reads (a double delta's, wing-body-24; a straight high-aspect-ratio wing's on a body,
wing-body-25), and the tail's lift slope DNPWBT puts in 7.4.1.x (HT(101): the local slope at the first α of the
tail's own lift along α, 4.1.3.3 to 4.1.3.4's maximum; a tail of low aspect ratio, wing-body-tail-08, and one of
high, wing-body-tail-11), the canard vortices' lift in a canard configuration's C_Lq (canard-06), and the B-737's
body, wing and tail terms (b737_dump, b737_iom)."""

from __future__ import annotations

import math
import re
from functools import cache
from pathlib import Path

import pytest

from app.aerodynamics import estimate
from app.aerodynamics import methods as m
from app.aerodynamics.aerodynamic_centre import damping_centre, panels_centre
from app.aerodynamics.canard import canard_vortex
from app.aerodynamics.estimate_layout import Layout, layout
from app.aerodynamics.pitch import body_pitch
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import NamelistReader
from app.aerodynamics.wing_lift import wing_stall
from app.aerodynamics.wing_moment import low_aspect_alpha_max
from app.configurations.deck import parse_deck
from app.formats.datcom_echo import deck_from_output
from tests.helpers.datcom_accuracy import _reynolds

DATA = Path(__file__).parent / "data" / "datcom-runs" / "pitch"
RAD = 180.0 / math.pi
FT = 0.3048


@cache
def _dump(name: str) -> dict[tuple[str, int], float]:
    """The first value each dumped array element took in ``pitch/<name>.out``."""
    out: dict[tuple[str, int], float] = {}
    for array, index, value in re.findall(r"\b([A-Z]+)\(\s*(\d+)\)=\s*([-+]?\d\.\d+E[-+]\d+)",
                                          (DATA / f"{name}.out").read_text()):
        out.setdefault((array, int(index)), float(value))
    return out


@cache
def _estimate(name: str) -> dict[str, tuple[float, ...]]:
    """The estimate's parts at the deck's first Mach, with its C_Lq and C_mq there (at the first α)."""
    case = parse_deck((DATA / f"{name}.inp").read_text()).cases[0]
    machs = case.namelists["FLTCON"]["MACH"]
    first = (float(machs[0] if isinstance(machs, tuple) else machs),)  # type: ignore[arg-type]
    e = estimate(case.namelists, case.dim, machs=first, naca={c.surface: c.designation for c in case.naca},
                 reynolds_per_m=_reynolds(case, first))
    return {**e.parts, "CL_q": e.values["CL_q"][0], "Cm_q": e.values["Cm_q"][0]}


def test_double_delta_wing_pitch_rate_terms_against_datcom() -> None:
    """wing-body-24's exposed double delta: its C_Lq about its 4.1.4.2 centre (C(7)) and C_mq with the inboard
    panel's quarter-chord sweep (A(67)), times K_W(B) + K_B(W), plus the body's: DATCOM's WING(201), WING(221) and
    the wing-body's BW(201), BW(221) within 1 %, where the exposed quarter-MAC and the area-weighted sweep miss the
    wing's by 52 % and 67 %."""
    d, e = _dump("wingbody24_dump"), _estimate("wingbody24_dump")
    k = e["K_W(B)"][0] + e["K_B(W)"][0]
    assert e["Cmq_W_exposed"][0] == pytest.approx(d[("WING", 221)] * RAD, rel=0.01)
    assert e["CL_q"][0] == pytest.approx(d[("BW", 201)] * RAD, rel=0.01)
    assert e["Cm_q"][0] == pytest.approx(d[("BW", 221)] * RAD, rel=0.02)
    assert (e["CL_q"][0] - e["CLq_body"][0]) / k == pytest.approx(d[("WING", 201)] * RAD, rel=0.01)


def test_straight_wing_damping_centre_is_the_theoretical_quarter_mac() -> None:
    """wing-body-25 (A = 6.2 exposed, of high aspect ratio): CMALPO's dC_m/dC_L at M = 0, DYN(21) = (x_cg −
    x_ac)/c̄, puts the centre at the theoretical planform's quarter-MAC, 0.33 c̄ ahead of the exposed panels' that
    the C_Lq's C(7) takes; and the wing-body's C_mq follows (BW(221))."""
    d, e = _dump("wingbody25_dump"), _estimate("wingbody25_dump")
    wing = Panel(root_chord=4.032 * FT, tip_chord=2.078 * FT, semispan=10.455 * FT, sweep=math.radians(21.45),
                 sweep_chord=0.0, x_apex=7.521 * FT, semispan_exposed=8.996 * FT)
    x_cg, c_ref = 9.463 * FT, 3.159 * FT
    assert (x_cg - damping_centre(wing, 0.1)) / c_ref == pytest.approx(d[("DYN", 21)], abs=2e-4)
    assert e["Cm_q"][0] == pytest.approx(d[("BW", 221)] * RAD, rel=0.01)


def test_low_aspect_ratio_maximum_lift_against_datcom() -> None:
    """wing-body-tail-08's exposed tail (A = 2.76, below ARCL/((C1 + 1) cos Λ_LE) = 3.18): 4.1.3.4-23A/24A's C_Lmax
    and 4.1.3.4-25's α_CLmax as WTLIFT holds them, BHT(44) (on S_ref) and BHT(43)."""
    d = _dump("wbt08_dump")
    case = parse_deck((DATA / "wbt08_dump.inp").read_text()).cases[0]
    h = case.namelists["HTPLNF"]
    tail = Panel(root_chord=float(h["CHRDR"]) * FT, tip_chord=float(h["CHRDTP"]) * FT,  # type: ignore[arg-type]
                 semispan=float(h["SSPN"]) * FT, sweep=math.radians(float(h["SAVSI"])),  # type: ignore[arg-type]
                 sweep_chord=float(h["CHSTAT"]), x_apex=0.0, semispan_exposed=float(h["SSPNE"]) * FT)  # type: ignore[arg-type]
    e = tail.exposed()
    assert e.aspect == pytest.approx(d[("AHT", 7)], rel=1e-4)
    mach = 0.45
    alpha_max = low_aspect_alpha_max(e, mach)
    assert math.degrees(alpha_max) == pytest.approx(d[("BHT", 43)], abs=0.02)
    stall = wing_stall(e.aspect, e.taper, e.tan_sweep(0.0), mach, d[("HTIN", 17)], 1.0, 3.0, 0.0,
                       low=(d[("HTIN", 18)], 0.0))  # c_lmax 1.0 unread: a wing of low aspect ratio does not take it
    assert not stall.high_aspect and stall.along
    assert stall.alpha_span == pytest.approx(alpha_max, rel=1e-12)
    s_ref = float(case.namelists["OPTINS"]["SREF"])  # type: ignore[arg-type]
    assert stall.cl_max * d[("AHT", 3)] / s_ref == pytest.approx(d[("BHT", 44)], rel=1e-3)


@pytest.mark.parametrize("name", ["wbt08_dump", "wbt11_dump"])
def test_tail_rate_slope_against_datcom(name: str) -> None:
    """The tail's slope in the 7.4.1.x terms, DNPWBT's HT(101) (the tail alone's C_Lα DATCOM prints at its first
    α: the slope of its nonlinear lift there, 8-21 % above its 4.1.3.2 slope), times K_H(B) + K_B(H) of figure
    4.3.1.2-10 (DNPWBT's WBT(1) + WBT(2)), within 0.5 %; that K within 2 % of the closed form's."""
    d, e = _dump(name), _estimate(name)
    k = e["K_H_rate"][0]
    assert k == pytest.approx(e["K_H(B)"][0] + e["K_B(H)"][0], rel=0.02)
    assert e["CLa_H_rate"][0] / k == pytest.approx(d[("HT", 101)] * RAD, rel=5e-3)
    assert e["CLa_H_rate"][0] > 1.08 * e["CLa_H"][0]


def test_canard_vortex_lift_in_the_pitch_rate_terms_against_datcom() -> None:
    """canard-06: the canard vortices' lift on the main wing that DNPWBT adds to the printed C_Lq, DTJ(1) = WBT(26)
    (WBTAIL: at the first α, −4°, with the main wing's slope there, HT(101), and the wake's q/q, DWASH(1)), within
    2 %; at α = 0 with the linear slope it was 27 % short."""
    d, e = _dump("canard06_dump"), _estimate("canard06_dump")
    assert e["canard_dCLa_first_alpha"][0] == pytest.approx(d[("WBT", 26)] * RAD, rel=0.02)
    assert e["canard_dCLa"][0] > 0.8 * d[("WBT", 26)] * RAD  # the one at α = 0 (the effective downwash's)



def test_broken_straight_wing_damping_centre_is_the_theoretical_quarter_mac() -> None:
    """A straight-tapered wing with a break (TYPE 1: the B-737's, tests/formats/data/real/datcom/B-737.out, exposed
    A = 7.9): CMALPO puts its C_mq's centre at the theoretical planform's quarter-MAC as for an unbroken one,
    DYN(21) = −0.163103 on the program's DUMP CASE run of that deck (the exposed quarter-MAC's is −0.354)."""
    text = (Path(__file__).parents[1] / "formats" / "data" / "real" / "datcom" / "B-737.out").read_text()
    case = parse_deck(deck_from_output(text) or "").cases[0]
    cfg = layout(NamelistReader(case.namelists, case.dim), (0.2,), {c.surface: c.designation for c in case.naca})
    assert cfg.wing.planform_type == 1 and cfg.wing.exposed().crank is not None
    x_0 = (cfg.ref.x_cg - damping_centre(cfg.wing, cfg.wing_slopes[0], cfg.arcl[0])) / cfg.ref.c_ref
    assert x_0 == pytest.approx(-0.163103, abs=2e-4)


def test_canard_vortex_rises_with_alpha_as_datcoms() -> None:
    """canard-06 at Mach 0.45: the interference factor of the canard's vortices on the main wing at each α of the
    schedule (−4…12°), the vortex's height at tan(α + i_c), as WGEOTL's FACT(42…50) (−1.555 to −0.835), within
    0.01 %; its effective downwash falls with it, as FACT(122…130) does (0.105 to 0.056)."""
    d = _dump("canard06_dump")
    case = parse_deck((DATA / "canard06_dump.inp").read_text()).cases[0]
    cfg = layout(NamelistReader(case.namelists, case.dim), (0.45,), {c.surface: c.designation for c in case.naca})
    assert cfg.canard and cfg.tail is not None
    schedule = case.namelists["FLTCON"]["ALSCHD"]
    assert isinstance(schedule, tuple) and len(schedule) == 9
    vortices = [canard_vortex(cfg.wing, cfg.tail, 0.45, 1.0, 1.0, 1.0, 1.0, 1.0, cfg.ref.s_ref, *cfg.incidences,
                              math.radians(float(alpha))) for alpha in schedule]
    at_zero = schedule.index(0.0)
    for j, v in enumerate(vortices):
        assert v.interference == pytest.approx(d[("FACT", 42 + j)], rel=1e-4)
        assert v.downwash / vortices[at_zero].downwash == pytest.approx(
            d[("FACT", 122 + j)] / d[("FACT", 122 + at_zero)], rel=1e-3)


def _b737() -> tuple[NamelistReader, Layout]:
    case = parse_deck((DATA / "b737_dump.inp").read_text()).cases[0]
    rd = NamelistReader(case.namelists, case.dim)
    return rd, layout(rd, (0.2,), {c.surface: c.designation for c in case.naca})


def test_b737_body_pitch_terms_on_datcoms_length_and_planform_slopes() -> None:
    """The B-737's body (given by ZU and ZL, BLA without BLN): DYNBOD's l_B = BLN + BLA with BLN unset (BDIN(124)
    10⁻³⁰), so 20 ft of its 90.4 ft, noted as the program's slip, and BODOPT's planform slopes (BODY(101),
    BODY(121) of the IOM run) give its C_Lq, C_mq, C_Lα̇, C_mα̇ (BODY(201…261)) within 0.1 %; the slender-body
    slopes on the whole length made its C_mq −2.49 where DATCOM's is −0.0088."""
    d, iom = _dump("b737_dump"), _dump("b737_iom")
    rd, cfg = _b737()
    assert cfg.body is not None and cfg.body_slopes is not None
    assert d[("BDIN", 124)] == 1.0e-30 and cfg.body_length / FT == pytest.approx(d[("BDIN", 125)], rel=1e-9)
    assert any("l_B of $BODY BLA alone" in n and "slip of the program's" in n for n in rd.notes)
    assert cfg.body_slopes[0] == pytest.approx(iom[("BODY", 101)] * RAD, rel=1e-4)
    assert cfg.body_slopes[1] == pytest.approx(iom[("BODY", 121)] * RAD, rel=1e-4)
    got = body_pitch(cfg.body, cfg.body_length, cfg.k2k1, cfg.ref.s_ref, cfg.ref.c_ref, cfg.ref.x_cg,
                     slopes=cfg.body_slopes)
    assert got == pytest.approx([d[("BODY", i)] * RAD for i in (201, 221, 241, 261)], rel=1e-3)


def test_b737_pitch_rate_terms_against_datcom() -> None:
    """The B-737 at Mach 0.2: its exposed wing's C_mq (WING(221)), its tail's slope in the 7.4.1.x terms (HT(101) of
    the IOM run: of its NACA 0012-25 section, the modified four-digit one, Weber's slope and Δy along 4.1.3.3) and
    the configuration's C_Lq and C_mq (BWH(201), BWH(221)) within 0.5 %."""
    d, iom, e = _dump("b737_dump"), _dump("b737_iom"), _estimate("b737_dump")
    assert e["Cmq_W_exposed"][0] == pytest.approx(d[("WING", 221)] * RAD, rel=5e-3)
    k_h = e["K_H(B)"][0] + e["K_B(H)"][0]
    assert e["CLa_H_rate"][0] / k_h == pytest.approx(iom[("HT", 101)] * RAD, rel=5e-3)
    assert e["CL_q"][0] == pytest.approx(d[("BWH", 201)] * RAD, rel=5e-3)
    assert e["Cm_q"][0] == pytest.approx(d[("BWH", 221)] * RAD, rel=5e-3)


def test_b737_wing_pitch_rate_lift_centre_against_datcom() -> None:
    """The B-737's wing (TYPE 1 with a break, of high aspect ratio): SUBPAW's C_Lq takes x̄ = −C(7) c̄/c̄_e, C(7) =
    (A(170) − C(6)) c_r/c̄ with C(6) the exposed quarter-MAC moved by the section's XAC (0.28306 of its 0012-25):
    the estimate's x̄ from ``panels_centre`` within 0.05 %, and the exposed wing's C_Lq WING(201) within 0.5 %."""
    d, e = _dump("b737_dump"), _estimate("b737_dump")
    _, cfg = _b737()
    x_w = panels_centre(cfg.wing, 0.2, cfg.wing_slopes[0], cfg.centres[0][0], cfg.arcl[0])
    mac = cfg.wing.exposed().mac
    assert (x_w - cfg.ref.x_cg) / mac == pytest.approx(-d[("C", 7)] * cfg.ref.c_ref / mac, rel=5e-4)
    assert m.wing_pitch_rate_lift(e["CLa_W_exposed"][0], (x_w - cfg.ref.x_cg) / mac) * mac / cfg.ref.c_ref \
        == pytest.approx(d[("WING", 201)] * RAD, rel=5e-3)
