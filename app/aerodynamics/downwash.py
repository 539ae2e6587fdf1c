"""The downwash and dynamic pressure at a horizontal tail behind a straight-tapered wing, subsonic, as Digital DATCOM
computes them at each angle of attack (USAF DATCOM 4.4.1, the method for the downwash at angle of attack from the
wing's rolled-up trailing vortices, figures 4.4.1-66 to -68; its wake's dynamic-pressure loss, the method of 4.4.1
for q_H/q). The equations are those of routines DWASH (datcom.f lines 8709-8872) and DYPRLS (lines 9074-9098);
the charts' tables are ``charts/4.4.1-68A_separation_type.csv`` and ``charts/4.4.1-68B_avg_downwash.csv``.

The method, at each angle of attack α of the schedule:
- along α' from the wing's zero lift α0 to α, in NA = min(21, max(2, ⌊|α| + 1.5⌋)) equal steps (DWASH lines
  8787-8795), the exposed panels' lift in the presence of the body C_L' = (S/S_e) K_W(B) C_L,e(α') and its slope;
- the effective aspect ratio of 4.4.1-66: A_eff/A = λ/3 + (1 − λ/3)(1.4 − (1.4 − cos Λ + 0.04 tan Λ) α̂),
  α̂ = (α' − α0)/(α_CLmax − α0), 1 where α̂ < 0.4/(1.4 − cos Λ + 0.04 tan Λ) (lines 8805-8809), and the effective
  span b_eff/b = 2 (A_eff/A)/(1 + λ + (A_eff/A)(1 − λ)) (line 8810), λ the exposed taper, Λ the quarter-chord sweep;
- the downwash gradient in the vortex plane (4.4.1-67): dε/dα_∞ = 1.62 C_L'α/(π A_eff), with
  t = 2 l₂/b + √(½(√(1 + 4/A_eff²) − 1)),  dε/dα_v = dε/dα_∞ + (1 − dε/dα_∞)/(A_eff t √(1 + t²)) (lines 8814-8817);
- ε_v(α) = ∫ dε/dα_v dα' by the trapezoidal rule (line 8861), times the average of 4.4.1-68B over the tail,
  ε/ε_v(a/(b_v/2), b_H/b_v) ≥ 0 (lines 8848-8850, 8862), with the vortex's distance below the tail
  a = h_H − x_v (α − 0.41 C_L'/(π A_eff)) − (b_eff/2) tan Γ (line 8834), x_v = l₂ + c_r − (b_eff/2) tan Λ_LE − c_t,eff/4
  the distance from the vortex's origin at the effective tip's quarter chord to the tail (lines 8821-8830; with the
  flow separating at the leading edge, 4.4.1-68A, x_v in a is l₂ + c_r − x_LE,mac, from the theoretical wing's mean
  aerodynamic chord's leading edge: line 8832 and A(22) of line 13639), and the
  vortex span b_v = b_eff − (b_eff − b_v,ru) √(x_v/((b/2) e_ru)), e_ru = 0.56 A/C_L', b_v,ru = (0.78 + 0.10(λ_th − 0.4) +
  0.003 Λ[deg]) b_eff (lines 8779, 8837-8840);
- dε/dα at each α of the schedule: the slope of the parabola through ε at it and its neighbours in the schedule,
  the end points' the slope of the two nearest (line 8868, TBFUNX).

Here e, λ, A, S_e and c̄_e are the exposed panels' (the wing as DATCOM's wing-body reads it), b, c_r, c_t and λ_th
the theoretical wing's, l₂ the distance from the theoretical root chord's trailing edge to the quarter chord of the
tail's exposed mean aerodynamic chord and h_H that point's height above it, both in the wing's chord plane with
each surface at its incidence (``pitch.wake_geometry``, DATCOM's A(24), A(12)); the angles α, α0 and α_CLmax are the
wing chord plane's, α + i_W (DWASH's schedule B(23…)), as the caller gives them.

The dynamic pressure (DYPRLS): with ε_w = 1.62 C_L,e (S/S_e)/(π A) [rad], γ = atan(h_H/l₂) and the wake's
x = l₂ cos(γ − α + ε_w)/(c̄_e cos γ):
  z_w/c̄ = 0.68 √(C_D0 (x + 0.15) S/S_e),  Δq/q = 2.42 √(C_D0 S/S_e)/(x + 0.3),  z/c̄ = x tan(ε_w + γ − α),
  q_H/q = 1 − Δq/q cos²(π z/(2 z_w)) within the wake (|z| < z_w), 1 outside it.

Approximations (in an estimate's notes when used): without the wing's stall angle A_eff = A
(α̂ = 0); a cranked wing's outer dihedral is not modelled.

Pure Python: frozen dataclasses out. Lengths [m], angles of the schedule [deg].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from app.aerodynamics.charts import LINEAR, QUADRATIC, chart

RAD = 180.0 / math.pi
# 4.4.1-68B beyond its ends as DWASH reads it (TLINEX flags 1, 2, line 8849): along a/(b_v/2) the straight line of
# the two end curves, along b_H/b_v the parabola through the last three points (a tail wider than the vortex pair)
EXTRAPOLATE_68B = (LINEAR, QUADRATIC)


@dataclass(frozen=True)
class WakeWing:
    """The wing as DATCOM 4.4.1 reads it: the exposed panels' aspect ratio, taper, area [m²] and mean aerodynamic
    chord [m]; the theoretical wing's taper, semispan [m], root and tip chords [m], its quarter-chord sweep and the
    tangent of its leading-edge sweep, its dihedral [rad]; the panels' lift factor on the body K_W(B)."""

    aspect: float
    taper: float
    area: float
    mac: float
    taper_theoretical: float
    semispan: float
    root_chord: float
    tip_chord: float
    sweep_c4: float  # [rad]
    tan_le: float
    dihedral: float  # [rad]
    k_wb: float
    x_le_mac: float = 0.0  # [m] the theoretical wing's mean aerodynamic chord's leading edge aft of its apex
    leading_edge_separation: bool = False  # 4.4.1-68A (``separates_at_leading_edge``)


