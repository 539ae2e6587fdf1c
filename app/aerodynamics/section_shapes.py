"""The shape of a NACA section as Digital DATCOM defines it at its chordwise stations (docs/estimation.md, "Drag
and zero lift"): the half thickness, the mean line and the leading-edge radius of the four-digit sections (routine
COORD4, datcom.f lines 5926-5975), the modified four-digit ones (CORD4M, lines 6206-6297), the five-digit ones
(COORD5, lines 5976-6054) and the six-series ones with the uniform-load mean line (COORD6, lines 6055-6140), as
Weber's method (app/aerodynamics/sections.py) and the section's Δy and c_lmax (app/aerodynamics/wing_lift.py) take
them. Lengths in chords.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

# The chordwise stations [x/c] at which Digital DATCOM defines a NACA section (its "WING SECTION DEFINITION"
# print); the section's ordinates there are interpolated onto Weber's points.
STATIONS = np.concatenate([[0.0], np.arange(1, 11) * 0.001, np.arange(2, 31) * 0.01, np.arange(35, 81, 5) * 0.01,
                           np.arange(82, 99, 2) * 0.01, [1.0]])


@dataclass(frozen=True)
class SectionShape:
    """A section as Weber's method takes it: the half thickness and the mean line [x/c] at ``STATIONS`` (zero at
    both ends) and the leading-edge radius [c]."""

    half_thickness: np.ndarray
    camber: np.ndarray
    le_radius: float


def _four_digit_thickness(t: float, x: np.ndarray) -> np.ndarray:
    """The NACA four- and five-digit half thickness (Abbott and von Doenhoff §6.4; COORD4, datcom.f line 5947)."""
    out: np.ndarray = 5.0 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x ** 2 + 0.2843 * x ** 3
                                 - 0.1015 * x ** 4)
    return out


def _five_digit_camber(digits: str, x: np.ndarray) -> np.ndarray | None:
    """The five-digit LPQxx mean line as Digital DATCOM defines it (COORD5, datcom.f lines 5994-6034): maximum
    camber at p = P/20, the end of its cubic part r the root in (p, 1) of (r − 1)³ + (6p − 3)(r − 1) − 2 + 6p − 3p²
    = 0, and the camber at p equal to L per cent of the chord (the program reads the first digit so, not as the
    design lift 0.15 L); with Q ≠ 0 the reflexed line k₁/6 [(x − r)³ − k₂/k₁ (1 − r)³ x − r³ x + r³] ahead of r and
    k₁/6 [k₂/k₁ (x − r)³ − k₂/k₁ (1 − r)³ x − r³ x + r³] aft of it, k₂/k₁ = (3(r − p)² − r³)/(1 − r)³."""
    first, p, q = int(digits[0]), int(digits[1]) / 20.0, int(digits[2])
    if p <= 0.0:
        return None
    roots = np.roots([1.0, 0.0, 6.0 * p - 3.0, -2.0 + 6.0 * p - 3.0 * p * p]) + 1.0
    real = [z.real for z in roots if abs(z.imag) < 1e-9 and p < z.real < 1.0]
    if not real:
        return None
    r = float(real[0])
    camber = first * 0.01
    if q == 0:
        k1 = 6.0 * camber / (p ** 3 - 3.0 * r * p ** 2 + r ** 2 * (3.0 - r) * p)
        out: np.ndarray = np.where(x < r, k1 / 6.0 * (x ** 3 - 3.0 * r * x ** 2 + r ** 2 * (3.0 - r) * x),
                                   k1 / 6.0 * r ** 3 * (1.0 - x))
        return out
    ratio = (3.0 * (r - p) ** 2 - r ** 3) / (1.0 - r) ** 3
    k1 = 6.0 * camber / ((p - r) ** 3 - ratio * (1.0 - r) ** 3 * p - r ** 3 * p + r ** 3)
    tail = -ratio * (1.0 - r) ** 3 * x - r ** 3 * x + r ** 3
    reflexed: np.ndarray = np.where(x < r, k1 / 6.0 * ((x - r) ** 3 + tail), k1 / 6.0 * (ratio * (x - r) ** 3 + tail))
    return reflexed


SIX_SERIES_PATTERN = re.compile(r"6(\d)(\d)?(A)?-?(\d)(\d)(\d)")
# The six-series thickness as Digital DATCOM approximates it (COORD6, datcom.f lines 6075-6140): by the second digit,
# the station of the maximum thickness x_t and the constants (s, r₀) of the trailing-edge slope d₁ = (s (t − 0.06)
# + r₀) t (d₁ = k t instead on the A sections).
SIX_SERIES_THICKNESS = {3: (0.35, -0.6116, 0.46, 1.0), 4: (0.40, -0.6888, 0.523, 1.04), 5: (0.40, -0.8833, 0.65, 1.17)}
SIX_SERIES_OTHER = (0.45, -1.268, 0.873, None)  # the other series (66, 67)


def two_part_thickness(t: float, x_t: float, d0: float, d1: float, rho: float,
                       x: np.ndarray = STATIONS) -> np.ndarray:
    """The half thickness at ``x`` (the program's ``STATIONS``) of a section of thickness ``t`` whose maximum is at
    ``x_t`` (Abbott and von Doenhoff §6.4's modified four-digit form, which COORD6 takes for the six-series too): a
    forward part a₀√x + a₁x + a₂x² + a₃x³, a₀ = √(2ρ) from the leading-edge radius ``rho``, and an aft part d₀ +
    d₁(1 − x) + d₂(1 − x)² + d₃(1 − x)³ of trailing-edge half thickness ``d0`` and slope ``d1``, both t/2 at x_t with
    zero slope there and their curvatures matched (CORD4M, datcom.f lines 6234-6268; COORD6, lines 6100-6125)."""
    c = 1.0 - x_t
    d2, d3 = np.linalg.solve([[-2.0 * c, -3.0 * c * c], [c * c, c ** 3]], [d1, t / 2.0 - d0 - d1 * c])
    a0 = math.sqrt(2.0 * rho)
    a1, a2, a3 = np.linalg.solve([[0.0, 2.0, 6.0 * x_t], [1.0, 2.0 * x_t, 3.0 * x_t ** 2], [x_t, x_t ** 2, x_t ** 3]],
                                 [2.0 * d2 + 6.0 * d3 * c + a0 / (4.0 * x_t ** 1.5), -a0 / (2.0 * math.sqrt(x_t)),
                                  -a0 * math.sqrt(x_t) + t / 2.0])
    u = 1.0 - x
    out: np.ndarray = np.where(x < x_t, a0 * np.sqrt(x) + a1 * x + a2 * x ** 2 + a3 * x ** 3,
                               d0 + d1 * u + d2 * u ** 2 + d3 * u ** 3)
    return out


def _six_series(designation: str) -> SectionShape | None:
    """A six-series section 6J[K][A]-LTT with the uniform-load mean line (a = 1.0) of design lift L/10 and
    thickness TT per cent (COORD6): ``two_part_thickness`` with ρ = 0.01 (68.682 t² + 0.0182 t + 0.0014), a
    closed trailing edge and the slope d₁ = (s (t − 0.06) + r₀) t (d₁ = k t on the A sections) by the series."""
    six = SIX_SERIES_PATTERN.fullmatch(designation)
    if six is None:
        return None
    series, modified = int(six.group(1)), six.group(3) is not None
    design, t = int(six.group(4)) / 10.0, int(six.group(5)) / 10.0 + int(six.group(6)) / 100.0
    x_t, s, r0, k_a = SIX_SERIES_THICKNESS.get(series, SIX_SERIES_OTHER)
    d1 = k_a * t if modified and k_a is not None else (s * (t - 0.06) + r0) * t
    rho = 0.01 * (68.682 * t * t + 0.0182 * t + 0.0014)
    x = STATIONS
    u = 1.0 - x
    with np.errstate(divide="ignore", invalid="ignore"):
        camber = -design / (4.0 * math.pi) * (np.nan_to_num(u * np.log(u)) + np.nan_to_num(x * np.log(x)))
    return _closed(two_part_thickness(t, x_t, 0.0, d1, rho), camber, rho)


# The modified four-digit section MPTT-IX: the trailing-edge slope d₁/t by the station x_t = X/10 of the maximum
# thickness (CORD4M, datcom.f lines 6234-6238; Abbott and von Doenhoff §6.4), the trailing-edge half thickness
# d₀ = 0.01 t (line 6239) and the leading-edge radius ρ = 1.1019 (t I/6)² (lines 6251-6252).
MODIFIED_FOUR_DIGIT_SLOPE = {2: 1.0, 3: 1.17, 4: 1.575, 5: 2.325, 6: 3.5}
MODIFIED_FOUR_DIGIT_PATTERN = re.compile(r"(\d)(\d)(\d{2})-(\d)(\d)")


def _four_digit_camber(m: float, p: float, x: np.ndarray) -> np.ndarray:
    """The NACA four-digit mean line of camber ``m`` at ``p`` (COORD4, datcom.f lines 5949-5955)."""
    if m == 0.0 or p == 0.0:
        return np.zeros_like(x)
    out: np.ndarray = np.where(x < p, m / p ** 2 * (2.0 * p * x - x * x),
                               m / (1.0 - p) ** 2 * (1.0 - 2.0 * p + 2.0 * p * x - x * x))
    return out


def _modified_four_digit(designation: str) -> SectionShape | None:
    """A modified four-digit section MPTT-IX (the four-digit mean line, ``two_part_thickness`` with the module's
    constants); None for a station of the maximum thickness the program has no slope for (X outside 2-6)."""
    mod = MODIFIED_FOUR_DIGIT_PATTERN.fullmatch(designation)
    if mod is None or int(mod.group(5)) not in MODIFIED_FOUR_DIGIT_SLOPE:
        return None
    m, p, t = int(mod.group(1)) / 100.0, int(mod.group(2)) / 10.0, int(mod.group(3)) / 100.0
    x_t, rho = int(mod.group(5)) / 10.0, 1.1019 * (t * int(mod.group(4)) / 6.0) ** 2
    half = two_part_thickness(t, x_t, 0.01 * t, MODIFIED_FOUR_DIGIT_SLOPE[int(mod.group(5))] * t, rho)
    return _closed(half, _four_digit_camber(m, p, STATIONS), rho)


def _closed(half: np.ndarray, camber: np.ndarray, rho: float) -> SectionShape:
    half, camber = half.copy(), camber.copy()
    half[0] = half[-1] = camber[0] = camber[-1] = 0.0  # closed at both ends, as Digital DATCOM sets them
    return SectionShape(half, camber, rho)


def section_shape(designation: str, series: str | None = None) -> SectionShape | None:
    """The NACA section's half thickness, mean line and leading-edge radius at ``STATIONS`` (the four-digit, modified
    four-digit, five-digit and six-series sections with a = 1.0 mean line), or None for one not read."""
    series = series or series_of(designation)
    x = STATIONS
    if series == "4" and re.fullmatch(r"\d{4}", designation):
        t = int(designation[2:]) / 100.0
        camber = _four_digit_camber(int(designation[0]) / 100.0, int(designation[1]) / 10.0, x)
        return _closed(_four_digit_thickness(t, x), camber, 1.1019 * t * t)
    if series == "4":
        return _modified_four_digit(designation)
    if series == "5" and re.fullmatch(r"\d{5}", designation):
        t = int(designation[3:]) / 100.0
        camber5 = _five_digit_camber(designation, x)
        return None if camber5 is None else _closed(_four_digit_thickness(t, x), camber5, 1.1019 * t * t)
    if series == "6" or (series is None and designation.startswith("6")):
        return _six_series(designation)
    return None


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
