from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, ConfigDict, Field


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
