"""Power effects on the longitudinal static coefficients (DATCOM 4.6), as Digital DATCOM adds them to C_L, C_m and
C_D and prints "JET/PROPELLER POWER EFFECTS INCLUDED IN THE LONGITUDINAL STABILITY RESULTS" (HEADR, datcom.f lines
11652-11662: the increments ``POWER`` added to the power-off coefficients; their slopes, CLA and CMA, along the α
schedule, M30O36 lines 20278-20291 and M13O15).

Jet power (4.6.1, 4.6.2; subroutine JETPWE, datcom.f lines 16181-16465), per engine and summed over the NENGSJ:

- the thrust vector's lift, ΔC_L,T = N C_T sin(α + i_T) (C_T = THSTCJ, i_T = AIETLJ; line 16414);
- the inlet's normal force, ΔC_L,N = 2 N A_in/S sin(α + i_T + ε_u) (A_in = JINLTA; lines 16333, 16418-16421), with
  the wing's upwash at the inlet ε_u = (dε_u/dα)(α − α0,W), α0,W the wing's zero-lift angle of attack (its section's,
  its twist's, less its incidence), the upwash gradient from figure 4.4.1-73 at the wing's aspect ratio and the
  inlet's distance ahead of the wing in local chords x̄ (lines 16312-16331);
- the thrust offset's moment, ΔC_m,T = −N C_T z̄/c̄, z̄ = cos i_T (z_e − z_cg) + sin i_T (x_e − x_cg) (JEVLOC,
  JEALOC; lines 16409-16410), and the inlet force's, ΔC_m,N = −ΔC_L,N (x_in − x_cg)/c̄ (JIALOC; lines 16431-16432);
- no drag ("no methods are defined", lines 16458-16463).

With a horizontal tail, the jet wake's downwash at it (figures 4.6.1-28 to -32, lines 16336-16408 and FG6115:
``jet_wake``), where the deck gives what it needs; else left out, noted. Propeller power: ``propeller``.

Pure Python and numpy: frozen dataclasses in and out. Lengths [m], angles [rad] unless named [deg].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.aerodynamics.buildup import PowerIncrement, Reference
from app.aerodynamics.charts import QUADRATIC, chart
from app.aerodynamics.downwash import table_value
from app.aerodynamics.estimate_layout import TailLift
from app.aerodynamics.jet_wake import JetWake, WakeGeometry, read_wake, wake_downwash, wake_increment
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import NamelistReader, Refused

RAD = 180.0 / math.pi


@dataclass(frozen=True)
class Jet:
    """A deck's $JETPWR as the inlet and thrust terms read it: the number of engines N, the thrust coefficient of
    one C_T (on q S), the thrust line's incidence i_T [rad], one inlet's capture area A_in [m²], the inlet's x, the
    engine's span station, the exit's x and z [m]."""

    engines: float
    thrust: float
    incidence: float
    inlet_area: float
    x_inlet: float
    y_engine: float
    x_exit: float
    z_exit: float


def read_jet(rd: NamelistReader) -> Jet:
    """$JETPWR's inputs to the inlet and thrust terms; ``Refused`` names one the terms need and the deck lacks."""
    why = "jet power's inlet normal force (DATCOM 4.6.1)"
    thrust = rd.number("JETPWR", "THSTCJ", 0.0, why="no thrust: Digital DATCOM's unset value")
    exit_why = "the thrust offset's moment (DATCOM 4.6.2)"
    return Jet(engines=rd.number("JETPWR", "NENGSJ", why=why, positive=True), thrust=thrust,
               incidence=math.radians(rd.number("JETPWR", "AIETLJ", 0.0, why="Digital DATCOM's unset value")),
               inlet_area=rd.number("JETPWR", "JINLTA", why=why) * rd.scale ** 2,
               x_inlet=rd.number("JETPWR", "JIALOC", length=True, why=why),
               y_engine=rd.number("JETPWR", "JELLOC", length=True, why=why),
               x_exit=rd.number("JETPWR", "JEALOC", length=True, why=exit_why) if thrust else 0.0,
               z_exit=rd.number("JETPWR", "JEVLOC", length=True, why=exit_why) if thrust else 0.0)


