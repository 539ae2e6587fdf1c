"""The estimate route's request, parsed once as a dependency (``EstimateInput``), as the formats router's form is
parsed by FastAPI: a deck as a multipart file with the form fields of ``EstimateForm``, or a stored configuration's
geometry as JSON (``EstimateRequest``). The route takes either from one path, so the content type picks the
parser; unknown fields, a missing file, a deck over its size limit and a ``dry_run`` given twice differently are
each a 4xx naming the field before any estimate starts."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

from fastapi import Depends, Query, Request
from fastapi.concurrency import run_in_threadpool
from pydantic import TypeAdapter, ValidationError
from starlette.datastructures import UploadFile

from app.config import get_settings
from app.db import session_scope
from app.errors import Invalid, TooLarge
from app.estimates import service
from app.estimates.schemas import EstimateForm, EstimateRequest
from app.formats.common import ImportOptions
from app.strict import unknown_form_field, validation_error

FORM_FIELDS = tuple(EstimateForm.model_fields)
MAX_DECK_BYTES = 256 * 1024  # Digital DATCOM decks are a few kB (300 cards of 80 columns is 24 kB)


@dataclass(frozen=True)
class DeckInput:
    """A deck (or a DATCOM output whose echo is one) sent as a file."""

    data: bytes
    file_name: str
    fields: EstimateForm
    opts: ImportOptions


@dataclass(frozen=True)
class StoredInput:
    """A stored configuration's geometry and the conditions to estimate it at."""

    body: EstimateRequest
    opts: ImportOptions


def _dry_run(query: bool | None, body: bool, in_body: bool) -> bool:
    """``?dry_run=`` means what the body's (or form's) ``dry_run`` means; given in both, they must agree."""
    if query is None:
        return body
    if in_body and body != query:
        raise Invalid.at("dry_run", query, f"the query says {str(query).lower()} and the body {str(body).lower()}; "
                                           "give it once")
    return query


async def _deck(request: Request, dry_run: bool | None) -> DeckInput:
    form = await request.form(max_files=1, max_fields=len(FORM_FIELDS) + 1)
    upload = form.get("file")
    if not isinstance(upload, UploadFile):
        raise Invalid.at("file", None, "a deck file is required (multipart field 'file')")
    unknown = sorted(k for k in form if k not in (*FORM_FIELDS, "file"))
    if unknown:
        raise unknown_form_field(unknown[0], form[unknown[0]], ("file", *FORM_FIELDS))
    try:
        fields = EstimateForm.model_validate({k: v for k, v in form.items() if k != "file"})
    except ValidationError as exc:
        raise validation_error(exc, EstimateForm) from exc
    opts = ImportOptions(configuration=fields.configuration, source=fields.source, on_conflict=fields.on_conflict,
                         dry_run=_dry_run(dry_run, fields.dry_run, "dry_run" in form))
    data = await run_in_threadpool(upload.file.read, MAX_DECK_BYTES + 1)
    if len(data) > MAX_DECK_BYTES:  # a deck is a few kB of cards: its parse is bounded before it starts
        raise TooLarge(f"a DATCOM deck larger than {MAX_DECK_BYTES // 1024} KiB")
    return DeckInput(data, upload.filename or "deck.dcm", fields, opts)


async def _stored(request: Request, dry_run: bool | None) -> StoredInput:
    try:
        body = TypeAdapter(EstimateRequest).validate_json(await request.body())
    except ValidationError as exc:
        raise validation_error(exc, EstimateRequest) from exc
    if body.engine != "stabdb":
        raise Invalid.at("engine", body.engine, "Digital DATCOM runs on an input deck: send the deck as a "
                         "multipart file (field file) to use this engine")
    opts = ImportOptions(configuration=body.configuration, source=body.source, on_conflict=body.on_conflict,
                         dry_run=_dry_run(dry_run, body.dry_run, "dry_run" in body.model_fields_set))
    return StoredInput(body, opts)


async def parse_estimate_request(
    request: Request,
    dry_run: Annotated[bool | None, Query(description="the same as the body's (or form's) dry_run: answer the "
                                                      "tables, store nothing")] = None,
) -> DeckInput | StoredInput:
    kind = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if kind == "multipart/form-data":
        return await _deck(request, dry_run)
    if kind == "application/json":
        return await _stored(request, dry_run)
    raise Invalid.at("content-type", kind or None, "multipart/form-data (a deck file) or application/json (a "
                     "stored configuration and conditions)")


EstimateInput = Annotated[DeckInput | StoredInput, Depends(parse_estimate_request)]


def run_estimate(req: DeckInput | StoredInput, created_by: str) -> service.EstimateResult:
    """The one service call the route makes, on a thread: the deck's estimate (by the chosen engine), or the
    stored geometry's in its own session."""
    if isinstance(req, DeckInput):
        settings = get_settings()
        return service.estimate_deck(req.data, req.file_name, req.opts, created_by, req.fields.case,
                                     req.fields.engine, settings.datcom, settings.datcom_timeout_s)
    with session_scope() as db:
        c = req.body.conditions
        return service.estimate_stored(db, req.body.configuration, c.mach, c.alpha_deg, req.opts, created_by,
                                       c.altitude_m)
