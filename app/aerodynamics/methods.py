"""The USAF Stability and Control DATCOM methods, subsonic (docs/estimation.md, "The methods"; the handbook is
USAF-DATCOM in docs/references.md, cited here by its section numbers). Each function is one method, written from
the handbook's equations; every input and output is non-dimensional unless its unit is given in brackets.
Derivatives are per radian.

Approximations (each also listed in an estimate's notes when it is used):
- ``section_slope_empirical``: without a given section slope (``CLALPA``) and without a NACA section that
  ``sections.section_lift_slope`` reads (DATCOM 4.1.1.2's own method), the slope measured NACA sections
  cluster around, 0.1 per degree (Abbott and von Doenhoff's section data), with the Prandtl-Glauert factor.
  Against the section slopes Digital DATCOM printed for five aircraft it is within ±10 %
  (thin-airfoil theory's 2π/β is 10 % high on average).
- ``apparent_mass``: Munk's apparent-mass factor (k₂ − k₁) of the body taken as that of the prolate spheroid of
  the body's fineness ratio (Lamb, Hydrodynamics §373), which is what DATCOM's chart of (k₂ − k₁) plots.
"""

from __future__ import annotations

import math


def prandtl_glauert_beta(mach: float) -> float:
    """β = √(1 − M²), subsonic only."""
    if not 0.0 <= mach < 1.0:
        raise ValueError(f"Mach {mach} is not subsonic")
    return math.sqrt(1.0 - mach * mach)


SECTION_SLOPE_PER_DEG = 0.1  # [1/deg] at low Mach: the empirical mean of NACA sections (see the module)


def section_slope_thin_airfoil(mach: float) -> float:
    """Section lift-curve slope [1/rad] by thin-airfoil theory: 2π/β."""
    return 2.0 * math.pi / prandtl_glauert_beta(mach)


def section_slope_ratio(section_slope: float, mach: float) -> float:
    """κ = (c_lα)_M / (2π/β): a section's lift-curve slope [1/rad] over thin-airfoil theory's at the same Mach, the
    parameter of DATCOM 4.1.3.2 and of its lifting-surface charts."""
    return section_slope / section_slope_thin_airfoil(mach)


def section_slope_empirical(mach: float) -> float:
    """Section lift-curve slope [1/rad]: 0.1 per degree at low Mach, over β (an approximation, see the module)."""
    return SECTION_SLOPE_PER_DEG * 180.0 / math.pi / prandtl_glauert_beta(mach)


def lift_curve_slope(aspect: float, mach: float, section_slope: float, tan_half_chord_sweep: float) -> float:
    """Wing lift-curve slope [1/rad], DATCOM 4.1.3.2 (subsonic, straight-tapered, below the critical Mach):

        C_Lα = 2πA / (2 + √(A²β²/κ² (1 + tan²Λ_c/2 / β²) + 4)),   κ = (c_lα)_M / (2π/β),

    with the section slope (c_lα)_M [1/rad] at the same Mach number."""
    beta = prandtl_glauert_beta(mach)
    kappa = section_slope_ratio(section_slope, mach)
    root = math.sqrt(aspect ** 2 * beta ** 2 / kappa ** 2 * (1.0 + tan_half_chord_sweep ** 2 / beta ** 2) + 4.0)
    return 2.0 * math.pi * aspect / (2.0 + root)


def interference(tau: float) -> tuple[float, float]:
    """(K_W(B), K_B(W)) for a wing on a body of radius r, τ = r/s (s the semispan from the body axis); DATCOM
    4.3.1.2, from slender-body theory (Pitts, Nielsen and Kaattari, NACA Report 1307):

        K_W(B) = (2/π) [(1 + τ⁴)(½ arctan(½(1/τ − τ)) + π/4) − τ²((1/τ − τ) + 2 arctan τ)] / (1 − τ)²
        K_B(W) = (1 − τ²)²/(1 − τ)² − K_W(B)

    the lift of the panels in the presence of the body, and that carried over onto the body, each as a ratio to
    the lift of the exposed panels joined together alone."""
    if tau <= 0.0:
        return 1.0, 0.0
    if tau >= 1.0:
        raise ValueError(f"body radius / semispan = {tau} ≥ 1: no exposed panel")
    a = 1.0 / tau - tau
    kwb = (2.0 / math.pi) * ((1.0 + tau ** 4) * (0.5 * math.atan(0.5 * a) + math.pi / 4.0)
                             - tau ** 2 * (a + 2.0 * math.atan(tau))) / (1.0 - tau) ** 2
    return kwb, (1.0 - tau ** 2) ** 2 / (1.0 - tau) ** 2 - kwb


