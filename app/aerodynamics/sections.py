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

import math
import re

import numpy as np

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


def series_of(designation: str) -> str | None:
    """The NACA series a designation is written in: "4" (0012, 2412, 0012-25), "5" (23012), "6" (643-618,
    65-415), or None."""
    if re.fullmatch(r"\d{4}(-\d{2})?", designation):
        return "4"
    if re.fullmatch(r"\d{5}", designation):
        return "5"
    if re.fullmatch(r"6\d{1,2}-\d{3}", designation):
        return "6"
    return None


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
    """(t/c, x_t/c) of the NACA section: the last two digits are the thickness in per cent of the chord; the
    maximum thickness lies at 0.3 of the chord on four- and five-digit sections and aft of it on six-series ones
    (0.35-0.45: what DATCOM 4.1.5.1's form factor needs to know is only that it is aft of 0.3). None when the
    designation is not read."""
    series = series or series_of(designation)
    if series in ("4", "5") and re.fullmatch(r"\d{4,5}(-\d+)?", designation):
        return int(designation.split("-")[0][-2:]) / 100.0, 0.3
    six = re.fullmatch(r"6\d{1,2}-\d(\d{2})", designation)
    if series == "6" and six:
        return int(six.group(1)) / 100.0, 0.4
    return None
