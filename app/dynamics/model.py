"""The linearised rigid-body model about a reference motion (docs/conventions.md, Linear model).

States ``x = [u, v, w, p, q, r, φ, θ]`` in body axes [m/s, rad/s, rad]; ψ and position are neutral
and left out. Equations are assembled in the implicit form ``E·ẋ = F·x + G·δ`` (α̇ and β̇ terms put
u̇, v̇, ẇ on the right-hand side) and solved as ``A = E⁻¹F``, never by dropping those terms.
Controls ``δ = [δe, δa, δr]`` [rad] (pitch, roll and yaw control of a missile).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from app.dynamics.axes import AxisSystem, split_name, stability_to_body
from app.dynamics.inputs import (
    DIMENSIONAL_NAMES,
    ESSENTIAL_DERIVATIVES,
    Aerodynamics,
    DimensionalDerivatives,
    FlightCondition,
    MassProperties,
    ModelError,
    ReferenceGeometry,
    ReferenceMotion,
)
from app.dynamics.motion import TrimState, trim_state

STATES = ("u", "v", "w", "p", "q", "r", "phi", "theta")
CONTROLS = ("de", "da", "dr")
LONGITUDINAL = (0, 2, 4, 7)  # u, w, q, θ
MAX_RATE = 1e12  # [1/s] a state-matrix entry beyond this is no vehicle (and would overflow a quartic's coefficients)
LATERAL = (1, 3, 5, 6)  # v, p, r, φ

# Aerodynamic variables the coefficient increments are linear in (docs/conventions.md, Non-dimensional derivatives).
_AERO_VARS = ("u", "alpha", "beta", "p", "q", "r", "alphadot", "betadot")
_ROWS = ("CX", "CY", "CZ", "Cl", "Cm", "Cn")  # body-axis force and moment coefficients

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class LinearModel:
    """``E·ẋ = F·x + G·δ`` and its explicit form ``ẋ = A·x + B·δ``; ``axes`` of the states."""

    states: tuple[str, ...]
    controls: tuple[str, ...]
    E: Array
    F: Array
    G: Array
    A: Array
    B: Array
    V: float
    trim: TrimState
    axes: AxisSystem
    used: Mapping[str, float]
    assumed_zero: tuple[str, ...]
    not_used: tuple[str, ...]


def _check_positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0.0):
        raise ModelError(name, f"must be a positive finite number, got {value}")


def _check_inputs(mass: MassProperties, cond: FlightCondition) -> None:
    _check_positive("mass.mass", mass.mass)
    for nm in ("Ix", "Iy", "Iz"):
        _check_positive(f"mass.{nm}", getattr(mass, nm))
    if not math.isfinite(mass.Ixz) or mass.Ixz**2 >= mass.Ix * mass.Iz:
        raise ModelError("mass.Ixz", f"Ixz² must be below Ix·Iz, got Ixz = {mass.Ixz}")
    _check_positive("condition.V", cond.V)
    _check_positive("condition.rho", cond.rho)


def _assemble(mass: MassProperties, trim: TrimState, g: float, fa: Array, ea: Array, ga: Array) -> tuple[Array, Array, Array]:
    """Rigid-body terms of docs/conventions.md, Linear model around the aerodynamic Jacobians.

    ``fa`` (6×8): ΔX, ΔY, ΔZ [N], ΔL, ΔM, ΔN [N·m] per unit state; ``ea`` (6×3): per unit u̇, v̇, ẇ;
    ``ga`` (6×3): per unit control [rad]. Inertias are those of the model's axes.
    """
    m, ix, iy, iz, ixz = mass.mass, mass.Ix, mass.Iy, mass.Iz, mass.Ixz
    u0, v0, w0, p0, q0, r0 = trim.U0, trim.V0, trim.W0, trim.P0, trim.Q0, trim.R0
    th, ph = trim.theta, trim.phi
    E = np.zeros((8, 8))
    E[0, 0] = E[1, 1] = E[2, 2] = m
    E[3:6, 3:6] = [[ix, 0.0, -ixz], [0.0, iy, 0.0], [-ixz, 0.0, iz]]
    E[6, 6] = E[7, 7] = 1.0
    E[:6, :3] -= ea
    F = np.zeros((8, 8))
    F[:6, :] = fa
    u, v, w, p, q, r, phi, theta = range(8)
    # m(u̇ + Q0w + W0q − R0v − V0r) = ΔX − mg cosΘ0 θ
    F[0, w] -= m * q0; F[0, q] -= m * w0; F[0, v] += m * r0; F[0, r] += m * v0  # noqa: E702
    F[0, theta] -= m * g * math.cos(th)
    # m(v̇ + R0u + U0r − P0w − W0p) = ΔY + mg(cosΘ0 cosΦ0 φ − sinΘ0 sinΦ0 θ)
    F[1, u] -= m * r0; F[1, r] -= m * u0; F[1, w] += m * p0; F[1, p] += m * w0  # noqa: E702
    F[1, phi] += m * g * math.cos(th) * math.cos(ph)
    F[1, theta] -= m * g * math.sin(th) * math.sin(ph)
    # m(ẇ + P0v + V0p − Q0u − U0q) = ΔZ − mg(cosΘ0 sinΦ0 φ + sinΘ0 cosΦ0 θ)
    F[2, v] -= m * p0; F[2, p] -= m * v0; F[2, u] += m * q0; F[2, q] += m * u0  # noqa: E702
    F[2, phi] -= m * g * math.cos(th) * math.sin(ph)
    F[2, theta] -= m * g * math.sin(th) * math.cos(ph)
    # Ix ṗ − Ixz ṙ + (Iz − Iy)(Q0r + R0q) − Ixz(P0q + Q0p) = ΔL
    F[3, r] -= (iz - iy) * q0; F[3, q] -= (iz - iy) * r0  # noqa: E702
    F[3, q] += ixz * p0; F[3, p] += ixz * q0  # noqa: E702
    # Iy q̇ + (Ix − Iz)(P0r + R0p) + 2Ixz(P0p − R0r) = ΔM
    F[4, r] -= (ix - iz) * p0; F[4, p] -= (ix - iz) * r0  # noqa: E702
    F[4, p] -= 2.0 * ixz * p0; F[4, r] += 2.0 * ixz * r0  # noqa: E702
    # Iz ṙ − Ixz ṗ + (Iy − Ix)(P0q + Q0p) + Ixz(Q0r + R0q) = ΔN
    F[5, q] -= (iy - ix) * p0; F[5, p] -= (iy - ix) * q0  # noqa: E702
    F[5, r] -= ixz * q0; F[5, q] -= ixz * r0  # noqa: E702
    # φ̇ = p + tanΘ0(sinΦ0 q + cosΦ0 r) + tanΘ0(Q0 cosΦ0 − R0 sinΦ0)φ + sec²Θ0(Q0 sinΦ0 + R0 cosΦ0)θ
    t, c2 = math.tan(th), 1.0 / math.cos(th) ** 2
    F[6, p] = 1.0
    F[6, q] = t * math.sin(ph)
    F[6, r] = t * math.cos(ph)
    F[6, phi] = t * (q0 * math.cos(ph) - r0 * math.sin(ph))
    F[6, theta] = c2 * (q0 * math.sin(ph) + r0 * math.cos(ph))
    # θ̇ = cosΦ0 q − sinΦ0 r − (Q0 sinΦ0 + R0 cosΦ0)φ
    F[7, q] = math.cos(ph)
    F[7, r] = -math.sin(ph)
    F[7, phi] = -(q0 * math.sin(ph) + r0 * math.cos(ph))
    G = np.zeros((8, 3))
    G[:6, :] = ga
    return E, F, G


def _finish(mass: MassProperties, trim: TrimState, cond: FlightCondition, fa: Array, ea: Array, ga: Array,
            axes: AxisSystem, used: Mapping[str, float], assumed_zero: tuple[str, ...],
            not_used: tuple[str, ...]) -> LinearModel:
    E, F, G = _assemble(mass, trim, cond.g, fa, ea, ga)
    try:
        A: Array = np.asarray(np.linalg.solve(E, F), dtype=np.float64)
        B: Array = np.asarray(np.linalg.solve(E, G), dtype=np.float64)
    except np.linalg.LinAlgError as exc:  # only for absurd α̇/β̇ derivatives that cancel the mass
        raise ModelError("derivatives", "the α̇/β̇ terms make the mass matrix E singular") from exc
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(B))):
        raise ModelError("derivatives", "the model has non-finite entries")
    if float(np.abs(A).max(initial=0.0)) > MAX_RATE:
        raise ModelError("derivatives", f"the model's state matrix reaches {float(np.abs(A).max()):.3g} 1/s, beyond any "
                                        f"physical vehicle ({MAX_RATE:g}): check the units of the inputs")
    return LinearModel(states=STATES, controls=CONTROLS, E=E, F=F, G=G, A=A, B=B, V=cond.V, trim=trim, axes=axes,
                       used=dict(used), assumed_zero=assumed_zero, not_used=not_used)


@dataclass(frozen=True)
class _Coefficients:
    """What ``build_model`` takes of its non-dimensional input: the derivatives [per rad] in body axes and as given
    (``used``), the names it does not use, the reference coefficients, and C_L0, C_D0 and C_l0, C_n0 (body axes)."""

    derivs: dict[str, float]
    used: dict[str, float]
    not_used: tuple[str, ...]
    coefs: dict[str, float]
    cl0: float
    cd0: float
    moments: dict[str, float]


def build_model(mass: MassProperties, geometry: ReferenceGeometry, cond: FlightCondition, motion: ReferenceMotion,
                aero: Aerodynamics) -> LinearModel:
    """Linear model from non-dimensional derivatives (docs/conventions.md, Linear model), states in body axes.

    Coefficient increments are linear in ΔV/V, Δα, Δβ, p̂, q̂, r̂, α̇̂, β̇̂ (docs/conventions.md,
    Non-dimensional derivatives); lift and drag
    are rotated into body axes at the perturbed α, so their α-derivative includes the rotation; a
    reference coefficient C0 contributes 2·C0·ΔV/V through q̄. Thrust balances drag and is constant.
    The steps: the inputs checked (``_coefficients``), the coefficients per aerodynamic variable
    (``_coefficient_jacobians``) times the variables per state (``_variable_jacobians``) and q̄·S·ℓ make the
    dimensional derivatives, and the rigid-body equations around them the matrices (``_finish``).
    """
    _check_inputs(mass, cond)
    for nm in ("S", "b", "c"):
        _check_positive(f"reference.{nm}", getattr(geometry, nm))
    alpha0 = math.radians(motion.alpha_deg)
    if not -math.pi / 2 < alpha0 < math.pi / 2:
        raise ModelError("motion.alpha_deg", f"must lie in (-90, 90), got {motion.alpha_deg}")
    qbar = 0.5 * cond.rho * cond.V**2
    co = _coefficients(mass, geometry, cond, motion, aero, alpha0, qbar)
    trim = trim_state(motion, cond, alpha0, co.cl0, co.cd0, qbar)
    D, Dc = _coefficient_jacobians(co, geometry, cond, trim, alpha0)
    Gs, Gd = _variable_jacobians(geometry, cond, trim)
    b, c = geometry.b, geometry.c
    Q = qbar * geometry.S * np.array([1.0, 1.0, 1.0, b, c, b])[:, None]
    fa, ea, ga = Q * (D @ Gs), Q * (D @ Gd), Q * Dc
    essential = [n for n in ESSENTIAL_DERIVATIVES if n not in co.used]
    if "CD" not in co.coefs:
        essential.insert(0, "CD")
    return _finish(mass, trim, cond, fa, ea, ga, "body", co.used, tuple(essential), co.not_used)


def _coefficients(mass: MassProperties, geometry: ReferenceGeometry, cond: FlightCondition, motion: ReferenceMotion,
                  aero: Aerodynamics, alpha0: float, qbar: float) -> _Coefficients:
    """The derivatives checked (finite; a name without a variable, or over q̇, is not used) and turned to body
    axes at ``alpha0`` [rad]; the reference coefficients checked, C_L0 from the trim lift when not given."""
    derivs: dict[str, float] = {}
    not_used: list[str] = []
    for name, value in aero.derivatives.items():
        if not math.isfinite(value):
            raise ModelError(f"derivatives.{name}", f"must be finite, got {value}")
        try:
            _, var = split_name(name)
        except ValueError:
            not_used.append(name)
            continue
        if var is None or var == "qdot":
            not_used.append(name)
            continue
        derivs[name] = float(value)
    coefs = {k: float(v) for k, v in aero.coefficients.items()}
    for name in coefs:
        if name not in ("CL", "CD", "CY", "Cl", "Cm", "Cn"):
            raise ModelError(f"coefficients.{name}", "reference coefficients are CL, CD, CY, Cl, Cm, Cn")
    m, g = mass.mass, cond.g
    cl0 = coefs.get("CL")
    if cl0 is None:  # trim lift: L = n·m·g·cosγ (level turn or climb), docs/conventions.md, Linear model
        cl0 = motion.load_factor * m * g * math.cos(math.radians(motion.gamma_deg)) / (qbar * geometry.S)
    cd0 = coefs.get("CD", 0.0)
    used = dict(derivs)
    if aero.axes == "stability":
        derivs = stability_to_body(derivs, alpha0)
        moments = stability_to_body({k: coefs.get(k, 0.0) for k in ("Cl", "Cn")}, alpha0)
    else:
        moments = {k: coefs.get(k, 0.0) for k in ("Cl", "Cn")}
    return _Coefficients(derivs, used, tuple(not_used), coefs, cl0, cd0, moments)


def _coefficient_jacobians(co: _Coefficients, geometry: ReferenceGeometry, cond: FlightCondition, trim: TrimState,
                           alpha0: float) -> tuple[Array, Array]:
    """The body-axis coefficients ``_ROWS`` per unit aerodynamic variable ``_AERO_VARS`` (6×8) and per unit
    control [rad] (6×3): lift and drag rotated at α0, the reference forces' rotation with α, q̄'s 2·C0·ΔV/V and
    the hatted rates' normalisation by the perturbed speed."""
    ca, sa = math.cos(alpha0), math.sin(alpha0)
    cl0, cd0 = co.cl0, co.cd0
    D = np.zeros((6, len(_AERO_VARS)))
    Dc = np.zeros((6, 3))
    row = {n: i for i, n in enumerate(_ROWS)}
    col = {n: i for i, n in enumerate(_AERO_VARS)}
    ccol = {n: i for i, n in enumerate(CONTROLS)}
    seen_force: dict[str, str] = {}
    for name, value in co.derivs.items():
        coef, var = split_name(name)
        assert var is not None
        if var == "mach":
            if cond.mach is None:
                raise ModelError(f"derivatives.{name}", "a Mach derivative needs the flight Mach number (condition.mach)")
            var, value = "u", value * cond.mach  # C_u = M·C_M (∂/∂(ΔV/V) at constant a)
        target = (Dc, ccol[var]) if var in ccol else (D, col[var])
        mat, j = target
        if coef in ("CL", "CD", "CX", "CZ", "CN", "CA"):
            kind = "wind" if coef in ("CL", "CD") else "body"
            if seen_force.setdefault(var, kind) != kind:
                raise ModelError(f"derivatives.{name}", f"give lift/drag or body-axis force derivatives for '{var}', not both")
        if coef == "CL":  # C_X = −C_D cosα + C_L sinα, C_Z = −C_D sinα − C_L cosα (docs/conventions.md, Linear model)
            mat[row["CX"], j] += value * sa
            mat[row["CZ"], j] -= value * ca
        elif coef == "CD":
            mat[row["CX"], j] -= value * ca
            mat[row["CZ"], j] -= value * sa
        elif coef in ("CX", "CZ"):
            mat[row[coef], j] += value
        elif coef == "CN":
            mat[row["CZ"], j] -= value
        elif coef == "CA":
            mat[row["CX"], j] -= value
        else:
            mat[row[coef], j] += value
    # the rotation of the reference lift and drag with α: ∂C_X/∂α ⊃ C_D0 sinα0 + C_L0 cosα0, …
    D[row["CX"], col["alpha"]] += cd0 * sa + cl0 * ca
    D[row["CZ"], col["alpha"]] += -cd0 * ca + cl0 * sa
    c0 = np.array([-cd0 * ca + cl0 * sa, co.coefs.get("CY", 0.0), -cd0 * sa - cl0 * ca,
                   co.moments["Cl"], co.coefs.get("Cm", 0.0), co.moments["Cn"]])
    D[:, col["u"]] += 2.0 * c0  # q̄ varies with V²: ΔC ⊃ 2·C0·ΔV/V
    # p̂ = p·b/2V (and q̂, r̂) is normalised by the perturbed speed: Δp̂ = (b/2V)·Δp − p̂0·ΔV/V, which matters
    # when the reference motion has rates (a turn); docs/conventions.md "Linear model"
    rate_hat0 = {"p": trim.P0 * geometry.b / (2 * cond.V), "q": trim.Q0 * geometry.c / (2 * cond.V),
                 "r": trim.R0 * geometry.b / (2 * cond.V)}
    for var, hat0 in rate_hat0.items():
        D[:, col["u"]] -= D[:, col[var]] * hat0
    return D, Dc


