"""Propeller power's effects on the longitudinal static coefficients (DATCOM 4.6.1, 4.6.2, 4.6.3), as Digital
DATCOM's PRPWEF (datcom.f lines 24373-25001) adds them to C_L and C_m (``app.aerodynamics.power`` for the jet's and
how they are added), for a deck whose propellers give no thrust ($PROPWR THSTCP = 0, T_c' = S T_c/(8 R²) = 0):

- the propellers' normal force, ΔC_L,N = N f (C_Nα)_p π R²/S α_p cos(α + i_p) (lines 24728-24729, 24824), f the
  inflow factor of figure 4.6.1-25B, (C_Nα)_p figure 4.6.1-25A's at the number of blades and the blade angle at
  0.75 R, times 1 + 0.8 (K_N/80.7 − 1) (K_N = ENGFCT, else N_B (262 b_0.3 + 262 b_0.6 + 135 b_0.9)/R; lines
  24700-24716), α_p = α + i_p + (dε_u/dα)(α − α0,W) with figure 4.4.1-73's upwash gradient at the propeller (none,
  −1, where the propeller is less than a quarter of the local chord ahead of the wing: lines 24675-24689); its moment
  ΔC_m,N = ΔC_L,N (x_cg − x_p)/(c̄ cos(α + i_p)) (line 24916);
- of twin propellers, the wing's lift lost to their downwash over the span their slipstream washes (lines
  24826-24878), C_Lα,W Δα S_i K/S (1 + 8 T_c'/π) with figure 4.6.1-27's K, and its moment about the exposed
  panels' quarter-MAC (line 24918);
- the horizontal tail's lift in the slipstream's changed dynamic pressure, ΔC_L,H = Δ(q_H/q) C_L,H and its moment
  −ΔC_L,H (x_H − x_cg)/c̄ (lines 24970, 24921), Δ(q_H/q) from figure 4.6.3-16 (its first part at the fraction of
  the tail in the slipstream, lines 24737-24765, its second at the tail's height over the slipstream's axis, lines
  24962-24969).

With thrust the slipstream's further terms (the wing's added lift and moment in it, figure 4.6.1-27 and 4.1.4.1;
the tail's downwash increment, figures 4.6.3-14 and -15; the drag, 4.6.4) and the thrust's own are not
implemented, and the coefficients are withheld (``buildup.without_power``). At T_c' = 0 these vanish but for the
drag's change (lines 24928-24937), which is left out, noted (C_D the power-off polar), and a single propeller's
wing-lift change (its strip on the wing's inboard panel, lines 24842-24861), left out, noted.

Pure Python and numpy: frozen dataclasses in and out. Lengths [m], angles [rad] unless named [deg].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.aerodynamics.buildup import PowerIncrement, Reference
from app.aerodynamics.charts import CLAMP, LINEAR, QUADRATIC, chart
from app.aerodynamics.planform import Panel
from app.aerodynamics.power import slopes, upwash_gradient
from app.aerodynamics.reader import NamelistReader, Refused


@dataclass(frozen=True)
class Propeller:
    """A deck's $PROPWR: the number of propellers N, the thrust coefficient of one T_c (on q S), the thrust axis's
    incidence i_p [rad], the propeller's x, z, radius R and span station [m], the blades' number and angle at 0.75 R
    [deg], and the engine factor K_N."""

    engines: float
    thrust: float
    incidence: float
    x: float
    z: float
    radius: float
    y: float
    blades: float
    blade_angle_deg: float
    engine_factor: float


def read_propeller(rd: NamelistReader) -> Propeller:
    """$PROPWR's inputs; ``Refused`` names one the terms need and the deck lacks, or one they do not cover."""
    why = "propeller power's normal force (DATCOM 4.6.1)"
    if rd.raw("PROPWR", "CROT") is True and rd.number("PROPWR", "NOPBPE", why=why) >= 6.0:
        raise Refused("PROPWR", "CROT", "counter-rotating propellers (figure 4.6.1-25A's second chart) are not "
                      "implemented")
    radius = rd.number("PROPWR", "PRPRAD", length=True, why=why, positive=True)
    factor = rd.raw("PROPWR", "ENGFCT")
    if not isinstance(factor, float):
        widths = [rd.number("PROPWR", f"BWAPR{k}", length=True, why="the engine factor K_N (ENGFCT not given)")
                  for k in (3, 6, 9)]
        factor = rd.number("PROPWR", "NOPBPE", why=why) * (262.0 * widths[0] + 262.0 * widths[1]
                                                           + 135.0 * widths[2]) / radius
    return Propeller(engines=rd.number("PROPWR", "NENGSP", why=why, positive=True),
                     thrust=rd.number("PROPWR", "THSTCP", 0.0, why="no thrust: Digital DATCOM's unset value"),
                     incidence=math.radians(rd.number("PROPWR", "AIETLP", 0.0, why="Digital DATCOM's unset value")),
                     x=rd.number("PROPWR", "PHALOC", length=True, why=why),
                     z=rd.number("PROPWR", "PHVLOC", length=True, why=why), radius=radius,
                     y=rd.number("PROPWR", "YP", length=True, why=why),
                     blades=rd.number("PROPWR", "NOPBPE", why=why, positive=True),
                     blade_angle_deg=rd.number("PROPWR", "BAPR75", 0.0, why="Digital DATCOM's unset value: figure "
                                               "4.6.1-25A continued to it along its parabola"),
                     engine_factor=float(factor))


