"""Canonical coefficient names (docs/conventions.md, Non-dimensional derivatives), their families and what each one means.

Every stored value names one of these. Names are case-sensitive: ``Cn`` is the yawing
moment, ``CN`` the normal force. Derivatives are per radian of the angle or of the
non-dimensional rate (p̂ = p·b/2V, q̂ = q·c̄/2V, r̂ = r·b/2V, α̇̂ = α̇·c̄/2V, β̇̂ = β̇·b/2V).
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum


class Family(StrEnum):
    static = "static"
    dynamic_direct = "dynamic_direct"
    cross = "cross"
    cross_coupling = "cross_coupling"
    control = "control"
    absolute = "absolute"
    combined = "combined"


class Coupling(StrEnum):
    """Which degrees of freedom a name connects: drives the β-symmetry check (docs/conventions.md, Data checks)."""

    longitudinal = "longitudinal"
    lateral = "lateral"
    cross_coupling = "cross_coupling"


# Coefficients (the numerator) and whether they belong to the longitudinal group.
_COEF: dict[str, tuple[bool, str]] = {
    "CL": (True, "lift coefficient (stability axes)"),
    "CD": (True, "drag coefficient (stability axes)"),
    "Cm": (True, "pitching-moment coefficient, q̄·S·c̄"),
    "CX": (True, "body-axis axial force coefficient (positive forward)"),
    "CZ": (True, "body-axis vertical force coefficient (positive down)"),
    "CN": (True, "normal-force coefficient (positive up, = -CZ)"),
    "CA": (True, "axial-force coefficient (positive aft, = -CX)"),
    "CY": (False, "side-force coefficient"),
    "Cl": (False, "rolling-moment coefficient, q̄·S·b"),
    "Cn": (False, "yawing-moment coefficient, q̄·S·b"),
}

# Variables (the denominator): (longitudinal?, angle-like so per-degree input converts, text)
_VAR: dict[str, tuple[bool, bool, str]] = {
    "alpha": (True, True, "angle of attack α [rad]"),
    "alphadot": (True, True, "α̇·c̄/2V"),
    "q": (True, True, "pitch rate q̂ = q·c̄/2V"),
    "qdot": (True, True, "q̇·(c̄/2V)²"),
    "u": (True, False, "speed perturbation u/V"),
    "mach": (True, False, "Mach number"),
    "de": (True, True, "elevator / pitch-control deflection [rad]"),
    "beta": (False, True, "sideslip angle β [rad]"),
    "betadot": (False, True, "β̇·b/2V"),
    "p": (False, True, "roll rate p̂ = p·b/2V"),
    "r": (False, True, "yaw rate r̂ = r·b/2V"),
    "da": (False, True, "aileron / roll-control deflection [rad]"),
    "dr": (False, True, "rudder / yaw-control deflection [rad]"),
}

_CONTROL_VARS = {"de", "da", "dr"}


@dataclass(frozen=True)
class Part:
    """One term of a combined form: ``sign * factor(α0) * name`` (factor: 1, cos α0, sin α0, k²)."""

    name: str
    sign: float
    factor: str  # "1" | "cos" | "sin" | "k2"

    def factor_at(self, alpha0: float, k: float | None = None) -> float | None:
        """The factor's value at α0 [rad] (and reduced frequency k); None when k² is needed and k is unknown."""
        if self.factor == "k2":
            return None if k is None else k * k
        return {"1": 1.0, "cos": math.cos(alpha0), "sin": math.sin(alpha0)}[self.factor]


@dataclass(frozen=True)
class Coefficient:
    name: str
    family: Family
    coupling: Coupling
    definition: str
    coefficient: str
    variable: str | None = None
    angle_units: bool = True  # per-degree input is converted to per radian
    parts: tuple[Part, ...] = field(default_factory=tuple)
    measured_by: str | None = None  # for combined forms: which oscillation measures it

    @property
    def is_derivative(self) -> bool:
        return self.family is not Family.absolute


def _coupling(coef: str, var: str | None) -> Coupling:
    lon_c = _COEF[coef][0]
    if var is None:
        return Coupling.longitudinal if lon_c else Coupling.lateral
    lon_v = _VAR[var][0]
    if lon_c and lon_v:
        return Coupling.longitudinal
    if not lon_c and not lon_v:
        return Coupling.lateral
    return Coupling.cross_coupling


def _family(coef: str, var: str) -> Family:
    if var in _CONTROL_VARS:
        return Family.control
    coupling = _coupling(coef, var)
    if coupling is Coupling.cross_coupling:
        return Family.cross_coupling
    if var in {"alpha", "beta", "u", "mach"}:
        return Family.static
    if (coef, var) in {("Cl", "r"), ("Cn", "p")}:
        return Family.cross
    return Family.dynamic_direct


