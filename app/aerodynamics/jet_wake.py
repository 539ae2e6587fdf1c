"""The jet wake's downwash at the horizontal tail (DATCOM 4.6.1, 4.6.2), as Digital DATCOM's JETPWE adds it to jet
power's increments (datcom.f lines 16336-16408, 16422-16438; ``app.aerodynamics.power`` for the rest):

    ΔC_L,H = C_Lα,H Δε (Δε̄/Δε) q_H/q,  ΔC_m,H = −ΔC_L,H (x_H − x_cg)/c̄,

C_Lα,H the tail's own lift slope at the first α (DATCOM's HT(101)), q_H/q the wing wake's at each α, x_H the tail's
quarter-MAC, Δε̄/Δε figure 4.6.1-28's at the jet's span station over the tail's semispan and its height under the
tail over the tail's span z_j'/b_H, and Δε by the jet's kind (the jet's velocity V_j = JEVELO against the free
stream's speed of sound a = 49.0 √T [ft/s, °R], AMBTMP):

1. subsonic, the tail within 16 exit radii: figure 4.6.1-30 read inversely at x_e'/r_j and z_j'/r_j for the
   equivalent velocity ratio V_j'/V of figure 4.6.1-29 (at T/T_j, the temperatures in kelvin, 273 + 0.556 (T − 492));
2. subsonic, farther: figure 4.6.1-31's z_j' Δε/x_h' at S C_T/x_h'², x_h' = x_e' + 4.6 r_j;
3. supersonic (V_j ≥ a): as 1 about the equivalent orifice of figures 4.6.1-32A (its radius, at the jet's total
   pressure over the ambient, JETOTP/AMBSTP) and 4.6.1-32B (its displacement downstream).

x_e' is the tail's distance behind the jet exit along the thrust axis, z_j' the tail's height over the jet's axis
(the exit's height, JEVLOC, raised by r_j sin i_T/tan θ_j, θ_j = JEANGL). The program's units: a deck in feet.

Pure Python and numpy: frozen dataclasses in and out. Lengths [m], angles [rad] unless named [deg].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.aerodynamics.charts import CLAMP, LINEAR, QUADRATIC, chart
from app.aerodynamics.planform import Panel
from app.aerodynamics.reader import DIM_METRES, NamelistReader

SOUND_SPEED_FT = 49.0  # a = 49.0 √T [ft/s] at T [°R] (JETPWE line 16348)


@dataclass(frozen=True)
class JetWake:
    """$JETPWR's inputs to the wake term: the exit's radius r_j [m] and half-angle θ_j [rad], the jet's velocity
    [ft/s], the ambient and jet static temperatures [°R], the jet's total and the ambient static pressures (any one
    unit; None where the jet is subsonic and they are not given)."""

    radius: float
    angle: float
    velocity: float
    ambient_temperature: float
    jet_temperature: float | None
    total_pressure: float | None
    ambient_pressure: float | None


def read_wake(rd: NamelistReader) -> JetWake | str:
    """The wake term's inputs, or why it cannot be had (the first input missing, a deck not in feet)."""
    if rd.scale != DIM_METRES["FT"]:
        return "a deck not in feet (JETPWE's jet velocity and speed of sound are in ft/s, its temperatures in °R)"
    missing = [k for k in ("JERAD", "JEANGL", "JEVELO", "AMBTMP") if not isinstance(rd.raw("JETPWR", k), float)]
    if missing:
        return f"$JETPWR {missing[0]} not given"
    values = {k: rd.raw("JETPWR", k) for k in ("JESTMP", "JETOTP", "AMBSTP")}
    return JetWake(rd.number("JETPWR", "JERAD", length=True, positive=True),
                   math.radians(rd.number("JETPWR", "JEANGL")), rd.number("JETPWR", "JEVELO"),
                   rd.number("JETPWR", "AMBTMP", positive=True),
                   *(float(v) if isinstance(v, float) else None for v in values.values()))


def _kelvin(rankine: float) -> float:
    return 273.0 + 0.556 * (rankine - 492.0)  # JETPWE's statement function TMPINK (line 16309)


def _inverse(part: str, x: float, z: float) -> float:
    """The downwash increment of figure 4.6.1-30's part ``part`` whose curve passes z at x (TLINVS, lines
    9497-9560): the first curve's where z lies above it, the last's where below, else linear between the two
    curves about it."""
    c = chart(f"4.6.1-30{part}_jet_downwash")
    levels = sorted({r[0] for r in c.rows})
    heights = [c(d, x) for d in levels]
    if z >= heights[0]:
        return levels[0]
    for k in range(len(levels) - 1):
        if heights[k] >= z >= heights[k + 1]:
            span = heights[k] - heights[k + 1]
            return levels[k] + (levels[k + 1] - levels[k]) * ((heights[k] - z) / span if span else 0.0)
    return levels[-1]


