"""Propeller power's effects on the longitudinal static coefficients (DATCOM 4.6.1, 4.6.2, 4.6.3), as Digital
DATCOM's PRPWEF (datcom.f lines 24373-25001) adds them to C_L and C_m (``app.aerodynamics.power`` for the jet's and
how they are added), T_c' = S T_c/(8 R²) (T_c = THSTCP):

- the propellers' normal force, ΔC_L,N = N f (C_Nα)_p π R²/S α_p cos(α + i_p) (lines 24728-24729, 24824), f the
  inflow factor of figure 4.6.1-25B, (C_Nα)_p figure 4.6.1-25A's at the number of blades and the blade angle at
  0.75 R, times 1 + 0.8 (K_N/80.7 − 1) (K_N = ENGFCT, else N_B (262 b_0.3 + 262 b_0.6 + 135 b_0.9)/R; lines
  24700-24716), α_p = α + i_p + (dε_u/dα)(α − α0,W) with figure 4.4.1-73's upwash gradient at the propeller (none,
  −1, where the propeller is less than a quarter of the local chord ahead of the wing: lines 24675-24689); its moment
  ΔC_m,N = ΔC_L,N (x_cg − x_p)/(c̄ cos(α + i_p)) (line 24916);
- the wing's lift lost to the propellers' downwash over the area their slipstream washes (lines 24873-24921),
  C_Lα,W Δα S_i K/S (1 + 8 T_c'/π) with figure 4.6.1-27's K, and its moment about the exposed panels' quarter-MAC
  (line 24984): of twin propellers two strips at their station, of one the exposed wing across the body;
- the horizontal tail's lift in the slipstream's changed dynamic pressure, ΔC_L,H = Δ(q_H/q) C_L,H and its moment
  −ΔC_L,H (x_H − x_cg)/c̄ (lines 24970, 24921), Δ(q_H/q) from figure 4.6.3-16 (its first part at the fraction of
  the tail in the slipstream, lines 24737-24765, its second at the tail's height over the slipstream's axis, lines
  24962-24969);
- with thrust, the thrust's own lift and moment, the wing's lift in the slipstream's dynamic pressure and its
  zero-lift moment there, the tail's downwash increment (``slipstream``).

The drag's change (4.6.4, ``propeller_drag``) of twin propellers where the wing's drag due to lift is given
(``Wing.lift_drag``); else at T_c' = 0 it is left out, noted (C_D the power-off polar), with thrust C_D and its slope
are withheld (``PowerIncrement.withheld``).
Pure Python and numpy: frozen dataclasses in and out. Lengths [m], angles [rad] unless named [deg].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.aerodynamics import slipstream
from app.aerodynamics.buildup import PowerIncrement, Reference
from app.aerodynamics.charts import CLAMP, LINEAR, QUADRATIC, chart
from app.aerodynamics.planform import Panel
from app.aerodynamics.power import slopes, upwash_gradient
from app.aerodynamics.propeller_drag import DragInputs, drag_change, drag_note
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
    body axis) and incidence i_W [rad], its exposed panels' lift slope on S_ref [1/rad] at the Mach number
    (DATCOM's WING(101); 0 leaves the wing's lift change out), and, for a propeller with thrust, the wing alone's C_L
    on S_ref at each α (WING(21…)), its section's zero-lift moment c_m0 and the chord fraction of its given sweep;
    for the drag, its drag due to lift on S_ref (CDRAG's D(36…)), C_f inboard (D(10) + D(11)) and outboard (D(12))."""

    panel: Panel
    zero_lift: float
    incidence: float
    slope: float = 0.0
    lift: tuple[float, ...] = ()
    section_cm0: float = 0.0
    sweep_station: float = 0.0  # the chord fraction the deck's sweep is given at (CHSTAT)
    lift_drag: tuple[float, ...] = ()
    skin_friction: tuple[float, float] = (0.0, 0.0)


@dataclass(frozen=True)
class Tail:
    """The horizontal tail as the propeller's terms read it: its planform, incidence [rad], and at each α its C_L on
    S_ref, the downwash at it ε [deg] and q_H/q."""

    panel: Panel
    incidence: float
    lift: tuple[float, ...]
    epsilon_deg: tuple[float, ...]
    q_ratio: tuple[float, ...] = ()


@dataclass(frozen=True)
class Stream:
    """What the terms share at T_c' (``t_c``): the upwash gradient at the propeller (−1 where it sees none), the
    propellers' downwash gradient dε_p/dα_p (figure 4.6.1-26), x̄ [m] and the local chord [m] there."""

    t_c: float
    gradient: float
    downwash: float
    x_bar: float
    chord: float