def inlet_distance(wing: Panel, y: float, x_inlet: float, incidence: float) -> float:
    """x̄ of figure 4.4.1-73: the inlet's distance ahead of the wing at the engine's station ``y`` [m] in the local
    chord, times cos i_W (``incidence`` [rad]), as JETPWE takes it (lines 16312-16326): from the local quarter chord,
    the leading edge along the planform's (equivalent) leading-edge sweep from the apex; outboard of a break from the
    local leading edge itself, along that sweep to the break and the outboard panel's beyond. The local chord is the
    true one (inboard of a break the program interpolates it between the root and break chords over the whole
    semispan)."""
    ys, _, chords = wing.outline()
    chord = float(np.interp(y, ys, chords))
    tan_le = wing.tan_sweep(0.0)
    if wing.crank is not None and y > wing.crank.y:
        le = wing.crank.y * tan_le + (y - wing.crank.y) * wing.panel_tan_sweeps(0.0)[-1]
    else:
        le = y * tan_le + 0.25 * chord
    return (wing.x_apex + le - x_inlet) * math.cos(incidence) / chord


def upwash_gradient(aspect: float, x_bar: float) -> float:
    """dε_u/dα at the plane of symmetry ahead of the wing, figure 4.4.1-73 (both arguments continued along the
    parabola of their last three points beyond the chart, TLINEX flags 2)."""
    q = (QUADRATIC, QUADRATIC)
    return chart("4.4.1-73_upwash_gradient")(aspect, x_bar, below=q, above=q)


def slopes(alphas_deg: Sequence[float], values: Sequence[float]) -> tuple[float, ...]:
    """d/dα [1/rad] of ``values`` at each α of ``alphas_deg`` as DATCOM takes CLA and CMA of the increments (TBFUNX
    along the α schedule, ends held: ``downwash.table_value``); zero for a single α."""
    if len(alphas_deg) < 2:
        return tuple(0.0 for _ in alphas_deg)
    return tuple(table_value(a, alphas_deg, values, 0, 0)[1] * RAD for a in alphas_deg)


def jet_increment(jet: Jet, wing: Panel, wing_zero_lift: float, wing_incidence: float, ref: Reference,
                  alphas_deg: Sequence[float]) -> PowerIncrement:
    """The jet's inlet and thrust terms (the module's) at each α [deg]: ``wing_zero_lift`` [rad] the wing's
    α0,W (relative to the body axis: its incidence in it), ``wing_incidence`` i_W [rad] for x̄."""
    a = np.radians(np.asarray(alphas_deg, dtype=float))
    gradient = upwash_gradient(wing.aspect, inlet_distance(wing, jet.y_engine, jet.x_inlet, wing_incidence))
    upwash = gradient * (a - wing_zero_lift)
    cl_thrust = jet.engines * jet.thrust * np.sin(a + jet.incidence)
    cl_inlet = 2.0 * jet.engines * jet.inlet_area / ref.s_ref * np.sin(a + jet.incidence + upwash)
    offset = math.cos(jet.incidence) * (jet.z_exit - ref.z_cg) + math.sin(jet.incidence) * (jet.x_exit - ref.x_cg)
    cm = -jet.engines * jet.thrust * offset / ref.c_ref - cl_inlet * (jet.x_inlet - ref.x_cg) / ref.c_ref
    cl = tuple(float(x) for x in cl_thrust + cl_inlet)
    cms = tuple(float(x) for x in cm)
    return PowerIncrement(cl, cms, slopes(alphas_deg, cl), slopes(alphas_deg, cms), ("4.6.1", "4.6.2"))


@dataclass(frozen=True)
class JetTail:
    """The horizontal tail as the jet wake's term reads it: its planform and incidence [rad], and the build-up's
    tail at each Mach (its own slope at the first α and q_H/q at each α: ``estimate_layout.TailLift``)."""

    panel: Panel
    incidence: float
    at_mach: Sequence[TailLift]


