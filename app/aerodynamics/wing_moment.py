"""A low-aspect-ratio wing's centre of pressure along α, subsonic, as Digital DATCOM moves it (DATCOM 4.1.4.3;
docs/estimation.md, "The methods"). Chart values from app/aerodynamics/charts (``charts.chart``), each file naming
its datcom.f routine and lines.

Routine CMALPH (datcom.f lines 4967-5084) takes it for a wing of A ≤ 6/((C₁ + 1) cos Λ_LE) with a leading edge
not swept forward, in exposed root chords c_r aft of the exposed root's leading edge:

- at the wing's maximum lift, (x_cp/c_r)_max = (x_cp/c_r)_1 + (x_cp/c_r)_2: figure 4.1.4.3-21A at the section's Δy
  and figure 4.1.4.3-22A at A and (C₃ + 1) A tan Λ_LE, C₃ of figure 4.1.4.3-21B at the taper ratio;
- (x_cp/c_r)_ref = (x_cp/c_r)_max / sin α_CLmax − (x_ac/c_r) / tan α_CLmax, x_ac of 4.1.4.2;
- below α_ref = arctan(tan α_CLmax / 0.6): x_cp/c_r = (x_ac/c_r) cos α + [(x_cp/c_r)_ref + Δ₃ + Δ₄] sin α, Δ₃ of
  figure 4.1.4.3-23A (-23B above α_CLmax) at tan α/tan α_CLmax (its inverse) and the stability index (figure
  4.1.4.3-22B at A tan Λ_LE and the taper ratio), Δ₄ of figure 4.1.4.3-24B-1 (-24B-2) at the same ratio and the
  aspect-ratio index (figure 4.1.4.3-24A at A cos Λ_LE and the taper ratio);
- above α_ref: linear in α from its value there to the area's centroid at 90° (for a straight-tapered planform
  (λ + c + (1 + cλ)/(1 + λ))/3 with c = A(1 + λ) tan Λ_LE/4; for a cranked one the middle of the MAC).

The wing's C_m is then C_m0 + C_N (x_cg − x_cp) c_r/(c_r c̄) at each α, C_N its normal force. Angles are the wing's
own (its incidence included), as the program's.

Pure Python and numpy: angles [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.aerodynamics import methods as m
from app.aerodynamics.aerodynamic_centre import panels_centre
from app.aerodynamics.charts import CLAMP, LINEAR, QUADRATIC, chart
from app.aerodynamics.planform import Panel
from app.aerodynamics.wing_lift import PanelSection, wing_stall
from app.aerodynamics.wing_lift import low_aspect_alpha_max as alpha_max_low

_EDGE = (QUADRATIC, CLAMP)  # 4.1.4.3-23A/B and -24B-1/2: TLINEX 2,0,2,0


def nonlinear_range(exposed: Panel) -> bool:
    """Whether 4.1.4.3 moves the exposed wing's centre of pressure along α: A ≤ 6/((C₁ + 1) cos Λ_LE) (C₁ of figure
    4.1.3.4-24B at its taper ratio) and Λ_LE ≥ 0 (CMALPH, datcom.f lines 4967-4969)."""
    c1 = chart("4.1.3.4-24A_C1")(exposed.taper)
    tan_le = exposed.tan_sweep(0.0)
    return tan_le >= 0.0 and exposed.aspect <= 6.0 / ((c1 + 1.0) / math.sqrt(1.0 + tan_le * tan_le))


def low_aspect_alpha_max(exposed: Panel, mach: float) -> float:
    """α_CLmax [rad] of a wing of low aspect ratio for 4.1.3.4 (the angle only, as 4.1.4.3 needs it), of the
    exposed planform: ``wing_lift.low_aspect_alpha_max``."""
    return alpha_max_low(exposed.aspect, exposed.taper, exposed.tan_sweep(0.0), mach)


@dataclass(frozen=True)
class PressureCentre:
    """What 4.1.4.3 needs of the exposed wing, all in its root chords: x_ac/c_r (4.1.4.2), (x_cp/c_r)_ref, the
    centroid's x/c_r (at 90°), α_CLmax and α_ref [rad], the stability and aspect-ratio indices."""

    x_ac: float
    reference: float
    centroid: float
    alpha_max: float
    alpha_ref: float
    stability: float
    aspect_index: float

    def at(self, alpha: np.ndarray) -> np.ndarray:
        """x_cp/c_r at each of the wing's angles ``alpha`` [rad]."""
        return np.array([self._one(float(a)) for a in np.atleast_1d(alpha)])

    def _one(self, a: float) -> float:
        if a > self.alpha_ref:
            at_ref = self._below(self.alpha_ref)
            return at_ref + (self.centroid - at_ref) / (math.pi / 2.0 - self.alpha_ref) * (a - self.alpha_ref)
        return self._below(a)

    def _below(self, a: float) -> float:
        t_max = math.tan(self.alpha_max)
        if math.tan(a) > t_max:  # beyond the maximum lift: the -23B/-24B-2 figures at tan α_CLmax/tan α
            r = t_max / math.tan(a)
            d3 = chart("4.1.4.3-23B_dxcp3_above")(r, self.stability, below=_EDGE, above=_EDGE)
            d4 = chart("4.1.4.3-24B2_dxcp4_above")(r, self.aspect_index, below=_EDGE, above=_EDGE)
        else:
            r = abs(math.tan(a) / t_max)
            d3 = chart("4.1.4.3-23A_dxcp3")(r, self.stability, below=_EDGE, above=_EDGE)
            d4 = chart("4.1.4.3-24B1_dxcp4")(r, self.aspect_index, below=_EDGE, above=_EDGE)
        return self.x_ac * math.cos(a) + (self.reference + d3 + d4) * math.sin(a)


