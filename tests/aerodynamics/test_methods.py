"""The DATCOM methods (app/aerodynamics/methods.py) against closed forms, published tables and the intermediate
quantities real Digital DATCOM print files print (their PART output and their component build-up)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from app.aerodynamics import methods as m
from app.aerodynamics.estimate import UNMODELLED, estimate
from app.units import RAD_TO_DEG
from tests.helpers.datcom import cases, part, printed, section_slopes


@given(st.floats(0.05, 0.3), st.floats(0.0, 0.6), st.floats(0.0, 1.2))
def test_lift_curve_slope_tends_to_slender_wing_theory_at_small_aspect_ratio(aspect: float, mach: float,
                                                                              tan_sweep: float) -> None:
    """R. T. Jones's slender-wing result C_Lα = πA/2, whatever the Mach number and sweep, as A → 0."""
    cla = m.lift_curve_slope(aspect, mach, 2 * math.pi / m.prandtl_glauert_beta(mach), tan_sweep)
    assert cla == pytest.approx(math.pi * aspect / 2, rel=0.2 * aspect ** 2)  # the next term is O(A²)


@given(st.floats(0.0, 0.6))
def test_lift_curve_slope_tends_to_the_section_slope_at_large_aspect_ratio(mach: float) -> None:
    section = 2 * math.pi / m.prandtl_glauert_beta(mach)
    assert m.lift_curve_slope(1e5, mach, section, 0.0) == pytest.approx(section, rel=1e-4)


@given(st.floats(0.01, 0.6))
def test_interference_factors_sum_to_slender_body_theory(tau: float) -> None:
    """K_W(B) + K_B(W) = (1 + r/s)² (NACA Report 1307); both positive, K_W(B) ≥ 1."""
    kw, kb = m.interference(tau)
    assert kw + kb == pytest.approx((1 + tau) ** 2, rel=1e-12)
    assert kw >= 1.0 and kb > 0.0
    assert m.interference(0.0) == (1.0, 0.0)


@pytest.mark.parametrize(("fineness", "k1", "k2"), [(4.0, 0.082, 0.860), (6.0, 0.045, 0.918), (10.0, 0.021, 0.960)])
def test_apparent_mass_factor_is_lambs_prolate_spheroid(fineness: float, k1: float, k2: float) -> None:
    """Lamb's (Hydrodynamics §373) k₁ and k₂ of prolate spheroids, as Munk tabulated them to three decimals."""
    assert m.apparent_mass(fineness) == pytest.approx(k2 - k1, abs=2e-3)
    assert m.apparent_mass(1.0) == 0.0


def _with_datcom_sections(name: str) -> tuple[dict[str, dict[str, object]], str, float]:
    """The case's namelists with the section slopes DATCOM itself printed (so that the planform and
    interference methods are compared alone), the power namelists left out (they do not change the planform)."""
    case = cases(name)[0]
    nl: dict[str, dict[str, object]] = {k: dict(v) for k, v in case.namelists.items() if k not in UNMODELLED}
    slopes = section_slopes(name)
    for surface, namelist in (("WING", "WGSCHR"), ("HORIZONTAL TAIL", "HTSCHR")):
        if surface in slopes:
            nl.setdefault(namelist, {})["CLALPA"] = (slopes[surface],)
    mach = case.get("FLTCON", "MACH")
    return nl, case.dim, float(mach[0] if isinstance(mach, tuple) else mach)  # type: ignore[arg-type]


@pytest.mark.parametrize("name", ["Navion", "Citation_simple"])
def test_interference_and_exposed_wing_match_datcom_part_output(name: str) -> None:
    nl, dim, mach = _with_datcom_sections(name)
    e = estimate(nl, dim, machs=(mach,))  # type: ignore[arg-type]
    printed_part = part(name)
    assert e.parts["K_W(B)"][0] == pytest.approx(printed_part["K-W(B)"], rel=0.005)
    assert e.parts["K_B(W)"][0] == pytest.approx(printed_part["K-B(W)"], rel=0.03)
    assert e.parts["K_H(B)"][0] == pytest.approx(printed_part["K-H(B)"], rel=0.005)
    assert e.parts["K_B(H)"][0] == pytest.approx(printed_part["K-B(H)"], rel=0.03)
    # CLA-W(B) = K_W(B) (C_Lα)_e S_e/S, printed per degree
    cla_wb = e.parts["K_W(B)"][0] * e.parts["CLa_W_exposed"][0] / RAD_TO_DEG
    assert cla_wb == pytest.approx(printed_part["CLA-W(B)"], rel=0.005)


