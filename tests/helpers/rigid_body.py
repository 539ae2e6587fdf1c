"""An independent nonlinear six-degree-of-freedom rigid body, for checking the product's linear model.

Written from the textbook equations (Etkin & Reid, *Dynamics of Flight*, ch. 4; Stevens & Lewis, *Aircraft
Control and Simulation*, §2.5), not from ``app.dynamics``: body axes, Euler angles φ, θ (ψ is neutral), flat
Earth, constant mass. The aerodynamics are the product's documented convention (docs/conventions.md "Linear
model"): lift and drag perpendicular and parallel to the velocity's projection on the plane of symmetry at the
*perturbed* α, side force along y, rolling and yawing moments and roll and yaw rates in stability axes fixed at
α0, rates normalised by the perturbed speed, every coefficient its reference value plus derivatives times the
change of its variable. Thrust and a thrust moment are constant vectors chosen so that the reference motion is
an equilibrium.

Every function accepts complex states, so derivatives are taken by the complex step (Squire & Trapp 1998):
exact to rounding, no step-size trade-off.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

G0 = 9.80665
CArray = NDArray[np.complex128]
FArray = NDArray[np.float64]
STEP = 1e-30  # complex step


@dataclass(frozen=True)
class Airframe:
    """SI: mass [kg], body inertias [kg m²] (Ixz = ∫xz dm), S [m²], b and c [m]."""

    mass: float
    Ix: float
    Iy: float
    Iz: float
    Ixz: float
    S: float
    b: float
    c: float

    def inertia(self) -> FArray:
        return np.array([[self.Ix, 0.0, -self.Ixz], [0.0, self.Iy, 0.0], [-self.Ixz, 0.0, self.Iz]])


@dataclass(frozen=True)
class Reference:
    """The reference motion: V [m/s], ρ [kg/m³], α0 [rad], Euler θ0 and φ0 [rad], body rates [rad/s]."""

    V: float
    rho: float
    alpha: float
    theta: float
    phi: float
    rates: tuple[float, float, float]

    def state(self) -> FArray:
        u, w = self.V * math.cos(self.alpha), self.V * math.sin(self.alpha)
        return np.array([u, 0.0, w, *self.rates, self.phi, self.theta])


def steady_motion(V: float, rho: float, alpha_deg: float, gamma_deg: float = 0.0, n: float = 1.0,
                  g: float = G0) -> Reference:
    """Wings-level climb (γ, n = 1) or level coordinated turn (γ = 0, n > 1) with β = 0, body Euler angles.

    Climb: θ0 = α0 + γ, φ0 = 0, no rates. Turn: the lift (normal to the horizontal velocity, in the plane of
    symmetry) is banked by μ = arccos(1/n) and the turn rate is Ω = g·tanμ/V (Etkin & Reid §6.3). The body x axis
    lies α0 above the velocity in the plane of symmetry, so sinθ0 = sinα0·cosμ and tanφ0 = tanμ/cosα0 (spherical
    trigonometry of the two rotations), and the body rates are Ω·(−sinθ0, sinφ0 cosθ0, cosφ0 cosθ0)."""
    alpha, gamma = math.radians(alpha_deg), math.radians(gamma_deg)
    if n == 1.0:
        return Reference(V, rho, alpha, alpha + gamma, 0.0, (0.0, 0.0, 0.0))
    mu = math.acos(1.0 / n)
    omega = g * math.tan(mu) / V
    theta = math.asin(math.sin(alpha) * math.cos(mu))
    phi = math.atan2(math.tan(mu), math.cos(alpha))
    rates = (-omega * math.sin(theta), omega * math.sin(phi) * math.cos(theta), omega * math.cos(phi) * math.cos(theta))
    return Reference(V, rho, alpha, theta, phi, rates)


@dataclass(frozen=True)
class Aero:
    """Stability-axis non-dimensional derivatives (canonical names, per rad) and reference coefficients."""

    derivatives: Mapping[str, float]
    reference: Mapping[str, float] = field(default_factory=dict)


def _stab_rot(alpha0: float) -> FArray:
    """x_s = R x_b for vectors (u, v, w) or (p, q, r): rotation by α0 about y."""
    c, s = math.cos(alpha0), math.sin(alpha0)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def aero_loads(frame: Airframe, ref: Reference, aero: Aero, x: CArray, xdot: CArray) -> tuple[CArray, CArray]:
    """Body-axis aerodynamic force [N] and moment [N m] at state x (body u, v, w, p, q, r, φ, θ) and its rate."""
    u, v, w, p, q, r = x[0], x[1], x[2], x[3], x[4], x[5]
    ud, wd = xdot[0], xdot[2]
    V = np.sqrt(u * u + v * v + w * w)
    alpha = np.arctan(w / u)
    beta = np.arcsin(v / V)
    qbar = 0.5 * ref.rho * V * V
    a0 = ref.alpha
    c0, s0 = math.cos(a0), math.sin(a0)
    ps, rs = c0 * p + s0 * r, -s0 * p + c0 * r  # stability-axis rates at the fixed α0
    P0, Q0, R0 = ref.rates
    ps0, rs0 = c0 * P0 + s0 * R0, -s0 * P0 + c0 * R0
    b, c = frame.b, frame.c
    alphadot = (u * wd - w * ud) / (u * u + w * w)
    var = {
        "u": (V - ref.V) / ref.V,
        "alpha": alpha - a0,
        "beta": beta,
        "p": ps * b / (2 * V) - ps0 * b / (2 * ref.V),
        "q": q * c / (2 * V) - Q0 * c / (2 * ref.V),
        "r": rs * b / (2 * V) - rs0 * b / (2 * ref.V),
        "alphadot": alphadot * c / (2 * V),
    }
    coef: dict[str, complex] = {k: complex(aero.reference.get(k, 0.0)) for k in ("CL", "CD", "CY", "Cl", "Cm", "Cn")}
    for name, value in aero.derivatives.items():
        k, _, dv = name.partition("_")
        coef[k] = coef[k] + value * var[dv]
    S = frame.S
    X = qbar * S * (-coef["CD"] * np.cos(alpha) + coef["CL"] * np.sin(alpha))
    Z = qbar * S * (-coef["CD"] * np.sin(alpha) - coef["CL"] * np.cos(alpha))
    Y = qbar * S * coef["CY"]
    ls, m, ns = qbar * S * b * coef["Cl"], qbar * S * c * coef["Cm"], qbar * S * b * coef["Cn"]
    return np.array([X, Y, Z]), np.array([c0 * ls - s0 * ns, m, s0 * ls + c0 * ns])


class RigidBody:
    """The residual R(x, ẋ) = 0 of the nonlinear equations of motion, with thrust balancing the reference."""

    def __init__(self, frame: Airframe, ref: Reference, aero: Aero, g: float = G0):
        self.frame, self.ref, self.aero, self.g = frame, ref, aero, g
        self.inertia = frame.inertia()
        x0 = ref.state().astype(complex)
        F, M = aero_loads(frame, ref, aero, x0, np.zeros(8, complex))
        vel, om = x0[:3], x0[3:6]
        self.thrust = (frame.mass * np.cross(om, vel) - F - frame.mass * self._gravity(x0)).real
        self.thrust_moment = (np.cross(om, self.inertia @ om) - M).real

    def _gravity(self, x: CArray) -> CArray:
        phi, theta = x[6], x[7]
        return self.g * np.array([-np.sin(theta), np.cos(theta) * np.sin(phi), np.cos(theta) * np.cos(phi)])

    def residual(self, x: CArray, xdot: CArray) -> CArray:
        m, J = self.frame.mass, self.inertia
        vel, om = x[:3], x[3:6]
        phi, theta = x[6], x[7]
        p, q, r = om[0], om[1], om[2]
        F, M = aero_loads(self.frame, self.ref, self.aero, x, xdot)
        out = np.empty(8, complex)
        out[:3] = m * (xdot[:3] + np.cross(om, vel)) - F - self.thrust - m * self._gravity(x)
        out[3:6] = J @ xdot[3:6] + np.cross(om, J @ om) - M - self.thrust_moment
        out[6] = xdot[6] - (p + np.tan(theta) * (q * np.sin(phi) + r * np.cos(phi)))
        out[7] = xdot[7] - (q * np.cos(phi) - r * np.sin(phi))
        return out

    def linearise(self) -> FArray:
        """ẋ = A x about the reference: A = −(∂R/∂ẋ)⁻¹ ∂R/∂x, both Jacobians by the complex step."""
        x0 = self.ref.state().astype(complex)
        xd0 = np.zeros(8, complex)
        assert np.max(np.abs(self.residual(x0, xd0))) < 1e-6 * self.frame.mass * self.g  # an equilibrium
        Rx, Rxd = np.empty((8, 8)), np.empty((8, 8))
        for j in range(8):
            e = np.zeros(8, complex)
            e[j] = 1j * STEP
            Rx[:, j] = self.residual(x0 + e, xd0).imag / STEP
            Rxd[:, j] = self.residual(x0, xd0 + e).imag / STEP
        return np.asarray(-np.linalg.solve(Rxd, Rx), dtype=np.float64)


def load_jacobians(frame: Airframe, ref: Reference, aero: Aero) -> tuple[FArray, FArray]:
    """∂(F, M)/∂(u, v, w, p, q, r) [6×6] and ∂(F, M)/∂(u̇, v̇, ẇ) [6×3] of the aerodynamic loads, body axes."""
    x0 = ref.state().astype(complex)
    xd0 = np.zeros(8, complex)
    Js, Jd = np.empty((6, 6)), np.empty((6, 3))
    for j in range(6):
        e = np.zeros(8, complex)
        e[j] = 1j * STEP
        F, M = aero_loads(frame, ref, aero, x0 + e, xd0)
        Js[:, j] = np.concatenate([F, M]).imag / STEP
    for j in range(3):
        e = np.zeros(8, complex)
        e[j] = 1j * STEP
        F, M = aero_loads(frame, ref, aero, x0, xd0 + e)
        Jd[:, j] = np.concatenate([F, M]).imag / STEP
    return Js, Jd


_ROWS = "XYZLMN"
_COLS = ("u", "v", "w", "p", "q", "r")
_DCOLS = ("udot", "vdot", "wdot")


def dimensional(frame: Airframe, ref: Reference, aero: Aero, axes: str, primed: bool) -> tuple[dict[str, float], Airframe]:
    """The aerodynamic loads' dimensional derivatives in body or stability axes at α0 (per unit mass for X, Y, Z,
    per unit inertia of those axes for L, M, N; Etkin & Reid §4.4), and the airframe with those axes' inertia.

    Every non-zero Jacobian entry is named (X_u → "Xu", N_v → "Nv", M_ẇ → "Mwdot"); an entry that is not zero
    and has no name would be a model the product cannot take, and raises."""
    Js, Jd = load_jacobians(frame, ref, aero)
    J = frame.inertia()
    if axes == "stability":
        R = _stab_rot(ref.alpha)
        B = np.zeros((6, 6))
        B[:3, :3] = B[3:, 3:] = R
        Js, Jd = B @ Js @ B.T, B @ Jd @ R.T
        J = R @ J @ R.T
    ix, iy, iz, ixz = float(J[0, 0]), float(J[1, 1]), float(J[2, 2]), float(-J[0, 2])
    out: dict[str, float] = {}
    scale = [frame.mass] * 3 + [ix, iy, iz]
    for i, row in enumerate(_ROWS):
        for j, col in enumerate(_COLS):
            out[row + col] = float(Js[i, j]) / scale[i]
        for j, col in enumerate(_DCOLS):
            out[row + col] = float(Jd[i, j]) / scale[i]
    if primed:  # L' = (L + (Ixz/Ix)N)/(1 − Ixz²/(Ix Iz)), N' likewise (Etkin & Reid eq. 4.10,2)
        den = 1.0 - ixz * ixz / (ix * iz)
        for var in (*_COLS, *_DCOLS):
            lv, nv = out["L" + var], out["N" + var]
            out["L" + var] = (lv + ixz / ix * nv) / den
            out["N" + var] = (nv + ixz / iz * lv) / den
    named = {k: v for k, v in out.items() if k in DIMENSIONAL}
    scale_of = max(abs(v) for v in out.values())
    stray = {k: v for k, v in out.items() if k not in DIMENSIONAL and abs(v) > 1e-12 * scale_of}
    if stray:
        raise ValueError(f"derivatives without a dimensional name: {stray}")
    rotated = Airframe(frame.mass, ix, iy, iz, ixz, frame.S, frame.b, frame.c)
    return {k: v for k, v in named.items() if v != 0.0}, rotated


DIMENSIONAL = frozenset({
    "Xu", "Xw", "Xq", "Xudot", "Xwdot", "Zu", "Zw", "Zudot", "Zwdot", "Zq",
    "Mu", "Mw", "Mudot", "Mwdot", "Mq", "Mp", "Mr",
    "Yv", "Yp", "Yr", "Yu", "Yw", "Lv", "Lp", "Lr", "Lq", "Lu", "Lw", "Nv", "Np", "Nr", "Nq", "Nu", "Nw",
})

# Length dimension of each dimensional derivative in SI (m^k): what a US-unit value is multiplied by ft^k for.
LENGTH_POWER = {"Xq": 1, "Zq": 1, "Yp": 1, "Yr": 1, "Mu": -1, "Mw": -1, "Mudot": -1, "Mwdot": -1,
                "Lv": -1, "Nv": -1, "Lu": -1, "Lw": -1, "Nu": -1, "Nw": -1}


def stability_to_body_nd(derivs: Mapping[str, float], alpha0: float) -> dict[str, float]:
    """Non-dimensional stability-axis derivatives rotated to body axes: the (Cl, Cn) rows and (p, r) columns by
    the transpose of the α0 rotation (Etkin & Reid §4.5). Reference moments rotate the same way."""
    c, s = math.cos(alpha0), math.sin(alpha0)
    rot = {("l", "l"): c, ("l", "n"): -s, ("n", "l"): s, ("n", "n"): c}  # body row ← stability rows
    out: dict[str, float] = {}
    for name, value in derivs.items():
        k, sep, var = name.partition("_")
        rows = [(k, 1.0)] if k not in ("Cl", "Cn") else [
            ("C" + tgt, rot[(tgt, k[1])]) for tgt in ("l", "n")]
        cols = [(var, 1.0)] if var not in ("p", "r") else [(tgt, rot[("l" if tgt == "p" else "n", "l" if var == "p" else "n")])
                                                          for tgt in ("p", "r")]
        for rk, rw in rows:
            for cv, cw in cols:
                key = rk + (sep + cv if sep else "")
                out[key] = out.get(key, 0.0) + rw * cw * value
    return out
