"""Request and response shapes of /api/v1/analysis (units in every description)."""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from app.config import get_settings
from app.schemas_common import MAX_DERIVATIVES, DerivativeValue, Num, Slug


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
    mach: Num | None = Field(default=None, gt=0, lt=30, description="Mach number")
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
    axes: Literal["body", "stability"] = Field(
        default="stability", description="axes the derivatives are given in: Cl/Cn and p/r of non-dimensional ones; "
                                         "every dimensional one (the model is then built in those axes)")
    coefficients: dict[str, DerivativeValue] = Field(default_factory=dict, max_length=6,
                                                  description="reference CL, CD (and CY, Cl, Cm, Cn)")
    derivatives: dict[str, DerivativeValue] | None = Field(default=None, max_length=MAX_DERIVATIVES,
                                                          description="non-dimensional, canonical names, per rad")
    uncertainties: dict[str, DerivativeValue] = Field(default_factory=dict, max_length=MAX_DERIVATIVES,
                                                   description="1-σ per derivative (same units as the values)")
    dimensional: dict[str, DerivativeValue | bool] | None = Field(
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


class ModeOut(BaseModel):
    name: str = Field(description="short_period|phugoid|roll|spiral|dutch_roll|roll_spiral|coupled")
    eigenvalue: Complex = Field(description="[1/s]; one entry per conjugate pair (im > 0)")
    wn: float = Field(description="undamped natural frequency [rad/s]")
    zeta: float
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
    block: str
    A: float
    B: float
    C: float
    D: float
    E: float
    routh_discriminant: float
    stable_by_routh: bool


class VerdictOut(BaseModel):
    criterion: str
    paragraph: str
    mode: str
    quantity: str
    value: float | None
    level: int | None
    passed: bool
    limits: str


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


class _ModelRequest(BaseModel):
    """The model part shared by every analysis: exactly one of ``stored`` and ``inline`` (as for modes)."""

    model_config = ConfigDict(extra="forbid")
    stored: StoredModel | None = None
    inline: InlineModel | None = None
    criteria: CriteriaIn | None = None

    @model_validator(mode="after")
    def _exactly_one(self) -> _ModelRequest:
        if (self.stored is None) == (self.inline is None):
            raise ValueError("give exactly one of 'stored' or 'inline'")
        return self

    def modes_request(self) -> ModesRequest:
        return ModesRequest(stored=self.stored, inline=self.inline, criteria=self.criteria)


class RootLocusRequest(_ModelRequest):
    derivative: str | None = Field(default=None, description="the derivative to sweep (canonical or dimensional name)")
    derivatives: list[str] | None = Field(default=None, max_length=20, description="several derivatives: one locus each")
    range: tuple[DerivativeValue, DerivativeValue] | None = Field(
        default=None, description="[lo, hi] per rad; default ±1000 for moment rate derivatives, ±500 for force and "
                                  "cross-coupling (AEDC missile sensitivity)")
    steps: int = Field(default=201, ge=2, le=10_000, description="number of values in the sweep")
    zeta_target: Num | None = Field(default=None, ge=-1, le=1, description="also find where a mode's ζ crosses this value")
    format: Literal["points", "columnar"] = Field(
        default="points", description="points: one object per locus point (as before); columnar: one array per branch "
                                      "and quantity, mode names run-length encoded (RootLocusColumnarResponse). "
                                      "Accept: application/vnd.apache.arrow.stream gives an Arrow IPC stream instead")

    @model_validator(mode="after")
    def _budget(self) -> RootLocusRequest:
        """Derivatives × steps within STABDB_ANALYSIS_MAX_POINTS, checked before any work starts."""
        n = (1 if self.derivative else 0) + len(self.derivatives or [])
        limit = get_settings().analysis_max_points
        if n * self.steps > limit:
            raise ValueError(f"{n} derivatives × {self.steps} steps = {n * self.steps} locus points, over the budget of "
                             f"{limit} per request (STABDB_ANALYSIS_MAX_POINTS)")
        return self


class LocusPointOut(BaseModel):
    value: float = Field(description="derivative value [per rad]")
    re: float = Field(description="[1/s]")
    im: float = Field(description="[rad/s]")
    mode: str
    wn: float = Field(description="[rad/s]")
    zeta: float


class BranchOut(BaseModel):
    mode: str = Field(description="mode name at the nominal value")
    upper: bool = Field(description="the ω ≥ 0 member of its conjugate pair at the nominal value (or a real root)")
    points: list[LocusPointOut]


class RootOut(BaseModel):
    re: float
    im: float
    mode: str


class NominalOut(BaseModel):
    value: float
    roots: list[RootOut]


class CrossingOut(BaseModel):
    value: float = Field(description="derivative value [per rad], found by Brent's method")
    mode: str
    direction: str
    re: float
    im: float


class LocusOut(BaseModel):
    derivative: str
    range: tuple[float, float]
    steps: int
    branches: list[BranchOut]
    nominal: NominalOut
    neutral: list[CrossingOut] = Field(description="values where a mode's real part crosses zero")
    zeta_crossings: list[CrossingOut] = Field(default_factory=list)


class ColumnarBranchOut(BaseModel):
    mode: str = Field(description="mode name at the nominal value")
    upper: bool
    re: list[float] = Field(description="[1/s], one per swept value")
    im: list[float] = Field(description="[rad/s]")
    wn: list[float] = Field(description="[rad/s]")
    zeta: list[float]
    modes: list[tuple[str, int]] = Field(description="the mode name along the branch, run-length encoded: (name, count)")


class ColumnarLocusOut(BaseModel):
    derivative: str
    range: tuple[float, float]
    steps: int
    values: list[float] = Field(description="the swept derivative values [per rad], shared by every branch")
    branches: list[ColumnarBranchOut]
    nominal: NominalOut
    neutral: list[CrossingOut]
    zeta_crossings: list[CrossingOut] = Field(default_factory=list)


class RootLocusColumnarResponse(ColumnarLocusOut):
    loci: list[ColumnarLocusOut] | None = None
    warnings: list[str]


class RootLocusResponse(LocusOut):
    loci: list[LocusOut] | None = Field(
        default=None, description="with several derivatives, one locus per derivative (the first is also at top level); "
                                  "null when one derivative was asked for (the answer is its locus)")
    warnings: list[str]


class SensitivityRequest(_ModelRequest):
    derivatives: list[str] | None = Field(default=None, max_length=200,
                                          description="default: every derivative the model uses or lists as zero")


class ModeSensitivityOut(BaseModel):
    mode: str
    dlambda: Complex = Field(description="∂λ/∂d [1/s per unit derivative]")
    dwn: float = Field(description="∂ω_n/∂d")
    dzeta: float = Field(description="∂ζ/∂d")
    shift: float = Field(description="relative ω_n change for the test change")
    dzeta_test: float = Field(description="ζ change for the test change")


class DerivativeSensitivityOut(BaseModel):
    name: str
    value: float
    delta: float = Field(description="test change: 10 % of the value, or 1 per rad where it is zero")
    verdict: str
    matters_for: list[str]
    modes: list[ModeSensitivityOut]


class TermRatioOut(BaseModel):
    equation: str
    expression: str
    rate_ratio: str
    r_over_q: float
    value: float | None


class SensitivityResponse(BaseModel):
    modes: list[ModeOut]
    derivatives: list[DerivativeSensitivityOut]
    ranking: dict[str, list[str]] = Field(description="per mode, derivatives from most to least influential")
    thresholds: dict[str, float]
    term_ratios: list[TermRatioOut]
    warnings: list[str]


class CorrelationIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    a: str
    b: str
    rho: Num = Field(ge=-1, le=1)


class UncertaintyRequest(_ModelRequest):
    samples: int = Field(default=2000, ge=1, le=50_000,
                         description="Monte-Carlo samples, solved as one batched eigenproblem")
    seed: int = Field(default=0, description="random seed (results are reproducible)")
    uncertainties: dict[str, DerivativeValue] | None = Field(default=None, max_length=MAX_DERIVATIVES,
                                                   description="1-σ per derivative; overrides stored/inline values")
    correlations: list[CorrelationIn] = Field(default_factory=list, max_length=MAX_DERIVATIVES)
    cloud_points: int = Field(default=500, ge=0, le=50_000, description="samples per mode returned for plotting")


class ModeCloudOut(BaseModel):
    mode: str
    nominal: Complex
    quantile_levels: list[float]
    quantiles: dict[str, list[float]] = Field(description="ω_n [rad/s], ζ, T½ [s], T2 [s] at the quantile levels")
    p_unstable: float
    p_fails_one_cycle: float | None
    p_fails_level1: float | None = Field(description="with criteria: probability of missing MIL-F-8785C Level 1")
    cloud: list[Complex]


class UncertaintyResponse(BaseModel):
    samples: int
    sigma: dict[str, float]
    modes: list[ModeCloudOut]
    warnings: list[str]


class InputIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    control: Literal["de", "da", "dr"] = Field(default="de", description="elevator/pitch, aileron/roll, rudder/yaw control")
    shape: Literal["doublet", "step", "pulse"] = "doublet"
    amplitude_deg: Num = Field(default=1.0, ge=-90, le=90, description="[deg]")
    width: Num = Field(default=0.5, gt=0, le=3600, description="pulse or half-doublet length [s]")
    start: Num = Field(default=0.0, ge=0, le=3600, description="[s]")


class ResponseRequest(_ModelRequest):
    input: InputIn | None = Field(default=None, description="a control input (the model needs that control's derivatives)")
    initial: dict[str, DerivativeValue] | None = Field(default=None, max_length=8,
                                                    description="initial perturbation per state (SI: m/s, rad/s, rad)")
    duration: Num = Field(default=10.0, gt=0, le=3600, description="[s]")
    dt: Num = Field(default=0.01, ge=1e-5, le=60, description="output and hold step [s]")
    overrides: dict[str, DerivativeValue] = Field(default_factory=dict, max_length=MAX_DERIVATIVES,
                                                 description="derivative values to use instead of nominal")

    @model_validator(mode="after")
    def _budget(self) -> ResponseRequest:
        """duration / dt samples within STABDB_ANALYSIS_MAX_POINTS, checked before any work starts."""
        n = math.ceil(self.duration / self.dt) + 1
        limit = get_settings().analysis_max_points * 5
        if n > limit:
            raise ValueError(f"duration {self.duration:g} s at dt {self.dt:g} s is {n} samples, over the budget of {limit} "
                             "per request (5 × STABDB_ANALYSIS_MAX_POINTS)")
        return self


class ResponseOut(BaseModel):
    t: list[float]
    states: dict[str, list[float]] = Field(description="perturbations: u, v, w [m/s], p, q, r [rad/s], phi, theta [rad]")
    alpha_deg: list[float] = Field(description="Δα [deg]")
    beta_deg: list[float] = Field(description="Δβ [deg]")
    controls: dict[str, list[float]] = Field(description="[rad]")
    warnings: list[str]
