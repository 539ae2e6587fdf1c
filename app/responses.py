"""Every way a route answers, in one place: JSON serialised once and the media types (the one answer of a write
through the ingest path is the ingest package's: app/ingest/responses.py)."""

from __future__ import annotations

from typing import Any

import pydantic_core
from fastapi import Response
from pydantic import BaseModel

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
