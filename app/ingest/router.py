from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Depends, File, Form, Header, Path, Query, Request, UploadFile
from fastapi.responses import JSONResponse
from sqlalchemy import select

from app.auth.deps import WriterDep, writer
from app.deps import SessionDep
from app.derivatives.models import IngestBatch
from app.dynamics.axes import AxisSystem
from app.errors import ERROR_RESPONSES, ErrorEnvelope, NotFound, Unsupported
from app.ingest import process, service
from app.ingest.options import AngleUnits, DerivativeUnits, IngestOptions, OnConflict
from app.ingest.responses import report_response
from app.ingest.schemas import BatchOut, DerivativeWrite, IngestReportOut, RollbackOut
from app.schemas_common import FormBool
from app.uploads import spooled

router = APIRouter(prefix="/api/v1", tags=["ingest"], responses=ERROR_RESPONSES)
_UPLOAD_RESPONSES: dict[int | str, dict[str, object]] = {
    200: {"model": IngestReportOut, "description": "dry run or already ingested"},
    503: {"model": ErrorEnvelope, "description": "the ingest process died during the ingest; nothing of it was "
                                                 "written (see Retry-After)"}}


@router.post("/ingest", summary="Ingest a CSV file (long or wide shape), all or nothing",
             response_model=IngestReportOut, status_code=201,
             responses=_UPLOAD_RESPONSES)
def ingest(
    who: WriterDep,
    file: UploadFile = File(description="CSV, UTF-8 (BOM allowed), comma or semicolon"),
    configuration: str | None = Form(default=None, description="configuration slug (wide files)"),
    source: str | None = Form(default=None, description="source slug (wide files)"),
    on_conflict: OnConflict = Form(default="reject"),
    units: DerivativeUnits = Form(default="per_rad", description="derivative units of the file"),
    angle_units: AngleUnits = Form(default="deg", description="units of alpha_deg and beta_deg"),
    axes: AxisSystem = Form(default="body", description="axis system of rows without one"),
    dry_run: Annotated[FormBool, Form(description="validate and report, write nothing")] = False,
) -> JSONResponse:
    with spooled(file) as (path, sha256):
        opts = IngestOptions(configuration=configuration, source=source, on_conflict=on_conflict, units=units,
                             angle_units=angle_units, axes=axes, dry_run=dry_run)
        report = process.ingest_path(path, file.filename or "upload.csv", opts, created_by=who.label, sha256=sha256)
    return report_response(report)


STREAM_TYPES = ("text/csv", "text/plain", "application/octet-stream", "application/vnd.apache.parquet")
_STREAM_BODY = {"required": True, "description": "the file itself, CSV (UTF-8, BOM allowed) or Parquet",
                "content": {t: {"schema": {"type": "string", "format": "binary"}} for t in STREAM_TYPES}}


@router.post("/ingest/stream", summary="Ingest a file sent as the request body, parsed and written as it arrives",
             response_model=IngestReportOut, status_code=201, openapi_extra={"requestBody": _STREAM_BODY},
             responses=_UPLOAD_RESPONSES,
             description="The same ingest and report as `POST /api/v1/ingest`, with the options as query "
                         "parameters and the file as the whole body (no multipart framing): the ingest starts "
                         "on the first block and runs while the rest is sent. A body over STABDB_MAX_UPLOAD_MB "
                         "is a 413 and nothing is written; so is a client that goes away before the end.")
async def ingest_stream(
    request: Request,
    who: WriterDep,
    content_type: Annotated[str, Header(description=f"one of {', '.join(STREAM_TYPES)}")],
    file_name: Annotated[str, Query(max_length=255, description="the file's name, for the report and batch")
                         ] = "upload.csv",
    configuration: Annotated[str | None, Query(description="configuration slug (wide files)")] = None,
    source: Annotated[str | None, Query(description="source slug (wide files)")] = None,
    on_conflict: OnConflict = "reject",
    units: Annotated[DerivativeUnits, Query(description="derivative units of the file")] = "per_rad",
    angle_units: Annotated[AngleUnits, Query(description="units of alpha_deg and beta_deg")] = "deg",
    axes: Annotated[AxisSystem, Query(description="axis system of rows without one")] = "body",
    dry_run: Annotated[bool, Query(description="validate and report, write nothing")] = False,
) -> JSONResponse:
    media = content_type.split(";")[0].strip().lower()
    if media not in STREAM_TYPES:
        raise Unsupported(f"Content-Type must be one of {', '.join(STREAM_TYPES)}, not {media!r}",
                          [{"field": "Content-Type", "value": media, "message": f"one of {', '.join(STREAM_TYPES)}"}])
    opts = IngestOptions(configuration=configuration, source=source, on_conflict=on_conflict, units=units,
                         angle_units=angle_units, axes=axes, dry_run=dry_run)
    report = await process.ingest_body(request.stream(), file_name, opts, created_by=who.label)
    return report_response(report)


@router.post("/derivatives", summary="Write values (validated like a CSV ingest; one batch, all or nothing)",
             response_model=IngestReportOut, status_code=201, tags=["derivatives"],
             responses={200: {"model": IngestReportOut, "description": "a dry run, or values already ingested"}})
def write_derivatives(who: WriterDep, body: DerivativeWrite) -> JSONResponse:
    rows = [v.model_dump() for v in body.values]
    report = service.ingest_rows(rows, "api", IngestOptions(on_conflict=body.on_conflict, dry_run=body.dry_run),
                                 created_by=who.label)
    return report_response(report)


@router.get("/ingest", response_model=list[BatchOut], summary="List ingest batches, newest first")
def list_batches(db: SessionDep) -> list[BatchOut]:
    return [BatchOut.model_validate(b) for b in db.scalars(select(IngestBatch).order_by(IngestBatch.id.desc()))]


@router.get("/ingest/{batch:int}", response_model=BatchOut, summary="One ingest batch")
def get_batch(db: SessionDep, batch: int = Path(ge=1)) -> BatchOut:
    row = db.get(IngestBatch, batch)
    if row is None:
        raise NotFound(f"no ingest batch {batch}", [{"field": "batch", "value": batch, "message": "unknown"}])
    return BatchOut.model_validate(row)


@router.delete("/ingest/{batch:int}", response_model=RollbackOut, summary="Roll a batch back, restoring what it replaced",
               dependencies=[Depends(writer)])
def rollback(batch: int = Path(ge=1)) -> RollbackOut:
    return RollbackOut(**service.rollback_batch(batch))