def near_downwash(x: float, z: float, velocity_ratio: float) -> float:
    """Δε [deg] of figure 4.6.1-30 (FG6115, datcom.f lines 9334-9420): part A to V_j'/V = 2, C from 8, B at 4, and
    linear in V_j'/V between A and B and between B and C."""
    if velocity_ratio <= 2.0:
        return _inverse("A", x, z)
    if velocity_ratio >= 8.0:
        return _inverse("C", x, z)
    if abs(velocity_ratio - 4.0) < 1e-2:
        return _inverse("B", x, z)
    if velocity_ratio < 4.0:
        a, b = _inverse("A", x, z), _inverse("B", x, z)
        return a + (b - a) * (velocity_ratio - 2.0) / 2.0
    b, c = _inverse("B", x, z), _inverse("C", x, z)
    return b + (c - b) * (velocity_ratio - 4.0) / 4.0


@dataclass(frozen=True)
class WakeGeometry:
    """The jet's place: the thrust axis's incidence i_T [rad], the exit's x, z and span station [m]."""

    incidence: float
    x_exit: float
    z_exit: float
    y_engine: float


def wake_downwash(w: JetWake, g: WakeGeometry, tail: Panel, tail_incidence: float, mach: float, thrust: float,
                  s_ref: float) -> tuple[float, float] | str:
    """(Δε [deg], Δε̄/Δε) at the tail, by the module's three kinds of jet; or why not (a supersonic jet without
    its pressures, a subsonic one near the tail without its temperature)."""
    x_h = tail.x_apex + (tail.x_quarter_mac() - tail.x_apex) * math.cos(tail_incidence)
    tan_j = math.tan(w.angle)
    sin_t, cos_t = math.sin(g.incidence), math.cos(g.incidence)
    if tan_j == 0.0:
        return "$JETPWR JEANGL 0: the jet's axis height needs its exit half-angle"
    z_axis = g.z_exit + w.radius * sin_t / tan_j
    height = (x_h - g.x_exit) * sin_t + (tail.z - z_axis) * cos_t
    behind = (x_h - g.x_exit) / cos_t
    span_q = (CLAMP, CLAMP), (QUADRATIC, QUADRATIC)
    ratio = chart("4.6.1-28_jet_downwash_span")(g.y_engine / tail.semispan, height / (2.0 * tail.semispan),
                                               below=span_q[0], above=span_q[1])
    supersonic = w.velocity >= SOUND_SPEED_FT * math.sqrt(w.ambient_temperature)
    if not supersonic and behind / w.radius > 16.0:
        x_far = behind + 4.6 * w.radius
        value = chart("4.6.1-31_jet_downwash_far")(s_ref * thrust / x_far ** 2, below=(CLAMP,), above=(LINEAR,))
        return value / (height / x_far), ratio
    if w.jet_temperature is None:
        return "$JETPWR JESTMP not given"
    radius = w.radius
    if supersonic:
        if w.total_pressure is None or w.ambient_pressure is None:
            return "$JETPWR " + ("JETOTP" if w.total_pressure is None else "AMBSTP") + " not given (a supersonic jet)"
        radius = w.radius * chart("4.6.1-32A_equivalent_radius")(w.total_pressure / w.ambient_pressure,
                                                               below=(QUADRATIC,), above=(QUADRATIC,))
        shift = w.radius * chart("4.6.1-32B_orifice_displacement")(radius / w.radius, below=(CLAMP,),
                                                                  above=(QUADRATIC,))
        behind += shift
        height = (behind + radius / tan_j) * sin_t + cos_t * (tail.z - (g.z_exit - shift * sin_t))
        ratio = chart("4.6.1-28_jet_downwash_span")(g.y_engine / tail.semispan, height / (2.0 * tail.semispan),
                                                   below=span_q[0], above=span_q[1])
    velocity = w.velocity / (mach * SOUND_SPEED_FT * math.sqrt(w.ambient_temperature))
    equivalent = chart("4.6.1-29_equivalent_velocity_ratio")(
        _kelvin(w.ambient_temperature) / _kelvin(w.jet_temperature), velocity,
        below=(QUADRATIC, CLAMP), above=(QUADRATIC, LINEAR))
    return near_downwash(behind / radius, height / radius, equivalent), ratio


def wake_increment(downwash_deg: float, ratio: float, slope: float, q_ratio: Sequence[float], x_arm: float,
                   c_ref: float) -> tuple[np.ndarray, np.ndarray]:
    """(ΔC_L,H, ΔC_m,H) at each α: the tail's own slope ``slope`` [1/rad] on S_ref times Δε Δε̄/Δε and q_H/q,
    and its moment about the moment centre, ``x_arm`` = x_H − x_cg [m]."""
    cl = slope * math.radians(downwash_deg) * ratio * np.asarray(q_ratio, dtype=float)
    return cl, -cl * x_arm / c_ref