def apparent_mass(fineness: float) -> float:
    """Munk's apparent-mass factor k₂ − k₁ of a prolate spheroid of fineness ratio l/d (Lamb §373): with
    e = √(1 − 1/f²), α₀ = 2(1 − e²)/e³ (½ ln((1 + e)/(1 − e)) − e), β₀ = 1/e² − (1 − e²)/(2e³) ln((1 + e)/(1 − e)),
    k₁ = α₀/(2 − α₀), k₂ = β₀/(2 − β₀). The curve of DATCOM 4.2.1.1's chart of (k₂ − k₁) against fineness."""
    if fineness <= 1.0:
        return 0.0
    e = math.sqrt(1.0 - 1.0 / fineness ** 2)
    log = math.log((1.0 + e) / (1.0 - e))
    a0 = 2.0 * (1.0 - e * e) / e ** 3 * (0.5 * log - e)
    b0 = 1.0 / (e * e) - (1.0 - e * e) / (2.0 * e ** 3) * log
    return float(b0 / (2.0 - b0) - a0 / (2.0 - a0))


def nose_lift_slope(k2_k1: float, area_at_end: float, s_ref: float) -> float:
    """Normal-force slope [1/rad] of a body nose ending at cross-section ``area_at_end`` [m²], referred to
    ``s_ref`` [m²]: 2 (k₂ − k₁) S/S_ref (slender-body theory, the linear term of DATCOM 4.2.1.1)."""
    return 2.0 * k2_k1 * area_at_end / s_ref


def wing_pitch_rate_lift(lift_slope: float, x_ac_aft_of_cg_over_c: float) -> float:
    """C_Lq of a wing [1/rad] per its own area and mean chord, DATCOM 7.1.1.1 (subsonic):
    C_Lq = (½ + 2 x̄/c̄) C_Lα, x̄ the distance of the aerodynamic centre aft of the moment centre."""
    return (0.5 + 2.0 * x_ac_aft_of_cg_over_c) * lift_slope


def tail_pitch_rate_lift(tail_lift_slope: float, eta: float, arm_over_c: float) -> float:
    """C_Lq of a horizontal tail [1/rad], DATCOM 7.4.1.1: 2 (C_Lα)_H η_H l_H/c̄, with the tail's lift slope
    referred to the reference area and l_H the tail's aerodynamic centre aft of the moment centre."""
    return 2.0 * tail_lift_slope * eta * arm_over_c


def tail_pitch_damping(tail_lift_slope: float, eta: float, arm_over_c: float) -> float:
    """C_mq of a horizontal tail [1/rad], DATCOM 7.4.1.3: −2 (C_Lα)_H η_H (l_H/c̄)²."""
    return -2.0 * tail_lift_slope * eta * arm_over_c ** 2


def tail_alphadot_lift(tail_lift_slope: float, eta: float, downwash: float, arm_over_c: float) -> float:
    """C_Lα̇ of a horizontal tail [1/rad], DATCOM 7.4.1.4: 2 (C_Lα)_H η_H (dε/dα) l_H/c̄ (the lag of the
    downwash reaching the tail)."""
    return 2.0 * tail_lift_slope * eta * downwash * arm_over_c


def tail_alphadot_moment(tail_lift_slope: float, eta: float, downwash: float, arm_over_c: float) -> float:
    """C_mα̇ of a horizontal tail [1/rad], DATCOM 7.4.1.4: −2 (C_Lα)_H η_H (dε/dα) (l_H/c̄)²."""
    return -2.0 * tail_lift_slope * eta * downwash * arm_over_c ** 2


