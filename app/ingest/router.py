from __future__ import annotations

from typing import Literal

from fastapi import APIRouter, Depends, File, Form, Path, UploadFile
from fastapi.responses import JSONResponse
from sqlalchemy import select
from sqlalchemy.orm import Session

from app.auth.deps import writer
from app.auth.service import Principal
from app.db import get_session
from app.errors import ERROR_RESPONSES, NotFound
from app.ingest import process, service
from app.ingest.models import IngestBatch
from app.ingest.options import AngleUnits, DerivativeUnits, IngestOptions, OnConflict
from app.ingest.schemas import BatchOut, DerivativeWrite, IngestReportOut, RollbackOut
from app.responses import report_response
from app.uploads import spooled

router = APIRouter(prefix="/api/v1", tags=["ingest"], responses=ERROR_RESPONSES)


@router.post("/ingest", summary="Ingest a CSV file (long or wide shape), all or nothing",
             response_model=IngestReportOut, status_code=201,
             responses={200: {"model": IngestReportOut, "description": "dry run or already ingested"}})
def ingest(
    file: UploadFile = File(description="CSV, UTF-8 (BOM allowed), comma or semicolon"),
    configuration: str | None = Form(default=None, description="configuration slug (wide files)"),
    source: str | None = Form(default=None, description="source slug (wide files)"),
    on_conflict: OnConflict = Form(default="reject"),
    units: DerivativeUnits = Form(default="per_rad", description="derivative units of the file"),
    angle_units: AngleUnits = Form(default="deg", description="units of alpha_deg and beta_deg"),
    axes: Literal["body", "stability"] = Form(default="body", description="axis system of rows without one"),
    dry_run: bool = Form(default=False, description="validate and report, write nothing"),
    who: Principal = Depends(writer),
) -> JSONResponse:
    with spooled(file) as (path, sha256):
        opts = IngestOptions(configuration=configuration, source=source, on_conflict=on_conflict, units=units,
                             angle_units=angle_units, axes=axes, dry_run=dry_run)
        report = process.ingest_path(path, file.filename or "upload.csv", opts, created_by=who.label, sha256=sha256)
    return report_response(report)


@router.post("/derivatives", summary="Write values (validated like a CSV ingest; one batch, all or nothing)",
             response_model=IngestReportOut, status_code=201, tags=["derivatives"])
def write_derivatives(body: DerivativeWrite, who: Principal = Depends(writer)) -> JSONResponse:
    rows = [v.model_dump() for v in body.values]
    report = service.ingest_rows(rows, "api", IngestOptions(on_conflict=body.on_conflict, dry_run=body.dry_run),
                                 created_by=who.label)
    return report_response(report)


@router.get("/ingest", response_model=list[BatchOut], summary="List ingest batches, newest first")
def list_batches(db: Session = Depends(get_session)) -> list[BatchOut]:
    return [BatchOut.model_validate(b) for b in db.scalars(select(IngestBatch).order_by(IngestBatch.id.desc()))]


@router.get("/ingest/{batch}", response_model=BatchOut, summary="One ingest batch")
def get_batch(batch: int = Path(ge=1), db: Session = Depends(get_session)) -> BatchOut:
    row = db.get(IngestBatch, batch)
    if row is None:
        raise NotFound(f"no ingest batch {batch}", [{"field": "batch", "value": batch, "message": "unknown"}])
    return BatchOut.model_validate(row)


@router.delete("/ingest/{batch}", response_model=RollbackOut, summary="Roll a batch back, restoring what it replaced",
               dependencies=[Depends(writer)])
def rollback(batch: int = Path(ge=1)) -> RollbackOut:
    return RollbackOut(**service.rollback_batch(batch))
