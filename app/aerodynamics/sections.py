"""What a NACA designation says of an airfoil section (docs/estimation.md, "Drag and zero lift"): its zero-lift
angle by thin-airfoil theory and its thickness ratio with the chordwise station of the maximum thickness. The mean
lines are those of Abbott and von Doenhoff (docs/references.md), chapter 6: the four-digit NACA mpxx camber line,
the five-digit LP0xx line (design lift coefficient 0.15 L, maximum camber at P/20 of the chord, its constants
r and k₁ tabulated for a design lift coefficient of 0.3 and scaled linearly), and the six-series uniform-load
mean line (a = 1.0), whose ideal angle of attack is zero so that its zero-lift angle is −c_li/(2π).

Thin-airfoil theory (Abbott and von Doenhoff §4.3): α_L0 = −(1/π) ∫₀^π (dz/dx)(cos θ − 1) dθ and the moment
about the quarter chord c_m,c/4 = (π/4)(A₂ − A₁) = ½ ∫₀^π (dz/dx)(cos 2θ − cos θ) dθ (A_n = (2/π) ∫ (dz/dx) cos nθ
dθ), with x = (1 − cos θ)/2, by quadrature of the slope of the mean line; the uniform-load line's moment is
−c_li/4 (its load centred at mid-chord). Angles [rad].
"""

from __future__ import annotations

import functools
import math
import re

import numpy as np
from scipy.interpolate import CubicSpline

from app.aerodynamics.section_shapes import (
    MODIFIED_FOUR_DIGIT_PATTERN,
    SIX_SERIES_OTHER,
    SIX_SERIES_PATTERN,
    SIX_SERIES_THICKNESS,
    STATIONS,
    SectionShape,
    section_shape,
    series_of,
)

# the five-digit mean lines 210 … 250 (design c_l 0.3): P → (r, k₁), Abbott & von Doenhoff §6.5
FIVE_DIGIT = {1: (0.0580, 361.4), 2: (0.1260, 51.64), 3: (0.2025, 15.957), 4: (0.2900, 6.643), 5: (0.3910, 3.230)}
_THETA = np.linspace(0.0, math.pi, 4001)


def _thin_airfoil(slope: np.ndarray) -> float:
    """α_L0 [rad] of a mean line whose slope dz/dx is given at x = (1 − cos θ)/2 on ``_THETA``."""
    return float(-np.trapezoid(slope * (np.cos(_THETA) - 1.0), _THETA) / math.pi)


def _four_digit_slope(m: float, p: float, x: np.ndarray) -> np.ndarray:
    if m == 0.0 or p == 0.0:
        return np.zeros_like(x)
    return np.where(x < p, 2.0 * m / p ** 2 * (p - x), 2.0 * m / (1.0 - p) ** 2 * (p - x))


def _five_digit_slope(design_cl: float, position: int, x: np.ndarray) -> np.ndarray:
    r, k1 = FIVE_DIGIT[position]
    k1 *= design_cl / 0.3
    return np.where(x < r, k1 / 6.0 * (3.0 * x * x - 6.0 * r * x + r * r * (3.0 - r)), -k1 * r ** 3 / 6.0)


def _moment(slope: np.ndarray) -> float:
    """c_m,c/4 of a mean line whose slope dz/dx is given at x = (1 − cos θ)/2 on ``_THETA``."""
    return float(0.5 * np.trapezoid(slope * (np.cos(2.0 * _THETA) - np.cos(_THETA)), _THETA))


def _mean_line_slope(designation: str, series: str | None) -> np.ndarray | None:
    """dz/dx on ``_THETA`` of a four- or five-digit section's mean line, or None."""
    x = 0.5 * (1.0 - np.cos(_THETA))
    digits = designation.split("-")[0]
    if series == "4" and re.fullmatch(r"\d{4}", digits):
        return _four_digit_slope(int(digits[0]) / 100.0, int(digits[1]) / 10.0, x)
    if series == "5" and re.fullmatch(r"\d{5}", digits) and digits[2] == "0" and int(digits[1]) in FIVE_DIGIT:
        return _five_digit_slope(0.15 * int(digits[0]), int(digits[1]), x)
    return None


