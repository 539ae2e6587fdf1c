"""A body's lift and moment: slender-body theory's linear terms with their viscous cut-off at x₀ (DATCOM 4.2.1.1,
4.2.2.1; ``body_slender``, which the wing-body's and the lateral build-ups take too) and, along α, DATCOM 4.2.1.2's
viscous cross-flow, as Digital DATCOM's axisymmetric-body routine BODYRT adds it to the body alone's
(docs/estimation.md, "Bodies and their tails").

Behind x₀, where slender-body theory's potential lift stops (4.2.1.1, figure 4.2.1.1-20), each strip of the body
meets the cross-flow V sin α and carries the drag of a circular cylinder in it, c_dc of figure 4.2.1.2-35B at the
cross-flow Mach number M sin α, times η of figure 4.2.1.2-35A, the ratio of a finite cylinder's cross-flow drag to an
infinite one's at the body's fineness:

    ΔC_N = 2 η c_dc sin²α ∫_x₀^l r dx / S,    ΔC_m = −2 η c_dc sin²α ∫_x₀^l r (x − x_m) dx / (S c̄),

with the sign of α (BODYRT, datcom.f lines 2526-2554: BD(J+194) and the CMJ term; ∫ r dx is its BD(88), line 2494, from x₀ to
the base). Digital DATCOM prints the potential term plus this one as the body alone's C_L (its C_N taken for the
lift), and its C_Lα and C_mα as the slopes of those tables along the α schedule (routine M06O06, lines 19085-19093).

Pure Python and numpy. Lengths [m], angles [rad].
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np

from app.aerodynamics.charts import QUADRATIC, chart
from app.aerodynamics.planform import Body


def crossflow_integrals(body: Body, x_m: float) -> tuple[float, float]:
    """(∫ r dx [m²], ∫ r (x − x_m) dx [m³]) from x₀ (``potential_end``) to the base over the stations as
    Digital DATCOM takes them (BODYRT, datcom.f lines 2468-2474 and 2492-2497): the first station at or behind x₀
    moved to x₀ with its own half-width, the half-width linear between stations, each interval's integral exact.
    On a tapering afterbody this is less than the integral of the body's own outline (on the generated body-01,
    0.42 of it), and it is what the program's viscous lift and moment take."""
    x0 = potential_end(body)
    k = next(j for j, x in enumerate(body.x) if x >= x0 - 1e-12)
    xs = [x0, *body.x[k + 1:]]
    rs = list(body.r[k:])
    area = moment = 0.0
    for (a, ra), (b, rb) in itertools.pairwise(zip(xs, rs, strict=True)):
        h = b - a
        area += 0.5 * h * (ra + rb)
        moment += h / 6.0 * (ra * (2.0 * a + b) + rb * (a + 2.0 * b))
    return area, moment - x_m * area


def crossflow_eta(fineness: float) -> float:
    """η of figure 4.2.1.2-35A at the body's fineness l/d (the parabola through the end points beyond them, as
    BODYRT reads it: TBFUNX flags 2, 2)."""
    return chart("4.2.1.2-35A_eta")(fineness, below=(QUADRATIC,), above=(QUADRATIC,))


def crossflow_drag(mach: float, alpha: float) -> float:
    """c_dc of figure 4.2.1.2-35B at the cross-flow Mach number M |sin α| (held at the chart's ends)."""
    return chart("4.2.1.2-35B_cdc")(mach * abs(math.sin(alpha)))


def crossflow(body: Body, mach: float, alphas: Sequence[float] | np.ndarray, s_ref: float, c_ref: float,
              x_m: float) -> tuple[np.ndarray, np.ndarray]:
    """The viscous cross-flow's (ΔC_N, ΔC_m about ``x_m``) at each α [rad] of ``alphas`` (the module's equations),
    referred to S and c̄."""
    area, moment = crossflow_integrals(body, x_m)
    eta = crossflow_eta(body.fineness)
    a = np.asarray(alphas, dtype=float)
    k = np.array([2.0 * eta * crossflow_drag(mach, x) for x in a]) * np.sin(a) ** 2 * np.sign(a)
    return k * area / s_ref, -k * moment / (s_ref * c_ref)


