"""A straight-tapered surface's own lift along α below its maximum at any aspect ratio, subsonic, as Digital
DATCOM's routine LIFTCF computes it for a surface alone (docs/estimation.md, "The methods"): 4.1.3.3's nonlinear
lift of ``wing_lift`` (LIFTCF takes a wing of low aspect ratio alike below α_CLmax, datcom.f lines 17323-17345),
to 4.1.3.4's maximum of a wing of low aspect ratio (routine WTLIFT, lines 49609-49624, and CLMXBS, lines
4237-4310), which ``wing_lift.wing_stall`` does not give. Used for the horizontal tail's lift slope at the case's
first α, which DATCOM's pitch-rate terms take (``pitch.tail_rate_slope``). Chart values from
app/aerodynamics/charts (``charts.chart``), each file naming its datcom.f routine and lines.

Pure Python and numpy; angles [rad].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from app.aerodynamics.charts import CLAMP, QUADRATIC, chart
from app.aerodynamics.wing_lift import WingStall, wing_lift


def low_aspect_stall(aspect: float, taper: float, tan_le: float, mach: float, delta_y: float,
                     thickness_station: float, lift_slope: float, alpha_zero: float, alpha_max: float) -> WingStall:
    """4.1.3.4 for a straight-tapered wing of low aspect ratio, A < ARCL/((C1 + 1) cos Λ_LE): C_Lmax = C_Lmax,base +
    ΔC_Lmax, the base of figure 4.1.3.4-23A (the section's maximum thickness at x_t/c ≤ 0.35,
    ``thickness_station``; -23B aft of it) at Δy and (C1 + 1) A cos Λ_LE/β, the increment of figure 4.1.3.4-24A at
    Mach and (C2 + 1) A tan Λ_LE, on the wing's own area; at ``alpha_max`` [rad], the angle of figures 4.1.3.4-25A/B
    (``wing_moment.low_aspect_alpha_max``), ``alpha_zero`` [rad] its zero lift; C_N_AA at the maximum and J as
    ``wing_lift.wing_stall`` has them. Its ``high_aspect`` is False: ``nonlinear_lift`` takes it."""
    cos_le = 1.0 / math.sqrt(1.0 + tan_le * tan_le)
    c1, c2 = chart("4.1.3.4-24A_C1")(taper), chart("4.1.3.4-24B_C2")(taper)
    beta = math.sqrt(1.0 - mach * mach)
    base = "4.1.3.4-23A_CLmax_base_low" if thickness_station <= 0.35 else "4.1.3.4-23B_CLmax_base_low"
    cl_max = chart(base)(delta_y, (c1 + 1.0) * aspect * cos_le / beta) \
        + chart("4.1.3.4-24A_dCLmax_mach_low")(mach, (c2 + 1.0) * aspect * tan_le, below=(CLAMP, QUADRATIC),
                                                above=(CLAMP, QUADRATIC))
    span = alpha_max - alpha_zero
    s, c = math.sin(span), math.cos(span)
    cn_aa_max = (cl_max / (s * c) - lift_slope * c) / abs(s)
    j = 0.3 * (c1 + 1.0) * aspect * cos_le * ((c1 + 1.0) * (c2 + 1.0) - ((c2 + 1.0) * tan_le * aspect / 7.0) ** 3) / beta
    return WingStall(cl_max, span, cn_aa_max, j, False)


def nonlinear_lift(stall: WingStall, lift_slope: float, alpha_zero: float,
                   alphas: Sequence[float] | np.ndarray) -> np.ndarray:
    """C_L at each α [rad] on the surface's own area by 4.1.3.3's formula (``wing_lift``'s) below the maximum of
    ``stall``, of high aspect ratio or low."""
    return wing_lift(replace(stall, high_aspect=True), lift_slope, alpha_zero, alphas)