def _six_series_design_lift(designation: str, series: str | None) -> float | None:
    six = re.fullmatch(r"6\d{1,2}-(\d)(\d{2})", designation)
    return int(six.group(1)) / 10.0 if series == "6" and six else None


def zero_lift_angle(designation: str, series: str | None = None) -> float | None:
    """Thin-airfoil α_L0 [rad] of the NACA section (the deck's NACA card designation, its series as the card
    gives it or as ``series_of`` reads it), or None for a designation this module does not read (a reflexed
    five-digit line, a six-series mean line other than a = 1.0, a series it does not know)."""
    series = series or series_of(designation)
    slope = _mean_line_slope(designation, series)
    if slope is not None:
        return _thin_airfoil(slope)
    design = _six_series_design_lift(designation, series)
    return None if design is None else -design / (2.0 * math.pi)


def zero_lift_moment(designation: str, series: str | None = None) -> float | None:
    """Thin-airfoil c_m,c/4 of the NACA section (its zero-lift pitching moment about the quarter chord, nose up
    positive), or None for a designation ``zero_lift_angle`` does not read either."""
    series = series or series_of(designation)
    slope = _mean_line_slope(designation, series)
    if slope is not None:
        return _moment(slope)
    design = _six_series_design_lift(designation, series)
    return None if design is None else -design / 4.0


def thickness(designation: str, series: str | None = None) -> tuple[float, float] | None:
    """(t/c, x_t/c) of the NACA section: the last two digits are the thickness in % chord; the maximum thickness at
    0.3 of the chord on four- and five-digit sections, at X/10 on a modified four-digit one MPTT-IX (where the
    program's THN peaks), on six-series ones (the A-modified 64A010 too) COORD6's station by the series
    (``SIX_SERIES_THICKNESS``, 0.35-0.45). None when the designation is not read."""
    series = series or series_of(designation)
    if series == "4" and (mod := MODIFIED_FOUR_DIGIT_PATTERN.fullmatch(designation)):
        return int(mod.group(3)) / 100.0, int(mod.group(5)) / 10.0
    if series in ("4", "5") and re.fullmatch(r"\d{4,5}(-\d+)?", designation):
        return int(designation.split("-")[0][-2:]) / 100.0, 0.3
    six = SIX_SERIES_PATTERN.fullmatch(designation)
    if (series == "6" or (series is None and designation.startswith("6"))) and six:
        return int(six.group(5) + six.group(6)) / 100.0, SIX_SERIES_THICKNESS.get(int(six.group(1)),
                                                                                 SIX_SERIES_OTHER)[0]
    return None


def thickness_station(designation: str | None) -> float | None:
    """x_t/c of a NACA section's maximum thickness (``thickness``'s, what Digital DATCOM holds in $xxSCHR XOVC's
    place for a NACA card), or None for no card or a designation not read."""
    t = thickness(designation) if designation else None
    return None if t is None else t[1]


# ---------------------------------------------------------------------------------------------------------------
# The section lift-curve slope, DATCOM 4.1.1.2 as Digital DATCOM computes it: the inviscid slope of the thick,
# cambered section by Weber's second-order method (J. Weber, RAE R&M 2918 and 3026; Digital DATCOM's routines
# IDEAL, datcom.f lines 13434-13540, and SLOPE, lines 26963-27075), including compressibility through the local
# velocities and the isentropic pressure coefficient, times the viscous correction of figure 4.1.1.2-8A in its
# closed form (SLOPE, lines 27060-27070) and the handbook's factor 1.05.

WEBER_POINTS = 32  # N of Weber's method: θ_ν = νπ/N, x_ν = (1 + cos θ_ν)/2, ν = 1 … N (SLOPE, XN = 32)
REYNOLDS_FLOOR = 2.7182e5  # below it the correction is held at this Reynolds number (SLOPE, line 27059)
VISCOUS_FLOOR = 0.6896  # the correction's least value (SLOPE, line 27066)
HANDBOOK_FACTOR = 1.05  # DATCOM 4.1.1.2: c_lα = 1.05 (c_lα/(c_lα)_theory) (c_lα)_theory