_SIMPLE_NAMES = [
    # static (docs/conventions.md, Non-dimensional derivatives) and speed terms
    "CL_alpha", "CD_alpha", "Cm_alpha", "CY_beta", "Cl_beta", "Cn_beta",
    "CX_alpha", "CZ_alpha", "CN_alpha", "CA_alpha",
    "CL_mach", "CD_mach", "Cm_mach", "CL_u", "CD_u", "Cm_u", "CX_u", "CZ_u",
    # dynamic direct
    "Cm_q", "Cm_alphadot", "Cm_qdot", "CL_q", "CL_alphadot", "CZ_q", "CZ_alphadot", "CX_q",
    "Cl_p", "Cn_r", "CY_r", "CY_p", "Cl_betadot", "Cn_betadot", "CY_betadot",
    # cross
    "Cl_r", "Cn_p",
    # cross-coupling, static (Orlik-Rückemann Table 1) and dynamic
    "Cm_beta", "Cl_alpha", "Cn_alpha", "CY_alpha", "CL_beta", "CD_beta",
    "Cl_q", "Cn_q", "Cm_p", "Cm_r", "Cl_alphadot", "Cn_alphadot", "Cm_betadot",
    "CY_q", "CL_p", "CL_r",
    # control
    "Cm_de", "CL_de", "CD_de", "CZ_de", "Cl_da", "Cn_da", "CY_da", "Cl_dr", "Cn_dr", "CY_dr",
]


def _simple(name: str) -> Coefficient:
    coef, var = name.split("_", 1)
    angle = _VAR[var][1]
    unit = "per rad" if angle else ("per unit Mach" if var == "mach" else "per unit u/V")
    return Coefficient(
        name=name,
        family=_family(coef, var),
        coupling=_coupling(coef, var),
        definition=f"∂{coef}/∂({_VAR[var][2]}) — {_COEF[coef][1]}, {unit}",
        coefficient=coef,
        variable=var,
        angle_units=angle,
    )


def _absolute(name: str) -> Coefficient:
    return Coefficient(
        name=name,
        family=Family.absolute,
        coupling=_coupling(name, None),
        definition=_COEF[name][1] + " (absolute value at the index point)",
        coefficient=name,
        angle_units=False,
    )


def _combined(name: str, parts: list[tuple[str, float, str]], measured_by: str) -> Coefficient:
    ps = tuple(Part(n, s, f) for n, s, f in parts)
    couplings = {_REG_SIMPLE[p.name].coupling for p in ps}
    coupling = couplings.pop() if len(couplings) == 1 else Coupling.cross_coupling
    coef = _REG_SIMPLE[ps[0].name].coefficient
    return Coefficient(
        name=name,
        family=Family.combined,
        coupling=coupling,
        definition=f"combined form measured by {measured_by} oscillation",
        coefficient=coef,
        variable=None,
        angle_units=True,
        parts=ps,
        measured_by=measured_by,
    )


_REG_SIMPLE: dict[str, Coefficient] = {n: _simple(n) for n in _SIMPLE_NAMES}

