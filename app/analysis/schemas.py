"""Request and response shapes of /api/v1/analysis (units in every description)."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from app.dynamics.axes import AxisSystem
from app.schemas_common import MAX_DERIVATIVES, DerivativeNumber, Num, Slug


class MassIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    mass: Num = Field(ge=1e-6, le=1e9, description="mass [kg] or [slug]")
    Ix: Num = Field(ge=1e-12, le=1e13, description="body-axis roll inertia [kg m²] or [slug ft²]")
    Iy: Num = Field(ge=1e-12, le=1e13, description="body-axis pitch inertia")
    Iz: Num = Field(ge=1e-12, le=1e13, description="body-axis yaw inertia")
    Ixz: Num = Field(default=0.0, ge=-1e13, le=1e13, description="body-axis product of inertia ∫xz dm")


class ReferenceIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    S: Num = Field(ge=1e-8, le=1e5, description="reference area [m²] or [ft²]")
    b: Num = Field(ge=1e-6, le=1e3, description="lateral reference length (span, or missile diameter d) [m] or [ft]")
    c: Num = Field(ge=1e-6, le=1e3, description="longitudinal reference length (c̄, or d) [m] or [ft]")


class ConditionIn(BaseModel):
    """Either V and ρ, or Mach and altitude (ISA); Mach with V and ρ is only needed for *_mach derivatives."""

    model_config = ConfigDict(extra="forbid")
    V: Num | None = Field(default=None, ge=0.1, le=1e4, description="true airspeed [m/s] or [ft/s]")
    rho: Num | None = Field(default=None, ge=1e-9, le=100, description="air density [kg/m³] or [slug/ft³]")
    mach: Num | None = Field(default=None, ge=1e-3, lt=30, description="Mach number (at least 0.001)")
    altitude: Num | None = Field(default=None, ge=-5000, le=80000, description="geopotential altitude [m] or [ft] (ISA)")

    @model_validator(mode="after")
    def _complete(self) -> ConditionIn:
        if (self.V is None) != (self.rho is None):
            raise ValueError("give V and rho together")
        if self.V is None and (self.mach is None or self.altitude is None):
            raise ValueError("give V and rho, or mach and altitude")
        return self


class MotionIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    alpha_deg: Num | None = Field(default=None, gt=-90, lt=90,
                                    description="reference α [deg]; from the store it may be omitted and solved from C_L(α)")
    gamma_deg: Num = Field(default=0.0, ge=-90, le=90, description="climb angle [deg] (wings-level flight only)")
    load_factor: Num = Field(default=1.0, ge=1.0, le=100.0, description="n of a steady level coordinated turn [g]")


class CriteriaIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    vehicle_class: Literal["I", "II", "II-L", "II-C", "III", "IV"] = Field(description="MIL-F-8785C airplane class")
    category: Literal["A", "B", "C"] = Field(description="MIL-F-8785C flight-phase category")


class MissingPolicy(BaseModel):
    """What a model request says about derivatives nothing gives (docs/conventions.md "No silent zeros")."""

    assume_zero: list[str] = Field(
        default_factory=list, max_length=MAX_DERIVATIVES,
        description="derivatives the request accepts as zero where nothing gives them (each one is then named in the "
                    "warnings of every mode it affects)")
    allow_missing: bool = Field(
        default=False, description="accept a model that lacks a derivative deciding whether a mode exists (C_Lα, C_mα, "
                                   "C_Yβ, C_nβ, C_lβ, C_mq, C_lp, C_nr or their dimensional forms); false: 422 naming them")


class InlineModel(MissingPolicy):
    model_config = ConfigDict(extra="forbid")
    units: Literal["si", "us"] = Field(default="si", description="si: m, kg, s; us: ft, slug, s")
    mass: MassIn
    reference: ReferenceIn | None = Field(default=None, description="needed with non-dimensional derivatives")
    condition: ConditionIn
    motion: MotionIn
    axes: AxisSystem = Field(
        default="stability", description="axes the derivatives are given in: Cl/Cn and p/r of non-dimensional ones; "
                                         "every dimensional one (the model is then built in those axes)")
    coefficients: dict[str, DerivativeNumber] = Field(default_factory=dict, max_length=6,
                                                  description="reference CL, CD (and CY, Cl, Cm, Cn)")
    derivatives: dict[str, DerivativeNumber] | None = Field(default=None, max_length=MAX_DERIVATIVES,
                                                          description="non-dimensional, canonical names, per rad")
    uncertainties: dict[str, DerivativeNumber] = Field(default_factory=dict, max_length=MAX_DERIVATIVES,
                                                   description="1-σ per derivative (same units as the values)")
    dimensional: dict[str, DerivativeNumber | bool] | None = Field(
        default=None, max_length=MAX_DERIVATIVES,
        description="Heffley & Jewell dimensional derivatives in the declared units and in the axes 'axes' names (body "
                    "or stability at α0), plus 'primed': true when L and N have Ixz folded in (with those axes' inertias)")

    @model_validator(mode="after")
    def _one_form(self) -> InlineModel:
        if (self.derivatives is None) == (self.dimensional is None):
            raise ValueError("give either 'derivatives' (non-dimensional) or 'dimensional', not both")
        if self.derivatives is not None and self.reference is None:
            raise ValueError("non-dimensional derivatives need 'reference' (S, b, c)")
        if self.motion.alpha_deg is None and self.derivatives is not None:
            raise ValueError("motion.alpha_deg is required for an inline model")
        return self


class StoredModel(MissingPolicy):
    model_config = ConfigDict(extra="forbid")
    configuration: Slug = Field(description="configuration slug")
    mass_case: str | None = Field(default=None, description="mass case name (default: the first)")
    condition: ConditionIn = Field(description="SI: V [m/s], rho [kg/m³], altitude [m]")
    motion: MotionIn
    sources: list[Slug] | None = Field(
        default=None, description="source precedence (default: measured > cfd > estimated > illustrative)")
    beta_deg: Num = Field(default=0.0, ge=-90, le=90, description="sideslip of the stored data to use [deg]")
    offset: tuple[Num, Num, Num] | None = Field(
        default=None, description="formation offset (x, y, z); null = single vehicle")
    combined: Literal["pure_rate", "split"] = Field(
        default="pure_rate", description="combined forms (docs/conventions.md, Non-dimensional derivatives): take a "
                    "combination as its pure rate term, or split it "
                                         "when the other parts are known")
    extrapolate: Literal["none", "nearest"] = Field(default="none", description="outside the stored data: assume zero, or clamp")
    fill_missing: Literal["none", "estimate"] = Field(
        default="none", description="estimate: derivatives the store lacks at this condition are estimated from the "
                                    "configuration's geometry by the DATCOM methods (docs/estimation.md), each listed as "
                                    "estimated in 'used'; none: they stay missing (no silent zeros either way)")


class ModesRequest(BaseModel):
    model_config = ConfigDict(extra="forbid")
    stored: StoredModel | None = None
    inline: InlineModel | None = None
    criteria: CriteriaIn | None = Field(default=None, description="MIL-F-8785C class and category for level verdicts")

    @model_validator(mode="after")
    def _exactly_one(self) -> ModesRequest:
        if (self.stored is None) == (self.inline is None):
            raise ValueError("give exactly one of 'stored' or 'inline'")
        return self


class Complex(BaseModel):
    re: float
    im: float


class EigenComponentOut(BaseModel):
    state: str
    magnitude: float
    phase_deg: float


class RealRootOut(BaseModel):
    re: float = Field(description="real root [1/s]")
    time_constant: float = Field(description="1/|re| [s]")


class ModeOut(BaseModel):
    name: str = Field(description="short_period|phugoid|roll|spiral|dutch_roll|roll_spiral|coupled")
    eigenvalue: Complex = Field(description="[1/s]; one entry per conjugate pair (im > 0); an overdamped pair: its "
                                            "slower root")
    wn: float = Field(description="undamped natural frequency [rad/s]; an overdamped pair: √(λ₁λ₂)")
    zeta: float = Field(description="damping ratio; an overdamped pair: −(λ₁+λ₂)/(2√(λ₁λ₂)), above 1")
    overdamped: bool = Field(default=False, description="an oscillatory mode split into two real roots of one sign")
    roots: list[RealRootOut] = Field(default_factory=list, description="an overdamped pair: both real roots, fast first")
    period: float | None = Field(description="[s]")
    t_half: float | None = Field(description="time to half amplitude [s]")
    t_double: float | None = Field(description="time to double amplitude [s]")
    cycles_to_half: float | None
    time_constant: float | None = Field(description="1/|σ| of a real root [s]")
    longitudinal_participation: float
    aperiodic: bool
    stable: bool
    resembles: str | None = Field(default=None, description="for a coupled mode: the plane that dominates it")
    eigenvector: list[EigenComponentOut] = Field(description="scaled: u/V, v/V, w/V, rates [rad/s]·1 s, angles [rad]")
    warnings: list[str] = Field(default_factory=list, description="assumed-zero derivatives this mode's eigenvector involves")


class QuarticOut(BaseModel):
    """`app.dynamics.modes.Quartic` as answered: read from it field for field (``from_attributes``), its
    ``stable_by_routh`` property included; tests/analysis/test_schemas_mirror.py keeps the two alike."""

    block: str
    A: float
    B: float
    C: float
    D: float
    E: float
    routh_discriminant: float
    stable_by_routh: bool


class VerdictOut(BaseModel):
    """`app.dynamics.criteria.Verdict` as answered, with each field's description for the OpenAPI schema: read from
    it field for field (``from_attributes``); tests/analysis/test_schemas_mirror.py keeps the two alike."""

    criterion: str
    paragraph: str
    mode: str
    quantity: str
    value: float | None
    level: int | None
    passed: bool
    limits: str
    sentence: str = Field(default="", description="the verdict as a reviewer reads it: level, value against the "
                                                  "bound that decides it, and the paragraph")
    n_alpha: float | None = Field(default=None, description="[g/rad] the n/α the short-period frequency "
                                                            "requirement's CAP = ω_n²/(n/α) was formed with")
    judged: bool = Field(default=True, description="false: the requirement could not be judged (no n/α, say); the "
                                                   "sentence says why, and passed is false without it being a fail")


class UsedDerivative(BaseModel):
    name: str
    value: float = Field(description="per rad, as entered into the model")
    axes: str = Field(description="axes of 'value' (as entered into the model)")
    given_axes: str = Field(description="axes the value was given or stored in (differs from 'axes' when rotated)")
    model_axes: str = Field(description="axes of the model's states (body, or stability for dimensional "
                                        "stability-axis input)")
    source: str | None = None
    kind: str | None = None
    points: list[dict[str, float | int | None]] = Field(default_factory=list, description="stored points and weights")
    note: str | None = None


class TrimOut(BaseModel):
    V: float = Field(description="[m/s]")
    rho: float = Field(description="[kg/m³]")
    mach: float | None
    qbar: float = Field(description="[Pa]")
    alpha_deg: float
    theta_deg: float
    phi_deg: float
    turn_rate_deg_s: float
    P0: float = Field(description="[rad/s]")
    Q0: float
    R0: float
    CL: float | None
    CD: float | None


class ModesResponse(BaseModel):
    modes: list[ModeOut]
    eigenvalues: list[Complex] = Field(description="all eigenvalues of the state matrix [1/s]")
    states: list[str]
    state_units: list[str]
    state_axes: str
    state_matrix: list[list[float]]
    control_matrix: list[list[float]]
    controls: list[str]
    decoupled: bool
    quartics: list[QuarticOut]
    trim: TrimOut
    derivatives_used: list[UsedDerivative]
    assumed_zero: list[str]
    not_used: list[str]
    criteria: list[VerdictOut]
    warnings: list[str]