def _weber_terms(shape: SectionShape) -> tuple[np.ndarray, ...]:
    """Weber's influence sums at his points x_ν (ν = 1 … N, the leading edge last) of the half thickness z_t and
    mean line z_c (interpolated onto the points by a cubic spline through ``STATIONS``): S⁽¹⁾ the source
    distribution in parallel flow (with the leading-edge term N√(2ρ) at ν = N), S⁽²⁾ the thickness slope, S⁽³⁾ the
    vortex distribution in normal flow (with its leading-edge terms in √(ρ/2)), S⁽⁴⁾ the camber's vortex
    distribution and S⁽⁵⁾ the mean-line slope, each Σ_μ s_μν z_μ over μ = 1 … N − 1 (R&M 2918 eqs. for the
    symmetrical section, R&M 3026 for camber; the coefficients as IDEAL, datcom.f lines 13478-13540, holds them)."""
    n = WEBER_POINTS
    nu = np.arange(1, n + 1)[:, None]
    mu = np.arange(1, n)[None, :]
    tn, tm = nu * math.pi / n, mu * math.pi / n
    cn, cm, sn, sm = np.cos(tn), np.cos(tm), np.sin(tn), np.sin(tm)
    xm = 0.5 * (np.cos(np.arange(1, n) * math.pi / n) + 1.0)
    zt = CubicSpline(STATIONS, shape.half_thickness)(xm)
    zc = CubicSpline(STATIONS, shape.camber)(xm)
    alt = (-1.0) ** (mu - nu)
    diag = mu == nu
    dc = np.where(diag, 1.0, cm - cn)  # the diagonal's terms are given apart
    s_n = np.where(sn == 0.0, 1.0, sn)  # row N (the leading edge) has no diagonal term
    s1 = np.where(diag, n / s_n, (alt - 1.0) / n * 2.0 * sm / dc ** 2)
    s2 = np.where(diag, cn / s_n ** 2, -2.0 * alt * sm / (s_n * dc))
    s3 = np.where(diag, n / s_n, (alt - 1.0) / n * 2.0 * sm / dc ** 2 + 2.0 / n * (1.0 - alt) / (sm * dc))
    s4 = np.where(diag, n / s_n - 2.0 * ((-1.0) ** mu - 1.0) / (n * s_n * (1.0 - cn)),
                  2.0 * (alt - 1.0) / (n * s_n) * (1.0 - cm * cn) / dc ** 2
                  - 2.0 * ((-1.0) ** mu - 1.0) / (n * s_n * (1.0 - cm)))
    s5 = np.where(diag, -cn / s_n ** 2, -2.0 * alt / dc)
    a0 = math.sqrt(2.0 * shape.le_radius)
    t1, t2, t3, t4, t5 = (s @ z for s, z in ((s1, zt), (s2, zt), (s3, zt), (s4, zc), (s5, zc)))
    t1[-1] += n * a0
    k = np.arange(1, n + 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        le = np.where(k == n, n / 2.0 * a0, ((-1.0) ** k - 1.0) / (n * (1.0 + np.cos(k * math.pi / n)))
                      * math.sqrt(shape.le_radius / 2.0))
    return t1, t2, t3 + le, t4, t5


def _weber_lift(terms: tuple[np.ndarray, ...], alpha: float, mach: float) -> float:
    return _weber_loads(terms, alpha, mach)[0]


def _weber_loads(terms: tuple[np.ndarray, ...], alpha: float, mach: float) -> tuple[float, float]:
    """(c_l, c_m about the quarter chord) at ``alpha`` [rad] and ``mach`` by Weber's surface velocities
    v/V = [cos α (1 + S⁽¹⁾/B ± S⁽⁴⁾/β) ± (sin α/β)(1 + S⁽³⁾/B) √((1 − x)/x)] / √(1 + ((S⁽²⁾ ± S⁽⁵⁾)/B)²)
    (upper +, lower −), B = √(1 − M²(1 − M c_p,i)) from the thickness's incompressible pressure c_p,i = 1 −
    (1 + S⁽¹⁾)²/(1 + S⁽²⁾²), the isentropic c_p = (2/(γM²))[(1 + 0.2M²(1 − v²/V²))^3.5 − 1], integrated as
    c_l = π/(N cos α) Σ (c_p,l − c_p,u) sin θ_ν /2 and c_m = (π/N) Σ (c_p,u − c_p,l)(x_ν − ¼) sin θ_ν /2 (SLOPE,
    datcom.f lines 26994-27046)."""
    s1, s2, s3, s4, s5 = (t[:-1] for t in terms)
    n = WEBER_POINTS
    theta = np.arange(1, n) * math.pi / n
    x = 0.5 * (np.cos(theta) + 1.0)
    beta = math.sqrt(1.0 - mach * mach)
    ca, sa = math.cos(alpha), math.sin(alpha)
    cpi = 1.0 - (1.0 + s1) ** 2 / (1.0 + s2 ** 2)
    b = np.sqrt(1.0 - mach ** 2 * (1.0 - mach * cpi))
    root = np.sqrt((1.0 - x) / x)
    v_u = (ca * (1.0 + s1 / b + s4 / beta) + sa / beta * (1.0 + s3 / b) * root) / np.sqrt(1.0 + ((s2 + s5) / b) ** 2)
    v_l = (ca * (1.0 + s1 / b - s4 / beta) - sa / beta * (1.0 + s3 / b) * root) / np.sqrt(1.0 + ((s2 - s5) / b) ** 2)

    def cp(v: np.ndarray) -> np.ndarray:
        if mach == 0.0:
            low: np.ndarray = 1.0 - v * v
            return low
        out: np.ndarray = ((1.0 + 0.2 * mach ** 2 * (1.0 - v * v)) ** 3.5 - 1.0) / (0.7 * mach ** 2)
        return out

    load = (cp(v_l) - cp(v_u)) * np.sin(theta) / 2.0
    return float(np.sum(load) * math.pi / (ca * n)), float(-np.sum(load * (x - 0.25)) * math.pi / n)


def weber_lift_slope(shape: SectionShape, mach: float, alpha_start: float = 0.0) -> tuple[float, float]:
    """The inviscid (c_lα, α₀) [1/rad, rad] of the section at ``mach`` by Weber's method: c_l found at α₀ and α₀ +
    1°, α₀ by the secant through those two from ``alpha_start`` until |c_l(α₀)| ≤ 0.001, the slope their difference
    per degree, as SLOPE (datcom.f lines 27047-27053) takes it."""
    if not 0.0 <= mach < 1.0:
        raise ValueError(f"Mach {mach} is not subsonic")
    terms = _weber_terms(shape)
    step = math.radians(1.0)
    a = alpha_start
    for _ in range(50):
        c1, c2 = _weber_lift(terms, a, mach), _weber_lift(terms, a + step, mach)
        if abs(c1) <= 0.001:
            break
        a -= c1 / (c2 - c1) * step
    return (c2 - c1) / step, a


def trailing_edge_parameter(shape: SectionShape) -> float:
    """tan(φ'_TE/2) of figure 4.1.1.2-8A: the half thickness at Weber's points ν = 6, 7 (x ≈ 0.90) less that at ν = 2
    (x ≈ 0.99), over 0.089272624 (SLOPE, datcom.f line 27063)."""
    n = WEBER_POINTS
    z = CubicSpline(STATIONS, shape.half_thickness)(0.5 * (np.cos(np.array([2, 6, 7]) * math.pi / n) + 1.0))
    return float(((z[1] + z[2]) / 2.0 - z[0]) / 0.089272624)


def viscous_correction(tan_half_te: float, reynolds: float) -> float:
    """c_lα/(c_lα)_theory, figure 4.1.1.2-8A in Digital DATCOM's closed form (SLOPE, datcom.f lines 27060-27066):
    1 − (ln(Re/10⁵))^(−1 + 2.5p) (0.232 + 1.785p − 2.950p²), p = tan(φ'_TE/2), at least 0.6896, Re [−] on the chord
    held at 2.7182·10⁵ below it. The table of the figure (app/aerodynamics/charts/4.1.1.2-8A_cla_ratio.csv) is
    what this fit stands for."""
    re_ = max(reynolds, REYNOLDS_FLOOR)
    p = tan_half_te
    factor = float(math.log(re_ / 1.0e5) ** (-1.0 + 2.5 * p))
    return max(1.0 - factor * (0.232 + 1.785 * p - 2.950 * p * p), VISCOUS_FLOOR)


def section_lift_slope(designation: str, mach: float, reynolds: float, series: str | None = None) -> float | None:
    """The section lift-curve slope [1/rad] of the NACA section at ``mach`` and chord Reynolds number ``reynolds``
    as Digital DATCOM computes it (DATCOM 4.1.1.2): 1.05 × ``viscous_correction`` × Weber's inviscid slope at that
    Mach; None for a designation ``section_shape`` does not read."""
    shape = section_shape(designation, series)
    if shape is None:
        return None
    start = zero_lift_angle(designation, series) or 0.0
    slope, _ = weber_lift_slope(shape, mach, start)
    return HANDBOOK_FACTOR * viscous_correction(trailing_edge_parameter(shape), reynolds) * slope


@functools.cache
def section_centre(designation: str, mach: float, reynolds: float, series: str | None = None
                   ) -> tuple[float, float] | None:
    """(x_ac/c, c_m0) of the NACA section at ``mach`` and chord Reynolds number ``reynolds`` as DATCOM prints them
    ("XAC"; at Mach 0 "ZERO LIFT PITCHING MOMENT COEFFICIENT"; SLOPE, datcom.f lines 27036-27075): ¼ − (∂c_m/∂α)/c_lα,
    Weber's inviscid c_m (c/4) at α₀ and α₀ + 1° over ``section_lift_slope``'s slope, and c_m0 = c_m(α₀); or None."""
    shape = section_shape(designation, series)
    if shape is None:
        return None
    slope, a0 = weber_lift_slope(shape, mach, zero_lift_angle(designation, series) or 0.0)
    terms, step = _weber_terms(shape), math.radians(1.0)
    cm0 = _weber_loads(terms, a0, mach)[1]
    moment = (_weber_loads(terms, a0 + step, mach)[1] - cm0) / step
    return 0.25 - moment / (HANDBOOK_FACTOR * viscous_correction(trailing_edge_parameter(shape), reynolds) * slope), cm0


def weber_zero_lift(shape: SectionShape) -> float:
    """The thin-airfoil zero-lift angle [rad] as Digital DATCOM's routine IDEAL computes it to start its search for the
    section's (datcom.f lines 13556-13583): the integral by a quadrature on Weber's points, the trailing edge apart,

        α₀ = −0.7834 z₄ + 0.09518 S⁽⁵⁾₁ − (2/N) [½ z₄/(1 − cos θ₄) + Σ_{ν=5}^{N−1} z_ν/(1 − cos θ_ν)],

    z_ν the mean line at x_ν = (1 + cos θ_ν)/2 (z₄ at 96 % of the chord) and S⁽⁵⁾₁ its slope at the first point
    (within 0.001° of the exact integral, ``zero_lift_angle``'s: NACA 2412 −2.077°)."""
    n = WEBER_POINTS
    theta = np.arange(1, n) * math.pi / n
    z = CubicSpline(STATIONS, shape.camber)(0.5 * (np.cos(theta) + 1.0))
    s5 = _weber_terms(shape)[4][0]
    z4, c4 = z[3], math.cos(theta[3])
    quadrature = 0.5 * z4 / (1.0 - c4) + float(np.sum(z[4:] / (1.0 - np.cos(theta[4:]))))
    return float(-0.7834 * z4 + 0.09518 * s5 - 2.0 / n * quadrature)


def datcom_zero_lift_angle(designation: str, series: str | None = None) -> float | None:
    """The section's zero-lift angle [rad] as Digital DATCOM prints it ("ZERO LIFT ANGLE OF ATTACK"): Weber's
    c_l = 0 at Mach 0 (``weber_lift_slope``), the secant started from IDEAL's quadrature (``weber_zero_lift``) and
    stopped at |c_l| ≤ 0.001 (routine SLOPE, datcom.f lines 27047-27053), thickness and all; None for a designation
    ``section_shape`` does not read. Within 0.001° of DATCOM's on four- and five-digit sections, 0.03° on six-series
    ones (DATCOM −3.043° on the 65-415, this −3.072°); thin-airfoil theory's (``zero_lift_angle``) is up to 0.5° further
    from zero on thick cambered sections."""
    shape = section_shape(designation, series)
    if shape is None:
        return None
    return weber_lift_slope(shape, 0.0, weber_zero_lift(shape))[1]
