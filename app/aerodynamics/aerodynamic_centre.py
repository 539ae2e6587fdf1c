"""Where a lifting surface's lift acts, subsonic, as Digital DATCOM places it (docs/estimation.md, "The methods"):
the exposed panels' aerodynamic centre (4.1.4.2) and the centre of the lift they carry over onto the body
(4.3.2.2). Chart values from app/aerodynamics/charts (``charts.chart``), each file naming its datcom.f routine and
lines.

The panels' centre (routine CMALPH, datcom.f lines 4861-4961), measured aft of the exposed root chord's leading
edge in exposed root chords c_r:

- a straight-tapered planform (TYPE 1) of high aspect ratio, A > ARCL/((C₁ + 1) cos Λ_LE) (the classification of
  4.1.3.4, routine ARCLSS): the quarter chord of its mean aerodynamic chord, moved by the section's aerodynamic
  centre off the quarter chord, (x_ac/c − ¼) c̄, where the section's is known (lines 4897-4903);
- otherwise figure 4.1.4.2-26A (tan Λ_LE/β < 1) or -26B (β/tan Λ_LE ≤ 1) at A tan Λ_LE and the taper ratio;
- a cranked or double-delta planform (TYPE 3, 2): the same figures for the inboard panel (from the exposed root
  to the break) and for the outboard panel carried inboard to half the inboard panel's span, their centres
  weighted by each panel's lift slope (4.1.3.2) times its area (lines 4908-4958).

The carry-over's centre (routine WBCM, lines 47589-47634): x'_ac/c_re at βA = 0 from figure 4.3.2.2-36B, at βA ≥ 4
¼ + (b − d)/(2 c_re) tan Λ_c/4 · f(d/b) (figure 4.3.2.2-35), between them the quarter ellipse through both that the
program fits, c_re the exposed root chord, A, λ, Λ the exposed panels'.

Approximations: the charts are read linearly; a forward-swept leading edge (the program's FWDXAC) is taken at the
quarter chord of the mean aerodynamic chord.

Pure Python: lengths [m], angles as their tangents.
"""

from __future__ import annotations

import math

from app.aerodynamics import methods as m
from app.aerodynamics.charts import CLAMP, QUADRATIC, chart
from app.aerodynamics.planform import Panel

ARCL_DEFAULT = 3.5  # $WGPLNF ARCL, the aspect-ratio classification constant (datcom.f line 3826)
# figure 4.1.4.2-26's extrapolation as CMALPH's calls ask (taper, A tan Λ_LE, the sweep parameter): TLIN3X 2,0,0,2,0,0
_FLAGS = (CLAMP, QUADRATIC, CLAMP)


def chart_centre(aspect: float, tan_le: float, taper: float, beta: float) -> float:
    """x'_ac/c_r of a straight-tapered panel from figure 4.1.4.2-26A (tan Λ_LE/β < 1) or -26B (β/tan Λ_LE), at
    A tan Λ_LE and the taper ratio (a leading edge unswept taken at tan Λ_LE = 10⁻⁴, as the program does)."""
    tan_le = tan_le if tan_le != 0.0 else 1.0e-4
    ratio = tan_le / beta
    if ratio < 1.0:
        return chart("4.1.4.2-26A_xac_over_cr")(taper, aspect * tan_le, ratio, below=_FLAGS, above=_FLAGS)
    return chart("4.1.4.2-26B_xac_over_cr")(taper, aspect * tan_le, 1.0 / ratio, below=_FLAGS, above=_FLAGS)


def high_aspect(exposed: Panel, arcl: float = ARCL_DEFAULT) -> bool:
    """Whether the exposed planform is of high aspect ratio for 4.1.4.2: A > ARCL/((C₁ + 1) cos Λ_LE), C₁ of
    figure 4.1.3.4-24B at its taper ratio (routine ARCLSS, datcom.f lines 411-431)."""
    c1 = chart("4.1.3.4-24A_C1")(exposed.taper)
    cos_le = 1.0 / math.sqrt(1.0 + exposed.tan_sweep(0.0) ** 2)
    return exposed.aspect > arcl / ((c1 + 1.0) * cos_le)