def normal_force_parameter(p: Propeller) -> float:
    """(C_Nα)_p [1/rad] of one propeller: figure 4.6.1-25A's at 80.7 (blades held at the chart's ends below, the
    parabola beyond; the blade angle along the parabola both ways: TLINEX flags 0 2 2 2) times the engine factor's
    1 + 0.8 (K_N/80.7 − 1) (line 24716)."""
    at_80 = chart("4.6.1-25A_CNa_propeller")(p.blades, p.blade_angle_deg, below=(CLAMP, QUADRATIC),
                                             above=(QUADRATIC, QUADRATIC))
    return at_80 * (1.0 + 0.8 * (p.engine_factor / 80.7 - 1.0))


def _ahead(wing: Panel, p: Propeller, incidence: float) -> tuple[float, float]:
    """(x̄ [m], c [m]): the propeller's distance ahead of the wing at its station, times cos i_W, and the local
    chord, as PRPWEF takes them (lines 24660-24674): from the local quarter chord (the true leading edge), from the
    local leading edge outboard of a break."""
    ys, les, chords = wing.outline()
    chord = float(np.interp(p.y, ys, chords))
    outboard = wing.crank is not None and p.y > wing.crank.y
    le = wing.x_apex + float(np.interp(p.y, ys, les)) + (0.0 if outboard else 0.25 * chord)
    return (le - p.x) * math.cos(incidence), chord


def _tail_immersed(p: Propeller, tail: Panel, alpha_p0: float, z_s: float, arm: float) -> float:
    """S_i/S_H: the fraction of the tail in the slipstream at α = 0 (lines 24737-24762): none when the tail's height
    over the slipstream's axis exceeds R; of twin propellers the span inboard of the propeller's outer edge; of one
    the chord strip of the slipstream's width there over the exposed tail's area (SRH = AHT(3), the exposed panels'
    as A(3) is the wing's). At T_c' = 0 figure 4.6.3-16 does not depend on it."""
    height = z_s - tail.z + arm * math.tan(alpha_p0)
    if p.radius ** 2 < height ** 2:
        return 0.0
    half = tail.semispan
    if p.engines == 2.0:
        return 0.0 if p.y - p.radius >= half else (half - p.y + p.radius) / half
    if p.radius >= half:
        return 1.0
    chord_r = tail.root_chord - p.radius * (tail.root_chord - tail.tip_chord) / half
    return math.sqrt(max(0.0, p.radius ** 2 - height ** 2)) * (tail.root_chord + chord_r) / tail.exposed().area


@dataclass(frozen=True)
class Wing:
    """The wing as the propeller's terms read it: its planform, zero-lift angle of attack α0,W [rad] (relative to the
    body axis) and incidence i_W [rad], and its exposed panels' lift slope on S_ref [1/rad] at the Mach number
    (DATCOM's WING(101); 0 leaves the wing's lift change out)."""

    panel: Panel
    zero_lift: float
    incidence: float
    slope: float = 0.0


@dataclass(frozen=True)
class Tail:
    """The horizontal tail as the propeller's terms read it: its planform, incidence [rad], and at each α its C_L on
    S_ref and the downwash at it ε [deg]."""

    panel: Panel
    incidence: float
    lift: tuple[float, ...]
    epsilon_deg: tuple[float, ...]