def _variable_jacobians(geometry: ReferenceGeometry, cond: FlightCondition, trim: TrimState) -> tuple[Array, Array]:
    """The aerodynamic variables ``_AERO_VARS`` per unit state (8×8) and per unit u̇, v̇, ẇ (8×3) [SI]."""
    V, U0, W0 = cond.V, trim.U0, trim.W0
    b, c = geometry.b, geometry.c
    col = {n: i for i, n in enumerate(_AERO_VARS)}
    Gs = np.zeros((len(_AERO_VARS), 8))  # aerodynamic variables per unit state
    Gd = np.zeros((len(_AERO_VARS), 3))  # … per unit u̇, v̇, ẇ
    Gs[col["u"], [0, 2]] = [U0 / V**2, W0 / V**2]  # ΔV/V = (U0 u + W0 w)/V²
    Gs[col["alpha"], [0, 2]] = [-W0 / V**2, U0 / V**2]  # Δα = (U0 w − W0 u)/V²
    Gs[col["beta"], 1] = 1.0 / V  # Δβ = v/V (β0 = 0)
    Gs[col["p"], 3] = b / (2 * V)  # p̂ = p·b/2V
    Gs[col["q"], 4] = c / (2 * V)  # q̂ = q·c̄/2V
    Gs[col["r"], 5] = b / (2 * V)  # r̂ = r·b/2V
    Gd[col["alphadot"], [0, 2]] = [-W0 / V**2 * c / (2 * V), U0 / V**2 * c / (2 * V)]  # α̇̂ = α̇·c̄/2V
    Gd[col["betadot"], 1] = b / (2 * V**2)  # β̇̂ = β̇·b/2V, β̇ = v̇/V
    return Gs, Gd


