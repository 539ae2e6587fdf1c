from __future__ import annotations

from fastapi import APIRouter, Depends, Path, Query

from app.auth.deps import WriterDep, writer
from app.configurations import geometry, service
from app.configurations.schemas import (
    ConfigurationIn,
    ConfigurationOut,
    ConfigurationPatch,
    DatcomGeometry,
    GeometryOut,
    MassCaseIn,
)
from app.deps import SessionDep
from app.errors import ERROR_RESPONSES
from app.schemas_common import SLUG_PATTERN

router = APIRouter(prefix="/api/v1/configurations", tags=["configurations"], responses=ERROR_RESPONSES)
SlugPath = Path(pattern=SLUG_PATTERN, description="configuration slug")


@router.get("", response_model=list[ConfigurationOut], summary="List configurations with their mass cases")
def list_configurations(db: SessionDep) -> list[ConfigurationOut]:
    return [ConfigurationOut.model_validate(c) for c in service.list_configurations(db)]


@router.post("", response_model=ConfigurationOut, status_code=201, summary="Create a configuration",
             dependencies=[Depends(writer)])
def create_configuration(db: SessionDep, body: ConfigurationIn) -> ConfigurationOut:
    return ConfigurationOut.model_validate(service.create_configuration(db, body))


@router.get("/{slug}", response_model=ConfigurationOut, summary="One configuration")
def get_configuration(db: SessionDep, slug: str = SlugPath) -> ConfigurationOut:
    return ConfigurationOut.model_validate(service.get_configuration(db, slug))


@router.patch("/{slug}", response_model=ConfigurationOut, summary="Update reference data of a configuration",
             dependencies=[Depends(writer)])
def update_configuration(db: SessionDep, body: ConfigurationPatch, slug: str = SlugPath) -> ConfigurationOut:
    return ConfigurationOut.model_validate(service.update_configuration(db, slug, body))


@router.put("/{slug}/mass-cases/{name}", response_model=ConfigurationOut, summary="Create or replace a mass case",
             dependencies=[Depends(writer)])
def put_mass_case(db: SessionDep, body: MassCaseIn, slug: str = SlugPath,
                  name: str = Path(min_length=1, max_length=64)) -> ConfigurationOut:
    return ConfigurationOut.model_validate(service.put_mass_case(db, slug, name, body))


@router.get("/{slug}/geometry", response_model=GeometryOut,
            summary="The configuration's geometry in DATCOM's terms (the latest version, or one asked)")
def get_geometry(db: SessionDep, slug: str = SlugPath,
                 version: int | None = Query(default=None, ge=1, description="a past version")) -> GeometryOut:
    return geometry.get_geometry(db, slug, version)


@router.put("/{slug}/geometry", response_model=GeometryOut, summary="Store a new version of the geometry")
def put_geometry(db: SessionDep, who: WriterDep, body: DatcomGeometry, slug: str = SlugPath) -> GeometryOut:
    return geometry.put_geometry(db, slug, body, f"api ({who.label})")