def roll_damping_dihedral_factor(z_over_b: float, dihedral: float) -> float:
    """(C_lp)_Γ / (C_lp)_Γ=0 of a wing with dihedral Γ [rad] whose root chord is z above the moment centre, over
    the span b; DATCOM 7.1.2.1: 1 − 4 (z/b) sin Γ + 12 (z/b)² sin² Γ."""
    sg = math.sin(dihedral)
    return 1.0 - 4.0 * z_over_b * sg + 12.0 * z_over_b ** 2 * sg ** 2


def tail_roll_damping(tail_roll_damping_own: float, area_ratio: float, span_ratio: float) -> float:
    """The horizontal tail's part of a configuration's C_lp, DATCOM 7.4.2.1: ½ (C_lp)_H (S_H/S)(b_H/b)², with the
    tail's own roll damping referred to its own area and span."""
    return 0.5 * tail_roll_damping_own * area_ratio * span_ratio ** 2


# The lateral-directional methods (DATCOM Section 5), per radian of sideslip.

def wing_dihedral_side_force(dihedral: float) -> float:
    """C_Yβ of a wing's dihedral Γ [rad], referred to the wing's area, DATCOM 5.1.1.1: −0.0001 per degree of
    sideslip and degree of dihedral, −0.0001 (180/π)² Γ per radian."""
    return -0.0001 * (180.0 / math.pi) ** 2 * abs(dihedral)


def wing_yaw_stiffness_per_lift_squared(aspect: float, tan_quarter_sweep: float, x_bar: float) -> float:
    """C_nβ/C_L² of a wing [1/rad], on its own area and span, DATCOM 5.1.3.1 (subsonic, below the stall):

        C_nβ/C_L² = 1/(4πA) − tan Λ/(πA(A + 4 cos Λ)) [cos Λ − A/2 − A²/(8 cos Λ) + 6 x̄ sin Λ/A],

    Λ the quarter-chord sweep and x̄ the distance of the moment centre aft of the wing's aerodynamic centre
    over the mean aerodynamic chord."""
    cos = 1.0 / math.sqrt(1.0 + tan_quarter_sweep ** 2)
    sin = tan_quarter_sweep * cos
    bracket = cos - aspect / 2.0 - aspect ** 2 / (8.0 * cos) + 6.0 * x_bar * sin / aspect
    return 1.0 / (4.0 * math.pi * aspect) - tan_quarter_sweep / (math.pi * aspect * (aspect + 4.0 * cos)) * bracket


def sidewash(sv_over_s: float, cos_quarter_sweep: float, zw_over_d: float, aspect: float) -> float:
    """(1 + dσ/dβ) q_v/q at a vertical tail, DATCOM 5.4.1.1 (the empirical sidewash and dynamic-pressure ratio of
    a single tail on a wing-body): 0.724 + 3.06 (S_v/S)/(1 + cos Λ_c/4) + 0.4 z_w/d + 0.009 A, with the wing's
    quarter-chord sweep and aspect ratio, z_w the distance of the wing root below the body axis and d the body's
    maximum depth."""
    return 0.724 + 3.06 * sv_over_s / (1.0 + cos_quarter_sweep) + 0.4 * zw_over_d + 0.009 * aspect


def body_yaw_moment_munk(k2k1: float, volume: float, base_area: float, base_arm: float, s_ref: float,
                         b_ref: float) -> float:
    """C_nβ [1/rad] of a body of revolution by potential flow (Munk's airship theory, NACA Report 184; the
    slender-body moment of DATCOM 4.2.2.1 without its viscous cut-off), about a moment centre ``base_arm`` [m]
    ahead of the base: −2 (k₂ − k₁) [V − S_base l_base]/(S b), V [m³] the body's volume and S_base [m²] its base
    area. Destabilising (negative) for any body longer than it is wide."""
    return -2.0 * k2k1 * (volume - base_area * base_arm) / (s_ref * b_ref)


def wing_zero_lift_moment(aspect: float, quarter_sweep: float, section_moment: float) -> float:
    """C_m0 of an untwisted wing about the quarter chord of its mean aerodynamic chord, on its own area and chord,
    DATCOM 4.1.4.1: A cos²Λ/(A + 2 cos Λ) c_m0, Λ the quarter-chord sweep, c_m0 its section's zero-lift moment (its
    twist and Mach-number terms, read from charts, are not included)."""
    c = math.cos(quarter_sweep)
    return aspect * c * c / (aspect + 2.0 * c) * section_moment