def propeller_increment(p: Propeller, wing: Wing, tail: Tail | None, ref: Reference,
                        alphas_deg: Sequence[float]) -> PowerIncrement:
    """The propellers' normal-force and tail dynamic-pressure terms (the module's) at each α [deg] at T_c' = 0."""
    t_c = ref.s_ref * p.thrust / (8.0 * p.radius ** 2)  # T_c' (SRTPCO, line 24692)
    if t_c != 0.0:
        raise Refused("PROPWR", "THSTCP", f"{p.thrust:g}: the slipstream's terms of a propeller with thrust "
                      "(figures 4.6.1-27, 4.6.3-14, -15, 4.6.4-13) are not implemented")
    x_bar, chord = _ahead(wing.panel, p, wing.incidence)
    gradient = -1.0 if x_bar / chord < 0.25 else upwash_gradient(wing.panel.aspect, x_bar / chord)
    cna = normal_force_parameter(p)
    lin = (CLAMP,), (LINEAR,)
    inflow = chart("4.6.1-25B_inflow_factor")(t_c, below=(CLAMP,), above=(QUADRATIC,))
    downwash = chart("4.6.1-26_C1")(t_c, below=lin[0], above=lin[1]) \
        + chart("4.6.1-26_C2")(t_c, below=lin[0], above=lin[1]) * cna  # dε_p/dα_p (line 24723)
    a = np.radians(np.asarray(alphas_deg, dtype=float))
    a_t = a + p.incidence
    a_p = a_t + gradient * (a - wing.zero_lift)
    cl = p.engines * inflow * cna * math.pi * p.radius ** 2 / ref.s_ref * a_p * np.cos(a_t)
    cm = cl * (ref.x_cg - p.x) / (ref.c_ref * np.cos(a_t))
    if p.engines == 2.0:  # the wing's lift change (DCML, line 24918) at XBRSRR (line 24793): the exposed panels'
        # quarter-MAC from their root's leading edge, laid off from the theoretical apex
        wing_cl = _wing_lift_change(p, wing, t_c, gradient, downwash, x_bar, a_p, ref.s_ref)
        e = wing.panel.exposed()
        x_w = wing.panel.x_apex + (e.x_quarter_mac() - e.x_apex) * math.cos(wing.incidence)
        cl = cl + wing_cl
        cm = cm - wing_cl * (x_w - ref.x_cg) / ref.c_ref
    if tail is not None:
        dcl = _tail_dynamic_pressure(p, wing, tail, t_c, gradient, downwash, x_bar, a_p) * np.asarray(tail.lift)
        x_h = tail.panel.x_apex + (tail.panel.x_quarter_mac() - tail.panel.x_apex) * math.cos(tail.incidence)
        cl = cl + dcl
        cm = cm - dcl * (x_h - ref.x_cg) / ref.c_ref
    cls, cms = tuple(float(x) for x in cl), tuple(float(x) for x in cm)
    return PowerIncrement(cls, cms, slopes(alphas_deg, cls), slopes(alphas_deg, cms), ("4.6.1", "4.6.2", "4.6.3"))


def _wing_lift_change(p: Propeller, wing: Wing, t_c: float, gradient: float, downwash: float, x_bar: float,
                      a_p: np.ndarray, s_ref: float) -> np.ndarray:
    """ΔC_L,α of twin propellers at each α (lines 24826-24878): the wing's lift lost to the propellers' downwash over
    the span they wash, C_Lα,W Δα S_i K/S (1 + 8 T_c'/π), Δα = −ε_p/(1 + dε_u/dα), S_i = 4 b_i c_p the two strips of
    half-width b_i = √(R² − (z_s − z_W)²) at the slipstream's axis height z_s and the local chord c_p, K figure
    4.6.1-27's at the strips' aspect ratio 2 b_i/c_p, the wing's and T_c'; none where the propeller sees no upwash."""
    if gradient == -1.0:
        return np.zeros(len(a_p))
    chord = _ahead(wing.panel, p, wing.incidence)[1]
    out = []
    for alpha_p in a_p:
        eps = downwash * alpha_p
        z_s = p.z + x_bar * math.tan(alpha_p - eps)
        if z_s - wing.panel.z > p.radius:
            z_s = p.radius
        half = math.sqrt(max(0.0, p.radius ** 2 - (z_s - wing.panel.z) ** 2))
        first = chart("4.6.1-27A_wing_lift_parameter")(2.0 * half / chord, wing.panel.aspect,
                                                      below=(CLAMP, CLAMP), above=(QUADRATIC, CLAMP))
        second = chart("4.6.1-27B_thrust_parameter")(t_c, below=(CLAMP,), above=(QUADRATIC,))
        combined = chart("4.6.1-27C_combined_parameter")(second, first)
        factor = chart("4.6.1-27D_lift_factor")(t_c, combined)
        out.append(wing.slope * (-eps / (1.0 + gradient)) * 4.0 * half * chord * factor / s_ref
                   * (1.0 + 8.0 * t_c / math.pi))
    return np.asarray(out)


