"""The reference motion in a linear model's axes: the attitude and rates of level flight, a climb or a level
coordinated turn (docs/conventions.md, Reference motion), the trim point ``app.dynamics.model`` linearises about.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.dynamics.inputs import FlightCondition, ModelError, ReferenceMotion


@dataclass(frozen=True)
class TrimState:
    """Reference motion in the model's axes: α0, Θ0, Φ0 [rad], velocities [m/s], rates [rad/s]."""

    alpha: float
    theta: float
    phi: float
    U0: float
    V0: float
    W0: float
    P0: float
    Q0: float
    R0: float
    turn_rate: float
    qbar: float
    CL: float
    CD: float


def trim_state(motion: ReferenceMotion, cond: FlightCondition, frame_alpha: float, cl: float, cd: float,
               qbar: float) -> TrimState:
    """Reference attitude and rates of level flight, a climb or a level coordinated turn, for a model frame at
    ``frame_alpha`` [rad] from the velocity (α0 for body axes, 0 for stability axes); docs/conventions.md
    "Reference motion".

    The flight path is banked by μ = arccos(1/n) about the velocity (lift normal to the path carries n·W) and
    turns at Ω = g·tanμ/V about the vertical; its axes have Euler angles (γ, μ). The model frame is those axes
    rotated by ``frame_alpha`` about y, so its Euler angles come from the direction cosines and its rates are
    Ω times the vertical expressed in it. With β0 = 0 this is coordinated at every α0 (no side force), and one
    motion whichever frame the model uses; at α0 = 0 it is the body-axis Φ0 = arccos(1/n) of the AEDC missile
    sensitivity report (docs/references.md).
    """
    n = motion.load_factor
    gamma = math.radians(motion.gamma_deg)
    if n < 1.0:
        raise ModelError("motion.load_factor", f"a steady level turn needs n >= 1, got {n}")
    if n > 1.0 and gamma != 0.0:
        raise ModelError("motion.gamma_deg", "a climbing turn is not modelled; give gamma_deg = 0 with load_factor > 1")
    mu = math.acos(1.0 / n)
    turn_rate = cond.g * math.tan(mu) / cond.V
    cg, sg, cm, sm = math.cos(gamma), math.sin(gamma), math.cos(mu), math.sin(mu)
    path = np.array([[cg, 0.0, -sg], [sm * sg, cm, sm * cg], [cm * sg, -sm, cm * cg]])  # Earth → path axes, (θ, φ) = (γ, μ)
    ca, sa = math.cos(frame_alpha), math.sin(frame_alpha)
    dcm = np.array([[ca, 0.0, -sa], [0.0, 1.0, 0.0], [sa, 0.0, ca]]) @ path  # Earth → model frame
    theta = -math.asin(max(-1.0, min(1.0, float(dcm[0, 2]))))
    phi = math.atan2(float(dcm[1, 2]), float(dcm[2, 2]))
    p0, q0, r0 = (turn_rate * float(x) for x in dcm[:, 2])  # Ω about the vertical, in the model frame
    return TrimState(
        alpha=frame_alpha, theta=theta, phi=phi,
        U0=cond.V * ca, V0=0.0, W0=cond.V * sa,
        P0=p0, Q0=q0, R0=r0, turn_rate=turn_rate, qbar=qbar, CL=cl, CD=cd,
    )
