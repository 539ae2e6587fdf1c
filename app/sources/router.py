from __future__ import annotations

from fastapi import APIRouter, Depends, Path

from app.auth.deps import writer
from app.deps import SessionDep
from app.errors import ERROR_RESPONSES
from app.schemas_common import SLUG_PATTERN
from app.sources import service
from app.sources.schemas import SourceIn, SourceOut, SourcePatch

router = APIRouter(prefix="/api/v1/sources", tags=["sources"], responses=ERROR_RESPONSES)
SlugPath = Path(pattern=SLUG_PATTERN, description="source slug")


@router.get("", response_model=list[SourceOut], summary="List sources with provenance")
def list_sources(db: SessionDep) -> list[SourceOut]:
    return [SourceOut.model_validate(s) for s in service.list_sources(db)]


@router.post("", response_model=SourceOut, status_code=201, summary="Create a source",
             dependencies=[Depends(writer)])
def create_source(db: SessionDep, body: SourceIn) -> SourceOut:
    return SourceOut.model_validate(service.create_source(db, body))


@router.get("/{slug}", response_model=SourceOut, summary="One source")
def get_source(db: SessionDep, slug: str = SlugPath) -> SourceOut:
    return SourceOut.model_validate(service.get_source(db, slug))


@router.patch("/{slug}", response_model=SourceOut, summary="Update a source's provenance",
             dependencies=[Depends(writer)])
def update_source(db: SessionDep, body: SourcePatch, slug: str = SlugPath) -> SourceOut:
    return SourceOut.model_validate(service.update_source(db, slug, body))
