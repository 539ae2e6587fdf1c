from __future__ import annotations

from sqlalchemy import select
from sqlalchemy.orm import Session

from app import store_version
from app.errors import Conflict, NotFound
from app.sources.models import Source
from app.sources.schemas import SourceIn, SourcePatch


def list_sources(db: Session) -> list[Source]:
    return list(db.scalars(select(Source).order_by(Source.slug)))


def get_source(db: Session, slug: str) -> Source:
    src = db.scalar(select(Source).where(Source.slug == slug))
    if src is None:
        raise NotFound(f"no source with slug {slug!r}", [{"field": "source", "value": slug, "message": "unknown slug"}])
    return src


def create_source(db: Session, data: SourceIn) -> Source:
    if db.scalar(select(Source.id).where(Source.slug == data.slug)) is not None:
        raise Conflict(f"source {data.slug!r} exists already",
                       [{"field": "slug", "value": data.slug, "message": "already used"}])
    src = Source(**data.model_dump(mode="json"))
    db.add(src)
    store_version.bump(db)
    db.commit()
    return src


def update_source(db: Session, slug: str, patch: SourcePatch) -> Source:
    src = get_source(db, slug)
    for key, val in patch.model_dump(exclude_unset=True, mode="json").items():
        if val is None and key in {"kind", "name", "facility", "method", "citation", "date", "notes"}:
            continue
        setattr(src, key, val)
    store_version.bump(db)
    db.commit()
    return src
