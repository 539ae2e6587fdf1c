"""API shapes for sources and their provenance."""

from __future__ import annotations

from datetime import datetime
from enum import StrEnum

from pydantic import BaseModel, ConfigDict, Field

from app.schemas_common import Positive, Slug


class SourceKind(StrEnum):
    measured = "measured"
    estimated = "estimated"
    cfd = "cfd"
    illustrative = "illustrative"


class SourceBase(BaseModel):
    kind: SourceKind = Field(description="measured (tunnel, flight), estimated (DATCOM-style), cfd, or "
                                         "illustrative (filled in for a demonstration; no paper gives it)")
    name: str = Field(min_length=1, max_length=200)
    facility: str = Field(default="", max_length=200, description="tunnel, range or code")
    method: str = Field(default="", max_length=200)
    citation: str = ""
    date: str = Field(default="", max_length=32, description="ISO date or year")
    notes: str = ""
    default_k: Positive | None = Field(default=None, description="reduced frequency k = ωℓ/2V")
    default_amplitude_deg: Positive | None = Field(default=None, description="oscillation amplitude [deg]")
    default_reynolds: Positive | None = None


class SourceIn(SourceBase):
    model_config = ConfigDict(extra="forbid")
    slug: Slug


class SourcePatch(BaseModel):
    model_config = ConfigDict(extra="forbid")
    kind: SourceKind | None = None
    name: str | None = Field(default=None, min_length=1, max_length=200)
    facility: str | None = Field(default=None, max_length=200)
    method: str | None = Field(default=None, max_length=200)
    citation: str | None = None
    date: str | None = Field(default=None, max_length=32)
    notes: str | None = None
    default_k: Positive | None = None
    default_amplitude_deg: Positive | None = None
    default_reynolds: Positive | None = None


class SourceOut(SourceBase):
    model_config = ConfigDict(from_attributes=True)
    slug: str
    created_at: datetime