# Orlik-Rückemann Table 2 (direct) and Table 1 (cross, cross-coupling); SACCON formation CFD eqs 5-7.
# Each entry: name, parts, which (primary/secondary) oscillation measures it.
_COMBINED_DEFS: list[tuple[str, list[tuple[str, float, str]], str]] = [
    ("Cm_q+Cm_alphadot", [("Cm_q", 1, "1"), ("Cm_alphadot", 1, "1")], "pitch/pitch"),
    ("Cm_alpha-k2*Cm_qdot", [("Cm_alpha", 1, "1"), ("Cm_qdot", -1, "k2")], "pitch/pitch"),
    ("CL_q+CL_alphadot", [("CL_q", 1, "1"), ("CL_alphadot", 1, "1")], "pitch/pitch"),
    ("CZ_q+CZ_alphadot", [("CZ_q", 1, "1"), ("CZ_alphadot", 1, "1")], "pitch/pitch"),
    ("-Cn_beta*cos(alpha)", [("Cn_beta", -1, "cos")], "yaw/yaw"),
    ("Cn_r-Cn_betadot*cos(alpha)", [("Cn_r", 1, "1"), ("Cn_betadot", -1, "cos")], "yaw/yaw"),
    ("Cl_beta*sin(alpha)", [("Cl_beta", 1, "sin")], "roll/roll"),
    ("Cl_p+Cl_betadot*sin(alpha)", [("Cl_p", 1, "1"), ("Cl_betadot", 1, "sin")], "roll/roll"),
    ("-Cm_beta*cos(alpha)", [("Cm_beta", -1, "cos")], "yaw/pitch"),
    ("Cm_r-Cm_betadot*cos(alpha)", [("Cm_r", 1, "1"), ("Cm_betadot", -1, "cos")], "yaw/pitch"),
    ("-Cl_beta*cos(alpha)", [("Cl_beta", -1, "cos")], "yaw/roll"),
    ("Cl_r-Cl_betadot*cos(alpha)", [("Cl_r", 1, "1"), ("Cl_betadot", -1, "cos")], "yaw/roll"),
    ("Cn_q+Cn_alphadot", [("Cn_q", 1, "1"), ("Cn_alphadot", 1, "1")], "pitch/yaw"),
    ("Cl_q+Cl_alphadot", [("Cl_q", 1, "1"), ("Cl_alphadot", 1, "1")], "pitch/roll"),
    ("Cm_beta*sin(alpha)", [("Cm_beta", 1, "sin")], "roll/pitch"),
    ("Cm_p+Cm_betadot*sin(alpha)", [("Cm_p", 1, "1"), ("Cm_betadot", 1, "sin")], "roll/pitch"),
    ("Cn_beta*sin(alpha)", [("Cn_beta", 1, "sin")], "roll/yaw"),
    ("Cn_p+Cn_betadot*sin(alpha)", [("Cn_p", 1, "1"), ("Cn_betadot", 1, "sin")], "roll/yaw"),
    ("CY_r-CY_betadot*cos(alpha)", [("CY_r", 1, "1"), ("CY_betadot", -1, "cos")], "yaw/side force"),
    ("CY_p+CY_betadot*sin(alpha)", [("CY_p", 1, "1"), ("CY_betadot", 1, "sin")], "roll/side force"),
]

REGISTRY: dict[str, Coefficient] = {
    **{n: _absolute(n) for n in _COEF},
    **_REG_SIMPLE,
    **{n: _combined(n, p, m) for n, p, m in _COMBINED_DEFS},
}

NAMES: frozenset[str] = frozenset(REGISTRY)


def form_combined(c: Coefficient, values: Mapping[str, float], alpha0: float, k: float | None = None) -> float | None:
    """A combined form's value from its parts (Orlik-Rückemann Tables 1-2), or None when a part or a factor is unknown."""
    factors = [p.factor_at(alpha0, k) for p in c.parts]
    if not c.parts or any(p.name not in values for p in c.parts) or any(f is None for f in factors):
        return None
    return math.fsum(p.sign * (f or 0.0) * values[p.name] for p, f in zip(c.parts, factors, strict=True))


def split_combined(c: Coefficient, value: float, values: Mapping[str, float], alpha0: float,
                   k: float | None = None) -> tuple[str, float] | None:
    """The one unknown part of a combined form, given the form's value and its other parts; None when more than
    one part is unknown or a factor is unknown or zero (a k² part without k is never taken as zero)."""
    unknown = [p for p in c.parts if p.name not in values]
    if len(unknown) != 1:
        return None
    target = unknown[0]
    ft = target.factor_at(alpha0, k)
    known = [(p, p.factor_at(alpha0, k)) for p in c.parts if p is not target]
    if ft is None or ft == 0.0 or any(f is None for _, f in known):
        return None
    rest = math.fsum(p.sign * (f or 0.0) * values[p.name] for p, f in known)
    return target.name, (value - rest) / (target.sign * ft)


def get(name: str) -> Coefficient | None:
    return REGISTRY.get(name)


@functools.cache  # the registry is fixed at import; a curve asks once per series
def angle_unit_names() -> frozenset[str]:
    """Names whose per-degree input must be multiplied by 180/π at ingestion."""
    return frozenset(n for n, c in REGISTRY.items() if c.angle_units)


