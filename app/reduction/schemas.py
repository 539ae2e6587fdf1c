"""Shapes of POST /api/v1/reduction/oscillation."""

from __future__ import annotations

from pydantic import BaseModel, Field


class ReducedDerivative(BaseModel):
    name: str = Field(description="canonical (combined) name of what this oscillation measures (Orlik-Rückemann Tables 1-2)")
    coefficient: str = Field(description="the recorded coefficient it came from")
    value: float = Field(description="per rad")
    uncertainty: float | None = Field(description="cycle-to-cycle scatter (sample standard deviation), per rad")
    kind: str = Field(description="in_phase | out_of_phase")
    per_cycle: list[float | None] = Field(description="the value from each cycle alone; null where one cycle gives none")


class FitOut(BaseModel):
    frequency_hz: float
    reduced_frequency: float = Field(description="k = ωℓ/2V (ℓ = c̄ for pitch, b for yaw and roll)")
    amplitude_deg: float = Field(description="fitted primary amplitude [deg]")
    cycles: int = Field(description="whole cycles used")
    t_start: float = Field(description="[s]")
    t_end: float = Field(description="[s]")
    primary_r2: float = Field(description="share of the primary signal explained by the sine")
    transient_cycles: int = Field(description="leading cycles dropped as start-up transient (detected)")
    residual_rms: dict[str, float] = Field(description="per coefficient, after the three-term fit")
    mean: dict[str, float] = Field(description="C0 per coefficient")
    unnamed: list[str] = Field(description="fitted terms without a canonical name (not stored) and notes")


class RunOut(BaseModel):
    file_name: str
    alpha0_deg: float
    beta0_deg: float
    mach: float
    primary_axis: str
    derivatives: list[ReducedDerivative]
    fit: FitOut
    loops: dict[str, dict[str, list[float]]] = Field(description="coefficient → {angle_deg, value, fit}: hysteresis loops")


class ReductionOut(BaseModel):
    derivatives: list[ReducedDerivative] = Field(description="the first (or only) run")
    fit: FitOut
    loops: dict[str, dict[str, list[float]]]
    runs: list[RunOut] = Field(description="every run (a zip gives one per file, e.g. one per α0)")
    stored: dict[str, object] | None = Field(default=None, description="with store=true: the ingest report of the batch")
