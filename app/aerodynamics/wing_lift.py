"""A straight-tapered wing's lift along α to its maximum, subsonic, as Digital DATCOM computes it (docs/estimation.md,
"The methods"): the section's maximum lift (4.1.1.4), the wing's maximum lift and its angle (4.1.3.4, high
aspect ratio), the nonlinear lift below it (4.1.3.3), and the local lift-curve slope DATCOM prints along its α
schedule. Chart values from app/aerodynamics/charts (``charts.chart``), each file naming its datcom.f
routine and lines.

The lift below the maximum (4.1.3.3, DATCOM routine LIFTCF, datcom.f lines 17285-17345) is a normal force

    C_N = (C_Nα cos α' + C_N_AA |sin α'|) sin α',   α' = α − α0,   C_L = C_N cos α,

with C_Nα the linear lift-curve slope, C_N_AA = C_N_AA,max + ΔC_N_AA(J, tan α'/tan α'_max) (chart 4.1.3.3-55A),
C_N_AA,max the value that puts C_N cos α' = C_Lmax at α'_max = α_CLmax − α0, and J = 0.3 (C1 + 1) A cos Λ_LE
[(C1 + 1)(C2 + 1) − ((C2 + 1) A tan Λ_LE / 7)³] / β (C1, C2 of charts 4.1.3.4-24A/B against the taper ratio).
The maximum lift (4.1.3.4, routine WTLIFT, lines 49565-49607): C_Lmax = (C_Lmax/c_lmax) c_lmax + ΔC_Lmax
(charts 4.1.3.4-21A and -22) and α_CLmax = C_Lmax/C_Lα + α0 + Δα_CLmax (4.1.3.4-21B), for a wing of high aspect
ratio, A ≥ ARCL/((C1 + 1) cos Λ_LE) (routine ARCLSS, lines 411-431; ARCL of $WGPLNF, 3.5 by default).

Approximations (each in an estimate's notes when used): the charts are read linearly and held at their ends (the
program's lookups extrapolate some of them); above α_CLmax the formula above is carried on (DATCOM's post-stall
branch, with its chart 4.1.3.4-23/24 of the lift beyond the maximum, is not written); a wing of low aspect ratio
keeps its linear lift.

Pure Python and numpy; angles [rad] unless named _deg.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.aerodynamics.charts import CLAMP, QUADRATIC, chart
from app.aerodynamics.section_shapes import STATIONS, SectionShape, section_shape
from app.aerodynamics.sections import thickness_station

ARCL_DEFAULT = 3.5  # $WGPLNF ARCL, the aspect-ratio classification constant (datcom.f line 3826)
DOUBLE_DELTA_NOTE = ("CL along α: the double-delta wing's (TYPE=2) by DATCOM 4.1.3.3's method for double deltas "
                     "(figure 4.1.3.3-56's solid curves at the inboard panel's β tan Λ_LE, on 4.1.3.2's slope; the "
                     "section's zero lift not used, the incidence ALIW is, on a body with k_W(B) + k_B(W)), times "
                     "K_W(B) + K_B(W) with the body's linear lift; CL_alpha and Cm_alpha the local slope of that "
                     "curve over the α schedule as DATCOM prints them")
CRANKED_NOTE = ("CL along α: the cranked wing's (TYPE=3) by DATCOM 4.1.3.3's method for cranked wings (4.1.3.2's "
                "straight line up to the break of figure 4.1.3.3-57 at the inboard panel's cot Λ_LE, above it figure "
                "4.1.3.3-56's solid curves at its β tan Λ_LE; the section's zero lift not used, the incidence ALIW "
                "is, on a body with k_W(B) + k_B(W)), times K_W(B) + K_B(W) with the body's linear lift; CL_alpha "
                "and Cm_alpha the local slope of that curve over the α schedule as DATCOM prints them")
CRANKED_LINEAR_NOTE = ("CL linear in α from the wing's zero lift: DATCOM 4.1.3.3's lift of a cranked wing (TYPE=3) "
                       "is not applied")
NO_REYNOLDS = 9.0e6  # 4.1.1.4's Reynolds number where the deck gives none (MAXCL, datcom.f line 22538)


def leading_edge_sharpness(shape: SectionShape) -> float:
    """Δy [% chord]: the section's half thickness at 6 % of the chord less that at 0.15 %, read linearly between
    the stations it is defined at (the "DELTA-Y" Digital DATCOM prints with a section)."""
    return float(100.0 * (np.interp(0.06, STATIONS, shape.half_thickness)
                          - np.interp(0.0015, STATIONS, shape.half_thickness)))


def _camber_and_station(shape: SectionShape) -> tuple[float, float]:
    """(maximum camber [c], its station) on ``STATIONS``."""
    i = int(np.argmax(shape.camber))
    return float(shape.camber[i]), float(STATIONS[i])


def section_max_lift(delta_y: float, x_thickness: float, camber: float, x_camber: float,
                     reynolds: float | None) -> float:
    """c_lmax of a section, DATCOM 4.1.1.4 as routine MAXCL computes it (datcom.f lines 22505-22546): the base
    (Δy, x_t/c), with camber its increment (Δy, maximum camber, its station) and, with x_t/c not 0.3, the
    thickness station's (Δy, x_t/c), and the Reynolds number's (Δy, Re on the chord; 9·10⁶ without one)."""
    out = chart("4.1.1.4-clmax_base")(delta_y, x_thickness)
    if camber > 0.0:
        out += chart("4.1.1.4-dclmax_camber")(delta_y, camber, x_camber)
        if abs(x_thickness - 0.3) > 1e-5:
            out += chart("4.1.1.4-dclmax_thickness_station")(delta_y, x_thickness)
    return out + chart("4.1.1.4-dclmax_reynolds")(delta_y, NO_REYNOLDS if reynolds is None else reynolds)


def naca_max_lift(designation: str, reynolds: float | None) -> tuple[float, float] | None:
    """(Δy [% chord], c_lmax) of a NACA section ``sections.section_shape`` reads, or None."""
    shape = section_shape(designation)
    if shape is None:
        return None
    dy = leading_edge_sharpness(shape)
    camber, x_camber = _camber_and_station(shape)
    return dy, section_max_lift(dy, thickness_station(designation) or 0.3, camber, x_camber, reynolds)


@dataclass(frozen=True)
class WingStall:
    """A wing's maximum lift and what its lift curve below it needs, on the wing's own area: C_Lmax, α_CLmax − α0
    [rad], C_N_AA at the maximum [1/rad²], J, whether the wing is of high aspect ratio (its C_Lmax and α_CLmax by
    4.1.3.4's high-aspect-ratio method, else by its low-aspect-ratio one) and whether 4.1.3.3's curve is used (else
    the lift stays linear)."""

    cl_max: float
    alpha_span: float
    cn_aa_max: float
    j: float
    high_aspect: bool
    along: bool = True


def low_aspect_alpha_max(aspect: float, taper: float, tan_le: float, mach: float) -> float:
    """α_CLmax [rad] of a wing of low aspect ratio for 4.1.3.4, in its own axes (routine WTLIFT, datcom.f lines
    49610-49624): figure 4.1.3.4-25A at (C₁ + 1) A cos Λ_LE/β plus figure 4.1.3.4-25B's increment, at Mach and
    (C₂ + 1) A tan Λ_LE where that exceeds 4.5, else at A cos Λ_LE (1 + 4λ²) and it; C₁, C₂ of figure 4.1.3.4-24
    at the taper ratio λ."""
    cos_le = 1.0 / math.sqrt(1.0 + tan_le * tan_le)
    c1, c2 = chart("4.1.3.4-24A_C1")(taper), chart("4.1.3.4-24B_C2")(taper)
    base = chart("4.1.3.4-25A_alpha_CLmax_base")(aspect * (c1 + 1.0) * cos_le / math.sqrt(1.0 - mach * mach))
    j = (c2 + 1.0) * aspect * tan_le
    if j > 4.5:
        more = chart("4.1.3.4-25B_dalpha_CLmax_high")(mach, j, below=(CLAMP, CLAMP), above=(QUADRATIC, CLAMP))
    else:
        more = chart("4.1.3.4-25B_dalpha_CLmax_low")(aspect * cos_le * (1.0 + 4.0 * taper * taper), j,
                                                     below=(CLAMP, CLAMP), above=(QUADRATIC, CLAMP))
    return math.radians(base + more)


def low_aspect_max_lift(aspect: float, taper: float, tan_le: float, mach: float, delta_y: float,
                        x_thickness: float) -> float:
    """C_Lmax of a wing of low aspect ratio, 4.1.3.4 as routine CLMXBS computes it (datcom.f lines 4288-4306), on
    its own area: figure 4.1.3.4-23A (a section thickest at x/c ≤ 0.35, else 23B) at Δy [% chord] and (C₁ + 1) A
    cos Λ_LE/β, plus figure 4.1.3.4-24A's ΔC_Lmax at Mach and (C₂ + 1) A tan Λ_LE."""
    cos_le = 1.0 / math.sqrt(1.0 + tan_le * tan_le)
    c1, c2 = chart("4.1.3.4-24A_C1")(taper), chart("4.1.3.4-24B_C2")(taper)
    base = chart("4.1.3.4-23A_CLmax_low_base" if x_thickness <= 0.35 else "4.1.3.4-23B_CLmax_low_base")(
        delta_y, aspect * (c1 + 1.0) * cos_le / math.sqrt(1.0 - mach * mach))
    more = chart("4.1.3.4-24A_dCLmax_low")(mach, (c2 + 1.0) * aspect * tan_le, below=(CLAMP, QUADRATIC),
                                           above=(CLAMP, QUADRATIC))
    return base + more


def wing_stall(aspect: float, taper: float, tan_le: float, mach: float, delta_y: float, clmax: float,
               lift_slope: float, alpha_zero: float, arcl: float = ARCL_DEFAULT,
               low: tuple[float, float] | None = None) -> WingStall:
    """4.1.3.4 for a straight-tapered wing (see the module): ``lift_slope`` [1/rad] its linear C_Lα and
    ``alpha_zero`` [rad] its zero-lift angle, ``clmax`` its section's maximum lift and ``delta_y`` [% chord] its
    leading-edge sharpness. A wing of low aspect ratio takes 4.1.3.4's low-aspect-ratio C_Lmax and α_CLmax
    (``low_aspect_max_lift``, ``low_aspect_alpha_max``) where ``low`` gives its section's station of maximum
    thickness [x/c] and its incidence [rad] (α_CLmax is in the wing's own axes: LIFTCF's α'_max = α_CLmax − α0,
    datcom.f line 17294), its lift then along 4.1.3.3 as a high-aspect-ratio wing's; else it stays linear."""
    sweep_deg = math.degrees(math.atan(tan_le))
    cos_le = 1.0 / math.sqrt(1.0 + tan_le * tan_le)
    c1, c2 = chart("4.1.3.4-24A_C1")(taper), chart("4.1.3.4-24B_C2")(taper)
    beta = math.sqrt(1.0 - mach * mach)
    high = aspect >= arcl / ((c1 + 1.0) * cos_le)
    if high or low is None:
        cl_max = chart("4.1.3.4-21A_CLmax_over_clmax")(delta_y, sweep_deg) * clmax \
            + chart("4.1.3.4-22_dCLmax_mach")(mach, delta_y, sweep_deg)
        span = cl_max / lift_slope + math.radians(chart("4.1.3.4-21B_dalpha_CLmax")(delta_y, sweep_deg))
    else:
        cl_max = low_aspect_max_lift(aspect, taper, tan_le, mach, delta_y, low[0])
        span = low_aspect_alpha_max(aspect, taper, tan_le, mach) - (alpha_zero + low[1])
    s, c = math.sin(span), math.cos(span)
    cn_aa_max = (cl_max / (s * c) - lift_slope * c) / abs(s)
    j = 0.3 * (c1 + 1.0) * aspect * cos_le * ((c1 + 1.0) * (c2 + 1.0) - ((c2 + 1.0) * tan_le * aspect / 7.0) ** 3) / beta
    return WingStall(cl_max, span, cn_aa_max, j, high, high or low is not None)


def wing_lift(stall: WingStall, lift_slope: float, alpha_zero: float,
              alphas: Sequence[float] | np.ndarray) -> np.ndarray:
    """C_L at each α [rad] on the wing's own area, 4.1.3.3 (see the module); linear, C_Lα (α − α0), where
    ``stall`` does not take the curve (a wing of low aspect ratio without its section's thickness station)."""
    a = np.asarray(alphas, dtype=float)
    rel = a - alpha_zero
    if not stall.along:
        out: np.ndarray = lift_slope * rel
        return out
    ratio = np.abs(np.tan(rel) / math.tan(stall.alpha_span))
    increment = np.array([chart("4.1.3.3-55A_dCNAA")(stall.j, float(r)) for r in ratio])
    cn = (lift_slope * np.cos(rel) + (stall.cn_aa_max + increment) * np.abs(np.sin(rel))) * np.sin(rel)
    lift: np.ndarray = cn * np.cos(a)
    return lift


def local_slope(alphas: Sequence[float] | np.ndarray, lift: Sequence[float] | np.ndarray,
                first: float | None = None) -> np.ndarray:
    """dC_L/dα [1/rad] at each α of the schedule as Digital DATCOM prints its C_Lα column: the derivative of the
    parabola through each point and its neighbours on the schedule's uneven spacing, one-sided at its last point;
    at its first point ``first`` (DATCOM prints the linear slope there), else one-sided too. A single point: NaN."""
    a, cl = np.asarray(alphas, dtype=float), np.asarray(lift, dtype=float)
    if len(a) < 2:
        return np.full(len(a), np.nan)
    out: np.ndarray = np.gradient(cl, a, edge_order=2 if len(a) > 2 else 1)
    if first is not None:
        out[0] = first
    return out


def read_table(xs: np.ndarray, ys: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``ys`` over ascending ``xs`` at ``x``: linear between the points, and beyond the ends along the first or last
    two (DATCOM's TBFUNX with its extrapolation flags 1, datcom.f lines 39152-39225), as the program reads a
    component's table over the α schedule at another angle (a tail's lift and drag at α − ε)."""
    out: np.ndarray = np.interp(x, xs, ys)
    lo, hi = x < xs[0], x > xs[-1]
    out[lo] = ys[0] + (ys[1] - ys[0]) / (xs[1] - xs[0]) * (x[lo] - xs[0])
    out[hi] = ys[-1] + (ys[-1] - ys[-2]) / (xs[-1] - xs[-2]) * (x[hi] - xs[-1])
    return out


@dataclass(frozen=True)
class PanelSection:
    """What 4.1.3.4 needs of a surface's section: Δy [% chord], c_lmax, and where they come from (for the notes)."""

    delta_y: float
    clmax: float
    source: str
    x_thickness: float = 0.3  # the station of its maximum thickness [x/c] (4.1.3.4's low-aspect-ratio C_Lmax)


def panel_section(deltay: float | None, clmax_given: float | None, designation: str | None,
                  reynolds: float | None, x_thickness: float | None = None) -> PanelSection | None:
    """The section's Δy, c_lmax and station of maximum thickness: the deck's ($WGSCHR DELTAY, CLMAX, XOVC:
    ``x_thickness``) where given, else from the NACA card (``naca_max_lift``, ``sections.thickness_station``; 0.3
    without either); None when neither gives Δy."""
    naca = naca_max_lift(designation, reynolds) if designation else None
    x_t = x_thickness if x_thickness is not None else (thickness_station(designation) or 0.3)
    dy = deltay if deltay is not None else (naca[0] if naca else None)
    if dy is None:
        return None
    if clmax_given is not None:
        return PanelSection(dy, clmax_given, "CLMAX given", x_t)
    if naca is None:
        return None
    return PanelSection(dy, naca[1], f"c_lmax {naca[1]:.3f} by 4.1.1.4 on the NACA {designation} section", x_t)
