"""The terms of a propeller giving thrust ($PROPWR THSTCP > 0, T_c' = S T_c/(8 R²) > 0) that Digital DATCOM's PRPWEF
(datcom.f lines 24373-25001) adds to C_L and C_m besides the normal force (``app.aerodynamics.propeller``):

- the thrust vector's lift ΔC_L,T = N T_c sin(α + i_p) (DCLT, line 24926) and its offset's moment
  ΔC_m,T = N T_c (z_cg − z_p)/c̄ (DCMT, line 24835; the thrust line's incidence does not enter it);
- the wing's lift in the slipstream's raised dynamic pressure (DATCOM 4.6.1, figure 4.6.1-27),
  ΔC_L,q = (8/π) K T_c' S_i/S C_L,W (DCLQ, line 24917), C_L,W the wing's lift on S (WING(21…));
- the zero-lift moment of the wing in the slipstream (4.1.4.1's A* cos²Λ c_m0/(A* + 2 cos Λ) on it),
  ΔC_m,q = (8/π) T_c' S_i/S c_i/c̄ C_m0,i (DCMQ, lines 24836-24857, the wing in the slipstream as it stands at
  α = 0: lines 24770-24806);
- the increment in downwash at the horizontal tail in the slipstream (DATCOM 4.6.3, figure 4.6.3-14 for one
  propeller, 4.6.3-15 for several, lines 24934-24957), which takes the tail's lift
  ΔC_L,H = −(dC_L,H/dα) Δε_p (q_H/q + Δ(q_H/q)) (DCLHE, line 24974) and its moment about the tail's quarter-MAC
  (DCMHE, line 24976).

Pure Python and numpy. Lengths [m], angles [rad] unless named [deg].
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from app.aerodynamics.charts import CLAMP, LINEAR, QUADRATIC, chart
from app.aerodynamics.downwash import table_value


def thrust_lift(engines: float, thrust: float, alpha_thrust: np.ndarray) -> np.ndarray:
    """ΔC_L,T = N T_c sin α_T at the thrust axis's angle of attack α_T = α + i_p [rad] (DCLT, line 24926)."""
    out: np.ndarray = engines * thrust * np.sin(alpha_thrust)
    return out


def thrust_moment(engines: float, thrust: float, z_cg: float, z_p: float, c_ref: float) -> float:
    """ΔC_m,T = N T_c (z_cg − z_p)/c̄ (DCMT, line 24835): the thrust at the hub's height, whatever its incidence."""
    return engines * thrust * (z_cg - z_p) / c_ref


def dynamic_pressure_lift(t_c: float, strip_area: np.ndarray, factor: np.ndarray, wing_lift: np.ndarray,
                          s_ref: float) -> np.ndarray:
    """ΔC_L,q = (8/π) K T_c' S_i/S C_L,W at each α (DCLQ, line 24917): K figure 4.6.1-27's, S_i [m²] the wing's strips
    in the slipstream, C_L,W the wing alone's lift on S."""
    out: np.ndarray = 8.0 * factor * t_c * strip_area / (math.pi * s_ref) * wing_lift
    return out


def strip_zero_lift_moment(t_c: float, area: float, aspect: float, mean_chord: float, sweep: float,
                           section_cm0: float, s_ref: float, c_ref: float) -> float:
    """ΔC_m,q (DCMQ, lines 24836-24857) of the wing in the slipstream: its area S_i [m²], aspect ratio A*, mean
    chord c_i [m] and sweep Λ [rad], the section's c_m0: C_m0,i = A* cos²Λ c_m0/(A* + 2 cos Λ) (4.1.4.1 without its
    twist term), times (8/π) T_c' S_i/S c_i/c̄."""
    if area <= 0.0:
        return 0.0
    cm0 = aspect * math.cos(sweep) ** 2 * section_cm0 / (aspect + 2.0 * math.cos(sweep))
    return 8.0 / math.pi * t_c * area / s_ref * mean_chord / c_ref * cm0


def tail_downwash_increment(engines: float, t_c: float, epsilon_deg: float, height_over_radius: float) -> float:
    """Δε_p [deg] at the tail: figure 4.6.3-14 (one propeller) or 4.6.3-15 (more) at the power-off downwash ε [deg]
    and T_c', then at the tail's height over the thrust axis z_H/R (lines 24934-24957, the program's extrapolation
    flags; figure 4.6.3-15's middle part is its table's identity line, which passes a positive parameter on)."""
    if engines == 1.0:
        step = chart("4.6.3-14A_single_downwash_parameter")(epsilon_deg, t_c, below=(CLAMP, CLAMP),
                                                            above=(QUADRATIC, QUADRATIC))
        return chart("4.6.3-14B_single_downwash_increment")(height_over_radius, step, below=(CLAMP, LINEAR),
                                                            above=(QUADRATIC, LINEAR))
    step = chart("4.6.3-15A_multi_downwash_parameter")(epsilon_deg, t_c, below=(QUADRATIC, QUADRATIC),
                                                       above=(QUADRATIC, QUADRATIC))
    return chart("4.6.3-15C_multi_downwash_increment")(height_over_radius, max(step, 0.0), below=(CLAMP, CLAMP),
                                                       above=(QUADRATIC, LINEAR))


def tail_slope(alphas_deg: Sequence[float], tail_lift: Sequence[float]) -> np.ndarray:
    """dC_L,H/dα [1/rad] of the tail's lift in the build-up at each α of ``alphas_deg`` as PRPWEF takes it (TBFUNX
    along the α schedule, line 24959, the end slopes the end points' straight line: ``downwash.table_value`` flags
    1 1)."""
    if len(alphas_deg) < 2:
        return np.zeros(len(alphas_deg))
    return np.array([table_value(a, alphas_deg, tail_lift, 1, 1)[1] for a in alphas_deg]) * 180.0 / math.pi
