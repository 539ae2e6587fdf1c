"""``POST /api/v1/estimate/datcom``: a deck as a multipart file, or a stored configuration's geometry as JSON; the
answer is the import report with the estimate's tables (docs/estimation.md, "Estimates on request"). The request
is parsed by ``app.estimates.request`` (its dependency ``EstimateInput``)."""

from __future__ import annotations

from fastapi import APIRouter
from fastapi.concurrency import run_in_threadpool
from fastapi.responses import JSONResponse

from app.auth.deps import WriterDep
from app.errors import ERROR_RESPONSES, ErrorEnvelope
from app.estimates.request import EstimateInput, run_estimate
from app.estimates.schemas import EstimateForm, EstimateReportOut, EstimateRequest
from app.ingest.responses import report_response

router = APIRouter(prefix="/api/v1", tags=["estimates"], responses=ERROR_RESPONSES)

_MULTIPART = {"multipart/form-data": {"schema": {"type": "object", "required": ["file"], "properties": {
    "file": {"type": "string", "format": "binary", "description": "a Digital DATCOM input deck (for005), or a Digital "
             "DATCOM output (for006) whose input echo is the deck"},
    **EstimateForm.model_json_schema()["properties"],
}}}}
_JSON = {"application/json": {"schema": EstimateRequest.model_json_schema(ref_template="#/components/schemas/{model}")}}


@router.post("/estimate/datcom", response_model=EstimateReportOut, status_code=201,
             summary="Estimate derivatives by the DATCOM methods from a deck or a stored geometry; store them as "
                     "an estimated source (a dry run stores nothing)",
             responses={200: {"model": EstimateReportOut, "description": "dry run or already stored"},
                        504: {"model": ErrorEnvelope, "description": "engine digital-datcom: the program did not "
                              "finish within STABDB_DATCOM_TIMEOUT_S and was stopped"}},
             openapi_extra={"requestBody": {"required": True, "content": {**_MULTIPART, **_JSON}}})
async def estimate_datcom(who: WriterDep, req: EstimateInput) -> JSONResponse:
    result = await run_in_threadpool(run_estimate, req, who.label)
    return report_response(result.report, result.as_dict(), EstimateReportOut)
