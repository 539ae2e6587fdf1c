"""The lift and moment along α of bodies, wing-bodies and their tails against Digital DATCOM's printed tables (the
kept runs of tests/aerodynamics/data/datcom-runs): the body's viscous cross-flow (4.2.1.2), a low-aspect-ratio
wing's lift along 4.1.3.3 to 4.1.3.4's low-aspect-ratio maximum, the wing's axial force at its height in the
wing-body's moment and the tail's lift along α (WBCM, WBTAIL); and the closed-form properties of the cross-flow."""

from __future__ import annotations

import numpy as np
import pytest

from app.aerodynamics.body_lift import crossflow, potential_end
from app.aerodynamics.charts import chart
from app.aerodynamics.planform import Body
from app.aerodynamics.wing_lift import low_aspect_max_lift
from tests.helpers import datcom_accuracy as acc


def _worst(family: str, label: str, name: str) -> float:
    """The largest |error| of ``name`` over every printed (Mach, α) of one kept run (relative for a derivative, the
    difference for C_L and C_m: ``datcom_accuracy``)."""
    out = next((acc.RUNS / family).glob(f"{label}.out*"))
    result = acc.compare_print(family, label, acc.read_text(out), (acc.RUNS / family / f"{label}.inp").read_text())[0]
    errors = [abs(p.error) for p in result.points if p.name == name]
    assert errors, name
    return max(errors)


@pytest.mark.parametrize(("family", "label", "name", "within"), [
    # the body alone: DATCOM's C_Lα grows from 1.08 to 1.47 per rad over −2…8° with the cross-flow (−27 % without)
    ("body", "body-18", "CL_alpha", 0.02), ("body", "body-18", "Cm_alpha", 0.02), ("body", "body-18", "CL", 0.003),
    # a wing of aspect ratio 2.6 on a body: its lift along 4.1.3.3 (C_L 0.06 low at 8° when linear)
    ("wing-body", "wing-body-14", "CL", 0.01), ("wing-body", "wing-body-14", "CL_alpha", 0.02),
    # the body alone's lift with the panels' (WBLIFT): DATCOM's C_Lα 9 % below the nose's lift ahead of the panels
    ("wing-body", "wing-body-24", "CL_alpha", 0.01), ("wing-body", "wing-body-24", "CL", 0.002),
    # a cranked wing at 2° incidence, lifting with k_W(B) + k_B(W): its C_L 0.018 high with K_W(B) + K_B(W)
    ("wing-body", "wing-body-06", "CL", 0.003),
    # the moment as WBCM sums it (the panels' normal force at the wing alone's centre of pressure, the carry-over's
    # at its own, the incidence's with k): a cranked wing and a double delta at 2° and 1° of incidence, whose
    # moment at α = −i_W leaves the panels' incidence lift out (the wing alone's lift nil there), and a
    # symmetrical section at 2°: C_mα 62 %, 69 % and 19 % off before (wing-body-22's 15 % at α = 4°, where DATCOM's
    # C_mα crosses zero, is 0.013 per rad)
    ("wing-body", "wing-body-22", "Cm_alpha", 0.16), ("wing-body", "wing-body-22", "Cm", 0.002),
    ("wing-body", "wing-body-12", "Cm_alpha", 0.075), ("wing-body", "wing-body-16", "Cm_alpha", 0.05),
    ("wing-body", "wing-body-06", "Cm_alpha", 0.11), ("wing-body", "wing-body-06", "Cm", 0.006),
    # a cambered 18 % section at M cos Λ_c/4 = 0.46: its zero lift −4.39° × 0.930 of figure 4.1.3.1-5 (DATCOM's
    # B(49) −4.086°, YAG1 = A(137) 0.930336 in its DUMP), C_L 0.037 high at Mach 0.49 with the low-speed angle
    ("wing-body", "wing-body-05", "CL", 0.012),
    # 3.5° of washout: the zero lift's shift and the zero-lift moment's as the program reads its charts (C_L 0.013
    # and C_m 0.007 high with the vortex lattice's)
    ("wing-body", "wing-body-13", "CL", 0.003), ("wing-body", "wing-body-13", "Cm", 0.0015),
    # a low wing (z_W − z_cg = −0.30 c̄): its axial force turns DATCOM's C_mα from −0.49 to −0.17 per rad
    ("wing-body", "wing-body-19", "Cm", 0.004), ("wing-body", "wing-body-19", "Cm_alpha", 0.2),
    # a low-aspect-ratio wing and tail, the tail at −2° incidence behind a downwash of dε/dα 0.6-0.95
    ("wing-body-tail", "wing-body-tail-24", "CL", 0.02), ("wing-body-tail", "wing-body-tail-24", "CL_alpha", 0.02),
    ("wing-body-tail", "wing-body-tail-24", "Cm", 0.006),
])
def test_lift_and_moment_along_alpha_as_datcom_prints_them(family: str, label: str, name: str, within: float) -> None:
    assert _worst(family, label, name) <= within


