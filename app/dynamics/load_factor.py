"""n/α [g/rad], the steady normal load factor per angle of attack that MIL-F-8785C §3.2.2.1.1 (Figures 1-3)
plots the short-period frequency against (docs/conventions.md, Flying-qualities thresholds).

By the specification's definition n/α is the change in normal acceleration, in g, per unit change in angle of
attack at constant speed. The lift a change Δα adds at constant q̄ is q̄·S·C_Lα·Δα, and Δn = ΔL/W, so

    n/α = q̄·S·C_Lα / W                         (non-dimensional derivatives; C_D ≪ C_Lα is left out)

and from dimensional derivatives, where a change Δα at constant V is Δw = V·Δα in stability axes and the force
per unit mass is Z_w·Δw,

    n/α = −V·Z_w / g = V / (g·T_θ2),  1/T_θ2 = −Z_w   (Z_w in stability axes)

the second form the short-period approximation of the pitch-attitude numerator zero 1/T_θ2 (docs/conventions.md,
Flying-qualities thresholds). Where neither C_Lα (nor the body-axis C_Nα, −C_Zα) nor Z_w is known, or n/α is not
positive, there is nothing to plot ω_n against: ``value`` is None and ``basis`` says why.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from app.dynamics.axes import AxisSystem


@dataclass(frozen=True)
class LoadPerAlpha:
    """n/α [g/rad] and how it was had (``basis``); ``value`` None where it could not be, ``basis`` saying why."""

    value: float | None
    basis: str


def _positive(value: float, basis: str, name: str) -> LoadPerAlpha:
    if not (math.isfinite(value) and value > 0.0):
        return LoadPerAlpha(None, f"{name} gives n/α = {value:.3g} g/rad, not a positive load factor per angle of "
                                  "attack")
    return LoadPerAlpha(value, basis)


def from_lift_slope(qbar: float, area: float, weight: float, derivatives: Mapping[str, float]) -> LoadPerAlpha:
    """n/α = q̄·S·C_Lα/W [g/rad] from q̄ [Pa], S [m²], W [N] and the non-dimensional derivatives [per rad] the
    model uses: C_Lα, else the body-axis normal-force slope C_Nα or −C_Zα (equal to C_Lα to first order in α0)."""
    for name, sign, label in (("CL_alpha", 1.0, "C_Lα"), ("CN_alpha", 1.0, "C_Nα"), ("CZ_alpha", -1.0, "−C_Zα")):
        if name in derivatives:
            slope = sign * float(derivatives[name])
            return _positive(qbar * area * slope / weight, f"q̄SC_Lα/W with {label} = {slope:.4g} /rad", label)
    return LoadPerAlpha(None, "the model has no C_Lα (nor C_Nα, C_Zα) to form n/α = q̄SC_Lα/W")


def from_heave_damping(speed: float, g: float, dimensional: Mapping[str, float], axes: AxisSystem,
                       alpha0: float) -> LoadPerAlpha:
    """n/α = −V·Z_w/g [g/rad] from V [m/s], g [m/s²] and dimensional derivatives [1/s] in ``axes`` at α0 [rad].

    Body-axis Z_w is first expressed in stability axes: with u = u_s cosα0 − w_s sinα0, w = u_s sinα0 + w_s cosα0
    and Z_s = Z cosα0 − X sinα0, Z_w,s = X_u sin²α0 − (X_w + Z_u) sinα0 cosα0 + Z_w cos²α0 (docs/conventions.md,
    Body and stability axes)."""
    if "Zw" not in dimensional:
        return LoadPerAlpha(None, "the model has no Z_w to form n/α = −VZ_w/g")
    zw = float(dimensional["Zw"])
    how = "−VZ_w/g = V/(gT_θ2)"
    if axes == "body" and alpha0 != 0.0:
        s, c = math.sin(alpha0), math.cos(alpha0)
        d = {k: float(dimensional.get(k, 0.0)) for k in ("Xu", "Xw", "Zu")}
        zw = d["Xu"] * s * s - (d["Xw"] + d["Zu"]) * s * c + zw * c * c
        how += f", Z_w rotated from body axes at α0 = {math.degrees(alpha0):.3g} deg"
    return _positive(-speed * zw / g, f"{how}, Z_w = {zw:.4g} 1/s", "Z_w")
