from __future__ import annotations

from sqlalchemy import Connection, insert, select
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


def source_exists(db: Session | Connection, slug: str) -> bool:
    return db.execute(select(Source.id).where(Source.slug == slug)).first() is not None


def add_source(db: Session | Connection, data: SourceIn) -> int:
    """Insert a source inside the caller's transaction and return its id: the one place a source row is made
    (the API, the seed and the importers all come here). The caller bumps the store version and commits."""
    sid: int = db.execute(insert(Source).values(**data.model_dump(mode="json")).returning(Source.id)).scalar_one()
    return sid


def create_source(db: Session, data: SourceIn) -> Source:
    if source_exists(db, data.slug):
        raise Conflict(f"source {data.slug!r} exists already",
                       [{"field": "slug", "value": data.slug, "message": "already used"}])
    add_source(db, data)
    store_version.bump(db)
    db.commit()
    return get_source(db, data.slug)


def update_source(db: Session, slug: str, patch: SourcePatch) -> Source:
    src = get_source(db, slug)
    for key, val in patch.model_dump(exclude_unset=True, mode="json").items():
        if val is None and key in {"kind", "name", "facility", "method", "citation", "date", "notes"}:
            continue
        setattr(src, key, val)
    store_version.bump(db)
    db.commit()
    return src