@dataclass(frozen=True)
class TailPlace:
    """Where the horizontal tail is: its root chord above the wing's h_H [m], l₂ [m] (see the module) and its
    theoretical semispan [m]."""

    height: float
    l2: float
    semispan: float


@dataclass(frozen=True)
class Downwash:
    """ε [deg], dε/dα and q_H/q at each α [deg] of the schedule, with the 4.4.1-68B ratio, the vortex's distance
    below the tail a [m] and its span b_v [m] at each."""

    alphas_deg: tuple[float, ...]
    epsilon_deg: tuple[float, ...]
    gradient: tuple[float, ...]
    q_ratio: tuple[float, ...]
    average_ratio: tuple[float, ...]
    vortex_distance: tuple[float, ...]
    vortex_span: tuple[float, ...]


def separates_at_leading_edge(sweep_c4: float, delta_y: float) -> bool:
    """Whether the wing's flow separates at its leading edge (4.4.1-68A): its section's Δy [% chord] below the
    chart's threshold at its quarter-chord sweep [rad] (DWASH lines 8777-8779)."""
    return chart("4.4.1-68A_separation_type")(math.degrees(sweep_c4)) > delta_y


def table_value(x: float, xs: Sequence[float], ys: Sequence[float], below: int = 1,
                above: int = 1) -> tuple[float, float]:
    """(y, dy/dx) of a table at x as Digital DATCOM reads one (TBFUNX, datcom.f): y linear between its points,
    dy/dx the slope at x of the parabola through the bracketing interval's points and the one before; beyond
    an end (and at it), with ``below``/``above`` 1 the straight line of the two end points, with 0 or less y held
    at the end value and dy/dx the end parabola's."""
    n = len(xs)
    if n < 3:
        slope = (ys[1] - ys[0]) / (xs[1] - xs[0])
        return ys[0] + slope * (x - xs[0]), slope
    if xs[0] < x < xs[-1]:
        i = max(j for j in range(n - 1) if x >= xs[j])
        k = max(i, 1)
        y = ys[i] + (ys[i + 1] - ys[i]) * (x - xs[i]) / (xs[i + 1] - xs[i])
        return y, _parabola_slope(xs[k - 1:k + 2], ys[k - 1:k + 2], x)
    low = x <= xs[0]
    flag = below if low else above
    pts = slice(0, 3) if low else slice(n - 3, n)
    e0, e1 = (0, 1) if low else (n - 2, n - 1)
    if flag == 1:
        slope = (ys[e1] - ys[e0]) / (xs[e1] - xs[e0])
        end = e0 if low else e1
        return ys[end] + slope * (x - xs[end]), slope
    return (ys[0] if low else ys[-1]), _parabola_slope(xs[pts], ys[pts], x)


def _parabola_slope(xs: Sequence[float], ys: Sequence[float], x: float) -> float:
    x0, x1, x2 = xs
    y0, y1, y2 = ys
    return (y0 * (2 * x - x1 - x2) / ((x0 - x1) * (x0 - x2)) + y1 * (2 * x - x0 - x2) / ((x1 - x0) * (x1 - x2))
            + y2 * (2 * x - x0 - x1) / ((x2 - x0) * (x2 - x1)))


