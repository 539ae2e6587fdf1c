"""API shapes for stored derivative values and the coefficient registry."""

from __future__ import annotations

from datetime import datetime
from typing import Annotated

from pydantic import BaseModel, Field

Angle = Annotated[float, Field(ge=-180, le=180, allow_inf_nan=False)]


class DerivativeOut(BaseModel):
    id: int
    configuration: str = Field(description="configuration slug")
    source: str = Field(description="source slug")
    source_kind: str
    coefficient: str = Field(description="canonical name (GET /api/v1/coefficients)")
    mach: float
    alpha_deg: float = Field(description="angle of attack [deg]")
    beta_deg: float = Field(description="sideslip [deg]")
    offset_x: float | None = Field(description="formation offset x; null = single vehicle")
    offset_y: float | None
    offset_z: float | None
    delta_deg: float | None = Field(description="control deflection [deg]")
    k: float | None = Field(description="reduced frequency ωℓ/2V")
    amplitude_deg: float | None = Field(description="oscillation amplitude [deg]")
    reynolds: float | None
    axes: str = Field(description="body | stability")
    value: float = Field(description="per radian (derivatives) or absolute (coefficients)")
    uncertainty: float | None = Field(description="1-sigma, same units as value")
    batch: int = Field(description="ingest batch id")


class DerivativePage(BaseModel):
    total: int
    limit: int
    offset: int
    items: list[DerivativeOut]


class PartOut(BaseModel):
    name: str
    sign: float
    factor: str = Field(description="1, cos (cos α0), sin (sin α0) or k2 (k²)")


class CoefficientOut(BaseModel):
    name: str
    family: str
    coupling: str = Field(description="longitudinal | lateral | cross_coupling (β-parity in the symmetry check)")
    definition: str
    coefficient: str
    variable: str | None
    per_degree_converts: bool = Field(description="per-degree input is multiplied by 180/π at ingestion")
    parts: list[PartOut] = Field(default_factory=list, description="terms of a combined form")
    measured_by: str | None = Field(default=None, description="primary/secondary oscillation that measures it")


class PointUsed(BaseModel):
    mach: float | None = Field(description="None: a Mach-independent table, which holds at every Mach")
    alpha_deg: float
    beta_deg: float
    offset_x: float | None
    offset_y: float | None
    offset_z: float | None
    value: float = Field(description="stored value (per rad for derivatives)")
    weight: float = Field(description="linear-interpolation weight; the weights sum to 1")
    batch: int | None
    id: int | None


class InterpolatedOut(BaseModel):
    configuration: str
    coefficient: str
    value: float = Field(description="per rad for derivatives, as stored")
    uncertainty: float | None = Field(description="first-order propagation of the stored 1-σ, independent")
    source: str
    kind: str
    axes: str
    points_used: list[PointUsed]
    extrapolated: list[str] = Field(description="dimensions clamped to the nearest stored breakpoint")
    skipped_sources: list[str] = Field(description="earlier sources in the precedence that do not cover the point, and why")


class SuspectOut(BaseModel):
    """One α-sweep an ingest flagged (app/derivatives/suspects.py; docs/conventions.md, Suspect values)."""

    id: int | None = Field(description="flag id (null in a dry run: nothing was kept)")
    series: int = Field(description="value_series id of the sweep")
    batch: int | None = Field(description="the ingest batch whose values raised it")
    configuration: str | None
    source: str | None
    coefficient: str
    mach: float
    beta_deg: float = Field(description="sideslip [deg]")
    offset_x: float | None = None
    offset_y: float | None = None
    offset_z: float | None = None
    delta_deg: float | None = Field(default=None, description="control deflection [deg]")
    k: float | None = None
    amplitude_deg: float | None = Field(default=None, description="[deg]")
    reynolds: float | None = None
    check: str = Field(description="per_degree_vs_source | per_degree_bounds | sign")
    reason: str
    ratio: float | None = Field(default=None, description="mean |other source| / mean |this| on the common α")
    other_source: str | None = None
    points: int = Field(description="values the check used")
    typical: float = Field(description="mean |value| of the sweep [per rad]")
    reviewed_by: str | None = Field(default=None, description="the key name (created_by) that reviewed it")
    reviewed_at: datetime | None = None
