"""A cambered body alone (one whose deck gives its upper and lower outlines, $BODY ZU and ZL, with METHOD 1, the
default): DATCOM 4.2.1.2's method for bodies of arbitrary planform and camber, as Digital DATCOM's asymmetric-body
routine BODOPT evaluates it (datcom.f lines 1930-2154; docs/estimation.md, "Bodies and their tails").

The camber z′(x) is the locus of the outlines' midpoints less the straight line through its end points; like a
thin section's, it sets the body's zero-lift angle and zero-lift moment (ξ = x/l from the nose):

    α₀ = −(1/π) ∫ (z′/l) / ((1 − ξ) √(ξ − ξ²)) dξ,    C_m0 = 2 (S_p/S)(l/c̄) ∫ (z′/l) (1 − 2ξ)/√(ξ − ξ²) dξ,

the integrands taken nil at the ends and the first integral's last interval left out, on 20 equal steps (BODOPT's
trapezoids, lines 1930-2002). The normal force is the planform's potential term and its vortex term,

    C_N = [K_p sin(α − α₀) cos(α − α₀) + K_v sin²(α − α_v)] S_p/S   (the second only above α_v),

S_p = 2 ∫ r dx the planform, K_p and K_v of figures 4.2.1.2-36A/B at its aspect ratio 4 r_max²/S_p, α_v of figure
4.2.1.2-37 at the base's width-to-depth ratio and the body's fineness on the base's equivalent diameter (lines
2008-2072). The potential force acts at 2n/(2n + 1) of x₉₆, the station where the planform reaches 0.96 r_max,
n = 2 y₉₆ x₉₆/A₉₆ − 1 the exponent of the planform ahead of it (A₉₆ its area), the vortex force at the planform's
centroid (lines 2076-2100). The program's C_D is C_N sin(α − α₀) + C_D0 and its lift C_L = (C_N − C_D sin α)/cos α
(lines 2102-2150).

Pure Python and numpy. Lengths [m], angles [rad].
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.aerodynamics.charts import CLAMP, QUADRATIC, chart
from app.aerodynamics.planform import Body
from app.aerodynamics.reader import NamelistReader

STEPS = 20  # the program's equally spaced points along the body


@dataclass(frozen=True)
class CamberedBody:
    """A cambered body's terms of 4.2.1.2 (the module): its zero-lift angle α₀ and vortex-onset angle α_v [rad], its
    zero-lift moment on S and c̄, K_p and K_v, its planform area S_p [m²], and the arms over l of its potential and
    vortex forces about the moment centre (x_m/l − x_cp/l), l its length [m]."""

    alpha_zero: float
    alpha_vortex: float
    cm0: float
    k_p: float
    k_v: float
    planform: float
    potential_arm: float
    vortex_arm: float
    length: float


def _resampled(xs: Sequence[float], ys: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """``ys`` linear between ``xs``, at STEPS equal steps from the first to the last."""
    grid = np.linspace(xs[0], xs[-1], STEPS)
    return grid, np.interp(grid, xs, ys)


def _camber_integrals(body: Body, upper: Sequence[float], lower: Sequence[float]) -> tuple[float, float]:
    """(α₀ [rad], ∫ (z′/l)(1 − 2ξ)/√(ξ − ξ²) dξ) of the camber line (the module's equations)."""
    length = body.length
    mid = [0.5 * (u + lo) for u, lo in zip(upper, lower, strict=True)]
    slope = (mid[-1] - mid[0]) / length
    camber = [(m - (mid[0] + slope * (x - body.x[0]))) / length for m, x in zip(mid, body.x, strict=True)]
    xi, z = _resampled([(x - body.x[0]) / length for x in body.x], camber)
    inner = slice(1, STEPS - 1)
    root = np.sqrt(xi[inner] - xi[inner] ** 2)
    zero = np.zeros(STEPS)
    moment = zero.copy()
    zero[inner] = z[inner] / ((1.0 - xi[inner]) * root)
    moment[inner] = z[inner] * (1.0 - 2.0 * xi[inner]) / root
    return -float(np.trapezoid(zero[:-1], xi[:-1])) / math.pi, float(np.trapezoid(moment, xi))


def _potential_centre(body: Body) -> float:
    """x_cp/l of the potential normal force: 2n/(2n + 1) of x₉₆ over l (the module)."""
    r = list(body.r)
    peak = r.index(max(r))
    if peak == 0:
        return 0.0
    y96 = 0.96 * r[peak]
    x96 = body.x[peak - 1] + (body.x[peak] - body.x[peak - 1]) * (y96 - r[peak - 1]) / (r[peak] - r[peak - 1])
    xs = [x for x in body.x if x < x96] + [x96]
    grid, ys = _resampled(xs, [body.radius_at(x) for x in xs[:-1]] + [y96])
    area = 2.0 * float(np.trapezoid(ys, grid))
    exponent = 2.0 * y96 * (x96 - body.x[0]) / area - 1.0
    return 2.0 * exponent / (2.0 * exponent + 1.0) * (x96 - body.x[0]) / body.length


def _planform(body: Body) -> tuple[float, float, float, float]:
    """(S_p [m²], its centroid's x [m], K_p, K_v) of the body's planform (the module); nil for a body of no width."""
    grid, r = _resampled(body.x, body.r)
    halves = 0.5 * np.diff(grid) * (r[1:] + r[:-1])
    planform = 2.0 * float(np.sum(halves))
    if planform <= 0.0:
        return 0.0, body.x[0], 0.0, 0.0
    centroid = float(np.sum(halves * 0.5 * (grid[1:] + grid[:-1]))) * 2.0 / planform
    aspect = 4.0 * max(body.r) ** 2 / planform
    k_p = chart("4.2.1.2-36A_Kp")(aspect, below=(CLAMP,), above=(QUADRATIC,))
    k_v = chart("4.2.1.2-36B_Kv")(aspect, below=(CLAMP,), above=(QUADRATIC,))
    return planform, centroid, k_p, k_v


def cambered_body(body: Body, upper: Sequence[float], lower: Sequence[float], x_m: float, s_ref: float,
                  c_ref: float) -> CamberedBody:
    """The terms of 4.2.1.2 of ``body`` with its outlines ``upper``, ``lower`` (ZU, ZL [m] at its stations) about the
    moment centre ``x_m`` [m], its moment on ``s_ref`` [m²] and ``c_ref`` [m] (the module)."""
    length = body.length
    alpha_zero, moment = _camber_integrals(body, upper, lower)
    planform, centroid, k_p, k_v = _planform(body)
    base = body.area_at(body.x[-1])
    ratio, fineness = 3.0, 10.0  # the program's for a pointed body
    if base > 0.0:
        fineness = body.x[-1] / math.sqrt(4.0 * base / math.pi)
        ratio = 2.0 * body.r[-1] / (upper[-1] - lower[-1])
    alpha_v = chart("4.2.1.2-37_alpha_v")(ratio, fineness, below=(QUADRATIC, QUADRATIC), above=(QUADRATIC, QUADRATIC))
    x_rel = (x_m - body.x[0]) / length
    return CamberedBody(alpha_zero, math.radians(alpha_v), 2.0 * moment * planform / s_ref * length / c_ref, k_p, k_v,
                        planform, x_rel - _potential_centre(body), x_rel - (centroid - body.x[0]) / length, length)


def planform_slopes(body: Body, x_m: float, s_ref: float, c_ref: float) -> tuple[float, float]:
    """(C_Nα, C_mα) [1/rad] on ``s_ref`` and ``c_ref`` of the planform's potential term about the moment centre
    ``x_m`` [m], K_p S_p/S and K_p (S_p/S)(l/c̄)(x_m/l − x_cp/l): BODOPT's BODY(101) and BODY(121) (lines 2153-2154),
    the body's slopes Digital DATCOM's other methods take (its 7.2.1.x terms, DYNBOD) wherever the deck gives ZU and
    ZL with METHOD 1, camber or none (the outlines set only the zero lift and its moment)."""
    planform, _, k_p, _ = _planform(body)
    scale = k_p * planform / s_ref
    return scale, scale * body.length / c_ref * ((x_m - body.x[0]) / body.length - _potential_centre(body))


def deck_camber(rd: NamelistReader, body: Body, x_m: float, s_ref: float, c_ref: float) -> CamberedBody | None:
    """The deck's body's terms of 4.2.1.2 (``cambered_body``) where it gives ZU and ZL and METHOD 1 (its default:
    Digital DATCOM's BODOPT); else None (the body of revolution). Where ZU or ZL stops short of the body's stations
    the rest are nil, as the program has them: INITZE sets the $BODY arrays to UNUSED (1e-30) before each case
    (datcom.f lines 13923-13924) and BODOPT reads them so (the public canard deck's body of ZU/ZL at 10 of its 19
    stations: DATCOM's wing-body C_m and C_mα reproduced so to 0.0001 and 0.1 %), noted."""
    upper, lower = rd.array("BODY", "ZU", length=True), rd.array("BODY", "ZL", length=True)
    method = rd.array("BODY", "METHOD")
    n = len(body.x)
    if upper is None or lower is None or (method and method[0] > 1.5):
        return None
    if len(upper) < n or len(lower) < n:
        rd.notes.append(f"$BODY ZU/ZL at fewer than its {n} stations: the heights not given taken as nil, as Digital "
                        "DATCOM's asymmetric-body routine reads them")
        upper, lower = (tuple(h) + (0.0,) * (n - len(h)) for h in (upper, lower))
    return cambered_body(body, upper[:n], lower[:n], x_m, s_ref, c_ref)


def _normal_force(cb: CamberedBody, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The potential and vortex terms of C_N at each α [rad] (the module's equations), per S_p/S."""
    shifted = a - cb.alpha_zero
    return (cb.k_p * np.sin(shifted) * np.cos(shifted),
            np.where(a > cb.alpha_vortex, cb.k_v * np.sin(a - cb.alpha_vortex) ** 2, 0.0))


def lift_drag(cb: CamberedBody, alphas: Sequence[float] | np.ndarray, s_ref: float) -> np.ndarray:
    """The body's drag due to lift C_N sin(α − α₀) at each α [rad] on ``s_ref``: the program's body C_D less its C_D0
    (BODOPT's BD(J+214), datcom.f line 2151), which its wing-body's C_D adds (WBDRAG, line 47871)."""
    a = np.asarray(alphas, dtype=float)
    potential, vortex = _normal_force(cb, a)
    out: np.ndarray = (potential + vortex) * cb.planform / s_ref * np.sin(a - cb.alpha_zero)
    return out


def cambered_lift(cb: CamberedBody, alphas: Sequence[float] | np.ndarray, cd0: float, s_ref: float,
                  c_ref: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(C_L, C_m, C_D) at each α [rad] (the module's equations), C_D0 ``cd0`` on ``s_ref`` in the program's drag and
    lift."""
    a = np.asarray(alphas, dtype=float)
    potential, vortex = _normal_force(cb, a)
    scale = cb.planform / s_ref
    normal = (potential + vortex) * scale
    drag = lift_drag(cb, a, s_ref) + cd0
    lift = (normal - drag * np.sin(a)) / np.cos(a)
    moment = cb.cm0 + scale * cb.length / c_ref * (potential * cb.potential_arm + vortex * cb.vortex_arm)
    return lift, moment, drag


def linear_slopes(cb: CamberedBody, s_ref: float, c_ref: float) -> tuple[float, float]:
    """(C_Nα, C_mα) [1/rad] of the potential term alone, K_p S_p/S and K_p (S_p/S)(l/c̄) times its arm, as the
    program prints them at the schedule's first α (BODOPT lines 2153-2154)."""
    scale = cb.k_p * cb.planform / s_ref
    return scale, scale * cb.length / c_ref * cb.potential_arm
