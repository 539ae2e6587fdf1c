"""A body's lift and moment along α beyond slender-body theory's linear terms: DATCOM 4.2.1.2's viscous
cross-flow, as Digital DATCOM's axisymmetric-body routine BODYRT adds it to the body alone's (docs/estimation.md,
"Bodies and their tails").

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
from app.aerodynamics.lateral import potential_end
from app.aerodynamics.planform import Body


def crossflow_integrals(body: Body, x_m: float) -> tuple[float, float]:
    """(∫ r dx [m²], ∫ r (x − x_m) dx [m³]) from x₀ (``lateral.potential_end``) to the base over the stations as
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
