"""Every way a route answers, in one place: JSON serialised once, the media types, and the one answer of a write
through the ingest path (CSV upload, JSON values, a file import)."""

from __future__ import annotations

from typing import Any

import pydantic_core
from fastapi import Response
from fastapi.responses import JSONResponse
from pydantic import BaseModel

from app import metrics
from app.errors import envelope
from app.ingest.report import IngestReport
from app.ingest.schemas import IngestReportOut

JSON = "application/json"
CSV = "text/csv; charset=utf-8"
XML = "application/xml"
ARROW = "application/vnd.apache.arrow.stream"
MAT = "application/x-matlab-data"
PARQUET = "application/vnd.apache.parquet"


def json_response(data: BaseModel | Any, status_code: int = 200) -> Response:
    """Serialise an already-validated response model (or plain JSON data) once with pydantic-core, skipping
    FastAPI's re-validation. Endpoints keep ``response_model=`` so the OpenAPI schema still documents the shape."""
    content = data.model_dump_json() if isinstance(data, BaseModel) else pydantic_core.to_json(data)
    return Response(content=content, status_code=status_code, media_type=JSON)


def report_response(report: IngestReport, shown: dict[str, Any] | None = None,
                    schema: type[BaseModel] = IngestReportOut) -> JSONResponse:
    """Committed: 201; dry run or already ingested: 200; rejected: a 422 envelope carrying the report.
    ``shown``/``schema``: a richer report to answer with (an import's), default the ingest report itself."""
    body = schema.model_validate(report.as_dict() if shown is None else shown).model_dump(mode="json")
    metrics.count_report(report.status, report.inserted, report.replaced, report.skipped)
    if report.status == "rejected":
        return envelope(422, "rejected", report.message or "rejected", body["errors"], report=body)
    return JSONResponse(status_code=201 if report.status == "committed" else 200, content=body)
