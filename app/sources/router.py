from __future__ import annotations

from fastapi import APIRouter, Depends, Path
from sqlalchemy.orm import Session

from app.auth.deps import writer
from app.db import get_session
from app.errors import ERROR_RESPONSES
from app.schemas_common import SLUG_PATTERN
from app.sources import service
from app.sources.schemas import SourceIn, SourceOut, SourcePatch

router = APIRouter(prefix="/api/v1/sources", tags=["sources"], responses=ERROR_RESPONSES)
SlugPath = Path(pattern=SLUG_PATTERN, description="source slug")


@router.get("", response_model=list[SourceOut], summary="List sources with provenance")
def list_sources(db: Session = Depends(get_session)) -> list[SourceOut]:
    return [SourceOut.model_validate(s) for s in service.list_sources(db)]


@router.post("", response_model=SourceOut, status_code=201, summary="Create a source",
             dependencies=[Depends(writer)])
def create_source(body: SourceIn, db: Session = Depends(get_session)) -> SourceOut:
    return SourceOut.model_validate(service.create_source(db, body))


@router.get("/{slug}", response_model=SourceOut, summary="One source")
def get_source(slug: str = SlugPath, db: Session = Depends(get_session)) -> SourceOut:
    return SourceOut.model_validate(service.get_source(db, slug))


@router.patch("/{slug}", response_model=SourceOut, summary="Update a source's provenance",
             dependencies=[Depends(writer)])
def update_source(body: SourcePatch, slug: str = SlugPath, db: Session = Depends(get_session)) -> SourceOut:
    return SourceOut.model_validate(service.update_source(db, slug, body))
