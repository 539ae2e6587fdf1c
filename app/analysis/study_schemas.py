"""Request and response shapes of the studies under /api/v1/analysis: root locus, sensitivity, uncertainty, time
response (units in every description). Each study takes the model as a modes request does (app/analysis/schemas.py).
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, StrictInt, model_validator

from app.analysis.schemas import (
    Complex,
    CriteriaIn,
    InlineModel,
    ModeOut,
    ModesRequest,
    StoredModel,
)
from app.config import get_settings
from app.schemas_common import MAX_DERIVATIVES, DerivativeNumber, Num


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
    range: tuple[DerivativeNumber, DerivativeNumber] | None = Field(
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
    samples: StrictInt = Field(default=2000, ge=1, le=50_000,
                         description="Monte-Carlo samples, solved as one batched eigenproblem")
    seed: StrictInt = Field(default=0, description="random seed (results are reproducible)")
    uncertainties: dict[str, DerivativeNumber] | None = Field(default=None, max_length=MAX_DERIVATIVES,
                                                   description="1-σ per derivative; overrides stored/inline values")
    correlations: list[CorrelationIn] = Field(default_factory=list, max_length=MAX_DERIVATIVES)
    cloud_points: StrictInt = Field(default=500, ge=0, le=50_000, description="samples per mode returned for plotting")
    format: Literal["points", "columnar"] = Field(
        default="points", description="points: each cloud sample an object {re, im} (as before); columnar: each "
                                      "mode's cloud as two arrays, cloud_re and cloud_im (UncertaintyColumnarResponse). "
                                      "Accept: application/vnd.apache.arrow.stream gives an Arrow IPC stream instead")


class _ModeCloudSummary(BaseModel):
    mode: str
    nominal: Complex
    quantile_levels: list[float]
    quantiles: dict[str, list[float | None]] = Field(
        description="ω_n [rad/s], ζ, T½ [s], T2 [s] at the quantile levels; null where the quantity is undefined "
                    "(a stable mode's T2, an unstable one's T½)")
    p_unstable: float
    p_fails_one_cycle: float | None
    p_fails_level1: float | None = Field(description="with criteria: probability of missing MIL-F-8785C Level 1 "
                                                     "(the short-period frequency requirement, 3.2.2.1.1, left out: "
                                                     "the samples carry no n/α)")


class ModeCloudOut(_ModeCloudSummary):
    cloud: list[Complex]


class UncertaintyResponse(BaseModel):
    samples: int
    sigma: dict[str, float]
    modes: list[ModeCloudOut]
    warnings: list[str]


class ModeCloudColumnarOut(_ModeCloudSummary):
    cloud_re: list[float] = Field(description="[1/s], one per returned sample")
    cloud_im: list[float] = Field(description="[rad/s]")


class UncertaintyColumnarResponse(BaseModel):
    samples: int
    sigma: dict[str, float]
    modes: list[ModeCloudColumnarOut]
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
    initial: dict[str, DerivativeNumber] | None = Field(default=None, max_length=8,
                                                    description="initial perturbation per state (SI: m/s, rad/s, rad)")
    duration: Num = Field(default=10.0, gt=0, le=3600, description="[s]")
    dt: Num = Field(default=0.01, ge=1e-5, le=60, description="output and hold step [s]")
    overrides: dict[str, DerivativeNumber] = Field(default_factory=dict, max_length=MAX_DERIVATIVES,
                                                 description="derivative values to use instead of nominal")
    format: Literal["columnar"] = Field(
        default="columnar", description="the answer is columnar already: one array per quantity, sharing t. "
                                        "Accept: application/vnd.apache.arrow.stream gives an Arrow IPC stream instead")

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