def rotate_inertia(mass: MassProperties, angle: float) -> MassProperties:
    """Body-axis inertia expressed in axes rotated by ``angle`` [rad] about y (e.g. stability axes at α0)."""
    c, s = math.cos(angle), math.sin(angle)
    J = np.array([[mass.Ix, 0.0, -mass.Ixz], [0.0, mass.Iy, 0.0], [-mass.Ixz, 0.0, mass.Iz]])
    C = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    Js = C @ J @ C.T
    return MassProperties(mass.mass, float(Js[0, 0]), float(Js[1, 1]), float(Js[2, 2]), float(-Js[0, 2]))


def build_model_dimensional(mass: MassProperties, cond: FlightCondition, motion: ReferenceMotion,
                            dim: DimensionalDerivatives) -> LinearModel:
    """Linear model from dimensional derivatives (docs/conventions.md "Dimensional derivatives"), built in the
    axes the derivatives are given in, so nothing is rotated and nothing is dropped.

    Stability axes: x along the reference velocity (U0 = V, W0 = 0, Θ0 = γ) and the body-axis inertias
    rotated to those axes at α0. Body axes: U0 = V cos α0, W0 = V sin α0, Θ0 = α0 + γ and the inertias as
    given. Primed L', N' are unfolded with the inertias of the same axes, L = L' − (Ixz/Ix)·N',
    N = N' − (Ixz/Iz)·L', so that Ixz is applied exactly once.
    """
    _check_inputs(mass, cond)
    vals: dict[str, float] = {}
    not_used: list[str] = []
    for name, value in dim.values.items():
        if name not in DIMENSIONAL_NAMES:
            not_used.append(name)
            continue
        if not math.isfinite(value):
            raise ModelError(f"dimensional.{name}", f"must be finite, got {value}")
        vals[name] = float(value)
    V = cond.V
    for a, b_ in (("Ybeta", "Yv"), ("Lbeta", "Lv"), ("Nbeta", "Nv")):
        if a in vals and b_ in vals:
            raise ModelError(f"dimensional.{a}", f"give {a} or {b_}, not both")
    alpha0 = math.radians(motion.alpha_deg)
    if not -math.pi / 2 < alpha0 < math.pi / 2:
        raise ModelError("motion.alpha_deg", f"must lie in (-90, 90), got {motion.alpha_deg}")
    if dim.axes == "body":
        ms, frame_alpha = mass, alpha0
    else:
        ms, frame_alpha = rotate_inertia(mass, alpha0), 0.0
    trim = trim_state(motion, cond, frame_alpha, float("nan"), float("nan"), 0.5 * cond.rho * V**2)

    def d(name: str) -> float:
        return vals.get(name, 0.0)

    lat_vars = ("v", "p", "r", "q", "u", "w", "da", "dr")
    lat = {key: {var: d(f"{key}{var}") for var in lat_vars} for key in ("L", "N")}
    for key in ("L", "N"):
        lat[key]["v"] += d(f"{key}beta") / V  # L_β = V·L_v (β = v/V)
    if dim.primed:  # L'x = (Lx + (Ixz/Ix)Nx)/(1 − Ixz²/(Ix Iz)) inverted
        for k in lat_vars:
            lp, np_ = lat["L"][k], lat["N"][k]
            lat["L"][k] = lp - ms.Ixz / ms.Ix * np_
            lat["N"][k] = np_ - ms.Ixz / ms.Iz * lp
    m = ms.mass
    fa = np.zeros((6, 8))
    ea = np.zeros((6, 3))
    ga = np.zeros((6, 3))
    u, v, w, p, q, r = range(6)
    for i, key, scale in ((0, "X", m), (2, "Z", m), (4, "M", ms.Iy)):  # symmetric-plane equations
        fa[i, [u, w, q]] = [scale * d(f"{key}u"), scale * d(f"{key}w"), scale * d(f"{key}q")]
        ea[i, [0, 2]] = [scale * d(f"{key}udot"), scale * d(f"{key}wdot")]
    fa[4, [p, r]] = [ms.Iy * d("Mp"), ms.Iy * d("Mr")]
    fa[1, [v, p, r, u, w]] = [m * (d("Yv") + d("Ybeta") / V), m * d("Yp"), m * d("Yr"), m * d("Yu"), m * d("Yw")]
    for i, key, inertia in ((3, "L", ms.Ix), (5, "N", ms.Iz)):
        fa[i, [v, p, r, q, u, w]] = [inertia * lat[key][k] for k in ("v", "p", "r", "q", "u", "w")]
        ga[i, 1:] = [inertia * lat[key]["da"], inertia * lat[key]["dr"]]
    ga[0, 0], ga[2, 0], ga[4, 0] = m * d("Xde"), m * d("Zde"), ms.Iy * d("Mde")
    ga[1, 1:] = [m * d("Yda"), m * d("Ydr")]
    essential = ("Xu", "Xw", "Zu", "Zw", "Mu", "Mw", "Mwdot", "Mq", "Lp", "Lr", "Np", "Nr")
    missing = [n for n in essential if n not in vals]
    if "Yv" not in vals and "Ybeta" not in vals:
        missing.append("Yv")
    for a, b_ in (("Lbeta", "Lv"), ("Nbeta", "Nv")):
        if a not in vals and b_ not in vals:
            missing.append(a)
    return _finish(ms, trim, cond, fa, ea, ga, dim.axes, vals, tuple(missing), tuple(not_used))
