"""Time responses of the linear model (AEDC missile sensitivity Figs 9b-43b): exact zero-order-hold discretisation.

x[k+1] = Φ·x[k] + Γ·u[k] with [Φ Γ; 0 I] = expm([A B; 0 0]·Δt), exact for inputs that are constant over
each step (doublets, steps and pulses whose switching times fall on the grid).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import linalg

from app.dynamics.model import CONTROLS, STATES, LinearModel

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Input:
    """``shape``: doublet (+a for ``width``, −a for ``width``), step, pulse (a for ``width``) or none.
    ``control``: de | da | dr; ``amplitude`` [rad]; ``width`` [s]; ``start`` [s]."""

    control: str = "de"
    shape: str = "doublet"
    amplitude: float = math.radians(1.0)
    width: float = 0.5
    start: float = 0.0

    def signal(self, t: Array) -> Array:
        s = t - self.start
        a = self.amplitude
        if self.shape == "doublet":
            return np.where((s >= 0) & (s < self.width), a, np.where((s >= self.width) & (s < 2 * self.width), -a, 0.0))
        if self.shape == "pulse":
            return np.where((s >= 0) & (s < self.width), a, 0.0)
        if self.shape == "step":
            return np.where(s >= 0, a, 0.0)
        if self.shape == "none":
            return np.zeros_like(t)
        raise ValueError(f"unknown input shape {self.shape!r}")


@dataclass(frozen=True, eq=False)
class TimeResponse:
    t: Array
    x: Array  # (n, 8) state perturbations, SI
    u: Array  # (n, 3) control inputs [rad]
    alpha: Array  # Δα [rad]
    beta: Array  # Δβ [rad]


def discretise(A: Array, B: Array, dt: float) -> tuple[Array, Array]:
    n, m = B.shape
    M = np.zeros((n + m, n + m))
    M[:n, :n] = A
    M[:n, n:] = B
    eM = linalg.expm(M * dt)
    return eM[:n, :n], eM[:n, n:]


def simulate(model: LinearModel, duration: float, dt: float, inp: Input | None = None,
             x0: Mapping[str, float] | Array | None = None) -> TimeResponse:
    """Response over ``duration`` [s] at step ``dt`` [s] to ``inp`` and/or an initial perturbation ``x0``."""
    steps = round(duration / dt)
    t: Array = np.arange(steps + 1, dtype=np.float64) * dt
    u = np.zeros((steps + 1, len(CONTROLS)))
    if inp is not None:
        if inp.control not in CONTROLS:
            raise ValueError(f"control must be one of {', '.join(CONTROLS)}")
        # sample at mid-step so each step holds the value the input has over that whole step
        u[:, CONTROLS.index(inp.control)] = inp.signal(t + 0.5 * dt)
    x = np.zeros((steps + 1, len(STATES)))
    if x0 is not None:
        x[0] = np.array([x0.get(s, 0.0) for s in STATES]) if isinstance(x0, Mapping) else np.asarray(x0, dtype=float)
    Phi, Gam = discretise(model.A, model.B, dt)
    for k in range(steps):
        x[k + 1] = Phi @ x[k] + Gam @ u[k]
    tr = model.trim
    V = model.V
    alpha = (tr.U0 * x[:, 2] - tr.W0 * x[:, 0]) / V**2  # Δα = (U0 w − W0 u)/V²
    beta = x[:, 1] / V  # Δβ = v/V
    return TimeResponse(t, x, u, alpha, beta)
