from __future__ import annotations

from datetime import datetime
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, StrictBool

from app.derivatives.schemas import SuspectOut
from app.dynamics.axes import AxisSystem
from app.ingest.options import DerivativeUnits, OnConflict
from app.schemas_common import Finite, Slug

Angle = Annotated[float, Field(ge=-180, le=180, allow_inf_nan=False)]


class RowError(BaseModel):
    line: int | None = Field(description="1-based physical line in the file (item number for JSON writes)")
    column: str | None
    value: Any = None
    message: str


class IngestReportOut(BaseModel):
    status: str = Field(description="committed | dry_run | already_ingested | rejected")
    batch: int | None
    file_name: str
    sha256: str
    shape: str = Field(description="long | wide")
    on_conflict: str
    rows_total: int
    inserted: int
    replaced: int
    skipped: int
    error_count: int = Field(description="all errors found; `errors` holds the first 1000")
    errors: list[RowError]
    elapsed_s: float
    message: str
    suspects: list[SuspectOut] = Field(default_factory=list, description="α-sweeps of the batch flagged as suspect")


class BatchOut(BaseModel):
    model_config = ConfigDict(from_attributes=True)
    id: int
    file_name: str
    sha256: str
    kind: str
    status: str
    on_conflict: str
    rows_total: int
    rows_inserted: int
    rows_replaced: int
    rows_skipped: int
    created_at: datetime
    created_by: str
    rolled_back_at: datetime | None


class RollbackOut(BaseModel):
    batch: int
    status: str
    removed: int = Field(description="values the batch had inserted, now moved to the history")
    restored: int = Field(description="values the batch had replaced, now back in the store")
    history_rows: int


class DerivativeIn(BaseModel):
    """One value to write; the fields and units of the long CSV shape."""

    model_config = ConfigDict(extra="forbid")
    configuration: Slug
    source: Slug
    coefficient: str = Field(min_length=1, max_length=64)
    mach: Annotated[float, Field(ge=0, le=50, allow_inf_nan=False)]
    alpha_deg: Angle
    beta_deg: Annotated[float, Field(ge=-90, le=90, allow_inf_nan=False)]
    value: Finite
    uncertainty: Annotated[float, Field(ge=0, allow_inf_nan=False)] | None = None
    offset_x: Finite | None = None
    offset_y: Finite | None = None
    offset_z: Finite | None = None
    delta_deg: Angle | None = None
    k: Annotated[float, Field(ge=0, allow_inf_nan=False)] | None = None
    amplitude_deg: Annotated[float, Field(gt=0, le=90, allow_inf_nan=False)] | None = None
    reynolds: Annotated[float, Field(gt=0, allow_inf_nan=False)] | None = None
    axes: AxisSystem = "body"
    units: DerivativeUnits = "per_rad"


class DerivativeWrite(BaseModel):
    model_config = ConfigDict(extra="forbid")
    values: list[DerivativeIn] = Field(min_length=1, max_length=100_000)
    on_conflict: OnConflict = "reject"
    dry_run: StrictBool = False  # JSON true or false: 0 and "no" are refused, not read as false
