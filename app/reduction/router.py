"""POST /api/v1/reduction/oscillation: forced-oscillation time histories in, derivatives out (optionally stored)."""

from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, Depends, File, Form, Request, Response, UploadFile

from app.auth.deps import authorise_request
from app.compute import compute
from app.deps import SessionDep
from app.errors import HEAVY_RESPONSES
from app.limits import heavy
from app.reduction import service
from app.reduction.schemas import ReductionOut
from app.responses import json_response
from app.schemas_common import FormBool
from app.uploads import read_upload

router = APIRouter(prefix="/api/v1/reduction", tags=["reduction"], responses=HEAVY_RESPONSES, dependencies=[Depends(heavy)])


@router.post("/oscillation", response_model=ReductionOut, summary="Reduce forced-oscillation runs (CSV or a zip of CSVs)")
def oscillation(
    request: Request,
    db: SessionDep,
    file: UploadFile = File(description="CSV: time [s], theta|psi|phi, then any of Cl Cm Cn CL CD CY CX CZ; or a zip of runs"),
    configuration: str = Form(description="configuration slug (reference lengths)"),
    primary_axis: Literal["pitch", "yaw", "roll"] = Form(description="axis of the forced oscillation (body axes)"),
    alpha0_deg: float = Form(allow_inf_nan=False, ge=-90, le=90, description="mean angle of attack [deg]"),
    beta0_deg: float = Form(allow_inf_nan=False, default=0.0, ge=-90, le=90, description="mean sideslip [deg]"),
    mach: float = Form(allow_inf_nan=False, ge=0, le=30, description="Mach number"),
    velocity: float | None = Form(allow_inf_nan=False, default=None, gt=0, le=1e4,
                                  description="free-stream speed [m/s] (or give reduced_frequency)"),
    reduced_frequency: float | None = Form(allow_inf_nan=False, default=None, gt=0, le=100, description="k = ωℓ/2V"),
    amplitude_deg: float | None = Form(allow_inf_nan=False, default=None, gt=0, le=90,
                                       description="declared amplitude [deg] (checked against the fit)"),
    frequency_hz: float | None = Form(allow_inf_nan=False, default=None, gt=0, le=1e4,
                                      description="oscillation frequency [Hz]; default: from the primary"),
    angle_units: Literal["deg", "rad"] = Form(default="deg", description="units of the primary angle column"),
    transient_s: float = Form(allow_inf_nan=False, default=0.0, ge=0, le=1e6, description="start-up transient to drop [s]"),
    trim: Annotated[FormBool, Form(description="cut a record that is not a whole number of cycles instead of refusing")] = False,
    reynolds: float | None = Form(allow_inf_nan=False, default=None, gt=0, le=1e12),
    store: Annotated[FormBool, Form(description="write the derivatives as one ingest batch")] = False,
    source: str | None = Form(default=None, description="source slug of the stored values"),
) -> Response:
    """Fits C0 + a·sin ωt + b·cos ωt over whole cycles (SACCON formation CFD eqs 5-7) and names each result
    by Orlik-Rückemann Tables 1-2."""
    # reducing is a computation; storing the result is a write
    who = authorise_request(db, request, "writer") if store else None
    data = read_upload(file)
    meta = service.RunMeta(configuration=configuration, primary_axis=primary_axis, alpha0_deg=alpha0_deg, beta0_deg=beta0_deg,
                           mach=mach, velocity=velocity, reduced_frequency=reduced_frequency, amplitude_deg=amplitude_deg,
                           frequency_hz=frequency_hz, angle_units=angle_units, transient_s=transient_s, trim=trim,
                           reynolds=reynolds, source=source)
    return json_response(service.reduce_upload(db, data, file.filename or "upload.csv", meta, store,
                                               who.label if who else "", compute=compute))