def test_wing_alone_and_wing_body_of_the_manuals_example_3() -> None:
    """User's-manual example 3 gives its section slope (CLALPA) and prints the build-up: the exposed wing alone and
    the wing-body, at Mach 0.6."""
    case = cases("ex3")[0]
    e = estimate(case.namelists, case.dim, machs=(0.6,))
    wing = printed("ex3", case.caseid or "", "WING ALONE", 0.6, "CLA")
    wb = printed("ex3", case.caseid or "", "WING-BODY", 0.6, "CLA")
    assert e.parts["CLa_W_exposed"][0] == pytest.approx(wing[0.0], rel=0.01)
    assert e.parts["CLa_WB"][0] == pytest.approx(wb[0.0], rel=0.01)
    wbh = printed("ex3", case.caseid or "", "WING-BODY-HORIZONTAL TAIL", 0.6, "CLA")
    assert e.values["CL_alpha"][0][0] == pytest.approx(wbh[0.0], rel=0.02)


def test_tail_terms_of_the_dynamic_derivatives_against_the_navion() -> None:
    """DATCOM 7.4.1.3/7.4.1.4 with DATCOM's own tail lift slope and downwash (printed by the Navion's PART output):
    the tail's C_mq, C_Lα̇ and C_mα̇ as the Navion's table prints them (its wing-body terms are small)."""
    p = part("Navion")
    case = cases("Navion")[0]
    tail_slope = (p["CLA-H(B)"] + p["CLA-B(H)"]) * RAD_TO_DEG  # per radian, referred to S
    arm = (23.2 - 8.03) / 5.7  # the tail's MAC quarter chord (printed X(MAC)) aft of XCG, over c̄
    deps = 0.662  # printed at α = 0
    cmq = printed("Navion", case.caseid or "", "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL", 0.158, "CMQ")
    clad = printed("Navion", case.caseid or "", "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL", 0.158, "CLAD")
    cmad = printed("Navion", case.caseid or "", "WING-BODY-VERTICAL TAIL-HORIZONTAL TAIL", 0.158, "CMAD")
    assert m.tail_pitch_damping(tail_slope, 1.0, arm) == pytest.approx(cmq[-2.0], rel=0.01)
    assert m.tail_alphadot_lift(tail_slope, 1.0, deps, arm) == pytest.approx(clad[0.0], rel=0.01)
    assert m.tail_alphadot_moment(tail_slope, 1.0, deps, arm) == pytest.approx(cmad[0.0], rel=0.01)


def test_downwash_gradient_of_example_3() -> None:
    """The estimate's dε/dα at the tail (4.4.1 at each α, along the wing's 4.1.3.3 lift), averaged over example 3's
    linear range, against the average of what Digital DATCOM holds there (its DUMP's DWSH(41…), 0.617 at −2° falling
    to 0.493 at 8°: tests/aerodynamics/data/datcom-runs/pitch): within 2 %."""
    import re
    from pathlib import Path

    dump = (Path(__file__).parent / "data" / "datcom-runs" / "pitch" / "ex3_dump.out").read_text()
    arrays: dict[str, dict[int, float]] = {}
    for array, index, value in re.findall(r"\b([A-Z]+)\(\s*(\d+)\)=\s*([-0-9.E+]+)", dump):
        arrays.setdefault(array, {}).setdefault(int(index), float(value))
    schedule = [arrays["B"][i] for i in range(23, 43) if arrays["B"][i] != 1e-30]
    case = cases("ex3")[0]
    e = estimate(case.namelists, case.dim, machs=(0.6,))
    theirs = [arrays["DWSH"][41 + schedule.index(a)] for a in e.alphas_deg]
    assert e.parts["deps_dalpha"][0] == pytest.approx(sum(theirs) / len(theirs), rel=0.02)


@settings(max_examples=30, deadline=None)
@given(st.sampled_from(["FT", "IN", "M", "CM"]))
def test_derivatives_do_not_depend_on_the_length_unit(dim: str) -> None:
    """Every estimated derivative is non-dimensional: the same deck in any DIM unit gives the same numbers (with a
    surface roughness, $OPTINS ROUGFC, too fine for 4.1.5.1's cut-off Reynolds number to apply in any of them: that
    cut-off compares the deck's lengths with a roughness DATCOM reads in inches or centimetres)."""
    case = cases("ex3")[0]
    namelists = {**case.namelists, "OPTINS": {**case.namelists["OPTINS"], "ROUGFC": 1.0e-9}}
    ref = estimate(namelists, case.dim, machs=(0.6,))
    other = estimate(namelists, dim, machs=(0.6,))
    for k, v in ref.values.items():
        assert [x for row in other.values[k] for x in row] == pytest.approx([x for row in v for x in row], rel=1e-9)