def body_slender(body: Body, k2k1: float, s_ref: float, c_ref: float, x_cg: float,
                 program_moment: bool = False) -> tuple[float, float]:
    """(C_Nα, C_mα) [1/rad] of the body alone by slender-body theory, DATCOM 4.2.1.1 and 4.2.2.1: the lift grows
    with dS/dx up to x₀, where the flow stops being potential, x₀/l = 0.378 + 0.527 x₁/l with x₁ the station where
    dS/dx reaches its most negative value (figure 4.2.1.1-20; x₀ = l when the cross-section never decreases):
    C_Nα = 2 (k₂ − k₁) S₀/S and C_mα = 2 (k₂ − k₁) [V₀ − S₀ (x₀ − x_m)]/(S c̄), V₀ the volume ahead of x₀ and x_m
    the moment centre (positive: nose up, the body alone is unstable). dS/dx at each station is the slope of the
    parabola through it and its neighbours (through the first three at the nose, the last interval's at the base),
    S₀ and V₀ with the area linear between stations (π r² at each where the deck gives radii), as Digital DATCOM
    takes them (BODYRT lines 2416-2440 print −dS/dx as BD(175...); S₀ its table look-up of S at x₀, lines 2440-2441).
    With ``program_moment`` (the body routine's own C_mα: a wingless configuration's, and the body alone's moment in
    the wing-body's, WBCM's BODY(J+40), within 1 % of the generated wing-bodies' BODY(121)) V₀ − S₀ x₀ is the
    program's numerical −∫ x dS/dx (``_first_moment``); without (the wing-body's other body terms), that of the
    stations' outline (3.4 % low on wing-body-06)."""
    x0 = potential_end(body)
    areas = [body.area_at(x) for x in body.x]  # the program's S, linear between stations (π r² of the radii given)
    s0 = float(np.interp(x0, body.x, areas))
    if program_moment:
        first = _first_moment(body.x, areas, x0, s0)
    else:
        ahead = [k for k, x in enumerate(body.x) if x < x0]
        first = x0 * s0 - float(np.trapezoid([areas[k] for k in ahead] + [s0], [body.x[k] for k in ahead] + [x0]))
    return 2.0 * k2k1 * s0 / s_ref, 2.0 * k2k1 * (x_cg * s0 - first) / (s_ref * c_ref)


def _first_moment(xs: tuple[float, ...], areas: list[float], x0: float, s0: float) -> float:
    """∫ x dS/dx dx [m³] from the nose to x₀ as Digital DATCOM evaluates it for 4.2.2.1 (BODYRT lines 2468-2488):
    the stations to the first at or behind x₀, that one moved to x₀ with S₀, up to the last whose area changes; S
    linear between them at 20 equal steps, dS/dx at each the slope of the parabola through it and its neighbours
    (the first or last three at the ends), trapezoids. For the stations' own outline the integral is x₀ S₀ − V₀;
    the program's differs from it by up to 6 % on the generated bodies (the parabolas round the outline's kinks),
    and its C_mα with it."""
    k = next(j for j, x in enumerate(xs) if x >= x0 - 1e-12)
    px, ps = [*xs[:k], x0], [*areas[:k], s0]
    last = max((j for j in range(1, len(px)) if ps[j] != ps[j - 1]), default=0)
    if last == 0:
        return 0.0
    grid = np.linspace(px[0], px[last], 20)
    return float(np.trapezoid(grid * station_slopes(grid, np.interp(grid, px[:last + 1], ps[:last + 1]),
                                                     ends=True), grid))


def potential_end(body: Body) -> float:
    """x₀ [m], where the body's flow stops being potential (figure 4.2.1.1-20, ``body_slender``)."""
    xs = np.array(body.x)
    areas = np.array([body.area_at(x) for x in body.x])
    length = body.length
    if not np.any(np.diff(areas) < 0.0):
        return body.x[-1]
    x1 = (float(xs[int(np.argmin(station_slopes(xs, areas)))]) if len(xs) >= 3 else float(xs[-1])) - body.x[0]
    return body.x[0] + min(length, (0.378 + 0.527 * x1 / length) * length)


def station_slopes(xs: np.ndarray, ys: np.ndarray, ends: bool = False) -> np.ndarray:
    """dy/dx at each station: the parabola's through the station and its neighbours, at the first station the
    parabola's through the first three, at the last the last interval's (as the program's BD(175...) print), or
    with ``ends`` the parabola's through the last three (its table look-up's slope at a table's end)."""
    out = np.empty(len(xs))
    out[-1] = (ys[-1] - ys[-2]) / (xs[-1] - xs[-2])
    for k in range(len(xs) - (0 if ends else 1)):
        j = min(max(k - 1, 0), len(xs) - 3)
        a, b, c = xs[j:j + 3]
        ya, yb, yc = ys[j:j + 3]
        x = xs[k]
        out[k] = (ya * (2 * x - b - c) / ((a - b) * (a - c)) + yb * (2 * x - a - c) / ((b - a) * (b - c))
                  + yc * (2 * x - a - b) / ((c - a) * (c - b)))
    return out