def downwash(wing: WakeWing, tail: TailPlace, s_ref: float, alphas_deg: Sequence[float], wing_cl: Sequence[float],
             alpha_zero_deg: float, alpha_stall_deg: float | None = None,
             wing_cd0: float | None = None) -> Downwash:
    """DATCOM 4.4.1's ε, dε/dα and q_H/q at the horizontal tail at each α of ``alphas_deg`` (ascending), from the
    exposed wing's C_L (referred to ``s_ref`` [m²]) at those α, its zero lift α0 [deg] and stall α_CLmax [deg],
    and its zero-lift drag referred to ``s_ref`` (q_H/q = 1 without it); see the module."""
    ratio68b = chart("4.4.1-68B_avg_downwash")
    sr = s_ref / wing.area
    cos_l = math.cos(wing.sweep_c4)
    f66 = 1.4 - cos_l + 0.04 * math.tan(wing.sweep_c4)
    lam, s = wing.taper, wing.semispan
    roll_up = 0.78 + 0.10 * (wing.taper_theoretical - 0.4) + 0.003 * math.degrees(wing.sweep_c4)
    below = -1 if alpha_zero_deg < alphas_deg[0] else 1
    eps: list[float] = []
    ratios: list[float] = []
    heights: list[float] = []
    spans: list[float] = []
    for alpha in alphas_deg:
        na = min(21, max(2, int(abs(alpha) + 1.5)))
        # the last point α itself, not its rounding: at a point of the C_L table the slope's parabola is the one
        # from that point on (TBFUNX), and 0.9999… would take the one before
        grid = [alpha_zero_deg + k * (alpha - alpha_zero_deg) / (na - 1) for k in range(na - 1)] + [alpha]
        gradient = []
        ratio = a = b_v = 0.0
        for x in grid:
            cl, cla = table_value(x, alphas_deg, wing_cl, below, 1)
            if below < 0 and x < alphas_deg[0]:  # held at the first point, brought down to zero at α0
                cl *= (x - alpha_zero_deg) / (alphas_deg[0] - alpha_zero_deg)
            cl_panels = sr * cl * wing.k_wb
            rel = 0.0 if alpha_stall_deg is None else abs((x - alpha_zero_deg) / (alpha_stall_deg - alpha_zero_deg))
            a_ratio = 1.0 if rel < 0.4 / f66 else lam / 3.0 + (1.0 - lam / 3.0) * (1.4 - f66 * rel)
            a_eff = wing.aspect * a_ratio
            b_eff = 2.0 * s * 2.0 * a_ratio / (1.0 + lam + a_ratio * (1.0 - lam))
            infinite = 1.62 * cla * RAD * sr * wing.k_wb / (math.pi * a_eff)
            t = tail.l2 / s + math.sqrt(0.5 * (math.sqrt(1.0 + 4.0 / a_eff ** 2) - 1.0))
            gradient.append(infinite + (1.0 - infinite) / (a_eff * t * math.sqrt(1.0 + t * t)))
            tip_chord = (wing.tip_chord - wing.root_chord) / s * b_eff / 2.0 + wing.root_chord
            x_v = tail.l2 - (b_eff / 2.0 * wing.tan_le + tip_chord / 4.0) + wing.root_chord
            x_wake = tail.l2 + wing.root_chord - wing.x_le_mac if wing.leading_edge_separation else x_v
            a = tail.height - x_wake * (math.radians(x) - 0.41 * cl_panels / (math.pi * a_eff)) \
                - 0.5 * b_eff * math.tan(wing.dihedral)
            b_v = b_eff if cl_panels == 0.0 else \
                b_eff - (b_eff - roll_up * b_eff) * math.sqrt(abs(x_v / (s * 0.56 * wing.aspect / cl_panels)))
            ratio = max(0.0, ratio68b(abs(2.0 * a / b_v), 2.0 * tail.semispan / b_v, below=EXTRAPOLATE_68B,
                                      above=EXTRAPOLATE_68B))
        integral = sum(0.5 * (grid[k] - grid[k - 1]) * (gradient[k] + gradient[k - 1]) for k in range(1, na))
        eps.append(integral * ratio)
        ratios.append(ratio)
        heights.append(a)
        spans.append(b_v)
    slopes = tuple(table_value(x, alphas_deg, eps, 1, 1)[1] for x in alphas_deg)
    q = tuple(1.0 for _ in alphas_deg) if wing_cd0 is None else tuple(
        wake_dynamic_pressure(wing, tail, s_ref, a, cl, wing_cd0) for a, cl in zip(alphas_deg, wing_cl, strict=True))
    return Downwash(tuple(alphas_deg), tuple(eps), slopes, q, tuple(ratios), tuple(heights), tuple(spans))


def wake_dynamic_pressure(wing: WakeWing, tail: TailPlace, s_ref: float, alpha_deg: float, wing_cl: float,
                          wing_cd0: float) -> float:
    """q_H/q in the wing's wake at α [deg], the exposed wing's C_L and C_D0 referred to ``s_ref`` (DYPRLS; see the
    module)."""
    sr = s_ref / wing.area
    eps = 1.62 / (math.pi * wing.aspect) * wing_cl * sr
    gamma = math.atan2(tail.height, tail.l2)
    alpha = math.radians(alpha_deg)
    x = tail.l2 * math.cos(gamma - alpha + eps) / (math.cos(gamma) * wing.mac)
    half_width = 0.68 * math.sqrt(wing_cd0 * (x + 0.15) * sr)
    loss = 2.42 * math.sqrt(wing_cd0 * sr) / (x + 0.3)
    z = x * math.tan(eps + gamma - alpha)
    if abs(z / half_width) >= 1.0:
        return 1.0
    return 1.0 - loss * math.cos(0.5 * math.pi * z / half_width) ** 2
