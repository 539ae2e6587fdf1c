"""Forced-oscillation time histories synthesised from known derivatives and the rig kinematics (shared by the
reduction tests of the core and of the API)."""

from __future__ import annotations

import math

import numpy as np

D = math.pi / 180


def synthesise(axis: str, alpha0_deg: float, parts: dict[str, float], k: float, amp_deg: float = 1.0, f: float = 3.0,
               cycles: int = 6, n_per_cycle: int = 200, noise: float = 0.0, seed: int = 0) -> tuple:
    """Coefficients from the underlying derivatives and the kinematics of a body-axis oscillation at α0:
    pitch: Δα = θ, q̂ = k·θ̇/ω; yaw: β = −ψ cos α0, r̂ = k·ψ̇/ω; roll: β = φ sin α0, p̂ = k·φ̇/ω (β̇ likewise)."""
    rng = np.random.default_rng(seed)
    w = 2 * math.pi * f
    t = np.arange(cycles * n_per_cycle) / (n_per_cycle * f)
    A = amp_deg * D
    ang = A * np.sin(w * t)
    rate_hat = k * A * np.cos(w * t)  # non-dimensional rate
    acc_hat = -(k**2) * A * np.sin(w * t)  # q̇·(ℓ/2V)²
    a0 = alpha0_deg * D
    g = parts.get
    out: dict[str, np.ndarray] = {}
    if axis == "pitch":
        out["Cm"] = 0.01 + g("Cm_alpha", 0) * ang + (g("Cm_q", 0) + g("Cm_alphadot", 0)) * rate_hat + g("Cm_qdot", 0) * acc_hat
        out["Cl"] = g("Cl_alpha", 0) * ang + (g("Cl_q", 0) + g("Cl_alphadot", 0)) * rate_hat
        out["Cn"] = g("Cn_alpha", 0) * ang + (g("Cn_q", 0) + g("Cn_alphadot", 0)) * rate_hat
    elif axis == "yaw":
        beta, betadot = -ang * math.cos(a0), -rate_hat * math.cos(a0)
        for c in ("Cn", "Cm", "Cl"):
            out[c] = g(f"{c}_beta", 0) * beta + g(f"{c}_r", 0) * rate_hat + g(f"{c}_betadot", 0) * betadot
    else:
        beta, betadot = ang * math.sin(a0), rate_hat * math.sin(a0)
        for c in ("Cl", "Cm", "Cn"):
            out[c] = g(f"{c}_beta", 0) * beta + g(f"{c}_p", 0) * rate_hat + g(f"{c}_betadot", 0) * betadot
    if noise:
        out = {c: v + rng.normal(0, noise, len(t)) for c, v in out.items()}
    return t, ang, out


PARTS = {"Cm_alpha": -0.4, "Cm_q": -8.0, "Cm_alphadot": -2.0, "Cm_qdot": -0.5, "Cl_alpha": 0.05, "Cl_q": 0.6, "Cl_alphadot": 0.2,
         "Cn_alpha": -0.03, "Cn_q": -0.4, "Cn_alphadot": 0.1, "Cn_beta": 0.12, "Cn_r": -0.3, "Cn_betadot": 0.05, "Cm_beta": 0.02,
         "Cm_r": 0.5, "Cm_betadot": -0.1, "Cl_beta": -0.09, "Cl_r": 0.15, "Cl_betadot": 0.04, "Cl_p": -0.45, "Cm_p": 0.3,
         "Cn_p": -0.06}


def run_csv(axis: str, alpha0: float, degrees: bool = True, drop: int = 0, extra: str = "",
            cols: tuple[str, ...] | None = None, noise: float = 0.0) -> bytes:
    """One oscillation run as the CSV a rig writes: time, the angle [deg or rad] and the coefficients."""
    t, ang, coefs = synthesise(axis, alpha0, PARTS, 0.06, noise=noise)
    col = {"pitch": "theta", "yaw": "psi", "roll": "phi"}[axis]
    names = list(cols or coefs)
    a = np.degrees(ang) if degrees else ang
    n = len(t) - drop
    lines = [extra + ",".join(["time", col, *names])] if not extra else [extra, ",".join(["time", col, *names])]
    lines += [",".join(repr(float(x)) for x in (t[i], a[i], *[coefs[c][i] for c in names])) for i in range(n)]
    return ("\n".join(lines) + "\n").encode()
