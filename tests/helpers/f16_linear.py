"""An independent linearisation of the NASA F-16 aerodynamic model (seed_data/real/F16_aero.dml), for checking
the store's analysis of the seeded F-16.

The aerodynamics are the DAVE-ML file itself, evaluated directly by the S-119 evaluator (its total body-axis
outputs cx, cy, cz, cl, cm, cn at the state's V, α, β, p, q, r and the trim elevator), not the stored tables.
The rigid body is the textbook flat-Earth six-degree-of-freedom one in body axes [Stevens & Lewis, *Aircraft
Control and Simulation*, §2.5 and §3.6]: m(v̇ + ω × v) = F, J ω̇ + ω × Jω = M, φ̇ = p + tanθ (q sinφ + r cosφ),
θ̇ = q cosφ − r sinφ; ρ constant; thrust a constant body-axis vector that balances the trimmed reference.
The trim (level flight, β = 0, rates zero) solves C_L(α, δe) = W/(q̄S) and C_m(α, δe) = 0 with
C_L = −C_Z cos α + C_X sin α; the linear model is the central-difference Jacobian of ẋ = f(x) there
(x = u, v, w, p, q, r, φ, θ). The tables are piecewise linear, so a small step gives the slope of the interval
the reference lies in (and, on a breakpoint such as β = 0, the mean of the two sides).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import fsolve

from app.formats import daveml
from app.formats.daveml_eval import Evaluator

FT = 0.3048  # [m]
G0 = 9.80665  # [m/s²]
DML = Path(__file__).resolve().parents[2] / "seed_data" / "real" / "F16_aero.dml"


def isa(h: float) -> tuple[float, float]:
    """ISA troposphere (ICAO 1993): density [kg/m³] and speed of sound [m/s] at geopotential height h [m]."""
    t = 288.15 - 0.0065 * h
    p = 101325.0 * (t / 288.15) ** (G0 / (0.0065 * 287.05287))
    return p / (287.05287 * t), math.sqrt(1.4 * 287.05287 * t)


@dataclass(frozen=True)
class Vehicle:
    """Mass [kg], body inertias [kg m²] (Ixz = ∫xz dm); S [m²], b, c̄ [m] from the DAVE-ML file."""

    mass: float
    Ix: float
    Iy: float
    Iz: float
    Ixz: float
    S: float = 300.0 * FT**2
    b: float = 30.0 * FT
    c: float = 11.32 * FT


class F16:
    def __init__(self, vehicle: Vehicle, mach: float, altitude: float) -> None:
        self.ev = Evaluator(daveml.parse(DML.read_bytes()))
        self.k = vehicle
        self.rho, a = isa(altitude)
        self.V = mach * a
        self.J = np.array([[vehicle.Ix, 0.0, -vehicle.Ixz], [0.0, vehicle.Iy, 0.0], [-vehicle.Ixz, 0.0, vehicle.Iz]])
        self.qbar = 0.5 * self.rho * self.V**2
        self.cl_required = vehicle.mass * G0 / (self.qbar * vehicle.S)
        self.alpha, self.de = self._trim()
        self.thrust = np.zeros(3)
        self.thrust = -self._forces(self.reference())

    def coefficients(self, V: float, alpha_deg: float, beta_deg: float, p: float, q: float, r: float,
                     de: float) -> dict[str, float]:
        out = self.ev.run({"vt": V / FT, "alpha": alpha_deg, "beta": beta_deg, "p": p, "q": q, "r": r,
                           "el": de, "ail": 0.0, "rdr": 0.0})
        return {k: out(k) for k in ("cx", "cy", "cz", "cl", "cm", "cn")}

    def _trim(self) -> tuple[float, float]:
        def residual(z: NDArray[np.float64]) -> list[float]:
            a, de = float(z[0]), float(z[1])
            c = self.coefficients(self.V, a, 0.0, 0.0, 0.0, 0.0, de)
            ar = math.radians(a)
            cl = -c["cz"] * math.cos(ar) + c["cx"] * math.sin(ar)
            return [cl - self.cl_required, c["cm"]]

        sol, _info, ok, msg = fsolve(residual, [8.0, 0.0], full_output=True, xtol=1e-12)
        assert ok == 1, msg
        return float(sol[0]), float(sol[1])

    def reference(self) -> NDArray[np.float64]:
        a = math.radians(self.alpha)
        return np.array([self.V * math.cos(a), 0.0, self.V * math.sin(a), 0.0, 0.0, 0.0, 0.0, a])

    def _loads(self, x: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        u, v, w, p, q, r = x[:6]
        V = math.sqrt(u * u + v * v + w * w)
        c = self.coefficients(V, math.degrees(math.atan2(w, u)), math.degrees(math.asin(v / V)), p, q, r, self.de)
        qs = 0.5 * self.rho * V * V * self.k.S
        force = qs * np.array([c["cx"], c["cy"], c["cz"]])
        moment = qs * np.array([self.k.b * c["cl"], self.k.c * c["cm"], self.k.b * c["cn"]])
        return force, moment

    def _forces(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        phi, theta = x[6], x[7]
        gravity = self.k.mass * G0 * np.array([-math.sin(theta), math.sin(phi) * math.cos(theta),
                                               math.cos(phi) * math.cos(theta)])
        return self._loads(x)[0] + gravity + self.thrust

    def f(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        vel, omega = x[:3], x[3:6]
        phi, theta = x[6], x[7]
        p, q, r = omega
        accel = self._forces(x) / self.k.mass - np.cross(omega, vel)
        moment = self._loads(x)[1]
        omega_dot = np.linalg.solve(self.J, moment - np.cross(omega, self.J @ omega))
        phi_dot = p + math.tan(theta) * (q * math.sin(phi) + r * math.cos(phi))
        theta_dot = q * math.cos(phi) - r * math.sin(phi)
        return np.concatenate([accel, omega_dot, [phi_dot, theta_dot]])

    def jacobian(self) -> NDArray[np.float64]:
        x0 = self.reference()
        steps = np.array([1e-4, 1e-4, 1e-4, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6])
        cols = []
        for i, h in enumerate(steps):
            e = np.zeros(8)
            e[i] = h
            cols.append((self.f(x0 + e) - self.f(x0 - e)) / (2.0 * h))
        return np.array(cols).T

    def eigenvalues(self) -> NDArray[np.complex128]:
        return np.linalg.eigvals(self.jacobian())
