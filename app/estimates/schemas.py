"""Request and answer of ``POST /api/v1/estimate/datcom`` (docs/estimation.md, "Estimates on request")."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from app.formats.schemas import ImportReportOut
from app.ingest.options import OnConflict


class Conditions(BaseModel):
    model_config = ConfigDict(extra="forbid")
    mach: list[float] = Field(min_length=1, max_length=20, description="Mach numbers (subsonic)")
    alpha_deg: list[float] = Field(min_length=1, max_length=40, description="angles of attack [deg]")


class EstimateRequest(BaseModel):
    """A stored configuration's latest geometry and the flight conditions to estimate at."""

    model_config = ConfigDict(extra="forbid")
    configuration: str = Field(description="configuration slug (its latest geometry is used)")
    conditions: Conditions
    source: str | None = Field(default=None, description="source slug for the estimate (created when new)")
    on_conflict: OnConflict = "reject"
    dry_run: bool = Field(default=False, description="answer the tables, store nothing")


class EstimateTables(BaseModel):
    """The estimate itself: one value per Mach [1/rad] (constant over the α of the linear range it is given at)."""

    configuration: str = Field(description="the build-up estimated, e.g. WING-BODY-HORIZONTAL TAIL")
    mach: list[float]
    alpha_deg: list[float]
    values: dict[str, list[float]] = Field(description="canonical name -> one value per Mach [1/rad]")
    sections: dict[str, list[str]] = Field(description="canonical name -> the DATCOM sections it comes from")
    parts: dict[str, list[float]] = Field(description="intermediate quantities of the build-up, per Mach")
    notes: list[str] = Field(description="every input default assumed and every approximation used")


class EstimateReportOut(ImportReportOut):
    estimate: EstimateTables | None = Field(description="the tables estimated (none when the deck was refused)")