def _stream(p: Propeller, wing: Wing, ref: Reference) -> Stream:
    t_c = ref.s_ref * p.thrust / (8.0 * p.radius ** 2)  # T_c' (SRTPCO, line 24692)
    x_bar, chord = _ahead(wing.panel, p, wing.incidence)
    gradient = -1.0 if x_bar / chord < 0.25 else upwash_gradient(wing.panel.aspect, x_bar / chord)
    lin = (CLAMP,), (LINEAR,)
    downwash = chart("4.6.1-26_C1")(t_c, below=lin[0], above=lin[1]) \
        + chart("4.6.1-26_C2")(t_c, below=lin[0], above=lin[1]) * normal_force_parameter(p)  # line 24723
    return Stream(t_c, gradient, downwash, x_bar, chord)


def propeller_increment(p: Propeller, wing: Wing, tail: Tail | None, ref: Reference,
                        alphas_deg: Sequence[float]) -> PowerIncrement:
    """The propellers' terms (the module's and ``slipstream``'s) at each α [deg]."""
    if p.thrust != 0.0 and len(wing.lift) != len(alphas_deg):
        raise Refused("PROPWR", "THSTCP", f"{p.thrust:g}: the wing's lift at these angles of attack, which the "
                      "slipstream's dynamic pressure raises, is not at hand")
    st = _stream(p, wing, ref)
    inflow = chart("4.6.1-25B_inflow_factor")(st.t_c, below=(CLAMP,), above=(QUADRATIC,))
    a = np.radians(np.asarray(alphas_deg, dtype=float))
    a_t = a + p.incidence
    a_p = a_t + st.gradient * (a - wing.zero_lift)
    cl = p.engines * inflow * normal_force_parameter(p) * math.pi * p.radius ** 2 / ref.s_ref * a_p * np.cos(a_t)
    cm = cl * (ref.x_cg - p.x) / (ref.c_ref * np.cos(a_t))
    cl = cl + slipstream.thrust_lift(p.engines, p.thrust, a_t)
    cm = cm + slipstream.thrust_moment(p.engines, p.thrust, ref.z_cg, p.z, ref.c_ref)
    # the wing's lift changes (DCML, line 24984) at XBRSRR (line 24858): the exposed panels' quarter-MAC from their
    # root's leading edge, laid off from the theoretical apex
    wing_cl = np.add(*_wing_lift_change(p, wing, st, a_p, ref.s_ref))
    e = wing.panel.exposed()
    x_w = wing.panel.x_apex + (e.x_quarter_mac() - e.x_apex) * math.cos(wing.incidence)
    cl = cl + wing_cl
    cm = cm - wing_cl * (x_w - ref.x_cg) / ref.c_ref + _strip_moment(p, wing, st, ref)
    if tail is not None:
        dcl, dcm = _tail_terms(p, wing, tail, st, a_p, alphas_deg, ref)
        cl, cm = cl + dcl, cm + dcm
    cls, cms = tuple(float(x) for x in cl), tuple(float(x) for x in cm)
    cd = _drag(p, wing, st, a_p, a_t, ref)
    return PowerIncrement(cls, cms, slopes(alphas_deg, cls), slopes(alphas_deg, cms),
                          ("4.6.1", "4.6.2", "4.6.3") + (("4.6.4",) if cd else ()),
                          ("CD", "CD_alpha") if p.thrust != 0.0 and not cd else (), cd,
                          slopes(alphas_deg, cd) if cd else ())


def _drag(p: Propeller, wing: Wing, st: Stream, a_p: np.ndarray, a_t: np.ndarray, ref: Reference) -> tuple[float, ...]:
    """ΔC_D at each α (``propeller_drag``) of twin propellers where the wing's drag due to lift is given, the strips'
    skin friction where the slipstream stands at α = 0 (``_zero_alpha_strip``); () otherwise."""
    if p.engines != 2.0 or len(wing.lift_drag) != len(a_p) or len(wing.lift) != len(a_p):
        return ()
    area = _strip_area(p, wing.panel, _zero_alpha_strip(p, wing, st), st.chord)[0]
    outboard = wing.panel.crank is not None and p.y > wing.panel.crank.y
    gained = np.zeros(len(a_p)) if st.gradient == -1.0 else _wing_lift_change(p, wing, st, a_p, ref.s_ref)[1]
    d = DragInputs(p.engines, p.thrust, p.radius, normal_force_parameter(p), st.t_c, st.downwash, a_t, a_p,
                   wing.panel.aspect, wing.panel.semispan, np.asarray(wing.lift), gained,
                   np.asarray(wing.lift_drag), ref.s_ref, wing.skin_friction[1 if outboard else 0] * area)
    return tuple(float(x) for x in drag_change(d))


