"""Derivative values and their history.

The full index of a value is (configuration, source, coefficient, Mach, α, β, offset x/y/z,
control deflection, reduced frequency k, amplitude, Reynolds number). Optional index
fields are NULL when not applicable (offset NULL = single vehicle). SQL treats NULLs as
distinct in a unique index, so the uniqueness index folds NULL into a sentinel with
COALESCE; the same expressions serve the curve query (one range scan, ordered by
source then α), so no second index is needed.

The references to configuration, source and batch are checked once per ingest, not by a per-row foreign
key (migration 0004 says why); triggers refuse to delete a referenced configuration, source or batch.
"""

from __future__ import annotations

from datetime import datetime
from typing import Any

from sqlalchemy import (
    CheckConstraint,
    ColumnElement,
    Double,
    ForeignKey,
    Index,
    Integer,
    String,
    func,
    literal_column,
)
from sqlalchemy.orm import Mapped, mapped_column

from app.db import Base
from app.timeutil import UtcDateTime, utcnow

# No valid optional index value can equal this (validation bounds every field far inside it).
NULL_SENTINEL_SQL = "-999999999"
NULL_SENTINEL = -999999999.0

OPTIONAL_INDEX = ("offset_x", "offset_y", "offset_z", "delta_deg", "k", "amplitude_deg", "reynolds")
INDEX_FIELDS = ("configuration_id", "source_id", "coefficient", "mach", "alpha_deg", "beta_deg", *OPTIONAL_INDEX)
AXES = ("body", "stability")


def keyed(col: Any) -> ColumnElement[Any]:
    """The expression the unique index stores for a nullable index column."""
    return func.coalesce(col, literal_column(NULL_SENTINEL_SQL))


class DerivativeValue(Base):
    __tablename__ = "derivative_value"

    id: Mapped[int] = mapped_column(primary_key=True)
    # configuration_id, source_id and batch_id reference their tables without a per-row foreign key
    # (migration 0004): the ingest checks and locks them once per batch, delete triggers guard them
    configuration_id: Mapped[int] = mapped_column(Integer)
    source_id: Mapped[int] = mapped_column(Integer)
    coefficient: Mapped[str] = mapped_column(String(64), comment="canonical name (app.registry)")
    mach: Mapped[float] = mapped_column(Double)
    alpha_deg: Mapped[float] = mapped_column(Double, comment="angle of attack [deg]")
    beta_deg: Mapped[float] = mapped_column(Double, comment="sideslip [deg]")
    offset_x: Mapped[float | None] = mapped_column(Double, nullable=True, comment="formation offset; NULL = single vehicle")
    offset_y: Mapped[float | None] = mapped_column(Double, nullable=True)
    offset_z: Mapped[float | None] = mapped_column(Double, nullable=True)
    delta_deg: Mapped[float | None] = mapped_column(Double, nullable=True, comment="control deflection [deg]")
    k: Mapped[float | None] = mapped_column(Double, nullable=True, comment="reduced frequency")
    amplitude_deg: Mapped[float | None] = mapped_column(Double, nullable=True, comment="oscillation amplitude [deg]")
    reynolds: Mapped[float | None] = mapped_column(Double, nullable=True)
    axes: Mapped[str] = mapped_column(String(16), default="body")
    value: Mapped[float] = mapped_column(Double, comment="per radian (derivatives) or absolute")
    uncertainty: Mapped[float | None] = mapped_column(Double, nullable=True, comment="1-sigma, same units")
    batch_id: Mapped[int] = mapped_column(Integer)
    updated_at: Mapped[datetime] = mapped_column(UtcDateTime(), default=utcnow)

    __table_args__ = (
        Index("ix_derivative_value_batch_id", "batch_id", postgresql_using="brin"),
        CheckConstraint("alpha_deg >= -180 AND alpha_deg <= 180", name="alpha_range"),
        CheckConstraint("beta_deg >= -90 AND beta_deg <= 90", name="beta_range"),
        CheckConstraint("mach >= 0 AND mach <= 50", name="mach_range"),
        CheckConstraint("axes IN ('body', 'stability')", name="axes_known"),
        Index(
            "uq_derivative_value_index",
            "configuration_id",
            "coefficient",
            "mach",
            "beta_deg",
            keyed(literal_column("offset_x")),
            keyed(literal_column("offset_y")),
            keyed(literal_column("offset_z")),
            "source_id",
            "alpha_deg",
            keyed(literal_column("delta_deg")),
            keyed(literal_column("k")),
            keyed(literal_column("amplitude_deg")),
            keyed(literal_column("reynolds")),
            unique=True,
        ),
    )


class ValueHistory(Base):
    """Every value that was replaced or removed, with its full index: nothing is lost."""

    __tablename__ = "value_history"
    __table_args__ = (CheckConstraint("reason IN ('replaced', 'rolled_back', 'deleted')", name="reason_known"),)

    id: Mapped[int] = mapped_column(primary_key=True)
    value_id: Mapped[int | None] = mapped_column(Integer, index=True, comment="derivative_value.id it was")
    configuration_id: Mapped[int] = mapped_column(ForeignKey("configuration.id", ondelete="RESTRICT"))
    source_id: Mapped[int] = mapped_column(ForeignKey("source.id", ondelete="RESTRICT"))
    coefficient: Mapped[str] = mapped_column(String(64))
    mach: Mapped[float] = mapped_column(Double)
    alpha_deg: Mapped[float] = mapped_column(Double)
    beta_deg: Mapped[float] = mapped_column(Double)
    offset_x: Mapped[float | None] = mapped_column(Double, nullable=True)
    offset_y: Mapped[float | None] = mapped_column(Double, nullable=True)
    offset_z: Mapped[float | None] = mapped_column(Double, nullable=True)
    delta_deg: Mapped[float | None] = mapped_column(Double, nullable=True)
    k: Mapped[float | None] = mapped_column(Double, nullable=True)
    amplitude_deg: Mapped[float | None] = mapped_column(Double, nullable=True)
    reynolds: Mapped[float | None] = mapped_column(Double, nullable=True)
    axes: Mapped[str] = mapped_column(String(16))
    value: Mapped[float] = mapped_column(Double)
    uncertainty: Mapped[float | None] = mapped_column(Double, nullable=True)
    batch_id: Mapped[int] = mapped_column(ForeignKey("ingest_batch.id", ondelete="RESTRICT"), index=True,
                                          comment="batch that had written the old value")
    replaced_by_batch_id: Mapped[int | None] = mapped_column(
        ForeignKey("ingest_batch.id", ondelete="RESTRICT"), nullable=True, index=True
    )
    reason: Mapped[str] = mapped_column(String(16))
    recorded_at: Mapped[datetime] = mapped_column(UtcDateTime(), default=utcnow)