@pytest.mark.parametrize("name", ["Navion", "B-737", "Citation_simple", "ASW-20", "SenecaII"])
def test_the_empirical_section_slope_is_within_ten_percent_of_datcoms(name: str) -> None:
    """Without CLALPA the estimate takes 0.1/deg/β for a section (methods.py says why); Digital DATCOM's own
    section method printed these slopes for the wing and tails of five aircraft."""
    case = cases(name)[0]
    mach = case.get("FLTCON", "MACH")
    mach = float(mach[0] if isinstance(mach, tuple) else mach)  # type: ignore[arg-type]
    for surface, slope in section_slopes(name).items():
        assert m.section_slope_empirical(mach) / RAD_TO_DEG == pytest.approx(slope, rel=0.10), surface


@given(st.floats(0.5, 12.0), st.floats(0.5, 12.0), st.floats(0.0, 0.6), st.floats(0.0, 1.0))
def test_lift_curve_slope_grows_with_aspect_ratio_and_falls_with_sweep(a1: float, a2: float, mach: float,
                                                                        tan_sweep: float) -> None:
    """Physical monotonicity of 4.1.3.2: a larger aspect ratio lifts more per radian, a swept wing less, and no
    wing more than its section."""
    section = 2 * math.pi / m.prandtl_glauert_beta(mach)
    lo, hi = sorted((a1, a2))
    assert m.lift_curve_slope(lo, mach, section, tan_sweep) <= m.lift_curve_slope(hi, mach, section, tan_sweep) + 1e-12
    assert m.lift_curve_slope(hi, mach, section, tan_sweep) <= m.lift_curve_slope(hi, mach, section, 0.0) + 1e-12
    assert m.lift_curve_slope(hi, mach, section, tan_sweep) < section


@given(st.floats(0.01, 0.5), st.floats(0.01, 0.5))
def test_a_fatter_body_carries_more_of_the_lift(t1: float, t2: float) -> None:
    lo, hi = sorted((t1, t2))
    assert m.interference(lo)[0] <= m.interference(hi)[0] + 1e-12
    assert m.interference(lo)[1] <= m.interference(hi)[1] + 1e-12


@given(st.floats(1.01, 50.0), st.floats(1.01, 50.0))
def test_apparent_mass_factor_grows_with_fineness_towards_one(f1: float, f2: float) -> None:
    lo, hi = sorted((f1, f2))
    assert 0.0 <= m.apparent_mass(lo) <= m.apparent_mass(hi) + 1e-12 < 1.0


def test_roll_damping_matches_datcoms_own_lifting_surface_values() -> None:
    """The vortex lattice (app/aerodynamics/vortex.py) against the wing roll damping Digital DATCOM printed: the
    Navion's "CLP(GAMMA=CL=0)" of its PART output, and example 5's wing-body C_lp at α = 0 (its body adds none),
    each with the section slope DATCOM used."""
    from app.aerodynamics.planform import Panel
    from app.aerodynamics.vortex import roll_damping

    mach = 0.158
    navion = Panel(7.29, 3.73, 16.7, 14.43, math.radians(1.0), 0.25)
    kappa = section_slopes("Navion")["WING"] * RAD_TO_DEG / (2 * math.pi / m.prandtl_glauert_beta(mach))
    assert roll_damping(navion, mach, kappa) == pytest.approx(-0.42661, rel=0.02)
    case = cases("ex5")[0]
    ex5 = Panel(1.16, 0.346, 1.5, 1.29, math.radians(45.0), 0.25)
    kappa5 = 0.131 * RAD_TO_DEG / (2 * math.pi / 0.8)
    printed_clp = printed("ex5", case.caseid or "", "WING-BODY", 0.6, "CLP")[0.0]
    assert roll_damping(ex5, 0.6, kappa5) * ex5.area / 2.25 == pytest.approx(printed_clp, rel=0.03)


