"""The estimate's build-up (app/aerodynamics/estimate.py and its steps, estimate_*.py): what it refuses, naming the
namelist and variable, and what it says it assumed."""

from __future__ import annotations

import math

import pytest
from hypothesis import assume, event, given, settings
from hypothesis import strategies as st

from app.aerodynamics.estimate import estimate
from app.aerodynamics.reader import Refused
from app.aerodynamics.result import Estimate
from app.configurations.deck import parse_deck
from tests.helpers.datcom import cases, printed
from tests.helpers.decks import FIN, ex3


def _run(deck: str) -> object:
    case = parse_deck(deck).cases[0]
    return estimate(case.namelists, case.dim, naca={c.surface: c.designation for c in case.naca})


@pytest.mark.parametrize(("deck", "namelist", "variable"), [
    (ex3(("MACH(1)=0.6", "MACH(1)=1.4")), "FLTCON", "MACH(1)"),
    (ex3(("NMACH=1.0, MACH(1)=0.6", "NMACH=2.0, MACH(1)=0.6,0.9")), "FLTCON", "MACH(2)"),
    (ex3(("TYPE=1.0$\n $WGSCHR", "TYPE=4.0$\n $WGSCHR")), "WGPLNF", "TYPE"),  # curved: not implemented
    (ex3(("TYPE=1.0$\n $WGSCHR", "TYPE=3.0$\n $WGSCHR")), "WGPLNF", "SSPNOP"),  # a cranked wing without its break
    (ex3(("SSPN=1.5,", "SSPN=1.5, SSPNOP=0.5,")), "WGPLNF", "CHRDBP"),  # a break needs its chord
    (ex3(("SSPN=1.5,", "SSPN=1.5, SSPNOP=1.5, CHRDBP=0.5,")), "WGPLNF", "SSPNOP"),
    (ex3(("SSPN=1.5,", "SSPN=1.5, CHRDBP=0.5,")), "WGPLNF", "CHRDBP"),  # a break chord without the break
    (ex3(extra=" $TVTPAN BVP=0.5, BV=0.3$\n"), "TVTPAN", "BVP"),
    (ex3(("XH=3.93", "XH=0.20")), "SYNTHS", "XH"),
    (ex3(("ALSCHD(1)=-2.0,0.0,2.0,4.0,12.0", "ALSCHD(1)=12.0,16.0")), "FLTCON", "ALSCHD"),
    (ex3(("RNNUB(1)=4.26E6$", "RNNUB(1)=4.26E6, HYPERS=.TRUE.$")), "FLTCON", "HYPERS"),
    # geometry that would divide by zero or build a panel that cannot exist
    (ex3(("SREF=2.25", "SREF=0.0")), "OPTINS", "SREF"),
    (ex3(("CBARR=0.822", "CBARR=-1.0")), "OPTINS", "CBARR"),
    (ex3(("SSPN=1.5,", "SSPN=0.0,")), "WGPLNF", "SSPN"),
    (ex3(("CHRDR=1.16", "CHRDR=0.0")), "WGPLNF", "CHRDR"),
    (ex3(("SSPNE=1.29", "SSPNE=1.9")), "WGPLNF", "SSPNE"),
    (ex3(("CHRDTP=0.253", "CHRDTP=-0.1")), "HTPLNF", "CHRDTP"),
    (ex3(("R(1)=0.0,.0417,.0833,.125,.1665,.208,.208,.208,.178,.138", "R(1)=10*0.0")), "BODY", "R"),
])
def test_decks_outside_the_methods_are_refused_naming_namelist_and_variable(deck: str, namelist: str,
                                                                            variable: str) -> None:
    with pytest.raises(Refused) as err:
        _run(deck)
    assert (err.value.namelist, err.value.variable) == (namelist, variable)
    assert str(err.value).startswith(f"${namelist} {variable}:")


def test_neither_wing_nor_body_is_refused() -> None:
    deck = """ $FLTCON NMACH=1.0, MACH(1)=0.6, NALPHA=1.0, ALSCHD(1)=0.0$
 $OPTINS SREF=2.25, CBARR=0.822, BLREF=3.00$
 $HTPLNF CHRDTP=0.253, SSPNE=0.52, SSPN=0.67, CHRDR=0.42, SAVSI=45.0, TYPE=1.0$
CASEID A TAIL ALONE
"""
    with pytest.raises(Refused) as err:
        _run(deck)
    assert err.value.namelist == "WGPLNF"


