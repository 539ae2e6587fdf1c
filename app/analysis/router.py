"""/api/v1/analysis: modal analysis. CPU-bound: each plain ``def`` endpoint holds its place in the worker's
analysis pool on a thread while an analysis process computes the answer (``app.compute``)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from fastapi import APIRouter, Depends, Header, Response
from fastapi.responses import HTMLResponse

from app.analysis import envelope as envelope_service
from app.analysis import service, studies
from app.analysis.envelope_schemas import EnvelopeRequest, EnvelopeResponse, ReportRequest
from app.analysis.report import report_html
from app.analysis.schemas import ModesRequest, ModesResponse
from app.analysis.study_schemas import (
    ResponseOut,
    ResponseRequest,
    RootLocusColumnarResponse,
    RootLocusRequest,
    RootLocusResponse,
    SensitivityRequest,
    SensitivityResponse,
    UncertaintyColumnarResponse,
    UncertaintyRequest,
    UncertaintyResponse,
)
from app.compute import compute, json_answer
from app.errors import HEAVY_RESPONSES
from app.limits import heavy
from app.responses import ARROW

router = APIRouter(prefix="/api/v1/analysis", tags=["analysis"], responses=HEAVY_RESPONSES, dependencies=[Depends(heavy)])
# No per-request session dependency: an inline model never touches the store, and a stored one opens its
# own short session inside the service (one threadpool hop per request instead of three).


@router.post("/modes", response_model=ModesResponse, summary="Coupled 8-state modal analysis of a stored or inline model")
def modes(body: ModesRequest) -> Response:
    """Eigenvalues, named modes (ω_n [rad/s], ζ, period [s], T½/T2 [s], cycles to half), eigenvectors, the
    state matrix (states u, v, w [m/s], p, q, r [rad/s], φ, θ [rad]), quartics and flying-qualities verdicts."""
    return json_answer(service.modes, body)


@router.post("/envelope", response_model=EnvelopeResponse,
             summary="Modes and MIL-F-8785C levels at every condition of a stored Mach × α (or × altitude) grid")
def envelope(body: EnvelopeRequest) -> Response:
    """Each condition analysed as POST /modes analyses it (the same answer to the last digit); a condition that
    request refuses is listed with the refusal. Conditions × 50 within STABDB_ANALYSIS_MAX_POINTS."""
    return json_answer(envelope_service.envelope, body)


def _arrow_or_json(rows: str) -> dict[int | str, dict[str, Any]]:
    """The 200 answer of a study that answers JSON or, asked for it, an Arrow IPC stream of ``rows``."""
    return {200: {"content": {ARROW: {"schema": {"type": "string", "format": "binary"}}},
                  "description": f"points or columnar JSON (\"format\"), or an Arrow IPC stream (Accept: {ARROW}; {rows})"}}


def _answer(arrow: Callable[..., bytes], as_json: Callable[..., Any], body: object, accept: str) -> Response:
    """The study computed (``app.compute``) as the Accept header asks: Arrow bytes, else its JSON answer."""
    if ARROW in accept:
        return Response(content=compute(arrow, body), media_type=ARROW)
    return json_answer(as_json, body)


@router.post("/root-locus", response_model=RootLocusResponse | RootLocusColumnarResponse,
             summary="Root locus as one (or several) derivatives are swept",
             responses=_arrow_or_json("one row per locus, branch and swept value"))
def root_locus(body: RootLocusRequest, accept: str = Header(default="application/json")) -> Response:
    """Branches joined by assignment, mode names along them, neutral-stability values by root-finding
    (AEDC missile sensitivity §4). ``"format": "columnar"`` gives one array per branch and quantity."""
    return _answer(studies.root_locus_arrow, studies.root_locus, body, accept)


@router.post("/sensitivity", response_model=SensitivityResponse, summary="∂λ/∂d for every mode and derivative, ranked")
def sensitivity(body: SensitivityRequest) -> Response:
    """From left and right eigenvectors; verdicts per derivative; Orlik-Rückemann term ratios (eqs 13-15)."""
    return json_answer(studies.sensitivity, body)


@router.post("/uncertainty", response_model=UncertaintyResponse | UncertaintyColumnarResponse,
             summary="Monte-Carlo of the modes from derivative uncertainty",
             responses=_arrow_or_json("one row per mode and cloud sample"))
def uncertainty(body: UncertaintyRequest, accept: str = Header(default="application/json")) -> Response:
    """Normal samples (independent unless correlated), one batched eigenproblem; quantiles and probabilities per mode."""
    return _answer(studies.uncertainty_arrow, studies.uncertainty, body, accept)


@router.post("/response", response_model=ResponseOut, summary="Time response to a control input or an initial disturbance",
             responses={200: {"content": {ARROW: {"schema": {"type": "string", "format": "binary"}}},
                              "description": f"JSON, or an Arrow IPC stream (Accept: {ARROW}; one row per time step)"}})
def response(body: ResponseRequest, accept: str = Header(default="application/json")) -> Response:
    """Exact zero-order-hold discretisation of the same linear model (AEDC missile sensitivity Figs 9b-43b)."""
    if ARROW in accept:
        return Response(content=compute(studies.response_arrow, body), media_type=ARROW)
    return json_answer(studies.response, body)


@router.post("/report", summary="The modes (and a root locus) as a standalone HTML report, plotly.js inlined",
             response_class=Response, responses={200: {"content": {"text/html": {}}, "description": "the report"}})
def report(body: ReportRequest) -> HTMLResponse:
    """Same body as root-locus; without 'derivative' only the modes are drawn; with 'envelope' the envelope map
    (its verdict sentences and every condition's warnings) follows. Works offline once saved."""
    disposition = 'attachment; filename="stabdb-modes-report.html"'
    return HTMLResponse(compute(report_html, body), headers={"Content-Disposition": disposition})
