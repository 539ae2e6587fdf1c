"""A canard configuration, subsonic, as Digital DATCOM builds one (docs/estimation.md, "Canard configurations"): by
DATCOM's convention the forward surface is ``$WGPLNF`` (the canard, on the body as a wing-body) and the main wing
behind it ``$HTPLNF`` (in the place of a horizontal tail). The main wing is not in a downwash of the 4.4.1 wing-tail
kind; the canard's trailing vortices change its lift by (WBTAIL, datcom.f lines 48170-48180, and WGEOTL, lines
48688-48745; DATCOM 4.4.1's canard method with the vortex-interference factor of 4.3.1.3)

    ΔC_Lα = C_Lα,c · C_Lα,w · η · K_W(B),c · i · s_e,w / (2π A_e,w (b_v/2 − r_c)) · S_ref / S_e,w

with C_Lα,c and C_Lα,w the exposed canard's and main wing's own slopes on S_ref (4.1.3.2), K_W(B),c the canard's
panel-body factor (4.3.1.2), s_e,w, A_e,w, S_e,w the main wing's exposed semispan, aspect ratio and area, r_c the
body's half-width at the canard; the vortex's span station b_v/2 = r_c + y_v s_e,c (y_v of figure 4.4.1-71 at
β A_c, A_c tan Λ_LE,c and λ_c of the canard's theoretical planform) and its height above the main wing's plane at
its quarter-MAC z_v = h − (l − b_v/2 tan Λ_TE,c) tan(α + i_c) (h and l from the canard's root trailing edge to the
main wing's exposed quarter-MAC, turned through the canard's incidence: INFTGM, lines 13599-13645), taken at each α
as DATCOM does (WGEOTL's FACT(J+41), b_v/2 held); i the interference factor of a vortex pair and its images in the
body on the main wing's exposed panels (strip theory; function ALI, lines 243-270):

    i = 2/(1 + λ) [L(f, h) − L(−f, h) − L(f_i, h_i) + L(−f_i, h_i)],   f_i = r² f/(f² + h²), h_i = r² h/(f² + h²),
    L(f, h) = [(s − r λ) − f (1 − λ)]/(2 (s − r)) · ln[(h² + (f − s)²)/(h² + (f − r)²)]
              − (1 − λ)/(s − r) · [h (atan((f − s)/h) − atan((f − r)/h)) + (s − r)],

s the main wing's theoretical semispan, r its body half-width, λ its exposed taper ratio. DATCOM prints the
increment as the main wing's effective downwash, dε/dα = −ΔC_Lα/(η (K_W(B) + K_B(W))_w C_Lα,w) ("CANARD EFFECTIVE
DOWNWASH"), and goes on with its tail methods (4.5.1.1, 4.5.2.1, 7.4.1.x) with that downwash: so does the estimate.

Pure Python and numpy: frozen dataclasses in and out. Lengths [m], angles [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np

from app.aerodynamics.planform import Panel

CHART = Path(__file__).resolve().parent / "charts" / "4.4.1-71_canard_vortex_span.csv"


@cache
def _vortex_span_table() -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...], np.ndarray]:
    rows = [tuple(float(v) for v in ln.split(",")) for ln in CHART.read_text().splitlines()
            if ln and not ln.startswith("#") and not ln.startswith("taper")]
    tapers = tuple(sorted({r[0] for r in rows}))
    sweeps = tuple(sorted({r[1] for r in rows}))
    betas = tuple(sorted({r[2] for r in rows}))
    grid = np.empty((len(tapers), len(sweeps), len(betas)))
    for t, a, b, y in rows:
        grid[tapers.index(t), sweeps.index(a), betas.index(b)] = y
    return tapers, sweeps, betas, grid


def vortex_span_fraction(beta_a: float, a_tan_le: float, taper: float) -> float:
    """Figure 4.4.1-71: the canard vortex's span station as a fraction of the canard's exposed semispan, linear in
    each of β A, A tan Λ_LE and λ between the tabulated points, held at the table's edges beyond them."""
    tapers, sweeps, betas, grid = _vortex_span_table()

    def weights(axis: tuple[float, ...], x: float) -> tuple[int, int, float]:
        x = min(max(x, axis[0]), axis[-1])
        j = min(int(np.searchsorted(axis, x, side="right")), len(axis) - 1)
        i = max(j - 1, 0)
        return i, j, 0.0 if j == i else (x - axis[i]) / (axis[j] - axis[i])

    (t0, t1, wt), (a0, a1, wa), (b0, b1, wb) = weights(tapers, taper), weights(sweeps, a_tan_le), weights(betas, beta_a)
    out = 0.0
    for ti, ft in ((t0, 1.0 - wt), (t1, wt)):
        for ai, fa in ((a0, 1.0 - wa), (a1, wa)):
            for bi, fb in ((b0, 1.0 - wb), (b1, wb)):
                out += ft * fa * fb * float(grid[ti, ai, bi])
    return out