def _strip_area(p: Propeller, wing: Panel, half: float, chord: float) -> tuple[float, float]:
    """(S_i [m²], A*): the wing in the slipstream of half-width b_i = ``half``. Of twin propellers the two strips
    4 b_i c_p at the local chord ``chord``, A* = 2 b_i/c_p (lines 24899-24900); of one the exposed wing between the
    body's side and ±b_i, 2 ∫ c dy, A* its exposed span squared over it (the inboard panel's
    trapezoid, lines 24884-24891, and past the break the outboard panel's with the whole inboard one, lines
    24892-24898); none within the body."""
    if p.engines == 2.0:
        return 4.0 * half * chord, 2.0 * half / chord
    y0, y1 = wing.body_semiwidth, min(half, wing.semispan)
    if y1 <= y0:
        return 0.0, 0.0
    ys, _, chords = wing.outline()
    inside = [y0, *(y for y in ys if y0 < y < y1), y1]
    c = np.interp(inside, ys, chords)
    area = float(np.sum((c[1:] + c[:-1]) * np.diff(inside)))
    return area, 4.0 * (y1 - y0) ** 2 / area


def _strips(p: Propeller, wing: Wing, st: Stream, alpha_p: float) -> tuple[float, float, float]:
    """(ε_p [rad], S_i [m²], K) at the propeller's angle of attack α_p: its downwash, the wing's area in the
    slipstream (``_strip_area``) at the half-width b_i = √(R² − (z_s − z_W)²) at the slipstream's axis height
    z_s (held at R where it would rise above the wing by more, line 24880) and figure 4.6.1-27's K at its aspect
    ratio A*, the wing's and T_c'."""
    eps = st.downwash * alpha_p
    z_s = p.z + st.x_bar * math.tan(alpha_p - eps)
    if z_s - wing.panel.z > p.radius:
        z_s = p.radius
    half = math.sqrt(max(0.0, p.radius ** 2 - (z_s - wing.panel.z) ** 2))
    area, aspect = _strip_area(p, wing.panel, half, st.chord)
    if area == 0.0:
        return eps, 0.0, 0.0
    first = chart("4.6.1-27A_wing_lift_parameter")(aspect, wing.panel.aspect, below=(CLAMP, CLAMP),
                                                  above=(QUADRATIC, CLAMP))
    second = chart("4.6.1-27B_thrust_parameter")(st.t_c, below=(CLAMP,), above=(QUADRATIC,))
    combined = chart("4.6.1-27C_combined_parameter")(second, first)
    return eps, area, chart("4.6.1-27D_lift_factor")(st.t_c, combined)


def _wing_lift_change(p: Propeller, wing: Wing, st: Stream, a_p: np.ndarray,
                      s_ref: float) -> tuple[np.ndarray, np.ndarray]:
    """ΔC_L of the propellers on the wing at each α (lines 24873-24921) over the area S_i they wash (``_strips``):
    the lift lost to their downwash C_Lα,W Δα S_i K/S (1 + 8 T_c'/π), Δα = −ε_p/(1 + dε_u/dα), and, with thrust,
    the wing's lift in their raised dynamic pressure (``slipstream.dynamic_pressure_lift``); none where the
    propeller sees no upwash."""
    if st.gradient == -1.0:
        return np.zeros(len(a_p)), np.zeros(len(a_p))
    eps, area, factor = (np.array(x) for x in zip(*(_strips(p, wing, st, float(x)) for x in a_p), strict=True))
    lost = wing.slope * (-eps / (1.0 + st.gradient)) * area * factor / s_ref * (1.0 + 8.0 * st.t_c / math.pi)
    if st.t_c == 0.0:
        return np.asarray(lost), np.zeros(len(a_p))
    return np.asarray(lost), slipstream.dynamic_pressure_lift(st.t_c, area, factor, np.asarray(wing.lift), s_ref)


def _zero_alpha_strip(p: Propeller, wing: Wing, st: Stream) -> float:
    """b_i [m]: the slipstream's half-width on the wing where it stands at α = 0 (α_p less its downwash, lines
    24730-24735; over the wing's quarter-MAC lowered by x̄_W sin α_p, line 24770)."""
    alpha_p0 = p.incidence - st.gradient * wing.zero_lift
    alpha_p0 -= st.downwash * alpha_p0
    z_w = wing.panel.z - (wing.panel.x_quarter_mac() - wing.panel.x_apex) * math.sin(alpha_p0)
    return math.sqrt(max(0.0, p.radius ** 2 - (p.z + st.x_bar * math.tan(alpha_p0) - z_w) ** 2))