def _tail_dynamic_pressure(p: Propeller, wing: Wing, tail: Tail, t_c: float, gradient: float, downwash: float,
                           x_bar: float, a_p: np.ndarray) -> np.ndarray:
    """Δ(q_H/q) at each α: figure 4.6.3-16 (lines 24730-24765, 24947-24969), the tail's height over the slipstream's
    axis, which leaves the propeller along α_p less its downwash and reaches the tail's quarter-MAC along that less
    the wing's downwash ε there (the slipstream's axis at the propeller's height where the propeller sees no upwash,
    and held at R where it would rise above the wing by more, as the program does, line 24832)."""
    cos_h = math.cos(tail.incidence)
    arm = (tail.panel.x_apex + (tail.panel.x_quarter_mac() - tail.panel.x_apex) * cos_h
           - (wing.panel.x_apex + (wing.panel.x_quarter_mac() - wing.panel.x_apex) * cos_h))
    alpha_p0 = p.incidence - gradient * wing.zero_lift
    alpha_p0 -= downwash * alpha_p0
    immersed = _tail_immersed(p, tail.panel, alpha_p0, p.z + x_bar * math.tan(alpha_p0), arm)
    parameter = chart("4.6.3-16A_slipstream_parameter")(immersed, t_c, below=(CLAMP, CLAMP), above=(CLAMP, LINEAR))
    out = []
    for j, alpha_p in enumerate(a_p - downwash * a_p):
        z_s = p.z if gradient == -1.0 else p.z + x_bar * math.tan(alpha_p)
        if z_s - wing.panel.z > p.radius and gradient != -1.0:
            z_s = p.radius
        height = (z_s - tail.panel.z + arm * math.tan(alpha_p - math.radians(tail.epsilon_deg[j]))) / p.radius
        out.append(chart("4.6.3-16B_dynamic_pressure")(abs(height), parameter, below=(CLAMP, CLAMP),
                                                       above=(QUADRATIC, LINEAR)))
    return np.asarray(out)


def propeller_power(rd: NamelistReader, wing: Wing, tail: Tail | None, ref: Reference,
                    alphas_deg: Sequence[float]) -> PowerIncrement | None:
    """A deck's propeller power increment (the same at every Mach: the terms do not depend on it), noted; None,
    noted, when $PROPWR lacks an input the terms need or asks for what they do not cover."""
    try:
        p = read_propeller(rd)
        increment = propeller_increment(p, wing, tail, ref, alphas_deg)
    except Refused as r:
        rd.notes.append(f"$PROPWR {r.variable}: {r.message}; propeller power's increments (DATCOM 4.6) are not "
                        "estimated")
        return None
    rd.notes.append(
        "propeller power included in CL, Cm, CL_alpha, Cm_alpha (DATCOM 4.6.1-4.6.3, Digital DATCOM's PRPWEF, "
        f"THSTCP = 0): the propellers' normal force ((C_Nalpha)_p = {normal_force_parameter(p):.4f} by figure "
        "4.6.1-25A) and its moment" + (", the tail's lift in the slipstream's dynamic pressure (figure 4.6.3-16)"
                                       if tail is not None else "")
        + (", the wing's lift lost to their downwash (figure 4.6.1-27)" if p.engines == 2.0 else
           "; a single propeller's wing-lift change (figure 4.6.1-27) is left out")
        + "; the drag's change (4.6.4) is left out: CD and CD_alpha are the power-off polar")
    return increment
