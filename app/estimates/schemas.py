"""Request and answer of ``POST /api/v1/estimate/datcom`` (docs/estimation.md, "Estimates on request")."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

from app.formats.schemas import ImportReportOut
from app.ingest.options import OnConflict
from app.schemas_common import FormBool

Engine = Literal["stabdb", "digital-datcom", "both"]
ENGINE_DESCRIPTION = ("stabdb: our DATCOM methods; digital-datcom: the Digital DATCOM program the server is "
                      "configured with (STABDB_DATCOM) run on the deck, its print file stored as an estimated source; "
                      "both: the two, as two estimated sources of the one configuration")


def _blank_is_none(value: Any) -> Any:
    """An empty form field is a field not given (a browser's form sends its empty inputs)."""
    return None if isinstance(value, str) and not value.strip() else value


class EstimateForm(BaseModel):
    """The form fields beside the deck file of ``POST /api/v1/estimate/datcom`` (multipart), read as the import
    routes read theirs: strict booleans, the policies by name, unknown fields refused."""

    model_config = ConfigDict(extra="forbid")
    configuration: Annotated[str | None, BeforeValidator(_blank_is_none)] = Field(
        default=None, description="configuration slug (created from the deck when new)")
    source: Annotated[str | None, BeforeValidator(_blank_is_none)] = Field(
        default=None, description="source slug for the estimate (created when new)")
    on_conflict: OnConflict = "reject"
    dry_run: FormBool = Field(default=False, description="answer the tables, store nothing")
    case: Annotated[int | None, BeforeValidator(_blank_is_none)] = Field(
        default=None, ge=1, description="the deck's case to estimate (needed when several)")
    engine: Engine = Field(default="stabdb", description=ENGINE_DESCRIPTION)


class Conditions(BaseModel):
    model_config = ConfigDict(extra="forbid")
    mach: list[float] = Field(min_length=1, max_length=20, description="Mach numbers (subsonic)")
    alpha_deg: list[float] = Field(min_length=1, max_length=40, description="angles of attack [deg]")
    altitude_m: float | None = Field(default=None, ge=-500.0, le=20000.0, description=(
        "geometric altitude [m]: the drag polar (CD, CD_alpha) is estimated with the ISA's Reynolds number there; "
        "without it, no CD"))


class EstimateRequest(BaseModel):
    """A stored configuration's latest geometry and the flight conditions to estimate at."""

    model_config = ConfigDict(extra="forbid")
    configuration: str = Field(description="configuration slug (its latest geometry is used)")
    conditions: Conditions
    source: str | None = Field(default=None, description="source slug for the estimate (created when new)")
    on_conflict: OnConflict = "reject"
    dry_run: bool = Field(default=False, description="answer the tables, store nothing")
    engine: Engine = Field(default="stabdb", description="stabdb only: Digital DATCOM runs on a deck (send the deck "
                                                         "as a multipart file to use it)")


class EstimateTables(BaseModel):
    """The estimate itself [1/rad]: per Mach, one value per α of the linear range (the longitudinal derivatives
    and C_lp constant over it, the lateral ones varying with it)."""

    configuration: str = Field(description="the build-up estimated, e.g. WING-BODY-HORIZONTAL TAIL")
    mach: list[float]
    alpha_deg: list[float]
    values: dict[str, list[list[float]]] = Field(
        description="canonical name -> per Mach (as `mach`), one value per α (as `alpha_deg`) [1/rad]")
    sections: dict[str, list[str]] = Field(description="canonical name -> the DATCOM sections it comes from")
    parts: dict[str, list[float]] = Field(description="intermediate quantities of the build-up, per Mach")
    notes: list[str] = Field(description="every input default assumed and every approximation used")


class EstimateReportOut(ImportReportOut):
    estimate: EstimateTables | None = Field(description="the tables estimated (none when the deck was refused)")
