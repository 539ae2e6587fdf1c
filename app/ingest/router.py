from __future__ import annotations

import hashlib
import tempfile
from pathlib import Path as PathLib
from typing import Literal

from fastapi import APIRouter, Depends, File, Form, Path, UploadFile
from fastapi.responses import JSONResponse
from sqlalchemy import select
from sqlalchemy.orm import Session

from app.auth.deps import writer
from app.auth.service import Principal
from app.config import get_settings
from app.db import get_session
from app.errors import ERROR_RESPONSES, NotFound, TooLarge
from app.ingest import process, service
from app.ingest.models import IngestBatch
from app.ingest.responses import report_response
from app.ingest.schemas import BatchOut, IngestReportOut, RollbackOut
from app.ingest.validate import IngestOptions

router = APIRouter(prefix="/api/v1/ingest", tags=["ingest"], responses=ERROR_RESPONSES)


@router.post("", summary="Ingest a CSV file (long or wide shape), all or nothing",
             response_model=IngestReportOut, status_code=201,
             responses={200: {"model": IngestReportOut, "description": "dry run or already ingested"}})
def ingest(
    file: UploadFile = File(description="CSV, UTF-8 (BOM allowed), comma or semicolon"),
    configuration: str | None = Form(default=None, description="configuration slug (wide files)"),
    source: str | None = Form(default=None, description="source slug (wide files)"),
    on_conflict: Literal["reject", "replace", "skip"] = Form(default="reject"),
    units: Literal["per_rad", "per_deg"] = Form(default="per_rad", description="derivative units of the file"),
    angle_units: Literal["deg", "rad"] = Form(default="deg", description="units of alpha_deg and beta_deg"),
    axes: Literal["body", "stability"] = Form(default="body", description="axis system of rows without one"),
    dry_run: bool = Form(default=False, description="validate and report, write nothing"),
    who: Principal = Depends(writer),
) -> JSONResponse:
    limit = get_settings().max_upload_bytes
    with tempfile.NamedTemporaryFile(dir=get_settings().spool_dir, prefix="stabdb-upload-") as spool:
        size = 0
        digest = hashlib.sha256()  # hashed as it is copied: the ingest does not read the file twice
        while block := file.file.read(1024 * 1024):
            size += len(block)
            if size > limit:
                raise TooLarge(f"upload larger than STABDB_MAX_UPLOAD_MB ({limit // (1024 * 1024)} MiB)")
            spool.write(block)
            digest.update(block)
        spool.flush()
        opts = IngestOptions(configuration=configuration, source=source, on_conflict=on_conflict, units=units,
                             angle_units=angle_units, axes=axes, dry_run=dry_run)
        report = process.ingest_path(PathLib(spool.name), file.filename or "upload.csv", opts, created_by=who.label,
                                     sha256=digest.hexdigest())
    return report_response(report)


@router.get("", response_model=list[BatchOut], summary="List ingest batches, newest first")
def list_batches(db: Session = Depends(get_session)) -> list[BatchOut]:
    return [BatchOut.model_validate(b) for b in db.scalars(select(IngestBatch).order_by(IngestBatch.id.desc()))]


@router.get("/{batch}", response_model=BatchOut, summary="One ingest batch")
def get_batch(batch: int = Path(ge=1), db: Session = Depends(get_session)) -> BatchOut:
    row = db.get(IngestBatch, batch)
    if row is None:
        raise NotFound(f"no ingest batch {batch}", [{"field": "batch", "value": batch, "message": "unknown"}])
    return BatchOut.model_validate(row)


@router.delete("/{batch}", response_model=RollbackOut, summary="Roll a batch back, restoring what it replaced",
               dependencies=[Depends(writer)])
def rollback(batch: int = Path(ge=1)) -> RollbackOut:
    return RollbackOut(**service.rollback_batch(batch))