def test_the_lattice_tends_to_strip_theory_on_a_very_long_wing() -> None:
    """At large aspect ratio the roll damping of a tapered wing tends to strip theory's −(2π/12)(1 + 3λ)/(1 + λ)
    (the lattice's own sections are thin-airfoil sections)."""
    from app.aerodynamics.planform import Panel
    from app.aerodynamics.vortex import converged

    for lam in (1.0, 0.5, 0.25):
        chord = 4.0 / (400.0 * (1 + lam))
        wing = Panel(chord, lam * chord, 1.0, 1.0, 0.0, 0.25)
        assert converged(wing).cl_p == pytest.approx(-2 * math.pi / 12 * (1 + 3 * lam) / (1 + lam), rel=0.02)


@pytest.mark.parametrize(("aspect", "taper", "sweep_deg", "mach"), [(4, 0.3, 45, 0.0), (4, 0.3, 45, 0.6), (8, 0.4, 30, 0.3),
                                                                   (3, 0.5, 35, 0.5)])
def test_the_lattice_lift_slope_agrees_with_the_handbook_formula(aspect: float, taper: float, sweep_deg: float,
                                                                 mach: float) -> None:
    """Two independent routes to a swept wing's lift-curve slope: the lattice (with the Prandtl-Glauert stretch)
    and DATCOM 4.1.3.2's formula, within 3 %."""
    from app.aerodynamics.planform import Panel
    from app.aerodynamics.vortex import converged

    chord = 4.0 / (aspect * (1 + taper))
    wing = Panel(chord, taper * chord, 1.0, 1.0, math.radians(sweep_deg), 0.25)
    formula = m.lift_curve_slope(wing.aspect, mach, 2 * math.pi / m.prandtl_glauert_beta(mach), wing.tan_sweep(0.5))
    assert converged(wing, mach).cl_alpha == pytest.approx(formula, rel=0.03)


def test_roll_damping_dihedral_factor_is_the_navions() -> None:
    """The Navion's PART output prints CLP(GAMMA)/CLP(GAMMA=0) = 1.0298 for its 8.5° dihedral, the wing root
    1.65 ft below the moment centre (ZW −2.12, ZCG −0.47) and a 33.4 ft span."""
    assert m.roll_damping_dihedral_factor((-2.12 + 0.47) / 33.4, math.radians(8.5)) == pytest.approx(1.0298, abs=1e-4)


def test_the_lattice_pitching_derivatives_tend_to_thin_airfoil_theory() -> None:
    """A very long rectangular wing pitching: quasi-steady thin-airfoil theory gives, per radian and per qc/2V,
    C_Lα = 2π and C_mα = −π/2 about the leading edge, C_Lq = 3π about it and C_mq = −π/4 about the quarter chord.
    (The estimate uses DATCOM 7.1.1.1 for C_Lq, whose ½ + 2x̄/c̄ is not this theory's 1 + 2x̄/c̄:
    docs/estimation.md, "The methods".)"""
    from app.aerodynamics.planform import Panel
    from app.aerodynamics.vortex import converged

    chord = 4.0 / 400.0
    wing = Panel(chord, chord, 1.0, 1.0, 0.0, 0.25)
    le = converged(wing, x_ref=0.0, n_span=8, n_chord=16)
    assert le.cl_alpha == pytest.approx(2 * math.pi, rel=0.02)
    assert le.cm_alpha == pytest.approx(-math.pi / 2, rel=0.02)
    assert le.cl_q == pytest.approx(3 * math.pi, rel=0.02)
    quarter = converged(wing, x_ref=chord / 4, n_span=8, n_chord=16)
    assert quarter.cm_q == pytest.approx(-math.pi / 4, rel=0.02)
    assert abs(quarter.cm_alpha) < 0.01


def test_the_estimate_of_the_navion_carries_its_roll_damping_parts() -> None:
    """The estimate's parts say how C_lp was built: the wing's own (per its area and span, the empirical section
    slope) and the dihedral factor DATCOM prints for the Navion."""
    case = cases("Navion")[0]
    e = estimate(case.namelists, case.dim)
    assert e.parts["Clp_dihedral_factor"][0] == pytest.approx(1.0298, abs=1e-4)
    assert -0.45 < e.parts["Clp_wing_zero_lift"][0] < -0.38  # DATCOM's −0.4266 with its own (10 % steeper) section slope
    assert e.values["Cl_p"][0][0] == pytest.approx(e.parts["Clp_wing_zero_lift"][0] * 1.0298, rel=0.03)  # the tail adds ~1 %