def test_a_body_with_a_tail_and_no_wing_is_estimated_with_its_references_given() -> None:
    """No $WGPLNF: the body with its horizontal tail (a missile's body and fins) is estimated; without a wing the
    reference area, chord and span cannot default to the wing's, and a deck without them is refused naming them."""
    lines = ex3().splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith(" $WGPLNF"))
    del lines[at:at + 2]  # the wing's planform, two cards
    deck = "\n".join(line for line in lines if "$WGSCHR" not in line) + "\n"
    e = estimate(parse_deck(deck).cases[0].namelists, "FT")
    assert e.configuration == "BODY-HORIZONTAL TAIL"
    assert {"CL_alpha", "Cm_alpha", "CL_q", "Cm_q", "CY_beta", "Cn_beta", "Cl_beta", "CL", "Cm"} == set(e.values)
    assert any(n.startswith("no wing: Cl_p is not estimated, nor CL_alphadot and Cm_alphadot") for n in e.notes)
    without = "\n".join(line for line in deck.splitlines() if "$OPTINS" not in line)
    with pytest.raises(Refused) as err:
        estimate(parse_deck(without).cases[0].namelists, "FT")
    assert (err.value.namelist, err.value.variable) == ("OPTINS", "SREF")
    assert "required without a wing" in str(err.value)


def test_every_default_assumed_is_in_the_notes() -> None:
    deck = ex3(("$OPTINS SREF=2.25, CBARR=0.822, BLREF=3.00$\n", ""), (" $WGSCHR TOVC=.06, CLALPA(1)=0.131$\n", ""),
               (", CHSTAT=0.25, TWISTA=0.0, TYPE=1.0$\n $HTPLNF", ", TYPE=1.0$\n $HTPLNF"), ("XCG=2.60, ", ""))
    e = _run(deck)
    notes = "\n".join(e.notes)  # type: ignore[attr-defined]
    for said in ("$OPTINS SREF not given", "$OPTINS CBARR not given", "$SYNTHS XCG not given",
                 "$WGPLNF CHSTAT not given", "W section lift-curve slope 0.1/deg/β",
                 "DELTAY: the flow taken to separate", "k2-k1", "values given at α within ±8°"):
        assert said in notes, said
    assert "$HTPLNF CHSTAT" not in notes  # given for the tail


def test_without_a_tail_only_what_the_wing_body_methods_give() -> None:
    case = parse_deck(ex3()).cases[0]
    namelists = {k: v for k, v in case.namelists.items() if k not in ("HTPLNF", "HTSCHR")}
    e = estimate(namelists, case.dim)
    assert e.configuration == "WING-BODY"
    assert any("CL_alphadot and Cm_alphadot are not estimated" in n for n in e.notes)
    # example 3's wing-body has its moment centre close to its aerodynamic centre: DATCOM prints C_mα = -0.106
    # against C_Lα = 3.59 per rad at α = 0, a margin of 3.0 % c̄, outside the accuracy of the estimated centre
    assert set(e.values) == {"CL_alpha", "CL_q", "Cm_q", "Cl_p", "CY_beta", "Cn_beta", "Cl_beta", "Cl_r", "CD", "CD_alpha",
                             "CL", "Cm", "Cm_alpha", "CY_p", "Cn_p", "Cn_r"}
    at_zero = e.alphas_deg.index(0.0)
    assert e.values["Cm_alpha"][0][at_zero] == pytest.approx(-0.106, rel=0.05)
    assert e.values["CL_alpha"][0][at_zero] == pytest.approx(3.59, rel=0.05)
    # the cg 0.022 ft (2.9 % c̄) aft: inside that accuracy (0.5 % c̄), and no C_mα is given; 0.015 ft (2 % c̄): given
    def moved(dx: float) -> Estimate:
        return estimate({**namelists, "SYNTHS": {**namelists["SYNTHS"], "XCG": namelists["SYNTHS"]["XCG"] + dx}},
                        case.dim)

    near, nearer = moved(0.015), moved(0.022)
    assert "Cm_alpha" in near.values
    assert "Cm_alpha" not in nearer.values and "Cm" not in nearer.values
    assert any(n.startswith("Cm_alpha and Cm not given: the moment centre is within 0.5%") for n in nearer.notes)