def _strip_moment(p: Propeller, wing: Wing, st: Stream, ref: Reference) -> float:
    """ΔC_m,q of the wing in the slipstream (``slipstream.strip_zero_lift_moment``) where it stands at α = 0
    (``_zero_alpha_strip``): of twin propellers their strips on the panel they sit on (its sweep as the deck gives
    it, at CHSTAT: A(106) or A(112), lines 24802-24806); of one the wing out to ±b_i, its theoretical area and mean
    chord, the exposed part's A* (lines 24773-24782) and the inboard panel's quarter-chord sweep A(69), which the
    program stores in radians and takes in degrees (cos Λ ≈ 1); refused where it reaches past the break."""
    if st.t_c == 0.0:
        return 0.0
    w = wing.panel
    half = _zero_alpha_strip(p, wing, st)
    sweeps = w.panel_tan_sweeps(0.25)
    if p.engines == 2.0:
        given = w.panel_tan_sweeps(wing.sweep_station)
        tan_sweep = given[-1] if w.crank is not None and p.y > w.crank.y else given[0]
        area, aspect = _strip_area(p, w, half, st.chord)
        return slipstream.strip_zero_lift_moment(st.t_c, area, aspect, st.chord, math.atan(tan_sweep),
                                                 wing.section_cm0, ref.s_ref, ref.c_ref)
    if w.crank is not None and half > w.crank.y:
        raise Refused("PROPWR", "PRPRAD", "the slipstream of a single propeller reaching past the wing's break: its "
                      "zero-lift moment there (PRPWEF lines 24783-24801) is not implemented")
    ys, _, chords = w.outline()
    c_i = float(np.interp(half, ys, chords))
    area = (w.root_chord + c_i) * half  # the theoretical strip, both sides
    mean = 2.0 / 3.0 * (w.root_chord ** 2 + w.root_chord * c_i + c_i ** 2) / (w.root_chord + c_i)
    aspect = _strip_area(p, w, half, st.chord)[1]
    # A(69) holds the inboard panel's quarter-chord sweep in radians, which the program takes in degrees
    return slipstream.strip_zero_lift_moment(st.t_c, area, aspect, mean, math.radians(math.atan(sweeps[0])),
                                             wing.section_cm0, ref.s_ref, ref.c_ref)


def _tail_terms(p: Propeller, wing: Wing, tail: Tail, st: Stream, a_p: np.ndarray, alphas_deg: Sequence[float],
                ref: Reference) -> tuple[np.ndarray, np.ndarray]:
    """The tail's ΔC_L and ΔC_m at each α (lines 24924-24976, 24921): its lift in the slipstream's changed dynamic
    pressure Δ(q_H/q) C_L,H and, with the increment in downwash in the slipstream Δε_p
    (``slipstream.tail_downwash_increment`` at the tail's height over the thrust axis, z_H − z_p + (x_H − x_p)
    tan i_p), −(dC_L,H/dα) Δε_p (q_H/q + Δ(q_H/q)); their moment about the tail's quarter-MAC."""
    cos_h = math.cos(tail.incidence)
    x_h = tail.panel.x_apex + (tail.panel.x_quarter_mac() - tail.panel.x_apex) * cos_h
    height = (tail.panel.z - p.z + (x_h - p.x) * math.tan(p.incidence)) / p.radius
    increment = np.array([slipstream.tail_downwash_increment(p.engines, st.t_c, e, height)
                          for e in tail.epsilon_deg])
    dq = _tail_dynamic_pressure(p, wing, tail, st, a_p, np.asarray(tail.epsilon_deg) + increment)
    dcl = dq * np.asarray(tail.lift)
    if st.t_c != 0.0:
        q_ratio = np.asarray(tail.q_ratio) if tail.q_ratio else np.ones(len(a_p))
        dcl = dcl - slipstream.tail_slope(alphas_deg, tail.lift) * np.radians(increment) * (q_ratio + dq)
    return dcl, -dcl * (x_h - ref.x_cg) / ref.c_ref


