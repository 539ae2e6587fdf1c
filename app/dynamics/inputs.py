"""What a linear model is built from (docs/conventions.md, Linear model): the mass, reference geometry, flight
condition and reference motion, the aerodynamic derivatives non-dimensional or dimensional, and the names the
8-state model uses, expects, and cannot do without. Frozen dataclasses, SI units.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from app.dynamics.axes import AxisSystem
from app.dynamics.errors import InputError
from app.units import G0

# The derivatives the 8-state model can use; anything else given is reported as not used.
MODEL_DERIVATIVES: tuple[str, ...] = tuple(
    f"{c}_{v}"
    for c in ("CL", "CD", "CY", "Cl", "Cm", "Cn")
    for v in ("u", "mach", "alpha", "beta", "p", "q", "r", "alphadot", "betadot", "de", "da", "dr")
)
# What a complete classical aircraft/missile model normally has; missing ones are listed as assumed zero.
ESSENTIAL_DERIVATIVES: tuple[str, ...] = (
    "CL_alpha", "CD_alpha", "Cm_alpha", "CY_beta", "Cl_beta", "Cn_beta",
    "Cm_q", "Cm_alphadot", "CL_q", "CL_alphadot", "Cl_p", "Cn_r", "CY_p", "CY_r", "Cl_r", "Cn_p",
    "Cl_q", "Cn_q", "Cm_p", "Cm_r", "Cl_alphadot", "Cn_alphadot", "Cm_betadot", "Cl_betadot", "Cn_betadot",
    "CY_betadot", "CL_u", "CD_u", "Cm_u",
)

class ModelError(InputError):
    """The inputs do not define a model."""


@dataclass(frozen=True)
class MassProperties:
    """Mass [kg] and body-axis inertia [kg·m²] (Ixz as the product of inertia ∫xz dm)."""

    mass: float
    Ix: float
    Iy: float
    Iz: float
    Ixz: float = 0.0


@dataclass(frozen=True)
class ReferenceGeometry:
    """Reference area S [m²], lateral length b [m], longitudinal length c̄ [m] (a missile: b = c̄ = d)."""

    S: float
    b: float
    c: float


@dataclass(frozen=True)
class FlightCondition:
    """True airspeed V [m/s], density ρ [kg/m³], Mach (needed only for ``*_mach`` derivatives), g [m/s²]."""

    V: float
    rho: float
    mach: float | None = None
    g: float = G0


@dataclass(frozen=True)
class ReferenceMotion:
    """Reference α0 [deg], climb angle γ [deg] (wings level only) and load factor n of a level coordinated turn."""

    alpha_deg: float
    gamma_deg: float = 0.0
    load_factor: float = 1.0


@dataclass(frozen=True)
class Aerodynamics:
    """Non-dimensional derivatives (canonical names, per rad) and reference coefficients (CL, CD, …).

    ``axes`` says how rolling/yawing moments and roll/yaw rates are resolved; lift and drag are always
    wind-axis, CX/CZ/CN/CA body-axis, side force along y (common to both systems).
    """

    derivatives: Mapping[str, float]
    coefficients: Mapping[str, float] = field(default_factory=dict)
    axes: AxisSystem = "stability"


# Names of the dimensional (Heffley & Jewell / Teper / Nelson) derivatives, docs/conventions.md "Dimensional
# derivatives". The u̇ terms (Xudot, Zudot, Mudot) appear when ẇ terms are rotated between body and stability
# axes (docs/conventions.md "Body and stability axes"); Yu, Lu, Nu, Yw, Lw, Nw when the reference motion is a
# turn (reference rates and side-plane coefficients vary with the speed), and their w forms in body axes.
DIMENSIONAL_NAMES: tuple[str, ...] = (
    "Xu", "Xw", "Xq", "Xudot", "Xwdot", "Zu", "Zw", "Zudot", "Zwdot", "Zq",
    "Mu", "Mw", "Mudot", "Mwdot", "Mq", "Mp", "Mr",
    "Yv", "Ybeta", "Yp", "Yr", "Yu", "Yw", "Lbeta", "Lv", "Lp", "Lr", "Lq", "Lu", "Lw",
    "Nbeta", "Nv", "Np", "Nr", "Nq", "Nu", "Nw",
    "Xde", "Zde", "Mde", "Yda", "Ydr", "Lda", "Ldr", "Nda", "Ndr",
)

# The derivatives without which a mode does not exist at all (docs/conventions.md "No silent zeros"): each entry
# is a group of alternatives, any one of which supplies it. Missing ones refuse an analysis unless assumed zero.
DECISIVE_DERIVATIVES: tuple[tuple[str, ...], ...] = (
    ("CL_alpha", "CN_alpha", "CZ_alpha"), ("Cm_alpha",), ("CY_beta",), ("Cn_beta",), ("Cl_beta",),
    ("Cm_q",), ("Cl_p",), ("Cn_r",),
)
DECISIVE_DIMENSIONAL: tuple[tuple[str, ...], ...] = (
    ("Zw",), ("Mw",), ("Yv", "Ybeta"), ("Nbeta", "Nv"), ("Lbeta", "Lv"), ("Mq",), ("Lp",), ("Nr",),
)


def missing_decisive(given: Iterable[str], dimensional: bool = False) -> tuple[str, ...]:
    """The first name of every decisive group none of whose alternatives is in ``given``."""
    names = set(given)
    groups = DECISIVE_DIMENSIONAL if dimensional else DECISIVE_DERIVATIVES
    return tuple(g[0] for g in groups if not names.intersection(g))


@dataclass(frozen=True)
class DimensionalDerivatives:
    """Dimensional derivatives in body or stability axes at α0, SI, per unit mass (X, Y, Z) or inertia (L, M, N).

    Units: Xu, Xw, Zu, Zw, Yv, Yu, Yw [1/s]; Xq, Zq, Yp, Yr [m/s]; Xudot, Zudot, Zwdot, Xwdot [-];
    Mu, Mw, Lu, Lw, Nu, Nw [1/(m·s)]; Mudot, Mwdot [1/m]; Mq, Mp, Mr, Lp, Lr, Lq, Np, Nr, Nq [1/s];
    Lbeta, Nbeta [1/s²]; Lv, Nv [1/(m·s)]; Ybeta [m/s²]; control derivatives per rad. ``primed``: L and N
    have Ixz folded in with the inertias of ``axes`` (docs/conventions.md "Dimensional derivatives").
    """

    values: Mapping[str, float]
    primed: bool = False
    axes: AxisSystem = "stability"
