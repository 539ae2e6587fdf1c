"""A body's lift and moment along α, subsonic (docs/estimation.md, "Bodies and their tails"): where its potential
flow ends (x₀ of DATCOM 4.2.1.1) and the viscous cross-flow lift that grows with sin² α behind it (4.2.1.2), as
Digital DATCOM's body routine BODYRT takes them for a body of revolution (datcom.f lines 2529-2552):

    ΔC_L = 2 η c_dc sin² α ∫ r dx / S · sign α,
    ΔC_m = −2 η c_dc sin² α (∫ r x dx − x_m ∫ r dx)/(S c̄) · sign α,

the integrals from x₀ to the base, η of figure 4.2.1.2-35A at the body's fineness ratio, c_dc of figure 4.2.1.2-35B
at the cross-flow Mach number M |sin α|, x_m the moment centre. DATCOM adds ΔC_L to the potential lift as it is
(its body "C_L" is that sum, the normal force C_L cos α + C_D sin α), and the wing-body's lift takes the body's
along α whole (routine WBLIFT, line 48010).

Pure Python and numpy: lengths [m], angles [rad].
"""

from __future__ import annotations

import numpy as np

from app.aerodynamics.charts import QUADRATIC, chart
from app.aerodynamics.planform import Body


def station_slopes(xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """dy/dx at each station: the parabola's through the station and its neighbours, at the first station the
    parabola's through the first three, at the last the last interval's (as the program's BD(175...) print)."""
    out = np.empty(len(xs))
    out[-1] = (ys[-1] - ys[-2]) / (xs[-1] - xs[-2])
    for k in range(len(xs) - 1):
        j = min(max(k - 1, 0), len(xs) - 3)
        a, b, c = xs[j:j + 3]
        ya, yb, yc = ys[j:j + 3]
        x = xs[k]
        out[k] = (ya * (2 * x - b - c) / ((a - b) * (a - c)) + yb * (2 * x - a - c) / ((b - a) * (b - c))
                  + yc * (2 * x - a - b) / ((c - a) * (c - b)))
    return out


def potential_end(body: Body) -> float:
    """x₀ [m], where the body's potential flow ends (DATCOM 4.2.1.1, figure 4.2.1.1-20's line): x₀/l = 0.378 +
    0.527 x₁/l, x₁ the station where dS/dx is most negative (``station_slopes``); the base where the cross-section
    never decreases."""
    xs = np.array(body.x)
    areas = np.array([body.area_at(x) for x in body.x])
    length = body.length
    if not np.any(np.diff(areas) < 0.0):
        return body.x[-1]
    x1 = float(xs[int(np.argmin(station_slopes(xs, areas)))]) if len(xs) >= 3 else float(xs[-1])
    return body.x[0] + min(length, (0.378 + 0.527 * (x1 - body.x[0]) / length) * length)


def _aft_integrals(body: Body, x0: float) -> tuple[float, float]:
    """(∫ r dx, ∫ r x dx) [m², m³] from x₀ to the base as BODYRT takes them: the stations from the first at or aft of
    x₀, that one moved to x₀ with its own radius, at 20 equally spaced points by trapezoids (lines 2458-2481)."""
    xs, rs = np.array(body.x), np.array([body.radius_at(x) for x in body.x])
    first = int(np.searchsorted(xs, x0 - 1e-12))
    if first >= len(xs):
        return 0.0, 0.0
    px = np.concatenate(([x0], xs[first + 1:]))
    pr = rs[first:]
    if len(px) < 2:
        return 0.0, 0.0
    grid = np.linspace(px[0], px[-1], 20)
    r = np.interp(grid, px, pr)
    return float(np.trapezoid(r, grid)), float(np.trapezoid(r * grid, grid))


def crossflow(body: Body, mach: float, s_ref: float, c_ref: float, x_cg: float,
              alphas: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ΔC_L, ΔC_m) of 4.2.1.2's viscous cross-flow at each α [rad] (see the module), on S_ref and c̄ about the
    moment centre ``x_cg`` [m]."""
    a = np.asarray(alphas, dtype=float)
    rin, rx = _aft_integrals(body, potential_end(body))
    eta = chart("4.2.1.2-35A_eta")(body.fineness, below=(QUADRATIC,), above=(QUADRATIC,))
    cdc = np.array([chart("4.2.1.2-35B_cdc")(mach * abs(float(np.sin(x)))) for x in a])
    grow = 2.0 * np.sin(a) ** 2 * eta * cdc * np.sign(a)
    lift: np.ndarray = grow * rin / s_ref
    moment: np.ndarray = -grow * (rx - x_cg * rin) / (s_ref * c_ref)
    return lift, moment
