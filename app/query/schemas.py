"""Shapes of the query API (curves, compare, conversions, data quality)."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from app.dynamics.axes import AxisSystem
from app.schemas_common import Num

XVar = Literal["alpha_deg", "mach", "beta_deg", "offset_x", "offset_y", "offset_z"]


class CurvePoint(BaseModel):
    """One stored value; the x variable's name is a key (``alpha_deg`` by default)."""

    model_config = ConfigDict(extra="allow")
    value: float = Field(description="per rad (or per deg when asked) for derivatives; absolute for coefficients")
    uncertainty: float | None = Field(description="1-σ in the same units")
    batch: int
    mach: float
    alpha_deg: float
    beta_deg: float
    offset_x: float | None = None
    offset_y: float | None = None
    offset_z: float | None = None
    k: float | None = None
    amplitude_deg: float | None = None
    delta_deg: float | None = None
    reynolds: float | None = None
    note: str | None = None


class Series(BaseModel):
    source: str
    kind: str = Field(description="measured | estimated | cfd | illustrative")
    coefficient: str
    axes: str = Field(description="axes of the values as returned")
    units: str = Field(description="per_rad | per_deg (derivatives), absolute (coefficients)")
    points: list[CurvePoint]


class NearMiss(BaseModel):
    """What one source stores near an index value a curve asked for and found nothing at."""

    source: str
    field: str = Field(description="the index held fixed: mach, beta_deg, alpha_deg, offset_x, offset_y, offset_z")
    asked: float | None
    stored: list[float] = Field(description="the source's stored values of that index for the coefficients asked, "
                                            "nearest first (at most 3)")


class CurvesOut(BaseModel):
    configuration: str
    x: XVar
    fixed: dict[str, float | None] = Field(description="the index values held fixed")
    series: list[Series]
    nearest: list[NearMiss] = Field(default_factory=list, description=(
        "only when no series matched: per source, the stored values nearest to each fixed index value that the "
        "source does not store (curves at Mach 0.24 where 0.242 is stored answer 200, no series, and this)"))


class ComparePoint(BaseModel):
    x: float
    values: dict[str, float]
    uncertainties: dict[str, float | None]
    difference: float = Field(description="last source minus first source")
    combined_uncertainty: float | None = Field(description="sqrt(σ1² + σ2²) of the first and last source")
    exceeds: bool | None = Field(description="|difference| above the combined uncertainty; null when unknown")


class CompareOut(BaseModel):
    configuration: str
    coefficient: str
    x: XVar
    sources: list[str]
    points: list[ComparePoint]
    max_abs_difference: float | None
    exceeding: int
    ratio_median: float | None = Field(description="median of last/first: near 57.3 or 1/57.3 suggests a per-degree mix-up")
    unit_suspect: bool


class ConvertAxesIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    alpha_deg: Num = Field(ge=-90, le=90, description="reference angle of attack α0 of the rotation [deg]")
    from_axes: AxisSystem = Field(alias="from")
    to_axes: AxisSystem = Field(alias="to")
    derivatives: dict[str, Num] = Field(description="canonical names, per rad; coefficients Cl, Cn allowed too")


class ConvertUnitsIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    from_units: Literal["per_rad", "per_deg"] = Field(alias="from")
    to_units: Literal["per_rad", "per_deg"] = Field(alias="to")
    derivatives: dict[str, Num]


class ConvertMrpIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    dx: Num = Field(description="new MRP minus old, along x (forward) of the data's axes [m]")
    dz: Num = Field(default=0.0, description="new MRP minus old, along z (down) [m]")
    b: Num = Field(ge=1e-6, description="lateral reference length [m] (a micron at least: dx/b must be finite)")
    c: Num = Field(ge=1e-6, description="longitudinal reference length [m] (a micron at least)")
    axes: AxisSystem = Field(default="stability")
    alpha_deg: Num = Field(default=0.0, description="α0 of body-axis data (resolves lift and drag) [deg]")
    coefficients: dict[str, Num] = Field(default_factory=dict, description="reference CL, CD (for the lift/drag terms)")
    derivatives: dict[str, Num] = Field(description="about the old MRP, per rad")


class ConvertCombinedIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    alpha_deg: Num = Field(description="α0 at which cos α / sin α factors are evaluated [deg]")
    k: Num | None = Field(default=None, ge=0, description="reduced frequency for k² forms")
    derivatives: dict[str, Num] = Field(description="parts and/or combined forms, per rad")


class ConvertOut(BaseModel):
    derivatives: dict[str, float]
    notes: list[str] = Field(default_factory=list)


class SymmetryFinding(BaseModel):
    source: str
    coefficient: str
    parity: Literal["even", "odd"] = Field(description="even: C(+β) = C(−β); odd: C(+β) = −C(−β) (Orlik-Rückemann Fig. 9)")
    mach: float
    beta_deg: float = Field(description="|β| of the pair [deg]")
    offset: tuple[float | None, float | None, float | None]
    points: int
    max_violation: float = Field(description="largest |C(+β) ∓ C(−β)| in the value's units")
    max_relative: float = Field(description="max_violation / max |C|")
    worst_alpha_deg: float
    flagged: bool


class UnitSuspect(BaseModel):
    coefficient: str
    sources: tuple[str, str]
    points: int
    median_ratio: float
    flagged: bool


class QualityOut(BaseModel):
    configuration: str
    tolerance: float = Field(description="relative size above which a symmetry violation is flagged")
    symmetry: list[SymmetryFinding]
    unit_suspects: list[UnitSuspect]


class IndexEntry(BaseModel):
    name: str
    count: int


class SourceEntry(BaseModel):
    slug: str
    kind: str
    name: str
    count: int


class IndexOut(BaseModel):
    """What is stored for a configuration (optionally for some coefficients): the dashboard's choices."""

    configuration: str
    coefficients: list[IndexEntry]
    machs: list[float]
    betas: list[float]
    offsets: list[tuple[float | None, float | None, float | None]]
    sources: list[SourceEntry]
    alpha_range: tuple[float, float] | None