def _strip(f: float, h: float, s: float, r: float, taper: float) -> float:
    """L(f, h) of the module's interference factor: one vortex at span station f and height h."""
    log = math.log((h * h + (f - s) ** 2) / (h * h + (f - r) ** 2))
    if h == 0.0:
        arc = s - r
    else:
        arc = h * (math.atan((f - s) / h) - math.atan((f - r) / h)) + (s - r)
    return ((s - r * taper) - f * (1.0 - taper)) / (2.0 * (s - r)) * log - (1.0 - taper) / (s - r) * arc


def vortex_interference(height: float, span_station: float, semispan: float, body_halfwidth: float,
                        taper: float) -> float:
    """The interference factor i of a vortex pair at ±``span_station`` [m], ``height`` [m] above a panel of
    theoretical ``semispan`` [m] outboard of ``body_halfwidth`` [m] with exposed ``taper``, with their images in a
    body of that half-width (DATCOM 4.3.1.3's strip-theory factor; datcom.f function ALI, lines 243-270)."""
    f, h, r, s = span_station, height, body_halfwidth, semispan
    d = f * f + h * h
    fi, hi = (r * r * f / d, r * r * h / d) if d > 0.0 else (0.0, 0.0)
    return 2.0 / (1.0 + taper) * (_strip(f, h, s, r, taper) - _strip(-f, h, s, r, taper)
                                  - _strip(fi, hi, s, r, taper) + _strip(-fi, hi, s, r, taper))


@dataclass(frozen=True)
class CanardVortex:
    """The canard's vortex at the main wing [m]: its span station and height, the interference factor i, the lift
    increment ΔC_Lα [1/rad] on S_ref and the main wing's effective downwash dε/dα."""

    span_station: float
    height: float
    interference: float
    lift_increment: float
    downwash: float


def canard_vortex(canard: Panel, wing: Panel, mach: float, canard_exposed_slope: float, k_canard: float,
                  wing_exposed_slope: float, k_wing_total: float, eta: float, s_ref: float, incidence_c: float,
                  incidence_w: float, alpha: float = 0.0) -> CanardVortex:
    """The canard's vortex interference on the main wing at Mach ``mach`` (the module's equations): the exposed
    slopes [1/rad] on S_ref, K_W(B) of the canard, K_W(B) + K_B(W) of the main wing, q_w/q ``eta``, the incidences
    [rad]; at α = ``alpha`` [rad] (the vortex's height z_v at tan(α + i_c): WGEOTL, line 48739), 0 by default."""
    beta = math.sqrt(1.0 - mach * mach)
    r_c = canard.body_semiwidth
    y_v = vortex_span_fraction(beta * canard.aspect, canard.aspect * canard.tan_sweep(0.0), canard.taper)
    b_v2 = r_c + y_v * canard.semispan_exposed
    # from the canard's root trailing edge to the main wing's exposed quarter-MAC (INFTGM, lines 13623-13644)
    ew = wing.exposed()
    dx_w = ew.x_quarter_mac() - wing.x_apex
    dx = wing.x_apex - canard.x_apex - canard.root_chord * math.cos(incidence_c) + dx_w * math.cos(incidence_w)
    dz = wing.z - dx_w * math.sin(incidence_w) - canard.z + canard.root_chord * math.sin(incidence_c)
    turned = dz * math.tan(incidence_c)
    length = (dx - turned) * math.cos(incidence_c)
    height = dz / math.cos(incidence_c) + (dx - turned) * math.sin(incidence_c)
    z_v = height - (length - canard.tan_sweep(1.0) * b_v2) * math.tan(alpha + incidence_c)
    i = vortex_interference(z_v, b_v2, wing.semispan, wing.body_semiwidth, ew.taper)
    delta = (canard_exposed_slope * wing_exposed_slope * eta * k_canard * i * wing.semispan_exposed
             / (2.0 * math.pi * ew.aspect * (b_v2 - r_c)) * s_ref / ew.area)
    return CanardVortex(b_v2, z_v, i, delta, -delta / (eta * k_wing_total * wing_exposed_slope))
