"""Query API: curves, comparison, conversions, data quality (thin: parse, call one service function; the media
types are chosen here)."""

from __future__ import annotations

from typing import Literal

from fastapi import APIRouter, Depends, Query
from fastapi.responses import Response

from app import registry
from app.deps import ReadSessionDep
from app.errors import ERROR_RESPONSES, Invalid
from app.query import compare as compare_service
from app.query import convert
from app.query import quality as quality_service
from app.query.curves import CurveQuery, curves_cached
from app.query.schemas import (
    CompareOut,
    ConvertAxesIn,
    ConvertCombinedIn,
    ConvertMrpIn,
    ConvertOut,
    ConvertUnitsIn,
    CurvesOut,
    IndexOut,
    QualityOut,
    XVar,
)
from app.query.stored_index import stored_index as index_service
from app.responses import CSV, JSON, MAT, PARQUET

_MEDIA = {"json": JSON, "csv": CSV, "mat": MAT, "parquet": PARQUET}
router = APIRouter(prefix="/api/v1", tags=["query"], responses=ERROR_RESPONSES)


def _split(values: list[str] | None) -> tuple[str, ...] | None:
    if not values:
        return None
    return tuple(v.strip() for item in values for v in item.split(",") if v.strip())


def _coefficients(values: list[str] | None) -> tuple[str, ...] | None:
    """The names asked for, each field spelling (DATCOM's CMA, AVL's Cma, JSBSim's Cmalpha) as its canonical name."""
    names = _split(values)
    return None if names is None else tuple(registry.as_canonical(n) for n in names)


# async: pure parsing, so FastAPI runs it on the event loop instead of a worker thread
async def curve_query(
    configuration: str = Query(description="configuration slug"),
    coefficient: list[str] = Query(description="canonical name (or DATCOM's, AVL's or JSBSim's spelling, answered as "
                                               "the canonical one); repeat (or comma-separate) for several"),
    mach: float | None = Query(allow_inf_nan=False, default=None, ge=0, description="Mach number (fixed unless x = mach)"),
    beta_deg: float = Query(allow_inf_nan=False, default=0.0, ge=-90, le=90,
                            description="sideslip [deg] (fixed unless x = beta_deg)"),
    alpha_deg: float | None = Query(allow_inf_nan=False, default=None, ge=-180, le=180,
                                    description="angle of attack [deg], fixed when x is not α"),
    offset_x: float | None = Query(allow_inf_nan=False, default=None,
                                   description="formation offset x [as stored]; omit for the single vehicle"),
    offset_y: float | None = Query(allow_inf_nan=False, default=None, description="formation offset y"),
    offset_z: float | None = Query(allow_inf_nan=False, default=None, description="formation offset z"),
    source: list[str] | None = Query(default=None, description="source slug; repeat for several (default: all)"),
    x: XVar = Query(default="alpha_deg", description="the variable the curve runs along"),
    units: Literal["per_rad", "per_deg"] = Query(default="per_rad", description="angle derivatives per rad or per deg"),
    axes: Literal["stored", "body", "stability"] = Query(
        default="stored", description="rotate to body or stability axes at each point's α"),
    delta_deg: float | None = Query(allow_inf_nan=False, default=None, ge=-180, le=180,
                                    description="control deflection [deg]; omitted: the clean configuration (δ "
                                                "absent or 0), as lookups take it"),
) -> CurveQuery:
    names = _coefficients(coefficient)
    if not names:
        raise Invalid("coefficient: give at least one name", [{"field": "coefficient", "value": coefficient, "message": "empty"}])
    return CurveQuery(configuration=configuration, coefficients=names, mach=mach, beta_deg=beta_deg,
                              alpha_deg=alpha_deg, offset=(offset_x, offset_y, offset_z), sources=_split(source), x=x,
                              units=units, axes=axes, delta_deg=delta_deg)


@router.get("/curves", response_model=CurvesOut,
            summary="Coefficient(s) against α (or Mach, β, an offset), one series per source",
            responses={200: {"content": {"text/csv": {}, "application/vnd.apache.parquet": {},
                                         "application/x-matlab-data": {}}}})
def curves(db: ReadSessionDep, q: CurveQuery = Depends(curve_query), format: Literal["json", "csv", "parquet", "mat"] = Query(
               default="json", description="json, csv, parquet (one row per point, typed), or mat: a MATLAB v5 file, "
                                           "a cell array 'series' of structs")) -> Response:
    return Response(content=curves_cached(db, q, format), media_type=_MEDIA[format])


@router.get("/compare", response_model=CompareOut, summary="One coefficient from two or more sources on their common points")
def compare(db: ReadSessionDep, q: CurveQuery = Depends(curve_query)) -> CompareOut:
    """Differences last − first source, flagged where they exceed the combined stated 1-σ uncertainty."""
    return compare_service.compare(db, q)


@router.post("/convert/axes", response_model=ConvertOut,
             summary="Body ↔ stability axes at α0 (moments and rates rotate together)")
def convert_axes(body: ConvertAxesIn) -> ConvertOut:
    return convert.convert_axes(body)


@router.post("/convert/units", response_model=ConvertOut, summary="Per rad ↔ per deg for angle derivatives")
def convert_units(body: ConvertUnitsIn) -> ConvertOut:
    return convert.convert_units(body)


@router.post("/convert/mrp", response_model=ConvertOut, summary="Move the moment reference point (static and rate derivatives)")
def convert_mrp(body: ConvertMrpIn) -> ConvertOut:
    return convert.convert_mrp(body)


@router.post("/convert/combined", response_model=ConvertOut,
             summary="Form or split the combined forms (Orlik-Rückemann Tables 1-2)")
def convert_combined(body: ConvertCombinedIn) -> ConvertOut:
    return convert.convert_combined(body)


@router.get("/quality", response_model=QualityOut, summary="β-symmetry (Orlik-Rückemann Fig. 9) and per-degree suspicion checks")
def quality(db: ReadSessionDep, configuration: str = Query(description="configuration slug"),
            source: str | None = Query(default=None, description="only this source"),
            tolerance: float = Query(allow_inf_nan=False, default=0.2, gt=0,
                                     description="flag a curve when max |C(+β) ∓ C(−β)| / max |C| exceeds this")) -> QualityOut:
    return quality_service.quality(db, configuration, source, tolerance)


@router.get("/index", response_model=IndexOut,
            summary="What is stored for a configuration: coefficients, Mach, β, offsets, sources")
def stored_index(db: ReadSessionDep, configuration: str = Query(description="configuration slug"),
                 coefficient: list[str] | None = Query(default=None, description="restrict to these coefficients")) -> IndexOut:
    return index_service(db, configuration, _coefficients(coefficient))