def _tail_dynamic_pressure(p: Propeller, wing: Wing, tail: Tail, st: Stream, a_p: np.ndarray,
                           epsilon_deg: np.ndarray) -> np.ndarray:
    """Δ(q_H/q) at each α: figure 4.6.3-16 (lines 24730-24765, 24960-24969), the tail's height over the slipstream's
    axis, which leaves the propeller along α_p less its downwash and reaches the tail's quarter-MAC along that less
    the downwash there ``epsilon_deg`` (the wing's with the slipstream's increment; the slipstream's axis at the
    propeller's height where the propeller sees no upwash, and held at R where it would rise above the wing by
    more, as the program does, line 24880)."""
    cos_h = math.cos(tail.incidence)
    arm = (tail.panel.x_apex + (tail.panel.x_quarter_mac() - tail.panel.x_apex) * cos_h
           - (wing.panel.x_apex + (wing.panel.x_quarter_mac() - wing.panel.x_apex) * cos_h))
    alpha_p0 = p.incidence - st.gradient * wing.zero_lift
    alpha_p0 -= st.downwash * alpha_p0
    immersed = _tail_immersed(p, tail.panel, alpha_p0, p.z + st.x_bar * math.tan(alpha_p0), arm)
    parameter = chart("4.6.3-16A_slipstream_parameter")(immersed, st.t_c, below=(CLAMP, CLAMP),
                                                        above=(CLAMP, LINEAR))
    out = []
    for j, alpha_p in enumerate(a_p - st.downwash * a_p):
        z_s = p.z if st.gradient == -1.0 else p.z + st.x_bar * math.tan(alpha_p)
        if z_s - wing.panel.z > p.radius and st.gradient != -1.0:
            z_s = p.radius
        height = (z_s - tail.panel.z + arm * math.tan(alpha_p - math.radians(epsilon_deg[j]))) / p.radius
        out.append(chart("4.6.3-16B_dynamic_pressure")(abs(height), parameter, below=(CLAMP, CLAMP),
                                                       above=(QUADRATIC, LINEAR)))
    return np.asarray(out)


def _refuse_uncovered(rd: NamelistReader, p: Propeller) -> None:
    """``Refused`` for a propeller with thrust whose strips' zero-lift moment (DCMQ, lines 24786-24803) needs what
    is not implemented: a wing twisted up (TWISTA > 0: figure 4.1.4.1-5's twist term, which the program adds only
    then) or a tip section's c_m0 (WGSCHR CMOT, which the program averages with the root's)."""
    if p.thrust == 0.0 or p.engines != 2.0:
        return
    if rd.number("WGPLNF", "TWISTA", 0.0, why="no twist") > 0.0:
        raise Refused("WGPLNF", "TWISTA", "a wing twisted up: the twist term of its strips' zero-lift moment in the "
                      "slipstream (figure 4.1.4.1-5) is not implemented")
    if isinstance(rd.raw("WGSCHR", "CMOT"), float):
        raise Refused("WGSCHR", "CMOT", "the tip section's zero-lift moment in the strips' (averaged with the "
                      "root's by the program) is not implemented")


def propeller_power(rd: NamelistReader, wing: Wing, tail: Tail | None, ref: Reference,
                    alphas_deg: Sequence[float]) -> PowerIncrement | None:
    """A deck's propeller power increment at one Mach, noted; None, noted, when $PROPWR lacks an input the terms
    need or asks for what they do not cover."""
    try:
        p = read_propeller(rd)
        _refuse_uncovered(rd, p)
        increment = propeller_increment(p, wing, tail, ref, alphas_deg)
    except Refused as r:
        rd.notes.append(f"${r.namelist} {r.variable}: {r.message}; propeller power's increments (DATCOM 4.6) are "
                        "not estimated")
        return None
    thrust = p.thrust != 0.0
    rd.notes.append(
        "propeller power included in CL, Cm, CL_alpha, Cm_alpha (DATCOM 4.6.1-4.6.3, Digital DATCOM's PRPWEF, "
        f"THSTCP = {p.thrust:g}): the propellers' normal force ((C_Nalpha)_p = {normal_force_parameter(p):.4f} by "
        "figure 4.6.1-25A) and its moment, the wing's lift lost to their downwash (figure 4.6.1-27)"
        + (", the thrust vector's lift and its offset's moment, the wing's lift in the slipstream's dynamic pressure "
           "(the exposed panels' C_L along alpha) and its zero-lift moment there (4.1.4.1, without the wing's "
           "twist, as the program takes a wing twisted down)" if thrust else "")
        + (", the tail's lift in the slipstream's dynamic pressure (figure 4.6.3-16)" if tail is not None else "")
        + (f" and its downwash increment there (figure 4.6.3-{14 if p.engines == 1.0 else 15})"
           if tail is not None and thrust else "")
        + drag_note(p.engines, p.thrust, bool(increment.cd)))
    return increment

