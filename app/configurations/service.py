"""Configuration use cases; each public function owns its transaction."""

from __future__ import annotations

from dataclasses import dataclass

from sqlalchemy import Connection, insert, select
from sqlalchemy.orm import Session

from app import read_cache, store_version
from app.configurations.models import Configuration, MassCase
from app.configurations.schemas import ConfigurationIn, ConfigurationPatch, MassCaseIn
from app.errors import Conflict, NotFound


def list_configurations(db: Session) -> list[Configuration]:
    return list(db.scalars(select(Configuration).order_by(Configuration.slug)))


def get_configuration(db: Session, slug: str) -> Configuration:
    cfg = db.scalar(select(Configuration).where(Configuration.slug == slug))
    if cfg is None:
        raise NotFound(f"no configuration with slug {slug!r}",
                       [{"field": "configuration", "value": slug, "message": "unknown slug"}])
    return cfg


@dataclass(frozen=True)
class ConfigurationRef:
    id: int
    slug: str


def configuration_ref(db: Session, slug: str) -> ConfigurationRef:
    """Id and slug only (no mass cases): for the read paths that just filter by it. Kept in the result cache
    under the store version, so a read path pays one query for it only after a write."""
    def compute() -> ConfigurationRef:
        cid = db.scalar(select(Configuration.id).where(Configuration.slug == slug))
        if cid is None:
            raise NotFound(f"no configuration with slug {slug!r}",
                           [{"field": "configuration", "value": slug, "message": "unknown slug"}])
        return ConfigurationRef(cid, slug)

    return read_cache.cached(db, ("configuration_ref", slug), compute)


@dataclass(frozen=True)
class MassCaseView:
    name: str
    mass: float
    ix: float
    iy: float
    iz: float
    ixz: float


@dataclass(frozen=True)
class ConfigurationView:
    """A read-only snapshot of a configuration and its mass cases, for the analysis read path."""

    id: int
    slug: str
    s_ref: float
    b_ref: float
    c_ref: float
    mass_cases: tuple[MassCaseView, ...]


def configuration_view(db: Session, slug: str) -> ConfigurationView:
    """The configuration as a frozen snapshot, kept in the result cache under the store version."""
    def compute() -> ConfigurationView:
        cfg = get_configuration(db, slug)
        return ConfigurationView(cfg.id, cfg.slug, cfg.s_ref, cfg.b_ref, cfg.c_ref,
                                 tuple(MassCaseView(m.name, m.mass, m.ix, m.iy, m.iz, m.ixz) for m in cfg.mass_cases))

    return read_cache.cached(db, ("configuration_view", slug), compute)


def configuration_exists(db: Session | Connection, slug: str) -> bool:
    return db.execute(select(Configuration.id).where(Configuration.slug == slug)).first() is not None


def add_configuration(db: Session | Connection, data: ConfigurationIn) -> int:
    """Insert a configuration and its mass cases inside the caller's transaction, and return its id: the one
    place a configuration row is made (the API, the seed and the importers all come here). The caller bumps the
    store version and commits with the rest of its write."""
    names = [m.name for m in data.mass_cases]
    if len(names) != len(set(names)):
        raise Conflict("mass case names must be unique", [{"field": "mass_cases", "value": names, "message": "repeated"}])
    cid: int = db.execute(insert(Configuration).values(**data.model_dump(exclude={"mass_cases"}, mode="json"))
                          .returning(Configuration.id)).scalar_one()
    for m in data.mass_cases:
        db.execute(insert(MassCase).values(configuration_id=cid, **m.model_dump(mode="json")))
    return cid


def create_configuration(db: Session, data: ConfigurationIn) -> Configuration:
    if configuration_exists(db, data.slug):
        raise Conflict(f"configuration {data.slug!r} exists already",
                       [{"field": "slug", "value": data.slug, "message": "already used"}])
    add_configuration(db, data)
    store_version.bump(db)
    db.commit()
    return get_configuration(db, data.slug)


def update_configuration(db: Session, slug: str, patch: ConfigurationPatch) -> Configuration:
    cfg = get_configuration(db, slug)
    for key, val in patch.model_dump(exclude_unset=True).items():
        if val is None and key in {"name", "vehicle_kind", "s_ref", "b_ref", "c_ref", "description", "mrp_datum"}:
            continue
        setattr(cfg, key, val)
    store_version.bump(db)
    db.commit()
    return cfg


def put_mass_case(db: Session, slug: str, name: str, data: MassCaseIn) -> Configuration:
    cfg = get_configuration(db, slug)
    values = data.model_dump()
    values["name"] = name
    existing = next((m for m in cfg.mass_cases if m.name == name), None)
    if existing is None:
        cfg.mass_cases.append(MassCase(**values))
    else:
        for key, val in values.items():
            setattr(existing, key, val)
    store_version.bump(db)
    db.commit()
    db.refresh(cfg)
    return cfg
