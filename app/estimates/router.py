"""``POST /api/v1/estimate/datcom``: a deck as a multipart file, or a stored configuration's geometry as JSON; the
answer is the import report with the estimate's tables (docs/estimation.md, "Estimates on request")."""

from __future__ import annotations

from typing import Annotated

from fastapi import APIRouter, Query, Request
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import JSONResponse
from pydantic import TypeAdapter, ValidationError
from starlette.datastructures import UploadFile

from app.auth.deps import WriterDep
from app.config import get_settings
from app.db import session_scope
from app.errors import ERROR_RESPONSES, ErrorEnvelope, Invalid, TooLarge
from app.estimates import service
from app.estimates.schemas import EstimateForm, EstimateReportOut, EstimateRequest
from app.formats.common import ImportOptions
from app.ingest.responses import report_response
from app.strict import unknown_form_field, validation_error

router = APIRouter(prefix="/api/v1", tags=["estimates"], responses=ERROR_RESPONSES)

_FORM_FIELDS = tuple(EstimateForm.model_fields)
MAX_DECK_BYTES = 256 * 1024  # Digital DATCOM decks are a few kB (300 cards of 80 columns is 24 kB)
_MULTIPART = {"multipart/form-data": {"schema": {"type": "object", "required": ["file"], "properties": {
    "file": {"type": "string", "format": "binary", "description": "a Digital DATCOM input deck (for005), or a Digital "
             "DATCOM output (for006) whose input echo is the deck"},
    **EstimateForm.model_json_schema()["properties"],
}}}}
_JSON = {"application/json": {"schema": EstimateRequest.model_json_schema(ref_template="#/components/schemas/{model}")}}


def _dry_run(query: bool | None, body: bool, in_body: bool) -> bool:
    """``?dry_run=`` means what the body's (or form's) ``dry_run`` means; given in both, they must agree."""
    if query is None:
        return body
    if in_body and body != query:
        raise Invalid.at("dry_run", query, f"the query says {str(query).lower()} and the body {str(body).lower()}; "
                                           "give it once")
    return query


@router.post("/estimate/datcom", response_model=EstimateReportOut, status_code=201,
             summary="Estimate derivatives by the DATCOM methods from a deck or a stored geometry; store them as "
                     "an estimated source (a dry run stores nothing)",
             responses={200: {"model": EstimateReportOut, "description": "dry run or already stored"},
                        504: {"model": ErrorEnvelope, "description": "engine digital-datcom: the program did not "
                              "finish within STABDB_DATCOM_TIMEOUT_S and was stopped"}},
             openapi_extra={"requestBody": {"required": True, "content": {**_MULTIPART, **_JSON}}})
async def estimate_datcom(
    request: Request,
    who: WriterDep,
    dry_run: Annotated[bool | None, Query(description="the same as the body's (or form's) dry_run: answer the "
                                                      "tables, store nothing")] = None,
) -> JSONResponse:
    kind = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if kind == "multipart/form-data":
        form = await request.form(max_files=1, max_fields=len(_FORM_FIELDS) + 1)
        upload = form.get("file")
        if not isinstance(upload, UploadFile):
            raise Invalid.at("file", None, "a deck file is required (multipart field 'file')")
        unknown = sorted(k for k in form if k not in (*_FORM_FIELDS, "file"))
        if unknown:
            raise unknown_form_field(unknown[0], form[unknown[0]], ("file", *_FORM_FIELDS))
        try:
            fields = EstimateForm.model_validate({k: v for k, v in form.items() if k != "file"})
        except ValidationError as exc:
            raise validation_error(exc, EstimateForm) from exc
        opts = ImportOptions(configuration=fields.configuration, source=fields.source, on_conflict=fields.on_conflict,
                             dry_run=_dry_run(dry_run, fields.dry_run, "dry_run" in form))
        settings = get_settings()
        data = await run_in_threadpool(upload.file.read, MAX_DECK_BYTES + 1)
        if len(data) > MAX_DECK_BYTES:  # a deck is a few kB of cards: its parse is bounded before it starts
            raise TooLarge(f"a DATCOM deck larger than {MAX_DECK_BYTES // 1024} KiB")
        result = await run_in_threadpool(service.estimate_deck, data, upload.filename or "deck.dcm", opts, who.label,
                                         fields.case, fields.engine, settings.datcom, settings.datcom_timeout_s)
    elif kind == "application/json":
        try:
            body = TypeAdapter(EstimateRequest).validate_json(await request.body())
        except ValidationError as exc:
            raise validation_error(exc, EstimateRequest) from exc
        if body.engine != "stabdb":
            raise Invalid.at("engine", body.engine, "Digital DATCOM runs on an input deck: send the deck as a "
                             "multipart file (field file) to use this engine")
        opts = ImportOptions(configuration=body.configuration, source=body.source, on_conflict=body.on_conflict,
                             dry_run=_dry_run(dry_run, body.dry_run, "dry_run" in body.model_fields_set))

        def stored() -> service.EstimateResult:
            with session_scope() as db:
                return service.estimate_stored(db, body.configuration, body.conditions.mach,
                                               body.conditions.alpha_deg, opts, who.label, body.conditions.altitude_m)

        result = await run_in_threadpool(stored)
    else:
        raise Invalid.at("content-type", kind or None, "multipart/form-data (a deck file) or application/json (a "
                         "stored configuration and conditions)")
    return report_response(result.report, result.as_dict(), EstimateReportOut)