def _with_wake(rd: NamelistReader, jet: Jet, tail: JetTail, machs: Sequence[float], ref: Reference,
               base: PowerIncrement, alphas_deg: Sequence[float]) -> list[PowerIncrement]:
    """``base`` with the jet wake's downwash at the tail (``jet_wake``) at each Mach, noted; without it, noted, where
    the deck lacks what the term needs."""
    wake = read_wake(rd)
    exit_given = all(isinstance(rd.raw("JETPWR", k), float) for k in ("JEALOC", "JEVLOC"))
    if isinstance(wake, JetWake) and not exit_given:
        wake = "$JETPWR JEALOC or JEVLOC not given"
    out = []
    for mach, at in zip(machs, tail.at_mach, strict=True):
        found = wake if isinstance(wake, str) else wake_downwash(
            wake, WakeGeometry(jet.incidence, rd.number("JETPWR", "JEALOC", length=True),
                               rd.number("JETPWR", "JEVLOC", length=True), jet.y_engine),
            tail.panel, tail.incidence, mach, jet.thrust, ref.s_ref)
        if isinstance(found, str):
            rd.notes.append(f"the jet wake's downwash at the horizontal tail (DATCOM 4.6.1, figures 4.6.1-28 to -32) "
                            f"left out: {found}")
            return [base for _ in machs]
        x_h = tail.panel.x_apex + (tail.panel.x_quarter_mac() - tail.panel.x_apex) * math.cos(tail.incidence)
        dcl, dcm = wake_increment(*found, at.slope, at.q_ratio, x_h - ref.x_cg, ref.c_ref)
        cl = tuple(float(x) for x in np.asarray(base.cl) + dcl)
        cm = tuple(float(x) for x in np.asarray(base.cm) + dcm)
        out.append(PowerIncrement(cl, cm, slopes(alphas_deg, cl), slopes(alphas_deg, cm), base.sections))
        rd.notes.append(f"the jet wake's downwash at the horizontal tail at Mach {mach:g}: Δε = {found[0]:.3f}°, "
                        f"Δε̄/Δε = {found[1]:.3f} (DATCOM 4.6.1, figures 4.6.1-28 to -32), times the tail's slope at "
                        "the first α and q_H/q")
    return out


def jet_power(rd: NamelistReader, wing: Panel, wing_zero_lift: float, tail: JetTail | None, ref: Reference,
              alphas_deg: Sequence[float], machs: Sequence[float]) -> list[PowerIncrement] | None:
    """A deck's jet power increment at each Mach, noted; None, noted, when $JETPWR lacks an input the inlet's
    terms need (``buildup.without_power`` then withholds what it changes)."""
    try:
        jet = read_jet(rd)
    except Refused as r:
        rd.notes.append(f"$JETPWR {r.variable}: {r.message}; jet power's increments (DATCOM 4.6.1, 4.6.2) are "
                        "not estimated")
        return None
    incidence = math.radians(rd.number("SYNTHS", "ALIW", 0.0, why="DATCOM's default"))
    x_bar = inlet_distance(wing, jet.y_engine, jet.x_inlet, incidence)
    rd.notes.append(
        "jet power included in CL, Cm, CL_alpha, Cm_alpha (DATCOM 4.6.1, 4.6.2, Digital DATCOM's JETPWE): the thrust "
        "vector's lift and its offset's moment, the inlets' normal force in the wing's upwash (figure 4.4.1-73, "
        f"dε_u/dα = {upwash_gradient(wing.aspect, x_bar):.3f} at A = {wing.aspect:.2f}, x̄ = {x_bar:.3f}) and its "
        "moment; CD and CD_alpha are the power-off polar (DATCOM's jet power adds no drag)")
    base = jet_increment(jet, wing, wing_zero_lift, incidence, ref, alphas_deg)
    return [base for _ in machs] if tail is None else _with_wake(rd, jet, tail, machs, ref, base, alphas_deg)
