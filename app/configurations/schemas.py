"""API shapes for configurations and mass cases (SI units)."""

from __future__ import annotations

import math
import re
from datetime import datetime
from enum import StrEnum
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from app.configurations.deck import NAMELISTS
from app.schemas_common import Finite, Positive, Slug


class VehicleKind(StrEnum):
    aircraft = "aircraft"
    missile = "missile"
    flying_wing = "flying_wing"
    wind_tunnel_model = "wind_tunnel_model"
    rotorcraft = "rotorcraft"
    other = "other"


class MassCaseIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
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
        # |Ixz| < √Ix √Iz is Ix Iz - Ixz² > 0 without overflowing for large finite values (1e200² is inf)
        if not abs(self.ixz) < math.sqrt(self.ix) * math.sqrt(self.iz):
            raise ValueError(f"inertia is not positive definite: Ix*Iz - Ixz^2 <= 0 (Ix {self.ix:g}, Iz {self.iz:g}, "
                             f"Ixz {self.ixz:g})")
        return self


class MassCaseOut(MassCaseIn):
    model_config = ConfigDict(from_attributes=True, extra="ignore")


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
    model_config = ConfigDict(extra="forbid")
    slug: Slug
    mass_cases: list[MassCaseIn] = Field(default_factory=list)


class ConfigurationPatch(BaseModel):
    model_config = ConfigDict(extra="forbid")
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
    geometry_version: int | None = Field(default=None, description="the latest geometry version (none: no geometry, "
                                                                    "nothing to estimate from)")
    created_at: datetime
    updated_at: datetime


# --- geometry in DATCOM's own terms (docs/estimation.md, "The geometry document") ---------------------------------

GeomValue = Annotated[float, Field(allow_inf_nan=False)] | bool
GEOMETRY_NAMELISTS = NAMELISTS - {"FLTCON"}  # flight conditions are given with an estimate, not kept as geometry


class NacaCardIn(BaseModel):
    model_config = ConfigDict(extra="forbid")
    surface: Literal["W", "H", "V", "F"] = Field(description="wing, horizontal tail, vertical tail or ventral fin")
    series: str = Field(pattern=r"^[0-9A-Z]{1,2}$", description="NACA series (1, 4, 5, 6) or S (input section)")
    designation: str = Field(pattern=r"^[0-9A-Z.\-]{1,32}$", examples=["0012", "65A004", "643-212", "3-30.0-2.5-20.0"])


class DatcomGeometry(BaseModel):
    """A configuration's geometry as Digital DATCOM's input namelists hold it: ``namelists`` maps a namelist
    ($OPTINS, $SYNTHS, $BODY, $WGPLNF, ...) to its variables, each a number, a logical or an array from element 1,
    in the units of ``dim``."""

    model_config = ConfigDict(extra="forbid")
    format: Literal["datcom"] = "datcom"
    dim: Literal["FT", "IN", "M", "CM"] = Field(default="FT", description="units of every length (DATCOM's DIM card)")
    namelists: dict[str, dict[str, GeomValue | list[GeomValue]]] = Field(
        description="namelist -> variable -> value or array", examples=[{"OPTINS": {"SREF": 208.7}}])
    naca: list[NacaCardIn] = Field(default_factory=list, max_length=8)
    caseid: str | None = Field(default=None, max_length=200, description="the case title it came from, if any")

    @field_validator("namelists")
    @classmethod
    def _known(cls, v: dict[str, dict[str, object]]) -> dict[str, dict[str, object]]:
        for name, variables in v.items():
            if name == "FLTCON":
                raise ValueError("FLTCON holds flight conditions, not geometry: give them with the estimate")
            if name not in GEOMETRY_NAMELISTS:
                raise ValueError(f"unknown DATCOM namelist {name!r} (known: {', '.join(sorted(GEOMETRY_NAMELISTS))})")
            for var, val in variables.items():
                if not re.fullmatch(r"[A-Z][A-Z0-9]{0,7}", var):
                    raise ValueError(f"{name}.{var}: a DATCOM variable name is 1-8 capital letters and digits")
                if isinstance(val, list) and not 1 <= len(val) <= 200:
                    raise ValueError(f"{name}.{var}: an array holds 1 to 200 values, not {len(val)}")
        return v


class GeometryOut(BaseModel):
    configuration: str
    version: int = Field(description="1 for the first geometry; every change adds one")
    origin: str = Field(description="who or which import wrote this version")
    created_at: datetime
    document: DatcomGeometry
