from __future__ import annotations

from typing import Literal

from fastapi import APIRouter, Path, Query
from fastapi.responses import Response

from app.auth.deps import WriterDep
from app.deps import ReadSessionDep, SessionDep
from app.derivatives import service, suspects
from app.derivatives.lookup import Condition
from app.derivatives.schemas import CoefficientOut, DerivativePage, InterpolatedOut, SuspectOut
from app.dynamics.axes import AxisSystem
from app.errors import ERROR_RESPONSES, Invalid
from app.registry import Family
from app.responses import JSON, PARQUET, json_response

router = APIRouter(prefix="/api/v1", tags=["derivatives"], responses=ERROR_RESPONSES)


@router.get("/derivatives/suspects", response_model=list[SuspectOut],
            summary="α-sweeps an ingest flagged as suspect (per degree, or an unconventional sign)")
def list_suspects(
    db: ReadSessionDep,
    configuration: str | None = Query(default=None, description="configuration slug (default: every one)"),
    reviewed: bool | None = Query(default=None, description="true: only reviewed; false: only open; unset: both"),
) -> list[SuspectOut]:
    return [SuspectOut(**f) for f in suspects.list_suspects(db, configuration, reviewed)]


@router.post("/derivatives/suspects/{flag_id}/review", response_model=SuspectOut,
             summary="Mark a suspect sweep reviewed: analyses stop warning of it (writer key)")
def review_suspect(db: SessionDep, who: WriterDep, flag_id: int = Path(ge=1)) -> SuspectOut:
    """Keeps who (the key's name, as a batch's created_by) and when; a second review keeps the first."""
    return SuspectOut(**suspects.review(db, flag_id, who.label))


@router.get("/derivatives", response_model=DerivativePage, summary="Stored values filtered by any index field",
            responses={200: {"content": {"application/vnd.apache.parquet": {}}}})
def list_derivatives(
    db: ReadSessionDep,
    configuration: str | None = Query(default=None, description="configuration slug"),
    source: str | None = Query(default=None, description="source slug"),
    coefficient: str | None = Query(default=None, description="canonical name, e.g. Cm_q"),
    mach: float | None = Query(allow_inf_nan=False, default=None, ge=0, description="Mach number"),
    alpha_deg: float | None = Query(allow_inf_nan=False, default=None, ge=-180, le=180, description="angle of attack [deg]"),
    alpha_min: float | None = Query(allow_inf_nan=False, default=None, ge=-180, le=180, description="α lower bound [deg]"),
    alpha_max: float | None = Query(allow_inf_nan=False, default=None, ge=-180, le=180, description="α upper bound [deg]"),
    beta_deg: float | None = Query(allow_inf_nan=False, default=None, ge=-90, le=90, description="sideslip [deg]"),
    offset_x: float | None = Query(allow_inf_nan=False, default=None, description="formation offset x"),
    offset_y: float | None = Query(allow_inf_nan=False, default=None, description="formation offset y"),
    offset_z: float | None = Query(allow_inf_nan=False, default=None, description="formation offset z"),
    single_vehicle: bool | None = Query(default=None, description="true: no formation offset; false: only offsets"),
    delta_deg: float | None = Query(allow_inf_nan=False, default=None, description="control deflection [deg]"),
    k: float | None = Query(allow_inf_nan=False, default=None, ge=0, description="reduced frequency"),
    amplitude_deg: float | None = Query(allow_inf_nan=False, default=None, gt=0, description="oscillation amplitude [deg]"),
    reynolds: float | None = Query(allow_inf_nan=False, default=None, gt=0),
    axes: AxisSystem | None = Query(default=None),
    batch: int | None = Query(default=None, ge=1, description="ingest batch id"),
    limit: int = Query(default=100, ge=1, le=10_000),
    offset: int = Query(default=0, ge=0),
    format: Literal["json", "parquet"] = Query(
        default="json", description="json, or parquet: the page's items one row each (total, limit and offset in "
                                    "the file's key-value metadata)"),
) -> Response:
    f = service.DerivativeFilter(
        configuration=configuration, source=source, coefficient=coefficient, mach=mach, alpha_deg=alpha_deg,
        alpha_min=alpha_min, alpha_max=alpha_max, beta_deg=beta_deg, offset_x=offset_x, offset_y=offset_y,
        offset_z=offset_z, single_vehicle=single_vehicle, delta_deg=delta_deg, k=k, amplitude_deg=amplitude_deg,
        reynolds=reynolds, axes=axes, batch=batch,
    )
    page = service.list_derivatives(db, f, limit, offset)
    if format == "parquet":
        return Response(content=service.page_parquet(page), media_type=PARQUET)
    return json_response(page)


@router.get("/coefficients", response_model=list[CoefficientOut], summary="The registry of canonical names")
def list_coefficients(
    family: Family | None = Query(default=None),
) -> list[CoefficientOut]:
    return service.list_coefficients(family)


@router.get("/coefficients/{name}", response_model=CoefficientOut, summary="One canonical name")
def get_coefficient(name: str = Path(max_length=64)) -> CoefficientOut:
    return service.get_coefficient(name)


@router.get("/values/interpolate", response_model=InterpolatedOut,
            summary="One coefficient at an arbitrary (Mach, α, β, offset), linear in every indexed dimension")
def interpolate_value(
    db: ReadSessionDep,
    configuration: str = Query(description="configuration slug"),
    coefficient: str = Query(description="canonical name, e.g. Cn_beta"),
    mach: float = Query(allow_inf_nan=False, ge=0, description="Mach number"),
    alpha_deg: float = Query(allow_inf_nan=False, ge=-180, le=180, description="angle of attack [deg]"),
    beta_deg: float = Query(allow_inf_nan=False, default=0.0, ge=-90, le=90, description="sideslip [deg]"),
    offset_x: float | None = Query(allow_inf_nan=False, default=None, description="formation offset x (all three or none)"),
    offset_y: float | None = Query(allow_inf_nan=False, default=None, description="formation offset y"),
    offset_z: float | None = Query(allow_inf_nan=False, default=None, description="formation offset z"),
    sources: str | None = Query(default=None, description="source precedence, comma-separated slugs "
                                                          "(default: measured > cfd > estimated > illustrative)"),
    extrapolate: Literal["none", "nearest"] = Query(default="none", description="outside the data: 422, or clamp"),
) -> Response:
    """Outside the stored data the answer is a 422 naming the dimension and the covered range."""
    offsets = (offset_x, offset_y, offset_z)
    if any(o is not None for o in offsets) and any(o is None for o in offsets):
        raise Invalid("give offset_x, offset_y and offset_z together (or none for the single vehicle)",
                      [{"field": "offset_x", "value": offsets, "message": "incomplete formation offset"}])
    offset = (float(offset_x), float(offset_y), float(offset_z)) if offset_x is not None and offset_y is not None \
        and offset_z is not None else None
    slugs = [s.strip() for s in sources.split(",") if s.strip()] if sources else None
    body = service.interpolate_cached(db, configuration, coefficient, Condition(mach, alpha_deg, beta_deg, offset),
                                      slugs, extrapolate == "nearest")
    return Response(content=body, media_type=JSON)