def test_an_estimate_is_given_at_the_linear_alphas_with_one_value_per_mach() -> None:
    e = _run(ex3(("NMACH=1.0, MACH(1)=0.6", "NMACH=2.0, MACH(1)=0.2,0.6"), (", CLALPA(1)=0.131", ""),
                 (", CLALPA(1)=.131", "")))  # empirical sections at each Mach
    assert e.alphas_deg == (-2.0, 0.0, 2.0, 4.0)  # type: ignore[attr-defined]
    assert e.machs == (0.2, 0.6)  # type: ignore[attr-defined]
    cla = e.values["CL_alpha"]  # type: ignore[attr-defined]
    assert cla[1][0] > cla[0][0] > 0  # Prandtl-Glauert: the lift slope grows with Mach
    # the tail behind DATCOM 4.4.1's downwash at each α: C_Lα varies a little over the linear range
    assert all(len(row) == 4 and max(row) - min(row) < 0.1 * max(row) for row in cla)
    assert all(v < 0 for row in e.values["Cm_q"] for v in row)  # type: ignore[attr-defined]
    clb = e.values["Cl_beta"][1]  # type: ignore[attr-defined]
    assert clb[3] < clb[2] < clb[1] < clb[0]  # the swept wing's dihedral effect grows with the lift


def test_nmach_and_nalpha_count_the_values_read_as_datcom_counts_them() -> None:
    """$FLTCON NMACH and NALPHA count the MACH and ALSCHD values Digital DATCOM reads: fewer than the deck gives,
    the first ones, the rest named as not read; more, those given, noted (the program takes the rest as unset)."""
    fewer = _run(ex3(("NMACH=1.0, MACH(1)=0.6", "NMACH=1.0, MACH(1)=0.6,0.3"), ("NALPHA=5.0", "NALPHA=3.0")))
    assert fewer.machs == (0.6,) and fewer.alphas_deg == (-2.0, 0.0, 2.0)  # type: ignore[attr-defined]
    notes = fewer.notes  # type: ignore[attr-defined]
    assert any(n.startswith("$FLTCON NMACH = 1: the first 1 of the 2 MACH values") and "0.3" in n for n in notes)
    assert any(n.startswith("$FLTCON NALPHA = 3: the first 3 of the 5 ALSCHD values") and "4, 12" in n for n in notes)
    more = _run(ex3(("NALPHA=5.0", "NALPHA=6.0")))
    assert more.alphas_deg == (-2.0, 0.0, 2.0, 4.0)  # type: ignore[attr-defined]
    assert any(n.startswith("$FLTCON NALPHA = 6 but ALSCHD gives 5 values") for n in more.notes)  # type: ignore[attr-defined]


@settings(max_examples=40, deadline=None)
@given(st.floats(1.6, 2.4), st.floats(-0.3, 0.3))
def test_moving_the_moment_centre_transfers_the_moment_as_statics_requires(x_cg: float, dx: float) -> None:
    """C_mα about a point dx further aft is C_mα + F dx/c̄, F the normal-force slope the moment is taken from (the
    panels' C_N and the body alone's, as DATCOM's WBCM takes them), the same F wherever the centre is, and
    positive; the lift derivatives do not depend on the moment centre at all."""
    case = parse_deck(ex3()).cases[0]

    def at(x: float) -> object:
        nl = {**case.namelists, "SYNTHS": {**case.namelists["SYNTHS"], "XCG": x}}
        return estimate(nl, case.dim)

    a, b, c = at(x_cg), at(x_cg + dx), at(x_cg + 2.0 * dx)
    # within 0.5 % c̄ of the neutral point C_mα is withheld (estimate_longitudinal.longitudinal_sections): nothing to check
    assume(all("Cm_alpha" in e.values for e in (a, b, c)))  # type: ignore[attr-defined]
    assert b.values["CL_alpha"] == a.values["CL_alpha"]  # type: ignore[attr-defined]
    cma = [e.values["Cm_alpha"][0][0] for e in (a, b, c)]  # type: ignore[attr-defined]
    assert cma[2] - cma[1] == pytest.approx(cma[1] - cma[0], rel=1e-6, abs=1e-9)
    assert (cma[1] - cma[0]) * dx >= 0.0
    assert b.values["Cm_q"][0][0] < 0 and a.values["Cm_q"][0][0] < 0  # type: ignore[attr-defined]
    assert b.values["CY_beta"] == a.values["CY_beta"]  # type: ignore[attr-defined]


