"""Request and response shapes of POST /api/v1/analysis/envelope: the modes and MIL-F-8785C levels at every
flight condition of a stored configuration's grid (units in every description; docs/envelope.md)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from app.analysis.schemas import Complex, CriteriaIn, MissingPolicy, RealRootOut, VerdictOut
from app.analysis.study_schemas import RootLocusRequest
from app.schemas_common import Num, Slug

MAX_AXIS = 200  # values on one axis of the grid
Mach = Annotated[Num, Field(ge=1e-3, lt=30)]  # as ConditionIn.mach
Alpha = Annotated[Num, Field(gt=-90, lt=90)]
Altitude = Annotated[Num, Field(ge=-5000, le=80000)]


class EnvelopeGrid(BaseModel):
    """Which flight conditions: the stored Mach × α grid at one altitude, or Mach × altitude with the trim solved."""

    model_config = ConfigDict(extra="forbid")
    grid: Literal["mach_alpha", "mach_altitude"] = Field(
        default="mach_alpha", description="mach_alpha: the stored Mach × α grid at one altitude (V from Mach and the "
                                          "ISA); mach_altitude: Mach × altitude with the trim α solved at each")
    altitude: Num | None = Field(default=None, ge=-5000, le=80000,
                                 description="mach_alpha: the geopotential altitude of every condition [m] (ISA)")
    altitudes: list[Altitude] | None = Field(default=None, min_length=1, max_length=MAX_AXIS,
                                             description="mach_altitude: the altitudes [m] (ISA)")
    mach: list[Mach] | None = Field(default=None, min_length=1, max_length=MAX_AXIS,
                                    description="the Mach numbers (default: every Mach stored for the configuration)")
    alpha_deg: list[Alpha] | None = Field(default=None, min_length=1, max_length=MAX_AXIS,
                                          description="mach_alpha: the α [deg] (default: every α stored)")

    @model_validator(mode="after")
    def _grid(self) -> EnvelopeGrid:
        if self.grid == "mach_alpha":
            if self.altitude is None:
                raise ValueError("grid mach_alpha needs 'altitude' [m]")
            if self.altitudes is not None:
                raise ValueError("'altitudes' belongs to grid mach_altitude; give 'altitude'")
        else:
            if not self.altitudes:
                raise ValueError("grid mach_altitude needs 'altitudes' [m]")
            if self.altitude is not None or self.alpha_deg is not None:
                raise ValueError("grid mach_altitude solves α at each condition: give 'altitudes', not 'altitude' "
                                 "or 'alpha_deg'")
        return self


class EnvelopeRequest(EnvelopeGrid, MissingPolicy):
    """The stored model of a modes request without its flight condition, and the grid of conditions to take it to."""

    model_config = ConfigDict(extra="forbid")
    configuration: Slug = Field(description="configuration slug")
    mass_case: str | None = Field(default=None, description="mass case name (default: the first)")
    sources: list[Slug] | None = Field(
        default=None, description="source precedence (default: measured > cfd > estimated > illustrative); the stored "
                                  "grid is read from these sources")
    beta_deg: Num = Field(default=0.0, ge=-90, le=90, description="sideslip of the stored data to use [deg]")
    offset: tuple[Num, Num, Num] | None = Field(default=None, description="formation offset (x, y, z); null = single vehicle")
    combined: Literal["pure_rate", "split"] = Field(default="pure_rate", description="combined forms, as in a modes request")
    extrapolate: Literal["none", "nearest"] = Field(default="none", description="outside the stored data: assume "
                                                                                "zero, or clamp (as in a modes request)")
    fill_missing: Literal["none", "estimate"] = Field(default="none", description="as in a modes request")
    gamma_deg: Num = Field(default=0.0, ge=-90, le=90, description="climb angle [deg] at every condition")
    load_factor: Num = Field(default=1.0, ge=1.0, le=100.0, description="n of a steady level coordinated turn [g]")
    criteria: CriteriaIn = Field(description="MIL-F-8785C class and category the levels are given for")


class EnvelopeModeOut(BaseModel):
    """A mode at one condition, as the modes answer gives it (without its eigenvector)."""

    name: str = Field(description="short_period|phugoid|roll|spiral|dutch_roll|roll_spiral|coupled")
    eigenvalue: Complex = Field(description="[1/s]; as in the modes answer")
    wn: float = Field(description="undamped natural frequency [rad/s]")
    zeta: float = Field(description="damping ratio")
    overdamped: bool
    roots: list[RealRootOut] = Field(description="an overdamped pair: both real roots, fast first")
    period: float | None = Field(description="[s]")
    t_half: float | None = Field(description="time to half amplitude [s]")
    t_double: float | None = Field(description="time to double amplitude [s]")
    cycles_to_half: float | None
    time_constant: float | None = Field(description="1/|σ| of a real root [s]")
    stable: bool
    warnings: list[str] = Field(description="assumed-zero derivatives this mode's eigenvector involves")


class EnvelopeConditionOut(BaseModel):
    mach: float
    altitude: float = Field(description="[m] (ISA)")
    alpha_deg: float | None = Field(description="reference α [deg]: the grid's, or the trim α solved (null when the "
                                                "condition could not be analysed)")
    analysed: bool = Field(description="false: the modes request at this condition is refused ('error' says why)")
    error: str | None = Field(default=None, description="the 422 message POST /modes gives at this condition")
    V: float | None = Field(default=None, description="true airspeed [m/s]")
    rho: float | None = Field(default=None, description="air density [kg/m³]")
    modes: list[EnvelopeModeOut] = Field(default_factory=list)
    verdicts: list[VerdictOut] = Field(default_factory=list, description="as the modes answer's 'criteria'")
    warnings: list[str] = Field(default_factory=list, description="the modes answer's warnings (trim, suspect values, "
                                                                  "assumed zeros on request, …)")
    assumed_zero: list[str] = Field(default_factory=list, description="the modes answer's assumed_zero")
    derived: list[str] = Field(default_factory=list, description="each derivative derived from a coefficient table: "
                                                                 "its name and how")


class EnvelopeMapOut(BaseModel):
    """One map of the envelope: a verdict (criterion on a mode's quantity) that gives a level somewhere."""

    criterion: str
    mode: str
    quantity: str
    paragraph: str


class EnvelopeResponse(BaseModel):
    configuration: str = Field(description="slug")
    name: str = Field(description="the configuration's name")
    grid: Literal["mach_alpha", "mach_altitude"]
    mach: list[float] = Field(description="the x axis")
    alpha_deg: list[float] = Field(description="mach_alpha: the y axis [deg]; empty for mach_altitude")
    altitude: list[float] = Field(description="[m]: the one altitude (mach_alpha), or the y axis (mach_altitude)")
    criteria: CriteriaIn
    maps: list[EnvelopeMapOut]
    conditions: list[EnvelopeConditionOut] = Field(description="Mach-major: every y value at the first Mach, then the next")
    warnings: list[str]


class ReportRequest(RootLocusRequest):
    """The report's body: a root-locus request, and optionally the envelope map of its stored model."""

    envelope: EnvelopeGrid | None = Field(
        default=None, description="also draw the envelope map over this grid (needs 'stored' and 'criteria'): the "
                                  "stored model's configuration, mass case, sources, policies and motion (γ, n) at "
                                  "every condition")

    @model_validator(mode="after")
    def _envelope_needs(self) -> ReportRequest:
        if self.envelope is not None and (self.stored is None or self.criteria is None):
            raise ValueError("'envelope' needs a 'stored' model and 'criteria' (the levels it maps)")
        return self
