"""The chart methods of the static lateral-directional derivatives C_Yβ, C_nβ, C_lβ, subsonic, as Digital DATCOM
applies USAF DATCOM's Section 5 (routine SUBLAT of its source, with the geometry of routine M29O35): the charts are
``app/aerodynamics/charts/*.csv`` (their headers name the DATA statements), looked up with the extrapolation each
of the program's calls asks for (``app.aerodynamics.charts``). The geometry is taken as the program takes
it; where that departs from the handbook's words it is said at the function.

Every result per radian of sideslip; lengths [m], angles [rad] unless a name says [deg].

Pure Python and numpy: frozen dataclasses in and out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.cambered_body import planform_slopes
from app.aerodynamics.charts import CLAMP, LINEAR, QUADRATIC, chart
from app.aerodynamics.planform import Body, Panel

DEG = 180.0 / math.pi  # [deg/rad]


def surface_side_force(surface: Panel, dihedral: float, mach: float, kappa: float, cl: float,
                       cl_mach0: float | None = None) -> float:
    """C_Yβ [1/rad] on S of a lifting surface alone at its lift coefficient ``cl`` on S, DATCOM 5.1.1.1 as SUBLAT
    codes it (datcom.f lines 28830-28840):

        K_M [C_L,0² 6 tan Λ sin Λ/(πA (A + 4 cos Λ)) − 0.0001 (180/π)² |Γ|] C_L/C_L,0,
        K_M = (A + 4 cos Λ)/(A B + 4 cos Λ),  B = √(1 − M² cos²Λ),

    Λ the quarter-chord sweep, A the theoretical planform's aspect ratio, C_L,0 the surface's lift at Mach 0 (the
    program's own lift curve there, routine CLMCH0, with the section slope of the Mach number; here C_L times the
    ratio of 4.1.3.2's slopes, at Mach 0 with κ/β, or ``cl_mach0`` where the caller has that curve); 0 at zero
    lift, as the program sets it. The program multiplies
    the dihedral's term, too, by K_M and C_L/C_L,0, and refers it to S, not to the surface's area (the horizontal
    tail's side force, HT(141))."""
    if cl == 0.0:
        return 0.0
    a = surface.aspect
    tan_q = surface.tan_sweep(0.25)
    cos_q = 1.0 / math.sqrt(1.0 + tan_q * tan_q)
    beta = math.sqrt(max(1.0 - mach * mach, 1e-6))
    cl0 = cl_mach0 if cl_mach0 is not None and cl_mach0 != 0.0 else \
        cl * lift_slope(a, 1.0, kappa / beta, surface.tan_sweep(0.5)) / lift_slope(a, beta, kappa, surface.tan_sweep(0.5))
    k_m = (a + 4.0 * cos_q) / (a * math.sqrt(1.0 - (mach * cos_q) ** 2) + 4.0 * cos_q)
    per_lift2 = 6.0 * tan_q * (tan_q * cos_q) / (math.pi * a * (a + 4.0 * cos_q))
    return k_m * (cl0 * cl0 * per_lift2 - 0.0001 * DEG ** 2 * abs(dihedral)) * cl / cl0


def lift_at_mach_zero(surface: Panel, mach: float, kappa: float, kappa_mach0: float | None, lift: float,
                      cl: np.ndarray, zero_shift: float) -> tuple[float, ...]:
    """5.1.1.1's C_L,0 on S at each α of a wing whose lift at Mach 0 is not its lift ``cl`` at ``mach`` times 4.1.3.2's
    slope ratio on the same section (``surface_side_force``'s own): the program's Mach-0 lift (CLMCH0, datcom.f lines
    4122-4150) runs from the zero lift at Mach 0, ``zero_shift`` [rad] below the Mach number's (a cambered section's
    before figure 4.1.3.1-5 moves it, or one given by CLI and CLAMO), on the section's κ at Mach 0 ``kappa_mach0``
    (CLAMO's; κ/β where None): here ``cl`` moved by ``lift`` [1/rad on S] times the shift, times the slope ratio
    (example 2's straight wing, CLAMO 0.105/deg: its C_Yβ within 1.5 % at every α of −2…8°, where the same
    section's gave −19…+4 %)."""
    beta = math.sqrt(max(1.0 - mach * mach, 1e-6))
    kappa0 = kappa_mach0 if kappa_mach0 is not None else kappa / beta
    ratio = lift_slope(surface.aspect, 1.0, kappa0, surface.tan_sweep(0.5)) / lift_slope(
        surface.aspect, beta, kappa, surface.tan_sweep(0.5))
    return tuple(float(x) for x in ratio * (np.asarray(cl) + lift * zero_shift))


def lift_slope(aspect: float, beta: float, kappa: float, tan_half_chord: float) -> float:
    """4.1.3.2's C_Lα [1/rad] of a straight-tapered planform at Prandtl-Glauert β with the section's κ."""
    return 2.0 * math.pi * aspect / (2.0 + math.sqrt(aspect ** 2 * beta ** 2 / kappa ** 2
                                                     * (1.0 + tan_half_chord ** 2 / beta ** 2) + 4.0))


def wing_height_below_axis(wing: Panel, dihedral: float, incidence: float = 0.0) -> float:
    """z_w [m] of 5.2.1.1's K_i, positive below: M29O35 lines 20130-20131 take −ZW (the wing's height above the
    deck's reference line, which the program takes as the body's axis), lowered by the incidence's drop of the
    exposed root's quarter chord and raised by the dihedral over the body's half-width, SSPN − SSPNE."""
    e = wing.exposed()
    quarter = e.x_apex - wing.x_apex + 0.25 * e.root_chord
    return -wing.z + quarter * math.sin(incidence) - wing.body_semiwidth * math.tan(dihedral)


def wing_body_side_force_factor(z_below: float, body_width: float) -> float:
    """K_i of DATCOM 5.2.1.1 (figure 5.2.1.1-7), as the program codes it (SUBLAT lines 29024-29031): two straight
    lines in z_w/(d/2), 1 + 0.49 z_w/(d/2) for a wing below the axis and 1 − 0.85 z_w/(d/2) above it, continued
    beyond the body's top and bottom (|z_w| > d/2) rather than held; d = 2 (SSPN − SSPNE) (line 20133)."""
    arg = 2.0 * z_below / body_width
    return 1.0 + 0.49 * arg if arg >= 0.0 else 1.0 - 0.85 * arg


@dataclass(frozen=True)
class FinSlope:
    """5.3.1.1's vertical-tail side-force slope and its parts: A_v(B)/A_v (figure 22A), A_v(HB)/A_v(B) (22B), K_H
    (22C), the effective aspect ratio, C_Lα,v [1/rad], k_v (22D) and 5.4.1.1's sidewash factor."""

    av_b_ratio: float
    av_hb_ratio: float
    k_h: float
    aspect_eff: float
    lift_slope: float
    k_v: float
    sidewash: float

    @property
    def side_force_on_fin(self) -> float:
        """C_Yβ,v on the one panel's area [1/rad]: −k_v C_Lα,v (1 + dσ/dβ) q_v/q."""
        return -self.k_v * self.lift_slope * self.sidewash


def fin_slope(fin: Panel, section_slope: float, mach: float, tail: Panel | None, wing: Panel | None,
              body_depth: float, wing_below: float = 0.0, tail_incidence: float = 0.0) -> FinSlope:
    """The vertical panel's C_Lα,v by DATCOM 5.3.1.1 as SUBLAT takes it (lines 29097-29127):

    - A_v = SSPN²/S_v, S_v the one panel's theoretical area (from the body axis);
    - A_v(B)/A_v from figure 22A at the panel's taper (held at the chart's 0.6 and 1.0) and b_v/2r₁ with
      2r₁ = 2 (SSPN − SSPNE);
    - with a horizontal tail at or above the axis (ZH ≥ 0), A_v(HB)/A_v(B) from 22B at x̄/c_v (x̄ from the fin's
      leading edge at the tail's height to the tail's quarter-MAC, c_v the fin's chord there, M29O35 lines
      20165-20166) and −ZH/b_v, and K_H from 22C at S_H/S_v (S_H the tail's theoretical area); otherwise K_H = 0.
      ZH is the height of the tail's quarter-MAC as SUBLAT turns it by the tail's incidence ``tail_incidence``
      (ALIH, lines 29108-29109: ZH − ((SSPN − SSPNE) tan Λ_LE + x̄_c/4 of the exposed panel) sin i_h), the deck's ZH
      in x̄/c_v;
    - A_eff = (A_v(B)/A_v) A_v [1 + K_H (A_v(HB)/A_v(B) − 1)];
    - C_Lα,v = 2π A_eff / (2 + √(A_eff² β²/κ² (1 + tan²Λ_c/2/β²) + 4)) (4.1.3.2 with the section slope at Mach);
    - k_v from 22D at b_v/2r₁;
    - 5.4.1.1's sidewash 0.724 + 3.06 (S_v/S_w)/(1 + cos Λ_c/4) + 0.4 z_w/h + 0.009 A_w (line 29125; S_w the wing's
      theoretical area, z_w = ``wing_below`` = −ZW + (c_r/4) sin i_w (M29O35 line 20132), h the body's greatest depth),
      1 without a wing."""
    sv = fin.area / 2.0
    bv = fin.semispan
    r1x2 = 2.0 * (fin.semispan - fin.semispan_exposed)
    span_ratio = bv / r1x2 if r1x2 > 0.0 else 1e3
    av = bv * bv / sv
    av_b = chart("5.3.1.1-22A_Av_B_over_Av")(fin.taper, span_ratio)
    av_hb, k_h = 1.0, 0.0
    z_h = tail.z - (tail.exposed().x_quarter_mac() - tail.x_apex) * math.sin(tail_incidence) if tail else 0.0
    if tail is not None and z_h >= 0.0:
        chord = fin.root_chord - (fin.root_chord - fin.tip_chord) * tail.z / bv
        x_bar = tail.x_quarter_mac() - fin.x_apex - tail.z * fin.tan_sweep(0.0)
        av_hb = chart("5.3.1.1-22B_AvHB_over_AvB")(x_bar / chord, -z_h / bv, below=(CLAMP, CLAMP),
                                                   above=(QUADRATIC, CLAMP))
        k_h = chart("5.3.1.1-22C_KH")(tail.area / sv)
    aspect_eff = av_b * av * (1.0 + k_h * (av_hb - 1.0))
    beta = math.sqrt(max(1.0 - mach * mach, 1e-6))
    kappa_over_beta = section_slope / (2.0 * math.pi)
    root = math.sqrt(aspect_eff ** 2 / kappa_over_beta ** 2 * (1.0 + fin.tan_sweep(0.5) ** 2 / beta ** 2) + 4.0)
    lift_slope = 2.0 * math.pi * aspect_eff / (2.0 + root)
    k_v = chart("5.3.1.1-22D_k_v")(span_ratio)
    if wing is None:
        side = 1.0
    else:
        cos_q = 1.0 / math.sqrt(1.0 + wing.tan_sweep(0.25) ** 2)
        height = 0.4 * wing_below / body_depth if body_depth > 0.0 else 0.0
        side = 0.724 + 3.06 * (sv / wing.area) / (1.0 + cos_q) + height + 0.009 * wing.aspect
    return FinSlope(av_b, av_hb, k_h, aspect_eff, lift_slope, k_v, side)


def body_depths(body: Body, upper: tuple[float, ...] | None, lower: tuple[float, ...] | None) -> tuple[float, ...]:
    """The body's depth [m] at each station: ZU − ZL where the deck gives them (M29O35 line 20145), else twice the
    half-width."""
    if upper is not None and lower is not None and len(upper) == len(lower) == len(body.x):
        return tuple(u - lo for u, lo in zip(upper, lower, strict=True))
    return tuple(2.0 * r for r in body.r)


def planform_body_normal_slope(body: Body, s_ref: float) -> float:
    """C_Nα [1/rad] on S of a body whose deck gives ZU and ZL (a cambered or non-circular one), by DATCOM 4.2.1.2's
    planform method as Digital DATCOM takes it for such a body (routine BODOPT, METHOD 1; datcom.f lines
    1993-2019, 2154): K_p S_p/S (``cambered_body.planform_slopes``; S_p = 2 ∫ r dx on 20 equal steps, K_p from
    figure 4.2.1.2-36A at the planform's aspect ratio 4 r_max²/S_p). The program takes this slope, the one of its
    first α, for the body's C_Yβ in a wing-body (−K_i C_Nα, SUBLAT line 29032)."""
    return planform_slopes(body, body.x[0], s_ref, 1.0)[0]


def body_yaw_factor(body: Body, depths: tuple[float, ...], x_cg: float) -> float:
    """K_N [1/deg] of DATCOM 5.2.3.1 (figure 5.2.3.1-8, three charts in turn, SUBLAT lines 29035-29045) at
    l_B²/S_BS, x_m/l_B, √(h₁/h₂) and h/w; S_BS the body's side area (the trapezoidal integral of its depths), h₁, h₂
    its depths at l_B/4 and 3l_B/4 (linear between stations), h its greatest depth and w its greatest width
    (M29O35 lines 20141-20165)."""
    length = body.length
    side_area = float(np.trapezoid(depths, body.x))
    h1 = float(np.interp(body.x[0] + 0.25 * length, body.x, depths))
    h2 = float(np.interp(body.x[0] + 0.75 * length, body.x, depths))
    stage_a = chart("5.2.3.1-8A_KN_a")(length ** 2 / side_area, (x_cg - body.x[0]) / length,
                                       below=(QUADRATIC, LINEAR), above=(QUADRATIC, LINEAR))
    stage_b = chart("5.2.3.1-8B_KN_b")(math.sqrt(h1 / h2), stage_a, below=(QUADRATIC, CLAMP),
                                       above=(QUADRATIC, LINEAR))
    return chart("5.2.3.1-8C_KN")(max(depths) / (2.0 * max(body.r)), stage_b, below=(QUADRATIC, CLAMP),
                                  above=(QUADRATIC, LINEAR))


def body_yaw_moment_chart(body: Body, depths: tuple[float, ...], x_cg: float, reynolds_per_m: float, s_ref: float,
                          b_ref: float) -> float:
    """C_nβ [1/rad] of the body in a wing-body, DATCOM 5.2.3.1: −57.3 K_N K_Rl S_BS l_B/(S b), with
    K_Rl = 1 + ln(Re_l/10⁶)/4.86 (the program's fit of figure 5.2.3.1-9, line 29035), Re_l on the body's length."""
    length = body.length
    side_area = float(np.trapezoid(depths, body.x))
    k_rl = 1.0 + math.log(reynolds_per_m * length * 1e-6) / 4.86
    return -DEG * body_yaw_factor(body, depths, x_cg) * k_rl * side_area * length / (s_ref * b_ref)


@dataclass(frozen=True)
class WingRoll:
    """The chart factors of a straight-tapered wing's C_lβ, DATCOM 5.1.2.1 and 5.2.2.1: (C_lβ/C_L) of sweep
    (figure 27) and of aspect ratio (28B) [1/rad], K_MΛ (28A), K_f (5.2.2.1-26, 1 without a body), C_lβ/Γ (29)
    [1/rad²] and K_MΓ (30A), the twist term ΔC_lβ/(θ tan Λ_c/4) (30B) [1/rad²], and the tan Λ_c/4 that term and
    figure 31 take (the inboard panel's, as the charts' sweep: :func:`inboard_tan_sweep`)."""

    per_lift_sweep: float
    per_lift_aspect: float
    k_m_sweep: float
    k_f: float
    per_dihedral: float
    k_m_dihedral: float
    per_twist: float
    tan_quarter: float

    @property
    def per_lift(self) -> float:
        """C_lβ/C_L [1/rad]: (C_lβ/C_L)_Λ K_MΛ K_f + (C_lβ/C_L)_A."""
        return self.per_lift_sweep * self.k_m_sweep * self.k_f + self.per_lift_aspect


def inboard_tan_sweep(wing: Panel, chord_fraction: float) -> float:
    """tan Λ at ``chord_fraction`` of the chord as SUBLAT reads 5.1.2.1's charts for a straight-tapered wing (TYPE 1):
    the inboard panel's (WTGEOM's A(64...75), the root to the break), the wing's own without a break."""
    if wing.crank is not None and wing.planform_type == 1:
        return wing.panel_tan_sweeps(chord_fraction)[0]
    return wing.tan_sweep(chord_fraction)


def wing_roll(wing: Panel, mach: float, body: bool) -> WingRoll:
    """The factors of :class:`WingRoll` for ``wing`` (theoretical planform) at ``mach``, as SUBLAT looks them up
    (lines 28975-29014, 29057-29061): by the taper, aspect ratio and half-chord sweep Λ (figure 27 and 29 at |Λ|,
    figure 27's value made positive for a negative Λ as the program does); K_MΛ and K_MΓ at A/cos Λ and M cos Λ;
    K_f at A/cos Λ and l_f/b, l_f from the nose (the deck's x = 0) to the half chord of the wing's tip. With a break,
    Λ of figures 27, 28A, 29, 30A and the twist term's Λ_c/4 are the inboard panel's (A(70), A(73), A(68): the SenecaII's
    14.3° at the half chord where its equivalent planform's is 5.9°), K_f's the equivalent planform's (A(49))."""
    taper, aspect = wing.taper, wing.aspect
    sweep_half = math.degrees(math.atan(inboard_tan_sweep(wing, 0.5)))
    cos_half = math.cos(math.radians(sweep_half))
    sweep_term = chart("5.1.2.1-27_Clb_over_CL_sweep")(taper, aspect, abs(sweep_half), below=(CLAMP, CLAMP, LINEAR),
                                                       above=(CLAMP, QUADRATIC, QUADRATIC))
    if sweep_half < 0.0:
        sweep_term = abs(sweep_term)
    k_m = chart("5.1.2.1-28A_K_M_sweep")(aspect / cos_half, mach * cos_half, below=(CLAMP, LINEAR),
                                         above=(QUADRATIC, QUADRATIC))
    aspect_term = chart("5.1.2.1-28B_Clb_over_CL_aspect")(taper, aspect)
    per_dihedral = chart("5.1.2.1-29_Clb_over_dihedral")(taper, abs(sweep_half), aspect,
                                                         above=(CLAMP, QUADRATIC, QUADRATIC))
    k_m_dihedral = chart("5.1.2.1-30A_K_M_dihedral")(aspect / cos_half, mach * cos_half,
                                                     below=(QUADRATIC, QUADRATIC), above=(QUADRATIC, QUADRATIC))
    per_twist = chart("5.1.2.1-30B_dClb_twist")(taper, aspect, below=(CLAMP, QUADRATIC), above=(CLAMP, QUADRATIC))
    k_f = body_flow_factor(wing) if body else 1.0
    return WingRoll(sweep_term * DEG, aspect_term * DEG, k_m, k_f, per_dihedral * DEG ** 2, k_m_dihedral,
                    per_twist * DEG ** 2, inboard_tan_sweep(wing, 0.25))


def partial_dihedral_roll(wing: Panel, mach: float, kappa: float, eta: float, inboard: float,
                          outboard: float) -> tuple[float, float, float]:
    """The dihedral's C_lβ [1/rad] on the wing's area and span of a straight-tapered wing whose dihedral changes at
    the span station η (the inboard panel's span over the semispan, (SSPN − SSPNDD)/SSPN): DATCOM 5.1.2.1's
    figure 31 as SUBLAT takes it (lines 28922-28942), in place of figures 29 and 30A,

        (κ/β) [Γ_i F(η) + Γ_o (F(1) − F(η))],  F = (β/κ)(C_lβ/Γ) of a dihedral from the root to η,

    F [1/deg of β, per rad of Γ] read at the taper, βA/κ, the compressible quarter-chord sweep atan(tan Λ_c/4/β)
    and η; κ = c_lα,M/2π the program's (``kappa``/β of 4.1.3.2's κ here), Γ_i, Γ_o the inboard and outboard
    dihedral [rad]. Returns the term, F(η) and F(1) (SUBLAT's STB(64), STB(65))."""
    beta = math.sqrt(max(1.0 - mach * mach, 1e-6))
    k = kappa / beta  # c_lα,M / 2π
    sweep = math.degrees(math.atan(inboard_tan_sweep(wing, 0.25) / beta))
    f = chart("5.1.2.1-31_dClb_partial_dihedral")

    def at(station: float) -> float:
        return f(wing.taper, beta * wing.aspect / k, sweep, station, below=(CLAMP, LINEAR, CLAMP, CLAMP),
                 above=(CLAMP, LINEAR, QUADRATIC, QUADRATIC))

    inner, whole = at(eta), at(1.0)
    return DEG * k / beta * (inboard * inner + outboard * (whole - inner)), inner, whole


def body_flow_factor(wing: Panel) -> float:
    """K_f of DATCOM 5.2.2.1 (figure 5.2.2.1-26, SUBLAT lines 29065-29068) at A/cos Λ_c/2 (a cranked wing's
    equivalent sweep) and l_f/b, l_f from the nose (the deck's x = 0) to the half chord of the wing's tip (M29O35
    line 20134: along the leading edge of each panel)."""
    cos_half = 1.0 / math.sqrt(1.0 + wing.tan_sweep(0.5) ** 2)
    tip_half_chord = wing.x_apex + wing.outline()[1][-1] + 0.5 * wing.tip_chord
    return chart("5.2.2.1-26_K_f")(wing.aspect / cos_half, tip_half_chord / wing.span, above=(CLAMP, LINEAR))


@dataclass(frozen=True)
class CrankedRoll:
    """C_lβ/C_L [1/rad] of a cranked wing (TYPE 3) by 5.1.2.1's charts on its two panels as SUBLAT takes them, alone
    and on a body, and its panels' chart values (inboard, outboard): (C_lβ/C_L)_Λ K_MΛ + (C_lβ/C_L)_A, the sweep
    term (C_lβ/C_L)_Λ K_MΛ, and each panel's lift slope [1/rad] times its area [m²] (the program's weights)."""

    alone: float
    on_body: float
    per_lift: tuple[float, float]
    sweep_terms: tuple[float, float]
    weights: tuple[float, float]


def _panel_per_lift(aspect: float, taper: float, tan_half: float, mach: float) -> tuple[float, float, float]:
    """One panel's (C_lβ/C_L)_Λ K_MΛ, (C_lβ/C_L)_A [1/deg] (figures 27, 28A, 28B as for a straight wing, at |Λ_c/2|
    and with no sign made positive, lines 28946-28963) and its C_lβ/C_L, −2/(3A) per radian below A = 1."""
    sweep = abs(math.degrees(math.atan(tan_half)))
    cos_half = 1.0 / math.sqrt(1.0 + tan_half * tan_half)
    sweep_term = chart("5.1.2.1-27_Clb_over_CL_sweep")(taper, aspect, sweep, below=(CLAMP, CLAMP, LINEAR),
                                                       above=(CLAMP, QUADRATIC, QUADRATIC))
    k_m = chart("5.1.2.1-28A_K_M_sweep")(aspect / cos_half, mach * cos_half, below=(CLAMP, LINEAR),
                                         above=(QUADRATIC, QUADRATIC))
    aspect_term = chart("5.1.2.1-28B_Clb_over_CL_aspect")(taper, aspect)
    alone = sweep_term * k_m + aspect_term if aspect >= 1.0 else -2.0 / (3.0 * DEG * aspect)
    return sweep_term * k_m, aspect_term, alone


def cranked_roll(wing: Panel, mach: float, kappa: float, body: bool) -> CrankedRoll:
    """C_lβ/C_L of a cranked wing as SUBLAT computes it (lines 28946-29001; the panels' geometry WTGEOM's, lines
    49303-49418, and their lift slopes WTLIFT's, lines 49549-49562): the inboard panel, from the centreline to the
    break, of aspect ratio 4 b_i²/S_i (S_i its theoretical area) and taper c_b/c_r; the outboard one continued
    inboard to the middle of the exposed inboard panel (semispan s_o = b_e/2 + b_o, b_e the exposed inboard span,
    b_o the outboard's; its root chord the outboard's taper line continued there), each at its own half-chord
    sweep. Alone (the wing's C_L): the panels' C_lβ/C_L weighted by C_Lα,i S_e,i and C_Lα,o S_o (4.1.3.2's slopes of
    the exposed inboard panel and of the continued outboard one, S their areas), the inboard's times b_e/s (s the
    wing's semispan). On a body (the wing-body's C_L, lines 29070-29073): K_f (the panels' sweep terms summed) plus
    their aspect-ratio terms summed, unweighted. No dihedral or twist term either way (the program has none for a
    cranked wing; 5.2.2.1's increments are added on a body)."""
    c = wing.crank
    assert c is not None
    c_r, c_b, c_t, s = wing.root_chord, c.chord, wing.tip_chord, wing.semispan
    b_i, b_o, b_e = c.y, s - c.y, c.y - wing.body_semiwidth
    tan_i, tan_o = wing.panel_tan_sweeps(0.5)
    aspect_i = 4.0 * b_i * b_i / ((c_r + c_b) * b_i)
    root_e = c_r * (c_b / c_r + (1.0 - c_b / c_r) * b_e / b_i)  # the chord at the body side
    area_e = (root_e + c_b) * b_e
    s_o = 0.5 * b_e + b_o
    root_o = c_t + s_o * (c_b - c_t) / b_o
    area_o = (root_o + c_t) * s_o
    aspect_o = 4.0 * s_o * s_o / area_o
    sweep_i, aspect_term_i, alone_i = _panel_per_lift(aspect_i, c_b / c_r, tan_i, mach)
    sweep_o, aspect_term_o, alone_o = _panel_per_lift(aspect_o, c_t / root_o, tan_o, mach)
    beta = math.sqrt(max(1.0 - mach * mach, 1e-6))
    w_i = lift_slope(4.0 * b_e * b_e / area_e, beta, kappa, tan_i) * area_e if b_e > 0.0 else 0.0
    w_o = lift_slope(aspect_o, beta, kappa, tan_o) * area_o
    alone = (w_i * alone_i * b_e / s + w_o * alone_o) / (w_i + w_o)
    k_f = body_flow_factor(wing) if body else 1.0
    on_body = k_f * (sweep_i + sweep_o) + aspect_term_i + aspect_term_o
    return CrankedRoll(alone * DEG, on_body * DEG, (alone_i * DEG, alone_o * DEG), (sweep_i * DEG, sweep_o * DEG),
                       (w_i, w_o))


def wing_root_below_axis(wing: Panel, incidence: float) -> float:
    """z_w [m] of 5.2.2.1 and 5.4.1.1, positive below the axis: −ZW + (c_r/4) sin i_w (M29O35 line 20132)."""
    return -wing.z + 0.25 * wing.root_chord * math.sin(incidence)


def wing_body_roll_increments(wing: Panel, dihedral: float, z_below: float) -> tuple[float, float]:
    """DATCOM 5.2.2.1's increments of C_lβ [1/rad] on the wing's area and span, as SUBLAT codes them (lines
    29052-29053): the body's effect on the dihedral, −0.0005 √A Γ (d/b)² per degree of Γ and of β, and the wing's
    height, 1.2 √A (z_w/b)(2d/b) per degree of β; d = 2 (SSPN − SSPNE), z_w = −ZW + (c_r/4) sin i_w positive below
    the axis. (The program takes √A in the dihedral term where the handbook's equation has A.)"""
    d = 2.0 * wing.body_semiwidth
    b = wing.span
    root_a = math.sqrt(wing.aspect)
    dihedral_term = -0.0005 * root_a * math.degrees(dihedral) * (d / b) ** 2 * DEG
    height_term = 1.2 * root_a * (z_below / b) * (2.0 * d / b)
    return dihedral_term, height_term


def surface_yaw_per_lift_squared(panel: Panel, x_bar: float, mach: float) -> float:
    """C_nβ/C_L² [1/rad] of a lifting surface alone on its own area and span, 5.1.3.1 as SUBLAT takes it (datcom.f
    lines 28847-28866): ``methods.wing_yaw_stiffness_per_lift_squared`` at |tan Λ_c/4| (the program's absolute
    values: a forward-swept quarter chord as swept back) with the moment centre ``x_bar`` [c̄] aft of the
    surface's aerodynamic centre, times ``wing_yaw_mach_factor`` at ``mach``."""
    tan_q = panel.tan_sweep(0.25)
    return m.wing_yaw_stiffness_per_lift_squared(panel.aspect, abs(tan_q), x_bar) \
        * wing_yaw_mach_factor(panel.aspect, 1.0 / math.sqrt(1.0 + tan_q ** 2), mach)


def wing_yaw_mach_factor(aspect: float, cos_quarter_sweep: float, mach: float) -> float:
    """The compressibility factor of a wing's C_nβ/C_L² (5.1.3.1), as SUBLAT applies it (lines 28889-28905):
    (A + 4 cos Λ)/(A B + 4 cos Λ) × (A²B² + 4 A B cos Λ − 8 cos²Λ)/(A² + 4 A cos Λ − 8 cos²Λ), with
    B = √(1 − M² cos²Λ) and Λ the quarter-chord sweep; 1 at M = 0."""
    c = cos_quarter_sweep
    b = math.sqrt(1.0 - (mach * c) ** 2)
    ab = aspect * b
    return (aspect + 4.0 * c) / (ab + 4.0 * c) * (ab * ab + 4.0 * ab * c - 8.0 * c * c) \
        / (aspect * aspect + 4.0 * aspect * c - 8.0 * c * c)