def test_lift_and_moment_coefficients_against_datcom() -> None:
    """CL and Cm at each α of the linear range, each surface's lift from its zero lift (the wing's along 4.1.3.3):
    their changes with α are C_Lα and C_mα; example 3's uncambered configuration within 1 % of the CL DATCOM printed; the
    Navion's cambered wing lifts at α = 0 and its CL is within 20 % of DATCOM's at every α ≥ 0 (its zero-lift angle,
    docs/estimation.md, "Accuracy"); a body alone lifts from zero at α = 0."""
    e = estimate(cases("ex3")[0].namelists, "FT", machs=(0.6,))
    a = e.alphas_deg
    for j in range(len(a) - 1):  # the slopes at each α (the downwash's): the coefficients' changes between them
        step = math.radians(a[j + 1] - a[j])
        for coefficient, slope in (("CL", "CL_alpha"), ("Cm", "Cm_alpha")):
            # the local slopes along the (nonlinear, 4.1.3.3) curve: the chord between two α is about their mean
            change = (e.values[coefficient][0][j + 1] - e.values[coefficient][0][j]) / step
            mean = 0.5 * (e.values[slope][0][j] + e.values[slope][0][j + 1])
            assert change == pytest.approx(mean, rel=0.1, abs=0.01), (coefficient, a[j])  # ε(α) curves
    cl = printed("ex3", "CONFIGURATION BUILDUP, EXAMPLE PROBLEM 3, CASE 1", "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL",
                 0.6, "CL")
    for j, alpha in enumerate(a):
        if alpha != 0.0:
            assert e.values["CL"][0][j] == pytest.approx(cl[alpha], rel=0.01), alpha
    assert e.sections["Cm"][-1] == "4.1.4.1"
    navion = cases("Navion")[0]
    e = estimate(navion.namelists, "FT", naca={c.surface: c.designation for c in navion.naca})
    cl = printed("Navion", "TOTAL: NAVlON WITH ELEVATORS AND NO FLAPS OR AILERON DEFLECTIONS",
                 "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL", 0.158, "CL")
    ours = dict(zip(e.alphas_deg, e.values["CL"][0], strict=True))
    assert ours[0.0] > 0.3
    for alpha in e.alphas_deg:
        if alpha >= 0.0:
            assert ours[alpha] == pytest.approx(cl[alpha], rel=0.20), alpha
    # the section's c_m0 by Weber's method, as DATCOM prints it for the NACA 64(3)-618 ("ZERO LIFT PITCHING MOMENT
    # COEFFICIENT = -.12721", Navion.out line 199)
    (note,) = [n for n in e.notes if n.startswith("W section zero-lift moment c_m0 = ")]
    assert float(note.split("= ")[1].split()[0]) == pytest.approx(-0.12721, abs=0.002)
    body = estimate(cases("ex1")[0].namelists, "FT", machs=(0.6,))
    assert body.values["CL"][0][body.alphas_deg.index(0.0)] == 0.0


@pytest.mark.parametrize(("power", "kind"), [(" $PROPWR AIETLP=0.0, NENGSP=1.0$\n", "propeller"),
                                             (" $JETPWR AIETLJ=0.0, NENGSJ=1.0$\n", "jet")])
def test_a_powered_deck_gets_what_power_does_not_change(power: str, kind: str) -> None:
    """DATCOM applies its power effects (4.6) to the longitudinal static results only ("POWER EFFECTS INCLUDED IN THE
    LONGITUDINAL STABILITY RESULTS", its print says): with a $PROPWR or $JETPWR lacking the inputs of their methods
    (here PRPRAD, JINLTA; app/aerodynamics/power.py, propeller.py), those are not given, and
    the lateral-directional and dynamic derivatives are, the same as without power. Its jet
    power adds no drag (its increment is set to zero, datcom.f lines 16458-16463): with $JETPWR the drag polar is the
    power-off one."""
    plain = _run(ex3())
    powered = _run(ex3(extra=power))
    for name in ("CL_alpha", "Cm_alpha", "CL", "Cm"):
        assert name in plain.values and name not in powered.values, name  # type: ignore[attr-defined]
    for name in ("CD", "CD_alpha"):
        if kind == "jet":
            assert powered.values[name] == plain.values[name], name  # type: ignore[attr-defined]
        else:
            assert name in plain.values and name not in powered.values, name  # type: ignore[attr-defined]
    for name in ("CL_q", "Cm_q", "Cl_p", "CY_beta", "Cn_beta", "Cl_beta"):
        assert powered.values[name] == plain.values[name], name  # type: ignore[attr-defined]
    namelist = power.split()[0]
    assert any(n.startswith(f"{namelist} A") and f"{kind} power effects (DATCOM 4.6) are not estimated" in n
               for n in powered.notes)  # type: ignore[attr-defined]
    missing = "$JETPWR JINLTA: required" if kind == "jet" else "$PROPWR PRPRAD: required"
    assert any(n.startswith(missing) for n in powered.notes)  # type: ignore[attr-defined]


