from __future__ import annotations

from typing import Annotated, Literal

from fastapi import APIRouter, File, Form, Path, Query, UploadFile
from fastapi.responses import JSONResponse, Response

from app.auth.deps import WriterDep
from app.deps import SessionDep
from app.dynamics.axes import AxisSystem
from app.errors import ERROR_RESPONSES
from app.formats import service
from app.formats.schemas import ImportReportOut
from app.ingest.options import OnConflict
from app.ingest.responses import report_response
from app.responses import MAT, XML
from app.schemas_common import FormBool
from app.units import LengthUnit
from app.uploads import read_upload

router = APIRouter(prefix="/api/v1", tags=["formats"], responses=ERROR_RESPONSES)


@router.post("/import/{fmt}", response_model=ImportReportOut, status_code=201,
             summary="Import a Digital DATCOM output, a DAVE-ML model or an AVL ST output, all or nothing",
             responses={200: {"model": ImportReportOut, "description": "dry run or already imported"}})
def import_file(
    who: WriterDep,
    fmt: Literal["datcom", "daveml", "avl"] = Path(description="file format"),
    file: UploadFile = File(description="the file as the tool wrote it"),
    configuration: str | None = Form(default=None, description="configuration slug (created from the file when new)"),
    source: str | None = Form(default=None, description="source slug (created when new)"),
    on_conflict: OnConflict = Form(default="reject"),
    dry_run: Annotated[FormBool, Form(description="parse, validate and report; write nothing")] = False,
    kind: Literal["cfd", "estimated"] | None = Form(default=None, description="AVL: source kind (default cfd)"),
    length_unit: LengthUnit = Form(default="m", description="AVL: unit of Sref, Bref, Cref"),
    axes: AxisSystem | None = Form(
        default=None, description="DAVE-ML: axes of outputs whose file declares none (no axisSystem or standard name)"),
) -> JSONResponse:
    opts = service.ImportOptions(configuration=configuration, source=source, on_conflict=on_conflict,
                                 dry_run=dry_run, kind=kind, length_unit=length_unit, axes=axes)
    result = service.IMPORTERS[fmt](read_upload(file), file.filename or f"upload.{fmt}", opts, who.label)
    return report_response(result.report, result.as_dict(), ImportReportOut)


@router.get("/export/{fmt}", summary="Export a configuration's values from one source as DAVE-ML, JSBSim XML "
            "or a MATLAB file of gridded tables", response_class=Response,
            responses={200: {"content": {"application/xml": {}, MAT: {}}}})
def export_file(
    db: SessionDep,
    fmt: Literal["daveml", "jsbsim", "mat"] = Path(description="file format; mat: MATLAB v5, one struct per "
                                                               "coefficient with breakpoint vectors (interpn-ready)"),
    configuration: str = Query(description="configuration slug"),
    source: str = Query(description="source slug"),
) -> Response:
    if fmt == "mat":
        return Response(content=service.export_mat(db, configuration, source), media_type=MAT,
                        headers={"Content-Disposition": f'attachment; filename="{configuration}-{source}.mat"'})
    xml, notes = (service.export_daveml if fmt == "daveml" else service.export_jsbsim)(db, configuration, source)
    ext = "dml" if fmt == "daveml" else "xml"
    return Response(content=service.with_notes(xml, notes), media_type=XML,
                    headers={"Content-Disposition": f'attachment; filename="{configuration}-{source}.{ext}"'})