# Digital DATCOM's column heads (the "DERIVATIVE (PER DEGREE)" and "DYNAMIC DERIVATIVES" tables of its output;
# USAF Digital DATCOM user's manual, section 6): all upper case, with CLL/CLN for the rolling and yawing moments and
# CLB/CLP/CLR for the rolling moment's derivatives, so they are read from this table, never from the pattern below
# (which would take CLB for the lift's C_Lβ). DATCOM prints them per degree; the name does not carry the unit.
DATCOM_COLUMNS: dict[str, str] = {
    "CM": "Cm", "CLL": "Cl", "CLN": "Cn",
    "CLA": "CL_alpha", "CMA": "Cm_alpha", "CYB": "CY_beta", "CNB": "Cn_beta", "CLB": "Cl_beta",
    "CLQ": "CL_q", "CMQ": "Cm_q", "CLAD": "CL_alphadot", "CMAD": "Cm_alphadot",
    "CLP": "Cl_p", "CYP": "CY_p", "CNP": "Cn_p", "CNR": "Cn_r", "CLR": "Cl_r", "CYR": "CY_r",
}
# ANSI/AIAA S-119-2011 Annex A standard names of the total coefficients (lower-cased), with the axes they are in.
STANDARD_NAMES: dict[str, tuple[str, str]] = {
    "totalcoefficientoflift": ("CL", "stability"), "totalcoefficientofdrag": ("CD", "stability"),
    "aerobodyforcecoefficient_x": ("CX", "body"), "aerobodyforcecoefficient_y": ("CY", "body"),
    "aerobodyforcecoefficient_z": ("CZ", "body"),
    "aerobodymomentcoefficient_roll": ("Cl", "body"), "aerobodymomentcoefficient_pitch": ("Cm", "body"),
    "aerobodymomentcoefficient_yaw": ("Cn", "body"),
}
# AVL's and JSBSim's spellings are a coefficient and a variable abbreviation run together (AVL ``Cma``, ``CYb``,
# ``Clp``; JSBSim ``CLalpha``, ``Cmadot``, ``Clda``). The coefficient part keeps its case where case carries
# meaning (``Cl`` rolling moment, ``CL`` lift); the variable part is matched case-insensitively.
_SPELLED_COEFS = ("CL", "CD", "Cm", "CX", "CZ", "CN", "CA", "CY", "Cl", "Cn")
_SPELLED_VARS = {
    "alpha": ("a", "alpha", "alf", "alfa", "aoa"),
    "beta": ("b", "beta", "bet"),
    "alphadot": ("ad", "adot", "alphadot", "alfadot", "alpha_dot"),
    "betadot": ("bd", "bdot", "betadot", "beta_dot"),
    "p": ("p", "phat"), "q": ("q", "qhat"), "r": ("r", "rhat"),
    "qdot": ("qdot", "qd"), "u": ("u",), "mach": ("m", "mach"),
    "de": ("de", "dele", "delta_e", "elevator"), "da": ("da", "dela", "delta_a", "aileron"),
    "dr": ("dr", "delr", "delta_r", "rudder"),
}
_VAR_ALIAS = {alias: var for var, aliases in _SPELLED_VARS.items() for alias in aliases}
_SPELLED = re.compile(r"^(CL|CD|Cm|CM|CX|CZ|CN|CA|CY|Cl|Cn)_?([A-Za-z_]+)$")


@functools.lru_cache(maxsize=4096)  # a wide file names each column once, a long one a few names many times
def canonical_name(spelling: str) -> str | None:
    """The canonical name a spelling of the field stands for, or None: a canonical name itself; Digital DATCOM's
    column heads (``CMA``, ``CLB``, ``CLAD``); the S-119 standard names (``aeroBodyMomentCoefficient_Pitch``); AVL's
    and JSBSim's run-together forms (``Cma``, ``CLa``, ``Cnb``, ``CLalpha``, ``Cmadot``, ``Cm_q``)."""
    s = spelling.strip()
    if s in NAMES:
        return s
    if s in DATCOM_COLUMNS:
        return DATCOM_COLUMNS[s]
    if s.lower() in STANDARD_NAMES:
        return STANDARD_NAMES[s.lower()][0]
    return spelled(s)


def spelled(s: str) -> str | None:
    """A canonical name or AVL's and JSBSim's run-together form of one, as its canonical name, or None. Without
    DATCOM's heads: a model file's ``CNB`` (normal force or yawing moment?) is no safe guess."""
    if s in NAMES:
        return s
    m = _SPELLED.match(s)
    if m is None:
        return None
    coef = "Cm" if m.group(1) == "CM" else m.group(1)
    var = _VAR_ALIAS.get(m.group(2).lower().strip("_"))
    name = f"{coef}_{var}" if var is not None else None
    return name if name in NAMES else None


def as_canonical(name: str) -> str:
    """``canonical_name(name)``, or the name as given (for the caller's own "unknown" answer)."""
    return canonical_name(name) or name


def suggest(name: str) -> str | None:
    """A close canonical name for an unknown one (case slips, missing underscore, the field's spellings)."""
    import difflib

    low = {n.lower(): n for n in REGISTRY}
    if name.lower() in low:
        return low[name.lower()]
    if name.upper() in DATCOM_COLUMNS:
        return DATCOM_COLUMNS[name.upper()]
    hits = difflib.get_close_matches(name, list(REGISTRY), n=1, cutoff=0.75)
    return hits[0] if hits else None
