from __future__ import annotations

from pydantic import Field

from app.ingest.schemas import IngestReportOut


class ImportReportOut(IngestReportOut):
    """The ingest batch report, plus what the import created or reused."""

    format: str = Field(description="datcom | daveml | avl")
    configuration: str | None = Field(description="the configuration slug the values went to (the first, when several)")
    source: str | None = Field(description="the source slug the values went to (the first, when several)")
    configurations: list[str]
    sources: list[str]
    notes: list[str] = Field(description="what the file held that was not stored, and why")