def test_a_ventral_fin_is_a_vertical_panel_below_the_body() -> None:
    """$VFPLNF: the Citation's fin under ($XVF, $ZVF) adds its side force to the vertical tail's, and the yaw and
    roll damping terms of both; a ventral fin without a vertical tail is refused naming the namelist. The Citation's
    C_Lq and C_mq (its jet power leaves them alone) within 5 % of what DATCOM printed."""
    citation = cases("Citation")[2]
    naca = {c.surface: c.designation for c in citation.naca}
    e = estimate(citation.namelists, "FT", machs=(0.4,), naca=naca)
    assert e.configuration == "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL-VENTRAL FIN"
    without = estimate({k: v for k, v in citation.namelists.items() if k != "VFPLNF"}, "FT", machs=(0.4,), naca=naca)
    assert e.parts["CYb_VF"][0] < 0.0
    assert e.values["CY_beta"][0][0] == pytest.approx(without.values["CY_beta"][0][0] + e.parts["CYb_VF"][0], rel=1e-9)
    assert e.values["Cn_r"][0][0] < without.values["Cn_r"][0][0]
    case = "TOTAL: TOTAL: Citation II Model 550 Aircraft"
    for name, column in (("CL_q", "CLQ"), ("Cm_q", "CMQ")):
        table = printed("Citation", case, "WING-BODY-HORIZONTAL TAIL-VERTICAL TAIL-VENTRAL FIN", 0.4, column)
        assert e.values[name][0][0] == pytest.approx(table[e.alphas_deg[0]], rel=0.05), name
    assert "4.6.1" in e.sections["CL_alpha"]  # $JETPWR: its inlets' terms (app/aerodynamics/power.py)
    lonely = {k: v for k, v in citation.namelists.items() if k not in ("VTPLNF", "VTSCHR")}
    with pytest.raises(Refused) as err:
        estimate(lonely, "FT", machs=(0.4,), naca=naca)
    assert (err.value.namelist, err.value.variable) == ("VFPLNF", "CHRDR")


@settings(max_examples=40, deadline=None)
@given(st.floats(0.0, 1.8), st.floats(0.1, 2.0), st.floats(-30.0, 80.0), st.floats(-10.0, 10.0), st.booleans(),
       st.floats(-5.0, 5.0))
def test_any_cranked_twisted_or_finned_wing_is_estimated_finite_or_refused(
        outboard: float, break_chord: float, sweep_out: float, twist: float, ventral: bool, incidence: float) -> None:
    """A wing with a break (SSPNOP, CHRDBP, SAVSO), a twist, a ventral fin and an incidence anywhere in these
    ranges, on example 3's configuration: either every estimated value is a finite number, or the deck is refused
    naming a namelist and variable; nothing in between."""
    case = parse_deck(ex3(extra=FIN)).cases[0]
    wing = {**case.namelists["WGPLNF"], "SSPNOP": outboard, "CHRDBP": break_chord, "SAVSO": sweep_out,
            "TWISTA": twist}
    nl = {**case.namelists, "WGPLNF": wing, "SYNTHS": {**case.namelists["SYNTHS"], "ALIW": incidence,
                                                       "XVF": 3.4, "ZVF": -0.2}}
    if ventral:
        nl["VFPLNF"] = {"CHRDR": 0.4, "CHRDTP": 0.1, "SSPN": 0.3, "SSPNE": 0.2, "SAVSI": 50.0}
    try:
        e = estimate(nl, case.dim)
    except Refused as err:
        assert err.namelist and err.variable
        event(f"refused: ${err.namelist} {err.variable}")
        return
    event("estimated")
    for name, table in e.values.items():
        assert all(math.isfinite(x) for row in table for x in row), name
