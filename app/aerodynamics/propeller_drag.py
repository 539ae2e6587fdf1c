"""The drag's change with propeller power (DATCOM 4.6.4), as Digital DATCOM's PRPWEF adds it to C_D (datcom.f lines
24807-24833, 24869-24870, 24988-24998; POWER(1…20)), T_c' = S T_c/(8 R²):

ΔC_D = ΔC_D0,s + C_DL (R − 1), the slipstream's skin friction on the wing it washes
ΔC_D0,s = (8 T_c'/(π S)) C_f S_i (DCD0S, line 24817: twin propellers; S_i the strips where the slipstream stands at
α = 0, C_f the wing's flat-plate skin friction of 4.1.5.1 without its form factor or R_LS, the outboard panel's where
the propeller sits outboard of the break, lines 24818-24819), and the wing's drag due to lift C_DL (CDRAG's, D(36…), with the
lift times K_W(B) on a body and 4.1.5.2's twist terms) scaled by

R = (C_L,WW/C_L,W)² (1 + π A ε̄/C_L,WW) + K ((b/2)/R_p C_L,P/C_L,W)²  (CDLRAT, lines 24993-24994),

C_L,W the wing's lift (WING(21…)), C_L,WW = C_L,W + ΔC_L,q with the slipstream's dynamic pressure's lift, ε̄ the
propellers' downwash averaged over the span, (ε̄/ε_p) figure 4.6.4-13B at N R_p/b and T_c' times ε_p = (dε_p/dα_p) α_p
(line 24870), K figure 4.6.4-13A's at T_c' (line 24825), C_L,P = N (T_c sin α_T + (C_Nα)_p α_p π R_p²/S cos α_T)
the propellers' lift (its normal force without the inflow factor: lines 24869, 24990); R = 0 where C_L,W = 0
(line 24996).

R divides by C_L,W: where the wing's lift is near zero and C_DL is not (a twisted wing's drag due to lift at zero
lift), the term is ill-conditioned and spikes (0.13 of C_D on the Seneca II at α = −6°, C_L,W = −0.009).

Pure Python and numpy. Lengths [m], angles [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.aerodynamics.charts import CLAMP, QUADRATIC, chart


@dataclass(frozen=True)
class DragInputs:
    """What the term takes at each α: the propellers' number N, thrust coefficient T_c (each, on q S), radius R_p
    [m], (C_Nα)_p [1/rad], T_c', dε_p/dα_p, the thrust axis's angle of attack α_T and the propeller's α_p [rad]; the
    wing's aspect ratio and semispan b/2 [m], its lift C_L,W, the slipstream's ΔC_L,q on it and its drag due to lift
    C_DL (on S); S [m²], and C_f S_i [m²] of the strips in the slipstream."""

    engines: float
    thrust: float
    radius: float
    normal_force: float
    t_c: float
    downwash: float
    alpha_thrust: np.ndarray
    alpha_p: np.ndarray
    aspect: float
    semispan: float
    wing_lift: np.ndarray
    lift_q: np.ndarray
    lift_drag: np.ndarray
    s_ref: float
    friction_area: float


def drag_change(d: DragInputs) -> np.ndarray:
    """ΔC_D of the propellers at each α (the module's formula)."""
    friction = 8.0 * d.t_c / (math.pi * d.s_ref) * d.friction_area  # DCD0S
    factor = chart("4.6.4-13A_propeller_drag_factor")(d.t_c, below=(CLAMP,), above=(QUADRATIC,))
    ratio = chart("4.6.4-13B_average_downwash")(d.engines * d.radius / (2.0 * d.semispan), d.t_c,
                                                below=(QUADRATIC, QUADRATIC), above=(CLAMP, QUADRATIC))
    eps_bar = ratio * d.downwash * d.alpha_p
    normal = d.normal_force * d.alpha_p * math.pi * d.radius ** 2 / d.s_ref
    lift_p = d.engines * (d.thrust * np.sin(d.alpha_thrust) + normal * np.cos(d.alpha_thrust))
    out = []
    for cl_w, dcl, cd_l, eps, cl_p in zip(d.wing_lift, d.lift_q, d.lift_drag, eps_bar, lift_p, strict=True):
        if cl_w == 0.0:
            scale = 0.0
        else:
            cl_ww = cl_w + dcl
            scale = (cl_ww / cl_w) ** 2 * (1.0 + math.pi * d.aspect * eps / cl_ww) \
                + factor * (d.semispan / d.radius * cl_p / cl_w) ** 2
        out.append(friction + cd_l * (scale - 1.0))
    return np.asarray(out)


def drag_note(engines: float, thrust: float, given: bool) -> str:
    """The propeller power note's words on the drag's change (``given``: estimated)."""
    if given:
        return ("; and in CD, CD_alpha the drag's change (4.6.4: the slipstream's skin friction on the wing, none on "
                "strips outboard of a straight-tapered wing's break, whose C_f the program leaves unset; the wing's "
                "drag due to lift scaled by PRPWEF's ratio, which divides by the wing's lift and is ill-conditioned "
                "where that lift is near zero and its drag due to lift is not)")
    why = ("of a single propeller, the slipstream's skin friction on the body and tails is not implemented"
           if engines != 2.0 else "the wing's drag due to lift along alpha, which it scales, is not at hand")
    return (f"; the drag's change (4.6.4) is not estimated ({why}), so CD and CD_alpha are not given" if thrust
            else f"; the drag's change (4.6.4) is left out ({why}): CD and CD_alpha are the power-off polar")
