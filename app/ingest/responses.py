"""The one answer of a write through the ingest path (CSV upload, JSON values, a file import, an estimate)."""

from __future__ import annotations

from typing import Any

from fastapi.responses import JSONResponse
from pydantic import BaseModel

from app import metrics
from app.errors import envelope
from app.ingest.report import IngestReport
from app.ingest.schemas import IngestReportOut


def report_response(report: IngestReport, shown: dict[str, Any] | None = None,
                    schema: type[BaseModel] = IngestReportOut) -> JSONResponse:
    """Committed: 201; dry run or already ingested: 200; rejected: a 422 envelope carrying the report.
    ``shown``/``schema``: a richer report to answer with (an import's), default the ingest report itself."""
    body = schema.model_validate(report.as_dict() if shown is None else shown).model_dump(mode="json")
    metrics.count_report(report.status, report.inserted, report.replaced, report.skipped)
    if report.status == "rejected":
        return envelope(422, "rejected", report.message or "rejected", body["errors"], report=body)
    return JSONResponse(status_code=201 if report.status == "committed" else 200, content=body)
