"""The wing-body's drag due to lift by DATCOM 4.3.3.2's regression of test data, as Digital DATCOM substitutes it for
its build-up on a straight-tapered wing within the data's range (docs/estimation.md, "Drag and zero lift"; routines
WBCD and WBCDL, datcom.f lines 47362-47500, the coefficients of TBSUB, ``4.3.3.2_wing_body_CDL_regression.csv``):

    C_D,L = Σ B_k(|α|) x_k, x = (1, 1/A, A, √tan Λ_LE, t/c, l_N, l_A, λ, λ², λ³, TR, LER, −θ, y_c, c_ld, Re/10⁶)

with A, λ, Λ_LE, the mean aerodynamic chord and the twist θ [rad] of the theoretical wing, t/c, the leading-edge
radius LER [c], the largest camber y_c [c] and the design lift coefficient c_ld of its section, l_N and l_A the
body's lengths ahead of the exposed root's leading edge and behind its trailing edge (below), TR the deck's $FLTCON
TR (DATCOM's transition flag, 0 by default) and Re on the mean aerodynamic chord, held within 8·10⁵…8·10⁶. The
polar is symmetric about α = 0 whatever the camber. DATCOM reads the table it takes for Mach 0 and for Mach 0.6
alike, so for every Mach this estimate covers.

Pure Python and numpy. Lengths [m], angles [rad].
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from app.aerodynamics.charts import chart
from app.aerodynamics.planform import Body, Panel

REYNOLDS_RANGE = (8.0e5, 8.0e6)  # WBCDL lines 47482-47483
MAX_ALPHA_DEG = 18.0  # the table's last α (TABLES: IAM = 18 at Mach ≤ 0.9)
# the data's range (WBCDL lines 47470-47479): beyond any of these the build-up stands
RANGES = {"A": (1.6, 6.0), "tan_le": (0.0, 2.74748), "t/c": (0.025, 0.100), "l_N": (2.2, 8.4), "l_A": (0.3, 5.6),
          "taper": (0.0, 1.0), "LER": (0.0, 0.015), "y_c": (0.0, 0.0263), "c_ld": (0.0, 0.45)}
MIN_TWIST_DEG = -9.4


class Section(NamedTuple):
    """What the regression takes of the wing's section: t/c, the leading-edge radius [c], the largest camber [c], the
    design lift coefficient and the twist [deg] (TWISTA)."""

    t_over_c: float
    le_radius: float
    camber: float
    design_lift: float
    twist_deg: float


def body_lengths(wing: Panel, body: Body, nose_length: float) -> tuple[float, float]:
    """(l_N, l_A) as WBCD takes them (lines 47402-47408), d = 2 × the body's half-width at the wing: the length from the
    nose to the exposed root's leading edge over d, or over the body's largest diameter where the nose
    (``nose_length``: $BODY BLN, else the station of the largest cross-section) is shorter than it; and the body's
    length over d less the distance to the exposed root's trailing edge over d (over the largest diameter where the
    nose is longer than that)."""
    d = 2.0 * wing.body_semiwidth
    le = wing.x_apex + 0.5 * d * wing.tan_sweep(0.0) - body.x[0]
    te = wing.x_apex + wing.root_chord + 0.5 * d * wing.tan_sweep(1.0) - body.x[0]
    l_n = le / body.max_diameter if nose_length < le else le / d
    l_a = te / body.max_diameter if nose_length > te else te / d
    return l_n, body.length / d - l_a


def nose_length(body: Body, given: float | None) -> float:
    """[m] DATCOM's nose length BD(2): $BODY BLN where given, else the first station of the largest cross-section."""
    if given is not None:
        return given
    areas = [body.area_at(x) for x in body.x]
    return body.x[areas.index(max(areas))] - body.x[0]


def regression_terms(wing: Panel, body: Body, section: Section, nose: float, reynolds_per_m: float,
                     transition: float) -> tuple[float, ...] | None:
    """The x_k of the regression (see the module), or None where the wing, its section or the body is outside the
    data's range (or the wing is not straight-tapered), as WBCDL then leaves the build-up's."""
    if wing.planform_type != 1 or wing.crank is not None or wing.body_semiwidth <= 0.0:
        return None
    l_n, l_a = body_lengths(wing, body, nose)
    values = {"A": wing.aspect, "tan_le": wing.tan_sweep(0.0), "t/c": section.t_over_c, "l_N": l_n, "l_A": l_a,
              "taper": wing.taper, "LER": section.le_radius, "y_c": section.camber, "c_ld": section.design_lift}
    if any(not lo <= values[k] <= hi for k, (lo, hi) in RANGES.items()) or section.twist_deg < MIN_TWIST_DEG:
        return None
    reynolds = min(max(reynolds_per_m * wing.mac, REYNOLDS_RANGE[0]), REYNOLDS_RANGE[1])
    lam = wing.taper
    return (1.0, 1.0 / wing.aspect, wing.aspect, math.sqrt(values["tan_le"]), section.t_over_c, l_n, l_a, lam,
            lam ** 2, lam ** 3, transition, section.le_radius, -math.radians(section.twist_deg), section.camber,
            section.design_lift, reynolds / 1.0e6)


def regression_drag(terms: tuple[float, ...], alphas: np.ndarray) -> np.ndarray:
    """C_D,L = Σ B_k(|α|) x_k at each α [rad] (within ±18°), the B_k linear between whole degrees."""
    table = chart("4.3.3.2_wing_body_CDL_regression")
    a = np.minimum(np.abs(np.degrees(np.asarray(alphas, dtype=float))), MAX_ALPHA_DEG)
    return np.array([sum(table(float(k), float(x)) * v for k, v in enumerate(terms)) for x in a])