def pressure_centre(exposed: Panel, x_ac: float, delta_y: float, alpha_max: float, straight: bool,
                    x_mac_middle: float) -> PressureCentre:
    """4.1.4.3's centre of pressure of the exposed wing ``exposed`` (as the module describes): its aerodynamic
    centre ``x_ac`` [x/c_r] (4.1.4.2), the section's Δy [% chord], the wing's α_CLmax [rad] (4.1.3.4, its own
    angle), whether it is straight-tapered (its centroid by the closed form, else ``x_mac_middle`` [x/c_r], the
    middle of its MAC)."""
    aspect, taper, tan_le = exposed.aspect, exposed.taper, exposed.tan_sweep(0.0)
    c3 = chart("4.1.4.3-21B_C3")(taper)
    at_max = chart("4.1.4.3-21A_xcp1")(delta_y, below=(QUADRATIC,), above=(QUADRATIC,)) \
        + chart("4.1.4.3-22A_xcp2")(aspect, (c3 + 1.0) * aspect * tan_le, below=(QUADRATIC, CLAMP),
                                    above=(QUADRATIC, LINEAR))
    reference = at_max / math.sin(alpha_max) - x_ac / math.tan(alpha_max)
    c = aspect * (1.0 + taper) * tan_le / 4.0
    centroid = (taper + c + (1.0 + c * taper) / (1.0 + taper)) / 3.0 if straight else x_mac_middle
    stability = chart("4.1.4.3-22B_stability_index")(aspect * tan_le, taper, below=(LINEAR, CLAMP),
                                                      above=(LINEAR, CLAMP))
    cos_le = 1.0 / math.sqrt(1.0 + tan_le * tan_le)
    aspect_index = chart("4.1.4.3-24A_aspect_index")(aspect * cos_le, taper, below=(CLAMP, CLAMP),
                                                      above=(QUADRATIC, CLAMP))
    return PressureCentre(x_ac, reference, centroid, alpha_max, math.atan(math.tan(alpha_max) / 0.6), stability,
                          aspect_index)


def pressure_shift(wing: Panel, mach: float, slope: float, section: PanelSection, section_ac: float | None,
                   arcl: float, zero_own: float, c_ref: float, wing_alphas: np.ndarray) -> np.ndarray:
    """How far aft of its aerodynamic centre (4.1.4.2, ``aerodynamic_centre.panels_centre``) 4.1.4.3 moves the
    exposed wing's centre of pressure at each of its own angles ``wing_alphas`` [rad], over c̄ [m]: its section
    lift slope ``slope`` [1/rad], Δy and c_lmax ``section``, aerodynamic centre ``section_ac`` [x/c], ARCL, the
    wing's zero-lift angle in its own axes ``zero_own`` [rad]; α_CLmax by 4.1.3.4 (``wing_lift.wing_stall``) for a
    wing of high aspect ratio, else ``low_aspect_alpha_max``."""
    e = wing.exposed()
    slope_e = m.lift_curve_slope(e.aspect, mach, slope, e.tan_sweep(0.5))
    stall = wing_stall(e.aspect, e.taper, e.tan_sweep(0.0), mach, section.delta_y, section.clmax, slope_e, zero_own,
                       arcl)
    alpha_max = stall.alpha_span + zero_own if stall.high_aspect else low_aspect_alpha_max(e, mach)
    x_ac = (panels_centre(wing, mach, slope, section_ac, arcl) - e.x_apex) / e.root_chord
    middle = (e.x_quarter_mac() - e.x_apex + 0.25 * e.mac) / e.root_chord
    centre = pressure_centre(e, x_ac, section.delta_y, alpha_max, wing.planform_type == 1, middle)
    shift: np.ndarray = (centre.at(wing_alphas) - x_ac) * e.root_chord / c_ref
    return shift
