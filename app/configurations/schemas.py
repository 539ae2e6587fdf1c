"""API shapes for configurations and mass cases (SI units)."""

from __future__ import annotations

from datetime import datetime
from enum import StrEnum

from pydantic import BaseModel, ConfigDict, Field, model_validator

from app.schemas_common import Finite, Positive, Slug


class VehicleKind(StrEnum):
    aircraft = "aircraft"
    missile = "missile"
    flying_wing = "flying_wing"
    wind_tunnel_model = "wind_tunnel_model"
    rotorcraft = "rotorcraft"
    other = "other"


class MassCaseIn(BaseModel):
    name: str = Field(min_length=1, max_length=64, examples=["nominal"])
    mass: Positive = Field(description="mass [kg]")
    ix: Positive = Field(description="body-axis Ix [kg m^2]")
    iy: Positive = Field(description="body-axis Iy [kg m^2]")
    iz: Positive = Field(description="body-axis Iz [kg m^2]")
    ixz: Finite = Field(default=0.0, description="body-axis product of inertia Ixz [kg m^2]")
    cg_x: Finite | None = Field(default=None, description="cg x from the MRP datum [m]")
    cg_y: Finite | None = Field(default=None, description="[m]")
    cg_z: Finite | None = Field(default=None, description="[m]")
    notes: str = ""

    @model_validator(mode="after")
    def _inertia(self) -> MassCaseIn:
        if self.ix * self.iz - self.ixz**2 <= 0:
            raise ValueError(f"inertia is not positive definite: Ix*Iz - Ixz^2 = {self.ix * self.iz - self.ixz**2:g}")
        return self


class MassCaseOut(MassCaseIn):
    model_config = ConfigDict(from_attributes=True)


class ConfigurationBase(BaseModel):
    name: str = Field(min_length=1, max_length=200)
    vehicle_kind: VehicleKind
    description: str = ""
    s_ref: Positive = Field(description="reference area S [m^2]")
    b_ref: Positive = Field(description="lateral reference length b [m] (a missile: d)")
    c_ref: Positive = Field(description="longitudinal reference length c-bar [m] (a missile: d)")
    length: Positive | None = Field(default=None, description="body length [m]")
    mrp_x: Finite | None = Field(default=None, description="moment reference point x [m] from the datum")
    mrp_y: Finite | None = Field(default=None, description="[m]")
    mrp_z: Finite | None = Field(default=None, description="[m]")
    mrp_datum: str = Field(default="", max_length=200, description="what the MRP coordinates are measured from")


class ConfigurationIn(ConfigurationBase):
    slug: Slug
    mass_cases: list[MassCaseIn] = Field(default_factory=list)


class ConfigurationPatch(BaseModel):
    name: str | None = Field(default=None, min_length=1, max_length=200)
    vehicle_kind: VehicleKind | None = None
    description: str | None = None
    s_ref: Positive | None = None
    b_ref: Positive | None = None
    c_ref: Positive | None = None
    length: Positive | None = None
    mrp_x: Finite | None = None
    mrp_y: Finite | None = None
    mrp_z: Finite | None = None
    mrp_datum: str | None = Field(default=None, max_length=200)


class ConfigurationOut(ConfigurationBase):
    model_config = ConfigDict(from_attributes=True)
    slug: str
    mass_cases: list[MassCaseOut]
    created_at: datetime
    updated_at: datetime