def _cranked_centre(e: Panel, mach: float, slope: float) -> float:
    """x'_ac/c_r of a cranked exposed planform: the inboard panel's and the outboard panel's (carried inboard to half
    the inboard span) from figure 4.1.4.2-26, weighted by lift slope (4.1.3.2) times area."""
    c = e.crank
    assert c is not None
    beta = m.prandtl_glauert_beta(mach)
    cr, span = e.root_chord, e.semispan
    tan_in = c.le / c.y
    tan_out = (c.le_tip - c.le) / (span - c.y)
    half = c.y / 2.0
    c_ext = c.chord_tip + (span - half) * (c.chord - c.chord_tip) / (span - c.y)
    panels = (  # (twice the area of one side, semispan, root chord, tip chord, tan Λ_LE)
        ((cr + c.chord) * c.y, c.y, cr, c.chord, tan_in),
        ((c_ext + c.chord_tip) * (span - half), span - half, c_ext, c.chord_tip, tan_out),
    )
    weights, centres = [], []
    for area, s, root, tip, tan_le in panels:
        aspect, taper = 4.0 * s * s / area, tip / root
        tan_half = tan_le - 2.0 / aspect * (1.0 - taper) / (1.0 + taper)
        weights.append(m.lift_curve_slope(aspect, mach, slope, tan_half) * area)
        centres.append(chart_centre(aspect, tan_le, taper, beta) * root / cr)
    centres[1] += (c.le - half * tan_out) / cr
    return sum(w * x for w, x in zip(weights, centres, strict=True)) / sum(weights)


def panels_centre(panel: Panel, mach: float, slope: float, section_ac: float | None = None,
                  arcl: float = ARCL_DEFAULT) -> float:
    """x [m] of the aerodynamic centre of ``panel``'s exposed panels (4.1.4.2, as the module describes), its
    section lift slope ``slope`` [1/rad] at ``mach`` (the cranked panels' weights) and the section's aerodynamic
    centre ``section_ac`` [x/c] (None: at the quarter chord)."""
    e = panel.exposed()
    if panel.planform_type != 1 and e.crank is not None:
        return e.x_apex + _cranked_centre(e, mach, slope) * e.root_chord
    tan_le = e.tan_sweep(0.0)
    if panel.planform_type == 1 and (high_aspect(e, arcl) or tan_le < 0.0):
        return e.x_quarter_mac() + (0.0 if section_ac is None else (section_ac - 0.25) * e.mac)
    return e.x_apex + chart_centre(e.aspect, tan_le, e.taper, m.prandtl_glauert_beta(mach)) * e.root_chord


def damping_centre(panel: Panel, slope: float, arcl: float = ARCL_DEFAULT) -> float:
    """x [m] of the centre about which Digital DATCOM takes the exposed panels' C_mq (7.1.1.2; its dC_m/dC_L at
    M = 0, routine CMALPO, datcom.f lines 5105-5385, SUBPAW's DYN(21)): the panels' centre of ``panels_centre``
    at M = 0 without the section's aerodynamic centre, except that a straight-tapered planform (TYPE 1, with a break
    or without) of high aspect ratio is taken at the quarter chord of the theoretical planform's mean aerodynamic
    chord (its A(161), line 5318), not the exposed panels'."""
    e = panel.exposed()
    if panel.planform_type == 1 and e.tan_sweep(0.0) >= 0.0 and high_aspect(e, arcl):
        return panel.x_quarter_mac()
    return panels_centre(panel, 0.0, slope, None, arcl)


def carryover_centre(panel: Panel, mach: float) -> float:
    """x [m] of the centre of the lift ``panel``'s exposed panels carry over onto the body (4.3.2.2: figures
    4.3.2.2-35 and -36B and the program's ellipse between βA = 0 and 4, as the module describes)."""
    e = panel.exposed()
    tan_le = e.tan_sweep(0.0)
    at_zero = chart("4.3.2.2-36B_carryover_ac_zero")(0.25 * e.aspect * (1.0 + e.taper) * tan_le)
    d = 2.0 * panel.body_semiwidth
    at_four = 0.25 + (panel.span - d) / (2.0 * e.root_chord) * e.tan_sweep(0.25) \
        * chart("4.3.2.2-35_carryover_ac")(d / panel.span)
    arg = m.prandtl_glauert_beta(mach) * e.aspect
    if arg >= 4.0:
        return e.x_apex + at_four * e.root_chord
    # the quarter ellipse centred at (4, at_zero) through (0, at_zero) and (4, at_four) (WBCM's fit)
    return e.x_apex + (at_zero + (at_four - at_zero) * math.sqrt(max(0.0, 1.0 - (1.0 - arg / 4.0) ** 2))) \
        * e.root_chord