def _cylinder() -> Body:
    """An ogive-cylinder-boattail body of fineness 10, of revolution."""
    x = (0.0, 0.5, 1.0, 2.0, 3.0, 7.0, 8.5, 10.0)
    r = (0.0, 0.25, 0.38, 0.5, 0.5, 0.5, 0.4, 0.3)
    return Body(x=x, r=r)


def test_the_cross_flow_is_odd_in_alpha_and_grows_with_its_square() -> None:
    """ΔC_L = 2 η c_dc sin² α ∫ r dx/S sign α: nothing at α = 0, antisymmetric, and four times as much at twice a
    small angle (c_dc = 1.2 held below M sin α = 0.2); its moment the same lift at the planform's centroid aft of x₀."""
    body, a = _cylinder(), np.radians([-4.0, -2.0, 0.0, 2.0, 4.0])
    lift, moment = crossflow(body, 0.3, a, 1.0, 1.0, 0.0)
    assert lift[2] == 0.0 and moment[2] == 0.0
    assert lift[0] == pytest.approx(-lift[4]) and lift[1] == pytest.approx(-lift[3])
    assert lift[4] / lift[3] == pytest.approx((np.sin(a[4]) / np.sin(a[3])) ** 2)
    x0 = potential_end(body)
    assert 3.0 < x0 < 10.0  # behind the cylinder's start: 0.378 l + 0.527 x₁, x₁ where dS/dx is most negative
    arm = -moment[4] / lift[4]  # the moment centre at the nose: the centre of the cross-flow's lift
    assert x0 < arm < body.x[-1]


def test_a_low_aspect_ratio_wings_maximum_lift_reads_datcoms_charts() -> None:
    """4.1.3.4's low-aspect-ratio C_Lmax at the charts' points (CLMXBS's DATA): an unswept untapered wing of a sharp
    section (Δy 0) at (C₁ + 1) A cos Λ/β = 1.0 reads figure 4.1.3.4-23A's 1.58, less 24A's 0.11 at (C₂ + 1) A tan Λ
    = 0 and Mach 0.2 (the aspect ratio taken that puts the wing at the abscissa 1.0); a section thickest aft of
    35 % of the chord reads figure 4.1.3.4-23B's 1.37 there."""
    c1, c2 = chart("4.1.3.4-24A_C1")(1.0), chart("4.1.3.4-24B_C2")(1.0)
    beta = np.sqrt(1.0 - 0.2 ** 2)
    aspect = 1.0 * beta / (c1 + 1.0)
    base = chart("4.1.3.4-23A_CLmax_low_base")(0.0, 1.0)
    assert base == pytest.approx(1.58)
    assert chart("4.1.3.4-24A_dCLmax_low")(0.2, 0.0 * (c2 + 1.0)) == pytest.approx(-0.11)
    assert low_aspect_max_lift(aspect, 1.0, 0.0, 0.2, 0.0, 0.3) == pytest.approx(1.58 - 0.11)
    assert low_aspect_max_lift(aspect, 1.0, 0.0, 0.2, 0.0, 0.4) == pytest.approx(1.37 - 0.11)


def test_a_cambered_bodys_lift_and_moment_in_the_wing_body_are_the_body_alones() -> None:
    """The Citation's wing-body (its first case, the public print): a body given by ZU/ZL, whose lift and moment in
    WBLIFT and WBCM are the asymmetric-body routine's (4.2.1.2, ``cambered_body``: a zero-lift moment of +0.029 at
    the moment centre): C_m within 0.002 of DATCOM's and C_mα within 2 % over −2…8° (with the straight body's
    slender-body terms C_m was 0.033 low and C_mα 26 % high), C_Lα within 3 %."""
    text = (acc.PUBLIC / "Citation.out").read_text()
    result = next(r for r in acc.compare_print(acc.PUBLIC_FAMILY, "Citation", text) if "FLAPS" in r.label)
    for name, within in (("Cm", 0.002), ("Cm_alpha", 0.02), ("CL_alpha", 0.03)):
        errors = [abs(p.error) for p in result.points if p.name == name]
        assert errors and max(errors) <= within, (name, max(errors))