def wing_pitch_damping(section_slope_incompressible: float, aspect: float, quarter_sweep: float, x_bar: float,
                       mach: float) -> float:
    """C_mq of a wing [1/rad] on its own area and mean aerodynamic chord, about a moment centre x̄ c̄ ahead of its
    aerodynamic centre (x̄ the aerodynamic centre's distance aft of the moment centre over c̄), DATCOM 7.1.1.2 as
    Digital DATCOM evaluates it (SUBPAW, datcom.f lines 29387-29400):

        C_mq,M=0 = −0.7 c_lα,M=0 cos Λ [A (½ x̄ + 2 x̄²)/(A + 2 cos Λ) + A³ tan²Λ/(24 (A + 6 cos Λ)) + ⅛],

    and above M = 0.2 times [A³ tan²Λ/(A B + 6 cos Λ) + 3/B] / [A³ tan²Λ/(A + 6 cos Λ) + 3], B = √(1 − M² cos²Λ),
    with the section's incompressible lift slope c_lα,M=0 [1/rad] and Λ the quarter-chord sweep [rad]."""
    c, tan2 = math.cos(quarter_sweep), math.tan(quarter_sweep) ** 2
    a3 = aspect ** 3 * tan2
    low = -0.7 * section_slope_incompressible * c * (aspect * (0.5 * x_bar + 2.0 * x_bar ** 2) / (aspect + 2.0 * c)
                                                     + a3 / (24.0 * (aspect + 6.0 * c)) + 0.125)
    if mach <= 0.2:
        return low
    b = math.sqrt(1.0 - mach * mach * c * c)
    return (a3 / (aspect * b + 6.0 * c) + 3.0 / b) / (a3 / (aspect + 6.0 * c) + 3.0) * low


def body_pitch_terms(lift_slope: float, moment_slope: float, length: float, x_cg: float, volume: float,
                     centroid: float, max_area: float, base_area: float, s_ref: float,
                     c_ref: float) -> tuple[float, float, float, float]:
    """(C_Lq, C_mq, C_Lα̇, C_mα̇) [1/rad] of a body, referred to S and c̄, DATCOM 7.2.1.1, 7.2.1.2 and 7.2.1.3 as
    Digital DATCOM evaluates them subsonic (DYNBOD, datcom.f lines 8942-8967; S_b' of lines 1894-1900), from the
    body's C_Lα and C_mα (about the moment centre) [1/rad] on S and c̄, its length l_B [m], the moment centre x_cg
    [m] from its nose, its volume V_B [m³] and the volume's centroid x_c [m] from the nose, its largest and base
    cross-sections [m²]: with x_m = x_cg/l_B, τ = V_B/(S_max l_B), S_b' = max(S_base, 0.3 S_max), k = S_b'/S,

        C_Lq = 2 C_Lα (1 − x_m) k (l_B/c̄)²,
        C_mq = 2 C_mα [(1 − x_m)² − τ (x_c/l_B − x_m)]/(1 − x_m − τ) k (l_B/c̄)²,
        C_Lα̇ = 2 C_Lα τ k l_B/c̄,    C_mα̇ = 2 C_mα τ (x_c/l_B − x_m)/(1 − x_m − τ) k (l_B/c̄)²

    (the program's scaling: its C_Lα and C_mα are already on S and c̄)."""
    xm = x_cg / length
    tau = volume / (max_area * length)
    k = max(base_area, 0.3 * max_area) / s_ref
    ratio = length / c_ref
    den = 1.0 - xm - tau
    cl_q = 2.0 * lift_slope * (1.0 - xm) * k * ratio ** 2
    cm_q = 2.0 * moment_slope * ((1.0 - xm) ** 2 - tau * (centroid / length - xm)) / den * k * ratio ** 2
    cl_ad = 2.0 * lift_slope * tau * k * ratio
    cm_ad = 2.0 * moment_slope * tau * (centroid / length - xm) / den * k * ratio ** 2
    return cl_q, cm_q, cl_ad, cm_ad
