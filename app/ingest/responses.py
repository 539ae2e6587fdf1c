"""The one HTTP answer of an ingest, shared by every route that writes through the ingestion path (CSV
upload, JSON values): committed 201, dry run or already ingested 200, rejected a 422 envelope."""

from __future__ import annotations

from fastapi.responses import JSONResponse

from app.errors import envelope
from app.ingest import service
from app.ingest.schemas import IngestReportOut


def report_response(report: service.IngestReport) -> JSONResponse:
    """Committed: 201; dry run or already ingested: 200; rejected: 422 envelope with the report."""
    body = IngestReportOut.model_validate(report.as_dict()).model_dump(mode="json")
    if report.status == "rejected":
        return envelope(422, "rejected", report.message or "rejected", body["errors"], report=body)
    return JSONResponse(status_code=201 if report.status == "committed" else 200, content=body)
