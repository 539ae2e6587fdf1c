"""A configuration's geometry, versioned (docs/estimation.md, "The geometry document"): read, add a version, and the
document of a case of a DATCOM input deck. Every version is kept; none is rewritten."""

from __future__ import annotations

from sqlalchemy import Connection, insert, select
from sqlalchemy.orm import Session

from app import store_version
from app.configurations.deck import Case
from app.configurations.models import ConfigurationGeometry
from app.configurations.schemas import GEOMETRY_NAMELISTS, DatcomGeometry, GeometryOut, NacaCardIn
from app.configurations.service import configuration_ref
from app.errors import NotFound


def from_deck_case(case: Case) -> DatcomGeometry:
    """The geometry namelists, NACA cards and units of one case of a deck (its flight conditions left out)."""
    namelists = {name: {var: list(val) if isinstance(val, tuple) else val for var, val in variables.items()}
                 for name, variables in case.namelists.items() if name in GEOMETRY_NAMELISTS}
    return DatcomGeometry(dim=case.dim, namelists=namelists, caseid=case.caseid,  # type: ignore[arg-type]
                          naca=[NacaCardIn(surface=n.surface, series=n.series, designation=n.designation)
                                for n in case.naca])


def latest(db: Session | Connection, configuration_id: int) -> tuple[int, dict[str, object]] | None:
    row = db.execute(select(ConfigurationGeometry.version, ConfigurationGeometry.document)
                     .where(ConfigurationGeometry.configuration_id == configuration_id)
                     .order_by(ConfigurationGeometry.version.desc()).limit(1)).first()
    return None if row is None else (int(row.version), dict(row.document))


def add_geometry(db: Session | Connection, configuration_id: int, doc: DatcomGeometry, origin: str,
                 only_if_changed: bool = False) -> int | None:
    """Add the next version inside the caller's transaction (the caller bumps the store version and commits);
    ``only_if_changed``: nothing when the latest version holds the same document. Returns the version added."""
    body = doc.model_dump(mode="json")
    now = latest(db, configuration_id)
    if only_if_changed and now is not None and now[1] == body:
        return None
    version = 1 if now is None else now[0] + 1
    db.execute(insert(ConfigurationGeometry).values(configuration_id=configuration_id, version=version, document=body,
                                                    origin=origin[:300]))
    return version


def get_geometry(db: Session, slug: str, version: int | None = None) -> GeometryOut:
    cid = configuration_ref(db, slug).id
    q = select(ConfigurationGeometry).where(ConfigurationGeometry.configuration_id == cid)
    q = q.where(ConfigurationGeometry.version == version) if version is not None else \
        q.order_by(ConfigurationGeometry.version.desc()).limit(1)
    row = db.scalars(q).first()
    if row is None:
        what = f"version {version} of the geometry" if version is not None else "a geometry"
        raise NotFound(f"configuration {slug!r} has no {what}",
                       [{"field": "version" if version is not None else "slug", "value": version or slug,
                         "message": "none stored"}])
    return GeometryOut(configuration=slug, version=row.version, origin=row.origin, created_at=row.created_at,
                       document=DatcomGeometry.model_validate(row.document))


def put_geometry(db: Session, slug: str, doc: DatcomGeometry, origin: str) -> GeometryOut:
    """A new version of the configuration's geometry (written through the API)."""
    cid = configuration_ref(db, slug).id
    add_geometry(db, cid, doc, origin)
    store_version.bump(db)
    db.commit()
    return get_geometry(db, slug)
